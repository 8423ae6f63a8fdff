// Example 05: a search on the Earth that writes the files the team loads.
//
// examples/raft-geo-point.yaml: a life raft last seen at 61.00 N, 4.00 E at 00:00 UTC on 14 January
// 2016, with a probable position error of 1 nautical mile (a Gaussian prior of σ = 1573 m), drifting
// east at 3.7 % of a 15 m/s westerly wind (0.55 m/s, about 1 km before the search starts at 00:30
// UTC); the paper's aircraft and radar search for it greedily for 30 min from 5.5 km south-west of the
// datum. Positions on the Earth are converted into a local metric frame about the origin (x east, y
// north [m]) when the scenario is read, and back when the outputs are written.
//
// The example does what `castaway run examples/raft-geo-point.yaml --out FOLDER --force` does: loads
// and checks the scenario, opens the output folder, flies the search, writes the mission's outputs and
// the geographic ones (the map layers in GeoJSON and KML, the probability map over time in NetCDF,
// each aircraft's route for QGroundControl (.plan) and for MAVLink autopilots (.waypoints)), commits
// the folder, and then reads the files back to check them. The files are the CLI's to the byte
// (summary.json apart, which names the scenario file as given).
//
//   05_geographic_search [OUTPUT_FOLDER [SCENARIO.yaml]]
//
// OUTPUT_FOLDER defaults to out/05_geographic_search in the build tree, SCENARIO.yaml to the
// repository's examples/raft-geo-point.yaml. Earlier results of this example there are replaced.
//
// Output: `name = value` lines (17 significant digits) for the Python twin, the brief report and the
// list of files written; exit status 0 when every check holds, 1 otherwise.

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "castaway/core/mission.hpp"
#include "castaway/report/geo_outputs.hpp"
#include "castaway/report/output.hpp"
#include "castaway/report/report.hpp"
#include "castaway/scenario/scenario.hpp"
#include "example_checks.hpp"

#ifndef CASTAWAY_EXAMPLES_DIR
#define CASTAWAY_EXAMPLES_DIR "../../examples"
#endif
#ifndef CASTAWAY_EXAMPLE_OUT
#define CASTAWAY_EXAMPLE_OUT "out/05_geographic_search"
#endif

namespace {

using example::check;
using example::print_value;

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool starts_with(const std::string& text, std::string_view prefix) { return text.starts_with(prefix); }

}  // namespace

int main(int argc, char** argv) {
  using namespace castaway;
  namespace fs = std::filesystem;
  try {
    const fs::path out = argc > 1 ? fs::path(argv[1]) : fs::path(CASTAWAY_EXAMPLE_OUT);
    const fs::path scenario_file =
        argc > 2 ? fs::path(argv[2]) : fs::path(CASTAWAY_EXAMPLES_DIR) / "raft-geo-point.yaml";

    // --- Read the scenario (validated: a ScenarioError names the file, line and key of a bad value),
    // then prepare it once and throw it away: the checks that need the models built (a start outside
    // the grid, a prior on land, ...) fail here, before anything is written.
    const Scenario scenario = load_scenario_file(scenario_file.string());
    if (!scenario.geographic())
      throw std::runtime_error(scenario_file.string() + " has no positions on the Earth");
    (void)prepare(scenario);

    // --- The output folder, opened for exactly the files this scenario writes (mission_output_files:
    // summary.json, trajectory.csv, detection.png, a belief map per snapshot time, and the geographic
    // files its `outputs:` ask for). It is locked until committed; replace = true replaces the results
    // castaway wrote there before (the CLI's --force) and refuses a folder holding anything else.
    const std::vector<std::string> files = mission_output_files(scenario);
    OutputFolder folder(out, files, /*replace=*/true);

    // --- Fly it. run_scenario keeps the beliefs the geographic outputs need (output_times: the report
    // and snapshot times, and the NetCDF map's frames every 10 min).
    const MissionResult result = run_scenario(scenario);
    for (double t : scenario.report_times) print_value("P_" + time_label(t), result.cumulative_pod_at(t));
    print_value("MTTD_lower_bound_s", result.mttd.lower_bound);

    // --- Write: write_mission_outputs stages summary.json, trajectory.csv and the figures, and calls
    // write_geographic_outputs for the map and route files (the routes thinned to 25 m and flown
    // through the filter, the route check, in summary.json). commit() moves them all into place at
    // once: a failure before it leaves the folder's earlier results as they were.
    const std::string route_report = write_mission_outputs(folder, "", scenario, result);
    folder.commit();
    std::cout << brief_report(scenario, result) << route_report;

    // --- Read the files back, as the team's tools would.
    std::cout << "files in " << folder.path().string() << ":\n";
    bool all_there = true;
    for (const auto& name : files) {
      const fs::path path = folder.path() / name;
      const bool there = fs::is_regular_file(path) && fs::file_size(path) > 0;
      all_there = all_there && there;
      std::cout << "  " << name << " ("
                << (there ? std::to_string(fs::file_size(path)) + " bytes" : "MISSING") << ")\n";
    }
    // (1) Every file the scenario asks for is there and not empty.
    check(all_there, "every file of mission_output_files() written, none empty");

    // (2) search.geojson parses as a GeoJSON FeatureCollection holding a flown path for each aircraft,
    //     and the smallest regions holding 50, 90 and 95 % of the probability.
    const auto geojson = nlohmann::json::parse(read_file(folder.path() / "search.geojson"));
    const std::vector<VehicleSpec> team = team_of(scenario);
    bool every_path = geojson.at("type") == "FeatureCollection";
    std::vector<double> levels;
    for (const VehicleSpec& vehicle : team) {
      const auto paths = std::count_if(geojson.at("features").begin(), geojson.at("features").end(),
                                       [&](const nlohmann::json& f) {
                                         return f.at("properties").value("kind", "") == "flown_path" &&
                                                f.at("properties").value("vehicle", "") == vehicle.name &&
                                                f.at("geometry").at("type") == "LineString";
                                       });
      every_path = every_path && paths == 1;
    }
    for (const auto& f : geojson.at("features"))
      if (f.at("properties").value("kind", "") == "probability_region")
        levels.push_back(f.at("properties").at("level").get<double>());
    check(every_path, "search.geojson: one flown_path LineString per aircraft");
    check(std::find(levels.begin(), levels.end(), 0.5) != levels.end() &&
              std::find(levels.begin(), levels.end(), 0.95) != levels.end(),
          "search.geojson: probability regions of 50 % and 95 %");

    // (3) Each aircraft's route: the .plan parses as a QGroundControl plan with one mission item per
    //     waypoint of the route (summary.json's count), and the .waypoints list is QGC WPL 110 with a
    //     header line, a home item and the same waypoints.
    const auto summary = nlohmann::json::parse(read_file(folder.path() / "summary.json"));
    const auto& routes = summary.at("geographic_outputs").at("routes");
    for (const VehicleSpec& vehicle : team) {
      const std::string stem = "route_" + output_name(vehicle.name);
      const auto plan = nlohmann::json::parse(read_file(folder.path() / (stem + ".plan")));
      const std::size_t items = plan.at("mission").at("items").size();
      std::size_t waypoints = 0;
      for (const auto& route : routes)
        if (route.at("vehicle") == vehicle.name) waypoints = route.at("waypoints").get<std::size_t>();
      print_value("route_waypoints_" + vehicle.name, static_cast<double>(waypoints));
      check(plan.at("fileType") == "Plan" && items > 0 && items == waypoints,
            stem + ".plan: a QGroundControl plan with one mission item per route waypoint");
      std::istringstream list(read_file(folder.path() / (stem + ".waypoints")));
      std::string line;
      std::getline(list, line);
      const bool header = line == "QGC WPL 110";
      std::size_t lines = 0;
      while (std::getline(list, line)) ++lines;
      check(header && lines == waypoints + 1,
            stem + ".waypoints: QGC WPL 110, home and one item per waypoint");
    }

    // (4) Flying the thinned routes instead of the planned paths costs little: summary.json's route
    //     check, P at the end planned against P on the routes (both through the filter). docs/results.md
    //     ("The files the team and the autopilots load") allows a loss of 0.005.
    const auto& route_check = summary.at("geographic_outputs").at("route_check");
    print_value("route_check_planned_pod", route_check.at("planned_pod").get<double>());
    print_value("route_check_route_pod", route_check.at("route_pod").get<double>());
    print_value("route_check_loss", route_check.at("loss").get<double>());
    check(std::abs(route_check.at("loss").get<double>()) <= 0.005, "the routes lose at most 0.005 of P");
    check(route_check.at("planned_pod").get<double>() == result.steps.back().cumulative_pod,
          "summary.json's planned P at the end is the mission's");

    // (5) The other files are what they say: KML (XML), NetCDF-4 (an HDF5 file), PNG images.
    check(starts_with(read_file(folder.path() / "search.kml"), "<?xml"), "search.kml is XML");
    check(starts_with(read_file(folder.path() / "probability.nc"), "\x89HDF\r\n\x1a\n"),
          "probability.nc is a NetCDF-4 (HDF5) file");
    bool images = true;
    for (const auto& name : files)
      if (name.ends_with(".png")) images = images && starts_with(read_file(folder.path() / name), "\x89PNG");
    check(images, "every .png is a PNG image");
  } catch (const std::exception& e) {
    std::cerr << "05_geographic_search: " << e.what() << "\n";
    return 1;
  }
  return example::exit_status();
}
