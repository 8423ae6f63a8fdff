#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "castaway/core/filter.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"

using namespace castaway;

namespace {
std::shared_ptr<const DetectionTable> radar_table() {
  return std::make_shared<DetectionTable>(RadarSensor{});
}
std::shared_ptr<const MotionModel> stationary() { return std::make_shared<StationaryTarget>(); }
}  // namespace

TEST(SearchFilter, NoDetectionUpdateConservesMassAndStaysNonNegative) {
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  SearchFilter f(make_prior_belief(g, GaussianPrior{}), stationary(), radar_table());
  double log_q = 0.0;
  double previous_pod = 0.0;
  double sum_p = 0.0;
  for (int k = 1; k <= 150; ++k) {
    const double x = -900.0 + 12.0 * k, y = -900.0 + 9.0 * k;
    const StepRecord r = f.observe_no_detection(x, y, k);
    // Unnormalised between predictions (a stationary target has none): the total is Π q_i.
    ASSERT_NEAR(f.belief().total_mass(), std::exp(log_q) * r.no_detection, 1e-12) << "step " << k;
    ASSERT_NEAR(f.normalized_belief().total_mass(), 1.0, 1e-12) << "step " << k;
    for (double m : f.belief().cell_mass()) ASSERT_GE(m, 0.0);
    ASSERT_GT(r.no_detection, 0.0);
    ASSERT_LE(r.no_detection, 1.0);
    log_q += std::log(r.no_detection);
    // Eq. (6)–(9): P_k = 1 − Π q_i, p_k = Q_{k−1} (1 − q_k), P_k = P_{k−1} + p_k, monotone.
    ASSERT_NEAR(r.cumulative_pod, 1.0 - std::exp(log_q), 1e-12);
    ASSERT_NEAR(r.first_detection, std::exp(log_q - std::log(r.no_detection)) * (1.0 - r.no_detection),
                1e-12);
    sum_p += r.first_detection;
    ASSERT_NEAR(r.cumulative_pod, sum_p, 1e-12);
    ASSERT_GE(r.cumulative_pod, previous_pod);
    previous_pod = r.cumulative_pod;
  }
  EXPECT_GT(previous_pod, 0.3);
}

TEST(SearchFilter, OutsideMassIsCarriedNotRenormalisedAway) {
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);  // holds only part of the prior
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  ASSERT_GT(prior.outside_mass(), 0.3);
  SearchFilter f(prior, stationary(), radar_table());
  const StepRecord r = f.observe_no_detection(0.0, 0.0, 1.0);
  EXPECT_NEAR(r.outside_mass, prior.outside_mass() / r.no_detection, 1e-12);
  EXPECT_GT(r.outside_mass, prior.outside_mass());
}

TEST(SearchFilter, LogSpaceBookkeepingSurvivesPastTheSmallestDouble) {
  // All mass in one cell right under a disc sensor of p = 0.9: q_k = 0.1 every scan, so
  // Q_400 = 1e-400, far below the smallest double.
  const Grid g{0.0, 0.0, 10.0, 1, 1};
  SearchFilter f(Belief(g, {1.0}, 0.0), stationary(),
                 std::make_shared<DetectionTable>(DiscSensor(DiscParameters{0.9, 50.0, 10.0})));
  std::vector<StepRecord> log;
  for (int k = 1; k <= 400; ++k) log.push_back(f.observe_no_detection(5.0, 5.0, k));
  EXPECT_NEAR(f.log_no_detection(), 400.0 * std::log(0.1), 1e-9);
  EXPECT_FALSE(std::isnan(log.back().first_detection));
  EXPECT_EQ(log.back().cumulative_pod, 1.0);
  // Normalised whenever the total falls below kNormaliseBelow: far from underflow.
  EXPECT_GE(f.belief().total_mass(), 0.1 * SearchFilter::kNormaliseBelow);
  EXPECT_NEAR(f.normalized_belief().total_mass(), 1.0, 1e-12);
  // Geometric first-detection times: MTTD = dt / (1 − q) exactly, and the tail model is exact.
  const auto m = mean_time_to_detection(log, 1.0);
  EXPECT_NEAR(m.estimate, 1.0 / 0.9, 1e-12);
  EXPECT_NEAR(m.tail_hazard, 0.9, 1e-12);
}

TEST(SearchFilter, MeanTimeToDetectionTailModel) {
  // q = 0.99 for 50 scans: the sum within the search plus a geometric tail equals 1/(1 − q).
  const Grid g{0.0, 0.0, 10.0, 1, 1};
  SearchFilter f(Belief(g, {1.0}, 0.0), stationary(),
                 std::make_shared<DetectionTable>(DiscSensor(DiscParameters{0.01, 50.0, 10.0})));
  std::vector<StepRecord> log;
  for (int k = 1; k <= 50; ++k) log.push_back(f.observe_no_detection(5.0, 5.0, 2.0 * k));
  const auto m = mean_time_to_detection(log, 2.0);
  EXPECT_NEAR(m.estimate, 2.0 / 0.01, 1e-9);
  EXPECT_LT(m.lower_bound, m.estimate);
  EXPECT_NEAR(m.undetected, std::pow(0.99, 50), 1e-12);
  EXPECT_NEAR(m.lower_bound, m.within_search + m.undetected * 102.0, 1e-9);
}

TEST(SearchFilter, CertainDetectionGivesZeroQWithoutNaN) {
  const Grid g{0.0, 0.0, 10.0, 2, 1};
  SearchFilter f(Belief(g, {0.5, 0.5}, 0.0), stationary(),
                 std::make_shared<DetectionTable>(DiscSensor(DiscParameters{1.0, 100.0, 10.0})));
  const StepRecord r = f.observe_no_detection(10.0, 5.0, 1.0);
  EXPECT_EQ(r.no_detection, 0.0);
  EXPECT_EQ(r.cumulative_pod, 1.0);
  EXPECT_EQ(r.first_detection, 1.0);
  EXPECT_FALSE(std::isnan(f.log_no_detection()));
}

TEST(SearchFilter, DetectionUpdateIsPriorTimesLikelihood) {
  const Grid g = Grid::centered(0.0, 0.0, 2000.0, 2000.0, 50.0);
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  const RadarSensor radar;
  SearchFilter f(prior, stationary(), std::make_shared<DetectionTable>(radar, 1e-9));
  const double p = f.observe_detection(200.0, 100.0);
  double z = 0.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      z += prior.mass(i, j) *
           radar.detection_probability(std::hypot(g.center_x(i) - 200.0, g.center_y(j) - 100.0));
  EXPECT_NEAR(p, z / prior.total_mass(), 2e-4 * z);  // tabulated likelihood: linear in r²
  const int i = 30, j = 25;
  const double expected =
      prior.mass(i, j) *
      radar.detection_probability(std::hypot(g.center_x(i) - 200.0, g.center_y(j) - 100.0)) / z;
  EXPECT_NEAR(f.belief().mass(i, j), expected, 2e-4 * expected);
  EXPECT_NEAR(f.belief().total_mass(), 1.0, 1e-12);
  EXPECT_EQ(f.belief().outside_mass(), 0.0);
}

TEST(SearchFilter, ABeliefThatHasLeftTheGridEntirelyIsNeverDetected) {
  // All the mass off the grid (drifted away): every scan sees nothing, q_k = 1, P stays put.
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  SearchFilter f(Belief(g, std::vector<double>(g.cell_count(), 0.0), 1.0), stationary(), radar_table());
  for (int k = 1; k <= 20; ++k) {
    const StepRecord r = f.observe_no_detection(0.0, 0.0, k);
    ASSERT_EQ(r.no_detection, 1.0);
    ASSERT_EQ(r.cumulative_pod, 0.0);
    ASSERT_EQ(r.outside_mass, 1.0);
  }
}

TEST(Prior, AZeroWidthPriorIsRefusedAndANarrowOneFillsOneCell) {
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  GaussianPrior point;
  point.mean = {12.0, -37.0};
  point.covariance = {0.0, 0.0, 0.0};
  EXPECT_THROW((void)make_prior_belief(g, point), std::invalid_argument);
  point.covariance = {1e-6, 0.0, 1e-6};  // a millimetre: a known position
  const Belief b = make_prior_belief(g, point);
  const auto c = g.cell_of(12.0, -37.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(b.mass(c->i, c->j), 1.0, 1e-12);
}

TEST(SearchFilter, PredictionAheadIsWhatPredictGivesAndIsMadeOnce) {
  // The filter's look-ahead prediction serves the planner, then becomes the filter's own: the
  // beliefs are those of predicting in place, and greedy plans the same on it.
  const Grid g = Grid::centered(0.0, 0.0, 3000.0, 3000.0, 25.0);
  WindDrift drift;
  drift.direction_sd = 0.2;
  auto motion = std::make_shared<KernelMotion>(drift, ConvolutionMethod::automatic, true);
  SearchFilter ahead(make_prior_belief(g, GaussianPrior{}), motion, radar_table());
  SearchFilter in_place(make_prior_belief(g, GaussianPrior{}), motion, radar_table());
  const VehicleParameters vehicle;
  GreedyPlanner with_prediction, without;
  Pose pose{-900.0, -900.0, 0.0};
  for (int k = 1; k <= 20; ++k) {
    const Belief& predicted = ahead.prediction(1.0);
    EXPECT_EQ(&ahead.prediction(1.0), &predicted);                   // made once
    EXPECT_NE(predicted.grid().x_min, ahead.belief().grid().x_min);  // the frame moved; the posterior did not
    const SearcherState s1{ahead.detection(), vehicle, pose, {}}, s2{in_place.detection(), vehicle, pose, {}};
    PlanningProblem p1{ahead.belief(), *motion, std::span(&s1, 1), 1.0, 100};
    p1.predicted = &predicted;
    PlanningProblem p2{in_place.belief(), *motion, std::span(&s2, 1), 1.0, 100};
    const double u = with_prediction.plan(p1).controls.front().front();
    ASSERT_EQ(u, without.plan(p2).controls.front().front()) << "step " << k;
    pose = advance(pose, u, vehicle.speed, 1.0);
    ahead.predict(1.0);
    in_place.predict(1.0);
    ASSERT_EQ(ahead.belief().cell_mass(), in_place.belief().cell_mass()) << "step " << k;
    ASSERT_EQ(ahead.belief().grid().x_min, in_place.belief().grid().x_min);
    const StepRecord a = ahead.observe_no_detection(pose.x, pose.y, k);
    const StepRecord b = in_place.observe_no_detection(pose.x, pose.y, k);
    ASSERT_EQ(a.no_detection, b.no_detection);
  }
  EXPECT_GT(ahead.cumulative_pod(), 0.01);
  // After an update the old look-ahead is stale and is made again.
  const Belief expected = [&] {
    // The prediction normalises the (unnormalised) posterior in its pass.
    Belief b = ahead.belief();
    MotionWorkspace w;
    w.predict(*motion, b, 0.0, 1.0, 1.0 / b.total_mass());
    return b;
  }();
  EXPECT_EQ(ahead.prediction(1.0).cell_mass(), expected.cell_mass());
  // A stationary target's prediction is its belief.
  SearchFilter still(make_prior_belief(g, GaussianPrior{}), stationary(), radar_table());
  EXPECT_EQ(&still.prediction(1.0), &still.belief());
}

// A scan that sees no mass detects nothing: P stays exactly +0, not −0 (which the outputs would
// print as "-0" and "-0.000").
TEST(SearchFilter, AScanThatSeesNoMassLeavesPAtPositiveZero) {
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  SearchFilter f(make_prior_belief(g, GaussianPrior{}), stationary(), radar_table());
  const StepRecord r = f.observe_no_detection(1e6, 1e6, 1.0);  // far from every cell
  EXPECT_EQ(r.first_detection, 0.0);
  EXPECT_EQ(r.cumulative_pod, 0.0);
  EXPECT_FALSE(std::signbit(r.cumulative_pod));
}
