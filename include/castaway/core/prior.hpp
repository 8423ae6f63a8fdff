#pragma once
//! Prior target distributions, integrated over each grid cell.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "castaway/core/belief.hpp"

namespace castaway {

struct GaussianPrior {
  //! Largest standard deviation [m]: a spread of 10 000 km covers any search area.
  static constexpr double kMaxSigma = 1e7;
  std::array<double, 2> mean{0.0, 0.0};                                 //!< [m]
  std::array<double, 3> covariance{500.0 * 500.0, 0.0, 500.0 * 500.0};  //!< {xx, xy, yy} [m²]
  void validate() const;
};

struct MixtureComponent {
  //! Largest relative weight: a component 10^9 times another is all of the mixture already.
  static constexpr double kMaxWeight = 1e9;
  double weight = 1.0;  //!< relative weight, normalised over the components
  GaussianPrior gaussian;
};

struct GaussianMixturePrior {
  //! Most components: each is integrated over every cell of the grid.
  static constexpr std::size_t kMaxComponents = 1000;
  std::vector<MixtureComponent> components;
  void validate() const;
};

struct RectanglePrior {
  std::array<double, 2> min{-500.0, -500.0};  //!< south-west corner [m]
  std::array<double, 2> max{500.0, 500.0};    //!< north-east corner [m]
  void validate() const;
};

struct PolygonPrior {
  //! Most vertices: every cell the polygon covers is clipped against its edges.
  static constexpr std::size_t kMaxVertices = 10000;
  std::vector<std::array<double, 2>> vertices;  //!< simple polygon, either orientation [m]
  //! Throws ParameterError naming PolygonPrior.vertices unless there are 3 to kMaxVertices finite
  //! vertices forming a simple polygon (first_self_crossing) with a non-zero area.
  void validate() const;
};

//! IAMSAR's datum line: a position uniform (by length) along a track of straight segments between
//! waypoints, plus a Gaussian error: cross_track_sd across each segment, along_track_sd along it,
//! which rounds the track's ends. On a segment of length L from a in the unit direction d, with
//! u = (p − a)·d along it and v across it, the density is
//!   f(u, v) = [Φ(u / σa) − Φ((u − L) / σa)] / L · φ(v / σc) / σc,
//! and the segments are weighted by their share of the track's length.
struct LinePrior {
  //! Most waypoints: each segment is integrated over the cells near it.
  static constexpr std::size_t kMaxWaypoints = 10000;
  std::vector<std::array<double, 2>> waypoints;  //!< the intended track, ≥ 2 points [m]
  double cross_track_sd = 500.0;                 //!< σc, standard deviation across the track [m]
  //! σa, standard deviation along the track (the error at its ends) [m]; unset: cross_track_sd,
  //! an isotropic error.
  std::optional<double> along_track_sd;
  //! σa as used: along_track_sd, else cross_track_sd [m].
  [[nodiscard]] double along_sd() const { return along_track_sd.value_or(cross_track_sd); }
  //! Throws ParameterError naming LinePrior.waypoints unless there are 2 to kMaxWaypoints finite
  //! waypoints, each distinct from the one before it (a segment of non-zero, finite length);
  //! LinePrior.cross_track_sd or LinePrior.along_track_sd unless in (0, GaussianPrior::kMaxSigma].
  void validate() const;
};

using Prior = std::variant<GaussianPrior, GaussianMixturePrior, RectanglePrior, PolygonPrior, LinePrior>;

//! Cell masses are integrals of the prior density over each cell: exact (erf products) for a
//! Gaussian with diagonal covariance, Gauss–Legendre quadrature (8×8 nodes per cell) for a
//! correlated one, exact polygon clipping for the uniform priors. A line prior is integrated in
//! each segment's frame: exactly across the segment (erf), by 8-point Gauss–Legendre along it, on
//! panels split at the cell's corners and no wider than σa where the density changes along the
//! track and no longer than a change of σc in the cell's width across it; cells farther than 9 σ
//! from a segment get nothing from it (under 1e-18 of its mass). Its cell masses are accurate to
//! about 1e-12 of the prior's mass (tested against the erf products of an axis-aligned segment to
//! 1e-9), whatever the cell size is to σ. The mass that falls outside the grid becomes
//! Belief::outside_mass(). Throws std::invalid_argument if no mass lies on the grid.
[[nodiscard]] Belief make_prior_belief(const Grid& grid, const Prior& prior);

//! The mean of the prior [m]: a Gaussian's mean, the weighted mean of a mixture's means, a
//! rectangle's centre, a polygon's area centroid, a line's length-weighted mean of its segments'
//! midpoints.
[[nodiscard]] std::array<double, 2> prior_mean(const Prior& prior);

//! Area of the intersection of a simple polygon with an axis-aligned rectangle [m²].
[[nodiscard]] double polygon_rectangle_overlap(const std::vector<std::array<double, 2>>& polygon, double x0,
                                               double y0, double x1, double y1);
//! Where a closed polygon fails to be simple: two edges that cross or touch other than at the
//! vertex they share, an edge that folds back along the one before it, or a repeated vertex; edges
//! are numbered by their first vertex (edge k runs from vertex k to vertex k + 1, the last back to
//! vertex 0). Empty for a simple polygon. first_self_crossing() names the first repeated vertex or
//! fold if there is one (it makes its neighbours meet too), else the lowest pair of edges that meet.
struct SelfCrossing {
  std::size_t first_edge = 0;
  std::size_t second_edge = 0;
  [[nodiscard]] std::string describe(std::size_t vertex_count) const;
};
[[nodiscard]] std::optional<SelfCrossing> first_self_crossing(
    const std::vector<std::array<double, 2>>& polygon);
//! Signed area (counter-clockwise positive) of a polygon [m²].
[[nodiscard]] double polygon_area(const std::vector<std::array<double, 2>>& polygon);

}  // namespace castaway
