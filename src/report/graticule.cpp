//! Parallels and meridians in the local frame: lines of constant latitude or longitude sampled on
//! the ellipsoid and projected through LocalFrame::to_local, so that they curve as the map does.

#include "castaway/report/graticule.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace castaway {
namespace {

constexpr int kEdgeSamples = 64;  //!< points per edge of the map where its latitudes are read
constexpr int kLineSamples = 96;  //!< segments per line

//! Where the polyline crosses the line `axis` = `level` (axis 0: x, 1: y) with the other
//! coordinate in [lo, hi]; the first such crossing.
std::optional<std::array<double, 2>> crossing(const std::vector<std::array<double, 2>>& points, int axis,
                                              double level, double lo, double hi) {
  const auto other = static_cast<std::size_t>(1 - axis), along = static_cast<std::size_t>(axis);
  for (std::size_t k = 1; k < points.size(); ++k) {
    const double a = points[k - 1][along] - level, b = points[k][along] - level;
    if ((a < 0.0) == (b < 0.0) || a == b) continue;
    const double f = a / (a - b);
    std::array<double, 2> p{};
    p[along] = level;
    p[other] = points[k - 1][other] + f * (points[k][other] - points[k - 1][other]);
    if (p[other] >= lo && p[other] <= hi) return p;
  }
  return std::nullopt;
}

//! `degrees` in (−180, 180].
double normalized_longitude(double degrees) {
  double d = std::remainder(degrees, 360.0);
  if (d <= -180.0) d += 360.0;
  return d;
}

//! The multiples of `step` in [lo, hi] (to 1e-9 of a step, so that an edge on a line keeps it).
std::vector<double> multiples(double lo, double hi, double step) {
  std::vector<double> out;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && out.size() < 1000; k += 1.0) out.push_back(k * step);
  return out;
}

}  // namespace

double graticule_spacing(double range) {
  static constexpr std::array<double, 16> kSpacings{
      0.1 / 60.0,  0.2 / 60.0, 0.5 / 60.0, 1.0 / 60.0, 2.0 / 60.0, 5.0 / 60.0, 10.0 / 60.0, 15.0 / 60.0,
      30.0 / 60.0, 1.0,        2.0,        5.0,        10.0,       15.0,       30.0,        45.0};
  for (const double s : kSpacings) {
    if (range / s <= 6.0 * (1.0 + 1e-9)) return s;
  }
  return kSpacings.back();
}

std::string graticule_label(double degrees, bool latitude, double spacing) {
  if (!latitude) degrees = normalized_longitude(degrees);
  const long long tenths = std::llround(std::abs(degrees) * 600.0);  // of a minute
  const long long whole = tenths / 600, minutes = tenths % 600 / 10, tenth = tenths % 10;
  std::array<char, 32> buffer{};
  if (spacing >= 1.0 - 1e-9) {
    std::snprintf(buffer.data(), buffer.size(), "%lld°", whole);
  } else if (spacing >= 1.0 / 60.0 - 1e-9) {
    std::snprintf(buffer.data(), buffer.size(), "%lld°%02lld′", whole, minutes);
  } else {
    std::snprintf(buffer.data(), buffer.size(), "%lld°%02lld.%lld′", whole, minutes, tenth);
  }
  std::string label = buffer.data();
  const bool bare = tenths == 0 || (!latitude && tenths == 180 * 600);
  if (!bare) label += latitude ? (degrees < 0.0 ? "S" : "N") : (degrees < 0.0 ? "W" : "E");
  return label;
}

Graticule graticule_lines(const Grid& grid, const geo::LocalFrame& frame) {
  const double x0 = grid.x_min, x1 = grid.x_max(), y0 = grid.y_min, y1 = grid.y_max();
  const double origin_lon = frame.origin().longitude;
  // The latitudes and (unwrapped about the origin's) longitudes along the map's edges.
  double lat_lo = std::numeric_limits<double>::infinity(), lat_hi = -lat_lo;
  double lon_lo = lat_lo, lon_hi = -lat_lo;
  for (int k = 0; k <= kEdgeSamples; ++k) {
    const double f = static_cast<double>(k) / kEdgeSamples;
    const double x = x0 + f * (x1 - x0), y = y0 + f * (y1 - y0);
    for (const std::array<double, 2> p :
         {std::array{x, y0}, std::array{x, y1}, std::array{x0, y}, std::array{x1, y}}) {
      const geo::GeoPoint g = frame.to_geographic(p);
      lat_lo = std::min(lat_lo, g.latitude);
      lat_hi = std::max(lat_hi, g.latitude);
      const double lon = origin_lon + std::remainder(g.longitude - origin_lon, 360.0);
      lon_lo = std::min(lon_lo, lon);
      lon_hi = std::max(lon_hi, lon);
    }
  }
  bool pole = false;
  for (const double lat : {90.0, -90.0}) {
    const auto p = frame.to_local({lat, origin_lon});
    if (grid.contains(p[0], p[1])) {
      pole = true;
      (lat > 0.0 ? lat_hi : lat_lo) = lat;
    }
  }

  Graticule out;
  out.parallel_spacing = graticule_spacing(lat_hi - lat_lo);
  out.meridian_spacing = graticule_spacing(lon_hi - lon_lo);
  const double lon_pad = 0.05 * (lon_hi - lon_lo) + 1e-6, lat_pad = 0.05 * (lat_hi - lat_lo) + 1e-6;
  for (const double lat : multiples(lat_lo, lat_hi, out.parallel_spacing)) {
    if (std::abs(lat) >= 90.0) continue;  // a pole is a point
    GraticuleLine& line = out.parallels.emplace_back();
    line.degrees = lat;
    line.label = graticule_label(lat, true, out.parallel_spacing);
    for (int k = 0; k <= kLineSamples; ++k) {
      const double lon = lon_lo - lon_pad + (lon_hi - lon_lo + 2.0 * lon_pad) * k / kLineSamples;
      line.points.push_back(frame.to_local({lat, lon}));
    }
    line.label_at = crossing(line.points, 0, x0, y0, y1);
    if (!line.label_at) {
      line.label_at = crossing(line.points, 0, x1, y0, y1);
      line.label_edge = MapEdge::east;
    }
  }
  if (pole) return out;
  const double south = std::max(-90.0, lat_lo - lat_pad), north = std::min(90.0, lat_hi + lat_pad);
  for (const double lon : multiples(lon_lo, lon_hi, out.meridian_spacing)) {
    GraticuleLine& line = out.meridians.emplace_back();
    line.degrees = normalized_longitude(lon);
    line.label = graticule_label(lon, false, out.meridian_spacing);
    for (int k = 0; k <= kLineSamples; ++k) {
      line.points.push_back(frame.to_local({south + (north - south) * k / kLineSamples, lon}));
    }
    line.label_at = crossing(line.points, 1, y1, x0, x1);
    line.label_edge = MapEdge::north;
    if (!line.label_at) {
      line.label_at = crossing(line.points, 1, y0, x0, x1);
      line.label_edge = MapEdge::south;
    }
  }
  return out;
}

}  // namespace castaway
