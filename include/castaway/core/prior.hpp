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
  //! Most vertices: the simplicity check compares every pair of edges.
  static constexpr std::size_t kMaxVertices = 10000;
  std::vector<std::array<double, 2>> vertices;  //!< simple polygon, either orientation [m]
  //! Throws ParameterError naming PolygonPrior.vertices unless there are 3 to kMaxVertices finite
  //! vertices forming a simple polygon (first_self_crossing) with a non-zero area.
  void validate() const;
};

using Prior = std::variant<GaussianPrior, GaussianMixturePrior, RectanglePrior, PolygonPrior>;

//! Cell masses are integrals of the prior density over each cell: exact (erf products) for a
//! Gaussian with diagonal covariance, Gauss–Legendre quadrature (8×8 nodes per cell) for a
//! correlated one, exact polygon clipping for the uniform priors. The mass that falls outside the
//! grid becomes Belief::outside_mass(). Throws std::invalid_argument if no mass lies on the grid.
[[nodiscard]] Belief make_prior_belief(const Grid& grid, const Prior& prior);

//! The mean of the prior [m]: a Gaussian's mean, the weighted mean of a mixture's means, a
//! rectangle's centre, a polygon's area centroid.
[[nodiscard]] std::array<double, 2> prior_mean(const Prior& prior);

//! Area of the intersection of a simple polygon with an axis-aligned rectangle [m²].
[[nodiscard]] double polygon_rectangle_overlap(const std::vector<std::array<double, 2>>& polygon, double x0,
                                               double y0, double x1, double y1);
//! Where a closed polygon fails to be simple: two edges that cross or touch other than at the
//! vertex they share, an edge that folds back along the one before it, or a repeated vertex; edges
//! are numbered by their first vertex (edge k runs from vertex k to vertex k + 1, the last back to
//! vertex 0). Empty for a simple polygon.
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
