#pragma once
// Internal to castaway::scenario: the parsers of the scenario file's sections, each turning its
// YAML mapping into the library's values (sections_models.cpp: grid, prior, target, vehicle;
// sections_sensors.cpp: sensor; sections_planning.cpp: planner, mission, and the defaults that follow the
// prior and the drift). scenario.cpp composes them into a Scenario.

#include <array>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "castaway/core/predict.hpp"
#include "castaway/scenario/scenario.hpp"
#include "castaway/scenario/scenario_keys.hpp"
#include "scenario_detail.hpp"
#include "yaml_reader.hpp"

namespace castaway::detail {

//! The first of `lines` that is known (> 0), else 0.
[[nodiscard]] int first_positive(std::initializer_list<int> lines);

[[nodiscard]] Grid parse_grid(const Reader& reader, const Located& at);
//! `geography:`: its origin, when given.
[[nodiscard]] std::optional<geo::GeoPoint> parse_geography(const Reader& reader, const Located& at);
//! The prior's geographic mean (gaussian) or position (datum_point), when it is written as
//! {latitude, longitude}: the local frame's origin when geography.origin is not given.
[[nodiscard]] std::optional<geo::GeoPoint> geographic_prior_position(const Reader& reader, const Located& at);
//! When the prior was written (prior.time), and where.
struct PriorTime {
  std::optional<geo::UtcTime> time;
  int line = 0;
  std::optional<geo::UtcTime> distress_until;  //!< prior.distress_until
  int distress_until_line = 0;
};
[[nodiscard]] Prior parse_prior(const Reader& reader, const Located& at, PriorTime& time);
//! mission.start_time, when given (read before the sections that need it).
[[nodiscard]] std::optional<geo::UtcTime> mission_start_time(const Reader& reader, const Located& mission);
//! `section`: where the sensor sits in the table of keys ("sensor", "vehicles[].sensor").
[[nodiscard]] SensorSpec parse_sensor(const Reader& reader, const Located& at,
                                      std::string_view section = "sensor");

//! A sensor model as the file names it (sensor.type): its keys, for the table of keys
//! (scenario_keys(), each "sensor.<key>" with this type as its variant), and the parser of its
//! mapping. sections_sensors.cpp lists every type; adding a sensor model adds one entry there.
struct SensorType {
  std::string_view name;
  std::vector<ScenarioKey> keys;
  SensorParameters (*parse)(const Reader& reader, const Mapping& map);
};
[[nodiscard]] const std::vector<SensorType>& sensor_types();
//! Where a leeway target's field was given, for the checks across sections.
struct FieldLines {
  std::string key;   //!< its source's key: "target.wind.file", "target.current.series", ...
  int line = 0;      //!< of that key
  int fallback = 0;  //!< of its fallback key; 0 when none
};
//! Where target keys were written (0 when not), for the checks across sections.
struct TargetLines {
  int convolution = 0;  //!< target.convolution
  FieldLines wind, current;
};
//! `start_time` (mission.start_time) is the clock zero of a leeway target's field files and series.
[[nodiscard]] MotionSpec parse_target(const Reader& reader, const Located& at, TargetLines& lines,
                                      const std::optional<geo::UtcTime>& start_time = {});
void parse_vehicle(const Reader& reader, const Located& at, VehicleParameters& vehicle, Pose& start,
                   int& start_line, std::optional<double>& altitude);
//! Where a vehicle of the team was written, for the checks across sections.
struct VehicleLines {
  int item = 0, name = 0, start = 0, launch_time = 0;
};
//! The `vehicles:` list: at least one, each named (default "vehicle-<n>") and named once.
//! `start_time` (mission.start_time) turns a launch_time written as an ISO 8601 date-time into
//! seconds after it.
[[nodiscard]] std::vector<VehicleSpec> parse_vehicles(const Reader& reader, const Located& at,
                                                      std::vector<VehicleLines>& lines,
                                                      const std::optional<geo::UtcTime>& start_time = {});
//! `team:`; `separation_line`: where team.separation was written (0 when not).
[[nodiscard]] TeamSpec parse_team(const Reader& reader, const Located& at, int& separation_line);
void parse_comms(const Reader& reader, const Located& at, Communication& comms);

//! `coast:` (sections_areas.cpp): the land of a GeoJSON file, its path relative to the folder of
//! the scenario file (reader.source()); needs the reader's local frame.
[[nodiscard]] CoastSpec parse_coast(const Reader& reader, const Located& at);
//! `no_fly_zones:`: each zone's name (default "no-fly-<n>", unique), its polygon (`vertices`) or
//! GeoJSON polygons (`file`), and its altitude band.
[[nodiscard]] std::vector<NoFlyZone> parse_no_fly_zones(const Reader& reader, const Located& at);

//! `pattern_keys`: which placement keys a pattern planner was given (unused for other types).
[[nodiscard]] PlannerSpec parse_planner(const Reader& reader, const Located& at, PatternKeys& pattern_keys);
void parse_mission(const Reader& reader, const Located& at, Scenario& s);
//! `outputs:`, after the mission and the geography: a file format asked for (set true) in a scenario
//! without positions on the Earth is refused.
[[nodiscard]] OutputSpec parse_outputs(const Reader& reader, const Located& at, const Scenario& s);

}  // namespace castaway::detail
