#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "castaway/report/report.hpp"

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
  EXPECT_EQ(line, "step,time_s,vehicle,x_m,y_m,heading_rad,turn_rate_rad_s,scanned,detected,q,p,P");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 41);
}

TEST(Report, WritesAllOutputsIntoTheFolderWhenCommitted) {
  const Scenario s = short_scenario();
  const MissionResult r = short_mission(s);
  const auto dir = std::filesystem::temp_directory_path() / "castaway_test_report";
  std::filesystem::remove_all(dir);
  {
    OutputFolder folder(dir, mission_output_files(s), false);
    write_mission_outputs(folder, "", s, r);
    EXPECT_FALSE(std::filesystem::exists(dir / "summary.json")) << "visible before the commit";
    folder.commit();
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{".castaway", "belief_t0020s.png", "belief_t0040s.png",
                                             "detection.png", "summary.json", "trajectory.csv"}));
  auto planned = mission_output_files(s);
  std::sort(planned.begin(), planned.end());
  EXPECT_EQ(std::vector<std::string>(files.begin() + 1, files.end()), planned);
  const auto parsed = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(parsed["steps"]["q"].size(), 40u);
  std::filesystem::remove_all(dir);
}

TEST(Report, AnInterruptedMissionReportsNoProbabilityForTimesItDidNotReach) {
  Scenario s = short_scenario();
  MissionResult r = short_mission(s);
  r.steps.resize(25);  // as if stopped after the scan of 25 s
  r.tracks.at(0).poses.resize(26);
  r.tracks.at(0).turn_rates.resize(25);
  r.interrupted = true;
  EXPECT_TRUE(r.reached(10.0));
  EXPECT_TRUE(r.reached(25.5));  // the next scan, at 26 s, would have come after it
  EXPECT_FALSE(r.reached(26.0));
  EXPECT_FALSE(r.reached(40.0));
  const auto j = summary_json(s, r);
  EXPECT_DOUBLE_EQ(j["result"]["cumulative_pod_at"]["10"].get<double>(), r.cumulative_pod_at(10.0));
  EXPECT_TRUE(j["result"]["cumulative_pod_at"]["40"].is_null());
  EXPECT_NE(brief_report(s, r).find("P(40 s)    not reached (interrupted)"), std::string::npos)
      << brief_report(s, r);
}

TEST(Report, JsonTextReplacesBytesThatAreNotUtf8) {
  const std::string text = json_text(nlohmann::json{{"name", std::string("caf\xe9")}});
  EXPECT_NE(text.find("caf\xef\xbf\xbd"), std::string::npos) << text;  // U+FFFD
}

TEST(Report, ComparisonTablesEscapeNames) {
  ComparisonRow row;
  row.scenario = "a|b, \"c\"";
  row.planner = "greedy";
  row.times = {60.0};
  row.predicted = row.empirical = row.lower = row.upper = {0.5};
  const std::string md = comparison_markdown({row});
  EXPECT_NE(md.find("| a\\|b, \"c\" | greedy |"), std::string::npos) << md;
  const std::string csv = comparison_csv({row});
  EXPECT_NE(csv.find("\n\"a|b, \"\"c\"\"\",greedy,60,"), std::string::npos) << csv;
  // Every data line of the CSV has as many fields as the header, quoted fields counted whole.
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const auto fields = [](const std::string& l) {
    int n = 1;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) ++n;
    }
    return n;
  };
  const int header = fields(line);
  while (std::getline(lines, line)) EXPECT_EQ(fields(line), header) << line;
}

TEST(Report, TimeLabels) {
  EXPECT_EQ(time_label(25.0), "25");
  EXPECT_EQ(time_label(2.5), "2.5");
  EXPECT_EQ(time_label(0.1 + 0.2), "0.3");
}

TEST(Report, BriefReportNamesTheNumbers) {
  const Scenario s = short_scenario();
  const MissionResult r = short_mission(s);
  const std::string text = brief_report(s, r);
  EXPECT_NE(text.find("P(40 s)"), std::string::npos);
  EXPECT_NE(text.find("MTTD"), std::string::npos);
  EXPECT_NE(text.find("wall time"), std::string::npos);
}

TEST(Report, AnExistingOutputFolderIsKeptWithoutReplaceAndReplacedWholeWithIt) {
  const auto dir = std::filesystem::temp_directory_path() / "castaway_test_existing";
  std::filesystem::remove_all(dir);
  Scenario s = short_scenario();
  {
    OutputFolder folder(dir, mission_output_files(s), false);
    write_mission_outputs(folder, "", s, short_mission(s));
    folder.commit();
  }
  EXPECT_THROW(OutputFolder(dir, mission_output_files(s), false), OutputRefused);
  // Replaced whole: a snapshot the new run does not draw does not survive.
  s.snapshot_times = {40.0};
  {
    OutputFolder folder(dir, mission_output_files(s), true);
    write_mission_outputs(folder, "", s, short_mission(s));
    folder.commit();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "belief_t0020s.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "belief_t0040s.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  std::filesystem::remove_all(dir);
}
