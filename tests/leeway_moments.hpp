#pragma once
// The moments of a belief's layer and of simulated objects on one layer: what the leeway tests
// compare (tests/test_leeway_drift.cpp, tests/test_leeway_fields.cpp).

#include <array>
#include <vector>

#include "castaway/core/belief.hpp"
#include "castaway/core/motion.hpp"

namespace leeway_moments {

using castaway::Belief;
using castaway::Grid;
using castaway::SimulatedTarget;

//! Mean {x, y} and covariance {xx, xy, yy} of weighted points.
struct Moments {
  std::array<double, 2> mean{0.0, 0.0};
  std::array<double, 3> covariance{0.0, 0.0, 0.0};
  double weight = 0.0;
};

inline Moments layer_moments(const Belief& b, int layer) {
  const std::vector<double> m = b.layer_mass(layer);
  const Grid& g = b.grid();
  Moments out;
  double sx = 0, sy = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double w = m[g.index(i, j)];
      out.weight += w;
      sx += w * g.center_x(i);
      sy += w * g.center_y(j);
    }
  out.mean = {sx / out.weight, sy / out.weight};
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double w = m[g.index(i, j)];
      const double dx = g.center_x(i) - out.mean[0], dy = g.center_y(j) - out.mean[1];
      out.covariance[0] += w * dx * dx;
      out.covariance[1] += w * dx * dy;
      out.covariance[2] += w * dy * dy;
    }
  for (double& c : out.covariance) c /= out.weight;
  return out;
}

inline Moments sample_moments(const std::vector<SimulatedTarget>& targets, int layer) {
  Moments out;
  double sx = 0, sy = 0;
  for (const auto& t : targets)
    if (t.layer == layer) {
      out.weight += 1;
      sx += t.position[0];
      sy += t.position[1];
    }
  out.mean = {sx / out.weight, sy / out.weight};
  for (const auto& t : targets)
    if (t.layer == layer) {
      const double dx = t.position[0] - out.mean[0], dy = t.position[1] - out.mean[1];
      out.covariance[0] += dx * dx;
      out.covariance[1] += dx * dy;
      out.covariance[2] += dy * dy;
    }
  for (double& c : out.covariance) c /= out.weight;
  return out;
}

}  // namespace leeway_moments
