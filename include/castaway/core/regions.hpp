#pragma once
//! The smallest regions of the grid that hold a stated share of the probability (highest-density
//! regions): "the target is within this area with probability 90 %", as a search coordinator maps it.

#include <cstddef>
#include <span>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/belief.hpp"

namespace castaway {

//! The smallest set of cells holding at least `level` of the belief's total mass, as polygons.
struct ProbabilityRegion {
  double level = 0.0;  //!< the share asked for, in (0, 1]
  //! The share of the belief's total (grid and outside) in the region's cells: at least `level`,
  //! and less than `level` plus the mass of its least cell; less than `level` only when the grid
  //! holds less (the region is then every cell with mass).
  double mass = 0.0;
  std::size_t cells = 0;  //!< cells in the region
  double area = 0.0;      //!< [m²]
  //! The region's outline along cell edges, one polygon per 4-connected group of cells, in the
  //! grid's frame [m]: outer rings counter-clockwise, holes clockwise (RFC 7946's rule), no vertex
  //! where the outline runs straight on. Cells of different polygons may touch at a corner, and so
  //! may a hole and its outer ring (cells of one polygon meeting at a corner keep the outside cells
  //! on either side apart): every ring is simple and rings meet at most at single points, so the
  //! polygons are valid in the sense of OGC Simple Features.
  std::vector<Polygon> polygons;
};

//! The region of `belief` holding `level` of its total mass: cells taken by decreasing mass (ties
//! by index) until their sum reaches level × total_mass(). Throws std::invalid_argument unless
//! level is in (0, 1]. An empty region for a belief without mass.
[[nodiscard]] ProbabilityRegion probability_region(const Belief& belief, double level);
//! The regions of several levels, sorting the cells once.
[[nodiscard]] std::vector<ProbabilityRegion> probability_regions(const Belief& belief,
                                                                 std::span<const double> levels);

}  // namespace castaway
