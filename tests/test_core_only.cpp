// The core library alone (castaway::core, no scenario files, no reports): a search is built in
// code, flown and checked against Monte Carlo trials of the truth. This program links castaway::core
// only; tests/core_link_line.cmake checks that neither it nor the core headers reach yaml-cpp, cairo
// or nlohmann-json.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <thread>
#include <vector>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/sensor.hpp"

namespace castaway {
namespace {

//! The paper's static case (Sect. 4.4), in code: 4 km × 4 km of 25 m cells, a Gaussian of
//! σ = 500 m at the origin, the paper's radar on the paper's aircraft, 300 s of one-second scans.
SearchProblem paper_search(std::shared_ptr<const MotionModel> motion) {
  const Grid grid;  // the defaults are the paper's grid
  const RadarSensor radar;
  SearchProblem problem;
  problem.prior = make_prior_belief(grid, GaussianPrior{});
  problem.motion = std::move(motion);
  problem.searchers.push_back(make_searcher(VehicleParameters{},
                                            std::make_shared<const DetectionTable>(radar),
                                            Pose{-900.0, -900.0, 0.0}, "aircraft"));
  return problem;
}

TEST(CoreOnly, APaperSearchBuiltInCodeFliesAndAgreesWithItsTrials) {
  const SearchProblem s = paper_search(std::make_shared<StationaryTarget>());
  GreedyPlanner greedy;
  const MissionResult r = run_mission(s, greedy);
  ASSERT_EQ(r.steps.size(), 300u);
  // The paper's P_300 = 0.91, in the band its tests accept; castaway's reproduction is 0.925.
  EXPECT_NEAR(r.cumulative_pod_at(300.0), 0.925, 0.005);
  TrialOptions trials;
  trials.trials = 4000;
  const Evaluation e = evaluate_mission(s, r, trials);
  const std::size_t k = e.scan_at(300.0);
  EXPECT_GE(e.predicted[k], e.lower[k]);
  EXPECT_LE(e.predicted[k], e.upper[k]);
}

TEST(CoreOnly, ADriftingSearchBuiltInCodeFlies) {
  WindDrift drift;  // the paper's Beta(4, 5) on [0, 60] m/s, leeway 1
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  SearchProblem s = paper_search(std::make_shared<KernelMotion>(drift));
  s.options.duration = 60.0;
  GreedyPlanner greedy;
  const MissionResult r = run_mission(s, greedy);
  ASSERT_EQ(r.steps.size(), 60u);
  double previous = 0.0;
  for (const auto& step : r.steps) {
    EXPECT_GE(step.cumulative_pod, previous);
    previous = step.cumulative_pod;
  }
  EXPECT_GT(previous, 0.05);
  EXPECT_LT(previous, 1.0);
}

TEST(CoreOnly, ADecentralisedTeamGivesTheSameSearchOnAnyNumberOfThreads) {
  WindDrift drift;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  SearchProblem s = paper_search(std::make_shared<KernelMotion>(drift));
  const auto radar = s.searchers.front().detection;
  s.searchers.push_back(make_searcher(VehicleParameters{}, radar, Pose{900.0, 900.0, std::numbers::pi}, "b"));
  s.searchers.push_back(
      make_searcher(VehicleParameters{}, radar, Pose{900.0, -900.0, 0.5 * std::numbers::pi}, "c"));
  s.options.duration = 30.0;
  Communication links;
  links.loss = 0.3;
  links.latency = 2;
  s.communication = links;
  std::vector<MissionResult> runs;
  for (const int threads : {1, 2, 3}) {
    s.options.threads = threads;
    GreedyPlanner greedy;
    runs.push_back(run_mission(s, greedy));
  }
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].steps.size(), runs[0].steps.size());
    for (std::size_t k = 0; k < runs[0].steps.size(); ++k)
      EXPECT_EQ(runs[r].steps[k].cumulative_pod, runs[0].steps[k].cumulative_pod);
    for (std::size_t v = 0; v < 3; ++v) {
      EXPECT_EQ(runs[r].track(v).poses.back().x, runs[0].track(v).poses.back().x);
      EXPECT_EQ(runs[r].communication->max_divergence[v], runs[0].communication->max_divergence[v]);
    }
  }
  EXPECT_GT(runs[0].communication->dropped, 0);
}

}  // namespace
}  // namespace castaway

namespace castaway {
namespace {

//! Two missions that share one motion model and one detection table, flown at the same time on two
//! threads, give what they give flown one after the other: models are safe to share. The tsan
//! target of the Makefile runs this under ThreadSanitizer.
TEST(CoreOnly, AnEngineMadeFromAnotherSharesItsPredictionsAndGivesItsBits) {
  // The planner's threads each score candidates on an engine made from the first one: the same
  // predictions, read by both at once (ThreadSanitizer runs this), the same bits, and the copy
  // outlives the engine it was made from.
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 50.0);
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  WindDrift drift;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  const KernelMotion motion(drift, ConvolutionMethod::automatic, true);
  const DetectionTable table(RadarSensor{}, 1e-3);
  const VehicleParameters vehicle;
  const std::vector<RolloutSearcher> team{{&table, vehicle.speed, Pose{-900.0, -900.0, 0.0}}};
  std::vector<std::vector<double>> cases;
  for (int c = 0; c < 6; ++c) {
    std::vector<double> u(30);
    for (int n = 0; n < 30; ++n) u[static_cast<std::size_t>(n)] = 0.1 * (c - 2) + 0.2 * std::sin(0.3 * n * c);
    cases.push_back(u);
  }
  for (double kernel_threshold : {0.0, 1e-4}) {
    MotionWorkspace first_workspace, second_workspace;
    auto first =
        std::make_unique<RolloutEngine>(prior, motion, team, 0.0, 1.0, 30, first_workspace, kernel_threshold);
    RolloutEngine second(*first, second_workspace);
    std::vector<double> expected, on_first(cases.size()), on_second(cases.size());
    for (const auto& u : cases) {
      const std::span<const double> one[] = {u};
      expected.push_back(first->evaluate(one).detection_probability);
    }
    std::thread other([&] {
      for (std::size_t c = 0; c < cases.size(); ++c) {
        const std::span<const double> one[] = {cases[c]};
        on_second[c] = second.evaluate(one).detection_probability;
      }
    });
    for (std::size_t c = 0; c < cases.size(); ++c) {
      const std::span<const double> one[] = {cases[c]};
      on_first[c] = first->evaluate(one).detection_probability;
    }
    other.join();
    first.reset();
    for (std::size_t c = 0; c < cases.size(); ++c) {
      EXPECT_EQ(on_first[c], expected[c]);
      EXPECT_EQ(on_second[c], expected[c]);
      const std::span<const double> one[] = {cases[c]};
      EXPECT_EQ(second.evaluate(one).detection_probability, expected[c]);  // after the first is gone
      EXPECT_GT(expected[c], 0.005);
    }
  }
}

//! The starts' budgets and random streams are fixed in advance, the seed stage's evaluations are
//! counted in the order one thread makes them, and the planner's threads share the first
//! objective's predictions: on a drifting target (the receding horizon's case, warm-started from a
//! previous plan) 1, 2 and 3 threads give the same plan bit for bit, also when the budget runs out
//! in the seed stage (8 and 27 evaluations: fewer than the 25 steady turns and the seeds).
TEST(CoreOnly, ADriftingTargetsPlanIsTheSameOnAnyNumberOfThreads) {
  const Grid grid;
  const Belief prior = make_prior_belief(grid, GaussianPrior{});
  WindDrift drift;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  const KernelMotion motion(drift, ConvolutionMethod::automatic, true);
  const DetectionTable table{RadarSensor{}};
  const VehicleParameters vehicle;
  const std::vector<double> previous(30, 0.2);
  for (int budget : {8, 27, 150}) {
    std::vector<Plan> plans;
    for (int threads : {1, 2, 3}) {
      PiecewiseConstantOptions o;
      o.parameters = 3;
      o.steps_per_parameter = 10;
      o.replan_period = 10;
      o.planning_cell_factor = 2;
      o.budget.max_evaluations = budget;
      o.threads = threads;
      PiecewiseConstantPlanner planner(o);
      const SoloPlanningProblem problem(prior, motion, table, vehicle, {-900.0, -900.0, 0.0}, 1.0, 300,
                                        previous);
      plans.push_back(planner.plan(problem));
    }
    for (std::size_t t = 1; t < plans.size(); ++t) {
      EXPECT_EQ(plans[t].controls, plans[0].controls) << budget << " evaluations, " << t + 1 << " threads";
      EXPECT_EQ(plans[t].utility, plans[0].utility) << budget;
      EXPECT_EQ(plans[t].evaluations, plans[0].evaluations) << budget;
      EXPECT_EQ(plans[t].status, plans[0].status) << budget;
    }
    EXPECT_GT(plans[0].utility, 0.0);
    EXPECT_LE(plans[0].evaluations, budget);
    if (budget < 150) {
      EXPECT_EQ(plans[0].status, PlanStatus::budget_exhausted) << budget;
    }
  }
}

TEST(CoreOnly, TwoMissionsSharingModelsOnTwoThreadsGiveWhatTheyGiveInTurn) {
  WindDrift drift;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  const SearchProblem s = paper_search(std::make_shared<KernelMotion>(drift));
  PiecewiseConstantOptions receding;
  receding.parameters = 3;
  receding.steps_per_parameter = 10;
  receding.replan_period = 10;
  receding.budget.max_evaluations = 60;
  const auto fly = [&](int which) {
    GreedyPlanner greedy;
    PiecewiseConstantPlanner piecewise(receding);
    Planner& planner = which == 0 ? static_cast<Planner&>(greedy) : static_cast<Planner&>(piecewise);
    SearchProblem problem = s;  // shares the motion model and the detection table
    problem.options.duration = 40.0;
    if (which == 1) problem.searchers.front().start = Pose{900.0, -900.0, 2.0};
    return run_mission(problem, planner);
  };
  const MissionResult first = fly(0), second = fly(1);
  MissionResult together[2];
  std::thread a([&] { together[0] = fly(0); });
  std::thread b([&] { together[1] = fly(1); });
  a.join();
  b.join();
  for (int k = 0; k < 2; ++k) {
    const MissionResult& alone = k == 0 ? first : second;
    ASSERT_EQ(together[k].steps.size(), alone.steps.size());
    for (std::size_t i = 0; i < alone.steps.size(); ++i) {
      EXPECT_EQ(together[k].steps[i].cumulative_pod, alone.steps[i].cumulative_pod) << k << ", scan " << i;
      EXPECT_EQ(together[k].track().poses[i + 1].x, alone.track().poses[i + 1].x) << k << ", scan " << i;
    }
  }
}

}  // namespace
}  // namespace castaway
