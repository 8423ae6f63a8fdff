#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "castaway/report.hpp"

using namespace castaway;

namespace {
MissionResult short_mission(const Scenario& s) { return run_scenario(s); }

Scenario short_scenario() {
  Scenario s = paper_scenario();
  s.duration = 40.0;
  s.report_times = {10.0, 40.0};
  s.snapshot_times = {20.0, 40.0};
  return s;
}
}  // namespace

TEST(Report, SummaryJsonHoldsEveryStep) {
  const Scenario s = short_scenario();
  const MissionResult r = short_mission(s);
  const auto j = summary_json(s, r);
  ASSERT_EQ(j["steps"]["q"].size(), 40u);
  ASSERT_EQ(j["steps"]["P"].size(), 40u);
  ASSERT_EQ(j["poses"].size(), 41u);
  ASSERT_EQ(j["turn_rates_rad_s"].size(), 40u);
  EXPECT_DOUBLE_EQ(j["steps"]["P"][39].get<double>(), r.steps.back().cumulative_pod);
  EXPECT_DOUBLE_EQ(j["result"]["cumulative_pod_at"]["40"].get<double>(), r.cumulative_pod_at(40.0));
  EXPECT_EQ(j["scenario"]["yaml"].get<std::string>(), s.text);
  EXPECT_GT(j["timing_s"]["wall"].get<double>(), 0.0);
  // p_k sums to P_K.
  double sum = 0.0;
  for (const auto& p : j["steps"]["p"]) sum += p.get<double>();
  EXPECT_NEAR(sum, r.steps.back().cumulative_pod, 1e-12);
}

TEST(Report, TrajectoryCsvHasAHeaderAndOneRowPerPose) {
  const Scenario s = short_scenario();
  const MissionResult r = short_mission(s);
  std::istringstream csv(trajectory_csv(r));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "step,time_s,x_m,y_m,heading_rad,turn_rate_rad_s,q,p,P");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 41);
}

TEST(Report, WritesAllOutputsAtomically) {
  const Scenario s = short_scenario();
  const MissionResult r = short_mission(s);
  const auto dir = std::filesystem::temp_directory_path() / "castaway_test_report";
  std::filesystem::remove_all(dir);
  write_mission_outputs(dir, s, r);
  for (const char* f :
       {"summary.json", "trajectory.csv", "detection.png", "belief_t0020s.png", "belief_t0040s.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temporary file left: " << e.path();
  const auto parsed = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(parsed["steps"]["q"].size(), 40u);
  std::filesystem::remove_all(dir);
}

TEST(Report, BriefReportNamesTheNumbers) {
  const Scenario s = short_scenario();
  const MissionResult r = short_mission(s);
  const std::string text = brief_report(s, r);
  EXPECT_NE(text.find("P(40 s)"), std::string::npos);
  EXPECT_NE(text.find("MTTD"), std::string::npos);
  EXPECT_NE(text.find("wall time"), std::string::npos);
}

TEST(Report, AnExistingOutputDirectoryIsKeptWithoutForce) {
  const auto dir = std::filesystem::temp_directory_path() / "castaway_test_existing";
  std::filesystem::remove_all(dir);
  EXPECT_NO_THROW(check_output_directory(dir, false));  // missing: fine
  std::filesystem::create_directories(dir);
  EXPECT_NO_THROW(check_output_directory(dir, false));  // empty: fine
  std::ofstream(dir / "summary.json") << "{}";
  EXPECT_THROW(check_output_directory(dir, false), OutputExists);
  EXPECT_NO_THROW(check_output_directory(dir, true));
  // Replacing writes everything first, then swaps the folder whole: no stale file survives.
  const Scenario s = short_scenario();
  std::ofstream(dir / "stale.txt") << "old";
  write_mission_outputs(dir, s, short_mission(s));
  EXPECT_FALSE(std::filesystem::exists(dir / "stale.txt"));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir.string() + ".partial-" + std::to_string(::getpid())));
  std::filesystem::remove_all(dir);
}
