// Re-filtering tracks (filter_tracks).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "castaway/core/mission.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {
namespace {

const std::filesystem::path kSource = CASTAWAY_SOURCE_DIR;
const std::filesystem::path kExamples = kSource / "examples";

struct Flown {
  PreparedScenario prepared;
  MissionResult result;
};

Flown fly(const Scenario& scenario) {
  Flown f{prepare(scenario), {}};
  f.result = run_mission(f.prepared.problem, *f.prepared.planner);
  return f;
}

Scenario shortened(const std::string& example, double duration) {
  Scenario s = load_scenario_file((kExamples / example).string());
  s.duration = duration;
  s.report_times = {duration};
  s.snapshot_times = {};
  return s;
}

void expect_same_steps(const std::vector<StepRecord>& a, const std::vector<StepRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k + 1));
    EXPECT_EQ(a[k].step, b[k].step);
    EXPECT_EQ(a[k].time, b[k].time);
    EXPECT_EQ(a[k].no_detection, b[k].no_detection);
    EXPECT_EQ(a[k].first_detection, b[k].first_detection);
    EXPECT_EQ(a[k].cumulative_pod, b[k].cumulative_pod);
    EXPECT_EQ(a[k].log_no_detection, b[k].log_no_detection);
    EXPECT_EQ(a[k].outside_mass, b[k].outside_mass);
  }
}

TEST(FilterTracks, RefilteringRunMissionsTracksReproducesItsStepsExactly) {
  for (const char* example : {"paper-drift-greedy.yaml", "paper-drift-team.yaml"}) {
    SCOPED_TRACE(example);
    const Flown f = fly(shortened(example, 120.0));
    ASSERT_GT(f.result.steps.back().cumulative_pod, 0.0);
    expect_same_steps(filter_tracks(f.prepared.problem, f.result.tracks), f.result.steps);
  }
}

TEST(FilterTracks, OtherTracksGiveOtherSteps) {
  const Flown f = fly(shortened("paper-drift-greedy.yaml", 60.0));
  std::vector<Track> moved = f.result.tracks;
  for (Pose& p : moved.front().poses) p.x += 500.0;
  EXPECT_NE(filter_tracks(f.prepared.problem, moved).back().cumulative_pod,
            f.result.steps.back().cumulative_pod);
  // No scan at all: nothing found.
  std::vector<Track> idle = f.result.tracks;
  idle.front().scanned.assign(idle.front().scanned.size(), false);
  EXPECT_EQ(filter_tracks(f.prepared.problem, idle).back().cumulative_pod, 0.0);
}

TEST(FilterTracks, ThrowsForAWrongNumberOfTracksPosesOrFlags) {
  const Flown f = fly(shortened("paper-drift-team.yaml", 20.0));
  const SearchProblem& problem = f.prepared.problem;
  std::vector<Track> one(f.result.tracks.begin(), f.result.tracks.begin() + 1);
  EXPECT_THROW((void)filter_tracks(problem, one), std::invalid_argument);
  std::vector<Track> short_poses = f.result.tracks;
  short_poses[1].poses.pop_back();
  EXPECT_THROW((void)filter_tracks(problem, short_poses), std::invalid_argument);
  std::vector<Track> long_flags = f.result.tracks;
  long_flags[0].scanned.push_back(true);
  EXPECT_THROW((void)filter_tracks(problem, long_flags), std::invalid_argument);
}

}  // namespace
}  // namespace castaway
