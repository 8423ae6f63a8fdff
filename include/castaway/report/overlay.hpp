#pragma once
//! The probability map as a translucent image laid on the Earth: a KML GroundOverlay's PNG and the
//! four corners of its gx:LatLonQuad.

#include <array>
#include <string>

#include "castaway/core/belief.hpp"
#include "castaway/geo/local_frame.hpp"

namespace castaway {

//! Cells below this share of the map's largest cell mass are left transparent.
constexpr double kOverlayNegligible = 0.01;

//! The belief as a PNG (RGBA, not premultiplied) of nx × ny blocks of `pixels_per_cell` squared
//! pixels, north up: the image's top row is the grid's northernmost row, its left column the
//! westernmost. A cell of mass m on a map whose largest cell mass is M takes viridis(m / M), the
//! colours of belief_figure's heat map, at opacity 0.3 + 0.6 m / M (0.9 at the maximum); transparent
//! below kOverlayNegligible M, and everywhere for a belief with no mass on its grid. Throws
//! std::invalid_argument for a belief without a valid grid, masses of another count, or
//! `pixels_per_cell` outside [1, 64] or an image wider or taller than 32767 pixels (cairo's limit).
[[nodiscard]] std::string probability_overlay_png(const Belief& belief, int pixels_per_cell = 1);

//! The grid's four corners on the Earth through `frame`, in gx:LatLonQuad's order: lower-left
//! (south-west), lower-right, upper-right, upper-left. KML lays the image's corners on them; the
//! edges between are straight in longitude and latitude, where the grid's edges curve slightly.
[[nodiscard]] std::array<geo::GeoPoint, 4> grid_corners(const Grid& grid, const geo::LocalFrame& frame);

//! The corners as gx:LatLonQuad's `<coordinates>` text: "lon,lat lon,lat lon,lat lon,lat", in
//! degrees to 1e-9 (0.1 mm).
[[nodiscard]] std::string lat_lon_quad_coordinates(const std::array<geo::GeoPoint, 4>& corners);

}  // namespace castaway
