#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>

#include "castaway/report/geo_outputs.hpp"
#include "castaway/report/report.hpp"
#include "castaway/scenario/scenario_keys.hpp"

namespace castaway {
namespace {

Scenario raft(const std::string& extra = "") {
  std::ifstream in(std::string(CASTAWAY_SOURCE_DIR) + "/examples/raft-geo-point.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  // Five minutes of the search: a report at 150 s and at the end.
  yaml.replace(yaml.find("duration: 1800"), 14, "duration: 300");
  yaml.replace(yaml.find("report_times: [600, 1200, 1800]"), 31, "report_times: [150, 300]");
  yaml.replace(yaml.find("snapshot_times: [600, 1800]"), 27, "snapshot_times: [300]");
  return parse_scenario(yaml + extra, "raft.yaml");
}

double ring_area(const nlohmann::json& ring) {
  double twice = 0.0;
  for (std::size_t k = 0; k + 1 < ring.size(); ++k)
    twice += ring[k][0].get<double>() * ring[k + 1][1].get<double>() -
             ring[k + 1][0].get<double>() * ring[k][1].get<double>();
  return 0.5 * twice;
}

TEST(GeographicOutputs, OnByDefaultOnTheEarthOffWithoutAndTheirTimesAreKept) {
  const Scenario s = raft();
  EXPECT_TRUE(s.geographic());
  EXPECT_TRUE(s.outputs.geojson && s.outputs.kml && s.outputs.netcdf && s.outputs.routes);
  // The report and snapshot times; a map interval of 600 s puts no frame inside 300 s.
  EXPECT_EQ(output_times(s), (std::vector<double>{150, 300}));
  const Scenario every_minute = raft("outputs:\n  map_interval: 60\n");
  EXPECT_EQ(output_times(every_minute), (std::vector<double>{60, 120, 150, 180, 240, 300}));
  const Scenario paper = paper_scenario();
  EXPECT_FALSE(paper.geographic());
  EXPECT_FALSE(paper.outputs.any());
  EXPECT_TRUE(output_times(paper).empty());
  EXPECT_TRUE(geographic_output_files(paper).empty());
  const Scenario no_routes = raft("outputs:\n  routes: false\n  netcdf: false\n");
  EXPECT_EQ(geographic_output_files(no_routes),
            (std::vector<std::string>{"search.geojson", "search.kml", "overlay_t0150s.png", "overlay_t0300s.png"}));
  // Asked for without positions on the Earth: refused where it was asked.
  try {
    (void)parse_scenario("name: local\noutputs:\n  netcdf: true\n", "local.yaml");
    FAIL() << "a NetCDF map of a scenario without geography was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "outputs.netcdf");
  }
  // Code that asks anyway gets an error, never a file with made-up coordinates.
  const MissionResult r = run_scenario(paper);
  EXPECT_THROW((void)search_geojson(paper, r, {}), std::invalid_argument);
  EXPECT_THROW((void)search_kml(paper, r, {}, {}), std::invalid_argument);
}

TEST(GeographicOutputs, TheGeoJsonHoldsThePathsTheDatumAndTheRegionsOnTheEarth) {
  const Scenario s = raft();
  const MissionResult r = run_scenario(s);
  const nlohmann::json doc = nlohmann::json::parse(search_geojson(s, r, {}));
  ASSERT_EQ(doc["type"], "FeatureCollection");
  int regions = 0;
  for (const auto& f : doc["features"]) {
    const auto& kind = f["properties"]["kind"];
    if (kind == "datum") {
      // The datum at 61° N, 4° E: the frame's origin, back to 1e-7°.
      EXPECT_EQ(f["geometry"]["type"], "Point");
      EXPECT_NEAR(f["geometry"]["coordinates"][0].get<double>(), 4.0, 1e-7);
      EXPECT_NEAR(f["geometry"]["coordinates"][1].get<double>(), 61.0, 1e-7);
      EXPECT_EQ(f["properties"]["time"], "2016-01-14T00:00:00Z");
    } else if (kind == "flown_path") {
      const auto& line = f["geometry"]["coordinates"];
      ASSERT_EQ(line.size(), 301u);  // the start and one position a scan
      EXPECT_NEAR(line[0][0].get<double>(), 3.92, 1e-7);
      EXPECT_NEAR(line[0][1].get<double>(), 60.97, 1e-7);
      EXPECT_DOUBLE_EQ(line[0][2].get<double>(), 250.0);  // the radar's altitude
      EXPECT_EQ(f["properties"]["coordTimes"][0], "2016-01-14T00:30:00Z");
      EXPECT_EQ(f["properties"]["coordTimes"][300], "2016-01-14T00:35:00Z");
      EXPECT_NEAR(f["properties"]["probability_of_detection"].get<double>(), r.steps.back().cumulative_pod, 1e-15);
    } else if (kind == "probability_region") {
      ++regions;
      const double level = f["properties"]["level"].get<double>();
      const double mass = f["properties"]["mass"].get<double>();
      EXPECT_GE(mass, level);
      EXPECT_LT(mass, level * 1.005);
      for (const auto& polygon : f["geometry"]["coordinates"]) {
        for (std::size_t k = 0; k < polygon.size(); ++k) {
          EXPECT_EQ(polygon[k].front(), polygon[k].back()) << "a ring closes";
          EXPECT_EQ(ring_area(polygon[k]) > 0.0, k == 0) << "outer counter-clockwise, holes clockwise";
        }
      }
    }
  }
  EXPECT_EQ(regions, 6);  // 50, 90 and 95 % at 150 s and 300 s
}

TEST(GeographicOutputs, KmlEscapesLabelsAndPlacesEachOverlay) {
  Scenario s = raft();
  s.name = "raft <7> & \"crew\"\x01";
  const MissionResult r = run_scenario(s);
  MapOverlay overlay;
  overlay.time = 150.0;
  overlay.file = "overlay_t0150s.png";
  overlay.corners = {geo::GeoPoint{60.9, 3.9}, geo::GeoPoint{60.9, 4.1}, geo::GeoPoint{61.1, 4.1},
                     geo::GeoPoint{61.1, 3.9}};
  const std::string kml = search_kml(s, r, {}, std::span(&overlay, 1));
  EXPECT_NE(kml.find("<name>raft &lt;7&gt; &amp; &quot;crew&quot;\\x01</name>"), std::string::npos);
  EXPECT_EQ(kml.find('\x01'), std::string::npos);
  EXPECT_NE(kml.find("<href>overlay_t0150s.png</href>"), std::string::npos);
  EXPECT_NE(kml.find("<gx:LatLonQuad><coordinates>3.9000000,60.9000000 4.1000000,60.9000000 4.1000000,61.1000000 "
                     "3.9000000,61.1000000</coordinates></gx:LatLonQuad>"),
            std::string::npos);
  EXPECT_NE(kml.find("<TimeSpan><begin>2016-01-14T00:32:30Z</begin></TimeSpan>"), std::string::npos);
  EXPECT_EQ(std::count(kml.begin(), kml.end(), '<') , std::count(kml.begin(), kml.end(), '>'));
}

TEST(GeographicOutputs, RunWritesEveryFileItListsAndTheSummarySaysWhatTheRoutesCost) {
  const Scenario s = raft();
  const MissionResult r = run_scenario(s);
  const auto dir = std::filesystem::temp_directory_path() / "castaway_test_geo_outputs";
  std::filesystem::remove_all(dir);
  std::string report;
  {
    OutputFolder folder(dir, mission_output_files(s), false);
    report = write_mission_outputs(folder, "", s, r);
    folder.commit();
  }
  for (const auto& f : mission_output_files(s)) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  EXPECT_TRUE(std::filesystem::exists(dir / "route_vehicle.plan"));
  EXPECT_NE(report.find("routes     vehicle "), std::string::npos) << report;
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  const auto& geo = summary["geographic_outputs"];
  ASSERT_EQ(geo["routes"].size(), 1u);
  EXPECT_LE(geo["routes"][0]["timed_deviation_m"].get<double>(), 25.0);
  EXPECT_GE(geo["routes"][0]["waypoints"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(geo["route_check"]["planned_pod"].get<double>(), r.steps.back().cumulative_pod);
  EXPECT_LE(geo["route_check"]["loss"].get<double>(), 0.005);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace castaway
