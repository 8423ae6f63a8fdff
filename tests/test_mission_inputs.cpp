// Information from outside the team's scans, added between the steps of a Mission (what the
// search console's operator sends): mixtures and evidence keep the filter's normaliser and obey
// their closed forms; a searcher that joins later flies as one that was in the team from the
// start with that launch time, to the last bit; a searcher whose search ends neither moves nor
// scans again; and refused calls change nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "castaway/core/mission.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/sensor.hpp"

namespace castaway {
namespace {

std::shared_ptr<const DetectionTable> radar() {
  return std::make_shared<const DetectionTable>(RadarSensor{});
}

//! The paper's search with a drifting target and one aircraft.
SearchProblem drifting_search(double duration) {
  WindDrift drift;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  SearchProblem problem;
  problem.prior = make_prior_belief(Grid{}, GaussianPrior{});
  problem.motion = std::make_shared<KernelMotion>(drift);
  problem.searchers.push_back(make_searcher(VehicleParameters{}, radar(), Pose{-900.0, -900.0, 0.0}, "a"));
  problem.options.duration = duration;
  return problem;
}

void fly_straight(Mission& mission, int steps) {
  for (int i = 0; i < steps && !mission.done(); ++i) {
    std::vector<double> turns(mission.poses().size(), 0.05);
    mission.advance(turns);
    mission.predict();
    (void)mission.observe();
  }
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(MissionInputs, MixingInASightingFollowsItsClosedFormAndKeepsTheNormaliser) {
  Mission mission(drifting_search(20.0));
  fly_straight(mission, 5);
  const Belief before = mission.filter().belief();
  const double total = before.total_mass();
  GaussianPrior sighting;
  sighting.mean = {300.0, -200.0};
  sighting.covariance = {150.0 * 150.0, 0.0, 150.0 * 150.0};
  const Belief c = make_prior_belief(before.grid(), sighting);
  const double weight = 0.3;
  mission.mix_in(c.cell_mass(), c.outside_mass(), weight);
  const Belief& after = mission.filter().belief();
  EXPECT_NEAR(after.total_mass(), total, 1e-14 * total);
  const double c_total = c.total_mass();
  double worst = 0.0;
  for (std::size_t i = 0; i < c.cell_mass().size(); ++i) {
    const double expected =
        (1.0 - weight) * before.cell_mass()[i] + weight * total * c.cell_mass()[i] / c_total;
    worst = std::max(worst, std::abs(after.cell_mass()[i] - expected));
  }
  EXPECT_LT(worst, 1e-16);
  // The mission flies on from the mixture: the sighting's mass is searched like any other.
  EXPECT_EQ(mission.step(), 5);
  fly_straight(mission, 3);
  EXPECT_EQ(mission.step(), 8);
}

TEST(MissionInputs, WeighingByAnotherUnitsSearchRemovesItsPodInsideAndRenormalises) {
  Mission mission(drifting_search(20.0));
  fly_straight(mission, 3);
  const Belief before = mission.filter().belief();
  const Grid& grid = before.grid();
  const double pod = 0.8;
  std::vector<double> likelihood(grid.cell_count(), 1.0);
  double inside = 0.0;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i)
      if (grid.center_x(i) > 0.0) {
        likelihood[grid.index(i, j)] = 1.0 - pod;
        inside += before.mass(i, j);
      }
  const double total = before.total_mass();
  const double removed = mission.weigh(likelihood, 1.0);
  EXPECT_NEAR(removed, pod * inside / total, 1e-14);
  const Belief& after = mission.filter().belief();
  EXPECT_NEAR(after.total_mass(), total, 1e-13 * total);
  // Bayes: the odds of any two cells change by the ratio of their likelihoods.
  const int i_in = grid.nx - 3, i_out = 2, j = grid.ny / 2;
  ASSERT_GT(before.mass(i_in, j), 0.0);
  ASSERT_GT(before.mass(i_out, j), 0.0);
  EXPECT_NEAR((after.mass(i_in, j) / after.mass(i_out, j)) / (before.mass(i_in, j) / before.mass(i_out, j)),
              1.0 - pod, 1e-12);
  // The team's own detection record is not the other unit's.
  EXPECT_EQ(mission.filter().cumulative_pod(), mission.result().steps.back().cumulative_pod);
}

TEST(MissionInputs, RefusedEvidenceChangesNothing) {
  Mission mission(drifting_search(10.0));
  fly_straight(mission, 2);
  const std::vector<double> before = mission.filter().belief().cell_mass();
  const std::size_t n = before.size();
  EXPECT_THROW((void)mission.weigh(std::vector<double>(n - 1, 1.0), 1.0), std::invalid_argument);
  EXPECT_THROW((void)mission.weigh(std::vector<double>(n, 1.5), 1.0), std::invalid_argument);
  EXPECT_THROW((void)mission.weigh(std::vector<double>(n, 0.0), 0.0), std::invalid_argument);
  EXPECT_THROW(mission.mix_in(std::vector<double>(n, 1.0), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(mission.mix_in(std::vector<double>(n, 1.0), 0.0, 1.5), std::invalid_argument);
  EXPECT_THROW(mission.mix_in(std::vector<double>(n, 0.0), 0.0, 0.5), std::invalid_argument);
  std::vector<double> bad(n, 1.0);
  bad[7] = std::nan("");
  EXPECT_THROW(mission.mix_in(bad, 0.0, 0.5), std::invalid_argument);
  mission.advance(std::vector<double>{0.0});
  EXPECT_THROW(mission.mix_in(std::vector<double>(n, 1.0), 0.0, 0.5), std::logic_error);
  EXPECT_THROW((void)mission.weigh(std::vector<double>(n, 1.0), 1.0), std::logic_error);
  EXPECT_EQ(mission.filter().belief().cell_mass(), before);
}

TEST(MissionInputs, ASearcherThatJoinsLaterFliesAsOneLaunchedThenFromTheStart) {
  const int join = 6, steps = 15;
  SearchProblem together = drifting_search(steps);
  Searcher late = make_searcher(VehicleParameters{}, radar(), Pose{900.0, 900.0, std::numbers::pi}, "b");
  late.launch_time = join;
  together.searchers.push_back(late);
  Mission reference(together);
  Mission joined(drifting_search(steps));
  fly_straight(reference, join);
  fly_straight(joined, join);
  late.launch_time = 0.0;  // moved to the next step's start
  joined.add_searcher(late);
  EXPECT_EQ(joined.problem().searchers.back().launch_time, join);
  fly_straight(reference, steps);
  fly_straight(joined, steps);
  const MissionResult a = reference.finish(), b = joined.finish();
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k)
    EXPECT_EQ(a.steps[k].cumulative_pod, b.steps[k].cumulative_pod);
  ASSERT_EQ(b.tracks.size(), 2u);
  EXPECT_EQ(a.tracks[1].scanned, b.tracks[1].scanned);
  EXPECT_EQ(a.tracks[1].detected, b.tracks[1].detected);
  EXPECT_EQ(b.tracks[1].poses.size(), b.tracks[0].poses.size());
  EXPECT_EQ(a.tracks[1].poses.back().x, b.tracks[1].poses.back().x);
  EXPECT_GT(sum(b.tracks[1].detected), 0.0);
}

TEST(MissionInputs, ASearcherIsRefusedAsTheProblemWouldRefuseItAndNothingChanges) {
  Mission mission(drifting_search(10.0));
  fly_straight(mission, 2);
  Searcher twin = make_searcher(VehicleParameters{}, radar(), Pose{0.0, 0.0, 0.0}, "a");
  EXPECT_THROW(mission.add_searcher(twin), std::invalid_argument);
  Searcher slow = make_searcher(VehicleParameters{}, radar(), Pose{0.0, 0.0, 0.0}, "b");
  slow.vehicle.speed = -1.0;
  EXPECT_THROW(mission.add_searcher(slow), std::invalid_argument);
  EXPECT_EQ(mission.problem().searchers.size(), 1u);
  EXPECT_EQ(mission.result().tracks.size(), 1u);
  fly_straight(mission, 2);
  EXPECT_EQ(mission.step(), 4);
}

TEST(MissionInputs, ASearcherWhoseSearchEndsNeitherMovesNorScansAgainAndPlannersKnowIt) {
  SearchProblem problem = drifting_search(20.0);
  problem.searchers.push_back(make_searcher(VehicleParameters{}, radar(), Pose{900.0, 900.0, 0.0}, "b"));
  Mission mission(problem);
  GreedyPlanner greedy;
  for (int k = 0; k < 20; ++k) {
    if (k == 8) {
      mission.end_search(1);
      mission.request_plan();
    }
    if (mission.needs_plan(greedy)) (void)mission.plan(greedy);
    mission.advance();
    mission.predict();
    (void)mission.observe();
  }
  const MissionResult& result = mission.result();
  const Track& b = result.tracks[1];
  for (int k = 0; k < 20; ++k) EXPECT_EQ(b.scanned[k], k < 8) << "step " << k + 1;
  EXPECT_EQ(b.poses[8].x, b.poses.back().x);
  EXPECT_EQ(b.poses[8].y, b.poses.back().y);
  EXPECT_EQ(sum(std::vector<double>(b.detected.begin() + 8, b.detected.end())), 0.0);
  EXPECT_GT(sum(std::vector<double>(b.detected.begin(), b.detected.begin() + 8)), 0.0);
  EXPECT_FALSE(mission.flies(1));
  EXPECT_THROW(mission.end_search(2), std::out_of_range);
}

TEST(MissionInputs, AReplanRequestIsHonouredOnceByTheNextPlan) {
  Mission mission(drifting_search(20.0));
  PiecewiseConstantOptions options;
  options.parameters = 2;
  options.steps_per_parameter = 5;
  PiecewiseConstantPlanner planner(options);
  (void)mission.plan(planner);
  mission.advance();
  mission.predict();
  (void)mission.observe();
  EXPECT_FALSE(mission.needs_plan(planner));
  mission.request_plan();
  EXPECT_TRUE(mission.needs_plan(planner));
  (void)mission.plan(planner);
  EXPECT_FALSE(mission.needs_plan(planner));
}

}  // namespace
}  // namespace castaway
