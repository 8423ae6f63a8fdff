// Numbers at their extremes: every numeric key of the scenario format (generated from
// scenario_keys(), so a new key is swept too) is set to 0, −0.0, the smallest subnormal, 1e-300,
// 1e-9, 1e9, 1e15, 1e154, 1e300, ±1e308 and −1, and (integers) 0, 1, 2^31 − 1, 10^6, −1, 2^64 − 1
// and 2^64. For every one the invariant of the command line holds: the scenario is refused with a
// ScenarioError naming the file and a key (exit 2), or it flies to finite, valid results (exit 0:
// 0 ≤ P ≤ 1, monotone) within its bound; never a crash, a hang, another exception or a wrong answer.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "castaway/scenario/resources.hpp"
#include "castaway/scenario/scenario.hpp"
#include "castaway/scenario/scenario_keys.hpp"

namespace castaway {
namespace {

const std::vector<std::string> kNumbers{"0",
                                        "-0.0",
                                        "4.9406564584124654e-324",
                                        "1e-300",
                                        "1e-9",
                                        "1e9",
                                        "1e15",
                                        "1e154",
                                        "1e300",
                                        "1.7976931348623157e308",
                                        "-1.7976931348623157e308",
                                        "-1"};
const std::vector<std::string> kIntegers{
    "0", "1", "2147483647", "1000000", "-1", "18446744073709551615", "18446744073709551616"};

//! A small, fast search, and for each section the form each of its variants needs.
const char* const kBase = R"(name: sweep
grid: {center: [0, 0], width: 2000, height: 2000, cell_size: 50}
prior: {type: gaussian, mean: [0, 0], sigma: 300}
sensor: {type: radar}
target: {motion: static}
vehicle: {speed: 50, start: {x: -600, y: -600, heading_deg: 0}}
planner: {type: greedy}
mission: {duration: 20, dt: 1}
)";

std::string section_form(const std::string& section, const std::string& variant) {
  if (section == "grid") return "{x_min: -1000, y_min: -1000, columns: 40, rows: 40, cell_size: 50}";
  if (section == "prior") {
    if (variant == "mixture") return "{type: mixture, components: [{weight: 1, mean: [0, 0], sigma: 300}]}";
    if (variant == "rectangle") return "{type: rectangle, min: [-300, -300], max: [300, 300]}";
    if (variant == "polygon") return "{type: polygon, vertices: [[-300, -300], [300, -300], [0, 300]]}";
    if (variant == "datum_point") return "{type: datum_point, position: [0, 0], error: 300}";
    if (variant == "datum_line") return "{type: datum_line, waypoints: [[-300, 0], [300, 0]], error: 300}";
  }
  if (section == "sensor" && !variant.empty()) return "{type: " + variant + "}";
  if (section == "target") {
    if (variant == "wind_drift")
      return "{motion: wind_drift, drift_towards_deg: 90, max_wind_speed: 10, leeway: 0.5}";
    if (variant == "drift_diffusion") return "{motion: drift_diffusion, velocity: [2, 0], diffusion: 5}";
    if (variant == "leeway")
      return "{motion: leeway, object_class: LIFE-RAFT-DB-11, wind: {constant: {speed: 10, from_deg: 270}}, "
             "current: {constant: {east: 0.1, north: 0.1}}}";
  }
  if (section == "planner") {
    if (variant == "piecewise_constant")
      return "{type: piecewise_constant, parameters: 2, steps_per_parameter: 5, replan_period: 5, "
             "max_evaluations: 40}";
    if (variant == "pattern") return "{type: pattern, pattern: expanding_square}";
    if (variant == "random_walk") return "{type: random_walk}";
  }
  return "";
}

//! Date-times at the edges of what ISO 8601 and the calendar allow, and just beyond them.
const std::vector<std::string> kDateTimes{"2016-01-14T00:30:00Z",
                                          "0000-01-01T00:00:00Z",
                                          "9999-12-31T23:59:59.999Z",
                                          "1970-01-01T00:00:00+14:00",
                                          "2016-02-29T00:00:00-12:00",
                                          "2015-02-29T00:00:00Z",
                                          "2016-01-14T24:00:00Z",
                                          "2016-01-14T00:00:60Z",
                                          "2016-01-14T00:30:00",
                                          "10000-01-01T00:00:00Z",
                                          "1e300",
                                          "\"\""};

//! The values a key of this kind is swept with, as YAML.
std::vector<std::string> values_for(KeyKind kind) {
  if (kind == KeyKind::date_time) return kDateTimes;
  std::vector<std::string> scalars = kNumbers;
  if (kind == KeyKind::integer || kind == KeyKind::seed)
    scalars.insert(scalars.end(), kIntegers.begin(), kIntegers.end());
  std::vector<std::string> out;
  for (const auto& v : scalars) {
    switch (kind) {
      case KeyKind::number:
      case KeyKind::integer:
      case KeyKind::seed:
        out.push_back(v);
        break;
      case KeyKind::point:
        out.push_back("[" + v + ", " + v + "]");
        out.push_back("[" + v + ", 0]");
        break;
      case KeyKind::pair:
        out.push_back("[" + v + ", " + v + "]");
        break;
      case KeyKind::matrix:
        out.push_back("[[" + v + ", 0], [0, " + v + "]]");
        out.push_back("[[" + v + ", " + v + "], [" + v + ", " + v + "]]");
        break;
      case KeyKind::times:
        out.push_back("[" + v + "]");
        out.push_back("[" + v + ", " + v + "]");
        break;
      case KeyKind::points:
        out.push_back("[[0, 0], [" + v + ", 0], [0, " + v + "]]");
        break;
      default:
        break;
    }
  }
  return out;
}

struct Case {
  std::string key;
  std::string value;
  std::string yaml;
};

//! The base scenario with `key` set to `value`, its section in the form the key belongs to.
std::string scenario_with(const ScenarioKey& key, const std::string& value) {
  YAML::Node root = YAML::Load(kBase);
  const std::string path(key.path);
  const std::string section = path.substr(0, path.find('.'));
  // A leeway target's field keys belong to its motion, though their own sections have no variants.
  const bool field = path.starts_with("target.wind.") || path.starts_with("target.current.");
  const std::string variant = field ? "leeway" : std::string(key.variants.substr(0, key.variants.find('|')));
  const bool corner =
      path == "grid.x_min" || path == "grid.y_min" || path == "grid.columns" || path == "grid.rows";
  const std::string form =
      section == "grid" ? (corner ? section_form("grid", "") : "") : section_form(section, variant);
  if (!form.empty()) root[section] = YAML::Load(form);
  if (path.starts_with("prior.components[].")) root["prior"] = YAML::Load(section_form("prior", "mixture"));
  // A team of two instead of the one vehicle, the swept key on the first; the links of a
  // decentralised team.
  if (path.starts_with("vehicles[].") || path == "team.separation" || path == "team.planning") {
    root.remove("vehicle");
    root["vehicles"] = YAML::Load(
        "[{name: a, start: {x: -600, y: -600, heading_deg: 0}}, {name: b, speed: 30, start: {x: 600, y: 600, "
        "heading_deg: 180}}]");
    if (path.starts_with("vehicles[].sensor.") && !variant.empty())
      root["vehicles"][0]["sensor"] = YAML::Load("{type: " + variant + "}");
  }
  if (path.starts_with("comms.")) root["team"] = YAML::Load("{planning: decentralised}");
  // A no-fly zone north-east of the prior, clear of the start.
  if (path.starts_with("no_fly_zones[]."))
    root["no_fly_zones"] = YAML::Load("[{name: z, vertices: [[300, 300], [500, 300], [500, 500]]}]");
  // Walk to the parent mapping and set the leaf.
  std::vector<std::string> parts;
  for (std::size_t begin = 0; begin <= path.size();) {
    const std::size_t end = std::min(path.find('.', begin), path.size());
    parts.push_back(path.substr(begin, end - begin));
    begin = end + 1;
  }
  YAML::Node node = root;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    std::string part = parts[k];
    const bool item = part.ends_with("[]");
    if (item) part.resize(part.size() - 2);
    YAML::Node child = node[part];
    node.reset(item ? YAML::Node(child[0]) : child);
  }
  node[parts.back()] = YAML::Load(value);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::vector<Case> sweep_cases() {
  std::vector<Case> cases;
  for (const auto& key : scenario_keys())
    for (const auto& value : values_for(key.kind))
      cases.push_back({std::string(key.path), value, scenario_with(key, value)});
  return cases;
}

//! Raises `stop` after `seconds` unless the run ends first.
class Watchdog {
 public:
  Watchdog(std::atomic<bool>& stop, double seconds)
      : thread_([this, &stop, seconds] {
          std::unique_lock lock(mutex_);
          if (!done_cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_; })) {
            stop = true;
            tripped_at_ = std::chrono::steady_clock::now();
          }
        }) {}
  ~Watchdog() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    done_cv_.notify_all();
    thread_.join();
  }
  //! Seconds from the stop request to now; 0 if none was made.
  [[nodiscard]] double seconds_since_stop() {
    std::lock_guard lock(mutex_);
    if (tripped_at_ == std::chrono::steady_clock::time_point{}) return 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - tripped_at_).count();
  }

 private:
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool done_ = false;
  std::chrono::steady_clock::time_point tripped_at_{};
  std::thread thread_;
};

class Extremes : public ::testing::TestWithParam<std::size_t> {};

// The cases split into a few groups, so that CTest spreads them over the cores.
constexpr std::size_t kGroups = 8;

TEST_P(Extremes, AreRefusedNamingFileAndKeyOrFlyToValidResults) {
  static const std::vector<Case> cases = sweep_cases();
  ASSERT_GT(cases.size(), 500u);
  // The bound of a run the sweep flies; larger ones must be refused by the estimate, as the command
  // line refuses those beyond this machine.
  const MemoryLimit budget{512e6, "the sweep's budget"};
  constexpr double kMaxEstimatedSeconds = 5.0;
  int refused = 0, flown = 0;
  for (std::size_t k = GetParam(); k < cases.size(); k += kGroups) {
    const Case& c = cases[k];
    SCOPED_TRACE(c.key + " = " + c.value + "\n" + c.yaml);
    try {
      const Scenario s = parse_scenario(c.yaml, "sweep.yaml");
      check_work(s, estimate_work(s), budget, kMaxEstimatedSeconds);
      (void)prepare(s);
      std::atomic<bool> stop{false};
      MissionResult r;
      double late = 0.0;
      {
        Watchdog watchdog(stop, 20.0);
        r = run_scenario(s, {}, &stop);
        late = watchdog.seconds_since_stop();
      }
      EXPECT_LT(late, 2.0) << "the run went on after it was asked to stop";
      ASSERT_FALSE(r.steps.empty());
      double previous = 0.0;
      for (const auto& step : r.steps) {
        ASSERT_TRUE(step.cumulative_pod >= 0.0 && step.cumulative_pod <= 1.0) << step.cumulative_pod;
        ASSERT_TRUE(step.no_detection >= 0.0 && step.no_detection <= 1.0) << step.no_detection;
        ASSERT_GE(step.cumulative_pod, previous);
        ASSERT_TRUE(std::isfinite(step.log_no_detection) || step.log_no_detection == -INFINITY);
        previous = step.cumulative_pod;
      }
      for (const auto& pose : r.track().poses)
        ASSERT_TRUE(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.heading));
      ASSERT_TRUE(std::isfinite(r.mttd.within_search));
      ++flown;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.file(), "sweep.yaml") << e.what();
      EXPECT_FALSE(e.key().empty()) << e.what();
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ScenarioError: " << e.what();
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(flown, 0);
  std::printf("group %zu: %d refused, %d flown\n", GetParam(), refused, flown);
}

INSTANTIATE_TEST_SUITE_P(Sweep, Extremes, ::testing::Range<std::size_t>(0, kGroups));

TEST(ScenarioKeys, EveryKeyIsAllowedWhereTheTableSaysAndRead) {
  // Each key, set to a value of the right kind within its range, is read: not refused as unknown.
  for (const auto& key : scenario_keys()) {
    std::string value;
    switch (key.kind) {
      case KeyKind::number:
      case KeyKind::integer:
      case KeyKind::seed:
      case KeyKind::point:
      case KeyKind::pair:
      case KeyKind::matrix:
      case KeyKind::times:
      case KeyKind::points:
      case KeyKind::date_time:
        value = values_for(key.kind).front();
        break;
      default:
        continue;
    }
    try {
      (void)parse_scenario(scenario_with(key, value), "keys.yaml");
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.constraint()).find("unknown key"), std::string::npos)
          << key.path << ": " << e.what();
    }
  }
}

TEST(ScenarioKeys, TheDocsGiveEveryKeyItsRange) {
  std::ifstream in(std::string(CASTAWAY_SOURCE_DIR) + "/docs/scenario.md");
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> rows;
  for (std::string line; std::getline(text, line);)
    if (line.starts_with("| `")) rows.push_back(line);
  ASSERT_GT(rows.size(), 50u);
  for (const auto& key : scenario_keys()) {
    if (key.kind == KeyKind::section || key.kind == KeyKind::list) continue;
    const std::string path(key.path);
    const std::string leaf = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
    std::string range = key.range.describe();
    if (!range.empty()) range.erase(0, 1);  // " in (0, 1]" → "in (0, 1]"
    if (key.kind == KeyKind::seed) range = "in [0, 2^64 − 1]";
    if (range.empty() && key.kind == KeyKind::number) range = "any finite number";
    bool found = false;
    for (const auto& row : rows)
      found = found || (row.starts_with("| `" + leaf + "` |") && row.find(range) != std::string::npos);
    EXPECT_TRUE(found) << "docs/scenario.md has no row for `" << leaf << "` saying \"" << range << "\" ("
                       << path << ")";
  }
}

}  // namespace
}  // namespace castaway
