// The scenario file: its YAML read section by section into a Scenario (the composition of the
// section parsers, sections_*.cpp, over the YAML mechanics of yaml_reader.hpp). scenario.cpp
// builds the library's values from a Scenario, without YAML.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

#include "castaway/core/motion.hpp"
#include "castaway/scenario/resources.hpp"
#include "castaway/scenario/scenario.hpp"
#include "castaway/scenario/scenario_keys.hpp"
#include "sections.hpp"
#include "yaml_reader.hpp"

namespace castaway {

using namespace detail;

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

}  // namespace castaway
