// Leeway targets in scenario files: the keys and their defaults, the wind and current fields in
// each form (file, constant, series) with the from/towards conventions checked in closed form,
// file paths relative to the scenario file, and the bad field files (written here with ncgen from
// CDL text) refused at their key, naming the file and the variable.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "castaway/core/leeway.hpp"
#include "castaway/core/leeway_drift.hpp"
#include "castaway/geo/netcdf_field.hpp"
#include "castaway/scenario/resources.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = CASTAWAY_FIELD_TEST_DIR;
const std::string kArome = CASTAWAY_SOURCE_DIR "/../shared/data/met/arome-metcoop-20160114-subset.nc";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

//! A geographic search 4 km across at 61° N, 4° E: the datum's time 00:00, the start 00:30, 600 s;
//! `target` is the target section's body after its object class (indented two spaces).
std::string scenario_with_target(const std::string& target,
                                 const std::string& object_class = "LIFE-RAFT-DB-11") {
  return "name: leeway\n"
         "geography:\n  origin: {latitude: 61, longitude: 4}\n"
         "grid: {center: [0, 0], width: 4000, height: 4000, cell_size: 100}\n"
         "prior:\n  type: datum_point\n  position: {latitude: 61, longitude: 4}\n  error: 500\n"
         "  time: 2016-01-14T00:00:00Z\n"
         "vehicle: {start: {x: -1500, y: -1500, heading_deg: 45}}\n"
         "mission: {start_time: 2016-01-14T00:30:00Z, duration: 600, report_times: [600], snapshot_times: "
         "[600]}\n"
         "target:\n  motion: leeway\n  object_class: " +
         object_class + "\n" + target;
}

const LeewaySpec& leeway_of(const Scenario& s) { return std::get<LeewaySpec>(s.motion.model); }

void expect_near(std::array<double, 2> got, std::array<double, 2> want, double tolerance = 1e-12) {
  EXPECT_NEAR(got[0], want[0], tolerance);
  EXPECT_NEAR(got[1], want[1], tolerance);
}

// ---------------------------------------------------------------------------------------------
// Keys and conventions

TEST(ScenarioLeeway, KeysTakeTheirDefaults) {
  const Scenario s = parse_scenario(
      "target:\n  motion: leeway\n  object_class: life-raft-db-11\n  wind:\n    constant: {east: 5, north: "
      "0}\n",
      "leeway.yaml");
  const LeewaySpec& l = leeway_of(s);
  EXPECT_EQ(l.leeway.object_class, "LIFE-RAFT-DB-11");  // as the table spells it
  EXPECT_EQ(l.leeway.jibing_rate, LeewayParameters::kDefaultJibingRate);
  EXPECT_EQ(l.prediction_interval, 300.0);
  EXPECT_FALSE(l.current.has_value());
  EXPECT_FALSE(l.wind.fallback.has_value());
  EXPECT_TRUE(l.wind.file.empty());
  EXPECT_EQ(l.wind.summary, "constant east 5, north 0 m/s");
  const auto motion = make_motion(s);
  const auto* drift = dynamic_cast<const LeewayDrift*>(motion.get());
  ASSERT_NE(drift, nullptr);
  EXPECT_EQ(drift->parameters().drift_start, 0.0);  // no prior.time: the prior holds at the start
  EXPECT_EQ(drift->object_class().key, "LIFE-RAFT-DB-11");
}

TEST(ScenarioLeeway, JibingIsPerHourAndTheDriftStartsAtThePriorsTime) {
  const Scenario s = parse_scenario(scenario_with_target("  jibing_per_hour: 0.5\n  prediction_interval: 60\n"
                                                         "  wind:\n    constant: {east: 5, north: 0}\n"),
                                    "leeway.yaml");
  EXPECT_DOUBLE_EQ(leeway_of(s).leeway.jibing_rate, 0.5 / 3600.0);
  const auto motion = make_motion(s);
  const auto& drift = dynamic_cast<const LeewayDrift&>(*motion);
  EXPECT_EQ(drift.parameters().prediction_interval, 60.0);
  EXPECT_EQ(drift.parameters().drift_start, -1800.0);  // prior.time 00:00, mission.start_time 00:30
  EXPECT_DOUBLE_EQ(drift.parameters().leeway.jibing_rate, 0.5 / 3600.0);
}

TEST(ScenarioLeeway, AWindFromTheNorthDrivesTheObjectSouth) {
  // Meteorological: from_deg 0 blows towards the south, the same as towards_deg 180.
  for (const char* wind : {"{speed: 10, from_deg: 0}", "{speed: 10, towards_deg: 180}",
                           "{speed: 10, from_deg: 360}", "{east: 0, north: -10}"}) {
    SCOPED_TRACE(wind);
    const Scenario s = parse_scenario(
        scenario_with_target("  wind:\n    constant: " + std::string(wind) + "\n"), "leeway.yaml");
    expect_near(leeway_of(s).wind.field->value(0, 0, 0), {0.0, -10.0});
    const auto motion = make_motion(s);
    const auto& drift = dynamic_cast<const LeewayDrift&>(*motion);
    // Closed form: downwind (south) the class's a_dw U + b_dw plus the mean of its truncated error
    // (at 10 m/s the tabulated sd); crosswind on the right branch, 90° clockwise from downwind
    // seen from above, which is west: a_r U + b_r.
    const LeewayClass& c = leeway_class("LIFE-RAFT-DB-11");
    const double downwind =
        c.downwind.slope * 10.0 + c.downwind.offset + leeway_error_moments(c).downwind_mean * c.downwind.sd;
    const double right = c.right.slope * 10.0 + c.right.offset;
    const double left = c.left.slope * 10.0 + c.left.offset;
    expect_near(drift.local_drift(LeewayBranch::right, 0, 0, 0).velocity, {-right, -downwind}, 1e-9);
    expect_near(drift.local_drift(LeewayBranch::left, 0, 0, 0).velocity, {-left, -downwind}, 1e-9);
    EXPECT_GT(downwind, 0.2);  // a raft makes a few per cent of the wind
  }
}

TEST(ScenarioLeeway, ACurrentGoesTowardsItsBearing) {
  // Oceanographic: towards_deg 45 flows to the north-east; from_deg 225 is the same vector. At calm
  // the object has no leeway and drifts with the current alone.
  for (const char* current : {"{speed: 0.2, towards_deg: 45}", "{speed: 0.2, from_deg: 225}",
                              "{east: 0.1414213562373095, north: 0.1414213562373095}"}) {
    SCOPED_TRACE(current);
    const Scenario s = parse_scenario(scenario_with_target("  wind:\n    constant: {east: 0, north: 0}\n"
                                                           "  current:\n    constant: " +
                                                           std::string(current) + "\n"),
                                      "leeway.yaml");
    const double c = 0.2 / std::sqrt(2.0);
    expect_near(leeway_of(s).current->field->value(100, 100, 0), {c, c});
    const auto motion = make_motion(s);
    expect_near(dynamic_cast<const LeewayDrift&>(*motion).local_drift(LeewayBranch::left, 0, 0, 0).velocity,
                {c, c});
  }
  const Scenario s =
      parse_scenario(scenario_with_target("  wind:\n    constant: {speed: 12, from_deg: 270}\n"
                                          "  current:\n    constant: {speed: 0.2, towards_deg: 45}\n"),
                     "leeway.yaml");
  EXPECT_EQ(leeway_of(s).wind.summary, "constant 12 m/s from 270°");
  EXPECT_EQ(leeway_of(s).current->summary, "constant 0.2 m/s towards 45°");
}

TEST(ScenarioLeeway, ASeriesIsLinearInTimeOnTheMissionClockWithItsFallbackOutside) {
  const Scenario s =
      parse_scenario(scenario_with_target("  wind:\n    series:\n"
                                          "      - {time: 2016-01-14T00:00:00Z, east: 0, north: 0}\n"
                                          "      - {time: 2016-01-14T02:00:00Z, speed: 4, towards_deg: 90}\n"
                                          "    fallback: {speed: 1, from_deg: 180}\n"),
                     "leeway.yaml");
  const FieldSpec& wind = leeway_of(s).wind;
  // 01:00 is 1800 s after the start, halfway through the series.
  expect_near(wind.field->value(0, 0, 1800.0), {2.0, 0.0});
  expect_near(wind.field->value(0, 0, -1800.0), {0.0, 0.0});
  EXPECT_FALSE(wind.field->covers(0, 0, 5401.0));
  expect_near(wind.field->value(0, 0, 5401.0), {0.0, 1.0});  // from the south: towards the north
  ASSERT_TRUE(wind.fallback.has_value());
  EXPECT_EQ(wind.summary,
            "series of 2 values from 2016-01-14T00:00:00Z to 2016-01-14T02:00:00Z, fallback 1 m/s from 180°");
}

TEST(ScenarioLeeway, TheEstimateCountsTheLayersAndTheWholeGridRollouts) {
  // No kernel to ask for (Transition::uniform_kernel() is null): three layer shares a cell, and a
  // piecewise-constant plan's rollouts copy and predict the whole grid at every step.
  const std::string target = "  wind:\n    constant: {speed: 10, from_deg: 270}\n";
  const Scenario greedy = parse_scenario(scenario_with_target(target), "leeway.yaml");
  const Scenario receding =
      parse_scenario(scenario_with_target(target) +
                         "planner: {type: piecewise_constant, parameters: 3, steps_per_parameter: 10, "
                         "replan_period: 10, max_evaluations: 300}\n",
                     "leeway.yaml");
  const WorkEstimate g = estimate_work(greedy), r = estimate_work(receding);
  EXPECT_EQ(g.bytes_per_cell, 32.0);
  EXPECT_GE(g.belief_bytes, 32.0 * 1600 * 10);
  // 60 plans of 300 rollouts of 30 steps over 1600 cells, at about a nanosecond a cell and step.
  EXPECT_GT(r.mission_seconds - g.mission_seconds, 60 * 300 * 30 * 1600 * 0.9e-9);
  EXPECT_GT(estimate_work(greedy, 1000).trial_seconds, 1000 * (600 + 1800) * 0.5e-6);
}

// ---------------------------------------------------------------------------------------------
// Files

//! A small CF file of a current on a regular latitude/longitude grid, written with ncgen from CDL.
struct CurrentFile {
  std::string name = "current.nc";
  double south = 60.8, north = 61.2, west = 3.6, east = 4.4;  //!< [deg]
  std::vector<double> hours{0.0, 3.0};                        //!< since 2016-01-14T00:00:00Z
  std::string units = "m s-1";
  std::string u_standard_name = "eastward_sea_water_velocity";
  std::string v_standard_name = "northward_sea_water_velocity";
  double u = 0.1, v = 0.2;  //!< everywhere, always [units]
};

//! Writes the file under `folder` (ncgen from the CDL text); returns its path.
fs::path write_current(const fs::path& folder, const CurrentFile& f) {
  fs::create_directories(folder);
  constexpr int n = 5;
  std::ostringstream cdl;
  cdl.precision(17);
  cdl << "netcdf current {\ndimensions:\n  time = " << f.hours.size() << " ;\n  lat = " << n
      << " ;\n  lon = " << n << " ;\nvariables:\n"
      << "  double time(time) ;\n    time:standard_name = \"time\" ;\n"
      << "    time:units = \"hours since 2016-01-14 00:00:00\" ;\n"
      << "  double lat(lat) ;\n    lat:standard_name = \"latitude\" ;\n    lat:units = \"degrees_north\" ;\n"
      << "  double lon(lon) ;\n    lon:standard_name = \"longitude\" ;\n    lon:units = \"degrees_east\" ;\n"
      << "  float u(time, lat, lon) ;\n    u:standard_name = \"" << f.u_standard_name
      << "\" ;\n    u:units = \"" << f.units << "\" ;\n"
      << "  float v(time, lat, lon) ;\n    v:standard_name = \"" << f.v_standard_name
      << "\" ;\n    v:units = \"" << f.units << "\" ;\n"
      << "data:\n  time = ";
  for (std::size_t k = 0; k < f.hours.size(); ++k) cdl << (k ? ", " : "") << f.hours[k];
  cdl << " ;\n  lat = ";
  for (int k = 0; k < n; ++k) cdl << (k ? ", " : "") << f.south + (f.north - f.south) * k / (n - 1);
  cdl << " ;\n  lon = ";
  for (int k = 0; k < n; ++k) cdl << (k ? ", " : "") << f.west + (f.east - f.west) * k / (n - 1);
  for (const auto& [name, value] : {std::pair{"u", f.u}, std::pair{"v", f.v}}) {
    cdl << " ;\n  " << name << " = ";
    for (std::size_t k = 0; k < f.hours.size() * n * n; ++k) cdl << (k ? ", " : "") << value;
  }
  cdl << " ;\n}\n";
  const fs::path text = folder / (f.name + ".cdl");
  const fs::path out = folder / f.name;
  std::ofstream(text) << cdl.str();
  const std::string command =
      std::string(CASTAWAY_NCGEN) + " -o '" + out.string() + "' '" + text.string() + "'";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("ncgen failed: " + command);
  return out;
}

//! Writes `text` as `name` under `folder` and loads it.
Scenario load_in(const fs::path& folder, const std::string& name, const std::string& text) {
  fs::create_directories(folder);
  std::ofstream(folder / name) << text;
  return load_scenario_file((folder / name).string());
}

TEST(ScenarioLeeway, FilePathsAreRelativeToTheScenarioFile) {
  const fs::path folder = kDir / "relative" / "scenarios";
  write_current(folder / "data", CurrentFile{});
  const std::string arome = fs::relative(kArome, folder).string();
  const Scenario s = load_in(
      folder, "s.yaml",
      scenario_with_target("  wind:\n    file: " + arome + "\n  current:\n    file: data/current.nc\n"));
  const LeewaySpec& l = leeway_of(s);
  EXPECT_EQ(fs::weakly_canonical(l.wind.file), fs::weakly_canonical(kArome));
  EXPECT_EQ(l.current->file, (folder / "data" / "current.nc").lexically_normal().string());
  EXPECT_TRUE(contains(l.wind.summary, "file ")) << l.wind.summary;
  EXPECT_TRUE(contains(l.wind.summary, "arome-metcoop-20160114-subset.nc: x_wind_10m, y_wind_10m"))
      << l.wind.summary;
  // The same field as the geo layer reads, in the scenario's frame and on its clock.
  const auto direct = geo::read_netcdf_field(kArome, geo::FieldQuantity::wind, geo::LocalFrame({61.0, 4.0}),
                                             geo::parse_utc_time("2016-01-14T00:30:00Z"));
  for (const double t : {-1800.0, 0.0, 600.0})
    expect_near(l.wind.field->value(300, -200, t), direct->value(300, -200, t), 0.0);
  expect_near(l.current->field->value(0, 0, 0), {0.1, 0.2}, 1e-7);
  // It flies: the belief in three layers, the estimate counting them.
  const WorkEstimate e = estimate_work(s);
  EXPECT_EQ(e.bytes_per_cell, 8.0 * (1 + LeewayDrift::kLayers));
  EXPECT_GT(e.seconds, 0.0);
  const MissionResult r = run_scenario(s);
  ASSERT_EQ(r.steps.size(), 600u);
  EXPECT_GT(r.steps.back().cumulative_pod, 0.0);
  EXPECT_LE(r.steps.back().cumulative_pod, 1.0);
}

//! A bad field file: the key it is refused at and what the message must say.
struct BadFile {
  const char* name;
  CurrentFile file;
  const char* extra;  //!< more keys of target.current (indented four spaces), or ""
  const char* key;
  std::vector<std::string> says;
};

TEST(ScenarioLeeway, BadFieldFilesAreRefusedAtTheirKeyNamingFileAndVariable) {
  const auto with = [](auto change) {
    CurrentFile f;
    change(f);
    return f;
  };
  const std::vector<BadFile> cases{
      {"NoVariables",
       with([](CurrentFile& f) {
         f.name = "sst.nc";
         f.u_standard_name = "sea_surface_temperature";
         f.v_standard_name = "sea_surface_salinity";
       }),
       "",
       "target.current.file",
       {"sst.nc", "no current variables", "eastward_sea_water_velocity"}},
      {"UnitsNotMetresPerSecond",
       with([](CurrentFile& f) {
         f.name = "knots.nc";
         f.units = "knots";
       }),
       "",
       "target.current.file",
       {"knots.nc", "variable 'u'", "units 'knots' are not m/s"}},
      {"TimeAxisNotCoveringTheSearch",
       with([](CurrentFile& f) {
         f.name = "late.nc";
         f.hours = {0.25, 3.0};  // from 00:15, the prior's time 00:00
       }),
       "",
       "target.current.file",
       {"late.nc: u, v", "do not cover the search", "2016-01-14T00:15:00Z"}},
      {"TimeAxisEndingBeforeTheSearchEnds",
       with([](CurrentFile& f) {
         f.name = "early.nc";
         f.hours = {0.0, 0.5};  // to 00:30, the end 00:40
       }),
       "",
       "target.current.file",
       {"early.nc: u, v", "do not cover the search", "2016-01-14T00:40:00Z"}},
      {"DatumOutsideTheFile",
       with([](CurrentFile& f) {
         f.name = "south.nc";
         f.south = 50.0;
         f.north = 51.0;
       }),
       "",
       "target.current.file",
       {"south.nc: u, v", "the datum", "61.0000 N, 4.0000 E"}},
      {"GridReachingOutsideTheFile",
       with([](CurrentFile& f) {
         f.name = "edge.nc";
         f.south = 60.999;  // holds the datum, not the grid's southern 2 km
       }),
       "",
       "target.current.file",
       {"edge.nc: u, v", "the grid reaches", "use a smaller grid"}},
      {"NoSuchFile",
       with([](CurrentFile& f) { f.name = "present.nc"; }),
       "",
       "target.current.file",
       {"absent.nc", "no such file"}},
  };
  const fs::path folder = kDir / "bad";
  for (const BadFile& c : cases) {
    SCOPED_TRACE(c.name);
    write_current(folder, c.file);
    const std::string file = std::string(c.name) == "NoSuchFile" ? "absent.nc" : c.file.name;
    const std::string text = scenario_with_target(
        "  wind:\n    constant: {speed: 10, from_deg: 200}\n"
        "  current:\n    file: " +
        file + "\n" + c.extra);
    try {
      (void)load_in(folder, std::string(c.name) + ".yaml", text);
      ADD_FAILURE() << "not refused";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_EQ(e.line(), 18) << e.what();  // the file key's line
      EXPECT_EQ(e.file(), (folder / (std::string(c.name) + ".yaml")).string());
      for (const auto& part : c.says) EXPECT_TRUE(contains(e.what(), part)) << part << " in " << e.what();
    }
  }
  // The same files with a fallback: outside their coverage the fallback answers.
  for (const char* file : {"late.nc", "early.nc", "south.nc", "edge.nc"}) {
    SCOPED_TRACE(file);
    const Scenario s =
        load_in(folder, "fallback.yaml",
                scenario_with_target("  wind:\n    constant: {speed: 10, from_deg: 200}\n"
                                     "  current:\n    file: " +
                                     std::string(file) + "\n    fallback: {east: 0, north: 0.3}\n"));
    EXPECT_TRUE(contains(leeway_of(s).current->summary, ", fallback east 0, north 0.3 m/s"));
    expect_near(leeway_of(s).current->field->value(0, -1e5, 0), {0.0, 0.3});
  }
}

TEST(ScenarioLeeway, AWindFileIsNotACurrentFileNorTextANetcdfFile) {
  const fs::path folder = kDir / "kinds";
  fs::create_directories(folder);
  std::ofstream(folder / "notes.nc") << "not a NetCDF file\n";
  const std::string arome = fs::absolute(kArome).lexically_normal().string();
  for (const auto& [file, says] :
       {std::pair{arome, std::string("no current variables")},
        std::pair{std::string("notes.nc"), std::string("cannot be opened as NetCDF")}}) {
    SCOPED_TRACE(file);
    try {
      (void)load_in(
          folder, "s.yaml",
          scenario_with_target("  wind:\n    file: " + arome + "\n  current:\n    file: " + file + "\n"));
      ADD_FAILURE() << "not refused";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.key(), "target.current.file") << e.what();
      EXPECT_TRUE(contains(e.what(), says)) << e.what();
    }
  }
}

TEST(ScenarioLeeway, AnUnknownObjectClassNamesTheNearestClasses) {
  try {
    (void)parse_scenario(
        scenario_with_target("  wind:\n    constant: {east: 5, north: 0}\n", "LIFE-RAFT-DB11"),
        "leeway.yaml");
    FAIL() << "not refused";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "target.object_class");
    EXPECT_TRUE(contains(e.what(), "unknown object class 'LIFE-RAFT-DB11'; nearest: ")) << e.what();
    EXPECT_TRUE(contains(e.what(), "LIFE-RAFT-DB-11")) << e.what();
  }
}

}  // namespace
}  // namespace castaway
