//! The probability map over time written as CF NetCDF with the netCDF C library, in memory
//! (nc_create_mem, nc_close_memio): the caller stages the bytes like every other output.

#include "castaway/report/netcdf_map.hpp"

#include <netcdf.h>
#include <netcdf_mem.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "../core/checks.hpp"
#include "castaway/report/report.hpp"

namespace castaway {
namespace {

using detail::format_value;

//! The Bourgault, Furukawa and Durrant-Whyte paper castaway starts from.
constexpr const char* kReferences =
    "F. Bourgault, T. Furukawa, H. F. Durrant-Whyte, \"Optimal Search for a Lost Target in a Bayesian "
    "World\", Field and Service Robotics (FSR 2003)";

void check(int status, const std::string& doing) {
  if (status != NC_NOERR) {
    throw std::runtime_error("probability map NetCDF: cannot " + doing + ": " + nc_strerror(status));
  }
}

//! The end of the HDF5 file at the start of `image` (the superblock's end-of-file address), or the
//! image's size when it cannot tell. The library hands the image back in blocks of 64 KiB, the rest
//! zeros: a file on disk ends at this address.
std::size_t hdf5_end_of_file(const std::string& image) {
  if (image.size() < 48 || image.compare(0, 8, "\x89HDF\r\n\x1a\n") != 0) return image.size();
  const auto version = static_cast<unsigned char>(image[8]);
  const std::size_t offset_size = static_cast<unsigned char>(image[version <= 1 ? 13 : 9]);
  const std::size_t at = version == 0 ? 40 : version == 1 ? 44 : version <= 3 ? 28 : 0;
  if (at == 0 || offset_size != 8) return image.size();
  std::uint64_t end = 0;
  for (std::size_t k = 0; k < 8; ++k)
    end |= std::uint64_t{static_cast<unsigned char>(image[at + k])} << (8 * k);
  if (end > image.size() || image.find_first_not_of('\0', end) != std::string::npos) return image.size();
  return static_cast<std::size_t>(end);
}

//! A NetCDF dataset being written in memory: closed into bytes by bytes(), aborted if left early.
class MemoryFile {
 public:
  MemoryFile() {
    check(nc_create_mem("castaway-probability-map.nc", NC_NETCDF4 | NC_CLOBBER, 1 << 16, &id_),
          "create a netCDF-4 file in memory");
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  ~MemoryFile() {
    if (id_ >= 0) nc_abort(id_);
  }
  [[nodiscard]] int id() const { return id_; }

  [[nodiscard]] std::string bytes() {
    NC_memio memio{};
    const int status = nc_close_memio(id_, &memio);
    id_ = -1;
    check(status, "close the file in memory");
    std::string out(static_cast<const char*>(memio.memory), memio.size);
    std::free(memio.memory);
    out.resize(hdf5_end_of_file(out));
    return out;
  }

  void text(int var, const char* name, const std::string& value) const {
    check(nc_put_att_text(id_, var, name, value.size(), value.c_str()),
          std::string("write attribute ") + name);
  }
  void number(int var, const char* name, double value) const {
    check(nc_put_att_double(id_, var, name, NC_DOUBLE, 1, &value), std::string("write attribute ") + name);
  }
  [[nodiscard]] int dimension(const char* name, std::size_t length) const {
    int dim = -1;
    check(nc_def_dim(id_, name, length, &dim), std::string("define dimension ") + name);
    return dim;
  }
  [[nodiscard]] int variable(const char* name, nc_type type, std::vector<int> dims) const {
    int var = -1;
    check(nc_def_var(id_, name, type, static_cast<int>(dims.size()), dims.data(), &var),
          std::string("define variable ") + name);
    return var;
  }
  //! Deflate (level 4) with shuffle, in chunks of `chunk`.
  void compress(int var, std::vector<std::size_t> chunk) const {
    check(nc_def_var_chunking(id_, var, NC_CHUNKED, chunk.data()), "chunk a variable");
    check(nc_def_var_deflate(id_, var, 1, 1, 4), "compress a variable");
  }
  void put(int var, const std::vector<double>& values) const {
    check(nc_put_var_double(id_, var, values.data()), "write a variable");
  }
  void put(int var, const std::vector<int>& values) const {
    check(nc_put_var_int(id_, var, values.data()), "write a variable");
  }
  //! Writes `values` at [start, start + count) of `var`.
  void put(int var, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
           const double* values) const {
    check(nc_put_vara_double(id_, var, start.data(), count.data(), values), "write a frame");
  }

 private:
  int id_ = -1;
};

void check_frames(std::span<const BeliefSnapshot> frames) {
  if (frames.empty()) throw std::invalid_argument("probability map NetCDF: no frames");
  const Grid& first = frames.front().belief.grid();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Belief& b = frames[k].belief;
    const Grid& g = b.grid();
    if (g.nx <= 0 || g.ny <= 0 || !(g.cell_size > 0.0) || b.cell_mass().size() != g.cell_count()) {
      throw std::invalid_argument("probability map NetCDF: frame " + std::to_string(k) +
                                  " has no valid grid (" + std::to_string(b.cell_mass().size()) +
                                  " masses for " + std::to_string(g.nx) + " × " + std::to_string(g.ny) +
                                  " cells)");
    }
    if (g.nx != first.nx || g.ny != first.ny || g.cell_size != first.cell_size) {
      throw std::invalid_argument("probability map NetCDF: frame " + std::to_string(k) + "'s grid (" +
                                  std::to_string(g.nx) + " × " + std::to_string(g.ny) + " cells of " +
                                  format_value(g.cell_size) + " m) differs from frame 0's (" +
                                  std::to_string(first.nx) + " × " + std::to_string(first.ny) + " cells of " +
                                  format_value(first.cell_size) + " m)");
    }
  }
}

//! The latitudes and longitudes [deg] of `g`'s cell centres, row-major (rows of constant y).
void cell_centres_geographic(const Grid& g, const geo::LocalFrame& frame, std::vector<double>& lat,
                             std::vector<double>& lon) {
  lat.resize(g.cell_count());
  lon.resize(g.cell_count());
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const geo::GeoPoint p = frame.to_geographic({g.center_x(i), g.center_y(j)});
      lat[g.index(i, j)] = p.latitude;
      lon[g.index(i, j)] = p.longitude;
    }
  }
}

}  // namespace

std::string local_frame_wkt(const geo::LocalFrame& frame) {
  const geo::GeoPoint& o = frame.origin();
  return "PROJCS[\"castaway local frame: azimuthal equidistant about " + format_value(o.latitude) + ", " +
         format_value(o.longitude) +
         "\",GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563,"
         "AUTHORITY[\"EPSG\",\"7030\"]],AUTHORITY[\"EPSG\",\"6326\"]],PRIMEM[\"Greenwich\",0,"
         "AUTHORITY[\"EPSG\",\"8901\"]],UNIT[\"degree\",0.0174532925199433,AUTHORITY[\"EPSG\",\"9122\"]],"
         "AUTHORITY[\"EPSG\",\"4326\"]],PROJECTION[\"Azimuthal_Equidistant\"],PARAMETER[\"latitude_of_"
         "center\"," +
         format_value(o.latitude) + "],PARAMETER[\"longitude_of_center\"," + format_value(o.longitude) +
         "],PARAMETER[\"false_easting\",0],PARAMETER[\"false_northing\",0],UNIT[\"metre\",1,"
         "AUTHORITY[\"EPSG\",\"9001\"]],AXIS[\"Easting\",EAST],AXIS[\"Northing\",NORTH]]";
}

std::string probability_map_netcdf(std::span<const BeliefSnapshot> frames, const geo::LocalFrame& frame,
                                   const std::optional<geo::UtcTime>& start_time, const NetcdfMapInfo& info) {
  check_frames(frames);
  const Grid& first = frames.front().belief.grid();
  bool moving = false;
  for (const BeliefSnapshot& s : frames) {
    moving = moving || s.belief.grid().x_min != first.x_min || s.belief.grid().y_min != first.y_min;
  }
  const auto nt = frames.size();
  const auto ny = static_cast<std::size_t>(first.ny), nx = static_cast<std::size_t>(first.nx);

  MemoryFile f;
  const int id = f.id();
  int old_fill = 0;
  check(nc_set_fill(id, NC_NOFILL, &old_fill), "turn off fill values");  // every value is written

  const std::string castaway = "castaway " + std::string(version());
  f.text(NC_GLOBAL, "Conventions", "CF-1.8");
  f.text(NC_GLOBAL, "title", info.title);
  f.text(NC_GLOBAL, "institution", castaway);
  f.text(NC_GLOBAL, "source", castaway + ": Bayesian search planning on a grid (grid filter, Eq. (1)-(4))");
  f.text(NC_GLOBAL, "history", info.history.empty() ? castaway : info.history);
  f.text(NC_GLOBAL, "references", kReferences);
  f.text(NC_GLOBAL, "scenario", info.scenario);
  if (!info.description.empty()) f.text(NC_GLOBAL, "comment", info.description);
  f.text(NC_GLOBAL, "grid_follows_drift", moving ? "true" : "false");

  const int time_dim = f.dimension("time", nt);
  const int y_dim = f.dimension("y", ny);
  const int x_dim = f.dimension("x", nx);

  const int time_var = f.variable("time", NC_DOUBLE, {time_dim});
  f.text(time_var, "axis", "T");
  if (start_time) {
    f.text(time_var, "standard_name", "time");
    f.text(time_var, "long_name", "time of the scan the map follows");
    f.text(time_var, "units", "seconds since " + geo::format_utc_time(*start_time));
    f.text(time_var, "calendar", "standard");
  } else {
    f.text(time_var, "long_name", "time of the scan the map follows, since the start of the mission");
    f.text(time_var, "units", "s");
    f.text(time_var, "comment",
           "the scenario gives no start time (mission.start_time): the time counts "
           "from the mission's start, not from a date");
  }
  const int step_var = f.variable("step", NC_INT, {time_dim});
  f.text(step_var, "long_name", "number of the scan the map follows (0: before the first)");
  f.text(step_var, "units", "1");

  const int crs_var = f.variable("crs", NC_INT, {});
  f.text(crs_var, "grid_mapping_name", "azimuthal_equidistant");
  f.number(crs_var, "latitude_of_projection_origin", frame.origin().latitude);
  f.number(crs_var, "longitude_of_projection_origin", frame.origin().longitude);
  f.number(crs_var, "false_easting", 0.0);
  f.number(crs_var, "false_northing", 0.0);
  f.number(crs_var, "semi_major_axis", 6378137.0);
  f.number(crs_var, "inverse_flattening", 298.257223563);
  f.text(crs_var, "crs_wkt", local_frame_wkt(frame));
  f.text(crs_var, "long_name",
         "castaway's local frame: x east, y north of the origin [m] (GeographicLib's "
         "ellipsoidal azimuthal equidistant projection on WGS84)");

  // A moving grid has no coordinate variables x(x), y(y): they cannot change with time, and GDAL
  // would place every frame at the grid-relative positions they would hold.
  int x_var = -1, y_var = -1;
  std::vector<int> geo_dims{y_dim, x_dim};
  std::vector<std::size_t> geo_chunk{ny, nx};
  if (moving) {
    x_var = f.variable("x_projection", NC_DOUBLE, {time_dim, x_dim});
    y_var = f.variable("y_projection", NC_DOUBLE, {time_dim, y_dim});
    f.text(x_var, "long_name",
           "cell centre east of the frame's origin at each time (the grid follows the drift)");
    f.text(y_var, "long_name",
           "cell centre north of the frame's origin at each time (the grid follows the drift)");
    geo_dims.insert(geo_dims.begin(), time_dim);
    geo_chunk.insert(geo_chunk.begin(), 1);
  } else {
    x_var = f.variable("x", NC_DOUBLE, {x_dim});
    y_var = f.variable("y", NC_DOUBLE, {y_dim});
    f.text(x_var, "axis", "X");
    f.text(y_var, "axis", "Y");
    f.text(x_var, "long_name", "cell centre east of the frame's origin");
    f.text(y_var, "long_name", "cell centre north of the frame's origin");
  }
  f.text(x_var, "standard_name", "projection_x_coordinate");
  f.text(y_var, "standard_name", "projection_y_coordinate");
  f.text(x_var, "units", "m");
  f.text(y_var, "units", "m");
  const int lat_var = f.variable("lat", NC_DOUBLE, geo_dims);
  const int lon_var = f.variable("lon", NC_DOUBLE, geo_dims);
  f.text(lat_var, "standard_name", "latitude");
  f.text(lon_var, "standard_name", "longitude");
  f.text(lat_var, "long_name", "latitude of the cell centre (WGS84)");
  f.text(lon_var, "long_name", "longitude of the cell centre (WGS84)");
  f.text(lat_var, "units", "degrees_north");
  f.text(lon_var, "units", "degrees_east");
  f.compress(lat_var, geo_chunk);
  f.compress(lon_var, geo_chunk);

  const int p_var = f.variable("probability", NC_DOUBLE, {time_dim, y_dim, x_dim});
  f.text(p_var, "long_name", "probability that the target is in the cell, given no detection so far");
  f.text(p_var, "units", "1");
  f.text(p_var, "grid_mapping", "crs");
  f.text(p_var, "coordinates", moving ? "lat lon x_projection y_projection" : "lat lon");
  f.text(p_var, "cell_methods", "area: sum");
  f.number(p_var, "cell_size", first.cell_size);
  f.compress(p_var, {1, ny, nx});
  const int outside_var = f.variable("probability_outside", NC_DOUBLE, {time_dim});
  f.text(outside_var, "long_name",
         "probability that the target is outside the grid, given no detection so far (it cannot be "
         "detected there)");
  f.text(outside_var, "units", "1");
  check(nc_enddef(id), "end the definitions");

  std::vector<double> times, outside;
  std::vector<int> steps;
  for (const BeliefSnapshot& s : frames) {
    times.push_back(s.time);
    steps.push_back(s.step);
    outside.push_back(s.belief.outside_mass());
  }
  f.put(time_var, times);
  f.put(step_var, steps);
  f.put(outside_var, outside);

  if (!moving) {
    std::vector<double> xs(nx), ys(ny);
    for (std::size_t i = 0; i < nx; ++i) xs[i] = first.center_x(static_cast<int>(i));
    for (std::size_t j = 0; j < ny; ++j) ys[j] = first.center_y(static_cast<int>(j));
    f.put(x_var, xs);
    f.put(y_var, ys);
  }

  std::vector<double> lat, lon;
  for (std::size_t k = 0; k < nt; ++k) {
    const Grid& g = frames[k].belief.grid();
    f.put(p_var, {k, 0, 0}, {1, ny, nx}, frames[k].belief.cell_mass().data());
    if (!moving) continue;
    std::vector<double> px(nx), py(ny);
    for (std::size_t i = 0; i < nx; ++i) px[i] = g.center_x(static_cast<int>(i));
    for (std::size_t j = 0; j < ny; ++j) py[j] = g.center_y(static_cast<int>(j));
    f.put(x_var, {k, 0}, {1, nx}, px.data());
    f.put(y_var, {k, 0}, {1, ny}, py.data());
    cell_centres_geographic(g, frame, lat, lon);
    f.put(lat_var, {k, 0, 0}, {1, ny, nx}, lat.data());
    f.put(lon_var, {k, 0, 0}, {1, ny, nx}, lon.data());
  }
  if (!moving) {
    cell_centres_geographic(first, frame, lat, lon);
    f.put(lat_var, lat);
    f.put(lon_var, lon);
  }
  return f.bytes();
}

}  // namespace castaway
