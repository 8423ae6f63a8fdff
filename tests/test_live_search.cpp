// The search console's search without the network (LiveSearch): operator inputs read by the
// scenario file's rules and refused naming the field, their effects on the belief, and the log
// from which a search replays to the same state, to the last bit, after a crash too.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "castaway/console/live_search.hpp"
#include "castaway/scenario/operator_input.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {
namespace {

Scenario geo_point() {
  return load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/raft-geo-point.yaml");
}

std::filesystem::path fresh_folder(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("castaway-live-" + name + "-" +
                    std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::filesystem::create_directories(dir);
  return dir;
}

//! The field and constraint an input is refused with.
std::string refusal(const Scenario& scenario, const std::string& json) {
  try {
    (void)parse_operator_input(scenario, json);
  } catch (const ScenarioError& e) {
    return e.key() + ": " + e.constraint();
  }
  return "accepted";
}

TEST(OperatorInput, ASightingIsReadByTheScenariosPriorGrammarInItsFrame) {
  const Scenario s = geo_point();
  const OperatorInput in =
      parse_operator_input(s, R"({"kind": "sighting", "time": "2016-01-14T00:40:00Z", "weight": 0.4,
             "prior": {"type": "datum_point", "position": {"latitude": 61.01, "longitude": 4.0}, "error_nm": 0.5}})");
  EXPECT_EQ(in.kind, InputKind::sighting);
  ASSERT_TRUE(in.time.has_value());
  EXPECT_DOUBLE_EQ(*in.time, 600.0);  // the mission starts at 00:30Z
  EXPECT_EQ(in.weight, 0.4);
  const auto& g = std::get<GaussianPrior>(in.distribution);
  EXPECT_NEAR(g.mean[0], 0.0, 1e-6);
  EXPECT_NEAR(g.mean[1], 1114.0, 5.0);  // 0.01° of latitude north of the origin
  EXPECT_NEAR(std::sqrt(g.covariance[0]), 1852.0 * 0.5 / 1.1774, 1.0);  // IAMSAR's E = 1.1774 σ
}

TEST(OperatorInput, BadInputsAreRefusedNamingTheFieldAndTheConstraint) {
  const Scenario s = geo_point();
  EXPECT_NE(refusal(s, R"({"kind": "sighting", )").find("is not JSON"), std::string::npos);
  EXPECT_NE(refusal(s, R"([1, 2])").find("must be a JSON object"), std::string::npos);
  EXPECT_NE(refusal(s, R"({"kind": "flare"})").find("kind: must be one of: sighting"), std::string::npos);
  EXPECT_NE(
      refusal(s, R"({"kind": "replan", "colour": "red"})").find("colour: unknown field for a replan input"),
      std::string::npos);
  EXPECT_NE(
      refusal(s, R"({"kind": "sighting", "weight": 0.5})").find("prior: a sighting input needs its prior"),
      std::string::npos);
  EXPECT_EQ(refusal(s, R"({"kind": "sighting", "weight": 1.5, "prior": {"mean": [0, 0], "sigma": 100}})")
                .rfind("weight: must be a number in (0, 1]", 0),
            0u);
  EXPECT_EQ(refusal(s, R"({"kind": "datum", "prior": {"type": "datum_point",
                          "position": {"latitude": 95, "longitude": 4}, "error_nm": 1}})")
                .rfind("prior.position.latitude:", 0),
            0u);
  EXPECT_EQ(refusal(s, R"({"kind": "area_searched", "pod": 0.8, "area": {"type": "rectangle",
                          "min": [0, 0], "max": [100, 100], "colour": 1}})")
                .rfind("area.colour: unknown key", 0),
            0u);
  EXPECT_EQ(refusal(s, R"({"kind": "area_searched", "pod": 0.8, "area": {"mean": [0, 0], "sigma": 100}})")
                .rfind("area: must be an area", 0),
            0u);
  EXPECT_EQ(refusal(s, R"({"kind": "add_vehicle", "vehicle": {"name": "radar-3", "speed": -5,
                          "max_turn_rate": 1, "start": {"x": 0, "y": 0, "heading_deg": 0}}})")
                .rfind("vehicle.speed:", 0),
            0u);
  EXPECT_EQ(
      refusal(s, R"({"kind": "replan", "time": 99999})").rfind("time: must be a number in [0, 1800]", 0), 0u);
  EXPECT_NE(refusal(s, "{\"kind\": \"replan\", \"pad\": \"" + std::string(70000, 'x') + "\"}")
                .find("larger than 64 KiB"),
            std::string::npos);
}

TEST(LiveSearch, InputsThatDependOnTheSearchNowAreRefusedAndChangeNothing) {
  LiveSearch search(geo_point());
  for (int k = 0; k < 5; ++k) (void)search.fly_step();
  const std::vector<std::string> bad{
      R"({"kind": "replan", "time": 2})",                                                     // in the past
      R"({"kind": "sighting", "weight": 0.5, "prior": {"mean": [90000, 0], "sigma": 100}})",  // off the grid
      R"({"kind": "send_home", "name": "radar-9"})",        // not in the team
      R"({"kind": "add_vehicle", "vehicle": {"name": "vehicle", "speed": 50, "max_turn_rate": 1,
          "start": {"x": 0, "y": 0, "heading_deg": 0}}})",  // name taken
  };
  const std::vector<std::string> fields{"time", "prior", "name", "vehicle.name"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    try {
      (void)search.accept(bad[i]);
      ADD_FAILURE() << "accepted: " << bad[i];
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.key(), fields[i]) << e.what();
    }
  }
  EXPECT_TRUE(search.inputs().empty());
}

TEST(LiveSearch, ASightingAddsItsWeightWhereItIsAndAnAreaSearchedTakesItsPodAway) {
  LiveSearch search(geo_point());
  for (int k = 0; k < 3; ++k) (void)search.fly_step();
  const Belief before = search.belief();
  const Grid& grid = before.grid();
  // A sighting 4 km north-east of the datum, where the belief holds next to nothing.
  const double x = 4000.0, y = 4000.0;
  (void)search.accept(
      R"({"kind": "sighting", "weight": 0.3, "prior": {"mean": [4000, 4000], "sigma": 200}})");
  (void)search.fly_step();
  const Belief after = search.belief();
  const int i = static_cast<int>((x - after.grid().x_min) / grid.cell_size);
  const int j = static_cast<int>((y - after.grid().y_min) / grid.cell_size);
  double near = 0.0;
  for (int dj = -6; dj <= 6; ++dj)
    for (int di = -6; di <= 6; ++di) near += after.mass(i + di, j + dj);
  EXPECT_NEAR(near, 0.3, 0.02);  // within 3 σ of the sighting, a scan's worth of searching later
  ASSERT_EQ(search.inputs().size(), 1u);
  EXPECT_EQ(search.inputs()[0].outcome.value_or(""), "mixed in at weight 30 %");

  // Another unit searched the east half of the grid with POD 0.9.
  const Belief b = search.belief();
  const double east = b.grid().x_min + b.grid().nx / 2 * b.grid().cell_size;
  double inside = 0.0;
  for (int jj = 0; jj < b.grid().ny; ++jj)
    for (int ii = b.grid().nx / 2; ii < b.grid().nx; ++ii) inside += b.mass(ii, jj);
  (void)search.accept(
      R"({"kind": "area_searched", "pod": 0.9, "unit": "lifeboat", "area": {"type": "rectangle",
      "min": [)" +
      std::to_string(east) + ", " + std::to_string(b.grid().y_min) + R"(], "max": [)" +
      std::to_string(b.grid().x_max()) + ", " + std::to_string(b.grid().y_max()) + "]}}");
  (void)search.apply_due();
  const Belief c = search.belief();
  double inside_after = 0.0;
  for (int jj = 0; jj < c.grid().ny; ++jj)
    for (int ii = c.grid().nx / 2; ii < c.grid().nx; ++ii) inside_after += c.mass(ii, jj);
  // Bayes: 0.1 p / (0.1 p + (1 − p)), for the share p the east half held.
  EXPECT_NEAR(inside_after,
              0.1 * inside / (0.1 * inside + (1.0 - inside - b.outside_mass()) + b.outside_mass()), 1e-9);
}

//! Flies `search` to step 40 with every kind of input on the way.
void fly_with_inputs(LiveSearch& search) {
  const std::vector<std::pair<int, std::string>> inputs{
      {4, R"({"kind": "sighting", "time": 8, "weight": 0.3, "prior": {"mean": [2500, 1500], "sigma": 300}})"},
      {6, R"({"kind": "area_searched", "pod": 0.7, "area": {"type": "polygon",
             "vertices": [[-3000, -3000], [0, -3000], [0, 0]]}})"},
      {10, R"({"kind": "false_alarm", "pod": 0.9, "contact": {"mean": [500, 500], "sigma": 250}})"},
      {12, R"({"kind": "add_vehicle", "vehicle": {"name": "radar-2", "speed": 50, "max_turn_rate": 1.1607,
              "start": {"latitude": 61.03, "longitude": 4.05, "heading_deg": 225}}})"},
      {20, R"({"kind": "replan"})"},
      {25, R"({"kind": "send_home", "name": "vehicle"})"},
      {30,
       R"({"kind": "datum", "prior": {"type": "datum_point", "position": {"latitude": 61.005, "longitude": 4.01},
              "error_nm": 0.8}})"},
      {33, R"({"kind": "detection", "contact": {"mean": [900, 700], "sigma": 400}})"},
      {35, R"({"kind": "remove_vehicle", "name": "radar-2"})"},
  };
  std::size_t next = 0;
  while (search.step() < 40) {
    while (next < inputs.size() && inputs[next].first == search.step())
      (void)search.accept(inputs[next++].second);
    (void)search.fly_step();
  }
}

TEST(LiveSearch, TheLogReplaysTheSearchToTheSameBeliefToTheLastBit) {
  const auto dir = fresh_folder("replay");
  const Scenario scenario = geo_point();
  LiveSearch live(scenario, {}, std::make_unique<InputLog>(dir / "inputs.jsonl", scenario, false));
  fly_with_inputs(live);
  ASSERT_EQ(live.inputs().size(), 9u);
  for (const auto& input : live.inputs())
    EXPECT_FALSE(input.outcome.value_or("not applied").starts_with("not applied")) << input.json;
  EXPECT_EQ(live.status(0), SearcherStatus::home);
  EXPECT_EQ(live.status(1), SearcherStatus::removed);

  const InputLog::Contents log = InputLog::read(dir / "inputs.jsonl");
  EXPECT_EQ(log.clock, 40);
  EXPECT_EQ(log.inputs.size(), 9u);
  const LiveSearch replayed = LiveSearch::replay(scenario, log);
  EXPECT_EQ(replayed.step(), 40);
  const Belief a = live.belief(), b = replayed.belief();
  ASSERT_EQ(a.cell_mass().size(), b.cell_mass().size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.cell_mass().size(); ++i)
    worst = std::max(worst, std::abs(a.cell_mass()[i] - b.cell_mass()[i]));
  EXPECT_LE(worst, 1e-12);
  EXPECT_EQ(a.cell_mass(), b.cell_mass());  // the search is deterministic: the same bits
  EXPECT_EQ(live.mission().result().steps.back().cumulative_pod,
            replayed.mission().result().steps.back().cumulative_pod);
  for (std::size_t s = 0; s < 2; ++s) EXPECT_EQ(live.mission().poses()[s].x, replayed.mission().poses()[s].x);
  std::filesystem::remove_all(dir);
}

TEST(LiveSearch, AfterACrashTheLogLosesNoAcceptedInputAndIgnoresALineCutShort) {
  const auto dir = fresh_folder("crash");
  const Scenario scenario = geo_point();
  {
    LiveSearch live(scenario, {}, std::make_unique<InputLog>(dir / "inputs.jsonl", scenario, false));
    for (int k = 0; k < 5; ++k) (void)live.fly_step();
    (void)live.accept(
        R"({"kind": "sighting", "time": 20, "weight": 0.2, "prior": {"mean": [1000, 0], "sigma": 300}})");
    (void)live.fly_step();
  }  // the process dies here: the input waits for step 20, never applied
  {
    std::ofstream cut(dir / "inputs.jsonl", std::ios::app);
    cut << R"({"id": 2, "apply_at_st)";  // a write cut short
  }
  const InputLog::Contents log = InputLog::read(dir / "inputs.jsonl");
  ASSERT_EQ(log.inputs.size(), 1u);
  EXPECT_EQ(log.inputs[0].apply_at_step, 20);
  EXPECT_EQ(log.clock, 6);
  LiveSearch resumed = LiveSearch::replay(scenario, log);
  EXPECT_EQ(resumed.step(), 6);
  EXPECT_EQ(resumed.pending(), 1u);
  while (resumed.step() < 21) (void)resumed.fly_step();
  EXPECT_EQ(resumed.pending(), 0u);
  EXPECT_EQ(resumed.inputs()[0].outcome.value_or(""), "mixed in at weight 20 %");
  // A log of another scenario is refused.
  Scenario other = scenario;
  other.text += "\n# edited";
  EXPECT_THROW((void)LiveSearch::replay(other, log), ScenarioError);
  std::filesystem::remove_all(dir);
}

TEST(LiveSearch, ViewsDescribeTheSearchForThePage) {
  LiveSearch search(geo_point());
  for (int k = 0; k < 10; ++k) (void)search.fly_step();
  const auto state = search.state_view();
  EXPECT_EQ(state["step"], 10);
  EXPECT_EQ(state["utc"], "2016-01-14T00:30:10Z");
  ASSERT_EQ(state["searchers"].size(), 1u);
  EXPECT_EQ(state["searchers"][0]["status"], "searching");
  const auto belief = search.belief_view();
  const int nx = belief["grid"]["nx"], ny = belief["grid"]["ny"];
  EXPECT_EQ(belief["cells"].get<std::string>().size(), static_cast<std::size_t>((nx * ny * 2 + 2) / 3 * 4));
  EXPECT_FALSE(belief["regions"]["95"].empty());
  const auto scenario = search.scenario_view();
  EXPECT_FALSE(scenario["graticule"]["parallels"].empty());
  const auto plan = nlohmann::json::parse(search.route_plan("vehicle"));
  EXPECT_EQ(plan["fileType"], "Plan");
  EXPECT_THROW((void)search.route_plan("nobody"), std::invalid_argument);
}

}  // namespace
}  // namespace castaway
