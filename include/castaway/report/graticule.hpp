#pragma once
//! Parallels and meridians over a map drawn in the local frame, and their labels in degrees and
//! minutes: what belief_figure draws when it is given a LocalFrame (MapAreas::frame).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "castaway/core/grid.hpp"
#include "castaway/geo/local_frame.hpp"

namespace castaway {

//! An edge of a map.
enum class MapEdge { west, east, south, north };

//! One parallel or meridian across a map.
struct GraticuleLine {
  double degrees = 0.0;  //!< latitude of a parallel, longitude of a meridian [deg], in (−180, 180]
  std::string label;     //!< "61°05′N", "4°10′E", "3°57.5′W": graticule_label()
  //! The line in the frame [m], sampled finely enough to draw its curve, from one side of the map
  //! to the other and a little beyond (clip it to the map).
  std::vector<std::array<double, 2>> points;
  //! Where the label goes [m]: where a meridian meets the map's north edge (else its south edge),
  //! a parallel its west edge (else its east edge); empty when the line meets neither.
  std::optional<std::array<double, 2>> label_at;
  MapEdge label_edge = MapEdge::west;  //!< the edge label_at lies on
};

struct Graticule {
  double parallel_spacing = 0.0;         //!< between parallels [deg]
  double meridian_spacing = 0.0;         //!< between meridians [deg]
  std::vector<GraticuleLine> parallels;  //!< the latitudes within the map, south to north
  std::vector<GraticuleLine> meridians;  //!< the longitudes within the map, west to east
};

//! The spacing of the lines over a map that spans `range` [deg]: the smallest of 0.1′, 0.2′,
//! 0.5′, 1′, 2′, 5′, 10′, 15′, 30′, 1°, 2°, 5°, 10°, 15°, 30°, 45° with range / spacing ≤ 6, so
//! that at most 7 lines cross the map, and 3 or more when the range spans a few of the finer
//! spacings; 45° for a larger range.
[[nodiscard]] double graticule_spacing(double range);

//! A latitude (`latitude` true) or longitude [deg] as a chart labels it at `spacing` [deg]:
//! degrees and whole minutes ("61°05′N"), tenths of minutes below 1′ ("61°05.5′N"), degrees alone
//! from 1° ("61°N"); N/S, E/W, with 0° and 180° bare.
[[nodiscard]] std::string graticule_label(double degrees, bool latitude, double spacing);

//! The parallels and meridians that cross `grid`'s rectangle [m] in `frame`, at the spacings of
//! graticule_spacing() over the latitudes and longitudes of the rectangle's edges. No meridians when
//! the rectangle holds a pole (every longitude would cross it).
[[nodiscard]] Graticule graticule_lines(const Grid& grid, const geo::LocalFrame& frame);

}  // namespace castaway
