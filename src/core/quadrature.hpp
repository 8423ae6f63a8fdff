#pragma once
// Internal: quadrature rules and the standard normal distribution, shared by priors and kernels.

#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace castaway::detail {

//! Gauss–Legendre nodes and weights on [−1, 1], 8 points.
inline constexpr std::array<double, 8> kGaussNodes{
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
inline constexpr std::array<double, 8> kGaussWeights{
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

//! Composite 8-point Gauss–Legendre rule on [a, b] with `panels` panels: (node, weight) pairs.
inline std::vector<std::pair<double, double>> composite_gauss_rule(double a, double b, int panels) {
  std::vector<std::pair<double, double>> rule;
  rule.reserve(static_cast<std::size_t>(panels) * kGaussNodes.size());
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double mid = a + (p + 0.5) * h;
    for (std::size_t k = 0; k < kGaussNodes.size(); ++k)
      rule.emplace_back(mid + 0.5 * h * kGaussNodes[k], 0.5 * h * kGaussWeights[k]);
  }
  return rule;
}

//! Standard normal CDF, accurate in both tails.
inline double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }
inline double normal_pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }

}  // namespace castaway::detail
