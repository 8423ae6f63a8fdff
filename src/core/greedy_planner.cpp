#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "castaway/core/planner.hpp"
#include "castaway/core/termination.hpp"
#include "separation.hpp"

namespace castaway {

std::string to_string(TeamChoice choice) {
  switch (choice) {
    case TeamChoice::joint:
      return "joint";
    case TeamChoice::sequential:
      return "sequential";
    case TeamChoice::uncoordinated:
      return "uncoordinated";
  }
  return "unknown";
}

GreedyPlanner::GreedyPlanner(GreedyOptions options)
    : options_(options), planning_tables_(options.planning_threshold) {
  options_.validate();
}

std::string GreedyPlanner::name() const {
  return options_.team == TeamChoice::joint ? "greedy" : "greedy(" + to_string(options_.team) + ")";
}

void GreedyPlanner::reset() {
  workspace_ = RolloutWorkspace{};
  planning_tables_.clear();
  residual_ = Belief{};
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

namespace {

//! The best turn rate found for one searcher, and what it scores.
struct Choice {
  double u = 0.0;
  double value = -1.0;  //!< mass detected; below 0 where it breaks the separation
  bool exhausted = false;
};

Choice refine(const std::function<double(double)>& score, Choice c, double a, double b,
              const GreedyOptions& options, const std::function<bool()>& out_of_budget);

//! Maximises `score(u)` over [−u_max, u_max]: the coarse samples, then golden-section refinement
//! in the bracket around the best. Ties (e.g. no mass within reach) go to the gentlest turn.
Choice maximise(const std::function<double(double)>& score, double u_max, const GreedyOptions& options,
                const std::function<bool()>& out_of_budget) {
  Choice c;
  const int n = options.coarse_samples;
  const double spacing = 2.0 * u_max / (n - 1);
  int best_k = -1;
  for (int k = 0; k < n; ++k) {
    const double u = -u_max + k * spacing;
    const double v = score(u);
    if (v > c.value || (v == c.value && std::abs(u) < std::abs(c.u))) {
      c.value = v;
      c.u = u;
      best_k = k;
    }
    if (out_of_budget() && k + 1 < n) {
      c.exhausted = true;
      return c;
    }
  }
  if (c.value <= 0.0) return c;
  return refine(score, c, std::max(-u_max, -u_max + (best_k - 1) * spacing),
                std::min(u_max, -u_max + (best_k + 1) * spacing), options, out_of_budget);
}

//! Golden-section refinement of `c` in the bracket [a, b]: the better of `c` and the best found.
Choice refine(const std::function<double(double)>& score, Choice c, double a, double b,
              const GreedyOptions& options, const std::function<bool()>& out_of_budget) {
  constexpr double inv_phi = 0.6180339887498949;
  double x1 = b - inv_phi * (b - a), x2 = a + inv_phi * (b - a);
  double f1 = score(x1), f2 = score(x2);
  // Bounded by a count as well: a bracket cannot shrink below one ulp of u, which exceeds a tiny
  // tolerance (or any, for a huge u_max).
  for (int step = 0; step < GreedyOptions::kMaxRefinementSteps && b - a > options.turn_rate_tolerance;
       ++step) {
    if (out_of_budget()) {
      c.exhausted = true;
      break;
    }
    if (f1 > f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - inv_phi * (b - a);
      f1 = score(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + inv_phi * (b - a);
      f2 = score(x2);
    }
  }
  const double u = f1 > f2 ? x1 : x2;
  const double v = std::max(f1, f2);
  if (v > c.value) {
    c.value = v;
    c.u = u;
  }
  return c;
}

//! The turn rate that points `pose` at (x, y) within one step, as far as the turn rate allows.
double steer_towards(const Pose& pose, double x, double y, double u_max, double dt) {
  const double wanted = std::atan2(y - pose.y, x - pose.x);
  const double error = std::remainder(wanted - pose.heading, 2.0 * std::numbers::pi);
  return std::clamp(error / dt, -u_max, u_max);
}

//! The transit rule: the turn rate towards the block of `belief` (blocks about a window wide) with
//! the most mass per metre of flight, mass / (distance + window radius), among the blocks within
//! `reach` [m]; straight on when there is none.
double towards_mass(const Belief& belief, const Pose& pose, double window_radius, double reach, double u_max,
                    double dt) {
  const Grid& g = belief.grid();
  const int factor = static_cast<int>(std::clamp(std::round(window_radius / g.cell_size), 1.0, 64.0));
  const Belief blocks = belief.coarsened(factor);
  const Grid& b = blocks.grid();
  const auto& mass = blocks.cell_mass();
  double best = 0.0, x = pose.x, y = pose.y;
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i) {
      const double m = mass[b.index(i, j)];
      if (!(m > 0.0)) continue;
      const double d = std::hypot(b.center_x(i) - pose.x, b.center_y(j) - pose.y);
      if (d > reach) continue;
      const double w = m / (d + window_radius);
      if (w > best) {
        best = w;
        x = b.center_x(i);
        y = b.center_y(j);
      }
    }
  if (!(best > 0.0)) return 0.0;
  return steer_towards(pose, x, y, u_max, dt);
}

}  // namespace

using detail::Other;
using detail::separation_horizon;
using detail::shortfall;

Plan GreedyPlanner::plan(const PlanningProblem& problem) {
  const Termination done = Termination::of(options_.budget, problem.stop);  // its clock times the plan
  const auto& team = problem.team;
  if (team.empty()) throw std::invalid_argument("planner " + name() + ": a team without searchers");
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
  const double total = predicted->total_mass();
  const double dt = problem.dt;
  Plan plan;
  plan.controls.assign(team.size(), std::vector<double>(1, 0.0));
  auto out_of_budget = [&] { return done.reached(plan.evaluations); };

  const std::size_t n = team.size();
  std::vector<bool> flies(n);
  for (std::size_t s = 0; s < n; ++s) {
    flies[s] = team[s].flies(problem.time, dt);
    if (team[s].role != SearcherRole::planned) plan.controls[s] = {team[s].assumed_command(0)};
  }
  std::vector<std::size_t> planned;
  for (std::size_t s = 0; s < n; ++s)
    if (team[s].role == SearcherRole::planned && flies[s]) planned.push_back(s);
  // Whose scans count: the planned and those whose plans are known.
  std::vector<std::size_t> counted;
  for (std::size_t s = 0; s < n; ++s)
    if (flies[s] && team[s].role != SearcherRole::apart_only) counted.push_back(s);
  const auto next_pose = [&](std::size_t s, double u) {
    return advance(team[s].pose, u, team[s].vehicle.speed, dt);
  };

  // A team of one, or one planned searcher with nothing else to count: the paper's greedy, scored
  // on the prediction itself (and exactly as it always was for a team of one).
  const bool alone = counted.size() == 1 && planned.size() == 1;
  const bool separate = problem.separation > 0.0 && n > 1;
  const int sep_horizon = separate ? separation_horizon(team, dt) : 0;

  // Each searcher's turn rate: chosen by the planner, or the one it is assumed to fly.
  std::vector<double> chosen(n, 0.0);
  for (std::size_t s = 0; s < n; ++s) chosen[s] = plan.controls[s].front();
  // Searcher s's candidates scored on `on`: the mass it would detect, or below zero by the share of
  // the separation a candidate breaks, the others holding their turn rates as they are while s
  // chooses (shortfall passes over those too far to meet).
  // The no-fly rule of each planned searcher: a command it does not admit scores below every
  // other, the worse the violation the lower (in (−4, −3)).
  std::vector<NoFlyGuard> guards(problem.no_fly.empty() ? 0 : n);
  for (std::size_t s : planned)
    if (!guards.empty()) guards[s] = problem.guard(s);
  const auto score_for = [&](std::size_t s, const Belief& on) {
    const DetectionTable& table = planning_tables_.of(team[s].detection);
    std::vector<Other> others;
    if (separate)
      for (std::size_t o = 0; o < n; ++o)
        if (o != s && flies[o]) others.push_back({team[o].pose, chosen[o], team[o].vehicle.speed});
    return [&, s, &table = table, others = std::move(others)](double u) {
      ++plan.evaluations;
      const Pose next = next_pose(s, u);
      if (!guards.empty() && !guards[s].empty()) {
        const double v = guards[s].violation(team[s].pose, u, dt);
        if (v > 0.0) return -3.0 - v / (1.0 + v);
      }
      if (!others.empty()) {
        const double miss =
            shortfall(team[s].pose, u, team[s].vehicle.speed, others, problem.separation, sep_horizon, dt);
        if (miss > 0.0) return -1.0 - miss / problem.separation;
      }
      return table.detected_mass(on.grid(), on.cell_mass(), next.x, next.y);
    };
  };
  const auto choose = [&](std::size_t s, const Belief& on) {
    Choice c = maximise(score_for(s, on), team[s].vehicle.max_turn_rate, options_, out_of_budget);
    if (c.exhausted) plan.status = PlanStatus::budget_exhausted;
    // Nothing in reach: head for the mass (when the separation allows it).
    if (!c.exhausted && c.value >= 0.0 && c.value <= GreedyOptions::kTransitMass * total) {
      const double reach = team[s].vehicle.speed * dt * std::max(1, problem.steps_remaining);
      const double u = towards_mass(on, team[s].pose, planning_tables_.of(team[s].detection).window_radius(),
                                    reach, team[s].vehicle.max_turn_rate, dt);
      if (score_for(s, on)(u) >= 0.0) c.u = u;
    }
    return c;
  };

  if (alone) {
    const std::size_t s = planned.front();
    const Choice c = choose(s, *predicted);
    plan.controls[s] = {c.u};
    plan.utility = total > 0.0 && c.value > 0.0 ? c.value / total : 0.0;
    plan.compute_seconds = done.elapsed();
    return plan;
  }

  // The residual: the prediction after the counted scans chosen so far (the known plans first).
  Belief& residual = residual_;
  residual = *predicted;
  auto& r = residual.cell_mass();
  const auto& a = predicted->cell_mass();
  double detected = 0.0;  // the prediction's mass less the residual's, kept as scans go in and out
  const auto apply = [&](std::size_t s) {
    const Pose p = next_pose(s, chosen[s]);
    detected += planning_tables_.of(team[s].detection).apply_no_detection(residual.grid(), r, p.x, p.y);
  };
  for (std::size_t s : counted)
    if (team[s].role == SearcherRole::known_plan) apply(s);

  // When each planned searcher last chose, and when its choice last changed: a searcher need
  // choose again only when a searcher near it has changed its choice since.
  std::vector<long> chose_at(n, 0), changed_at(n, 0);
  long clock = 0;
  if (options_.team == TeamChoice::uncoordinated) {
    // Each as if alone on the shared belief (with the known plans applied).
    const Belief shared = residual;
    for (std::size_t s : planned) chosen[s] = choose(s, shared).u;
    for (std::size_t s : planned) apply(s);
  } else {
    for (std::size_t s : planned) {
      chosen[s] = choose(s, residual).u;
      apply(s);
      chose_at[s] = changed_at[s] = ++clock;
    }
  }

  if (options_.team == TeamChoice::joint && planned.size() > 1) {
    // Coordinate ascent: re-choose each searcher given all the others. Its own scan is taken out
    // of the residual over its window (rebuild_without), it chooses again, and its new scan goes
    // back in. Searchers whose windows cannot meet another's this step are already at their joint
    // optimum and are skipped.
    const auto reach_of = [&](std::size_t s) {
      return planning_tables_.of(team[s].detection).window_radius() + team[s].vehicle.speed * dt;
    };
    // Whether s moved in its last refinement (its optimum may lie further on), or a planned searcher
    // whose windows can meet s's has changed its choice since s chose.
    std::vector<bool> moved(n, false);
    const auto must_choose_again = [&](std::size_t s) {
      if (moved[s]) return true;
      for (std::size_t o : planned)
        if (o != s && changed_at[o] > chose_at[s] &&
            std::hypot(team[s].pose.x - team[o].pose.x, team[s].pose.y - team[o].pose.y) <
                reach_of(s) + reach_of(o))
          return true;
      return false;
    };
    const Grid& g = residual.grid();
    // Below this no-detection likelihood a division would lose the cell's precision.
    constexpr double kDivisible = 1e-3;
    const auto rebuild_without = [&](std::size_t s) {
      const Pose p = next_pose(s, chosen[s]);
      // The others whose windows meet s's: only they change its cells.
      const double radius = planning_tables_.of(team[s].detection).window_radius();
      std::vector<std::pair<const DetectionTable*, Pose>> rest;
      for (std::size_t o : counted) {
        if (o == s) continue;
        const DetectionTable& table = planning_tables_.of(team[o].detection);
        const Pose q = next_pose(o, chosen[o]);
        if (std::hypot(q.x - p.x, q.y - p.y) < radius + table.window_radius()) rest.emplace_back(&table, q);
      }
      // Its factor divided out where it leaves enough to divide by (the same likelihood the scan
      // applied, cell by cell); elsewhere the cell rebuilt from the prediction and the others'.
      planning_tables_.of(team[s].detection)
          .for_each_cell_in_window(g, p.x, p.y, [&](std::size_t c, double pd) {
            double m = 0.0;
            if (1.0 - pd > kDivisible) {
              m = r[c] / (1.0 - pd);
            } else {
              const double x = g.center_x(static_cast<int>(c % g.nx)),
                           y = g.center_y(static_cast<int>(c / g.nx));
              m = a[c];
              for (const auto& [table, q] : rest)
                m *= 1.0 - table->detection_probability_sq((x - q.x) * (x - q.x) + (y - q.y) * (y - q.y));
            }
            detected -= m - r[c];
            r[c] = m;
          });
    };
    for (int round = 0; round < GreedyOptions::kMaxAscentRounds && plan.status == PlanStatus::converged;
         ++round) {
      bool changed = false;
      for (std::size_t s : planned) {
        if (!must_choose_again(s)) continue;
        rebuild_without(s);
        // Given the others, the golden section about its own choice, half a coarse spacing each
        // side (its sequential choice was already the best of the whole range given those before
        // it); a searcher still moving refines again in the next round.
        const double before = chosen[s];
        const double u_max = team[s].vehicle.max_turn_rate;
        const double spacing = u_max / (options_.coarse_samples - 1);
        const auto score = score_for(s, residual);
        Choice here;
        here.u = before;
        here.value = score(before);
        Choice c = refine(score, here, std::max(-u_max, before - spacing), std::min(u_max, before + spacing),
                          options_, out_of_budget);
        // At the edge of the bracket its optimum lies further away: the whole range again.
        if (!c.exhausted && std::abs(c.u - before) > 0.9 * spacing && std::abs(c.u) < u_max) {
          const Choice wide = choose(s, residual);
          if (wide.value > c.value) c = wide;
        }
        if (c.exhausted) plan.status = PlanStatus::budget_exhausted;
        chosen[s] = c.u;
        apply(s);
        chose_at[s] = ++clock;
        moved[s] = std::abs(chosen[s] - before) > options_.turn_rate_tolerance;
        if (moved[s]) {
          changed_at[s] = clock;
          changed = true;
        }
      }
      if (!changed) break;
    }
  }
  for (std::size_t s : planned) plan.controls[s] = {chosen[s]};
  plan.utility = total > 0.0 ? std::max(0.0, detected) / total : 0.0;
  plan.compute_seconds = done.elapsed();
  return plan;
}

}  // namespace castaway
