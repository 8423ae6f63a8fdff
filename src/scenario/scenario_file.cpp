// The scenario file: its YAML read section by section into a Scenario (the composition of the
// section parsers, sections_*.cpp, over the YAML mechanics of yaml_reader.hpp). scenario.cpp
// builds the library's values from a Scenario, without YAML.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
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

namespace {

//! "61.0012 N, 3.9900 E (x 1 m, y 134 m)"; the metric part alone where the point has no latitude
//! and longitude (too far from the origin).
std::string position_text(const std::optional<geo::GeoPoint>& origin, std::array<double, 2> point) {
  const std::string metric = "x " + format_number(std::round(point[0]) + 0.0) + " m, y " +
                             format_number(std::round(point[1]) + 0.0) + " m";
  if (!origin) return metric;
  try {
    const geo::GeoPoint p = geo::LocalFrame(*origin).to_geographic(point);
    char text[64];
    std::snprintf(text, sizeof text, "%.4f %c, %.4f %c", std::abs(p.latitude), p.latitude < 0 ? 'S' : 'N',
                  std::abs(p.longitude), p.longitude < 0 ? 'W' : 'E');
    return std::string(text) + " (" + metric + ")";
  } catch (const std::invalid_argument&) {
    return metric;
  }
}

//! A leeway target's field must answer wherever and whenever the prediction asks it: at the datum
//! at the prior's time, over the grid (a lattice at the prediction's sampling spacing, its edges
//! and corners included), and over the whole search, from the prior's time to the mission's end.
//! A field with a fallback answers everywhere. Refused at the field's source key (its file, its
//! series), naming the file and the variable.
void check_field_coverage(const Reader& reader, const Scenario& s, const FieldSpec& spec,
                          const FieldLines& lines) {
  if (!spec.field || spec.fallback) return;
  const VectorField& field = *spec.field;
  const double begin = -s.prior_age;  // the datum's time, on the mission clock
  const double end = s.duration;
  const auto clock = [&](double t) {
    return s.start_time ? geo::format_utc_time(geo::UtcTime{s.start_time->seconds + t})
                        : format_number(t) + " s";
  };
  const std::string advice =
      " (set " + lines.key.substr(0, lines.key.rfind('.')) + ".fallback to give a value outside it)";
  const auto [first, last] = field.time_coverage();
  if (!(first <= begin && end <= last))
    reader.fail(lines.line, lines.key,
                field.description() + ": its times, " + clock(first) + " to " + clock(last) +
                    ", do not cover the search, from the prior's time " + clock(begin) + " to the end " +
                    clock(end) + advice);
  const std::array<double, 2> datum = prior_mean(s.prior);
  const auto where = [&](std::array<double, 2> p) { return position_text(s.origin, p); };
  if (!field.covers(datum[0], datum[1], begin))
    reader.fail(lines.line, lines.key,
                field.description() + ": the datum (the prior's mean), " + where(datum) +
                    ", lies outside it at " + clock(begin) + advice);
  // The lattice: points kFieldSampleSpacing apart or closer, at most 201 a side (wider grids are
  // checked more coarsely).
  const Grid& g = s.grid;
  const double width = g.x_max() - g.x_min, height = g.y_max() - g.y_min;
  const auto count = [](double extent) {
    return static_cast<int>(
        std::clamp(std::ceil(extent / LeewayDriftParameters::kFieldSampleSpacing), 1.0, 200.0));
  };
  const int nx = count(width), ny = count(height);
  std::vector<std::array<double, 2>> points;
  points.reserve(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) points.push_back({g.x_min + width * i / nx, g.y_min + height * j / ny});
  for (const auto& p : points)
    if (!field.covers(p[0], p[1], begin))
      reader.fail(lines.line, lines.key,
                  field.description() + ": the grid reaches " + where(p) + ", outside it at " + clock(begin) +
                      ": use a smaller grid" + advice);
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& source) {
  Reader reader(source);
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

  // The local frame, before any position is read: geography.origin, else the prior's geographic
  // mean or datum position. And the mission's start, before the launch times that may refer to it.
  if (const auto* v = root.get("geography")) s.origin = parse_geography(reader, *v);
  if (const auto* v = root.get("prior"); v && !s.origin) s.origin = geographic_prior_position(reader, *v);
  if (s.origin) {
    reader.backstop(section_line(root.get("geography") ? "geography" : "prior"), "geography.origin",
                    [&] { reader.set_frame(geo::LocalFrame(*s.origin)); });
  }
  if (const auto* v = root.get("mission")) s.start_time = mission_start_time(reader, *v);

  if (const auto* v = root.get("grid")) s.grid = parse_grid(reader, *v);
  PriorTime prior_time;
  if (const auto* v = root.get("prior")) s.prior = parse_prior(reader, *v, prior_time);
  if (const auto* v = root.get("sensor")) s.sensor = parse_sensor(reader, *v);
  TargetLines target_lines;
  if (const auto* v = root.get("target")) s.motion = parse_target(reader, *v, target_lines, s.start_time);
  int start_line = 0;
  if (const auto* v = root.get("vehicle"))
    parse_vehicle(reader, *v, s.vehicle, s.start, start_line, s.altitude);
  std::vector<VehicleLines> vehicle_lines;
  if (const auto* v = root.get("vehicles")) {
    if (const auto* one = root.get("vehicle")) {
      const Located& later = one->key_line > v->key_line ? *one : *v;
      reader.fail(later.key_line, later.key,
                  "`vehicle` (one vehicle) and `vehicles` (a team) cannot both be given: list the one "
                  "vehicle under `vehicles`");
    }
    s.vehicles = parse_vehicles(reader, *v, vehicle_lines, s.start_time);
  }
  int separation_line = 0;
  if (const auto* v = root.get("team")) s.team = parse_team(reader, *v, separation_line);
  if (const auto* v = root.get("comms")) {
    if (s.team.planning != TeamPlanning::decentralised)
      reader.fail(v->key_line, "comms",
                  "models the links of decentralised planning: set team.planning to decentralised (it is " +
                      to_string(s.team.planning) + ")");
    parse_comms(reader, *v, s.team.comms);
  }
  if (const auto* v = root.get("coast")) s.coast = parse_coast(reader, *v);
  if (const auto* v = root.get("no_fly_zones")) s.no_fly = parse_no_fly_zones(reader, *v);
  PatternKeys pattern_keys;
  if (const auto* v = root.get("planner")) s.planner = parse_planner(reader, *v, pattern_keys);
  if (const auto* v = root.get("mission")) {
    parse_mission(reader, *v, s);
  } else {
    reader.backstop(0, "mission", [&] { mission_options(s).validate(); });
  }
  if (const auto* v = root.get("outputs")) {
    s.outputs = parse_outputs(reader, *v, s);
  } else if (!s.geographic()) {
    s.outputs.geojson = s.outputs.kml = s.outputs.netcdf = s.outputs.routes = false;
  }

  // Checks across sections. A default value that clashes with a given one is reported where the
  // given one was written.
  if (prior_time.time) {
    if (!s.start_time)
      reader.fail(prior_time.line, "prior.time",
                  "needs mission.start_time, the instant of the mission clock's zero: the prior is predicted "
                  "from its time to the start");
    const double age = geo::seconds_between(*prior_time.time, *s.start_time);
    if (age < 0.0)
      reader.fail(prior_time.line, "prior.time",
                  "must not be after mission.start_time, " + geo::format_utc_time(*s.start_time) + " (got " +
                      geo::format_utc_time(*prior_time.time) + ", " + format_number(-age) + " s after it)");
    if (age > SearchProblem::kMaxPriorAge)
      reader.fail(prior_time.line, "prior.time",
                  "must be at most " + format_number(SearchProblem::kMaxPriorAge) +
                      " s (a week) before mission.start_time, " + geo::format_utc_time(*s.start_time) +
                      " (got " + format_number(age) + " s before it)");
    s.prior_time = prior_time.time;
    s.prior_age = age;
  }
  if (prior_time.distress_until) {
    const int line = prior_time.distress_until_line;
    if (!prior_time.time)
      reader.fail(line, "prior.distress_until",
                  "needs prior.time, the datum's time, at which the window of the distress's start opens");
    const double window = geo::seconds_between(*prior_time.time, *prior_time.distress_until);
    if (window < 0.0)
      reader.fail(line, "prior.distress_until",
                  "must not be before prior.time, " + geo::format_utc_time(*prior_time.time) + " (got " +
                      geo::format_utc_time(*prior_time.distress_until) + ", " + format_number(-window) +
                      " s before it)");
    if (window > s.prior_age)
      reader.fail(line, "prior.distress_until",
                  "must not be after mission.start_time, " + geo::format_utc_time(*s.start_time) +
                      ": the distress began before the search (got " +
                      geo::format_utc_time(*prior_time.distress_until) + ", " +
                      format_number(window - s.prior_age) + " s after it)");
    s.distress_window = window;
  }
  if (!s.grid.contains(s.start.x, s.start.y)) {
    reader.fail(first_positive({start_line, section_line("vehicle"), section_line("grid")}), "vehicle.start",
                "must lie inside the grid, x in [" + format_number(s.grid.x_min) + ", " +
                    format_number(s.grid.x_max()) + ") m and y in [" + format_number(s.grid.y_min) + ", " +
                    format_number(s.grid.y_max()) + ") m (got x " + format_number(s.start.x) + ", y " +
                    format_number(s.start.y) + ")");
  }
  // The team: every start inside the grid, every launch before the end, the separation kept at the start.
  for (std::size_t k = 0; k < s.vehicles.size(); ++k) {
    const VehicleSpec& v = s.vehicles[k];
    const std::string key = "vehicles[" + std::to_string(k) + "]";
    const VehicleLines& at = vehicle_lines[k];
    if (!s.grid.contains(v.start.x, v.start.y))
      reader.fail(first_positive({at.start, at.item, section_line("vehicles")}), key + ".start",
                  "must lie inside the grid, x in [" + format_number(s.grid.x_min) + ", " +
                      format_number(s.grid.x_max()) + ") m and y in [" + format_number(s.grid.y_min) + ", " +
                      format_number(s.grid.y_max()) + ") m (got x " + format_number(v.start.x) + ", y " +
                      format_number(v.start.y) + ")");
    if (!(v.launch_time < s.duration))
      reader.fail(first_positive({at.launch_time, at.item}), key + ".launch_time",
                  "must be before the mission's end, " + format_number(s.duration) + " s (got " +
                      format_number(v.launch_time) + " s)");
  }
  // No vehicle may start inside a no-fly zone that applies at its altitude.
  {
    const auto team = team_of(s);
    for (std::size_t k = 0; k < team.size(); ++k) {
      const double altitude = altitude_of(s, team[k]);
      const NoFlyZone* zone = zone_containing(s.no_fly, altitude, {team[k].start.x, team[k].start.y});
      if (!zone) continue;
      const bool one = s.vehicles.empty();
      const int line =
          one ? first_positive({start_line, section_line("vehicle"), section_line("no_fly_zones")})
              : first_positive({vehicle_lines[k].start, vehicle_lines[k].item});
      reader.fail(line, one ? "vehicle.start" : "vehicles[" + std::to_string(k) + "].start",
                  "lies inside no-fly zone '" + zone->name + "' (x " + format_number(team[k].start.x) +
                      " m, y " + format_number(team[k].start.y) + " m, at an altitude of " +
                      format_number(altitude) +
                      " m): start the vehicle outside it, or fly it outside the zone's floor and ceiling");
    }
  }
  if (s.vehicles.size() > 1 && s.team.separation > 0.0) {
    for (std::size_t a = 0; a < s.vehicles.size(); ++a)
      for (std::size_t b = a + 1; b < s.vehicles.size(); ++b) {
        const VehicleSpec &va = s.vehicles[a], &vb = s.vehicles[b];
        if (!flies_during(va.launch_time, va.endurance, 0.0, s.dt) ||
            !flies_during(vb.launch_time, vb.endurance, 0.0, s.dt))
          continue;
        const double d = std::hypot(va.start.x - vb.start.x, va.start.y - vb.start.y);
        if (d < s.team.separation)
          reader.fail(first_positive({separation_line, vehicle_lines[b].start, vehicle_lines[b].item}),
                      separation_line > 0 ? "team.separation" : "vehicles[" + std::to_string(b) + "].start",
                      "the vehicles flying from the start must be at least the separation, " +
                          format_number(s.team.separation) + " m, apart: " + va.name + " and " + vb.name +
                          " start " + format_number(d) +
                          " m apart (move a start, launch one later, or set team.separation to 0)");
      }
  }
  reader.backstop(first_positive({target_lines.convolution, section_line("target")}), "target",
                  [&] { check_convolution(s); });
  if (const auto* leeway = std::get_if<LeewaySpec>(&s.motion.model)) {
    check_field_coverage(reader, s, leeway->wind, target_lines.wind);
    if (leeway->current) check_field_coverage(reader, s, *leeway->current, target_lines.current);
  }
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
      const auto team = team_of(s);
      for (std::size_t k = 0; k < team.size(); ++k) {
        const SensorSpec& spec = sensor_of(s, team[k]);
        const PatternOptions laid =
            resolve_pattern(sub_area(*pattern, k, team.size()),
                            DetectionTable(*spec.model.make(), spec.threshold), team[k].vehicle.speed, s.dt);
        // Its legs must keep out of the no-fly zones: a pattern is never routed around one.
        check_pattern_clear(laid.pattern, pattern_waypoints(laid), s.no_fly, altitude_of(s, team[k]));
      }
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
