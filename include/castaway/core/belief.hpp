#pragma once
//! Target probability mass per grid cell, plus the mass that lies outside the grid.

#include <array>
#include <vector>

#include "castaway/core/grid.hpp"

namespace castaway {

class Belief {
 public:
  Belief() = default;
  explicit Belief(Grid grid);
  Belief(Grid grid, std::vector<double> cell_mass, double outside_mass);

  [[nodiscard]] const Grid& grid() const { return grid_; }
  [[nodiscard]] const std::vector<double>& cell_mass() const { return mass_; }
  [[nodiscard]] std::vector<double>& cell_mass() { return mass_; }
  [[nodiscard]] double mass(int i, int j) const { return mass_[grid_.index(i, j)]; }

  //! Probability that the target is outside the modelled area. It can never be detected and
  //! is carried along, never silently renormalised away.
  [[nodiscard]] double outside_mass() const { return outside_mass_; }
  void set_outside_mass(double m) { outside_mass_ = m; }

  //! Moves the grid (the belief's frame) by (dx, dy) [m] without moving any mass relative to it:
  //! the prediction of a target model whose mean drift the grid follows.
  void shift_frame(double dx, double dy) {
    grid_.x_min += dx;
    grid_.y_min += dy;
  }

  [[nodiscard]] double grid_mass() const;  //!< Σ cell masses
  [[nodiscard]] double total_mass() const { return grid_mass() + outside_mass_; }
  //! Scales every mass (inside and outside) so that the total is one.
  void normalize();
  //! Mean target position over the grid mass only [m].
  [[nodiscard]] std::array<double, 2> grid_mean() const;
  //! Covariance over the grid mass only [m²]: {xx, xy, yy}.
  [[nodiscard]] std::array<double, 3> grid_covariance() const;
  //! The same mass on cells `factor` times larger, each the sum of a factor × factor block (the
  //! coarse grid keeps the south-west corner and covers the last, partial blocks whole). Throws
  //! std::invalid_argument unless factor >= 1.
  [[nodiscard]] Belief coarsened(int factor) const;

 private:
  Grid grid_;
  std::vector<double> mass_;
  double outside_mass_ = 0.0;
};

}  // namespace castaway
