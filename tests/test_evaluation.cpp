#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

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

// Issue 12: a window for when the distress began. The object sat at the datum until it began to
// drift at a time uniform in the window; the aged prior spreads along the drift.
namespace distress_window_test {

Belief gaussian(const Grid& g, double mx, double my, double sigma) {
  GaussianPrior p;
  p.mean = {mx, my};
  p.covariance = {sigma * sigma, 0.0, sigma * sigma};
  return make_prior_belief(g, p);
}

}  // namespace distress_window_test

TEST(DistressWindow, AWindowOfZeroIsTheAgedPriorAsBefore) {
  Flown f = fly("paper-drift-greedy.yaml");
  SearchProblem problem = f.prepared.problem;
  problem.prior_age = 20.5;
  // The prediction step by step and, for the whole steps, in one convolution, as without a window.
  Belief expected = problem.prior;
  {
    MotionWorkspace workspace;
    auto steps = prior_age_steps(problem.prior_age, problem.options.dt);
    const Transition& one = workspace.transition(*problem.motion, expected.grid(), steps.front()[0], 1.0);
    const auto all = repeated(*one.uniform_kernel(), 20, kKernelTruncation);
    expected.shift_frame(20 * one.frame_shift[0], 20 * one.frame_shift[1]);
    workspace.convolver().apply(expected, all);
    workspace.predict(*problem.motion, expected, steps.back()[0], steps.back()[1]);
  }
  problem.distress_window = 0.0;
  const Belief aged = aged_prior(problem);
  EXPECT_EQ(aged.grid().x_min, expected.grid().x_min);
  EXPECT_EQ(aged.grid().y_min, expected.grid().y_min);
  EXPECT_EQ(aged.cell_mass(), expected.cell_mass());
  EXPECT_EQ(aged.outside_mass(), expected.outside_mass());
}

TEST(DistressWindow, TheAgedPriorHasTheMomentsOfAUniformStart) {
  // Drift v with diffusion D on a grid that stays: each object drifts for A − s, s uniform in
  // [0, W], so mean + v (A − W/2) and covariance + D (A − W/2) + v vᵀ W²/12. A step's drift is a
  // whole cell: a sub-cell one would add its own numerical spread, f (1 − f) cells² a step.
  const std::array<double, 2> v{10.0, -10.0};
  const std::array<double, 3> d{4.0, 1.0, 2.0};
  constexpr double kAge = 120.0, kWindow = 60.0, kSigma = 100.0, kCell = 10.0;
  SearchProblem problem;
  const Grid g = Grid::centered(600.0, -600.0, 2600.0, 2600.0, kCell);
  problem.prior = distress_window_test::gaussian(g, 0.0, 0.0, kSigma);
  problem.motion = std::make_shared<KernelMotion>(v, d, ConvolutionMethod::automatic, /*follow_drift=*/false);
  problem.options.duration = 10.0;
  problem.prior_age = kAge;
  problem.distress_window = kWindow;
  const Belief aged = aged_prior(problem);
  EXPECT_EQ(aged.grid().x_min, g.x_min);  // the grid stays
  EXPECT_NEAR(aged.total_mass(), 1.0, 1e-11);
  EXPECT_LT(aged.outside_mass(), 1e-6);
  const auto m0 = problem.prior.grid_mean();
  const auto c0 = problem.prior.grid_covariance();
  const auto m = aged.grid_mean();
  const auto c = aged.grid_covariance();
  const double a = kAge - kWindow / 2.0;
  // Mass that enters during a step is predicted over the whole step: dt / 2 of drift ahead.
  const double mean_tolerance = 0.5 * problem.options.dt * std::hypot(v[0], v[1]) + 0.05 * kCell;
  EXPECT_NEAR(m[0], m0[0] + v[0] * a, mean_tolerance);
  EXPECT_NEAR(m[1], m0[1] + v[1] * a, mean_tolerance);
  const double w2 = kWindow * kWindow / 12.0;
  // The cells' own spread and the kernel's sub-cell moves: a few cells² against about 4·10⁴ m².
  const double covariance_tolerance = 2.0 * kCell * kCell;
  EXPECT_NEAR(c[0], c0[0] + d[0] * a + v[0] * v[0] * w2, covariance_tolerance);
  EXPECT_NEAR(c[1], c0[1] + d[1] * a + v[0] * v[1] * w2, covariance_tolerance);
  EXPECT_NEAR(c[2], c0[2] + d[2] * a + v[1] * v[1] * w2, covariance_tolerance);

  // A window that ends within a step: its first part enters pro rata, and the mass is conserved.
  problem.distress_window = 60.25;
  problem.prior_age = 120.5;
  const Belief straddled = aged_prior(problem);
  EXPECT_NEAR(straddled.total_mass(), 1.0, 1e-11);
  EXPECT_NEAR(straddled.grid_mean()[0], m0[0] + v[0] * (120.5 - 30.125), mean_tolerance + kCell);

  // The whole age as the window, on a grid that follows the drift (from the window's start): the
  // late starters enter behind the moving grid, split over its cells; the mass is conserved. The
  // grid follows exactly, so the drift may be sub-cell.
  SearchProblem followed = problem;
  const std::array<double, 2> slow{1.0, 0.5};
  const Grid wide = Grid::centered(0.0, 0.0, 5000.0, 2600.0, kCell);
  followed.prior = distress_window_test::gaussian(wide, 0.0, 0.0, kSigma);
  followed.prior_age = 1200.5;
  followed.distress_window = followed.prior_age;
  followed.motion = std::make_shared<KernelMotion>(slow, d);
  const Belief moved = aged_prior(followed);
  EXPECT_NEAR(moved.grid().x_min - wide.x_min, slow[0] * followed.prior_age, 1e-6);
  EXPECT_NEAR(moved.total_mass(), 1.0, 1e-11);
  EXPECT_LT(moved.outside_mass(), 1e-6);
  const double half = 0.5 * followed.prior_age, w = followed.prior_age * followed.prior_age / 12.0;
  EXPECT_NEAR(moved.grid_mean()[0], slow[0] * half, mean_tolerance + kCell);
  EXPECT_NEAR(moved.grid_mean()[1], slow[1] * half, mean_tolerance + kCell);
  const auto cm = moved.grid_covariance();
  EXPECT_NEAR(cm[0], c0[0] + d[0] * half + slow[0] * slow[0] * w, 2.0 * covariance_tolerance);
  EXPECT_NEAR(cm[1], c0[1] + d[1] * half + slow[0] * slow[1] * w, 2.0 * covariance_tolerance);
  EXPECT_NEAR(cm[2], c0[2] + d[2] * half + slow[1] * slow[1] * w, 2.0 * covariance_tolerance);

  // validate(): in [0, prior_age], finite.
  problem.distress_window = problem.prior_age + 1.0;
  EXPECT_THROW(problem.validate(), ParameterError);
  problem.distress_window = -1.0;
  EXPECT_THROW(problem.validate(), ParameterError);
  problem.distress_window = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(problem.validate(), ParameterError);
}

TEST(DistressWindow, MassAddedToALayeredBeliefIsANewObjects) {
  Grid g;
  g.x_min = 0.0;
  g.y_min = 0.0;
  g.cell_size = 10.0;
  g.nx = 4;
  g.ny = 3;
  Belief b(g);
  b.cell_mass()[g.index(1, 1)] = 1.0;
  std::vector<double> shares(3 * g.cell_count(), 0.0);
  for (std::size_t c = 0; c < g.cell_count(); ++c) shares[2 * g.cell_count() + c] = 1.0;  // all stranded
  b.set_layers(3, shares);
  std::vector<double> added(g.cell_count(), 0.0);
  added[g.index(1, 1)] = 1.0;
  added[g.index(3, 2)] = 0.5;
  const std::array<double, 3> fresh{0.5, 0.5, 0.0};
  b.add_new_mass(g, added, fresh);
  EXPECT_DOUBLE_EQ(b.mass(1, 1), 2.0);
  EXPECT_DOUBLE_EQ(b.layer_mass(0)[g.index(1, 1)], 0.5);
  EXPECT_DOUBLE_EQ(b.layer_mass(1)[g.index(1, 1)], 0.5);
  EXPECT_DOUBLE_EQ(b.layer_mass(2)[g.index(1, 1)], 1.0);
  EXPECT_DOUBLE_EQ(b.layer_mass(0)[g.index(3, 2)], 0.25);
  EXPECT_DOUBLE_EQ(b.layer_mass(2)[g.index(3, 2)], 0.0);
  // From a grid half a cell west: each mass split over two cells, what falls off joining the outside.
  Grid west = g;
  west.x_min -= 5.0;
  Belief plain(g);
  plain.add_new_mass(west, added, {});
  EXPECT_DOUBLE_EQ(plain.mass(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(plain.mass(1, 1), 0.5);
  EXPECT_DOUBLE_EQ(plain.mass(2, 2), 0.25);
  EXPECT_DOUBLE_EQ(plain.mass(3, 2), 0.25);
  EXPECT_DOUBLE_EQ(plain.total_mass(), 1.5);
  Grid east = g;
  east.x_min += 25.0;
  Belief off(g);
  off.add_new_mass(east, added, {});
  EXPECT_DOUBLE_EQ(off.total_mass(), 1.5);
  EXPECT_DOUBLE_EQ(off.outside_mass(), 1.0);
  EXPECT_DOUBLE_EQ(off.mass(3, 1), 0.5);
  EXPECT_THROW(b.add_new_mass(g, added, std::array<double, 2>{0.5, 0.5}), std::invalid_argument);
  Grid other = g;
  other.nx = 5;
  EXPECT_THROW(plain.add_new_mass(other, added, {}), std::invalid_argument);
}

TEST(DistressWindow, TheTruthDrawsEachStartInTheWindowAndAgreesWithTheFilter) {
  Flown f = fly("paper-drift-greedy.yaml");
  SearchProblem& problem = f.prepared.problem;
  problem.prior_age = 30.0;
  problem.distress_window = 20.0;  // 530 m of the mean drift
  f.mission = run_mission(problem, *f.prepared.planner);
  TrialOptions t;
  t.trials = 4000;
  const Evaluation e = evaluate_mission(problem, f.mission, t);
  const double p = e.predicted.back();
  const double se = std::sqrt(p * (1.0 - p) / t.trials);
  EXPECT_NEAR(e.empirical.back(), p, 4.0 * se);
  // The window matters: the aged prior is spread along the drift (east).
  SearchProblem without = problem;
  without.distress_window = 0.0;
  EXPECT_GT(aged_prior(problem).grid_covariance()[0], aged_prior(without).grid_covariance()[0] + 1e4);
}
