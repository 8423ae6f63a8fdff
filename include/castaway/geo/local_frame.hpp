#pragma once
//! Positions on the Earth (WGS84 latitude/longitude) and the local metric frame the models work in.

#include <array>
#include <memory>

namespace castaway::geo {

//! A point on the WGS84 ellipsoid's surface (height 0).
struct GeoPoint {
  double latitude = 0.0;   //!< [deg], in [-90, 90]
  double longitude = 0.0;  //!< [deg], any finite value (wraps)
  //! Throws ParameterError naming GeoPoint.latitude or GeoPoint.longitude.
  void validate() const;
};

//! A local metric frame centred on `origin`: x east, y north of the origin [m]. The map is
//! GeographicLib's azimuthal equidistant projection on WGS84: a point lies at its geodesic distance
//! from the origin, in the direction of the geodesic's azimuth there. Distances from the origin are
//! exact, and between any two points within 100 km of it within 4e-5 of the geodesic ones (tested
//! against GeographicLib's Geodesic; LocalCartesian's tangent plane, the orthogonal projection,
//! shrinks lengths along the radius by r²/2R² and misses 1e-4 at 100 km: 1.1e-4). to_geographic()
//! inverts to_local() to nanometres. Immutable; cheap to copy; safe to share between threads.
class LocalFrame {
 public:
  //! Throws ParameterError naming GeoPoint.latitude/longitude when the origin is invalid.
  explicit LocalFrame(GeoPoint origin);

  [[nodiscard]] const GeoPoint& origin() const { return origin_; }
  //! The surface point's (x, y) in the frame [m]. Validates the point.
  [[nodiscard]] std::array<double, 2> to_local(GeoPoint point) const;
  //! The surface point whose (x, y) are `local` [m]: the inverse of to_local(). Throws
  //! std::invalid_argument when (x, y) is not finite or lies more than 10 000 km from the origin.
  [[nodiscard]] GeoPoint to_geographic(std::array<double, 2> local) const;
  //! The angle from the frame's x/y axes to the local east/north axes at `point`, counter-clockwise
  //! [rad]: 0 at the origin, about (λ − λ0) sin φ nearby (1.6° 100 km east of an origin at 61° N):
  //! the geodesic from the origin's bearing in the frame less its azimuth at the point. The map is
  //! not quite conformal away from the origin (directions differ from this rotation by under 1e-4
  //! rad within 100 km).
  [[nodiscard]] double axis_rotation(GeoPoint point) const;
  //! A vector given in east/north components at `point` (a wind, a current [m/s]) in the frame's
  //! x/y components: rotated by axis_rotation(point), its length kept.
  [[nodiscard]] std::array<double, 2> to_frame_axes(GeoPoint point, std::array<double, 2> east_north) const;
  //! The inverse of to_frame_axes(): frame x/y components at `point` to east/north.
  [[nodiscard]] std::array<double, 2> to_east_north(GeoPoint point, std::array<double, 2> frame_xy) const;

 private:
  struct Impl;
  GeoPoint origin_;
  std::shared_ptr<const Impl> impl_;
};

//! `vector` rotated counter-clockwise by `angle` [rad].
[[nodiscard]] std::array<double, 2> rotated(std::array<double, 2> vector, double angle);

}  // namespace castaway::geo
