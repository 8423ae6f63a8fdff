// Searchers, scans and teams: the shapes several aircraft will use, checked with teams of two
// against closed forms, the full computation and Monte Carlo trials; and the planner plumbing
// (termination, reset) that every planner shares.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/termination.hpp"

using namespace castaway;

namespace {

const Grid kGrid = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);

std::shared_ptr<const DetectionTable> radar() {
  return std::make_shared<const DetectionTable>(RadarSensor{});
}

std::shared_ptr<const DetectionTable> disc() {
  DiscParameters d;
  d.p_max = 0.7;
  d.radius = 150.0;
  d.edge_width = 80.0;
  return std::make_shared<const DetectionTable>(DiscSensor{d});
}

//! Flies every searcher straight on: a planner for any team.
class StraightOn final : public Planner {
 public:
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override {
    Plan plan;
    plan.controls.assign(problem.team.size(), std::vector<double>(1, 0.0));
    return plan;
  }
  void reset() override {}
  [[nodiscard]] int replan_period() const override { return 1; }
  [[nodiscard]] std::string name() const override { return "straight_on"; }
};

//! Two aircraft of different speeds and sensors, from opposite sides of the prior's mean.
SearchProblem pair(std::shared_ptr<const MotionModel> motion, double duration) {
  SearchProblem problem;
  problem.prior = make_prior_belief(kGrid, GaussianPrior{});
  problem.motion = std::move(motion);
  VehicleParameters helicopter;
  helicopter.speed = 30.0;
  problem.searchers.push_back(
      make_searcher(VehicleParameters{}, radar(), Pose{-900.0, -300.0, 0.0}, "aircraft"));
  problem.searchers.push_back(
      make_searcher(helicopter, disc(), Pose{900.0, 300.0, std::numbers::pi}, "helicopter"));
  problem.options.duration = duration;
  return problem;
}

}  // namespace

TEST(Filter, TheScansOfOneStepMultiplyTheirNoDetectionLikelihoods) {
  const auto a = radar(), b = disc();
  const Belief prior = make_prior_belief(kGrid, GaussianPrior{});
  const Scan scans[] = {{1.0, 0, Pose{-100.0, 50.0, 0.0}}, {1.0, 1, Pose{80.0, -20.0, 0.0}}};
  SearchFilter filter(prior, std::make_shared<StationaryTarget>(), {a, b});
  const StepRecord step = filter.observe(scans);
  // Closed form, cell by cell: q = Σ b (1 − P_a)(1 − P_b); the posterior is b (1 − P_a)(1 − P_b) / q.
  double q = 0.0;
  std::vector<double> expected(kGrid.cell_count());
  for (int j = 0; j < kGrid.ny; ++j)
    for (int i = 0; i < kGrid.nx; ++i) {
      const auto p = [&](const DetectionTable& t, const Pose& s) {
        const double dx = kGrid.center_x(i) - s.x, dy = kGrid.center_y(j) - s.y;
        return t.detection_probability_sq(dx * dx + dy * dy);
      };
      const std::size_t c = kGrid.index(i, j);
      expected[c] = prior.cell_mass()[c] * (1.0 - p(*a, scans[0].pose)) * (1.0 - p(*b, scans[1].pose));
      q += expected[c];
    }
  q += prior.outside_mass();
  EXPECT_NEAR(step.no_detection, q, 1e-14);
  EXPECT_LT(step.no_detection, 0.99);  // both sensors saw mass
  // The filter's belief is the posterior up to its total (normalised at the next prediction).
  const Belief posterior = filter.normalized_belief();
  for (std::size_t c = 0; c < expected.size(); c += 37)
    EXPECT_NEAR(posterior.cell_mass()[c], expected[c] / q, 1e-15);
  // Independent scans commute.
  SearchFilter swapped(prior, std::make_shared<StationaryTarget>(), {a, b});
  const Scan reversed[] = {scans[1], scans[0]};
  EXPECT_NEAR(swapped.observe(reversed).no_detection, step.no_detection, 1e-15);
}

TEST(Filter, RefusesAScanOfAnUnknownSearcherBeforeChangingAnything) {
  const Belief prior = make_prior_belief(kGrid, GaussianPrior{});
  SearchFilter filter(prior, std::make_shared<StationaryTarget>(), radar());
  const Scan scans[] = {{1.0, 0, Pose{}}, {1.0, 1, Pose{}}};
  EXPECT_THROW((void)filter.observe(scans), std::out_of_range);
  EXPECT_EQ(filter.step(), 0);
  EXPECT_EQ(filter.belief().cell_mass(), make_prior_belief(kGrid, GaussianPrior{}).cell_mass());
}

TEST(RolloutEngine, ATeamOfTwoOnADriftingTargetEqualsTheFullComputation) {
  WindDrift drift;
  drift.direction_sd = 0.3;
  const KernelMotion motion(drift, ConvolutionMethod::automatic, true);
  const Belief prior = make_prior_belief(kGrid, GaussianPrior{});
  const auto a = radar(), b = disc();
  const std::vector<RolloutSearcher> team{{a.get(), 50.0, Pose{-900.0, -300.0, 0.3}},
                                          {b.get(), 30.0, Pose{600.0, 200.0, 2.5}}};
  MotionWorkspace workspace;
  RolloutEngine engine(prior, motion, team, 0.0, 1.0, 40, workspace);
  std::vector<double> ua(40), ub(40);
  for (int n = 0; n < 40; ++n) {
    ua[n] = n < 20 ? 0.2 : -0.4;
    ub[n] = n < 10 ? 0.0 : 0.6;
  }
  const std::span<const double> both[] = {ua, ub};
  const RolloutOutcome fast = engine.evaluate(both);
  RolloutWorkspace scratch;
  const RolloutOutcome full = rollout(prior, motion, team, both, 0.0, 1.0, scratch);
  EXPECT_NEAR(fast.detection_probability, full.detection_probability, 1e-12);
  EXPECT_NEAR(fast.expected_undetected_time, full.expected_undetected_time, 1e-9);
  EXPECT_GT(fast.detection_probability, 0.05);
  // The team finds more than either of its members alone.
  const std::span<const double> first[] = {ua};
  const RolloutOutcome alone = rollout(prior, motion, std::span(team).first(1), first, 0.0, 1.0, scratch);
  EXPECT_GT(fast.detection_probability, alone.detection_probability + 0.01);
  // Mixed lengths and a missing sequence are refused.
  const std::span<const double> short_b[] = {ua, std::span<const double>(ub).first(5)};
  EXPECT_THROW((void)engine.evaluate(short_b), std::invalid_argument);
  EXPECT_THROW((void)engine.evaluate(first), std::invalid_argument);
}

TEST(Mission, ATeamOfTwoFliesAndItsTrialsAgreeWithTheFilter) {
  const SearchProblem problem = pair(std::make_shared<StationaryTarget>(), 120.0);
  StraightOn planner;
  const MissionResult r = run_mission(problem, planner);
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.track(1).searcher, "helicopter");
  ASSERT_EQ(r.track(1).poses.size(), 121u);
  // Each searcher flies its own speed: straight on, 50 m/s east and 30 m/s west.
  EXPECT_NEAR(r.track(0).poses.back().x, -900.0 + 120.0 * 50.0, 1e-6);
  EXPECT_NEAR(r.track(1).poses.back().x, 900.0 - 120.0 * 30.0, 1e-6);
  TrialOptions t;
  t.trials = 10000;
  const Evaluation e = evaluate_mission(problem, r, t);
  // 120 correlated comparisons: 4.5 binomial standard errors leaves a false alarm below 1e-3.
  EXPECT_LT(e.largest_z(), 4.5);
  // The truth must see both searchers: with the helicopter's scans dropped it detects less than
  // the filter predicts.
  SearchProblem alone = problem;
  alone.searchers.resize(1);
  MissionResult one_track = r;
  one_track.tracks.resize(1);
  EXPECT_GT(evaluate_mission(alone, one_track, t).largest_z(), 6.0);
}

TEST(Planner, ResetFliesASecondMissionAsTheFirst) {
  WindDrift drift;
  drift.direction_sd = 0.2;
  SearchProblem problem;
  problem.prior = make_prior_belief(kGrid, GaussianPrior{});
  problem.motion = std::make_shared<KernelMotion>(drift);
  problem.searchers.push_back(make_searcher(VehicleParameters{}, radar(), Pose{-900.0, -900.0, 0.0}));
  problem.options.duration = 120.0;
  PiecewiseConstantOptions receding;
  receding.parameters = 2;
  receding.steps_per_parameter = 10;
  receding.replan_period = 10;
  receding.budget.max_evaluations = 150;
  PatternOptions square;  // spacing from the sensor's sweep width, resolved on the first plan
  std::vector<std::unique_ptr<Planner>> planners;
  planners.push_back(std::make_unique<GreedyPlanner>());
  planners.push_back(std::make_unique<PiecewiseConstantPlanner>(receding));
  planners.push_back(std::make_unique<PatternPlanner>(square));
  planners.push_back(std::make_unique<RandomWalkPlanner>(7, 5));
  for (auto& planner : planners) {
    const MissionResult first = run_mission(problem, *planner);
    const MissionResult second = run_mission(problem, *planner);
    ASSERT_EQ(first.steps.size(), second.steps.size()) << planner->name();
    for (std::size_t k = 0; k < first.steps.size(); ++k) {
      EXPECT_EQ(first.steps[k].cumulative_pod, second.steps[k].cumulative_pod) << planner->name() << " " << k;
      EXPECT_EQ(first.track().turn_rates[k], second.track().turn_rates[k]) << planner->name() << " " << k;
    }
  }
}

TEST(Termination, EachConditionAndTheirComposition) {
  EXPECT_FALSE(Termination{}.reached(1'000'000));
  const Termination three = Termination::after_evaluations(3);
  EXPECT_FALSE(three.reached(2));
  EXPECT_TRUE(three.reached(3));
  EXPECT_FALSE(Termination::after_evaluations(0).reached(1'000'000));  // 0: no limit
  std::atomic<bool> stop{false};
  const Termination asked = Termination::on_request(&stop);
  EXPECT_FALSE(asked.reached(0));
  stop = true;
  EXPECT_TRUE(asked.reached(0));
  stop = false;
  const Termination either = Termination::on_request(&stop) || Termination::after_evaluations(5);
  EXPECT_FALSE(either.reached(4));
  EXPECT_TRUE(either.reached(5));
  stop = true;
  EXPECT_TRUE(either.reached(0));
  const Termination soon = Termination::after_seconds(1e-3);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(soon.reached(0));
  EXPECT_FALSE(Termination::after_seconds(0.0).reached(0));  // 0: no limit
  EXPECT_FALSE(Termination::after_seconds(1e6).reached(0));
  PlanningBudget budget;
  budget.max_evaluations = 10;
  const Termination of = Termination::of(budget, nullptr);
  EXPECT_FALSE(of.reached(9));
  EXPECT_TRUE(of.reached(10));
}
