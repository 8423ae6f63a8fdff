// The probability map as CF NetCDF: the snapshots of a real geographic mission (examples/
// raft-geo-point.yaml, shortened), with its grid following the drift and with a fixed grid, written
// in memory and read back by tests/check_netcdf_map.py with netCDF4, xarray, GDAL and ncdump
// against the values computed here.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "castaway/core/mission.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/utc_time.hpp"
#include "castaway/report/netcdf_map.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {
namespace {

namespace fs = std::filesystem;

//! raft-geo-point.yaml flown for 120 s with snapshots at 30, 60 and 120 s.
Scenario short_raft(bool follow_drift) {
  Scenario s = load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/raft-geo-point.yaml");
  s.duration = 120.0;
  s.report_times = {60.0, 120.0};
  s.snapshot_times = {30.0, 60.0, 120.0};
  s.motion.follow_drift = follow_drift;
  return s;
}

//! What the checker compares the file with: each frame's totals and a few cells' values and
//! positions, computed here through LocalFrame.
nlohmann::json expected_json(const Scenario& s, const MissionResult& r, const geo::LocalFrame& frame,
                             const std::optional<geo::UtcTime>& start_time) {
  nlohmann::json out;
  const Grid& g0 = r.snapshots.front().belief.grid();
  out["nx"] = g0.nx;
  out["ny"] = g0.ny;
  out["cell_size"] = g0.cell_size;
  out["origin"] = {frame.origin().latitude, frame.origin().longitude};
  out["scenario"] = s.name;
  out["start_time"] = start_time ? nlohmann::json(geo::format_utc_time(*start_time)) : nlohmann::json();
  bool moving = false;
  for (const BeliefSnapshot& snap : r.snapshots) {
    const Belief& b = snap.belief;
    const Grid& g = b.grid();
    moving = moving || g.x_min != g0.x_min || g.y_min != g0.y_min;
    nlohmann::json f;
    f["time"] = snap.time;
    f["step"] = snap.step;
    f["time_iso"] = start_time ? nlohmann::json(geo::format_utc_time({start_time->seconds + snap.time}))
                               : nlohmann::json();
    f["x_min"] = g.x_min;
    f["y_min"] = g.y_min;
    f["total"] = b.total_mass();
    f["outside"] = b.outside_mass();
    // The corners, an off-centre cell (a transposed or flipped array fails) and the most probable.
    std::vector<std::array<int, 2>> cells{
        {0, 0}, {g.nx - 1, 0}, {0, g.ny - 1}, {g.nx - 1, g.ny - 1}, {17, 93}};
    std::size_t peak = 0;
    for (std::size_t c = 0; c < b.cell_mass().size(); ++c) {
      if (b.cell_mass()[c] > b.cell_mass()[peak]) peak = c;
    }
    cells.push_back({static_cast<int>(peak % g.nx), static_cast<int>(peak / g.nx)});
    for (const auto& [i, j] : cells) {
      const geo::GeoPoint p = frame.to_geographic({g.center_x(i), g.center_y(j)});
      f["cells"].push_back({{"i", i},
                            {"j", j},
                            {"mass", b.mass(i, j)},
                            {"x", g.center_x(i)},
                            {"y", g.center_y(j)},
                            {"lat", p.latitude},
                            {"lon", p.longitude}});
    }
    out["frames"].push_back(f);
  }
  out["moving"] = moving;
  return out;
}

NetcdfMapInfo labels(const Scenario& s) {
  NetcdfMapInfo info;
  info.scenario = s.name;
  info.description = s.description;
  return info;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("castaway_netcdf_map_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

//! Writes the map and what it should hold, and runs the Python checker on them: its exit status.
int check_with_python(const std::string& name, const std::string& bytes, const nlohmann::json& expected) {
  const fs::path dir = fresh_dir(name);
  std::ofstream(dir / "map.nc", std::ios::binary) << bytes;
  std::ofstream(dir / "expected.json") << expected.dump(1);
  const std::string command = "/usr/bin/python3 " + std::string(CASTAWAY_SOURCE_DIR) +
                              "/tests/check_netcdf_map.py " + (dir / "map.nc").string() + " " +
                              (dir / "expected.json").string();
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool has_hdf5_signature(const std::string& bytes) { return bytes.rfind("\x89HDF\r\n\x1a\n", 0) == 0; }

TEST(ProbabilityMapNetcdf, GridFollowingTheDriftWithAStartTimeReadsBackInNetcdf4XarrayAndGdal) {
  const Scenario s = short_raft(true);
  ASSERT_TRUE(s.origin && s.start_time);
  const MissionResult r = run_scenario(s);
  ASSERT_EQ(r.snapshots.size(), 3u);
  ASSERT_TRUE(r.grid_moved());  // the moving layout is what this test is for
  ASSERT_NE(r.snapshots.front().belief.grid().x_min, r.snapshots.back().belief.grid().x_min);
  const geo::LocalFrame frame(*s.origin);
  const std::string bytes = probability_map_netcdf(r.snapshots, frame, s.start_time, labels(s));
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_TRUE(has_hdf5_signature(bytes));
  const nlohmann::json expected = expected_json(s, r, frame, s.start_time);
  ASSERT_TRUE(expected["moving"].get<bool>());
  EXPECT_EQ(check_with_python("moving", bytes, expected), 0);
}

TEST(ProbabilityMapNetcdf, FixedGridWithoutAStartTimeReadsBackWithProjectionCoordinates) {
  const Scenario s = short_raft(false);
  const MissionResult r = run_scenario(s);
  ASSERT_EQ(r.snapshots.size(), 3u);
  ASSERT_FALSE(r.grid_moved());
  const geo::LocalFrame frame(*s.origin);
  const std::string bytes = probability_map_netcdf(r.snapshots, frame, std::nullopt, labels(s));
  EXPECT_TRUE(has_hdf5_signature(bytes));
  const nlohmann::json expected = expected_json(s, r, frame, std::nullopt);
  ASSERT_FALSE(expected["moving"].get<bool>());
  EXPECT_EQ(check_with_python("fixed", bytes, expected), 0);
  // The same frames give the same bytes: the file holds no clock time of its own.
  EXPECT_EQ(probability_map_netcdf(r.snapshots, frame, std::nullopt, labels(s)), bytes);
}

TEST(ProbabilityMapNetcdf, RejectsNoFramesAndFramesOfAnotherShapeOrCellSize) {
  const geo::LocalFrame frame({61.0, 4.0});
  EXPECT_THROW((void)probability_map_netcdf({}, frame, std::nullopt), std::invalid_argument);
  const Grid g{.x_min = 0.0, .y_min = 0.0, .cell_size = 10.0, .nx = 4, .ny = 3};
  const BeliefSnapshot a{0.0, 0, Belief(g)};
  Grid wider = g;
  wider.nx = 5;
  Grid coarser = g;
  coarser.cell_size = 20.0;
  for (const Grid& other : {wider, coarser}) {
    const std::vector<BeliefSnapshot> frames{a, BeliefSnapshot{1.0, 1, Belief(other)}};
    EXPECT_THROW((void)probability_map_netcdf(frames, frame, std::nullopt), std::invalid_argument);
  }
  Belief short_of_masses(g);
  short_of_masses.cell_mass().resize(2);
  const std::vector<BeliefSnapshot> bad{BeliefSnapshot{0.0, 0, short_of_masses}};
  EXPECT_THROW((void)probability_map_netcdf(bad, frame, std::nullopt), std::invalid_argument);
  // One frame of a valid grid is a file.
  const std::vector<BeliefSnapshot> one{a};
  EXPECT_TRUE(has_hdf5_signature(probability_map_netcdf(one, frame, std::nullopt)));
}

TEST(ProbabilityMapNetcdf, WktNamesTheFramesOriginOnWgs84) {
  const std::string wkt = local_frame_wkt(geo::LocalFrame({60.97, -3.5}));
  EXPECT_NE(wkt.find("PROJECTION[\"Azimuthal_Equidistant\"]"), std::string::npos);
  EXPECT_NE(wkt.find("PARAMETER[\"latitude_of_center\",60.97]"), std::string::npos) << wkt;
  EXPECT_NE(wkt.find("PARAMETER[\"longitude_of_center\",-3.5]"), std::string::npos) << wkt;
  EXPECT_NE(wkt.find("SPHEROID[\"WGS 84\",6378137,298.257223563"), std::string::npos);
}

}  // namespace
}  // namespace castaway
