// Internal to castaway::scenario: the sections that say how to search (planner, mission), and the
// pattern defaults that follow the prior and the drift; sections.hpp.
#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "sections.hpp"

namespace castaway::detail {

PlanningBudget parse_budget(const Reader& reader, const Mapping& map, PlanningBudget budget) {
  if (const auto* v = map.get("max_evaluations")) budget.max_evaluations = reader.integer(*v);
  if (const auto* v = map.get("max_seconds")) budget.max_seconds = reader.number(*v);
  return budget;
}

//! 0 (the filter's table) or in (0, 1).
double parse_planning_threshold(const Reader& reader, const Mapping& map, double threshold) {
  if (const auto* v = map.get("planning_threshold")) {
    threshold = reader.number(*v);
  }
  return threshold;
}

PatternOptions parse_pattern(const Reader& reader, const Located& at, const Mapping& map, PatternKeys& keys) {
  reader.allow(map, "planner", "pattern", "for the pattern planner");
  PatternOptions o;
  if (const auto* v = map.get("pattern")) {
    o.pattern = reader.choice<Pattern>(*v, {{"expanding_square", Pattern::expanding_square},
                                            {"sector", Pattern::sector},
                                            {"parallel_track", Pattern::parallel_track},
                                            {"lawnmower", Pattern::lawnmower}});
  }
  if (const auto* v = map.get("datum")) {
    o.datum = reader.position(*v);
    keys.datum = true;
  }
  if (const auto* v = map.get("orientation_deg")) {
    // A compass bearing, like the target's drift keys: 90 (east) is 0 rad.
    o.orientation = drift_direction_from_bearing(reader.number(*v), BearingConvention::drift_towards);
    keys.orientation = true;
  }
  if (const auto* v = map.get("track_spacing")) o.track_spacing = reader.number(*v);
  if (const auto* v = map.get("sector_radius")) o.sector_radius = reader.number(*v);
  if (const auto* v = map.get("half_extent")) {
    const std::string constraint = "must be a list of 2 numbers > 0 [along, across] [m]";
    const auto items = reader.list(*v, constraint);
    if (items.size() != 2) reader.fail(*v, constraint + " (got " + std::to_string(items.size()) + " items)");
    o.half_extent = {reader.number(items[0]), reader.number(items[1])};
    keys.half_extent = true;
  }
  if (const auto* v = map.get("follow_drift")) o.follow_drift = reader.boolean(*v);
  reader.backstop(
      at.key_line, at.key, [&] { o.validate(); }, &map);
  return o;
}

RandomWalkSpec parse_random_walk(const Reader& reader, const Mapping& map) {
  reader.allow(map, "planner", "random_walk", "for the random_walk planner");
  RandomWalkSpec spec;
  if (const auto* v = map.get("seed")) spec.seed = reader.unsigned_integer(*v);
  if (const auto* v = map.get("hold")) spec.hold = reader.integer(*v);
  return spec;
}

PlannerSpec parse_planner(const Reader& reader, const Located& at, PatternKeys& pattern_keys) {
  enum class Kind { greedy, piecewise_constant, pattern, random_walk };
  const Mapping map = reader.mapping(at);
  Kind kind = Kind::greedy;
  if (const auto* v = map.get("type")) {
    kind = reader.choice<Kind>(*v, {{"greedy", Kind::greedy},
                                    {"piecewise_constant", Kind::piecewise_constant},
                                    {"pattern", Kind::pattern},
                                    {"random_walk", Kind::random_walk}});
  }

  PlannerSpec spec;
  if (kind == Kind::pattern) {
    spec.options = parse_pattern(reader, at, map, pattern_keys);
    return spec;
  }
  if (kind == Kind::random_walk) {
    spec.options = parse_random_walk(reader, map);
    return spec;
  }
  if (kind == Kind::greedy) {
    reader.allow(map, "planner", "greedy", "for the greedy planner");
    GreedyOptions o;
    if (const auto* v = map.get("coarse_samples")) o.coarse_samples = reader.integer(*v);
    if (const auto* v = map.get("turn_rate_tolerance")) o.turn_rate_tolerance = reader.number(*v);
    if (const auto* v = map.get("team_choice"))
      o.team = reader.choice<TeamChoice>(*v, {{"joint", TeamChoice::joint},
                                              {"sequential", TeamChoice::sequential},
                                              {"uncoordinated", TeamChoice::uncoordinated}});
    o.planning_threshold = parse_planning_threshold(reader, map, o.planning_threshold);
    o.budget = parse_budget(reader, map, o.budget);
    reader.backstop(
        at.key_line, at.key, [&] { o.validate(); }, &map);
    spec.options = o;
    return spec;
  }

  reader.allow(map, "planner", "piecewise_constant", "for the piecewise_constant planner");
  PiecewiseConstantOptions o;
  if (const auto* v = map.get("parameters")) o.parameters = reader.integer(*v);
  if (const auto* v = map.get("steps_per_parameter")) o.steps_per_parameter = reader.integer(*v);
  const long long horizon = static_cast<long long>(o.parameters) * o.steps_per_parameter;
  if (horizon > PiecewiseConstantOptions::kMaxHorizonSteps) {
    reader.fail(at.key_line, at.key,
                "parameters x steps_per_parameter must be at most " +
                    std::to_string(PiecewiseConstantOptions::kMaxHorizonSteps) + " steps (got " +
                    std::to_string(horizon) + ")");
  }
  if (const auto* v = map.get("objective")) {
    o.objective =
        reader.choice<Objective>(*v, {{"detection_probability", Objective::detection_probability},
                                      {"mean_time_to_detection", Objective::mean_time_to_detection}});
  }
  if (const auto* v = map.get("replan_period")) {
    o.replan_period = reader.integer(*v);
    if (o.replan_period > horizon) {
      reader.fail(*v, "must be at most the horizon, parameters x steps_per_parameter = " +
                          std::to_string(horizon) + " steps" + got(v->node));
    }
  }
  if (const auto* v = map.get("global")) {
    o.global = reader.choice<GlobalOptimizer>(*v, {{"cross_entropy", GlobalOptimizer::cross_entropy},
                                                   {"crs2", GlobalOptimizer::crs2},
                                                   {"none", GlobalOptimizer::none}});
  }
  if (const auto* v = map.get("population")) o.population = reader.integer(*v);
  if (const auto* v = map.get("elite_fraction")) o.elite_fraction = reader.number(*v);
  if (const auto* v = map.get("global_share")) o.global_share = reader.number(*v);
  if (const auto* v = map.get("restarts")) o.restarts = reader.integer(*v);
  if (const auto* v = map.get("greedy_seed_on_replan")) o.greedy_seed_on_replan = reader.boolean(*v);
  if (const auto* v = map.get("local_tolerance")) o.local_tolerance = reader.number(*v);
  if (const auto* v = map.get("local")) {
    o.local = reader.choice<LocalOptimizer>(
        *v, {{"gradient", LocalOptimizer::gradient}, {"bobyqa", LocalOptimizer::bobyqa}});
  }
  if (const auto* v = map.get("threads")) o.threads = reader.integer(*v);
  o.planning_threshold = parse_planning_threshold(reader, map, o.planning_threshold);
  if (const auto* v = map.get("planning_cell_factor")) o.planning_cell_factor = reader.integer(*v);
  if (const auto* v = map.get("seed")) o.seed = reader.unsigned_integer(*v);
  o.budget = parse_budget(reader, map, o.budget);
  reader.backstop(
      at.key_line, at.key, [&] { o.validate(); }, &map);
  spec.options = o;
  return spec;
}

//! Direction of the target's mean drift, counter-clockwise from east [rad]; nullopt for a static
//! target or a drift_diffusion target without drift.
std::optional<double> drift_direction(const MotionSpec& motion) {
  if (const auto* drift = std::get_if<WindDrift>(&motion.model)) return drift->direction_mean;
  if (const auto* drift = std::get_if<DriftDiffusionSpec>(&motion.model)) {
    if (drift->velocity[0] != 0.0 || drift->velocity[1] != 0.0) {
      return std::atan2(drift->velocity[1], drift->velocity[0]);
    }
  }
  return std::nullopt;
}

//! The placement keys a pattern planner was not given, laid by place_pattern() over the prior
//! and along the target's drift. Runs after the prior is known to put mass on the grid.
void resolve_pattern_defaults(Scenario& s, const PatternKeys& keys) {
  auto* o = std::get_if<PatternOptions>(&s.planner.options);
  if (!o) return;
  *o = place_pattern(*o, s.prior, s.grid, drift_direction(s.motion),
                     {!keys.datum, !keys.orientation, !keys.half_extent});
}

//! Times in [dt, duration], sorted, duplicates dropped, each on a scan of its own (scan_at_or_before): the
//! first scan comes at dt, and two times on one scan would report one result twice [s].
std::vector<double> parse_times(const Reader& reader, const Located& at, double duration, double dt) {
  const auto items = reader.list(at, "must be a list of times [s]");
  const NumberRange range{0.0, false, duration, true};
  std::vector<std::pair<double, const Located*>> given;
  for (const auto& item : items) {
    const double t = reader.number(item, range);
    if (scan_at_or_before(t, dt) < 1) {
      reader.fail(item, "must be at least dt = " + format_number(dt) + " s, the time of the first scan" +
                            got(item.node));
    }
    given.emplace_back(t, &item);
  }
  std::stable_sort(given.begin(), given.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> times;
  for (std::size_t k = 0; k < given.size(); ++k) {
    if (k > 0 && given[k].first == given[k - 1].first) continue;
    if (k > 0 && scan_at_or_before(given[k].first, dt) == scan_at_or_before(given[k - 1].first, dt)) {
      reader.fail(*given[k].second,
                  "falls on the same scan as " + format_number(given[k - 1].first) + " s (the scan of " +
                      format_number(static_cast<double>(scan_at_or_before(given[k].first, dt)) * dt) +
                      " s, dt = " + format_number(dt) + " s): give times on distinct scans" +
                      got(given[k].second->node));
    }
    times.push_back(given[k].first);
  }
  return times;
}

//! The default times that fall within the mission, one a scan, closed by the mission's end.
std::vector<double> clip_times(const std::vector<double>& defaults, double duration, double dt) {
  std::vector<double> times;
  for (const double t : defaults) {
    if (t > duration || scan_at_or_before(t, dt) < 1) continue;
    if (!times.empty() && scan_at_or_before(t, dt) == scan_at_or_before(times.back(), dt)) continue;
    times.push_back(t);
  }
  if (!times.empty() && scan_at_or_before(times.back(), dt) == scan_at_or_before(duration, dt))
    times.pop_back();
  times.push_back(duration);
  return times;
}

void parse_mission(const Reader& reader, const Located& at, Scenario& s) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "mission");
  if (const auto* v = map.get("duration")) s.duration = reader.number(*v);
  if (const auto* v = map.get("start_time")) s.start_time = reader.utc_time(*v);
  const Located* dt = map.get("dt");
  if (dt) s.dt = reader.number(*dt);
  if (s.dt > s.duration) {
    if (dt)
      reader.fail(*dt, "must be at most the duration, " + format_number(s.duration) + " s" + got(dt->node));
    const Located& duration = *map.get("duration");  // only a given duration can be below the default dt
    reader.fail(duration, "must be at least dt, " + format_number(s.dt) + " s" + got(duration.node));
  }
  if (const auto* v = map.get("report_times")) {
    s.report_times = parse_times(reader, *v, s.duration, s.dt);
  } else {
    s.report_times = clip_times(s.report_times, s.duration, s.dt);
  }
  if (const auto* v = map.get("snapshot_times")) {
    s.snapshot_times = parse_times(reader, *v, s.duration, s.dt);
  } else {
    s.snapshot_times = clip_times(s.snapshot_times, s.duration, s.dt);
  }
  if (const auto* v = map.get("prediction_drift")) s.filter.prediction_drift = reader.number(*v);
  if (const auto* v = map.get("max_scans_per_prediction"))
    s.filter.max_scans_per_prediction = reader.integer(*v);
  reader.backstop(
      at.key_line, at.key, [&] { mission_options(s).validate(); }, &map);
}

OutputSpec parse_outputs(const Reader& reader, const Located& at, const Scenario& s) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "outputs");
  OutputSpec outputs;
  const std::pair<const char*, bool OutputSpec::*> formats[] = {{"geojson", &OutputSpec::geojson},
                                                                {"kml", &OutputSpec::kml},
                                                                {"netcdf", &OutputSpec::netcdf},
                                                                {"routes", &OutputSpec::routes}};
  for (const auto& [key, flag] : formats) {
    const Located* v = map.get(key);
    if (!v) continue;
    outputs.*flag = reader.boolean(*v);
    if (outputs.*flag && !s.geographic())
      reader.fail(*v,
                  "needs positions on the Earth, and this scenario has none: give geography.origin (or "
                  "a prior at a latitude and longitude) so that the file's coordinates mean something");
  }
  if (const auto* v = map.get("route_tolerance")) outputs.route_tolerance = reader.number(*v);
  if (const auto* v = map.get("map_interval")) outputs.map_interval = reader.number(*v);
  if (!s.geographic()) outputs.geojson = outputs.kml = outputs.netcdf = outputs.routes = false;
  Scenario with = s;
  with.outputs = outputs;
  reader.backstop(
      at.key_line, at.key,
      [&] {
        outputs.validate();
        (void)output_times(with);
      },
      &map);
  return outputs;
}

int first_positive(std::initializer_list<int> lines) {
  for (const int line : lines)
    if (line > 0) return line;
  return 0;
}

}  // namespace castaway::detail
