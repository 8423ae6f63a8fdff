#include "castaway/geo/local_frame.hpp"

#include <GeographicLib/AzimuthalEquidistant.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "../core/checks.hpp"
#include "castaway/core/parameter_error.hpp"

namespace castaway::geo {

struct LocalFrame::Impl {
  GeographicLib::AzimuthalEquidistant projection{GeographicLib::Geodesic::WGS84()};
};

void GeoPoint::validate() const {
  detail::require_in(latitude, "GeoPoint.latitude", -90.0, true, 90.0, true, "degrees");
  if (!std::isfinite(longitude)) {
    throw ParameterError("GeoPoint.longitude",
                         "must be a finite number of degrees (got " + detail::format_value(longitude) + ")");
  }
}

LocalFrame::LocalFrame(GeoPoint origin) : origin_(origin), impl_(std::make_shared<const Impl>()) {
  origin.validate();
}

std::array<double, 2> LocalFrame::to_local(GeoPoint point) const {
  point.validate();
  double x = 0.0, y = 0.0, azimuth = 0.0, scale = 0.0;
  impl_->projection.Forward(origin_.latitude, origin_.longitude, point.latitude, point.longitude, x, y,
                            azimuth, scale);
  return {x, y};
}

GeoPoint LocalFrame::to_geographic(std::array<double, 2> local) const {
  const double x = local[0], y = local[1];
  if (!std::isfinite(x) || !std::isfinite(y)) {
    throw std::invalid_argument("LocalFrame::to_geographic: the point (" + detail::format_value(x) + ", " +
                                detail::format_value(y) + ") m is not finite");
  }
  // Beyond a quarter of the meridian the map is no longer a search's frame (and at half of it
  // every direction reaches the antipode).
  constexpr double kLargest = 1e7;
  if (std::hypot(x, y) > kLargest) {
    throw std::invalid_argument("LocalFrame::to_geographic: the point (" + detail::format_value(x) + ", " +
                                detail::format_value(y) + ") m is too far from the origin");
  }
  double lat = 0.0, lon = 0.0, azimuth = 0.0, scale = 0.0;
  impl_->projection.Reverse(origin_.latitude, origin_.longitude, x, y, lat, lon, azimuth, scale);
  return {lat, lon};
}

double LocalFrame::axis_rotation(GeoPoint point) const {
  point.validate();
  double x = 0.0, y = 0.0, azimuth = 0.0, scale = 0.0;
  impl_->projection.Forward(origin_.latitude, origin_.longitude, point.latitude, point.longitude, x, y,
                            azimuth, scale);
  if (std::hypot(x, y) < 1e-3) return 0.0;  // at the origin the axes are the origin's east and north
  // The geodesic from the origin is a straight line of the map: its bearing in the frame (clockwise
  // from the y axis) against its azimuth at the point (clockwise from the local north).
  constexpr double deg = std::numbers::pi / 180.0;
  return std::remainder(azimuth * deg - std::atan2(x, y), 2.0 * std::numbers::pi);
}

std::array<double, 2> LocalFrame::to_frame_axes(GeoPoint point, std::array<double, 2> east_north) const {
  return rotated(east_north, axis_rotation(point));
}

std::array<double, 2> LocalFrame::to_east_north(GeoPoint point, std::array<double, 2> frame_xy) const {
  return rotated(frame_xy, -axis_rotation(point));
}

std::array<double, 2> rotated(std::array<double, 2> vector, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]};
}

}  // namespace castaway::geo
