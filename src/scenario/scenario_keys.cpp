#include "castaway/scenario/scenario_keys.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <deque>
#include <numbers>
#include <string>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/grid.hpp"
#include "castaway/core/kernel.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/sensor.hpp"
#include "castaway/core/vehicle.hpp"
#include "castaway/scenario/scenario.hpp"
#include "sections.hpp"

namespace castaway {

namespace {

//! Shortest text that reads back as the same double: whole numbers below a million without an
//! exponent, larger ones as 1e7 (no "+", no leading zero).
std::string format_bound(double value) {
  std::array<char, 32> buffer{};
  char* const first = buffer.data();
  char* const last = first + buffer.size();
  const bool whole = value == std::trunc(value) && std::abs(value) < 1e6;
  const auto result =
      whole ? std::to_chars(first, last, value, std::chars_format::fixed) : std::to_chars(first, last, value);
  std::string text(first, result.ptr);
  if (const auto e = text.find('e'); e != std::string::npos) {
    std::string exponent = text.substr(e + 1);
    const bool negative = exponent.front() == '-';
    if (exponent.front() == '+' || negative) exponent.erase(0, 1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    text = text.substr(0, e) + "e" + (negative ? "-" : "") + exponent;
  }
  return text;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

using namespace key_range;

constexpr double kCoordinate = Grid::kMaxCoordinate;

using K = KeyKind;

const std::vector<ScenarioKey> kCommonKeys{
    // Top level
    {"name", "", K::text},
    {"description", "", K::text},
    {"grid", "", K::section, {}, "", "Grid"},
    {"prior", "", K::section, {}, "", "Prior"},
    {"sensor", "", K::section},
    {"target", "", K::section},
    {"vehicle", "", K::section},
    {"vehicles", "", K::list},
    {"team", "", K::section},
    {"comms", "", K::section},
    {"planner", "", K::section},
    {"mission", "", K::section},
    {"geography", "", K::section},
    {"coast", "", K::section},
    {"no_fly_zones", "", K::list},
    {"outputs", "", K::section},
    // geography: the origin of the local metric frame
    {"geography.origin", "", K::section},
    {"geography.origin.latitude", "", K::number, closed(-90, 90), "deg", "GeoPoint.latitude"},
    {"geography.origin.longitude", "", K::number, closed(-180, 180), "deg", "GeoPoint.longitude"},
    // grid: the corner form and the centred form
    {"grid.x_min", "", K::number, closed(-kCoordinate, kCoordinate), "m", "Grid.x_min"},
    {"grid.y_min", "", K::number, closed(-kCoordinate, kCoordinate), "m", "Grid.y_min"},
    {"grid.cell_size", "", K::number, closed(Grid::kMinCellSize, Grid::kMaxCellSize), "m", "Grid.cell_size"},
    {"grid.columns", "", K::integer, closed(1, Grid::kMaxCells), "", "Grid.nx"},
    {"grid.rows", "", K::integer, closed(1, Grid::kMaxCells), "", "Grid.ny"},
    {"grid.center", "", K::point, closed(-kCoordinate, kCoordinate), "m"},
    {"grid.width", "", K::number, open_closed(0, 2 * kCoordinate), "m", "Grid.width"},
    {"grid.height", "", K::number, open_closed(0, 2 * kCoordinate), "m", "Grid.height"},
    // prior
    {"prior.type", "", K::choice},
    {"prior.time", "", K::date_time, {}, "", "SearchProblem.prior_age"},
    {"prior.distress_until", "", K::date_time, {}, "", "SearchProblem.distress_window"},
    {"prior.mean", "gaussian", K::point, closed(-kCoordinate, kCoordinate), "m", "GaussianPrior.mean"},
    {"prior.sigma", "gaussian", K::number, open_closed(0, GaussianPrior::kMaxSigma), "m",
     "GaussianPrior.covariance"},
    {"prior.covariance", "gaussian", K::matrix,
     closed(-GaussianPrior::kMaxSigma* GaussianPrior::kMaxSigma,
            GaussianPrior::kMaxSigma* GaussianPrior::kMaxSigma),
     "m^2", "GaussianPrior.covariance"},
    {"prior.components", "mixture", K::list, {}, "", "GaussianMixturePrior.components"},
    {"prior.components[].weight", "", K::number, open_closed(0, MixtureComponent::kMaxWeight), "",
     "MixtureComponent.weight"},
    {"prior.components[].mean", "", K::point, closed(-kCoordinate, kCoordinate), "m",
     "MixtureComponent.mean"},
    {"prior.components[].sigma", "", K::number, open_closed(0, GaussianPrior::kMaxSigma), "m",
     "MixtureComponent.covariance"},
    {"prior.components[].covariance", "", K::matrix,
     closed(-GaussianPrior::kMaxSigma* GaussianPrior::kMaxSigma,
            GaussianPrior::kMaxSigma* GaussianPrior::kMaxSigma),
     "m^2", "MixtureComponent.covariance"},
    {"prior.min", "rectangle", K::point, closed(-kCoordinate, kCoordinate), "m", "RectanglePrior.min"},
    {"prior.max", "rectangle", K::point, closed(-kCoordinate, kCoordinate), "m", "RectanglePrior.max"},
    {"prior.vertices", "polygon", K::points, closed(-kCoordinate, kCoordinate), "m", "PolygonPrior.vertices"},
    {"prior.position", "datum_point", K::point, closed(-kCoordinate, kCoordinate), "m"},
    {"prior.waypoints", "datum_line", K::points, closed(-kCoordinate, kCoordinate), "m",
     "LinePrior.waypoints"},
    {"prior.error", "datum_point|datum_line", K::number, open_closed(0, kCoordinate), "m",
     "LinePrior.cross_track_sd"},
    {"prior.error_nm", "datum_point|datum_line", K::number, open_closed(0, 5000), "NM",
     "LinePrior.cross_track_sd"},
    // sensor
    {"sensor.type", "", K::choice},
    // sensor.<key> of each sensor type: sections_sensors.cpp (sensor_types())
    {"sensor.threshold", "", K::number, open(0, 0.1), "", "DetectionTable.threshold"},
    // target
    {"target.motion", "", K::choice},
    {"target.wind_from_deg", "wind_drift", K::number, any(), "deg", "WindDrift.direction_mean"},
    {"target.drift_towards_deg", "wind_drift|drift_diffusion", K::number, any(), "deg",
     "WindDrift.direction_mean"},
    {"target.direction_sd_deg", "wind_drift", K::number, closed(0, 180), "deg", "WindDrift.direction_sd"},
    {"target.speed_shape_a", "wind_drift", K::number,
     closed(WindDrift::kMinSpeedShape, WindDrift::kMaxSpeedShape), "", "WindDrift.speed_shape_a"},
    {"target.speed_shape_b", "wind_drift", K::number,
     closed(WindDrift::kMinSpeedShape, WindDrift::kMaxSpeedShape), "", "WindDrift.speed_shape_b"},
    {"target.max_wind_speed", "wind_drift", K::number, open_closed(0, WindDrift::kMaxWindSpeed), "m/s",
     "WindDrift.max_wind_speed"},
    {"target.leeway", "wind_drift", K::number, open_closed(0, WindDrift::kMaxLeeway), "", "WindDrift.leeway"},
    {"target.drift_speed", "drift_diffusion", K::number, closed(0, DriftDiffusionSpec::kMaxSpeed), "m/s",
     "KernelMotion.velocity"},
    {"target.velocity", "drift_diffusion", K::point,
     closed(-DriftDiffusionSpec::kMaxSpeed, DriftDiffusionSpec::kMaxSpeed), "m/s", "KernelMotion.velocity"},
    {"target.diffusion", "drift_diffusion", K::number, closed(0, DriftDiffusionSpec::kMaxDiffusion), "m^2/s",
     "KernelMotion.diffusion"},
    {"target.diffusion_covariance", "drift_diffusion", K::matrix,
     closed(-DriftDiffusionSpec::kMaxDiffusion, DriftDiffusionSpec::kMaxDiffusion), "m^2/s",
     "KernelMotion.diffusion"},
    {"target.convolution", "wind_drift|drift_diffusion", K::choice},
    {"target.follow_drift", "wind_drift|drift_diffusion", K::boolean},
    {"target.object_class", "leeway", K::choice, {}, "", "LeewayParameters.object_class"},
    {"target.jibing_per_hour", "leeway", K::number, closed(0, LeewayParameters::kMaxJibingRate * 3600.0),
     "1/h", "LeewayParameters.jibing_rate"},
    {"target.prediction_interval", "leeway", K::number,
     closed(LeewayDriftParameters::kMinPredictionInterval, LeewayDriftParameters::kMaxPredictionInterval),
     "s", "LeewayDriftParameters.prediction_interval"},
    {"target.wind", "leeway", K::section},
    // target.wind.<key>: the field keys below (all_keys())
    {"target.current", "leeway", K::section},
    // target.current.<key>: as target.wind.<key>
    // vehicle
    {"vehicle.speed", "", K::number, open_closed(0, VehicleParameters::kMaxSpeed), "m/s",
     "VehicleParameters.speed"},
    {"vehicle.max_turn_rate", "", K::number, open_closed(0, VehicleParameters::kMaxTurnRate), "rad/s",
     "VehicleParameters.max_turn_rate"},
    {"vehicle.min_speed", "", K::number, closed(0, VehicleParameters::kMaxSpeed), "m/s",
     "VehicleParameters.min_speed"},
    {"vehicle.max_speed", "", K::number, open_closed(0, VehicleParameters::kMaxSpeed), "m/s",
     "VehicleParameters.max_speed"},
    // No field: Searcher's other fields keep being reported at the team's keys (key_of_field).
    {"vehicle.altitude", "", K::number, closed(0, 1e5), "m"},
    {"vehicle.start", "", K::section},
    {"vehicle.start.x", "", K::number, closed(-kCoordinate, kCoordinate), "m"},
    {"vehicle.start.y", "", K::number, closed(-kCoordinate, kCoordinate), "m"},
    {"vehicle.start.heading_deg", "", K::number, any(), "deg"},
    {"vehicle.start.latitude", "", K::number, closed(-90, 90), "deg"},
    {"vehicle.start.longitude", "", K::number, closed(-180, 180), "deg"},
    // vehicles: the team, each item a vehicle with its own sensor and hours
    {"vehicles[].name", "", K::text},
    // vehicles[].<key> of the airframe and start: as vehicle.<key>
    {"vehicles[].launch_time", "", K::number, closed(0, MissionOptions::kMaxDuration), "s",
     "Searcher.launch_time"},
    {"vehicles[].endurance", "", K::number, open_closed(0, MissionOptions::kMaxDuration), "s",
     "Searcher.endurance"},
    {"vehicles[].sensor", "", K::section},
    {"vehicles[].sensor.type", "", K::choice},
    // vehicles[].sensor.<key> of each sensor type: as sensor.<key>
    {"vehicles[].sensor.threshold", "", K::number, open(0, 0.1), "", "DetectionTable.threshold"},
    // coast: land from a GeoJSON file
    {"coast.file", "", K::text, {}, "", "SearchProblem.land"},
    // no_fly_zones: areas no vehicle may enter, each within an altitude band
    {"no_fly_zones[].name", "", K::text, {}, "", "NoFlyZone.name"},
    {"no_fly_zones[].vertices", "", K::points, closed(-kCoordinate, kCoordinate), "m", "NoFlyZone.area"},
    {"no_fly_zones[].file", "", K::text},
    {"no_fly_zones[].floor", "", K::number, any(), "m", "NoFlyZone.floor"},
    {"no_fly_zones[].ceiling", "", K::number, any(), "m", "NoFlyZone.ceiling"},
    // team
    {"team.separation", "", K::number, closed(0, SearchProblem::kMaxSeparation), "m",
     "SearchProblem.separation"},
    {"team.planning", "", K::choice},
    // comms: the links of decentralised planning
    {"comms.range", "", K::number, open_closed(0, 1e7), "m", "Communication.range"},
    {"comms.loss", "", K::number, closed(0, 1), "", "Communication.loss"},
    {"comms.latency", "", K::integer, closed(0, Communication::kMaxLatency), "", "Communication.latency"},
    {"comms.seed", "", K::seed, {}, "", "Communication.seed"},
    {"comms.plans", "", K::choice, {}, "", "Communication.plans"},
    // planner
    {"planner.type", "", K::choice},
    {"planner.team_choice", "greedy", K::choice, {}, "", "GreedyOptions.team"},
    {"planner.coarse_samples", "greedy", K::integer,
     closed(GreedyOptions::kMinCoarseSamples, GreedyOptions::kMaxCoarseSamples), "",
     "GreedyOptions.coarse_samples"},
    {"planner.turn_rate_tolerance", "greedy", K::number,
     closed(GreedyOptions::kMinTurnRateTolerance, GreedyOptions::kMaxTurnRateTolerance), "rad/s",
     "GreedyOptions.turn_rate_tolerance"},
    {"planner.parameters", "piecewise_constant", K::integer,
     closed(1, PiecewiseConstantOptions::kMaxParameters), "", "PiecewiseConstantOptions.parameters"},
    {"planner.steps_per_parameter", "piecewise_constant", K::integer,
     closed(1, PiecewiseConstantOptions::kMaxStepsPerParameter), "",
     "PiecewiseConstantOptions.steps_per_parameter"},
    {"planner.objective", "piecewise_constant", K::choice, {}, "", "PiecewiseConstantOptions.objective"},
    {"planner.replan_period", "piecewise_constant", K::integer,
     closed(0, PiecewiseConstantOptions::kMaxHorizonSteps), "", "PiecewiseConstantOptions.replan_period"},
    {"planner.global", "piecewise_constant", K::choice, {}, "", "PiecewiseConstantOptions.global"},
    {"planner.population", "piecewise_constant", K::integer,
     closed(4, PiecewiseConstantOptions::kMaxPopulation), "", "PiecewiseConstantOptions.population"},
    {"planner.elite_fraction", "piecewise_constant", K::number, open(0, 1), "",
     "PiecewiseConstantOptions.elite_fraction"},
    {"planner.global_share", "piecewise_constant", K::number, closed(0, 1), "",
     "PiecewiseConstantOptions.global_share"},
    {"planner.restarts", "piecewise_constant", K::integer, closed(0, PiecewiseConstantOptions::kMaxRestarts),
     "", "PiecewiseConstantOptions.restarts"},
    {"planner.greedy_seed_on_replan",
     "piecewise_constant",
     K::boolean,
     {},
     "",
     "PiecewiseConstantOptions.greedy_seed_on_replan"},
    {"planner.local_tolerance", "piecewise_constant", K::number,
     closed(PiecewiseConstantOptions::kMinLocalTolerance, PiecewiseConstantOptions::kMaxLocalTolerance),
     "rad/s", "PiecewiseConstantOptions.local_tolerance"},
    {"planner.local", "piecewise_constant", K::choice, {}, "", "PiecewiseConstantOptions.local"},
    {"planner.threads", "piecewise_constant", K::integer, closed(0, PiecewiseConstantOptions::kMaxThreads),
     "", "PiecewiseConstantOptions.threads"},
    {"planner.planning_threshold", "greedy|piecewise_constant", K::number, closed_open(0, 1), "",
     "GreedyOptions.planning_threshold|PiecewiseConstantOptions.planning_threshold"},
    {"planner.planning_cell_factor", "piecewise_constant", K::integer,
     closed(1, PiecewiseConstantOptions::kMaxPlanningCellFactor), "",
     "PiecewiseConstantOptions.planning_cell_factor"},
    {"planner.seed", "piecewise_constant|random_walk", K::seed, {}, "", "PiecewiseConstantOptions.seed"},
    {"planner.max_evaluations", "greedy|piecewise_constant", K::integer,
     closed(0, PlanningBudget::kMaxEvaluations), "", "PlanningBudget.max_evaluations"},
    {"planner.max_seconds", "greedy|piecewise_constant", K::number, closed(0, PlanningBudget::kMaxSeconds),
     "s", "PlanningBudget.max_seconds"},
    {"planner.pattern", "pattern", K::choice},
    {"planner.datum", "pattern", K::point, closed(-PatternOptions::kMaxDatum, PatternOptions::kMaxDatum), "m",
     "PatternOptions.datum"},
    {"planner.orientation_deg", "pattern", K::number, any(), "deg", "PatternOptions.orientation"},
    {"planner.track_spacing", "pattern", K::number, closed(0, PatternOptions::kMaxTrackSpacing), "m",
     "PatternOptions.track_spacing"},
    {"planner.sector_radius", "pattern", K::number, closed(0, PatternOptions::kMaxSectorRadius), "m",
     "PatternOptions.sector_radius"},
    {"planner.half_extent", "pattern", K::pair, open_closed(0, PatternOptions::kMaxHalfExtent), "m",
     "PatternOptions.half_extent"},
    {"planner.follow_drift", "pattern", K::boolean, {}, "", "PatternOptions.follow_drift"},
    {"planner.hold", "random_walk", K::integer, closed(1, RandomWalkPlanner::kMaxHold), "",
     "RandomWalkPlanner.hold"},
    // mission
    {"mission.duration", "", K::number, open_closed(0, MissionOptions::kMaxDuration), "s",
     "MissionOptions.duration"},
    {"mission.start_time", "", K::date_time},
    {"mission.dt", "", K::number, open_closed(0, MissionOptions::kMaxDt), "s", "MissionOptions.dt"},
    {"mission.report_times", "", K::times, open_closed(0, MissionOptions::kMaxDuration), "s"},
    {"mission.snapshot_times", "", K::times, open_closed(0, MissionOptions::kMaxDuration), "s",
     "MissionOptions.snapshot_times"},
    {"mission.prediction_drift", "", K::number, closed(0, FilterOptions::kMaxPredictionDrift), "cells",
     "FilterOptions.prediction_drift"},
    {"mission.max_scans_per_prediction", "", K::integer, closed(1, FilterOptions::kMaxScansPerPrediction), "",
     "FilterOptions.max_scans_per_prediction"},
    // outputs: the geographic files
    {"outputs.geojson", "", K::boolean},
    {"outputs.kml", "", K::boolean},
    {"outputs.netcdf", "", K::boolean},
    {"outputs.routes", "", K::boolean},
    {"outputs.route_tolerance", "", K::number,
     closed(OutputSpec::kMinRouteTolerance, OutputSpec::kMaxRouteTolerance), "m",
     "OutputSpec.route_tolerance"},
    {"outputs.map_interval", "", K::number, closed(0, MissionOptions::kMaxDuration), "s",
     "OutputSpec.map_interval"},
};

//! The keys of a wind or current field of a leeway target, after "target.wind." or
//! "target.current.": a file (with a fallback), a constant or a time series, each vector as
//! east/north components or a speed with a compass bearing.
const std::vector<ScenarioKey> kFieldKeys{
    {"file", "", K::path},   {"fallback", "", K::section},        {"constant", "", K::section},
    {"series", "", K::list}, {"series[].time", "", K::date_time},
};
//! The keys of one vector (under fallback, constant, series[]).
const std::vector<ScenarioKey> kVectorKeys{
    {"east", "", K::number, closed(-FieldSpec::kMaxSpeed, FieldSpec::kMaxSpeed), "m/s"},
    {"north", "", K::number, closed(-FieldSpec::kMaxSpeed, FieldSpec::kMaxSpeed), "m/s"},
    {"speed", "", K::number, closed(0, FieldSpec::kMaxSpeed), "m/s"},
    {"from_deg", "", K::number, any(), "deg"},
    {"towards_deg", "", K::number, any(), "deg"},
};

//! The common keys with each sensor type's keys after sensor.type, in the order of the docs.
std::vector<ScenarioKey> all_keys() {
  // The paths of the team's airframe and sensor keys, kept for the program's lifetime (keys hold
  // views).
  static std::deque<std::string> prefixed;
  std::vector<ScenarioKey> keys;
  for (const auto& key : kCommonKeys) {
    keys.push_back(key);
    if (key.path == "sensor.type")
      for (const auto& type : detail::sensor_types())
        keys.insert(keys.end(), type.keys.begin(), type.keys.end());
    if (key.path == "vehicles[].name")
      for (ScenarioKey k : kCommonKeys)
        if (k.path.starts_with("vehicle.")) {
          k.path = prefixed.emplace_back("vehicles[]." + std::string(k.path.substr(8)));
          keys.push_back(k);
        }
    if (key.path == "target.wind" || key.path == "target.current") {
      const std::string field(key.path);
      for (ScenarioKey k : kFieldKeys) {
        const std::string path = field + "." + std::string(k.path);
        k.path = prefixed.emplace_back(path);
        keys.push_back(k);
        // A vector's keys under each mapping that holds one: fallback, constant, each series item.
        std::string vector;
        if (path.ends_with(".fallback") || path.ends_with(".constant")) vector = path;
        if (path.ends_with(".series[].time")) vector = field + ".series[]";
        if (vector.empty()) continue;
        for (ScenarioKey v : kVectorKeys) {
          v.path = prefixed.emplace_back(vector + "." + std::string(v.path));
          keys.push_back(v);
        }
      }
    }
    if (key.path == "vehicles[].sensor.type")
      for (const auto& type : detail::sensor_types())
        for (ScenarioKey k : type.keys) {
          k.path = prefixed.emplace_back("vehicles[]." + std::string(k.path));
          keys.push_back(k);
        }
  }
  return keys;
}

const std::vector<ScenarioKey> kKeys = all_keys();

//! "prior.components[2].weight" → "prior.components[].weight"; an item of a point, matrix or
//! list ("prior.mean[0]", "prior.covariance[1][0]", "mission.report_times[3]") → its key.
std::string normalised(std::string_view path) {
  std::string out;
  for (std::size_t k = 0; k < path.size(); ++k) {
    out += path[k];
    if (path[k] != '[') continue;
    while (k + 1 < path.size() && path[k + 1] != ']') ++k;
  }
  while (out.ends_with("[]")) out.resize(out.size() - 2);
  return out;
}

//! Whether `pred` holds for an item of a '|'-separated list ("greedy|piecewise_constant").
template <class Pred>
bool any_item(std::string_view list, Pred pred) {
  for (std::size_t begin = 0; begin <= list.size();) {
    const std::size_t end = std::min(list.find('|', begin), list.size());
    if (pred(list.substr(begin, end - begin))) return true;
    begin = end + 1;
  }
  return false;
}

bool in_variants(std::string_view variants, std::string_view variant) {
  return variants.empty() || any_item(variants, [&](std::string_view v) { return v == variant; });
}

}  // namespace

bool NumberRange::contains(double v) const {
  if (min_inclusive ? v < min : v <= min) return false;
  if (max_inclusive ? v > max : v >= max) return false;
  return true;
}

std::string NumberRange::describe() const {
  const bool has_min = min > -kInf, has_max = max < kInf;
  if (has_min && has_max)
    return std::string(" in ") + (min_inclusive ? "[" : "(") + format_bound(min) + ", " + format_bound(max) +
           (max_inclusive ? "]" : ")");
  if (has_min) return (min_inclusive ? " >= " : " > ") + format_bound(min);
  if (has_max) return (max_inclusive ? " <= " : " < ") + format_bound(max);
  return "";
}

const std::vector<ScenarioKey>& scenario_keys() { return kKeys; }

const ScenarioKey* find_scenario_key(std::string_view path) {
  const std::string key = normalised(path);
  for (const auto& k : kKeys)
    if (k.path == key) return &k;
  return nullptr;
}

std::string key_of_field(std::string_view field, const std::function<bool(std::string_view)>& written) {
  const std::string_view type = field.substr(0, field.find('.'));
  const auto same_type = [&](std::string_view f) {
    return f == type || (f.size() > type.size() && f.starts_with(type) && f[type.size()] == '.');
  };
  const ScenarioKey* first = nullptr;
  const ScenarioKey* of_type = nullptr;
  for (const auto& k : kKeys) {
    if (k.fields.empty()) continue;
    if (any_item(k.fields, [&](std::string_view f) { return f == field; })) {
      if (written && written(k.path)) return std::string(k.path);
      if (first == nullptr) first = &k;
    } else if (of_type == nullptr && any_item(k.fields, same_type)) {
      of_type = &k;
    }
  }
  if (first != nullptr) return std::string(first->path);
  if (of_type != nullptr) return std::string(of_type->path.substr(0, of_type->path.find('.')));
  return "";
}

std::vector<std::string_view> allowed_keys(std::string_view section, std::string_view variant) {
  std::vector<std::string_view> names;
  for (const auto& k : kKeys) {
    const auto dot = k.path.rfind('.');
    const std::string_view parent =
        dot == std::string_view::npos ? std::string_view{} : k.path.substr(0, dot);
    const std::string_view name = dot == std::string_view::npos ? k.path : k.path.substr(dot + 1);
    if (parent != section || !in_variants(k.variants, variant)) continue;
    bool seen = false;
    for (const auto n : names) seen = seen || n == name;
    if (!seen) names.push_back(name);
  }
  return names;
}

}  // namespace castaway
