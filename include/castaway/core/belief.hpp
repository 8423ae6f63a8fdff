#pragma once
//! Target probability mass per grid cell, plus the mass that lies outside the grid.

#include <array>
#include <span>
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
  //! The masses to change: forgets the grid mass noted (note_grid_mass), since the caller may
  //! change any of them. Read through a const Belief (std::as_const) to keep it.
  [[nodiscard]] std::vector<double>& cell_mass() {
    grid_mass_known_ = false;
    return mass_;
  }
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

  //! Σ cell masses: the sum noted by the last whole pass or update that knew it (note_grid_mass),
  //! else summed over the cells in order (the bits std::accumulate gives).
  [[nodiscard]] double grid_mass() const { return grid_mass_known_ ? grid_mass_ : sum_cells(); }
  [[nodiscard]] double total_mass() const { return grid_mass() + outside_mass_; }
  //! Records Σ cell masses as `grid_mass`, computed by the caller that has just changed the masses
  //! and knows their sum (a convolution that summed its output, a scan that removed a known mass
  //! from a known total): grid_mass() and total_mass() then cost nothing until the masses are
  //! next taken to change (the non-const cell_mass()). The caller answers for it being the sum to
  //! rounding; a reference taken from cell_mass() before the call must not write after it.
  void note_grid_mass(double grid_mass) {
    grid_mass_ = grid_mass;
    grid_mass_known_ = true;
  }
  //! Takes `other`'s grid, outside mass and layers, and as many cells, leaving this belief's cell
  //! masses to be written (a prediction from `other` into this belief, without copying its masses).
  void take_frame_of(const Belief& other) {
    grid_ = other.grid_;
    outside_mass_ = other.outside_mass_;
    layers_ = other.layers_;
    shares_ = other.shares_;
    mass_.resize(other.mass_.size());
    grid_mass_known_ = false;
  }
  //! Multiplies every mass (inside and outside) by `factor` >= 0, in one pass that also notes the
  //! grid mass (so a belief whose sum was not noted gets it for free).
  void scale(double factor);
  //! Scales every mass (inside and outside) so that the total is one. Throws std::domain_error
  //! when the total is not positive.
  void normalize();
  //! Mean target position over the grid mass only [m].
  [[nodiscard]] std::array<double, 2> grid_mean() const;
  //! Covariance over the grid mass only [m²]: {xx, xy, yy}.
  [[nodiscard]] std::array<double, 3> grid_covariance() const;
  //! The same mass on cells `factor` times larger, each the sum of a factor × factor block (the
  //! coarse grid keeps the south-west corner and covers the last, partial blocks whole), in one
  //! layer. Throws std::invalid_argument unless factor >= 1.
  [[nodiscard]] Belief coarsened(int factor) const;

  //! Layers: how a cell's mass divides between the states of a layered motion model (LeewayDrift:
  //! the two crosswind branches and the stranded), as each layer's share of the cell's mass. A scan
  //! scales a cell's mass and leaves its shares as they are (the likelihood does not depend on the
  //! layer), so only the prediction reads or writes them; everything else sees cell_mass(), the sum
  //! over the layers. No shares: one layer.
  [[nodiscard]] int layer_count() const { return layers_; }
  //! Layer `layer`'s share of each cell's mass (cell_count() values in [0, 1]; the layers' shares of
  //! a cell sum to one). Throws std::out_of_range unless 0 <= layer < layer_count() and there are
  //! layers.
  [[nodiscard]] std::span<const double> layer_shares(int layer) const;
  //! Sets `count` layers with their shares, layer after layer (count × cell_count() values): each
  //! cell's shares are scaled to sum to one (a cell whose shares are all zero gets equal ones).
  //! count 1 with no shares removes the layers. Throws std::invalid_argument for a count below 1,
  //! the wrong number of shares, or a share that is negative or not finite.
  void set_layers(int count, std::vector<double> shares);
  //! The mass of layer `layer` in each cell: its share times the cell's mass (with one layer, the
  //! cell masses).
  [[nodiscard]] std::vector<double> layer_mass(int layer) const;
  //! Adds `mass`, cell masses on `from` (a grid of this belief's cell size and shape, anywhere), as
  //! objects that have not moved yet: each cell's mass onto the four cells of this grid around its
  //! centre by the sub-cell fractions of the grids' offset (onto its own cell where the grids
  //! coincide), what falls off this grid joining the outside mass. With layers, the mass added to
  //! a cell divides over them by `new_shares` (MotionModel::new_object_shares, layer_count()
  //! values) and each cell's shares are those of its layers' masses after; without layers
  //! `new_shares` is not read. Throws std::invalid_argument for another cell size or shape, a mass of another
  //! size, or (with layers) shares of another count.
  void add_new_mass(const Grid& from, std::span<const double> mass, std::span<const double> new_shares);

 private:
  Grid grid_;
  std::vector<double> mass_;
  double outside_mass_ = 0.0;
  double grid_mass_ = 0.0;        // Σ mass_, while grid_mass_known_
  bool grid_mass_known_ = false;  // set by note_grid_mass, cleared by any access that may write
  [[nodiscard]] double sum_cells() const;
  int layers_ = 1;
  std::vector<double> shares_;  // layers_ × cell_count(), layer-major; empty with one layer
};

}  // namespace castaway
