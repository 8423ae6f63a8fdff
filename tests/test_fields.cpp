// Vector fields: the in-memory ones of the core, and wind and current read from CF NetCDF files
// (MET Norway's AROME-MetCoOp forecast, and small files written here with the netCDF C library).

#include <gtest/gtest.h>
#include <netcdf.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "castaway/core/field.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/netcdf_field.hpp"
#include "castaway/geo/utc_time.hpp"

namespace fields_test {

using castaway::ConstantField;
using castaway::FieldCoverageError;
using castaway::FieldFallback;
using castaway::TimeSeriesField;
using castaway::VectorField;
using castaway::geo::FieldFileError;
using castaway::geo::FieldQuantity;
using castaway::geo::GeoPoint;
using castaway::geo::LocalFrame;
using castaway::geo::NetcdfFieldOptions;
using castaway::geo::parse_utc_time;
using castaway::geo::read_netcdf_field;

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kArome = CASTAWAY_SOURCE_DIR "/../shared/data/met/arome-metcoop-20160114-subset.nc";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---- in-memory fields ----

TEST(ConstantField, IsTheSameEverywhereAndAlways) {
  const ConstantField field({1.5, -2.0}, "scenario: current");
  EXPECT_EQ(field.value(1e6, -3e5, -1e9), (std::array<double, 2>{1.5, -2.0}));
  EXPECT_TRUE(field.covers(0, 0, 1e12));
  EXPECT_EQ(field.description(), "scenario: current");
  const auto sampler = field.sampler({{0, 0}, {1, 1}, {2, 2}});
  std::vector<std::array<double, 2>> out(3);
  sampler->sample(10.0, out);
  for (const auto& v : out) EXPECT_EQ(v, (std::array<double, 2>{1.5, -2.0}));
  EXPECT_THROW(ConstantField({NAN, 0.0}), castaway::ParameterError);
}

TEST(TimeSeriesField, IsLinearInTimeAndRefusesTimesOutsideUnlessAFallbackIsSet) {
  const TimeSeriesField field({0.0, 100.0, 300.0}, {{0.0, 1.0}, {10.0, 3.0}, {-10.0, 3.0}}, "scenario: wind");
  EXPECT_EQ(field.value(0, 0, 0.0), (std::array<double, 2>{0.0, 1.0}));
  EXPECT_DOUBLE_EQ(field.value(0, 0, 25.0)[0], 2.5);
  EXPECT_DOUBLE_EQ(field.value(0, 0, 25.0)[1], 1.5);
  EXPECT_DOUBLE_EQ(field.value(5, 5, 200.0)[0], 0.0);
  EXPECT_EQ(field.value(0, 0, 300.0), (std::array<double, 2>{-10.0, 3.0}));
  EXPECT_FALSE(field.covers(0, 0, 300.5));
  try {
    (void)field.value(0, 0, 301.0);
    FAIL();
  } catch (const FieldCoverageError& error) {
    EXPECT_EQ(error.source(), "scenario: wind");
    EXPECT_TRUE(contains(error.what(), "scenario: wind")) << error.what();
    EXPECT_TRUE(contains(error.what(), "301")) << error.what();
  }
  const TimeSeriesField with_fallback({0.0, 100.0}, {{1.0, 1.0}, {2.0, 2.0}}, "w",
                                      FieldFallback{{{0.5, 0.0}}});
  EXPECT_EQ(with_fallback.value(0, 0, -1.0), (std::array<double, 2>{0.5, 0.0}));
  EXPECT_THROW(TimeSeriesField({0.0, 0.0}, {{1, 1}, {1, 1}}), castaway::ParameterError);
  EXPECT_THROW(TimeSeriesField({0.0}, {{1, 1}, {1, 1}}), castaway::ParameterError);
  EXPECT_THROW(TimeSeriesField({}, {}), castaway::ParameterError);
  EXPECT_THROW(TimeSeriesField({0.0}, {{1, 1}}, "w", FieldFallback{{{NAN, 0.0}}}), castaway::ParameterError);
}

// ---- the AROME forecast ----

//! The file's raw arrays, read with the netCDF C library.
struct AromeRaw {
  std::vector<float> x, y, u, v;  // u, v: [time][y][x]
  std::vector<double> latitude, longitude;
  std::size_t nx = 0, ny = 0;
  double value(const std::vector<float>& c, std::size_t k, std::size_t j, std::size_t i) const {
    return static_cast<double>(c[(k * ny + j) * nx + i]);
  }
};

AromeRaw read_arome_raw() {
  AromeRaw raw;
  int nc = -1;
  EXPECT_EQ(nc_open(kArome.c_str(), NC_NOWRITE, &nc), NC_NOERR) << kArome;
  int id = -1, dim = -1;
  nc_inq_dimid(nc, "x", &dim);
  nc_inq_dimlen(nc, dim, &raw.nx);
  nc_inq_dimid(nc, "y", &dim);
  nc_inq_dimlen(nc, dim, &raw.ny);
  raw.x.resize(raw.nx);
  raw.y.resize(raw.ny);
  raw.u.resize(3 * raw.nx * raw.ny);
  raw.v.resize(raw.u.size());
  raw.latitude.resize(raw.nx * raw.ny);
  raw.longitude.resize(raw.nx * raw.ny);
  nc_inq_varid(nc, "x", &id);
  nc_get_var_float(nc, id, raw.x.data());
  nc_inq_varid(nc, "y", &id);
  nc_get_var_float(nc, id, raw.y.data());
  nc_inq_varid(nc, "x_wind_10m", &id);
  nc_get_var_float(nc, id, raw.u.data());
  nc_inq_varid(nc, "y_wind_10m", &id);
  nc_get_var_float(nc, id, raw.v.data());
  nc_inq_varid(nc, "latitude", &id);
  nc_get_var_double(nc, id, raw.latitude.data());
  nc_inq_varid(nc, "longitude", &id);
  nc_get_var_double(nc, id, raw.longitude.data());
  nc_close(nc);
  return raw;
}

//! The file's projection by hand: a Lambert conformal conic tangent at 63° N on a sphere of
//! 6 371 000 m, origin 63° N 15° E (Snyder, Map Projections, Eq. 15-1 to 15-5 and their inverse).
struct HandLambert {
  static constexpr double R = 6371000.0;
  const double phi1 = 63.0 * kDeg, lambda0 = 15.0 * kDeg;
  const double n = std::sin(phi1);
  const double F = std::cos(phi1) * std::pow(std::tan(std::numbers::pi / 4 + phi1 / 2), n) / n;
  const double rho0 = R * F / std::pow(std::tan(std::numbers::pi / 4 + phi1 / 2), n);
  //! The geographic point at grid (x, y) [m], and the convergence n (λ − λ0) there [rad].
  GeoPoint inverse(double x, double y, double& convergence) const {
    const double rho = std::hypot(x, rho0 - y);
    const double theta = std::atan2(x, rho0 - y);
    const double phi = 2.0 * std::atan(std::pow(R * F / rho, 1.0 / n)) - std::numbers::pi / 2;
    const double lambda = lambda0 + theta / n;
    convergence = n * (lambda - lambda0);
    return {phi / kDeg, lambda / kDeg};
  }
};

//! Grid-relative components to east/north: grid north lies γ clockwise from true north.
std::array<double, 2> grid_to_east_north(double ux, double uy, double gamma) {
  return {ux * std::cos(gamma) + uy * std::sin(gamma), -ux * std::sin(gamma) + uy * std::cos(gamma)};
}

const castaway::geo::UtcTime kAromeStart = parse_utc_time("2016-01-14T00:00:00Z");

TEST(AromeField, TheHandProjectionMatchesTheFilesLatitudeAndLongitude) {
  const auto raw = read_arome_raw();
  const HandLambert lambert;
  double worst = 0.0;
  for (std::size_t j = 0; j < raw.ny; j += 10) {
    for (std::size_t i = 0; i < raw.nx; i += 10) {
      double gamma = 0.0;
      const auto p = lambert.inverse(raw.x[i], raw.y[j], gamma);
      worst = std::max(worst, std::abs(p.latitude - raw.latitude[j * raw.nx + i]));
      worst = std::max(worst, std::abs(p.longitude - raw.longitude[j * raw.nx + i]));
    }
  }
  EXPECT_LT(worst, 1e-5);
  // The convergence n (λ − λ0) is the bearing of the grid's y axis, as the file's own latitude
  // and longitude arrays draw it between neighbouring nodes.
  for (const auto& [i, j] : {std::pair<std::size_t, std::size_t>{70, 75}, {5, 140}, {135, 3}}) {
    const std::size_t here = j * raw.nx + i, above = (j + 1) * raw.nx + i;
    const double phi = raw.latitude[here] * kDeg;
    const double bearing = std::atan2((raw.longitude[above] - raw.longitude[here]) * std::cos(phi),
                                      raw.latitude[above] - raw.latitude[here]);
    double gamma = 0.0;
    (void)lambert.inverse(raw.x[i], raw.y[j], gamma);
    EXPECT_NEAR(bearing, gamma, 0.002) << i << ", " << j;
  }
}

TEST(AromeField, RotatedWindAtAGridPointMatchesTheHandValue) {
  const auto raw = read_arome_raw();
  const HandLambert lambert;
  // Grid points well east and west of the grid's middle (the convergence is 3–6°).
  for (const auto& [i, j] : {std::pair<std::size_t, std::size_t>{70, 75}, {5, 140}, {135, 3}}) {
    double gamma = 0.0;
    const GeoPoint p = lambert.inverse(raw.x[i], raw.y[j], gamma);
    EXPECT_GT(std::abs(gamma), 2.0 * kDeg);
    const auto expected = grid_to_east_north(raw.value(raw.u, 0, j, i), raw.value(raw.v, 0, j, i), gamma);
    // A frame centred on the point: its axes are the point's east and north.
    const LocalFrame frame(p);
    const auto field = read_netcdf_field(kArome, FieldQuantity::wind, frame, kAromeStart);
    const auto got = field->value(0.0, 0.0, 0.0);
    EXPECT_NEAR(got[0], expected[0], 1e-8) << i << ", " << j;
    EXPECT_NEAR(got[1], expected[1], 1e-8) << i << ", " << j;
    std::printf(
        "AROME (%zu, %zu) at %.4f N %.4f E, convergence %.3f deg: raw (%.4f, %.4f), east/north "
        "(%.6f, %.6f) by hand, (%.6f, %.6f) read, difference %.2g m/s\n",
        i, j, p.latitude, p.longitude, gamma / kDeg, raw.value(raw.u, 0, j, i), raw.value(raw.v, 0, j, i),
        expected[0], expected[1], got[0], got[1], std::hypot(got[0] - expected[0], got[1] - expected[1]));
  }
}

TEST(AromeField, BilinearBetweenGridPointsAndLinearInTime) {
  const auto raw = read_arome_raw();
  const HandLambert lambert;
  const std::size_t i = 40, j = 90;
  const double fx = 0.3, fy = 0.65;
  const double gx = raw.x[i] + fx * (raw.x[i + 1] - raw.x[i]);
  const double gy = raw.y[j] + fy * (raw.y[j + 1] - raw.y[j]);
  double gamma = 0.0;
  const GeoPoint p = lambert.inverse(gx, gy, gamma);
  const auto bilinear = [&](const std::vector<float>& c, std::size_t k) {
    return (1 - fx) * (1 - fy) * raw.value(c, k, j, i) + fx * (1 - fy) * raw.value(c, k, j, i + 1) +
           (1 - fx) * fy * raw.value(c, k, j + 1, i) + fx * fy * raw.value(c, k, j + 1, i + 1);
  };
  const LocalFrame frame(p);
  const auto field = read_netcdf_field(kArome, FieldQuantity::wind, frame, kAromeStart);
  for (const double t : {0.0, 1800.0, 3600.0, 5400.0, 7200.0}) {
    const std::size_t k = t < 3600.0 ? 0 : 1;
    const double w = (t - 3600.0 * static_cast<double>(k)) / 3600.0;
    const double ux = (1 - w) * bilinear(raw.u, k) + w * bilinear(raw.u, std::min<std::size_t>(k + 1, 2));
    const double uy = (1 - w) * bilinear(raw.v, k) + w * bilinear(raw.v, std::min<std::size_t>(k + 1, 2));
    const auto expected = grid_to_east_north(ux, uy, gamma);
    const auto got = field->value(0.0, 0.0, t);
    // The hand projection and GeographicLib's place the point within a millimetre of each other.
    EXPECT_NEAR(got[0], expected[0], 1e-6) << "t = " << t;
    EXPECT_NEAR(got[1], expected[1], 1e-6) << "t = " << t;
  }
  // The two fields in time differ, so the test sees the time interpolation.
  EXPECT_GT(std::abs(bilinear(raw.u, 0) - bilinear(raw.u, 1)), 0.05);
}

TEST(AromeField, VectorsAreRotatedIntoAFrameCentredElsewhere) {
  const auto raw = read_arome_raw();
  const HandLambert lambert;
  const LocalFrame frame({61.0, 4.0});
  const auto field = read_netcdf_field(kArome, FieldQuantity::wind, frame, kAromeStart);
  for (const auto& [i, j] : {std::pair<std::size_t, std::size_t>{70, 75}, {20, 30}, {120, 130}}) {
    double gamma = 0.0;
    const GeoPoint p = lambert.inverse(raw.x[i], raw.y[j], gamma);
    const auto en = grid_to_east_north(raw.value(raw.u, 2, j, i), raw.value(raw.v, 2, j, i), gamma);
    const auto expected = frame.to_frame_axes(p, en);
    const auto at = frame.to_local(p);
    const auto got = field->value(at[0], at[1], 7200.0);
    EXPECT_NEAR(got[0], expected[0], 1e-4);
    EXPECT_NEAR(got[1], expected[1], 1e-4);
  }
}

TEST(AromeField, OutsideTheGridOrTheTimeAxisIsAnErrorNamingFileAndVariable) {
  const LocalFrame frame({61.0, 4.0});
  const auto field = read_netcdf_field(kArome, FieldQuantity::wind, frame, kAromeStart);
  EXPECT_EQ(field->time_coverage(), (std::array<double, 2>{0.0, 7200.0}));
  const auto expect_error = [&](double x, double y, double t, const std::string& what) {
    EXPECT_FALSE(field->covers(x, y, t));
    try {
      (void)field->value(x, y, t);
      ADD_FAILURE() << "no error at " << x << ", " << y << ", " << t;
    } catch (const FieldCoverageError& error) {
      EXPECT_TRUE(contains(error.what(), kArome)) << error.what();
      EXPECT_TRUE(contains(error.what(), "x_wind_10m")) << error.what();
      EXPECT_TRUE(contains(error.what(), what)) << error.what();
    }
  };
  const auto north = frame.to_local({70.0, 4.0});
  expect_error(north[0], north[1], 0.0, "outside the grid");
  const auto west = frame.to_local({61.0, -5.0});
  expect_error(west[0], west[1], 0.0, "outside the grid");
  expect_error(0.0, 0.0, -1.0, "outside the time axis");
  expect_error(0.0, 0.0, 7201.0, "outside the time axis");
  EXPECT_TRUE(field->covers(0.0, 0.0, 7200.0));
  // A fallback replaces the error.
  const auto lenient = read_netcdf_field(kArome, FieldQuantity::wind, frame, kAromeStart,
                                         NetcdfFieldOptions{FieldFallback{{{1.0, 2.0}}}});
  EXPECT_EQ(lenient->value(north[0], north[1], 0.0), (std::array<double, 2>{1.0, 2.0}));
  EXPECT_EQ(lenient->value(0.0, 0.0, 7201.0), (std::array<double, 2>{1.0, 2.0}));
  // The file holds no current.
  try {
    (void)read_netcdf_field(kArome, FieldQuantity::current, frame, kAromeStart);
    FAIL();
  } catch (const FieldFileError& error) {
    EXPECT_TRUE(contains(error.what(), kArome)) << error.what();
    EXPECT_TRUE(contains(error.what(), "eastward_sea_water_velocity")) << error.what();
    EXPECT_TRUE(contains(error.what(), "x_wind_10m (x_wind)")) << error.what();
  }
}

TEST(AromeField, SamplerGivesTheValuesOfValue) {
  const LocalFrame frame({61.0, 4.0});
  const auto field = read_netcdf_field(kArome, FieldQuantity::wind, frame, kAromeStart);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coordinate(-50e3, 50e3);
  std::vector<std::array<double, 2>> points(500);
  for (auto& p : points) p = {coordinate(rng), coordinate(rng)};
  const auto sampler = field->sampler(points);
  ASSERT_EQ(sampler->size(), points.size());
  std::vector<std::array<double, 2>> out(points.size());
  for (const double t : {0.0, 1234.5, 7200.0}) {
    sampler->sample(t, out);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto v = field->value(points[k][0], points[k][1], t);
      EXPECT_EQ(out[k], v);
    }
  }
  EXPECT_THROW(sampler->sample(-10.0, out), FieldCoverageError);
}

// ---- small CF files written here ----

struct NcVariable {
  std::string name;
  nc_type type = NC_DOUBLE;
  std::vector<std::string> dims;
  std::vector<std::pair<std::string, std::string>> text;
  std::vector<std::pair<std::string, std::vector<double>>> numbers;
  std::vector<double> data;
};

std::string test_file(const std::string& name) {
  std::filesystem::create_directories(CASTAWAY_GEO_TEST_DIR);
  return std::string(CASTAWAY_GEO_TEST_DIR) + "/" + name;
}

void write_netcdf(const std::string& path, const std::vector<std::pair<std::string, std::size_t>>& dims,
                  const std::vector<NcVariable>& variables) {
  int nc = -1;
  ASSERT_EQ(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &nc), NC_NOERR);
  std::vector<int> dim_ids;
  for (const auto& [name, length] : dims) {
    int id = -1;
    ASSERT_EQ(nc_def_dim(nc, name.c_str(), length, &id), NC_NOERR);
    dim_ids.push_back(id);
  }
  std::vector<int> var_ids;
  for (const auto& v : variables) {
    std::vector<int> ids;
    for (const auto& d : v.dims) {
      int id = -1;
      ASSERT_EQ(nc_inq_dimid(nc, d.c_str(), &id), NC_NOERR);
      ids.push_back(id);
    }
    int id = -1;
    ASSERT_EQ(nc_def_var(nc, v.name.c_str(), v.type, static_cast<int>(ids.size()), ids.data(), &id),
              NC_NOERR);
    for (const auto& [key, value] : v.text) nc_put_att_text(nc, id, key.c_str(), value.size(), value.c_str());
    for (const auto& [key, values] : v.numbers) {
      const nc_type type = key == "_FillValue" || key == "missing_value" ? v.type : NC_DOUBLE;
      ASSERT_EQ(nc_put_att_double(nc, id, key.c_str(), type, values.size(), values.data()), NC_NOERR) << key;
    }
    var_ids.push_back(id);
  }
  ASSERT_EQ(nc_enddef(nc), NC_NOERR);
  for (std::size_t k = 0; k < variables.size(); ++k) {
    if (!variables[k].data.empty()) {
      ASSERT_EQ(nc_put_var_double(nc, var_ids[k], variables[k].data.data()), NC_NOERR) << variables[k].name;
    }
  }
  ASSERT_EQ(nc_close(nc), NC_NOERR);
}

//! A current field linear in longitude, latitude and time on a regular grid (latitude decreasing,
//! dimensions time, depth (1), lat, lon), in hours since 2016-01-13 12:00 UTC.
struct LinearCurrent {
  std::vector<double> lon{3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75, 5.0};
  std::vector<double> lat{62.0, 61.75, 61.5, 61.25, 61.0, 60.75, 60.5, 60.25, 60.0};
  std::vector<double> hours{12.0, 13.0, 15.0};
  static std::array<double, 2> at(double longitude, double latitude, double hour) {
    return {0.1 + 0.02 * (longitude - 4.0) - 0.03 * (latitude - 61.0) + 0.01 * (hour - 12.0),
            -0.2 + 0.05 * (longitude - 4.0) + 0.04 * (latitude - 61.0) - 0.02 * (hour - 12.0)};
  }
  std::vector<NcVariable> variables(const std::string& u_units = "m s-1") const {
    NcVariable u{"uo",
                 NC_DOUBLE,
                 {"time", "depth", "lat", "lon"},
                 {{"standard_name", "eastward_sea_water_velocity"}, {"units", u_units}},
                 {{"_FillValue", {-999.0}}},
                 {}};
    NcVariable v{"vo",
                 NC_DOUBLE,
                 {"time", "depth", "lat", "lon"},
                 {{"standard_name", "northward_sea_water_velocity"}, {"units", "m/s"}},
                 {{"_FillValue", {-999.0}}},
                 {}};
    for (double h : hours) {
      for (double la : lat) {
        for (double lo : lon) {
          const auto c = at(lo, la, h);
          u.data.push_back(c[0]);
          v.data.push_back(c[1]);
        }
      }
    }
    return {{"time",
             NC_DOUBLE,
             {"time"},
             {{"standard_name", "time"}, {"units", "hours since 2016-01-13 12:00:00"}},
             {},
             hours},
            {"depth", NC_DOUBLE, {"depth"}, {{"units", "m"}, {"positive", "down"}}, {}, {0.5}},
            {"lat", NC_DOUBLE, {"lat"}, {{"units", "degrees_north"}}, {}, lat},
            {"lon", NC_DOUBLE, {"lon"}, {{"standard_name", "longitude"}, {"units", "degrees_east"}}, {}, lon},
            u,
            v};
  }
  std::vector<std::pair<std::string, std::size_t>> dims() const {
    return {{"time", hours.size()}, {"depth", 1}, {"lat", lat.size()}, {"lon", lon.size()}};
  }
};

TEST(NetcdfField, RegularLatLonCurrentLinearInSpaceAndTimeIsReproducedExactly) {
  const LinearCurrent current;
  const std::string path = test_file("linear-current.nc");
  write_netcdf(path, current.dims(), current.variables());
  const LocalFrame frame({61.0, 4.0});
  // Mission clock from 2016-01-14T00:00Z: the file's hours 12, 13, 15 since 2016-01-13T12:00Z are
  // 0, 3600 and 10800 s.
  const auto field =
      read_netcdf_field(path, FieldQuantity::current, frame, parse_utc_time("2016-01-14T00:00:00Z"));
  EXPECT_EQ(field->time_coverage(), (std::array<double, 2>{0.0, 10800.0}));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> lon(3.0, 5.0), lat(60.0, 62.0), seconds(0.0, 10800.0);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const GeoPoint p{lat(rng), lon(rng)};
    const double t = seconds(rng);
    const auto en = LinearCurrent::at(p.longitude, p.latitude, 24.0 + t / 3600.0 - 12.0);
    const auto expected = frame.to_frame_axes(p, en);
    const auto local = frame.to_local(p);
    const auto got = field->value(local[0], local[1], t);
    worst = std::max({worst, std::abs(got[0] - expected[0]), std::abs(got[1] - expected[1])});
  }
  EXPECT_LT(worst, 1e-9);  // the round trip through the frame, to well below a millimetre
  const auto outside = frame.to_local({62.1, 4.0});
  EXPECT_THROW((void)field->value(outside[0], outside[1], 0.0), FieldCoverageError);
}

TEST(NetcdfField, PackedValuesAndMissingValues) {
  LinearCurrent current;
  auto variables = current.variables();
  // u packed as short with scale_factor and add_offset; one node of v missing.
  auto& u = variables[4];
  u.type = NC_SHORT;
  u.numbers = {{"scale_factor", {0.001}}, {"add_offset", {0.5}}, {"_FillValue", {-32767.0}}};
  for (auto& value : u.data) value = std::round((value - 0.5) / 0.001);
  auto& v = variables[5];
  const std::size_t nx = current.lon.size(), ny = current.lat.size();
  const std::size_t j = 4, i = 4;  // 61° N, 4° E
  for (std::size_t k = 0; k < 3; ++k) v.data[(k * ny + j) * nx + i] = -999.0;
  const std::string path = test_file("packed-current.nc");
  write_netcdf(path, current.dims(), variables);
  const LocalFrame frame({60.5, 3.5});
  const auto field =
      read_netcdf_field(path, FieldQuantity::current, frame, parse_utc_time("2016-01-14T00:00:00Z"));
  const GeoPoint p{60.6, 3.6};
  const auto local = frame.to_local(p);
  const auto got = frame.to_east_north(p, field->value(local[0], local[1], 0.0));
  EXPECT_NEAR(got[0], LinearCurrent::at(3.6, 60.6, 12.0)[0], 1e-3);  // to the packing's resolution
  EXPECT_NEAR(got[1], LinearCurrent::at(3.6, 60.6, 12.0)[1], 1e-9);
  const auto near_missing = frame.to_local({61.1, 4.1});
  try {
    (void)field->value(near_missing[0], near_missing[1], 0.0);
    FAIL();
  } catch (const FieldCoverageError& error) {
    EXPECT_TRUE(contains(error.what(), "missing")) << error.what();
    EXPECT_TRUE(contains(error.what(), path)) << error.what();
    EXPECT_TRUE(contains(error.what(), "vo")) << error.what();
  }
  const auto lenient =
      read_netcdf_field(path, FieldQuantity::current, frame, parse_utc_time("2016-01-14T00:00:00Z"),
                        {FieldFallback{{{0.0, 0.0}}}});
  EXPECT_EQ(lenient->value(near_missing[0], near_missing[1], 0.0), (std::array<double, 2>{0.0, 0.0}));
}

TEST(NetcdfField, AFileWithoutTheVariablesListsWhatItHas) {
  const std::string path = test_file("temperature.nc");
  write_netcdf(path, {{"lat", 2}, {"lon", 2}},
               {{"lat", NC_DOUBLE, {"lat"}, {{"units", "degrees_north"}}, {}, {60, 61}},
                {"lon", NC_DOUBLE, {"lon"}, {{"units", "degrees_east"}}, {}, {4, 5}},
                {"sst",
                 NC_DOUBLE,
                 {"lat", "lon"},
                 {{"standard_name", "sea_surface_temperature"}, {"units", "K"}},
                 {},
                 {280, 281, 282, 283}}});
  const LocalFrame frame({60.5, 4.5});
  try {
    (void)read_netcdf_field(path, FieldQuantity::current, frame, {});
    FAIL();
  } catch (const FieldFileError& error) {
    EXPECT_EQ(error.path(), path);
    EXPECT_TRUE(contains(error.what(), path)) << error.what();
    EXPECT_TRUE(contains(error.what(), "sst (sea_surface_temperature)")) << error.what();
    EXPECT_TRUE(contains(error.what(), "lat (no standard_name)")) << error.what();
    EXPECT_TRUE(contains(error.what(), "northward_sea_water_velocity")) << error.what();
  }
  EXPECT_THROW((void)read_netcdf_field(path, FieldQuantity::wind, frame, {}), FieldFileError);
}

TEST(NetcdfField, UnitsThatAreNotMetresPerSecondAreRefused) {
  const LinearCurrent current;
  const std::string path = test_file("cm-per-s.nc");
  write_netcdf(path, current.dims(), current.variables("cm/s"));
  try {
    (void)read_netcdf_field(path, FieldQuantity::current, LocalFrame({61.0, 4.0}), {});
    FAIL();
  } catch (const FieldFileError& error) {
    EXPECT_EQ(error.variable(), "uo");
    EXPECT_TRUE(contains(error.what(), path)) << error.what();
    EXPECT_TRUE(contains(error.what(), "'cm/s'")) << error.what();
  }
  for (const char* ok :
       {"m/s", "m s-1", "m s**-1", "m.s-1", "meter second-1", "metres/second", "m s^-1", "M/S"}) {
    EXPECT_TRUE(castaway::geo::is_metres_per_second(ok)) << ok;
  }
  for (const char* bad : {"cm/s", "knots", "m", "km/h", "m s-2", ""}) {
    EXPECT_FALSE(castaway::geo::is_metres_per_second(bad)) << bad;
  }
}

TEST(NetcdfField, TimeUnitsSinceAnotherEpoch) {
  using castaway::geo::parse_cf_time_units;
  const double t0 = parse_utc_time("2016-01-13T12:00:00Z").seconds;
  EXPECT_EQ(parse_cf_time_units("hours since 2016-01-13 12:00:00").reference.seconds, t0);
  EXPECT_EQ(parse_cf_time_units("hours since 2016-01-13 12:00:00").unit_seconds, 3600.0);
  EXPECT_EQ(parse_cf_time_units("seconds since 1970-01-01 00:00:00 +00:00").reference.seconds, 0.0);
  EXPECT_EQ(parse_cf_time_units("days since 2016-1-13").reference.seconds, t0 - 43200.0);
  EXPECT_EQ(parse_cf_time_units("minutes since 2016-01-13T13:00:00+01:00").reference.seconds, t0);
  EXPECT_EQ(parse_cf_time_units("minutes since 2016-01-13T12:00:00Z").unit_seconds, 60.0);
  EXPECT_EQ(parse_cf_time_units("hours since 2016-01-13 12:00 UTC").reference.seconds, t0);
  EXPECT_THROW((void)parse_cf_time_units("fortnights since 2016-01-13"), std::invalid_argument);
  EXPECT_THROW((void)parse_cf_time_units("hours"), std::invalid_argument);
  EXPECT_THROW((void)parse_cf_time_units("hours since 2016-02-30"), std::invalid_argument);
  // A file in hours since 2016-01-13T12:00Z read on a clock from 2016-01-14T00:30Z.
  const LinearCurrent current;
  const std::string path = test_file("hours-since.nc");
  write_netcdf(path, current.dims(), current.variables());
  const LocalFrame frame({61.0, 4.0});
  const auto field =
      read_netcdf_field(path, FieldQuantity::current, frame, parse_utc_time("2016-01-14T00:30:00Z"));
  EXPECT_EQ(field->time_coverage(), (std::array<double, 2>{-1800.0, 9000.0}));
  const auto got = field->value(0.0, 0.0, 1800.0);  // 01:00 UTC, the file's hour 13
  EXPECT_NEAR(got[0], LinearCurrent::at(4.0, 61.0, 13.0)[0], 1e-12);
  EXPECT_NEAR(got[1], LinearCurrent::at(4.0, 61.0, 13.0)[1], 1e-12);
  try {
    (void)field->value(0.0, 0.0, 9001.0);
    FAIL();
  } catch (const FieldCoverageError& error) {
    EXPECT_TRUE(contains(error.what(), path) && contains(error.what(), "uo")) << error.what();
  }
}

TEST(NetcdfField, MissingFilesNonNetcdfFilesAndUnsupportedGridMappings) {
  const LocalFrame frame({61.0, 4.0});
  const std::string missing = test_file("does-not-exist.nc");
  try {
    (void)read_netcdf_field(missing, FieldQuantity::wind, frame, {});
    FAIL();
  } catch (const FieldFileError& error) {
    EXPECT_TRUE(contains(error.what(), missing)) << error.what();
  }
  const std::string text = test_file("not-netcdf.nc");
  std::ofstream(text) << "this is not a NetCDF file\n";
  try {
    (void)read_netcdf_field(text, FieldQuantity::wind, frame, {});
    FAIL();
  } catch (const FieldFileError& error) {
    EXPECT_TRUE(contains(error.what(), text) && contains(error.what(), "NetCDF")) << error.what();
  }
  // x_wind/y_wind on a projected grid: without a grid_mapping, and with an unsupported one.
  const auto projected = [&](const std::string& path, std::vector<std::pair<std::string, std::string>> extra,
                             const std::string& mapping_name) {
    std::vector<std::pair<std::string, std::string>> attributes{{"standard_name", "x_wind"},
                                                                {"units", "m/s"}};
    attributes.insert(attributes.end(), extra.begin(), extra.end());
    auto v_attributes = attributes;
    v_attributes[0].second = "y_wind";
    write_netcdf(path, {{"y", 2}, {"x", 2}},
                 {{"x",
                   NC_DOUBLE,
                   {"x"},
                   {{"standard_name", "projection_x_coordinate"}, {"units", "km"}},
                   {},
                   {0, 2.5}},
                  {"y",
                   NC_DOUBLE,
                   {"y"},
                   {{"standard_name", "projection_y_coordinate"}, {"units", "km"}},
                   {},
                   {0, 2.5}},
                  {"crs", NC_INT, {}, {{"grid_mapping_name", mapping_name}}, {}, {}},
                  {"u10", NC_FLOAT, {"y", "x"}, attributes, {}, {1, 2, 3, 4}},
                  {"v10", NC_FLOAT, {"y", "x"}, v_attributes, {}, {1, 2, 3, 4}}});
  };
  const std::string no_mapping = test_file("no-grid-mapping.nc");
  projected(no_mapping, {}, "lambert_conformal_conic");
  try {
    (void)read_netcdf_field(no_mapping, FieldQuantity::wind, frame, {});
    FAIL();
  } catch (const FieldFileError& error) {
    EXPECT_TRUE(contains(error.what(), no_mapping) && contains(error.what(), "u10") &&
                contains(error.what(), "grid_mapping"))
        << error.what();
  }
  const std::string unsupported = test_file("unsupported-grid-mapping.nc");
  projected(unsupported, {{"grid_mapping", "crs"}}, "orthographic");
  try {
    (void)read_netcdf_field(unsupported, FieldQuantity::wind, frame, {});
    FAIL();
  } catch (const FieldFileError& error) {
    EXPECT_TRUE(contains(error.what(), unsupported) && contains(error.what(), "orthographic"))
        << error.what();
    EXPECT_EQ(error.variable(), "crs");
  }
}

TEST(NetcdfField, TransverseMercatorGridRelativeWindIsRotatedByTheConvergence) {
  // A uniform wind of 1 m/s along the grid's x axis on a spherical transverse Mercator grid (UTM-like,
  // central meridian 3° E): east/north (cos γ, −sin γ) with tan γ = tan(λ − λ0) sin φ.
  const std::vector<double> xs{300e3, 500e3, 700e3}, ys{6.6e6, 6.75e6, 6.9e6};
  std::vector<double> ones(2 * 9, 1.0), zeros(2 * 9, 0.0);
  const std::string path = test_file("transverse-mercator.nc");
  write_netcdf(
      path, {{"time", 2}, {"y", 3}, {"x", 3}},
      {{"time", NC_DOUBLE, {"time"}, {{"units", "seconds since 2016-01-14 00:00:00"}}, {}, {0, 3600}},
       {"x", NC_DOUBLE, {"x"}, {{"standard_name", "projection_x_coordinate"}, {"units", "m"}}, {}, xs},
       {"y", NC_DOUBLE, {"y"}, {{"standard_name", "projection_y_coordinate"}, {"units", "m"}}, {}, ys},
       {"crs",
        NC_INT,
        {},
        {{"grid_mapping_name", "transverse_mercator"}},
        {{"longitude_of_central_meridian", {3.0}},
         {"latitude_of_projection_origin", {0.0}},
         {"scale_factor_at_central_meridian", {0.9996}},
         {"false_easting", {500000.0}},
         {"false_northing", {0.0}},
         {"earth_radius", {6371000.0}}},
        {}},
       {"u",
        NC_FLOAT,
        {"time", "y", "x"},
        {{"standard_name", "x_wind"}, {"units", "m s-1"}, {"grid_mapping", "crs"}},
        {},
        ones},
       {"v",
        NC_FLOAT,
        {"time", "y", "x"},
        {{"standard_name", "y_wind"}, {"units", "m s-1"}, {"grid_mapping", "crs"}},
        {},
        zeros}});
  for (const GeoPoint p : {GeoPoint{61.0, 5.0}, GeoPoint{60.0, 0.5}, GeoPoint{61.5, 6.5}}) {
    const LocalFrame frame(p);
    const auto field =
        read_netcdf_field(path, FieldQuantity::wind, frame, parse_utc_time("2016-01-14T00:00:00Z"));
    const double gamma = std::atan(std::tan((p.longitude - 3.0) * kDeg) * std::sin(p.latitude * kDeg));
    const auto got = field->value(0.0, 0.0, 1800.0);
    EXPECT_NEAR(got[0], std::cos(gamma), 1e-9);
    EXPECT_NEAR(got[1], -std::sin(gamma), 1e-9);
  }
}

}  // namespace fields_test
