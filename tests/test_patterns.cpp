#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "castaway/evaluation.hpp"
#include "castaway/patterns.hpp"
#include "castaway/prior.hpp"

using namespace castaway;

TEST(SweepWidth, ADenseTrackOfACertainDiscIsItsDiameter) {
  // p = 1 within R (then a short edge), scans every metre: every target within R + edge is seen.
  const DetectionTable disc(DiscSensor(DiscParameters{1.0, 200.0, 20.0}));
  const double w = sweep_width(disc, 1.0, 1.0);
  EXPECT_GT(w, 2.0 * 200.0);
  EXPECT_LT(w, 2.0 * 220.0);
}

TEST(SweepWidth, SparseScansSeeLess) {
  const DetectionTable radar(RadarSensor{});
  const double dense = sweep_width(radar, 10.0, 1.0), paper = sweep_width(radar, 50.0, 1.0);
  EXPECT_GT(dense, paper);
  // One pass can at most see the whole effective area per scan times the scans: W ≤ A / (V dt) · …
  // and at least the single-scan cookie-cutter diameter 2 √(A / π).
  EXPECT_GT(paper, 2.0 * std::sqrt(radar.sweep_area() / std::numbers::pi));
}

TEST(Patterns, ExpandingSquareLegsGrowEveryOtherLeg) {
  PatternOptions o;
  o.track_spacing = 100.0;
  o.datum = {10.0, -20.0};
  o.orientation = std::numbers::pi / 2.0;  // first leg north
  o.half_extent = {500.0, 500.0};
  const auto w = pattern_waypoints(o);
  ASSERT_GE(w.size(), 6u);
  EXPECT_NEAR(w[0][0], 10.0, 1e-9);
  EXPECT_NEAR(w[0][1], -20.0, 1e-9);
  const double expected[] = {100, 100, 200, 200, 300};
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(std::hypot(w[k + 1][0] - w[k][0], w[k + 1][1] - w[k][1]), expected[k], 1e-9) << "leg " << k;
  EXPECT_NEAR(w[1][1] - w[0][1], 100.0, 1e-9);  // north first
  EXPECT_NEAR(w[2][0] - w[1][0], 100.0, 1e-9);  // then a right turn: east
}

TEST(Patterns, ParallelTracksAreEvenlySpacedAndAlternate) {
  PatternOptions o;
  o.pattern = Pattern::parallel_track;
  o.track_spacing = 250.0;
  o.half_extent = {800.0, 500.0};
  const auto w = pattern_waypoints(o);
  ASSERT_EQ(w.size(), 8u);  // 4 tracks of 2 ends
  for (std::size_t k = 0; k + 2 < w.size(); k += 2) EXPECT_NEAR(w[k + 2][1] - w[k][1], 250.0, 1e-9);
  EXPECT_NEAR(w[0][0], -800.0, 1e-9);
  EXPECT_NEAR(w[2][0], 800.0, 1e-9);  // the second track is flown back
}

TEST(Patterns, SectorTrianglesCloseAtTheDatum) {
  PatternOptions o;
  o.pattern = Pattern::sector;
  o.track_spacing = 100.0;
  const auto w = pattern_waypoints(o);
  ASSERT_EQ(w.size(), 10u);
  for (std::size_t k : {3u, 6u, 9u}) {
    EXPECT_NEAR(w[k][0], 0.0, 1e-9);
    EXPECT_NEAR(w[k][1], 0.0, 1e-9);
  }
  for (std::size_t k = 0; k + 1 < w.size(); ++k)
    EXPECT_NEAR(std::hypot(w[k + 1][0] - w[k][0], w[k + 1][1] - w[k][1]), 300.0, 1e-9);
}

// The acceptance: on the paper's static scenario greedy beats every pattern placed at the
// datum on empirical P_300, by more than the confidence band. Patterns fly the same vehicle.
TEST(Patterns, GreedyBeatsThePatternsOnThePaperScenario) {
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  auto table = std::make_shared<DetectionTable>(RadarSensor{});
  auto motion = std::make_shared<StationaryTarget>();
  MissionOptions mo;
  mo.duration = 300.0;
  TrialOptions t;
  t.trials = 10000;
  auto empirical_pod = [&](Planner& planner) {
    const auto r =
        run_mission(prior, motion, table, VehicleParameters{}, Pose{-900.0, -900.0, 0.0}, planner, mo);
    for (double u : r.turn_rates) EXPECT_LE(std::abs(u), VehicleParameters{}.max_turn_rate + 1e-12);
    const auto e = evaluate_mission(prior, *motion, *table, r, 1.0, t);
    return std::array<double, 3>{e.empirical.back(), e.lower.back(), e.upper.back()};
  };
  GreedyPlanner greedy;
  const auto g300 = empirical_pod(greedy);
  for (Pattern p :
       {Pattern::expanding_square, Pattern::sector, Pattern::parallel_track, Pattern::lawnmower}) {
    PatternOptions o;
    o.pattern = p;
    PatternPlanner planner(o);
    const auto p300 = empirical_pod(planner);
    EXPECT_GT(g300[1], p300[2]) << to_string(p) << ": greedy " << g300[0] << " against " << p300[0];
  }
  RandomWalkPlanner walk(3);
  EXPECT_GT(g300[1], empirical_pod(walk)[2]);
}
