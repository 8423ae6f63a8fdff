// The adjoint of the stationary target's rollout (rollout_gradient.hpp) against central finite
// differences, and the piecewise-constant planner's parallel starts against one thread.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "castaway/core/planner.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/rollout_gradient.hpp"

namespace castaway {
namespace {

struct StaticSearch {
  Grid grid = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  Belief prior = make_prior_belief(grid, GaussianPrior{});
  StationaryTarget motion;
  //! Neglected below 1e-9: a cell leaving the window drops by less than 1e-9 of its mass, so a
  //! central difference across the edge is off by at most ~1e-13 / 2h (a planning table's 1e-3
  //! would make it off by ~1e-7 / 2h, more than the gradient at h = 1e-6).
  DetectionTable table = DetectionTable(RadarSensor{}, 1e-9);
  VehicleParameters vehicle;
};

//! A random plan of `steps` turn rates, held `hold` steps each, within ±u_max.
std::vector<double> random_plan(std::mt19937_64& rng, int steps, int hold, double u_max) {
  std::uniform_real_distribution<double> u(-u_max, u_max);
  std::vector<double> plan(steps);
  for (int n = 0; n < steps; ++n) plan[n] = n % hold == 0 ? u(rng) : plan[n - 1];
  return plan;
}

TEST(RolloutGradient, SincDerivativeIsContinuousAtTheSeriesSwitch) {
  for (double a : {1e-2, -1e-2, 0.3, 2.0}) {
    const double h = 1e-6;
    EXPECT_NEAR(sinc_derivative(a), (sinc(a + h) - sinc(a - h)) / (2 * h), 1e-9) << a;
  }
  // Both sides agree to the cancellation's ~1e-12 of the value.
  EXPECT_NEAR(sinc_derivative(std::nextafter(1e-2, 0.0)), sinc_derivative(1e-2), 1e-14);
  EXPECT_EQ(sinc_derivative(0.0), 0.0);
}

TEST(RolloutGradient, AdvanceJacobianMatchesFiniteDifferences) {
  const double v = 50.0, dt = 1.0, h = 1e-6;
  for (double u : {0.0, 1e-7, -3e-3, 0.4, -1.1607})
    for (double heading : {0.0, 1.0, -2.5}) {
      const AdvanceJacobian j = advance_jacobian(heading, u, v, dt);
      const Pose up = advance({0, 0, heading}, u + h, v, dt), um = advance({0, 0, heading}, u - h, v, dt);
      const Pose hp = advance({0, 0, heading + h}, u, v, dt), hm = advance({0, 0, heading - h}, u, v, dt);
      EXPECT_NEAR(j.dx_dturn, (up.x - um.x) / (2 * h), 1e-6) << u << " " << heading;
      EXPECT_NEAR(j.dy_dturn, (up.y - um.y) / (2 * h), 1e-6) << u << " " << heading;
      EXPECT_NEAR(j.dx_dheading, (hp.x - hm.x) / (2 * h), 1e-6) << u << " " << heading;
      EXPECT_NEAR(j.dy_dheading, (hp.y - hm.y) / (2 * h), 1e-6) << u << " " << heading;
    }
}

// The forward pass reads the window a run of cells at a time and the slopes a run at a time: the
// same cells, likelihoods and slopes, bit for bit, as the cell-by-cell loops (inside, at and beyond
// the window's edge, and for a window cut by the grid's edge).
TEST(RolloutGradient, RunsAndSlopesGiveTheCellLoopsBits) {
  const StaticSearch s;
  for (const DetectionTable& table : {s.table, s.table.truncated(1e-3)}) {
    for (const auto& [x, y] : {std::pair{10.0, -37.0}, std::pair{-1990.0, 1500.0}}) {
      std::vector<std::pair<std::size_t, double>> cells, runs;
      table.for_each_cell_in_window(s.grid, x, y, [&](std::size_t c, double p) { cells.emplace_back(c, p); });
      table.for_each_run_in_window(
          s.grid, x, y, [](int, int, int) {},
          [&](std::size_t first, int count, const double* p) {
            for (int q = 0; q < count; ++q) runs.emplace_back(first + static_cast<std::size_t>(q), p[q]);
          });
      ASSERT_FALSE(cells.empty());
      EXPECT_EQ(cells, runs) << x << " " << y;
    }
    const double r = table.window_radius();
    std::vector<double> r2;
    for (double f : {0.0, 0.1, 0.5, 0.999, 1.0, 1.001, 2.0}) r2.push_back(f * f * r * r);
    r2.push_back(std::nextafter(r * r, 0.0));
    std::vector<double> slopes(r2.size(), -1.0);
    table.detection_slopes_sq(r2.data(), static_cast<int>(r2.size()), slopes.data());
    for (std::size_t q = 0; q < r2.size(); ++q)
      EXPECT_EQ(slopes[q], table.detection_slope_sq(r2[q])) << r2[q];
  }
}

//! Central differences of the utility in each turn rate against the adjoint, for several random
//! plans of a team (two searchers, the second launched late) and both objectives. The tabulated
//! likelihood is piecewise linear in r² (a difference across a node is off by O(h)) and drops to
//! zero at the window's edge (see StaticSearch::table): the tolerance is relative to the
//! gradient's size, as Ceres' GradientChecker's.
TEST(RolloutGradient, MatchesCentralDifferencesForBothObjectives) {
  const StaticSearch p;
  const std::vector<RolloutSearcher> team{{&p.table, 50.0, {-900, -900, 0.0}},
                                          {&p.table, 40.0, {300, -700, 2.0}, 15.0}};
  StaticRolloutGradient adjoint(p.prior, team, 0.0, 1.0);
  RolloutWorkspace workspace;
  std::mt19937_64 rng(7);
  const int steps = 60, hold = 10;
  for (Objective objective : {Objective::detection_probability, Objective::mean_time_to_detection})
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<std::vector<double>> u{random_plan(rng, steps, hold, p.vehicle.max_turn_rate),
                                         random_plan(rng, steps, hold, p.vehicle.max_turn_rate)};
      const auto views = [&] { return std::vector<std::span<const double>>{u[0], u[1]}; };
      const RolloutOutcome out = adjoint.evaluate(views(), objective);
      const RolloutOutcome reference = rollout(p.prior, p.motion, team, views(), 0.0, 1.0, workspace);
      EXPECT_NEAR(out.detection_probability, reference.detection_probability, 1e-12);
      EXPECT_NEAR(out.expected_undetected_time, reference.expected_undetected_time, 1e-9);
      std::vector<std::vector<double>> grad(2, std::vector<double>(steps));
      for (std::size_t s = 0; s < 2; ++s) adjoint.turn_rate_gradient(s, u[s], grad[s]);
      double largest = 0.0;
      for (const auto& g : grad)
        for (double v : g) largest = std::max(largest, std::abs(v));
      ASSERT_GT(largest, 0.0);
      const double h = 1e-6;
      int checked = 0;
      for (std::size_t s = 0; s < 2; ++s)
        for (int n = 0; n < steps; n += 3) {
          const double keep = u[s][n];
          u[s][n] = keep + h;
          const double up =
              utility(objective, rollout(p.prior, p.motion, team, views(), 0.0, 1.0, workspace));
          u[s][n] = keep - h;
          const double down =
              utility(objective, rollout(p.prior, p.motion, team, views(), 0.0, 1.0, workspace));
          u[s][n] = keep;
          const double fd = (up - down) / (2 * h);
          EXPECT_NEAR(grad[s][n], fd, 1e-4 * largest + 1e-4 * std::abs(fd))
              << to_string(objective) << " trial " << trial << " searcher " << s << " step " << n;
          ++checked;
        }
      EXPECT_EQ(checked, 40);
      // The second searcher does not fly before its launch: no gradient there.
      for (int n = 0; n < 15; ++n) EXPECT_EQ(grad[1][n], 0.0);
    }
}

//! The starts have their budgets and random streams fixed in advance and the best is chosen by
//! value, then by start: 1, 2 and 3 threads give the same plan bit for bit, for either local stage
//! (the gradient on a stationary target; BOBYQA as on a drifting one).
TEST(PiecewiseConstantPlanner, GivesTheSamePlanOnAnyNumberOfThreads) {
  const StaticSearch p;
  const DetectionTable filter_table{RadarSensor{}};
  const SoloPlanningProblem problem(p.prior, p.motion, filter_table, p.vehicle, {-900, -900, 0.0}, 1.0, 40);
  for (LocalOptimizer local : {LocalOptimizer::gradient, LocalOptimizer::bobyqa}) {
    std::vector<Plan> plans;
    for (int threads : {1, 2, 3}) {
      PiecewiseConstantOptions o;
      o.parameters = 4;
      o.steps_per_parameter = 10;
      o.budget.max_evaluations = 800;
      o.local = local;
      o.threads = threads;
      o.seed = 3;
      PiecewiseConstantPlanner planner(o);
      plans.push_back(planner.plan(problem));
    }
    for (std::size_t t = 1; t < plans.size(); ++t) {
      EXPECT_EQ(plans[t].controls, plans[0].controls) << to_string(local) << ", " << t + 1 << " threads";
      EXPECT_EQ(plans[t].utility, plans[0].utility) << to_string(local);
      EXPECT_EQ(plans[t].evaluations, plans[0].evaluations) << to_string(local);
    }
    EXPECT_GT(plans[0].utility, 0.0);
    EXPECT_LE(plans[0].evaluations, 800);
  }
}

//! The gradient stage refines to a local optimum: no turn rate of its plan, moved by 1 % of u_max
//! either way (within the bounds), scores better than the plan by more than rounding, on the
//! planning table the rollouts use.
TEST(PiecewiseConstantPlanner, GradientPlanIsALocalOptimum) {
  const StaticSearch p;
  const DetectionTable filter_table{RadarSensor{}};
  const SoloPlanningProblem problem(p.prior, p.motion, filter_table, p.vehicle, {-900, -900, 0.0}, 1.0, 60);
  PiecewiseConstantOptions o;
  o.parameters = 6;
  o.steps_per_parameter = 10;
  o.budget.max_evaluations = 1500;
  o.threads = 1;
  PiecewiseConstantPlanner planner(o);
  const Plan plan = planner.plan(problem);
  const DetectionTable planning = filter_table.truncated(o.planning_threshold);
  RolloutWorkspace workspace;
  const auto score = [&](const std::vector<double>& u) {
    return rollout(p.prior, p.motion, planning, p.vehicle, {-900, -900, 0.0}, u, 1.0, workspace)
        .detection_probability;
  };
  const std::vector<double>& u = plan.controls[0];
  EXPECT_NEAR(score(u), plan.utility, 1e-12);
  const double u_max = p.vehicle.max_turn_rate;
  for (int b = 0; b < o.parameters; ++b)
    for (double step : {-0.01 * u_max, 0.01 * u_max}) {
      std::vector<double> moved = u;
      for (int i = b * 10; i < (b + 1) * 10; ++i) moved[i] = std::clamp(moved[i] + step, -u_max, u_max);
      EXPECT_LE(score(moved), plan.utility + 1e-9) << "block " << b << " moved by " << step;
    }
}

}  // namespace
}  // namespace castaway
