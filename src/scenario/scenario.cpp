#include "castaway/scenario/scenario.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "castaway/core/motion.hpp"
#include "castaway/paper_scenario.hpp"  // generated from examples/paper-static-greedy.yaml
#include "castaway/scenario/resources.hpp"
#include "castaway/scenario/scenario_keys.hpp"
#include "sections.hpp"
#include "yaml_reader.hpp"

namespace castaway {

namespace {

std::string compose_message(const std::string& file, int line, const std::string& key,
                            const std::string& constraint) {
  std::string message = file;
  if (line > 0) message.append(":").append(std::to_string(line));
  message += ": ";
  if (!key.empty()) message.append(key).append(": ");
  message += constraint;
  return message;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key, std::string constraint)
    : std::runtime_error(compose_message(file, line, key, constraint)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      constraint_(std::move(constraint)) {}

using namespace detail;

MissionOptions mission_options(const Scenario& s) {
  MissionOptions options;
  options.duration = s.duration;
  options.dt = s.dt;
  options.snapshot_times = s.snapshot_times;
  return options;
}

Scenario parse_scenario(const std::string& text, const std::string& source) {
  const Reader reader(source);
  const YAML::Node document = load_document(reader, text);
  const YAML::Node& root_node = document;

  if (!root_node.IsMap()) {
    reader.fail(line_of(root_node.Mark()), "",
                "the top level must be a mapping of scenario keys" + got(root_node));
  }
  const Mapping root = reader.mapping(at_value(root_node, "", line_of(root_node.Mark())));
  reader.allow(root, "");

  Scenario s;
  s.source = source;
  s.text = text;
  if (const auto* v = root.get("name")) s.name = reader.label(*v, kMaxNameLength, false, true);
  if (const auto* v = root.get("description"))
    s.description = reader.label(*v, kMaxDescriptionLength, true, false);

  const auto section_line = [&](std::string_view name) {
    const Located* v = root.get(name);
    return v ? v->key_line : 0;
  };

  if (const auto* v = root.get("grid")) s.grid = parse_grid(reader, *v);
  if (const auto* v = root.get("prior")) s.prior = parse_prior(reader, *v);
  if (const auto* v = root.get("sensor")) s.sensor = parse_sensor(reader, *v);
  int convolution_line = 0;
  if (const auto* v = root.get("target")) s.motion = parse_target(reader, *v, convolution_line);
  int start_line = 0;
  if (const auto* v = root.get("vehicle")) parse_vehicle(reader, *v, s.vehicle, s.start, start_line);
  PatternKeys pattern_keys;
  if (const auto* v = root.get("planner")) s.planner = parse_planner(reader, *v, pattern_keys);
  if (const auto* v = root.get("mission")) {
    parse_mission(reader, *v, s);
  } else {
    reader.backstop(0, "mission", [&] { mission_options(s).validate(); });
  }

  // Checks across sections. A default value that clashes with a given one is reported where the
  // given one was written.
  if (!s.grid.contains(s.start.x, s.start.y)) {
    reader.fail(first_positive({start_line, section_line("vehicle"), section_line("grid")}), "vehicle.start",
                "must lie inside the grid, x in [" + format_number(s.grid.x_min) + ", " +
                    format_number(s.grid.x_max()) + ") m and y in [" + format_number(s.grid.y_min) + ", " +
                    format_number(s.grid.y_max()) + ") m (got x " + format_number(s.start.x) + ", y " +
                    format_number(s.start.y) + ")");
  }
  reader.backstop(first_positive({convolution_line, section_line("target")}), "target",
                  [&] { check_convolution(s); });
  // Memory before the first belief is built: a grid too large for this machine is refused, with
  // the estimate, instead of running out of memory.
  WorkEstimate work;
  reader.backstop(first_positive({section_line("target"), section_line("sensor"), 1}), "target",
                  [&] { work = estimate_work(s); });
  try {
    check_work(s, work, memory_limit(), 0.0);
  } catch (const ScenarioError& e) {
    reader.fail(first_positive({section_line(e.key().substr(0, e.key().find('.'))), 1}), e.key(),
                e.constraint());
  }
  // A piecewise-constant plan of a drifting target keeps a predicted belief per step it looks
  // ahead, on its planning grid: refused here, not at the first plan.
  if (const auto* pc = std::get_if<PiecewiseConstantOptions>(&s.planner.options);
      pc && !s.motion.is_stationary()) {
    const double f = pc->planning_cell_factor;
    const double cells = std::ceil(s.grid.nx / f) * std::ceil(s.grid.ny / f);
    const double steps = std::min(static_cast<double>(pc->horizon_steps()), std::round(s.duration / s.dt));
    if (steps * cells > static_cast<double>(RolloutEngine::kMaxPredictedCells)) {
      reader.fail(first_positive({section_line("planner"), 1}), "planner.parameters",
                  "a plan of " + format_number(steps) + " steps on " + format_number(cells) +
                      " planning cells keeps " + format_number(steps * cells) +
                      " predicted cells, more than " +
                      format_number(static_cast<double>(RolloutEngine::kMaxPredictedCells)) +
                      ": shorten the horizon (parameters x steps_per_parameter) or coarsen the planning grid "
                      "(planning_cell_factor)");
    }
  }
  reader.backstop(first_positive({section_line("prior"), section_line("grid")}), "prior",
                  [&] { (void)make_prior_belief(s.grid, s.prior); });
  resolve_pattern_defaults(s, pattern_keys);
  if (const auto* pattern = std::get_if<PatternOptions>(&s.planner.options)) {
    reader.backstop(first_positive({section_line("planner"), 1}), "planner", [&] {
      const auto sensor = make_sensor(s);
      (void)resolve_pattern(*pattern, DetectionTable(*sensor, s.sensor.threshold), s.vehicle.speed, s.dt);
    });
  }
  return s;
}

Scenario load_scenario_file(const std::string& path) {
  std::error_code ignored;
  // A directory opens as a stream on Linux, and then reads as empty.
  if (std::filesystem::is_directory(path, ignored)) throw ScenarioError(path, 0, "", "cannot read file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "", "cannot read file");
  // Read no more than one byte past the limit, whatever the file is (/dev/zero never ends).
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ScenarioError(path, 0, "", "cannot read file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  return parse_scenario(text, path);
}

double drift_direction_from_bearing(double bearing_deg, BearingConvention convention) {
  const double towards = convention == BearingConvention::wind_from ? bearing_deg + 180.0 : bearing_deg;
  // Wrapped in degrees, where multiples of 90 are exact: wind from 270° is exactly 0 rad.
  return degrees_to_radians(std::remainder(90.0 - towards, 360.0));
}

void DriftDiffusionSpec::validate() const {
  for (const double v : velocity) {
    if (!(std::abs(v) <= kMaxSpeed))
      throw std::invalid_argument("target.velocity: each component must be in [-100, 100] m/s (got " +
                                  format_number(v) + ")");
  }
  for (const double d : diffusion) {
    if (!(std::abs(d) <= kMaxDiffusion))
      throw std::invalid_argument("target.diffusion: each entry must be in [-1e6, 1e6] m^2/s (got " +
                                  format_number(d) + ")");
  }
  validate_diffusion(diffusion);
}

const std::string& paper_scenario_text() {
  static const std::string text{generated::kPaperScenarioText};
  return text;
}

Scenario paper_scenario() { return parse_scenario(paper_scenario_text(), "<embedded paper scenario>"); }

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names{"greedy",           "receding_horizon", "piecewise_constant",
                                              "expanding_square", "sector",           "parallel_track",
                                              "lawnmower",        "random_walk"};
  return names;
}

Scenario with_named_planner(const Scenario& scenario, const std::string& name) {
  Scenario s = scenario;
  s.name = scenario.name + "/" + name;
  if (name == "greedy") {
    s.planner.options = GreedyOptions{};
  } else if (name == "receding_horizon") {
    PiecewiseConstantOptions o;
    o.parameters = 3;
    o.steps_per_parameter = 10;
    o.replan_period = 10;
    o.budget.max_evaluations = 300;
    s.planner.options = o;
  } else if (name == "piecewise_constant") {
    PiecewiseConstantOptions o;
    // Ten seconds a turn rate, clamped before the conversion (a scan period may be tiny).
    o.steps_per_parameter = static_cast<int>(std::clamp(
        std::round(10.0 / s.dt), 1.0, static_cast<double>(PiecewiseConstantOptions::kMaxStepsPerParameter)));
    o.parameters =
        static_cast<int>(std::clamp(std::ceil(s.duration / (o.steps_per_parameter * s.dt)), 1.0, 12.0));
    s.planner.options = o;
  } else if (name == "random_walk") {
    s.planner.options = RandomWalkSpec{};
  } else {
    const std::map<std::string, Pattern> patterns{{"expanding_square", Pattern::expanding_square},
                                                  {"sector", Pattern::sector},
                                                  {"parallel_track", Pattern::parallel_track},
                                                  {"lawnmower", Pattern::lawnmower}};
    const auto it = patterns.find(name);
    if (it == patterns.end()) throw std::invalid_argument("unknown planner '" + name + "'");
    PatternOptions o;
    o.pattern = it->second;
    s.planner.options = o;
    resolve_pattern_defaults(s, PatternKeys{});
  }
  return s;
}

std::unique_ptr<SensorModel> make_sensor(const Scenario& scenario) { return scenario.sensor.model.make(); }

std::unique_ptr<MotionModel> make_motion(const Scenario& scenario) {
  if (auto motion = make_kernel_motion(scenario.motion)) return motion;
  return std::make_unique<StationaryTarget>();
}

std::unique_ptr<Planner> make_planner(const Scenario& scenario) {
  return std::visit(
      [](const auto& options) -> std::unique_ptr<Planner> {
        using O = std::decay_t<decltype(options)>;
        if constexpr (std::is_same_v<O, GreedyOptions>) {
          return std::make_unique<GreedyPlanner>(options);
        } else if constexpr (std::is_same_v<O, PiecewiseConstantOptions>) {
          return std::make_unique<PiecewiseConstantPlanner>(options);
        } else if constexpr (std::is_same_v<O, PatternOptions>) {
          return std::make_unique<PatternPlanner>(options);
        } else {
          return std::make_unique<RandomWalkPlanner>(options.seed, options.hold);
        }
      },
      scenario.planner.options);
}

namespace {
//! The rule parse_times() applies to a file's times, for times set in code: each in
//! [dt, duration], sorted, each on a scan of its own.
void check_times(const std::vector<double>& times, const Scenario& s, const std::string& key) {
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    if (!(t <= s.duration) || scan_at_or_before(t, s.dt) < 1)
      throw std::invalid_argument(key + ": each must lie in [dt, duration] = [" + format_number(s.dt) + ", " +
                                  format_number(s.duration) + "] s (got " + format_number(t) + ")");
    if (k > 0 && !(scan_at_or_before(t, s.dt) > scan_at_or_before(times[k - 1], s.dt)))
      throw std::invalid_argument(key + ": must be increasing, each on a scan of its own (got " +
                                  format_number(times[k - 1]) + " then " + format_number(t) + " s)");
  }
}
}  // namespace

PreparedScenario prepare(const Scenario& scenario) {
  // A Scenario built in code carries no line numbers: errors here point at the key only.
  const auto at_key = [&](const std::string& key, const auto& build) {
    try {
      return build();
    } catch (const std::invalid_argument& e) {
      auto [named, constraint] = split_error(e, key, /*any_section=*/true);
      throw ScenarioError(scenario.source, 0, std::move(named), std::move(constraint));
    }
  };
  // What parsing checks across sections, checked here too: a Scenario built in code is refused
  // for what a file would be.
  at_key("grid", [&] {
    scenario.grid.validate();
    return 0;
  });
  at_key("mission", [&] {
    mission_options(scenario).validate();
    check_times(scenario.report_times, scenario, "mission.report_times");
    check_times(scenario.snapshot_times, scenario, "mission.snapshot_times");
    return 0;
  });
  at_key("vehicle", [&] {
    scenario.vehicle.validate();
    if (!scenario.grid.contains(scenario.start.x, scenario.start.y) || !std::isfinite(scenario.start.heading))
      throw std::invalid_argument("vehicle.start: must lie inside the grid, with a finite heading");
    return 0;
  });
  PreparedScenario prepared;
  SearchProblem& problem = prepared.problem;
  problem.prior = at_key("prior", [&] { return make_prior_belief(scenario.grid, scenario.prior); });
  problem.motion = at_key("target", [&] {
    check_convolution(scenario);
    return std::shared_ptr<const MotionModel>(make_motion(scenario));
  });
  prepared.sensor =
      at_key("sensor", [&] { return std::shared_ptr<const SensorModel>(make_sensor(scenario)); });
  auto detection = at_key("sensor", [&] {
    return std::make_shared<const DetectionTable>(*prepared.sensor, scenario.sensor.threshold);
  });
  problem.searchers.push_back(make_searcher(scenario.vehicle, detection, scenario.start, "vehicle"));
  problem.options = mission_options(scenario);
  prepared.planner = at_key("planner", [&] {
    // A pattern's spacing comes from its sensor's sweep width: one that sweeps nothing is refused now.
    if (const auto* pattern = std::get_if<PatternOptions>(&scenario.planner.options))
      (void)resolve_pattern(*pattern, *detection, scenario.vehicle.speed, scenario.dt);
    return make_planner(scenario);
  });
  return prepared;
}

MissionResult run_scenario(const Scenario& scenario, std::function<void(const MissionProgress&)> progress,
                           const std::atomic<bool>* stop) {
  PreparedScenario prepared = prepare(scenario);
  prepared.problem.options.progress = std::move(progress);
  prepared.problem.options.stop = stop;
  return run_mission(prepared.problem, *prepared.planner);
}

}  // namespace castaway
