#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/scenario/scenario.hpp"

using namespace castaway;

namespace {

struct Flown {
  Scenario scenario;
  PreparedScenario prepared;
  MissionResult mission;
};

Flown fly(const std::string& example) {
  Flown f{load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/" + example), {}, {}};
  f.prepared = prepare(f.scenario);
  f.prepared.problem.options.snapshot_times.clear();  // the trials draw no beliefs
  f.mission = run_mission(f.prepared.problem, *f.prepared.planner);
  return f;
}

void expect_filter_tells_the_truth(const Flown& f) {
  TrialOptions t;
  t.trials = 10000;
  const Evaluation e = evaluate_mission(f.prepared.problem, f.mission, t);
  ASSERT_EQ(e.time.size(), f.mission.steps.size());
  // 300 correlated comparisons: 4.5 binomial standard errors leaves a false alarm below 1e-3.
  EXPECT_LT(e.largest_z(), 4.5);
  // The 95 % Wilson band holds the prediction at the end of the search.
  EXPECT_GE(e.predicted.back(), e.lower.back() - 1e-3);
  EXPECT_LE(e.predicted.back(), e.upper.back() + 1e-3);
  EXPECT_NEAR(e.restricted_mttd_empirical, e.restricted_mttd_predicted,
              4.5 * e.restricted_mttd_standard_error);
  EXPECT_GT(e.detected, 5000);
}

}  // namespace

TEST(Evaluation, StaticPaperScenarioAgreesWithTheFilter) {
  expect_filter_tells_the_truth(fly("paper-static-greedy.yaml"));
}

TEST(Evaluation, DriftingPaperScenarioAgreesWithTheFilter) {
  expect_filter_tells_the_truth(fly("paper-drift-greedy.yaml"));
}

TEST(Evaluation, ResultsDoNotDependOnTheThreadCount) {
  const Flown f = fly("paper-drift-greedy.yaml");
  TrialOptions one, four;
  one.trials = four.trials = 2000;
  one.threads = 1;
  four.threads = 4;
  const auto a = evaluate_mission(f.prepared.problem, f.mission, one);
  const auto b = evaluate_mission(f.prepared.problem, f.mission, four);
  EXPECT_EQ(a.detection_time, b.detection_time);
  TrialOptions other = one;
  other.seed = 2;
  const auto c = evaluate_mission(f.prepared.problem, f.mission, other);
  EXPECT_NE(a.detection_time, c.detection_time);
}

TEST(Evaluation, DetectsAFilterThatIsWrong) {
  // The power of the check: truth drawn with a weaker sensor than the filter assumed must fail it.
  const Flown f = fly("paper-static-greedy.yaml");
  RadarParameters weaker;
  weaker.p_std = 0.6;
  SearchProblem truth = f.prepared.problem;
  truth.searchers.front().detection = std::make_shared<const DetectionTable>(RadarSensor{weaker});
  TrialOptions t;
  t.trials = 10000;
  const Evaluation e = evaluate_mission(truth, f.mission, t);
  EXPECT_GT(e.largest_z(), 6.0);  // well past the 4.5 that the agreement tests allow
}

TEST(Evaluation, PiecewiseConstantBeatsGreedyAt120sBeyondTheBands) {
  // Issue 4's acceptance on the paper's static scenario, with empirical (not predicted) P_120.
  const Flown greedy = fly("paper-static-120s-greedy.yaml");
  const Flown optimised = fly("paper-static-120s-piecewise.yaml");
  TrialOptions t;
  t.trials = 10000;
  const auto g = evaluate_mission(greedy.prepared.problem, greedy.mission, t);
  const auto o = evaluate_mission(optimised.prepared.problem, optimised.mission, t);
  EXPECT_GT(o.lower.back(), g.upper.back());
}

// Issue 9: `--threads 2147483647` crashed castaway evaluate.
TEST(Evaluation, ThreadAndTrialCountsAreBounded) {
  auto key = [](const TrialOptions& t) {
    try {
      t.validate();
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      return what.substr(0, what.find(':'));
    }
    return std::string();
  };
  TrialOptions t;
  EXPECT_EQ(key(t), "");
  t.threads = std::numeric_limits<int>::max();
  EXPECT_EQ(key(t), "TrialOptions.threads");
  t.threads = TrialOptions::kMaxThreads;
  EXPECT_EQ(key(t), "");
  t.trials = TrialOptions::kMaxTrials + 1;
  EXPECT_EQ(key(t), "TrialOptions.trials");
  t.trials = 0;
  EXPECT_EQ(key(t), "TrialOptions.trials");

  // At most min(threads, trials) workers, and the same trials whatever the count; a share of the
  // trials one in 2^31 − 1 (threads × partitions past an int) still runs its own.
  const Flown f = fly("paper-static-greedy.yaml");
  TrialOptions one, many;
  one.trials = many.trials = 5;
  one.threads = 1;
  many.threads = TrialOptions::kMaxThreads;
  const auto a = evaluate_mission(f.prepared.problem, f.mission, one);
  const auto b = evaluate_mission(f.prepared.problem, f.mission, many);
  EXPECT_EQ(a.detection_time, b.detection_time);
  TrialOptions share = many;
  share.partition_count = std::numeric_limits<int>::max();
  share.partition_index = 3;
  const auto c = evaluate_mission(f.prepared.problem, f.mission, share);
  ASSERT_EQ(c.detection_time.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k)
    EXPECT_EQ(c.detection_time[k], k == 3 ? a.detection_time[k] : Evaluation::kTrialNotRun) << k;
}

// Issue 12: the truth is not the filter's grid. A target drifting off the grid is mass the filter
// has written off, but a searcher waiting beyond the edge still finds the sampled targets there.
TEST(Evaluation, TheTruthOutlivesTheFiltersGrid) {
  SearchProblem problem;
  const Grid g = Grid::centered(0.0, 0.0, 400.0, 400.0, 25.0);
  GaussianPrior prior;
  prior.mean = {0.0, 0.0};
  prior.covariance = {50.0 * 50.0, 0.0, 50.0 * 50.0};
  problem.prior = make_prior_belief(g, prior);
  // 10 m/s east on a fixed grid: the mass leaves the 400 m grid within 30 s, 700 m short of the searcher.
  problem.motion =
      std::make_shared<KernelMotion>(std::array<double, 2>{10.0, 0.0}, std::array<double, 3>{1.0, 0.0, 1.0},
                                     ConvolutionMethod::automatic, false);
  problem.options.duration = 100.0;
  problem.options.dt = 1.0;
  const Flown paper = fly("paper-static-greedy.yaml");
  Searcher s = paper.prepared.problem.searchers.front();
  s.start = {900.0, 0.0, 0.0};
  s.vehicle.speed = 1.0;  // nearly hovering 900 m east, where the targets are at 90 s
  s.vehicle.max_turn_rate = 1e-6;
  problem.searchers = {s};
  const MissionResult mission = run_mission(problem, *paper.prepared.planner);
  EXPECT_LT(mission.steps.back().cumulative_pod, 0.01);  // the filter lost the mass
  TrialOptions t;
  t.trials = 2000;
  const Evaluation e = evaluate_mission(problem, mission, t);
  EXPECT_GT(e.empirical.back(), 0.5) << "filter "
                                     << mission.steps.back().cumulative_pod;  // the truth did not
}

// Issue 12: a prior that is older than the search (the datum's time before the start) is predicted
// over its age before the first scan, and the continuous truth drifts over the same time: the
// filter still tells the truth, and its belief has moved by the mean drift.
TEST(Evaluation, APriorOlderThanTheSearchIsPredictedOverItsAge) {
  EXPECT_EQ(prior_age_steps(0.0, 1.0).size(), 0u);
  const auto steps = prior_age_steps(2.5, 1.0);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0], (std::array<double, 2>{-2.5, 1.0}));
  EXPECT_EQ(steps[1], (std::array<double, 2>{-1.5, 1.0}));
  EXPECT_EQ(steps[2], (std::array<double, 2>{-0.5, 0.5}));

  Flown f = fly("paper-drift-greedy.yaml");
  f.prepared.problem.prior_age = 20.5;
  const Belief aged = aged_prior(f.prepared.problem);
  // The grid follows the mean drift: it has moved 20.5 s of it, the mass with it.
  const auto* motion = dynamic_cast<const KernelMotion*>(f.prepared.problem.motion.get());
  ASSERT_NE(motion, nullptr);
  const auto v = motion->frame_velocity();
  EXPECT_NEAR(aged.grid().x_min - f.prepared.problem.prior.grid().x_min, v[0] * 20.5, 1e-9);
  EXPECT_NEAR(aged.total_mass(), 1.0, 1e-12);
  f.mission = run_mission(f.prepared.problem, *f.prepared.planner);
  expect_filter_tells_the_truth(f);

  SearchProblem bad = f.prepared.problem;
  bad.prior_age = -1.0;
  EXPECT_THROW(bad.validate(), ParameterError);
  bad.prior_age = SearchProblem::kMaxPriorAge * 2.0;
  EXPECT_THROW(bad.validate(), ParameterError);
}
