#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "castaway/core/mission.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"

using namespace castaway;

namespace {

struct Paper {
  Grid grid = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  Belief prior = make_prior_belief(grid, GaussianPrior{});
  std::shared_ptr<const StationaryTarget> motion = std::make_shared<StationaryTarget>();
  std::shared_ptr<const DetectionTable> table = std::make_shared<DetectionTable>(RadarSensor{});
  VehicleParameters vehicle;
  Pose start{-900.0, -900.0, 0.0};
  SoloPlanningProblem problem(int steps, std::vector<double> previous = {}) const {
    return SoloPlanningProblem(prior, *motion, *table, vehicle, start, 1.0, steps, std::move(previous));
  }
};

//! 1 − q for one step with turn rate u, scored as greedy scores it (its planning window).
double one_step_detection(const Paper& p, const Pose& from, double u) {
  static const DetectionTable planning = p.table->truncated(GreedyOptions{}.planning_threshold);
  const Pose next = advance(from, u, p.vehicle.speed, 1.0);
  return planning.detected_mass(p.grid, p.prior.cell_mass(), next.x, next.y);
}

}  // namespace

TEST(GreedyPlanner, FindsTheBestTurnRateOfADenseScan) {
  const Paper p;
  for (const Pose from :
       {Pose{-900, -900, 0.0}, Pose{-300, 200, 2.0}, Pose{100, -50, -1.0}, Pose{600, 600, 3.0}}) {
    GreedyPlanner greedy;
    auto problem = p.problem(10);
    problem.state.pose = from;
    const Plan plan = greedy.plan(problem);
    ASSERT_EQ(plan.controls[0].size(), 1u);
    const double u = plan.controls[0][0];
    EXPECT_LE(std::abs(u), p.vehicle.max_turn_rate);
    double dense_best = 0.0;
    for (int k = 0; k <= 2000; ++k)
      dense_best = std::max(
          dense_best,
          one_step_detection(p, from, -p.vehicle.max_turn_rate + k * p.vehicle.max_turn_rate / 1000.0));
    EXPECT_GE(one_step_detection(p, from, u), dense_best * (1.0 - 1e-6))
        << "from " << from.x << ", " << from.y;
    EXPECT_NEAR(plan.utility, one_step_detection(p, from, u), 1e-12);
  }
}

TEST(GreedyPlanner, RespectsItsEvaluationBudget) {
  const Paper p;
  GreedyOptions o;
  o.budget.max_evaluations = 5;
  GreedyPlanner greedy(o);
  const Plan plan = greedy.plan(p.problem(10));
  EXPECT_LE(plan.evaluations, 5);
  EXPECT_EQ(plan.status, PlanStatus::budget_exhausted);
  EXPECT_EQ(plan.controls[0].size(), 1u);
}

TEST(PiecewiseConstantPlanner, PlanIsPiecewiseConstantWithinLimitsAndReproducible) {
  const Paper p;
  PiecewiseConstantOptions o;
  o.parameters = 4;
  o.steps_per_parameter = 10;
  o.budget.max_evaluations = 600;
  PiecewiseConstantPlanner a(o), b(o);
  const Plan pa = a.plan(p.problem(300)), pb = b.plan(p.problem(300));
  ASSERT_EQ(pa.controls[0].size(), 40u);
  EXPECT_EQ(pa.controls[0], pb.controls[0]);  // same seed, same plan
  EXPECT_LE(pa.evaluations, 600);
  for (std::size_t k = 0; k < pa.controls[0].size(); ++k) {
    EXPECT_LE(std::abs(pa.controls[0][k]), p.vehicle.max_turn_rate);
    if (k % 10 != 0) {
      EXPECT_EQ(pa.controls[0][k], pa.controls[0][k - 1]);
    }
  }
  // The reported utility is the rollout of the returned plan (with the planner's own window).
  RolloutWorkspace w;
  const DetectionTable planning = p.table->truncated(o.planning_threshold);
  const auto out = rollout(p.prior, *p.motion, planning, p.vehicle, p.start, pa.controls[0], 1.0, w);
  EXPECT_NEAR(out.detection_probability, pa.utility, 1e-12);
}

TEST(PiecewiseConstantPlanner, IsAtLeastAsGoodAsGreedyAndStraight) {
  const Paper p;
  PiecewiseConstantOptions o;
  o.parameters = 6;
  o.steps_per_parameter = 10;
  o.budget.max_evaluations = 1500;
  PiecewiseConstantPlanner planner(o);
  const Plan plan = planner.plan(p.problem(60));
  const DetectionTable planning = p.table->truncated(o.planning_threshold);
  RolloutWorkspace w;
  // Greedy over the same 60 s, flown on its own copy.
  std::vector<double> greedy_u;
  {
    Belief b = p.prior;
    Pose pose = p.start;
    GreedyPlanner greedy;
    for (int k = 0; k < 60; ++k) {
      const SoloPlanningProblem step(b, *p.motion, *p.table, p.vehicle, pose, 1.0, 60 - k);
      greedy_u.push_back(greedy.plan(step).controls[0][0]);
      pose = advance(pose, greedy_u.back(), p.vehicle.speed, 1.0);
      p.table->apply_no_detection(p.grid, b.cell_mass(), pose.x, pose.y);
    }
  }
  const double greedy_j =
      rollout(p.prior, *p.motion, planning, p.vehicle, p.start, greedy_u, 1.0, w).detection_probability;
  const double straight_j =
      rollout(p.prior, *p.motion, planning, p.vehicle, p.start, std::vector<double>(60, 0.0), 1.0, w)
          .detection_probability;
  EXPECT_GE(plan.utility, straight_j);
  EXPECT_GE(plan.utility, greedy_j * 0.995);  // the greedy seed is block-averaged, hence not exact
}

TEST(PiecewiseConstantPlanner, MeanTimeObjectiveShortensTheExpectedSearch) {
  const Paper p;
  PiecewiseConstantOptions o;
  o.parameters = 4;
  o.steps_per_parameter = 15;
  o.objective = Objective::mean_time_to_detection;
  o.budget.max_evaluations = 800;
  PiecewiseConstantPlanner planner(o);
  const Plan plan = planner.plan(p.problem(60));
  const DetectionTable planning = p.table->truncated(o.planning_threshold);
  RolloutWorkspace w;
  const auto chosen = rollout(p.prior, *p.motion, planning, p.vehicle, p.start, plan.controls[0], 1.0, w);
  const auto straight =
      rollout(p.prior, *p.motion, planning, p.vehicle, p.start, std::vector<double>(60, 0.0), 1.0, w);
  EXPECT_NEAR(plan.utility, -chosen.expected_undetected_time, 1e-9);
  EXPECT_LT(chosen.expected_undetected_time, straight.expected_undetected_time);
  // E[min(T, N)] = Σ_{i<N} Q_i lies between the horizon discounted by the detection and N.
  EXPECT_LE(chosen.expected_undetected_time, 60.0);
  EXPECT_GE(chosen.expected_undetected_time, 60.0 * (1.0 - chosen.detection_probability));
}

TEST(PiecewiseConstantPlanner, RecedingHorizonReplansOnSchedule) {
  const Paper p;
  PiecewiseConstantOptions o;
  o.parameters = 3;
  o.steps_per_parameter = 10;
  o.replan_period = 10;
  o.budget.max_evaluations = 200;
  PiecewiseConstantPlanner planner(o);
  MissionOptions m;
  m.duration = 60.0;
  const auto r =
      run_mission(SearchProblem{p.prior, p.motion, {make_searcher(p.vehicle, p.table, p.start)}, m}, planner);
  EXPECT_EQ(r.plans, 6);
  EXPECT_EQ(r.steps.size(), 60u);
  EXPECT_LE(r.evaluations, 6 * 200);
  for (std::size_t k = 1; k < r.track().turn_rates.size(); ++k)
    if (k % 10 != 0) {
      EXPECT_EQ(r.track().turn_rates[k], r.track().turn_rates[k - 1])
          << "command changed mid-block at step " << k;
    }
}

TEST(PiecewiseConstantPlanner, WithoutTheGreedySeedOnReplansTheFirstPlanIsUnchanged) {
  // greedy_seed_on_replan = false drops the greedy rollout only where a previous plan seeds the
  // search: the first plan is the same bits, and a warm-started plan is never worse than its warm
  // start. The paper's drift on 50 m cells, as the receding example plans it.
  Paper p;
  WindDrift drift;
  drift.direction_mean = 0.0;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  const KernelMotion motion(drift, ConvolutionMethod::automatic, true);
  PiecewiseConstantOptions o;
  o.parameters = 3;
  o.steps_per_parameter = 10;
  o.replan_period = 10;
  o.budget.max_evaluations = 80;
  o.planning_cell_factor = 2;
  o.threads = 1;
  PiecewiseConstantOptions without = o;
  without.greedy_seed_on_replan = false;
  const auto plan_of = [&](const PiecewiseConstantOptions& options, std::vector<double> previous) {
    PiecewiseConstantPlanner planner(options);
    const SoloPlanningProblem problem(p.prior, motion, *p.table, p.vehicle, p.start, 1.0, 300,
                                      std::move(previous));
    return planner.plan(problem);
  };
  const Plan first = plan_of(o, {}), first_without = plan_of(without, {});
  EXPECT_EQ(first_without.controls, first.controls);
  EXPECT_EQ(first_without.utility, first.utility);
  EXPECT_EQ(first_without.evaluations, first.evaluations);
  // A warm start that turns away from the mass: the search still improves on it.
  const std::vector<double> away(30, -0.5);
  const Plan warm = plan_of(without, away);
  const Belief coarse = p.prior.coarsened(2);
  const DetectionTable planning = p.table->truncated(o.planning_threshold);
  RolloutEngine engine(coarse, motion, planning, p.vehicle, p.start, 1.0, 30, o.planning_kernel_threshold);
  const double warm_start = engine.evaluate(away).detection_probability;
  EXPECT_GE(warm.utility, warm_start);
  EXPECT_NEAR(engine.evaluate(warm.controls[0]).detection_probability, warm.utility, 1e-12);
  EXPECT_GT(warm.utility, warm_start + 0.01);
}

TEST(PiecewiseConstantPlanner, TimeBudgetStopsTheSearch) {
  const Paper p;
  PiecewiseConstantOptions o;
  o.budget = PlanningBudget{0, 0.05};
  PiecewiseConstantPlanner planner(o);
  const Plan plan = planner.plan(p.problem(120));
  EXPECT_EQ(plan.status, PlanStatus::budget_exhausted);
  EXPECT_LT(plan.compute_seconds, 1.0);
  EXPECT_EQ(plan.controls[0].size(), 120u);
}

TEST(PlannerOptions, DefaultsAreValidAndBadValuesNamed) {
  EXPECT_NO_THROW(GreedyOptions{}.validate());
  EXPECT_NO_THROW(PiecewiseConstantOptions{}.validate());
  PiecewiseConstantOptions o;
  o.replan_period = 500;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("PiecewiseConstantOptions.replan_period"), std::string::npos);
  }
  GreedyOptions g;
  g.coarse_samples = 2;
  EXPECT_THROW(g.validate(), std::invalid_argument);
}

TEST(RolloutEngine, DriftingTargetRolloutsEqualTheFullComputation) {
  // The shared-prediction rollout must give what predicting and updating a full copy gives.
  const Grid g = Grid::centered(0.0, 0.0, 3000.0, 3000.0, 25.0);
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  WindDrift drift;
  drift.direction_mean = 0.6;
  drift.direction_sd = 0.3;
  drift.leeway = 0.4;
  const DetectionTable table(RadarSensor{}, 1e-3);
  const VehicleParameters vehicle;
  const Pose start{-900.0, -900.0, 0.3};
  std::vector<double> u(40);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = 0.4 * std::sin(0.2 * static_cast<double>(k));
  for (bool follow : {true, false}) {
    const KernelMotion motion(drift, ConvolutionMethod::automatic, follow);
    Belief b = prior;
    Pose pose = start;
    double detected = 0.0, undetected_time = 0.0, q = 1.0;
    for (double turn : u) {
      undetected_time += q;
      pose = advance(pose, turn, vehicle.speed, 1.0);
      motion.predict(b, 0.0, 1.0);
      const double p = table.apply_no_detection(b.grid(), b.cell_mass(), pose.x, pose.y);
      detected += p;
      q -= p;
    }
    RolloutEngine engine(prior, motion, table, vehicle, start, 1.0, 40);
    for (int repeat = 0; repeat < 2; ++repeat) {  // the engine's buffers are reused correctly
      const RolloutOutcome out = engine.evaluate(u);
      EXPECT_NEAR(out.detection_probability, detected, 1e-12) << "follow " << follow;
      EXPECT_NEAR(out.expected_undetected_time, undetected_time, 1e-10);
      EXPECT_NEAR(out.end_pose.x, pose.x, 1e-9);
    }
    EXPECT_GT(detected, 0.01);  // the path finds something: not a trivial comparison
  }
}

TEST(RolloutEngine, ThreeWideKernelRolloutsEqualTheFullComputationAtTheGridEdges) {
  // A drift with diffusion whose step kernel is 3 × 3 cells (the planning kernels' usual size,
  // summed in one pass per row), flown south along the west (east) edge, then along the south.
  const Grid g = Grid::centered(0.0, 0.0, 2000.0, 2000.0, 25.0);
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  const DetectionTable table(RadarSensor{}, 1e-3);
  const VehicleParameters vehicle;
  for (const double side : {-1.0, 1.0}) {
    const Pose start{980.0 * side, 900.0, -1.5707963};
    std::vector<double> u(40, 0.0);
    for (std::size_t k = 28; k < 32; ++k) u[k] = -0.39 * side;  // turn towards the middle
    for (bool follow : {true, false}) {
      const KernelMotion motion({3.0, -2.0}, {4.0, 1.0, 6.0}, ConvolutionMethod::automatic, follow);
      ASSERT_EQ(motion.kernel(1.0, g.cell_size).radius_x(), 1);
      Belief b = prior;
      Pose pose = start;
      double detected = 0.0;
      for (double turn : u) {
        pose = advance(pose, turn, vehicle.speed, 1.0);
        motion.predict(b, 0.0, 1.0);
        detected += table.apply_no_detection(b.grid(), b.cell_mass(), pose.x, pose.y);
      }
      EXPECT_LT(pose.y, -600.0);  // the path did reach the south edge
      RolloutEngine engine(prior, motion, table, vehicle, start, 1.0, 40);
      for (int repeat = 0; repeat < 2; ++repeat) {
        EXPECT_NEAR(engine.evaluate(u).detection_probability, detected, 1e-12)
            << "side " << side << ", follow " << follow;
      }
      EXPECT_GT(detected, 0.01);
    }
  }
}

TEST(RolloutEngine, PathsThatComeBackOverTheirOwnBandEqualTheFullComputation) {
  // The engine spreads the removed mass only where a later window reads it: paths that turn back
  // into the band they swept, orbit inside it, or leave the grid and return must still score what
  // predicting and updating a full copy does. The paper's drift on 50 m cells (its 3 x 3 planning
  // kernel when truncated, the whole kernel otherwise), a team of two, one of them launched late.
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 50.0);
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  WindDrift drift;
  drift.direction_mean = 0.0;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  const KernelMotion motion(drift, ConvolutionMethod::automatic, true);
  const DetectionTable table(RadarSensor{}, 1e-3);
  const VehicleParameters vehicle;
  const std::vector<RolloutSearcher> team{
      {&table, vehicle.speed, Pose{-900.0, -900.0, 0.0}},
      {&table, vehicle.speed, Pose{1900.0, 300.0, 0.0}, 12.0}};  // starts east, leaves, comes back at 12 s
  std::vector<std::vector<double>> cases{
      std::vector<double>(30, vehicle.max_turn_rate),  // an orbit of 43 m inside its own window
      std::vector<double>(30, 0.0), std::vector<double>(30, 0.0)};
  for (int n = 8; n < 30; ++n) cases[1][static_cast<std::size_t>(n)] = n < 12 ? 0.8 : 0.05;  // back west
  for (int n = 0; n < 30; ++n) cases[2][static_cast<std::size_t>(n)] = 0.3 * std::sin(0.4 * n);
  std::vector<double> back(30, 0.0);
  for (int n = 0; n < 30; ++n) back[static_cast<std::size_t>(n)] = n < 15 ? 0.0 : 0.25;
  for (double kernel_threshold : {0.0, 1e-4}) {
    if (kernel_threshold > 0.0) {
      ASSERT_EQ(motion.kernel(1.0, g.cell_size).truncated(kernel_threshold).radius_x(), 1);
    }
    MotionWorkspace workspace;
    RolloutEngine engine(prior, motion, team, 0.0, 1.0, 30, workspace, kernel_threshold);
    // The same candidates through a fresh engine with the whole kernel, one step at a time.
    for (const auto& u : cases) {
      const std::span<const double> both[] = {u, back};
      const RolloutOutcome fast = engine.evaluate(both);
      if (kernel_threshold == 0.0) {
        RolloutWorkspace scratch;
        const RolloutOutcome full = rollout(prior, motion, team, both, 0.0, 1.0, scratch);
        EXPECT_NEAR(fast.detection_probability, full.detection_probability, 1e-12);
        EXPECT_NEAR(fast.expected_undetected_time, full.expected_undetected_time, 1e-10);
        EXPECT_GT(full.detection_probability, 0.005);  // each path finds something
      }
      // Evaluated again after other candidates, the same bits (the buffers are left clean).
      EXPECT_EQ(engine.evaluate(both).detection_probability, fast.detection_probability);
    }
  }
}

TEST(RolloutEngine, CoarsePlanningGridAgreesWithTheFineGridAndRanksPathsAlike) {
  // planning_cell_factor: rollouts on 50 m cells summed from 25 m ones score a drifting target's
  // candidate paths within a few per cent of the fine grid, and in the same order.
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  const Belief fine = make_prior_belief(g, GaussianPrior{});
  const Belief coarse = fine.coarsened(2);
  WindDrift drift;  // the paper's: Beta(4, 5) on [0, 60] m/s, leeway 1
  drift.direction_mean = 0.0;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  const KernelMotion motion(drift, ConvolutionMethod::automatic, true);
  const DetectionTable table(RadarSensor{}, 1e-3);
  const VehicleParameters vehicle;
  const Pose start{-900.0, -900.0, 0.0};
  RolloutEngine on_fine(fine, motion, table, vehicle, start, 1.0, 30, 1e-4);
  RolloutEngine on_coarse(coarse, motion, table, vehicle, start, 1.0, 30, 1e-4);
  std::vector<double> fine_scores, coarse_scores;
  for (double a : {-0.3, 0.0, 0.15, 0.4})
    for (double b : {-0.5, 0.2, 0.6}) {
      std::vector<double> u(30);
      for (int k = 0; k < 30; ++k) u[k] = k < 10 ? a : k < 20 ? b : -a;
      const double jf = on_fine.evaluate(u).detection_probability;
      const double jc = on_coarse.evaluate(u).detection_probability;
      EXPECT_NEAR(jc, jf, 0.03 * jf) << "turn rates " << a << ", " << b;
      fine_scores.push_back(jf);
      coarse_scores.push_back(jc);
    }
  const auto best = [](const std::vector<double>& v) {
    return std::max_element(v.begin(), v.end()) - v.begin();
  };
  EXPECT_EQ(best(coarse_scores), best(fine_scores));
  EXPECT_GT(*std::max_element(fine_scores.begin(), fine_scores.end()), 0.05);  // paths that find mass
}

TEST(Mission, StopsBeforeTheNextScanWhenAsked) {
  const Paper p;
  std::atomic<bool> stop{false};
  GreedyPlanner greedy;
  MissionOptions m;
  m.duration = 300.0;
  m.stop = &stop;
  m.progress = [&](const MissionProgress& progress) {
    if (progress.step == 50) stop = true;
  };
  const auto r =
      run_mission(SearchProblem{p.prior, p.motion, {make_searcher(p.vehicle, p.table, p.start)}, m}, greedy);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.steps.size(), 50u);
  EXPECT_EQ(r.track().poses.size(), 51u);
}

TEST(PiecewiseConstantPlanner, ReturnsAtOnceWhenAskedToStop) {
  const Paper p;
  std::atomic<bool> stop{true};
  PiecewiseConstantPlanner planner;  // 12 × 10 s, 6000 evaluations: seconds of work
  auto problem = p.problem(120);
  problem.problem.stop = &stop;
  const Plan plan = planner.plan(problem);
  EXPECT_EQ(plan.controls[0].size(), 120u);
  EXPECT_EQ(plan.status, PlanStatus::budget_exhausted);
  EXPECT_LT(plan.compute_seconds, 0.5);
  EXPECT_LE(plan.evaluations, 2);
}

// Issue 9: every iterative refinement ends by a count, every option stays in its range.

TEST(GreedyPlanner, RefinementEndsWhenTheBracketCannotShrinkBelowTheTolerance) {
  // At u_max = 1e15 rad/s one ulp of u exceeds any tolerance: the golden section never met it and
  // the plan never ended. Now it stops after a fixed number of steps, the budget unlimited.
  Paper p;
  p.vehicle.max_turn_rate = 1e15;
  GreedyPlanner greedy;
  const Plan plan = greedy.plan(p.problem(10));
  ASSERT_EQ(plan.controls[0].size(), 1u);
  EXPECT_LE(std::abs(plan.controls[0][0]), 1e15);
  EXPECT_LE(plan.evaluations, GreedyOptions{}.coarse_samples + 2 + GreedyOptions::kMaxRefinementSteps);
  // The smallest tolerance the options allow is still met by the bracket, well within the count.
  Paper fine;
  fine.vehicle.max_turn_rate = VehicleParameters::kMaxTurnRate;
  GreedyOptions o;
  o.turn_rate_tolerance = GreedyOptions::kMinTurnRateTolerance;
  GreedyPlanner precise(o);
  const Plan refined = precise.plan(fine.problem(10));
  EXPECT_LT(refined.evaluations, GreedyOptions{}.coarse_samples + 2 + GreedyOptions::kMaxRefinementSteps);
  EXPECT_EQ(refined.status, PlanStatus::converged);
}

TEST(PiecewiseConstantPlanner, AnUnlimitedBudgetStillEndsEveryStage) {
  // Budget 0 ("no limit") with either global search: each stage gets a share of a finite count.
  const Paper p;
  for (const GlobalOptimizer global : {GlobalOptimizer::cross_entropy, GlobalOptimizer::crs2}) {
    PiecewiseConstantOptions o;
    o.parameters = 4;
    o.steps_per_parameter = 5;
    o.global = global;
    o.restarts = 0;
    o.budget = PlanningBudget{0, 0.0};
    PiecewiseConstantPlanner planner(o);
    const Plan plan = planner.plan(p.problem(20));
    EXPECT_EQ(plan.controls[0].size(), 20u);
    EXPECT_GT(plan.evaluations, 100) << to_string(global);
    EXPECT_LE(plan.evaluations, PiecewiseConstantOptions::kUnlimitedEvaluations + 100) << to_string(global);
  }
}

TEST(PlannerOptions, ValidateKeepsEachValueInItsRange) {
  auto key = [](const auto& o) {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      return what.substr(0, what.find(':'));
    }
    return std::string();
  };
  GreedyOptions g;
  g.turn_rate_tolerance = 1e-17;
  EXPECT_EQ(key(g), "GreedyOptions.turn_rate_tolerance");
  g = GreedyOptions{};
  g.turn_rate_tolerance = 2.0;
  EXPECT_EQ(key(g), "GreedyOptions.turn_rate_tolerance");
  g = GreedyOptions{};
  g.coarse_samples = 1002;
  EXPECT_EQ(key(g), "GreedyOptions.coarse_samples");
  g = GreedyOptions{};
  g.budget.max_evaluations = std::numeric_limits<int>::max();
  EXPECT_EQ(key(g), "PlanningBudget.max_evaluations");
  g = GreedyOptions{};
  g.budget.max_seconds = 1e7;
  EXPECT_EQ(key(g), "PlanningBudget.max_seconds");

  using O = PiecewiseConstantOptions;
  const auto with = [](auto change) {
    O o;
    change(o);
    return o;
  };
  EXPECT_EQ(key(O{}), "");
  EXPECT_EQ(key(with([](O& o) { o.parameters = 201; })), "PiecewiseConstantOptions.parameters");
  // Factors whose product overflows an int are refused before it is formed.
  EXPECT_EQ(key(with([](O& o) { o.parameters = o.steps_per_parameter = std::numeric_limits<int>::max(); })),
            "PiecewiseConstantOptions.parameters");
  EXPECT_EQ(key(with([](O& o) { o.steps_per_parameter = 100'001; })),
            "PiecewiseConstantOptions.steps_per_parameter");
  EXPECT_EQ(key(with([](O& o) {
              o.parameters = 200;
              o.steps_per_parameter = 100'000;  // a horizon of 2·10^7 steps
            })),
            "PiecewiseConstantOptions.steps_per_parameter");
  EXPECT_EQ(key(with([](O& o) {
              o.parameters = 100;
              o.steps_per_parameter = 10'000;  // 10^6 steps: the limit itself
            })),
            "");
  EXPECT_EQ(key(with([](O& o) { o.population = 10'001; })), "PiecewiseConstantOptions.population");
  EXPECT_EQ(key(with([](O& o) { o.restarts = 1001; })), "PiecewiseConstantOptions.restarts");
  EXPECT_EQ(key(with([](O& o) { o.local_tolerance = 1e-13; })), "PiecewiseConstantOptions.local_tolerance");
  EXPECT_EQ(key(with([](O& o) { o.elite_fraction = 1.0; })), "PiecewiseConstantOptions.elite_fraction");
  EXPECT_EQ(key(with([](O& o) { o.global_share = std::nan(""); })), "PiecewiseConstantOptions.global_share");
  EXPECT_EQ(key(with([](O& o) { o.planning_threshold = 1.0; })),
            "PiecewiseConstantOptions.planning_threshold");
  EXPECT_EQ(key(with([](O& o) { o.budget.max_evaluations = -1; })), "PlanningBudget.max_evaluations");
}

TEST(RolloutEngine, RefusesAHorizonWhoseSharedPredictionsWouldNotFit) {
  // 10^6 predicted beliefs of 160 × 160 cells would take 200 GB: refused before any is made.
  const Paper p;
  const KernelMotion motion{WindDrift{}};
  try {
    const RolloutEngine engine(p.prior, motion, *p.table, p.vehicle, p.start, 1.0, 1'000'000);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("PiecewiseConstantOptions:", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(RolloutEngine(p.prior, motion, *p.table, p.vehicle, p.start, 1.0, 30));
}

TEST(Mission, TheScanCountIsCheckedBeforeItIsConverted) {
  auto message = [](double duration, double dt) {
    MissionOptions m;
    m.duration = duration;
    m.dt = dt;
    try {
      m.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // 4294967306 s used to wrap around to 10 scans; 1e308 s to none.
  EXPECT_EQ(message(4294967306.0, 1.0), "MissionOptions.duration: must be in (0, 1e+07] s (got 4294967306)");
  EXPECT_EQ(message(1e308, 1.0), "MissionOptions.duration: must be in (0, 1e+07] s (got 1e+308)");
  EXPECT_EQ(message(1e7, 0.5).rfind("MissionOptions.duration: must give between 1 and 10000000 scans", 0), 0u)
      << message(1e7, 0.5);
  EXPECT_EQ(message(0.4, 1.0).rfind("MissionOptions.duration: must give between 1 and", 0), 0u)
      << message(0.4, 1.0);
  EXPECT_EQ(message(300.0, 3601.0).rfind("MissionOptions.dt:", 0), 0u);
  EXPECT_EQ(message(300.0, std::numeric_limits<double>::denorm_min()).rfind("MissionOptions.duration:", 0),
            0u);
  EXPECT_EQ(message(1e7, 1.0), "");
  MissionOptions m;
  m.duration = 10.4;
  EXPECT_EQ(m.scans(), 10);
  m.snapshot_times.assign(MissionOptions::kMaxSnapshots + 1, 1.0);
  EXPECT_THROW(m.validate(), std::invalid_argument);

  const Paper p;
  GreedyPlanner greedy;
  m.snapshot_times.clear();
  m.duration = 10.0;
  const auto r =
      run_mission(SearchProblem{p.prior, p.motion, {make_searcher(p.vehicle, p.table, p.start)}, m}, greedy);
  EXPECT_EQ(r.steps.size(), 10u);
  m.duration = 4294967306.0;
  EXPECT_THROW((void)run_mission(
                   SearchProblem{p.prior, p.motion, {make_searcher(p.vehicle, p.table, p.start)}, m}, greedy),
               std::invalid_argument);
}
