// A search flown one step at a time (Mission): the stages of run_mission called by hand give its
// result to the last bit, in either order of advance and predict, with the planner's commands or
// with commands of the caller's own; and calls out of order are refused, changing nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "castaway/core/mission.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/sensor.hpp"

namespace castaway {
namespace {

//! The paper's search (Sect. 4.4) with a drifting target (the paper's wind, 10° of direction
//! spread) and a second aircraft that launches 5 s in and leaves after 20 s of searching.
SearchProblem drifting_team(double duration) {
  WindDrift drift;
  drift.direction_sd = 10.0 * std::numbers::pi / 180.0;
  SearchProblem problem;
  problem.prior = make_prior_belief(Grid{}, GaussianPrior{});
  problem.motion = std::make_shared<KernelMotion>(drift);
  const auto radar = std::make_shared<const DetectionTable>(RadarSensor{});
  problem.searchers.push_back(make_searcher(VehicleParameters{}, radar, Pose{-900.0, -900.0, 0.0}, "a"));
  Searcher late = make_searcher(VehicleParameters{}, radar, Pose{900.0, 900.0, std::numbers::pi}, "b");
  late.launch_time = 5.0;
  late.endurance = 20.0;
  problem.searchers.push_back(late);
  problem.options.duration = duration;
  problem.options.snapshot_times = {duration / 2.0, duration};
  return problem;
}

void expect_same_steps(const MissionResult& a, const MissionResult& b) {
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].cumulative_pod, b.steps[k].cumulative_pod) << "scan " << k + 1;
    EXPECT_EQ(a.steps[k].no_detection, b.steps[k].no_detection) << "scan " << k + 1;
    EXPECT_EQ(a.steps[k].outside_mass, b.steps[k].outside_mass) << "scan " << k + 1;
  }
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t s = 0; s < a.tracks.size(); ++s) {
    EXPECT_EQ(a.tracks[s].turn_rates, b.tracks[s].turn_rates);
    EXPECT_EQ(a.tracks[s].scanned, b.tracks[s].scanned);
    EXPECT_EQ(a.tracks[s].detected, b.tracks[s].detected);
    ASSERT_EQ(a.tracks[s].poses.size(), b.tracks[s].poses.size());
    EXPECT_EQ(a.tracks[s].poses.back().x, b.tracks[s].poses.back().x);
  }
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  for (std::size_t i = 0; i < a.snapshots.size(); ++i)
    EXPECT_EQ(a.snapshots[i].belief.cell_mass(), b.snapshots[i].belief.cell_mass());
  EXPECT_EQ(a.mttd.lower_bound, b.mttd.lower_bound);
  EXPECT_EQ(a.grid_origins, b.grid_origins);
}

TEST(MissionSteps, StepsCalledByHandInEitherOrderGiveRunMissionsResult) {
  const SearchProblem problem = drifting_team(30.0);
  GreedyPlanner reference;
  const MissionResult flown = run_mission(problem, reference);
  ASSERT_GT(flown.steps.back().cumulative_pod, 0.0);
  for (const bool predict_first : {false, true}) {
    SCOPED_TRACE(predict_first ? "predict, then advance" : "advance, then predict");
    Mission mission(problem);
    GreedyPlanner greedy;
    greedy.reset();
    while (!mission.done()) {
      if (mission.needs_plan(greedy)) (void)mission.plan(greedy);
      if (predict_first) mission.predict();
      mission.advance();
      if (!predict_first) mission.predict();
      (void)mission.observe();
    }
    EXPECT_EQ(mission.result().plans, flown.plans);
    const MissionResult result = mission.finish();
    EXPECT_FALSE(result.interrupted);
    expect_same_steps(result, flown);
  }
}

TEST(MissionSteps, ACallersOwnCommandsFlyAsPlannedOnes) {
  // The commands run_mission flew, given back by hand: the same search, and the same as
  // re-filtering its tracks.
  const SearchProblem problem = drifting_team(20.0);
  GreedyPlanner greedy;
  const MissionResult flown = run_mission(problem, greedy);
  Mission mission(problem);
  for (int k = 0; k < mission.total_steps(); ++k) {
    const std::vector<double> u{flown.tracks[0].turn_rates[k], flown.tracks[1].turn_rates[k]};
    EXPECT_EQ(mission.flies(1), flown.tracks[1].scanned[k]);
    mission.advance(u);
    mission.predict();
    (void)mission.observe();
  }
  const MissionResult result = mission.finish();
  expect_same_steps(result, flown);
  const std::vector<StepRecord> refiltered = filter_tracks(problem, flown.tracks);
  ASSERT_EQ(refiltered.size(), result.steps.size());
  EXPECT_EQ(refiltered.back().cumulative_pod, result.steps.back().cumulative_pod);
  EXPECT_EQ(result.plans, 0);
}

TEST(MissionSteps, CommandsBeyondTheTurnRateLimitAreClampedAsTheMissionClampsThem) {
  SearchProblem problem = drifting_team(3.0);
  problem.searchers.resize(1);
  Mission wild(problem);
  Mission limited(problem);
  const double u_max = problem.searchers[0].vehicle.max_turn_rate;
  wild.advance(std::vector<double>{10.0});
  limited.advance(std::vector<double>{u_max});
  EXPECT_EQ(wild.poses()[0].heading, limited.poses()[0].heading);
  EXPECT_EQ(wild.result().tracks[0].turn_rates[0], u_max);
}

TEST(MissionSteps, CallsOutOfOrderAreRefusedAndChangeNothing) {
  SearchProblem problem = drifting_team(2.0);
  problem.searchers[1].launch_time = 0.0;
  Mission mission(problem);
  GreedyPlanner greedy;
  EXPECT_THROW((void)mission.observe(), std::logic_error);  // nothing flown nor predicted
  EXPECT_THROW(mission.advance(), std::logic_error);        // no plan yet
  EXPECT_THROW(mission.advance(std::vector<double>{0.0}), std::invalid_argument);  // team of two
  mission.predict();
  EXPECT_THROW(mission.predict(), std::logic_error);           // predicted twice
  EXPECT_THROW((void)mission.plan(greedy), std::logic_error);  // within a step
  EXPECT_THROW((void)mission.observe(), std::logic_error);     // not flown
  EXPECT_EQ(mission.step(), 0);
  mission.advance(std::vector<double>{0.0, 0.0});
  EXPECT_THROW(mission.advance(std::vector<double>{0.0, 0.0}), std::logic_error);  // flown twice
  EXPECT_EQ(mission.observe().step, 1);
  EXPECT_EQ(mission.time(), 1.0);
  (void)mission.plan(greedy);
  mission.advance();
  mission.predict();
  (void)mission.observe();
  EXPECT_TRUE(mission.done());
  EXPECT_THROW(mission.advance(), std::logic_error);  // every step flown
  EXPECT_THROW((void)mission.plan(greedy), std::logic_error);
  EXPECT_EQ(mission.result().steps.size(), 2u);
  const MissionResult result = mission.finish();
  EXPECT_EQ(result.plans, 1);
  EXPECT_THROW((void)mission.step(), std::logic_error);  // spent
  EXPECT_NO_THROW((void)mission.problem().options.duration);
}

TEST(MissionSteps, AMissionFinishedEarlyIsInterruptedWithTheMeanTimeOfItsSteps) {
  const SearchProblem problem = drifting_team(30.0);
  Mission mission(problem);
  for (int k = 0; k < 4; ++k) {
    mission.advance(std::vector<double>{0.3, 0.0});
    mission.predict();
    (void)mission.observe();
  }
  const MissionResult result = mission.finish();
  EXPECT_TRUE(result.interrupted);
  ASSERT_EQ(result.steps.size(), 4u);
  EXPECT_EQ(result.mttd.lower_bound, mean_time_to_detection(result.steps, problem.options.dt).lower_bound);
  EXPECT_GT(result.mttd.lower_bound, 0.0);
}

TEST(MissionSteps, ADecentralisedSearchIsLeftToRunMission) {
  SearchProblem problem = drifting_team(5.0);
  problem.communication = Communication{};
  EXPECT_THROW(Mission{problem}, std::invalid_argument);
  problem.communication.reset();
  problem.options.dt = -1.0;
  EXPECT_THROW(Mission{problem}, std::invalid_argument);
}

}  // namespace
}  // namespace castaway
