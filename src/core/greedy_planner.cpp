#include <algorithm>
#include <cmath>

#include "castaway/core/planner.hpp"
#include "castaway/core/termination.hpp"

namespace castaway {

GreedyPlanner::GreedyPlanner(GreedyOptions options)
    : options_(options), planning_tables_(options.planning_threshold) {
  options_.validate();
}

void GreedyPlanner::reset() {
  workspace_ = RolloutWorkspace{};
  planning_tables_.clear();
}

PlanningWork GreedyPlanner::work(const PlanningShape& shape) const {
  // The coarse samples, then the golden section down to the tolerance from the bracket around the
  // best sample, two evaluations a step at most; each scores one window on the prediction.
  const double bracket = 4.0 * shape.max_turn_rate / std::max(1, options_.coarse_samples - 1);
  const double steps =
      std::clamp(std::ceil(std::log(bracket / options_.turn_rate_tolerance) / std::log(1.618)), 0.0,
                 static_cast<double>(GreedyOptions::kMaxRefinementSteps));
  double evaluations = options_.coarse_samples + 2.0 * steps;
  if (options_.budget.max_evaluations > 0)
    evaluations = std::min(evaluations, 1.0 * options_.budget.max_evaluations);
  PlanningWork w;
  w.window_cells_per_scan = evaluations * shape.window_cells;
  return w;
}

Plan GreedyPlanner::plan(const PlanningProblem& problem) {
  const Termination done = Termination::of(options_.budget, problem.stop);  // its clock times the plan
  const SearcherState& me = problem.only_searcher(name());
  const Belief* predicted = &problem.belief;  // a stationary target's prediction is itself
  if (!problem.motion.is_stationary()) {
    if (problem.predicted != nullptr) {
      predicted = problem.predicted;  // the caller's (the filter's)
    } else {
      // One prediction shared by every candidate turn rate.
      workspace_.scratch = problem.belief;
      workspace_.motion.predict(problem.motion, workspace_.scratch, problem.time, problem.dt);
      predicted = &workspace_.scratch;
    }
  }
  const DetectionTable& table = planning_tables_.of(me.detection);
  const double total = predicted->total_mass();
  const double u_max = me.vehicle.max_turn_rate;
  Plan plan;
  auto out_of_budget = [&] { return done.reached(plan.evaluations); };
  // 1 − q_{k+1} for turn rate u: maximising it is minimising q, Sect. 3.2.
  auto detected = [&](double u) {
    ++plan.evaluations;
    const Pose next = advance(me.pose, u, me.vehicle.speed, problem.dt);
    return table.detected_mass(predicted->grid(), predicted->cell_mass(), next.x, next.y);
  };

  const int n = options_.coarse_samples;
  const double spacing = 2.0 * u_max / (n - 1);
  double best_u = 0.0, best = -1.0;
  int best_k = -1;
  for (int k = 0; k < n; ++k) {
    const double u = -u_max + k * spacing;
    const double v = detected(u);
    // Ties (e.g. no mass within reach) go to the gentlest turn.
    if (v > best || (v == best && std::abs(u) < std::abs(best_u))) {
      best = v;
      best_u = u;
      best_k = k;
    }
    if (out_of_budget() && k + 1 < n) {
      plan.status = PlanStatus::budget_exhausted;
      break;
    }
  }

  if (plan.status == PlanStatus::converged && best > 0.0) {
    // Golden-section refinement in the bracket around the best sample.
    constexpr double inv_phi = 0.6180339887498949;
    double a = std::max(-u_max, -u_max + (best_k - 1) * spacing);
    double b = std::min(u_max, -u_max + (best_k + 1) * spacing);
    double c = b - inv_phi * (b - a), d = a + inv_phi * (b - a);
    double fc = detected(c), fd = detected(d);
    // Bounded by a count as well: a bracket cannot shrink below one ulp of u, which exceeds a tiny
    // tolerance (or any, for a huge u_max).
    for (int step = 0; step < GreedyOptions::kMaxRefinementSteps && b - a > options_.turn_rate_tolerance;
         ++step) {
      if (out_of_budget()) {
        plan.status = PlanStatus::budget_exhausted;
        break;
      }
      if (fc > fd) {
        b = d;
        d = c;
        fd = fc;
        c = b - inv_phi * (b - a);
        fc = detected(c);
      } else {
        a = c;
        c = d;
        fc = fd;
        d = a + inv_phi * (b - a);
        fd = detected(d);
      }
    }
    const double u = fc > fd ? c : d;
    const double v = std::max(fc, fd);
    if (v > best) {
      best = v;
      best_u = u;
    }
  }
  plan.controls = {{best_u}};
  plan.utility = total > 0.0 ? best / total : 0.0;
  plan.compute_seconds = done.elapsed();
  return plan;
}

}  // namespace castaway
