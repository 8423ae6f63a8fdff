#include "castaway/geo/netcdf_field.hpp"

#include <netcdf.h>

#include <GeographicLib/LambertConformalConic.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <shared_mutex>
#include <vector>

#include "../core/checks.hpp"

namespace castaway::geo {

FieldFileError::FieldFileError(std::string path, std::string variable, const std::string& problem)
    : std::runtime_error(path + (variable.empty() ? std::string() : ": variable '" + variable + "'") + ": " +
                         problem),
      path_(std::move(path)),
      variable_(std::move(variable)) {}

namespace netcdf_detail {

constexpr double kDegree = std::numbers::pi / 180.0;

std::string lowercase(std::string_view text) {
  std::string out(text);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(first, last - first + 1));
}

//! An open NetCDF file, closed on scope exit; every failure names the file.
class File {
 public:
  explicit File(std::string path) : path_(std::move(path)) {
    const int status = nc_open(path_.c_str(), NC_NOWRITE, &id_);
    if (status != NC_NOERR) {
      id_ = -1;
      throw FieldFileError(path_, "", std::string("cannot be opened as NetCDF: ") + nc_strerror(status));
    }
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() {
    if (id_ >= 0) nc_close(id_);
  }
  [[nodiscard]] int id() const { return id_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  void check(int status, const std::string& variable, const std::string& doing) const {
    if (status != NC_NOERR) throw FieldFileError(path_, variable, doing + ": " + nc_strerror(status));
  }

 private:
  std::string path_;
  int id_ = -1;
};

struct Variable {
  int id = -1;
  std::string name;
  nc_type type = NC_NAT;
  std::vector<int> dims;
};

std::optional<std::string> text_attribute(const File& file, int var, const char* name) {
  nc_type type = NC_NAT;
  std::size_t length = 0;
  if (nc_inq_att(file.id(), var, name, &type, &length) != NC_NOERR || type != NC_CHAR) return std::nullopt;
  std::string value(length, '\0');
  if (length > 0) file.check(nc_get_att_text(file.id(), var, name, value.data()), "", "reading attribute");
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

std::optional<std::vector<double>> number_attribute(const File& file, int var, const char* name) {
  nc_type type = NC_NAT;
  std::size_t length = 0;
  if (nc_inq_att(file.id(), var, name, &type, &length) != NC_NOERR || type == NC_CHAR || type == NC_STRING ||
      length == 0) {
    return std::nullopt;
  }
  std::vector<double> values(length);
  file.check(nc_get_att_double(file.id(), var, name, values.data()), "",
             std::string("reading attribute ") + name);
  return values;
}

std::vector<Variable> variables_of(const File& file) {
  int count = 0;
  file.check(nc_inq_nvars(file.id(), &count), "", "listing variables");
  std::vector<Variable> out;
  for (int id = 0; id < count; ++id) {
    Variable v;
    v.id = id;
    char name[NC_MAX_NAME + 1] = {};
    int ndims = 0;
    file.check(nc_inq_var(file.id(), id, name, &v.type, &ndims, nullptr, nullptr), "", "reading a variable");
    v.name = name;
    v.dims.resize(static_cast<std::size_t>(ndims));
    if (ndims > 0)
      file.check(nc_inq_vardimid(file.id(), id, v.dims.data()), v.name, "reading its dimensions");
    out.push_back(std::move(v));
  }
  return out;
}

std::string dimension_name(const File& file, int dim) {
  char name[NC_MAX_NAME + 1] = {};
  file.check(nc_inq_dimname(file.id(), dim, name), "", "reading a dimension");
  return name;
}

std::size_t dimension_length(const File& file, int dim) {
  std::size_t length = 0;
  file.check(nc_inq_dimlen(file.id(), dim, &length), "", "reading a dimension");
  return length;
}

std::vector<double> read_all(const File& file, const Variable& v) {
  std::size_t size = 1;
  for (int d : v.dims) size *= dimension_length(file, d);
  std::vector<double> values(size);
  if (size > 0) file.check(nc_get_var_double(file.id(), v.id, values.data()), v.name, "reading its values");
  return values;
}

//! Missing values of a variable, in its stored units (before scale_factor/add_offset).
std::vector<double> missing_values(const File& file, const Variable& v) {
  std::vector<double> out;
  if (auto fill = number_attribute(file, v.id, "_FillValue")) {
    out.insert(out.end(), fill->begin(), fill->end());
  } else {
    switch (v.type) {
      case NC_FLOAT:
        out.push_back(static_cast<double>(NC_FILL_FLOAT));
        break;
      case NC_DOUBLE:
        out.push_back(NC_FILL_DOUBLE);
        break;
      case NC_SHORT:
        out.push_back(NC_FILL_SHORT);
        break;
      case NC_INT:
        out.push_back(NC_FILL_INT);
        break;
      default:
        break;
    }
  }
  if (auto missing = number_attribute(file, v.id, "missing_value")) {
    out.insert(out.end(), missing->begin(), missing->end());
  }
  return out;
}

bool is_degrees(const std::string& units, char direction) {
  const std::string u = lowercase(units);
  const std::string d(1, direction);
  for (const char* stem : {"degrees_", "degree_", "degrees", "degree", "deg"}) {
    if (u == std::string(stem) + (direction == 'n' ? "north" : "east")) return true;
    if (u == std::string(stem) + d) return true;
  }
  return false;
}

//! A 1-D coordinate axis, stored increasing (a decreasing one negated).
struct Axis {
  std::vector<double> values;
  bool negated = false;
  std::string name;

  //! The cell (i, i + 1) holding c and the fraction of it (bracket_time's search, on this axis);
  //! nullopt outside.
  [[nodiscard]] std::optional<std::pair<std::size_t, double>> locate(double c) const {
    const auto cell = bracket_time(values, negated ? -c : c);
    if (!cell) return std::nullopt;
    return std::pair{cell->index, cell->fraction};
  }
};

Axis make_axis(const File& file, std::string name, std::vector<double> values, double scale) {
  if (values.size() < 2) throw FieldFileError(file.path(), name, "a grid axis needs at least two points");
  Axis axis;
  axis.name = std::move(name);
  for (auto& v : values) v *= scale;
  axis.negated = values[1] < values[0];
  if (axis.negated) {
    for (auto& v : values) v = -v;
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || (i > 0 && !(values[i] > values[i - 1]))) {
      throw FieldFileError(file.path(), axis.name,
                           "the coordinate values must be finite and strictly monotonic");
    }
  }
  axis.values = std::move(values);
  return axis;
}

//! A projected grid's map: geographic point to grid (x, y) [m] and the meridian convergence.
struct Projection {
  std::string name;  //!< the grid_mapping variable
  std::optional<GeographicLib::LambertConformalConic> lambert;
  std::optional<GeographicLib::TransverseMercator> mercator;
  double central_meridian = 0.0;  //!< [deg]
  double false_easting = 0.0;     //!< [m]
  double northing_offset = 0.0;   //!< false northing minus the map's y at the origin [m]

  //! Grid (x, y) [m] and γ, the bearing of grid north clockwise from true north [rad].
  void forward(GeoPoint p, double& x, double& y, double& gamma) const {
    double k = 0.0;
    if (lambert) {
      lambert->Forward(central_meridian, p.latitude, p.longitude, x, y, gamma, k);
    } else {
      mercator->Forward(central_meridian, p.latitude, p.longitude, x, y, gamma, k);
    }
    x += false_easting;
    y += northing_offset;
    gamma *= kDegree;
  }
};

//! A number attribute of a grid mapping variable: its first value, `fallback` when absent.
double mapping_number(const File& file, int var, const std::string& mapping, const char* attribute,
                      std::optional<double> fallback = std::nullopt) {
  if (auto values = number_attribute(file, var, attribute)) return values->front();
  if (fallback) return *fallback;
  throw FieldFileError(file.path(), mapping,
                       std::string("the grid mapping lacks the attribute ") + attribute);
}

Projection make_projection(const File& file, int var, const std::string& mapping) {
  const auto kind = text_attribute(file, var, "grid_mapping_name");
  if (!kind) throw FieldFileError(file.path(), mapping, "has no grid_mapping_name");
  // The ellipsoid: a sphere of earth_radius, or semi_major_axis with inverse_flattening or
  // semi_minor_axis; WGS84 when none is given.
  double a = 6378137.0, f = 1.0 / 298.257223563;
  if (auto r = number_attribute(file, var, "earth_radius")) {
    a = r->front();
    f = 0.0;
  } else if (auto major = number_attribute(file, var, "semi_major_axis")) {
    a = major->front();
    if (auto inverse = number_attribute(file, var, "inverse_flattening")) {
      f = inverse->front() == 0.0 ? 0.0 : 1.0 / inverse->front();
    } else if (auto minor = number_attribute(file, var, "semi_minor_axis")) {
      f = 1.0 - minor->front() / a;
    } else {
      f = 0.0;
    }
  }
  if (!(a > 0.0) || !(f >= 0.0 && f < 1.0))
    throw FieldFileError(file.path(), mapping, "has an invalid ellipsoid");

  Projection projection;
  projection.name = mapping;
  projection.false_easting = mapping_number(file, var, mapping, "false_easting", 0.0);
  const double false_northing = mapping_number(file, var, mapping, "false_northing", 0.0);
  double origin_latitude = 0.0;
  try {
    if (*kind == "lambert_conformal_conic") {
      projection.central_meridian = mapping_number(file, var, mapping, "longitude_of_central_meridian");
      origin_latitude = mapping_number(file, var, mapping, "latitude_of_projection_origin");
      const auto parallels = number_attribute(file, var, "standard_parallel");
      if (!parallels) throw FieldFileError(file.path(), mapping, "the grid mapping lacks standard_parallel");
      if (parallels->size() == 1 || (*parallels)[0] == (*parallels)[1]) {
        projection.lambert.emplace(a, f, parallels->front(), 1.0);
      } else {
        projection.lambert.emplace(a, f, (*parallels)[0], (*parallels)[1], 1.0);
      }
    } else if (*kind == "transverse_mercator") {
      projection.central_meridian = mapping_number(file, var, mapping, "longitude_of_central_meridian");
      origin_latitude = mapping_number(file, var, mapping, "latitude_of_projection_origin", 0.0);
      const double k0 = mapping_number(file, var, mapping, "scale_factor_at_central_meridian", 1.0);
      projection.mercator.emplace(a, f, k0);
    } else {
      throw FieldFileError(file.path(), mapping,
                           "grid_mapping_name '" + *kind +
                               "' is not supported (supported: lambert_conformal_conic, transverse_mercator, "
                               "latitude_longitude)");
    }
  } catch (const GeographicLib::GeographicErr& error) {
    throw FieldFileError(file.path(), mapping, std::string("invalid projection parameters: ") + error.what());
  }
  double x0 = 0.0, y0 = 0.0, gamma = 0.0;
  projection.forward({origin_latitude, projection.central_meridian}, x0, y0, gamma);
  projection.northing_offset = false_northing - y0;
  return projection;
}

//! The one or two component names of a quantity, earth-relative pairs first.
struct ComponentNames {
  const char* x;
  const char* y;
  bool grid_relative;
};

std::vector<ComponentNames> component_names(FieldQuantity quantity) {
  if (quantity == FieldQuantity::wind) {
    return {{"eastward_wind", "northward_wind", false}, {"x_wind", "y_wind", true}};
  }
  return {{"eastward_sea_water_velocity", "northward_sea_water_velocity", false},
          {"surface_eastward_sea_water_velocity", "surface_northward_sea_water_velocity", false},
          {"x_sea_water_velocity", "y_sea_water_velocity", true}};
}

enum class AxisRole { none, x, y, longitude, latitude, time };

AxisRole role_of(const File& file, const Variable& coordinate) {
  const auto standard = text_attribute(file, coordinate.id, "standard_name").value_or("");
  const auto units = text_attribute(file, coordinate.id, "units").value_or("");
  const auto axis = text_attribute(file, coordinate.id, "axis").value_or("");
  if (standard == "time" || units.find(" since ") != std::string::npos) return AxisRole::time;
  if (standard == "projection_x_coordinate" || standard == "grid_longitude") return AxisRole::x;
  if (standard == "projection_y_coordinate" || standard == "grid_latitude") return AxisRole::y;
  if (standard == "longitude" || is_degrees(units, 'e')) return AxisRole::longitude;
  if (standard == "latitude" || is_degrees(units, 'n')) return AxisRole::latitude;
  if (axis == "X") return AxisRole::x;
  if (axis == "Y") return AxisRole::y;
  if (axis == "T") return AxisRole::time;
  return AxisRole::none;
}

double length_scale(const File& file, const Variable& coordinate) {
  const auto units = lowercase(trimmed(text_attribute(file, coordinate.id, "units").value_or("")));
  if (units == "m" || units == "meter" || units == "metre" || units == "meters" || units == "metres")
    return 1.0;
  if (units == "km" || units == "kilometer" || units == "kilometre" || units == "kilometers" ||
      units == "kilometres") {
    return 1000.0;
  }
  throw FieldFileError(file.path(), coordinate.name,
                       "projected coordinates must be in m or km (units '" + units + "')");
}

//! The field read from a file: both components on the source grid, [time][y][x], NaN where missing.
class NetcdfField final : public VectorField {
 public:
  //! Where a frame point falls in the source grid.
  struct Location {
    bool inside = false;
    std::size_t index = 0;  //!< of the cell's lower-left node in one time's plane
    double fx = 0.0, fy = 0.0;
    double cos_angle = 1.0, sin_angle = 0.0;  //!< of the rotation from the source's components to the frame's
  };

  NetcdfField(std::string description, LocalFrame frame, FieldFallback fallback)
      : description_(std::move(description)), frame_(std::move(frame)), fallback_(fallback) {}

  std::string path;
  std::optional<Projection> projection;  //!< null: a latitude/longitude grid
  bool grid_relative = false;
  Axis x_axis, y_axis;        //!< grid x or longitude [m or deg], grid y or latitude
  std::vector<double> times;  //!< mission clock [s]; empty: constant in time
  std::vector<double> u, v;   //!< the components [m/s], [time][y][x]

  //! Where a frame point lies in the source's coordinates (grid x, y or longitude, latitude) and the
  //! rotation from the source's components to the frame's [rad]; nothing where the frame has no
  //! geographic point.
  struct SourcePoint {
    double gx = 0.0, gy = 0.0, angle = 0.0;
  };
  [[nodiscard]] std::optional<SourcePoint> source_point(double x, double y) const {
    GeoPoint p;
    try {
      p = frame_.to_geographic({x, y});
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
    SourcePoint s;
    double gamma = 0.0;
    if (projection) {
      projection->forward(p, s.gx, s.gy, gamma);
    } else {
      const double lowest = x_axis.negated ? -x_axis.values.back() : x_axis.values.front();
      s.gx = lowest + std::remainder(p.longitude - lowest - 180.0, 360.0) + 180.0;
      s.gy = p.latitude;
    }
    s.angle = frame_.axis_rotation(p) - (projection && grid_relative ? gamma : 0.0);
    return s;
  }

  [[nodiscard]] Location locate_source(const SourcePoint& s) const {
    Location location;
    const auto i = x_axis.locate(s.gx);
    const auto j = y_axis.locate(s.gy);
    if (!i || !j) return location;
    const std::size_t nx = x_axis.values.size();
    location.inside = true;
    location.index = j->first * nx + i->first;
    location.fx = i->second;
    location.fy = j->second;
    location.cos_angle = std::cos(s.angle);
    location.sin_angle = std::sin(s.angle);
    return location;
  }

  [[nodiscard]] Location locate(double x, double y) const {
    const auto s = source_point(x, y);
    return s ? locate_source(*s) : Location{};
  }

  //! locate() for a point that moves (a simulated object): the source coordinates and the rotation
  //! interpolated bilinearly between nodes kTileSpacing apart, worked out once per tile of the frame
  //! as points first reach it. The map from the frame to the source's coordinates is smooth, so at
  //! 250 m the interpolation is within a millimetre of the exact point (its curvature is about the
  //! Earth's: 250² / (8 × 6371 km) = 1.2 mm), at a tenth of the cost of two projections a call.
  [[nodiscard]] Location locate_moving(double x, double y) const {
    const double along_x = x / kTileSpacing, along_y = y / kTileSpacing;
    if (!(std::abs(along_x) < 1e9 && std::abs(along_y) < 1e9)) return locate(x, y);
    const double fu = std::floor(along_x / kTileCells), fw = std::floor(along_y / kTileCells);
    const auto key = std::pair<long long, long long>{static_cast<long long>(fu), static_cast<long long>(fw)};
    const Tile& tile = tile_at(key);
    const double lu = along_x - fu * kTileCells, lw = along_y - fw * kTileCells;
    const int a = std::clamp(static_cast<int>(lu), 0, kTileCells - 1);
    const int b = std::clamp(static_cast<int>(lw), 0, kTileCells - 1);
    const double tx = lu - a, ty = lw - b;
    const auto node = [&](int i, int j) -> const SourcePoint& {
      return tile.nodes[j * (kTileCells + 1) + i];
    };
    const SourcePoint &p00 = node(a, b), &p10 = node(a + 1, b), &p01 = node(a, b + 1),
                      &p11 = node(a + 1, b + 1);
    const auto mix = [&](double SourcePoint::*m) {
      return (1 - ty) * ((1 - tx) * p00.*m + tx * p10.*m) + ty * ((1 - tx) * p01.*m + tx * p11.*m);
    };
    // A node without a geographic point (NaN), or longitudes across the wrap: the exact way.
    const double gx = mix(&SourcePoint::gx), gy = mix(&SourcePoint::gy), angle = mix(&SourcePoint::angle);
    if (std::isnan(gx) || std::isnan(gy) || std::isnan(angle)) return locate(x, y);
    if (!projection &&
        !(std::max({p00.gx, p10.gx, p01.gx, p11.gx}) - std::min({p00.gx, p10.gx, p01.gx, p11.gx}) < 90.0))
      return locate(x, y);
    return locate_source({gx, gy, angle});
  }

  //! The vector at a located point and time; NaN components where data are missing.
  [[nodiscard]] std::array<double, 2> interpolate(const Location& at, const TimeBracket& when) const {
    const std::size_t nx = x_axis.values.size();
    const std::size_t plane = nx * y_axis.values.size();
    const double fx = at.fx, fy = at.fy;
    // Branch-free: a missing value of weight zero gives NaN here, and the careful sum below.
    const auto bilinear = [&](const std::vector<double>& c, std::size_t base) {
      const double* p = c.data() + base;
      return (1.0 - fy) * ((1.0 - fx) * p[0] + fx * p[1]) + fy * ((1.0 - fx) * p[nx] + fx * p[nx + 1]);
    };
    const std::size_t base = when.index * plane + at.index;
    std::array<double, 2> sum{bilinear(u, base), bilinear(v, base)};
    if (when.fraction != 0.0) {
      const double w = when.fraction;
      sum[0] += w * (bilinear(u, base + plane) - sum[0]);
      sum[1] += w * (bilinear(v, base + plane) - sum[1]);
    }
    if (std::isnan(sum[0]) || std::isnan(sum[1])) sum = careful_interpolate(at, when);
    return {at.cos_angle * sum[0] - at.sin_angle * sum[1], at.sin_angle * sum[0] + at.cos_angle * sum[1]};
  }

  //! The weighted sum over the nodes of non-zero weight only (NaN if one of them is missing).
  [[nodiscard]] std::array<double, 2> careful_interpolate(const Location& at, const TimeBracket& when) const {
    const std::size_t nx = x_axis.values.size();
    const std::size_t plane = nx * y_axis.values.size();
    std::array<double, 2> sum{0.0, 0.0};
    const double wt[2] = {1.0 - when.fraction, when.fraction};
    const double wx[2] = {1.0 - at.fx, at.fx};
    const double wy[2] = {1.0 - at.fy, at.fy};
    for (std::size_t k = 0; k < 2; ++k) {
      for (std::size_t b = 0; b < 2; ++b) {
        for (std::size_t a = 0; a < 2; ++a) {
          const double w = wt[k] * wx[a] * wy[b];
          if (w == 0.0) continue;
          const std::size_t n = (when.index + k) * plane + at.index + b * nx + a;
          sum[0] += w * u[n];
          sum[1] += w * v[n];
        }
      }
    }
    return sum;
  }

  [[nodiscard]] std::optional<TimeBracket> when(double t) const {
    if (times.empty()) return TimeBracket{0, 0.0};
    return bracket_time(times, t);
  }

  //! The value at a located point, or the fallback / FieldCoverageError.
  [[nodiscard]] std::array<double, 2> evaluate(const Location& at, double x, double y, double t,
                                               const std::optional<TimeBracket>& bracket) const {
    if (!bracket) return uncovered(x, y, t, "time");
    if (!at.inside) return uncovered(x, y, t, "grid");
    const auto value = interpolate(at, *bracket);
    if (std::isnan(value[0]) || std::isnan(value[1])) return uncovered(x, y, t, "missing");
    return value;
  }

  [[nodiscard]] std::array<double, 2> value(double x, double y, double t) const override {
    const auto bracket = when(t);
    if (!bracket) return uncovered(x, y, t, "time");
    return evaluate(locate_moving(x, y), x, y, t, bracket);
  }

  [[nodiscard]] bool covers(double x, double y, double t) const override {
    const auto bracket = when(t);
    if (!bracket) return false;
    const auto at = locate(x, y);
    if (!at.inside) return false;
    const auto value = interpolate(at, *bracket);
    return !std::isnan(value[0]) && !std::isnan(value[1]);
  }

  [[nodiscard]] std::array<double, 2> time_coverage() const override {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (times.empty()) return {-inf, inf};
    return {times.front(), times.back()};
  }

  [[nodiscard]] std::string description() const override { return description_; }

  [[nodiscard]] std::unique_ptr<FieldSampler> sampler(
      std::vector<std::array<double, 2>> points) const override;

 private:
  static constexpr double kTileSpacing = 250.0;  // [m] between a tile's nodes
  static constexpr int kTileCells = 16;          // a tile is 16 × 16 spacings, 4 km
  struct Tile {
    std::vector<SourcePoint> nodes;  // (kTileCells + 1)², row after row; NaN where none
  };
  [[nodiscard]] const Tile& tile_at(std::pair<long long, long long> key) const {
    {
      std::shared_lock lock(tiles_mutex_);
      const auto found = tiles_.find(key);
      if (found != tiles_.end()) return *found->second;
    }
    auto tile = std::make_unique<Tile>();
    tile->nodes.resize((kTileCells + 1) * (kTileCells + 1));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int j = 0; j <= kTileCells; ++j)
      for (int i = 0; i <= kTileCells; ++i) {
        const double x = (static_cast<double>(key.first) * kTileCells + i) * kTileSpacing;
        const double y = (static_cast<double>(key.second) * kTileCells + j) * kTileSpacing;
        tile->nodes[j * (kTileCells + 1) + i] = source_point(x, y).value_or(SourcePoint{nan, nan, nan});
      }
    std::unique_lock lock(tiles_mutex_);
    // Another thread may have made it meanwhile: the first one stays (references to it are out).
    return *tiles_.try_emplace(key, std::move(tile)).first->second;
  }

  [[nodiscard]] std::array<double, 2> uncovered(double x, double y, double t, const char* why) const {
    if (fallback_.value) return *fallback_.value;
    std::string where = "the point (" + detail::format_bound(x) + ", " + detail::format_bound(y) + ") m";
    try {
      const GeoPoint p = frame_.to_geographic({x, y});
      where += " (latitude " + detail::format_bound(p.latitude) + ", longitude " +
               detail::format_bound(p.longitude) + ")";
    } catch (const std::invalid_argument&) {
    }
    const std::string when_text = "time " + detail::format_bound(t) + " s";
    if (std::string_view(why) == "time") {
      throw FieldCoverageError(
          description_, when_text + " is outside the time axis [" + detail::format_bound(times.front()) +
                            ", " + detail::format_bound(times.back()) + "] s of the mission clock");
    }
    if (std::string_view(why) == "grid")
      throw FieldCoverageError(description_, where + " is outside the grid");
    throw FieldCoverageError(description_, "no data (missing values) at " + where + " at " + when_text);
  }

  std::string description_;
  LocalFrame frame_;
  FieldFallback fallback_;
  mutable std::shared_mutex tiles_mutex_;
  mutable std::map<std::pair<long long, long long>, std::unique_ptr<Tile>> tiles_;
};

class NetcdfSampler final : public FieldSampler {
 public:
  NetcdfSampler(const NetcdfField& field, std::vector<std::array<double, 2>> points)
      : field_(field), points_(std::move(points)) {
    locations_.reserve(points_.size());
    for (const auto& p : points_) locations_.push_back(field_.locate_moving(p[0], p[1]));
  }
  [[nodiscard]] std::size_t size() const override { return points_.size(); }
  void sample(double t, std::span<std::array<double, 2>> out) const override {
    const auto bracket = field_.when(t);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      out[i] = field_.evaluate(locations_[i], points_[i][0], points_[i][1], t, bracket);
    }
  }

 private:
  const NetcdfField& field_;
  std::vector<std::array<double, 2>> points_;
  std::vector<NetcdfField::Location> locations_;
};

std::unique_ptr<FieldSampler> NetcdfField::sampler(std::vector<std::array<double, 2>> points) const {
  return std::make_unique<NetcdfSampler>(*this, std::move(points));
}

std::string standard_name_of(const File& file, const Variable& v) {
  return text_attribute(file, v.id, "standard_name").value_or("");
}

//! "x_wind_10m (x_wind), lat (latitude), foo (no standard_name)".
std::string list_variables(const File& file, const std::vector<Variable>& variables) {
  std::string list;
  for (const auto& v : variables) {
    if (!list.empty()) list += ", ";
    const auto standard = standard_name_of(file, v);
    list += v.name + (standard.empty() ? " (no standard_name)" : " (" + standard + ")");
  }
  return list.empty() ? "no variables" : list;
}

}  // namespace netcdf_detail

bool is_metres_per_second(std::string_view units) {
  std::string u;
  for (char c : netcdf_detail::lowercase(units)) {
    if (c != ' ' && c != '.' && c != '*' && c != '^' && c != '\t') u += c;
  }
  for (const char* metre : {"m", "meter", "metre", "meters", "metres"}) {
    for (const char* second : {"/s", "s-1", "/sec", "sec-1", "/second", "second-1", "persecond"}) {
      if (u == std::string(metre) + second) return true;
    }
  }
  return false;
}

CfTimeUnits parse_cf_time_units(std::string_view text) {
  const std::string units = netcdf_detail::trimmed(text);
  const auto refuse = [&](const std::string& problem) {
    throw std::invalid_argument("time units '" + units + "': " + problem +
                                " (expected e.g. 'seconds since 1970-01-01 00:00:00' or 'hours since "
                                "2016-01-14T00:00:00Z')");
  };
  const auto since = units.find(" since ");
  if (since == std::string::npos) refuse("no 'since'");
  const std::string unit = netcdf_detail::lowercase(netcdf_detail::trimmed(units.substr(0, since)));
  CfTimeUnits out;
  if (unit == "seconds" || unit == "second" || unit == "s" || unit == "sec" || unit == "secs") {
    out.unit_seconds = 1.0;
  } else if (unit == "minutes" || unit == "minute" || unit == "min" || unit == "mins") {
    out.unit_seconds = 60.0;
  } else if (unit == "hours" || unit == "hour" || unit == "h" || unit == "hr" || unit == "hrs") {
    out.unit_seconds = 3600.0;
  } else if (unit == "days" || unit == "day" || unit == "d") {
    out.unit_seconds = 86400.0;
  } else {
    refuse("unit '" + unit + "' is not seconds, minutes, hours or days");
  }
  // Rewrite the reference as a strict ISO 8601 date-time for parse_utc_time().
  std::string rest = netcdf_detail::trimmed(units.substr(since + 7));
  int year = 0, month = 0, day = 0, consumed = 0;
  if (std::sscanf(rest.c_str(), "%d-%d-%d%n", &year, &month, &day, &consumed) != 3)
    refuse("no date after 'since'");
  rest = netcdf_detail::trimmed(rest.substr(static_cast<std::size_t>(consumed)));
  if (!rest.empty() && (rest[0] == 'T' || rest[0] == 't')) rest = rest.substr(1);
  int hour = 0, minute = 0;
  double second = 0.0;
  std::string zone = "Z";
  if (!rest.empty() && std::isdigit(static_cast<unsigned char>(rest[0]))) {
    consumed = 0;
    const int read = std::sscanf(rest.c_str(), "%d:%d%n", &hour, &minute, &consumed);
    if (read != 2) refuse("cannot read the time of day");
    rest = rest.substr(static_cast<std::size_t>(consumed));
    if (!rest.empty() && rest[0] == ':') {
      consumed = 0;
      if (std::sscanf(rest.c_str(), ":%lf%n", &second, &consumed) != 1) refuse("cannot read the seconds");
      rest = rest.substr(static_cast<std::size_t>(consumed));
    }
    rest = netcdf_detail::trimmed(rest);
  }
  if (!rest.empty()) {
    if (rest == "Z" || rest == "z" || rest == "UTC" || rest == "utc" || rest == "GMT") {
      zone = "Z";
    } else if (rest[0] == '+' || rest[0] == '-') {
      int zone_hours = 0, zone_minutes = 0;
      consumed = 0;
      if (std::sscanf(rest.c_str() + 1, "%d:%d%n", &zone_hours, &zone_minutes, &consumed) < 1) {
        refuse("cannot read the zone");
      }
      if (rest.find(':') == std::string::npos) {
        // +h, +hh or +hhmm
        const int digits = static_cast<int>(rest.size()) - 1;
        if (digits > 2) {
          zone_minutes = zone_hours % 100;
          zone_hours /= 100;
        }
      }
      char buffer[16];
      std::snprintf(buffer, sizeof buffer, "%c%02d:%02d", rest[0], zone_hours, zone_minutes);
      zone = buffer;
    } else {
      refuse("cannot read the zone '" + rest + "'");
    }
  }
  if (!(second >= 0.0 && second < 60.0)) refuse("the seconds must be in [0, 60)");
  const double whole = std::floor(second);
  char iso[64];
  std::snprintf(iso, sizeof iso, "%04d-%02d-%02dT%02d:%02d:%02d", year, month, day, hour, minute,
                static_cast<int>(whole));
  try {
    out.reference = parse_utc_time(std::string(iso) + zone);
  } catch (const std::invalid_argument& error) {
    refuse(std::string("invalid reference date-time: ") + error.what());
  }
  out.reference.seconds += second - whole;
  return out;
}

std::unique_ptr<VectorField> read_netcdf_field(const std::filesystem::path& path, FieldQuantity quantity,
                                               const LocalFrame& frame, UtcTime clock_zero,
                                               const NetcdfFieldOptions& options) {
  using namespace netcdf_detail;
  options.validate();
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) throw FieldFileError(name, "", "no such file");
  File file(name);
  const auto variables = variables_of(file);

  // The two components, by standard_name.
  const Variable* component[2] = {nullptr, nullptr};
  bool grid_relative = false;
  for (const auto& names : component_names(quantity)) {
    const Variable* found[2] = {nullptr, nullptr};
    for (const auto& v : variables) {
      const auto standard = standard_name_of(file, v);
      if (!found[0] && standard == names.x) found[0] = &v;
      if (!found[1] && standard == names.y) found[1] = &v;
    }
    if (found[0] && found[1]) {
      component[0] = found[0];
      component[1] = found[1];
      grid_relative = names.grid_relative;
      break;
    }
  }
  if (!component[0]) {
    std::string wanted;
    for (const auto& names : component_names(quantity)) {
      if (!wanted.empty()) wanted += ", or ";
      wanted += std::string(names.x) + " and " + names.y;
    }
    throw FieldFileError(name, "",
                         std::string("no ") + (quantity == FieldQuantity::wind ? "wind" : "current") +
                             " variables: needs standard_name " + wanted + "; the file has " +
                             list_variables(file, variables));
  }
  for (const Variable* c : component) {
    const auto units = text_attribute(file, c->id, "units");
    if (!units) throw FieldFileError(name, c->name, "has no units (must be m/s)");
    if (!is_metres_per_second(*units))
      throw FieldFileError(name, c->name, "units '" + *units + "' are not m/s");
  }
  if (component[0]->dims != component[1]->dims) {
    throw FieldFileError(name, component[1]->name, "has other dimensions than " + component[0]->name);
  }

  // The roles of the dimensions, from their coordinate variables.
  const Variable& first = *component[0];
  const std::size_t rank = first.dims.size();
  std::vector<AxisRole> roles(rank, AxisRole::none);
  std::vector<const Variable*> coordinates(rank, nullptr);
  std::vector<std::size_t> lengths(rank);
  for (std::size_t d = 0; d < rank; ++d) {
    lengths[d] = dimension_length(file, first.dims[d]);
    const std::string dim = dimension_name(file, first.dims[d]);
    for (const auto& v : variables) {
      if (v.name == dim && v.dims.size() == 1 && v.dims[0] == first.dims[d]) coordinates[d] = &v;
    }
    if (coordinates[d]) roles[d] = role_of(file, *coordinates[d]);
    if (roles[d] == AxisRole::none && lengths[d] != 1) {
      throw FieldFileError(name, first.name,
                           "its dimension '" + dim + "' (length " + std::to_string(lengths[d]) +
                               ") is neither a grid axis nor time, and not of length 1");
    }
  }
  const auto find_role = [&](AxisRole a, AxisRole b) -> std::optional<std::size_t> {
    std::optional<std::size_t> at;
    for (std::size_t d = 0; d < rank; ++d) {
      if (roles[d] != a && roles[d] != b) continue;
      if (at) throw FieldFileError(name, first.name, "has two dimensions along the same grid axis");
      at = d;
    }
    return at;
  };
  const auto xd = find_role(AxisRole::x, AxisRole::longitude);
  const auto yd = find_role(AxisRole::y, AxisRole::latitude);
  const auto td = find_role(AxisRole::time, AxisRole::time);
  if (!xd || !yd) {
    throw FieldFileError(name, first.name,
                         "has no 1-D grid coordinates (projection_x/y_coordinate, or latitude/longitude)");
  }
  const bool projected = roles[*xd] == AxisRole::x;
  if (projected != (roles[*yd] == AxisRole::y)) {
    throw FieldFileError(name, first.name, "mixes projected and latitude/longitude coordinates");
  }

  auto field = std::make_unique<NetcdfField>(name + ": " + component[0]->name + ", " + component[1]->name,
                                             frame, options.fallback);
  field->path = name;
  field->grid_relative = grid_relative;

  // The grid mapping.
  const auto mapping = text_attribute(file, first.id, "grid_mapping");
  if (projected) {
    if (!mapping) throw FieldFileError(name, first.name, "has projected coordinates but no grid_mapping");
    int mapping_id = -1;
    if (nc_inq_varid(file.id(), trimmed(*mapping).c_str(), &mapping_id) != NC_NOERR) {
      throw FieldFileError(name, first.name,
                           "its grid_mapping '" + *mapping + "' is not a variable of the file");
    }
    field->projection = make_projection(file, mapping_id, trimmed(*mapping));
  } else if (mapping) {
    int mapping_id = -1;
    if (nc_inq_varid(file.id(), trimmed(*mapping).c_str(), &mapping_id) == NC_NOERR) {
      const auto kind = text_attribute(file, mapping_id, "grid_mapping_name").value_or("latitude_longitude");
      if (kind != "latitude_longitude") {
        throw FieldFileError(
            name, *mapping,
            "grid_mapping_name '" + kind + "' on latitude/longitude coordinates is not supported");
      }
    }
  }

  // The axes.
  const double scale_x = projected ? length_scale(file, *coordinates[*xd]) : 1.0;
  const double scale_y = projected ? length_scale(file, *coordinates[*yd]) : 1.0;
  field->x_axis = make_axis(file, coordinates[*xd]->name, read_all(file, *coordinates[*xd]), scale_x);
  field->y_axis = make_axis(file, coordinates[*yd]->name, read_all(file, *coordinates[*yd]), scale_y);
  std::size_t nt = 1;
  if (td) {
    const Variable& time = *coordinates[*td];
    const auto calendar = lowercase(text_attribute(file, time.id, "calendar").value_or("standard"));
    if (calendar != "standard" && calendar != "gregorian" && calendar != "proleptic_gregorian") {
      throw FieldFileError(name, time.name,
                           "calendar '" + calendar + "' is not supported (standard, gregorian)");
    }
    CfTimeUnits units;
    try {
      units = parse_cf_time_units(text_attribute(file, time.id, "units").value_or(""));
    } catch (const std::invalid_argument& error) {
      throw FieldFileError(name, time.name, error.what());
    }
    auto values = read_all(file, time);
    for (std::size_t k = 0; k < values.size(); ++k) {
      values[k] = seconds_between(clock_zero, units.reference) + values[k] * units.unit_seconds;
      if (!std::isfinite(values[k]) || (k > 0 && !(values[k] > values[k - 1]))) {
        throw FieldFileError(name, time.name, "the times must be finite and strictly increasing");
      }
    }
    if (values.empty()) throw FieldFileError(name, time.name, "has no times");
    nt = values.size();
    field->times = std::move(values);
  }

  // The components, rearranged to [time][y][x] with the packing undone and missing values NaN.
  const std::size_t nx = field->x_axis.values.size(), ny = field->y_axis.values.size();
  std::vector<std::size_t> strides(rank, 1);
  for (std::size_t d = rank; d-- > 1;) strides[d - 1] = strides[d] * lengths[d];
  for (int c = 0; c < 2; ++c) {
    const Variable& var = *component[c];
    const auto raw = read_all(file, var);
    const auto missing = missing_values(file, var);
    const double scale = number_attribute(file, var.id, "scale_factor").value_or(std::vector{1.0}).front();
    const double offset = number_attribute(file, var.id, "add_offset").value_or(std::vector{0.0}).front();
    auto& out = c == 0 ? field->u : field->v;
    out.resize(nt * ny * nx);
    for (std::size_t k = 0; k < nt; ++k) {
      for (std::size_t j = 0; j < ny; ++j) {
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t at = (td ? k * strides[*td] : 0) + j * strides[*yd] + i * strides[*xd];
          const double value = raw[at];
          const bool is_missing =
              std::isnan(value) || std::find(missing.begin(), missing.end(), value) != missing.end();
          out[(k * ny + j) * nx + i] =
              is_missing ? std::numeric_limits<double>::quiet_NaN() : value * scale + offset;
        }
      }
    }
  }
  return field;
}

}  // namespace castaway::geo
