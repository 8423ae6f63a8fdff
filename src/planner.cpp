#include "castaway/planner.hpp"

#include <cmath>
#include <stdexcept>

namespace castaway {

std::string to_string(PlanStatus status) {
  return status == PlanStatus::converged ? "converged" : "budget_exhausted";
}

std::string to_string(GlobalOptimizer optimizer) {
  switch (optimizer) {
    case GlobalOptimizer::cross_entropy:
      return "cross_entropy";
    case GlobalOptimizer::crs2:
      return "crs2";
    case GlobalOptimizer::none:
      return "none";
  }
  return "unknown";
}

namespace {
void validate_budget(const PlanningBudget& b) {
  if (b.max_evaluations < 0) throw std::invalid_argument("planner.max_evaluations: must be >= 0");
  if (!(b.max_seconds >= 0.0) || !std::isfinite(b.max_seconds))
    throw std::invalid_argument("planner.max_seconds: must be a finite number >= 0 [s]");
}
void validate_planning_threshold(double t) {
  if (!(t == 0.0 || (t > 0.0 && t < 1.0)))
    throw std::invalid_argument("planner.planning_threshold: must be 0 (the filter's) or in (0, 1)");
}
}  // namespace

const DetectionTable& planning_table(const DetectionTable& filter_table, double threshold,
                                     std::unique_ptr<DetectionTable>& cache, const DetectionTable*& source) {
  if (!cache || source != &filter_table) {
    cache = std::make_unique<DetectionTable>(filter_table.truncated(threshold));
    source = &filter_table;
  }
  return *cache;
}

void GreedyOptions::validate() const {
  if (coarse_samples < 3) throw std::invalid_argument("planner.coarse_samples: must be an integer >= 3");
  if (!(turn_rate_tolerance > 0.0) || !std::isfinite(turn_rate_tolerance))
    throw std::invalid_argument("planner.turn_rate_tolerance: must be a finite number > 0 [rad/s]");
  validate_planning_threshold(planning_threshold);
  validate_budget(budget);
}

void PiecewiseConstantOptions::validate() const {
  if (parameters < 1) throw std::invalid_argument("planner.parameters: must be an integer >= 1");
  if (steps_per_parameter < 1)
    throw std::invalid_argument("planner.steps_per_parameter: must be an integer >= 1");
  if (replan_period < 0) throw std::invalid_argument("planner.replan_period: must be an integer >= 0");
  if (replan_period > horizon_steps())
    throw std::invalid_argument(
        "planner.replan_period: must not exceed the horizon (parameters × steps_per_parameter = " +
        std::to_string(horizon_steps()) + " steps)");
  if (population < 4) throw std::invalid_argument("planner.population: must be an integer >= 4");
  if (!(elite_fraction > 0.0) || !(elite_fraction < 1.0))
    throw std::invalid_argument("planner.elite_fraction: must be in (0, 1)");
  if (!(global_share >= 0.0) || !(global_share <= 1.0))
    throw std::invalid_argument("planner.global_share: must be in [0, 1]");
  if (restarts < 0) throw std::invalid_argument("planner.restarts: must be an integer >= 0");
  if (!(local_tolerance > 0.0) || !std::isfinite(local_tolerance))
    throw std::invalid_argument("planner.local_tolerance: must be a finite number > 0 [rad/s]");
  validate_planning_threshold(planning_threshold);
  if (!(planning_kernel_threshold >= 0.0 && planning_kernel_threshold < 0.1))
    throw std::invalid_argument("planner.planning_kernel_threshold: must be in [0, 0.1)");
  if (planning_cell_factor < 1 || planning_cell_factor > kMaxPlanningCellFactor)
    throw std::invalid_argument("planner.planning_cell_factor: must be an integer in [1, " +
                                std::to_string(kMaxPlanningCellFactor) + "]");
  validate_budget(budget);
}

}  // namespace castaway
