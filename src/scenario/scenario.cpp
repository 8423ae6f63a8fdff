#include "castaway/scenario/scenario.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string_view>
#include <utility>

#include "castaway/core/leeway_drift.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/paper_scenario.hpp"  // generated from examples/paper-static-greedy.yaml
#include "castaway/scenario/scenario_keys.hpp"
#include "scenario_detail.hpp"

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
  options.filter = s.filter;
  return options;
}

void OutputSpec::validate() const {
  if (!(route_tolerance >= kMinRouteTolerance && route_tolerance <= kMaxRouteTolerance))
    throw ParameterError("OutputSpec.route_tolerance", "must be in [" + format_number(kMinRouteTolerance) +
                                                           ", " + format_number(kMaxRouteTolerance) +
                                                           "] m (got " + format_number(route_tolerance) +
                                                           ")");
  if (!(map_interval >= 0.0 && std::isfinite(map_interval)))
    throw ParameterError("OutputSpec.map_interval", "must be 0 or a positive number of seconds (got " +
                                                        format_number(map_interval) + ")");
}

std::vector<double> output_times(const Scenario& s) {
  std::vector<double> times;
  if (!s.geographic() || !s.outputs.any()) return times;
  times = s.report_times;
  times.insert(times.end(), s.snapshot_times.begin(), s.snapshot_times.end());
  if (s.outputs.netcdf && s.outputs.map_interval > 0.0) {
    const double frames = std::floor(s.duration / s.outputs.map_interval);
    if (frames > OutputSpec::kMaxMapFrames)
      throw ParameterError("OutputSpec.map_interval",
                           "gives " + format_number(frames) + " NetCDF frames over the " +
                               format_number(s.duration) + " s mission: at most " +
                               format_number(OutputSpec::kMaxMapFrames) +
                               " (each keeps a copy of the belief); take a longer interval");
    for (double k = 1.0; k <= frames; ++k) times.push_back(k * s.outputs.map_interval);
  }
  std::sort(times.begin(), times.end());
  // One a scan, the first time asked for it.
  std::vector<double> kept;
  for (const double t : times) {
    if (scan_at_or_before(t, s.dt) < 1) continue;
    if (!kept.empty() && scan_at_or_before(t, s.dt) == scan_at_or_before(kept.back(), s.dt)) continue;
    kept.push_back(t);
  }
  return kept;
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
                                              "lawnmower",        "random_walk",      "sequential",
                                              "uncoordinated",    "independent"};
  return names;
}

Scenario with_named_planner(const Scenario& scenario, const std::string& name) {
  Scenario s = scenario;
  s.name = scenario.name + "/" + name;
  if (name == "greedy") {
    s.planner.options = GreedyOptions{};
    s.team.planning = TeamPlanning::centralised;
  } else if (name == "sequential" || name == "uncoordinated") {
    GreedyOptions o;
    o.team = name == "sequential" ? TeamChoice::sequential : TeamChoice::uncoordinated;
    s.planner.options = o;
    s.team.planning = TeamPlanning::centralised;
  } else if (name == "independent") {
    s.planner.options = GreedyOptions{};
    s.team.planning = TeamPlanning::independent;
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

std::string to_string(TeamPlanning planning) {
  switch (planning) {
    case TeamPlanning::centralised:
      return "centralised";
    case TeamPlanning::decentralised:
      return "decentralised";
    case TeamPlanning::independent:
      return "independent";
  }
  return "unknown";
}

std::vector<VehicleSpec> team_of(const Scenario& scenario) {
  if (!scenario.vehicles.empty()) return scenario.vehicles;
  VehicleSpec one;
  one.name = "vehicle";
  one.vehicle = scenario.vehicle;
  one.start = scenario.start;
  one.altitude = scenario.altitude;
  return {one};
}

const SensorSpec& sensor_of(const Scenario& scenario, const VehicleSpec& vehicle) {
  return vehicle.sensor ? *vehicle.sensor : scenario.sensor;
}

double altitude_of(const Scenario& scenario, const VehicleSpec& vehicle) {
  if (vehicle.altitude) return *vehicle.altitude;
  if (const auto* radar = sensor_of(scenario, vehicle).model.get_if<RadarParameters>())
    return radar->altitude;
  return Searcher::kDefaultAltitude;
}

std::unique_ptr<SensorModel> make_sensor(const Scenario& scenario) { return scenario.sensor.model.make(); }

std::unique_ptr<MotionModel> make_motion(const Scenario& scenario) {
  if (const auto* leeway = std::get_if<LeewaySpec>(&scenario.motion.model)) {
    if (!leeway->wind.field)
      throw std::invalid_argument(
          "target.wind: a leeway target needs a wind field (file, constant or series)");
    LeewayDriftParameters parameters;
    parameters.leeway = leeway->leeway;
    // The prior holds at the datum's time. With a distress window the drift starts at the window's
    // start and the leeway errors count from its midpoint, the objects' mean start (the Monte Carlo
    // truth counts from each object's own start).
    parameters.drift_start = -scenario.prior_age;
    if (scenario.distress_window > 0.0)
      parameters.error_start = -scenario.prior_age + 0.5 * scenario.distress_window;
    parameters.prediction_interval = leeway->prediction_interval;
    // Objects driven onto the coast strand there (docs/model.md, "Leeway drift on the grid").
    return std::make_unique<LeewayDrift>(parameters, leeway->wind.field,
                                         leeway->current ? leeway->current->field : nullptr,
                                         scenario.coast ? scenario.coast->land : nullptr);
  }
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
  const std::vector<VehicleSpec> team = team_of(scenario);
  const bool one = scenario.vehicles.empty();
  for (std::size_t k = 0; k < team.size(); ++k) {
    const std::string key = one ? "vehicle" : "vehicles[" + std::to_string(k) + "]";
    at_key(key, [&] {
      team[k].vehicle.validate();
      if (!scenario.grid.contains(team[k].start.x, team[k].start.y) || !std::isfinite(team[k].start.heading))
        throw std::invalid_argument(key + ".start: must lie inside the grid, with a finite heading");
      return 0;
    });
  }
  PreparedScenario prepared;
  SearchProblem& problem = prepared.problem;
  problem.prior = at_key("prior", [&] { return make_prior_belief(scenario.grid, scenario.prior); });
  problem.motion = at_key("target", [&] {
    check_convolution(scenario);
    return std::shared_ptr<const MotionModel>(make_motion(scenario));
  });
  // The scenario's sensor, made once and shared by every vehicle that flies it.
  std::shared_ptr<const SensorModel> shared_sensor;
  std::shared_ptr<const DetectionTable> shared_table;
  for (std::size_t k = 0; k < team.size(); ++k) {
    const VehicleSpec& v = team[k];
    const std::string key = v.sensor ? "vehicles[" + std::to_string(k) + "].sensor" : "sensor";
    std::shared_ptr<const SensorModel> sensor;
    std::shared_ptr<const DetectionTable> table;
    if (!v.sensor && shared_sensor) {
      sensor = shared_sensor;
      table = shared_table;
    } else {
      const SensorSpec& spec = sensor_of(scenario, v);
      sensor = at_key(key, [&] { return std::shared_ptr<const SensorModel>(spec.model.make()); });
      table = at_key(key, [&] { return std::make_shared<const DetectionTable>(*sensor, spec.threshold); });
      if (!v.sensor) {
        shared_sensor = sensor;
        shared_table = table;
      }
    }
    prepared.sensors.push_back(sensor);
    Searcher searcher = make_searcher(v.vehicle, table, v.start, v.name);
    searcher.launch_time = v.launch_time;
    searcher.endurance = v.endurance;
    searcher.altitude = altitude_of(scenario, v);
    problem.searchers.push_back(std::move(searcher));
  }
  prepared.sensor = prepared.sensors.front();
  problem.options = mission_options(scenario);
  problem.separation = scenario.team.separation;
  problem.prior_age = scenario.prior_age;
  problem.distress_window = scenario.distress_window;
  problem.no_fly = scenario.no_fly;
  if (scenario.coast && scenario.coast->land) {
    // The target is afloat: the prior's mass on land is removed, and the share reported.
    problem.land = scenario.coast->land;
    problem.prior_on_land = at_key("coast.file", [&] { return remove_land(problem.prior, *problem.land); });
  }
  prepared.origin = scenario.origin;
  prepared.start_time = scenario.start_time;
  if (scenario.team.planning == TeamPlanning::decentralised) {
    problem.communication = scenario.team.comms;
  } else if (scenario.team.planning == TeamPlanning::independent) {
    Communication none;  // no link at all: every message lost, no plan known
    none.loss = 1.0;
    none.plans = PlanKnowledge::none;
    none.positions_known = false;
    problem.communication = none;
  }
  at_key(one ? "vehicle" : "vehicles", [&] {
    problem.validate();
    return 0;
  });
  prepared.planner = at_key("planner", [&] {
    // A pattern's spacing comes from its sensor's sweep width: one that sweeps nothing is refused now.
    if (const auto* pattern = std::get_if<PatternOptions>(&scenario.planner.options))
      for (std::size_t k = 0; k < team.size(); ++k) {
        const PatternOptions laid =
            resolve_pattern(sub_area(*pattern, k, team.size()), *problem.searchers[k].detection,
                            team[k].vehicle.speed, scenario.dt);
        check_pattern_clear(laid.pattern, pattern_waypoints(laid), problem.no_fly,
                            problem.searchers[k].altitude);
      }
    return make_planner(scenario);
  });
  return prepared;
}

MissionResult run_scenario(const Scenario& scenario, std::function<void(const MissionProgress&)> progress,
                           const std::atomic<bool>* stop) {
  PreparedScenario prepared = prepare(scenario);
  // The geographic outputs read the belief at their own times too.
  auto& snapshots = prepared.problem.options.snapshot_times;
  for (const double t : output_times(scenario)) {
    const bool known = std::any_of(snapshots.begin(), snapshots.end(), [&](double s) {
      return scan_at_or_before(s, scenario.dt) == scan_at_or_before(t, scenario.dt);
    });
    if (!known) snapshots.push_back(t);
  }
  prepared.problem.options.progress = std::move(progress);
  prepared.problem.options.stop = stop;
  return run_mission(prepared.problem, *prepared.planner);
}

}  // namespace castaway
