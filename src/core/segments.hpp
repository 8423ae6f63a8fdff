#pragma once
//! Segment predicates of the library's polygons (priors, land, no-fly zones), in one place.

#include <algorithm>
#include <array>

namespace castaway::detail {

using Point = std::array<double, 2>;

//! Sign of the turn a → b → c: +1 counter-clockwise, −1 clockwise, 0 collinear.
inline int orientation(const Point& a, const Point& b, const Point& c) {
  const double cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  return (cross > 0.0) - (cross < 0.0);
}

//! c, collinear with a and b, lies on the closed segment ab.
inline bool within(const Point& a, const Point& b, const Point& c) {
  return std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= c[1] &&
         c[1] <= std::max(a[1], b[1]);
}

//! The closed segments pq and rs share a point.
inline bool segments_meet(const Point& p, const Point& q, const Point& r, const Point& s) {
  const int d1 = orientation(r, s, p), d2 = orientation(r, s, q);
  const int d3 = orientation(p, q, r), d4 = orientation(p, q, s);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && within(r, s, p)) || (d2 == 0 && within(r, s, q)) || (d3 == 0 && within(p, q, r)) ||
         (d4 == 0 && within(p, q, s));
}

}  // namespace castaway::detail
