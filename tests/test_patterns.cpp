#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/core/prior.hpp"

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
    const SearchProblem problem{
        prior, motion, {make_searcher(VehicleParameters{}, table, Pose{-900.0, -900.0, 0.0})}, mo};
    const auto r = run_mission(problem, planner);
    for (double u : r.track().turn_rates) EXPECT_LE(std::abs(u), VehicleParameters{}.max_turn_rate + 1e-12);
    const auto e = evaluate_mission(problem, r, t);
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

// Issue 9: work and memory bounded whatever the numbers.

TEST(Patterns, ASpacingThatWouldTakeTooManyWaypointsIsRefusedNamingIt) {
  for (const Pattern p : {Pattern::expanding_square, Pattern::parallel_track, Pattern::lawnmower}) {
    PatternOptions o;
    o.pattern = p;
    o.track_spacing = 1e-6;  // ~10^9 legs over a 2 km area
    try {
      o.validate();
      FAIL() << to_string(p);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("PatternOptions.track_spacing:", 0), 0u) << e.what();
    }
    EXPECT_THROW(PatternPlanner{o}, std::invalid_argument);
    EXPECT_THROW((void)pattern_waypoints(o), std::invalid_argument);
    // A spacing that gives half the cap is laid in full.
    o.track_spacing = 8000.0 / static_cast<double>(PatternOptions::kMaxWaypoints);
    const auto w = pattern_waypoints(o);
    EXPECT_GE(w.size(), PatternOptions::kMaxWaypoints / 2) << to_string(p);
    EXPECT_LE(w.size(), PatternOptions::kMaxWaypoints / 2 + 3) << to_string(p);
  }
  PatternOptions sector;
  sector.pattern = Pattern::sector;
  sector.track_spacing = 1e-6;  // ten waypoints whatever the spacing
  EXPECT_EQ(pattern_waypoints(sector).size(), 10u);
  // And the other limits, named as the scenario names them.
  PatternOptions far;
  far.datum = {1e8, 0.0};
  EXPECT_THROW(far.validate(), std::invalid_argument);
  far = PatternOptions{};
  far.half_extent = {1e300, 1000.0};
  try {
    far.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("PatternOptions.half_extent:", 0), 0u) << e.what();
  }
}

TEST(Patterns, ResolveGivesTheSpacingThePlannerFliesAndRefusesABlindSensor) {
  const DetectionTable radar(RadarSensor{});
  PatternOptions o;
  o.pattern = Pattern::sector;
  const PatternOptions resolved = resolve_pattern(o, radar, 50.0, 1.0);
  EXPECT_DOUBLE_EQ(resolved.track_spacing, sweep_width(radar, 50.0, 1.0));
  EXPECT_DOUBLE_EQ(resolved.sector_radius, 3.0 * resolved.track_spacing);
  // The planner lays the same pattern on its first plan.
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  const StationaryTarget motion;
  const VehicleParameters vehicle;
  PatternPlanner planner(o);
  (void)planner.plan(SoloPlanningProblem(prior, motion, radar, vehicle, Pose{}, 1.0, 10));
  EXPECT_EQ(planner.waypoints(), pattern_waypoints(resolved));
  // A given spacing is kept as given.
  o.track_spacing = 300.0;
  EXPECT_EQ(resolve_pattern(o, radar, 50.0, 1.0).track_spacing, 300.0);
  // A sensor that sweeps nothing cannot set the spacing: refused before a mission starts.
  RadarParameters blind;
  blind.d_std = 1e-300;
  const DetectionTable nothing((RadarSensor(blind)));
  o.track_spacing = 0.0;
  try {
    (void)resolve_pattern(o, nothing, 50.0, 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("PatternOptions.track_spacing:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("sweeps nothing"), std::string::npos) << e.what();
  }
  PatternPlanner blind_planner(o);
  EXPECT_THROW(
      (void)blind_planner.plan(SoloPlanningProblem(prior, motion, nothing, vehicle, Pose{}, 1.0, 10)),
      std::invalid_argument);
}

TEST(SweepWidth, DenseScansOfASlowVehicleTakeBoundedWork) {
  // A vehicle at 1 µm/s scans the window 10^9 times a pass: summed scan by scan that took hours.
  const DetectionTable disc(DiscSensor(DiscParameters{1.0, 200.0, 20.0}));
  const double slow = sweep_width(disc, 1e-6, 1.0);
  EXPECT_GT(slow, 2.0 * 200.0);
  EXPECT_LT(slow, 2.0 * 220.0);
  // Either side of the switch to the integral the two sums agree: a partial disc, scans just
  // denser and just sparser than kMaxSweepScans a side.
  const DetectionTable faint(DiscSensor(DiscParameters{0.01, 200.0, 50.0}));
  const double r = faint.window_radius();
  const double sparse = sweep_width(faint, r / (kMaxSweepScans - 2), 1.0);
  const double dense = sweep_width(faint, r / (kMaxSweepScans + 2), 1.0);
  EXPECT_NEAR(dense, sparse, 2e-3 * sparse);
}

TEST(RandomWalk, AHugeHoldPlansOnlyTheStepsLeft) {
  EXPECT_THROW(RandomWalkPlanner(1, 0), std::invalid_argument);
  EXPECT_THROW(RandomWalkPlanner(1, std::numeric_limits<int>::max()), std::invalid_argument);
  RandomWalkPlanner walk(1, RandomWalkPlanner::kMaxHold);  // used to allocate 8 GB of commands
  EXPECT_EQ(walk.replan_period(), RandomWalkPlanner::kMaxHold);
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  const StationaryTarget motion;
  const DetectionTable radar(RadarSensor{});
  const VehicleParameters vehicle;
  const Plan plan = walk.plan(SoloPlanningProblem(prior, motion, radar, vehicle, Pose{}, 1.0, 7));
  ASSERT_EQ(plan.controls[0].size(), 7u);
  for (double u : plan.controls[0]) EXPECT_EQ(u, plan.controls[0].front());
}

TEST(Patterns, PlacedOverThePriorAlongTheDrift) {
  // IAMSAR's placement, with no scenario file: the datum at the prior's mean, the legs along the
  // drift, the area two standard deviations along and across them.
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  const GaussianPrior gaussian{{300.0, -200.0}, {400.0 * 400.0, 0.0, 100.0 * 100.0}};
  PatternOptions square;
  const PatternOptions north = place_pattern(square, gaussian, g, std::numbers::pi / 2);
  EXPECT_EQ(north.datum, (std::array<double, 2>{300.0, -200.0}));
  EXPECT_DOUBLE_EQ(north.orientation, std::numbers::pi / 2);
  EXPECT_NEAR(north.half_extent[0], 200.0, 1e-9);  // along the tracks: north, σ_y = 100 m
  EXPECT_NEAR(north.half_extent[1], 800.0, 1e-9);  // across: east, σ_x = 400 m
  PatternOptions mower;
  mower.pattern = Pattern::lawnmower;
  const PatternOptions east = place_pattern(mower, gaussian, g, std::numbers::pi / 2);
  EXPECT_EQ(east.orientation, 0.0);  // a lawnmower's tracks run east whatever the drift
  EXPECT_NEAR(east.half_extent[0], 800.0, 1e-9);
  EXPECT_EQ(place_pattern(square, gaussian, g, std::nullopt).orientation, 0.0);  // no drift: east
  // A rectangle's centre; the fields not placed keep their values.
  square.half_extent = {123.0, 456.0};
  const PatternOptions kept =
      place_pattern(square, RectanglePrior{{-500.0, 100.0}, {300.0, 500.0}}, g, 1.0, {true, false, false});
  EXPECT_EQ(kept.datum, (std::array<double, 2>{-100.0, 300.0}));
  EXPECT_EQ(kept.orientation, 0.0);
  EXPECT_EQ(kept.half_extent, (std::array<double, 2>{123.0, 456.0}));
}
