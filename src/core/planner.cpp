#include "castaway/core/planner.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "checks.hpp"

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

const SearcherState& PlanningProblem::only_searcher(const std::string& planner) const {
  if (team.size() != 1)
    throw std::invalid_argument("planner " + planner + ": plans for one searcher, and the team has " +
                                std::to_string(team.size()));
  return team.front();
}

void PlanningBudget::validate() const {
  detail::require_integer_in(max_evaluations, "PlanningBudget.max_evaluations", 0, kMaxEvaluations);
  detail::require_in(max_seconds, "PlanningBudget.max_seconds", 0.0, true, kMaxSeconds, true, "s");
}

namespace {
void validate_planning_threshold(double t, const char* field) {
  if (!(t == 0.0 || (t > 0.0 && t < 1.0)))
    throw ParameterError(field,
                         "must be 0 (the filter's) or in (0, 1) (got " + detail::format_value(t) + ")");
}
}  // namespace

PlanningTables::PlanningTables(double threshold) : threshold_(threshold) {}

const DetectionTable& PlanningTables::of(const DetectionTable& filter_table) {
  // Keyed on the table's address and what it holds, so that another table at a reused address is
  // never mistaken for the one kept.
  for (const Entry& e : entries_)
    if (e.source == &filter_table && e.window_radius == filter_table.window_radius() &&
        e.sweep_area == filter_table.sweep_area() && e.threshold == filter_table.threshold())
      return *e.table;
  entries_.push_back({&filter_table, filter_table.window_radius(), filter_table.sweep_area(),
                      filter_table.threshold(),
                      std::make_unique<DetectionTable>(filter_table.truncated(threshold_))});
  return *entries_.back().table;
}

std::string to_string(LocalOptimizer optimizer) {
  return optimizer == LocalOptimizer::gradient ? "gradient" : "bobyqa";
}

void PlanningTables::clear() { entries_.clear(); }

void GreedyOptions::validate() const {
  detail::require_integer_in(coarse_samples, "GreedyOptions.coarse_samples", kMinCoarseSamples,
                             kMaxCoarseSamples);
  detail::require_in(turn_rate_tolerance, "GreedyOptions.turn_rate_tolerance", kMinTurnRateTolerance, true,
                     kMaxTurnRateTolerance, true, "rad/s");
  validate_planning_threshold(planning_threshold, "GreedyOptions.planning_threshold");
  budget.validate();
}

void PiecewiseConstantOptions::validate() const {
  detail::require_integer_in(parameters, "PiecewiseConstantOptions.parameters", 1, kMaxParameters);
  detail::require_integer_in(steps_per_parameter, "PiecewiseConstantOptions.steps_per_parameter", 1,
                             kMaxStepsPerParameter);
  // Both factors are bounded above, so the product cannot overflow an int.
  if (horizon_steps() > kMaxHorizonSteps)
    throw ParameterError("PiecewiseConstantOptions.steps_per_parameter",
                         "parameters × steps_per_parameter must be at most " +
                             std::to_string(kMaxHorizonSteps) + " steps (got " +
                             std::to_string(horizon_steps()) + ")");
  if (replan_period < 0)
    throw ParameterError("PiecewiseConstantOptions.replan_period", "must be an integer >= 0");
  if (replan_period > horizon_steps())
    throw ParameterError("PiecewiseConstantOptions.replan_period",
                         "must not exceed the horizon (parameters × steps_per_parameter = " +
                             std::to_string(horizon_steps()) + " steps)");
  detail::require_integer_in(population, "PiecewiseConstantOptions.population", 4, kMaxPopulation);
  detail::require_in(elite_fraction, "PiecewiseConstantOptions.elite_fraction", 0.0, false, 1.0, false);
  detail::require_in(global_share, "PiecewiseConstantOptions.global_share", 0.0, true, 1.0, true);
  detail::require_integer_in(restarts, "PiecewiseConstantOptions.restarts", 0, kMaxRestarts);
  detail::require_in(local_tolerance, "PiecewiseConstantOptions.local_tolerance", kMinLocalTolerance, true,
                     kMaxLocalTolerance, true, "rad/s");
  validate_planning_threshold(planning_threshold, "PiecewiseConstantOptions.planning_threshold");
  // Below 0.1 (not 1): a kernel truncated at a tenth keeps at most its ten heaviest offsets, and
  // one truncated above its heaviest weight would keep nothing.
  detail::require_in(planning_kernel_threshold, "PiecewiseConstantOptions.planning_kernel_threshold", 0.0,
                     true, 0.1, false);
  if (planning_cell_factor < 1 || planning_cell_factor > kMaxPlanningCellFactor)
    throw ParameterError("PiecewiseConstantOptions.planning_cell_factor",
                         "must be an integer in [1, " + std::to_string(kMaxPlanningCellFactor) + "]");
  if (local != LocalOptimizer::gradient && local != LocalOptimizer::bobyqa)
    throw ParameterError("PiecewiseConstantOptions.local", "must be gradient or bobyqa");
  detail::require_integer_in(threads, "PiecewiseConstantOptions.threads", 0, kMaxThreads);
  budget.validate();
}

}  // namespace castaway
