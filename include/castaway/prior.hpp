#pragma once
//! Prior target distributions, integrated over each grid cell.

#include <array>
#include <variant>
#include <vector>

#include "castaway/belief.hpp"

namespace castaway {

struct GaussianPrior {
  std::array<double, 2> mean{0.0, 0.0};                                 //!< [m]
  std::array<double, 3> covariance{500.0 * 500.0, 0.0, 500.0 * 500.0};  //!< {xx, xy, yy} [m²]
  void validate() const;
};

struct MixtureComponent {
  double weight = 1.0;  //!< relative weight, normalised over the components
  GaussianPrior gaussian;
};

struct GaussianMixturePrior {
  std::vector<MixtureComponent> components;
  void validate() const;
};

struct RectanglePrior {
  std::array<double, 2> min{-500.0, -500.0};  //!< south-west corner [m]
  std::array<double, 2> max{500.0, 500.0};    //!< north-east corner [m]
  void validate() const;
};

struct PolygonPrior {
  std::vector<std::array<double, 2>> vertices;  //!< simple polygon, either orientation [m]
  void validate() const;
};

using Prior = std::variant<GaussianPrior, GaussianMixturePrior, RectanglePrior, PolygonPrior>;

//! Cell masses are integrals of the prior density over each cell: exact (erf products) for a
//! Gaussian with diagonal covariance, Gauss–Legendre quadrature (8×8 nodes per cell) for a
//! correlated one, exact polygon clipping for the uniform priors. The mass that falls outside the
//! grid becomes Belief::outside_mass(). Throws std::invalid_argument if no mass lies on the grid.
[[nodiscard]] Belief make_prior_belief(const Grid& grid, const Prior& prior);

//! Area of the intersection of a simple polygon with an axis-aligned rectangle [m²].
[[nodiscard]] double polygon_rectangle_overlap(const std::vector<std::array<double, 2>>& polygon, double x0,
                                               double y0, double x1, double y1);
//! Signed area (counter-clockwise positive) of a polygon [m²].
[[nodiscard]] double polygon_area(const std::vector<std::array<double, 2>>& polygon);

}  // namespace castaway
