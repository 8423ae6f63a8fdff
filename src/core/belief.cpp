#include "castaway/core/belief.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace castaway {

Belief::Belief(Grid grid) : grid_(grid), mass_(grid.cell_count(), 0.0) {}

Belief::Belief(Grid grid, std::vector<double> cell_mass, double outside_mass)
    : grid_(grid), mass_(std::move(cell_mass)), outside_mass_(outside_mass) {
  if (mass_.size() != grid_.cell_count())
    throw std::invalid_argument("Belief: cell_mass has " + std::to_string(mass_.size()) +
                                " values but the grid has " + std::to_string(grid_.cell_count()) + " cells");
}

Belief Belief::coarsened(int factor) const {
  if (factor < 1) throw std::invalid_argument("Belief::coarsened: factor must be >= 1");
  if (factor == 1) return *this;
  Grid g = grid_;
  g.cell_size *= factor;
  g.nx = (grid_.nx + factor - 1) / factor;
  g.ny = (grid_.ny + factor - 1) / factor;
  Belief coarse(g);
  for (int j = 0; j < grid_.ny; ++j) {
    const double* row = &mass_[grid_.index(0, j)];
    double* out = &coarse.mass_[g.index(0, j / factor)];
    for (int i = 0; i < grid_.nx; ++i) out[i / factor] += row[i];
  }
  coarse.outside_mass_ = outside_mass_;
  return coarse;
}

std::span<const double> Belief::layer_shares(int layer) const {
  if (layers_ < 2 || layer < 0 || layer >= layers_)
    throw std::out_of_range("Belief::layer_shares: layer " + std::to_string(layer) + " of " +
                            std::to_string(layers_));
  const std::size_t n = grid_.cell_count();
  return std::span<const double>(shares_).subspan(static_cast<std::size_t>(layer) * n, n);
}

void Belief::set_layers(int count, std::vector<double> shares) {
  if (count < 1) throw std::invalid_argument("Belief::set_layers: count must be >= 1");
  if (count == 1 && shares.empty()) {
    layers_ = 1;
    shares_.clear();
    return;
  }
  const std::size_t n = grid_.cell_count();
  if (shares.size() != static_cast<std::size_t>(count) * n)
    throw std::invalid_argument("Belief::set_layers: " + std::to_string(shares.size()) + " shares for " +
                                std::to_string(count) + " layers of " + std::to_string(n) + " cells");
  for (double s : shares)
    if (!std::isfinite(s) || s < 0.0)
      throw std::invalid_argument("Belief::set_layers: shares must be finite and >= 0");
  for (std::size_t c = 0; c < n; ++c) {
    double sum = 0.0;
    for (int l = 0; l < count; ++l) sum += shares[l * n + c];
    if (sum > 0.0) {
      for (int l = 0; l < count; ++l) shares[l * n + c] /= sum;
    } else {
      for (int l = 0; l < count; ++l) shares[l * n + c] = 1.0 / count;
    }
  }
  layers_ = count;
  shares_ = std::move(shares);
}

std::vector<double> Belief::layer_mass(int layer) const {
  if (layers_ == 1 && layer == 0) return mass_;
  const auto share = layer_shares(layer);
  std::vector<double> m(mass_.size());
  for (std::size_t c = 0; c < m.size(); ++c) m[c] = share[c] * mass_[c];
  return m;
}

void Belief::add_new_mass(const Grid& from, std::span<const double> mass,
                          std::span<const double> new_shares) {
  if (from.cell_size != grid_.cell_size || from.nx != grid_.nx || from.ny != grid_.ny)
    throw std::invalid_argument("Belief::add_new_mass: the grid must have this belief's cell size and shape");
  const std::size_t n = grid_.cell_count();
  if (mass.size() != n)
    throw std::invalid_argument("Belief::add_new_mass: " + std::to_string(mass.size()) + " masses for " +
                                std::to_string(n) + " cells");
  if (layers_ > 1 && new_shares.size() != static_cast<std::size_t>(layers_))
    throw std::invalid_argument("Belief::add_new_mass: " + std::to_string(new_shares.size()) +
                                " new-object shares for " + std::to_string(layers_) + " layers");
  // The mass added to each cell of this grid: `from`'s cells, offset by (ox, oy) cells, each split
  // over the four cells around its centre (onto its own cell at a whole offset).
  const double ox = (from.x_min - grid_.x_min) / grid_.cell_size;
  const double oy = (from.y_min - grid_.y_min) / grid_.cell_size;
  const double bx = std::floor(ox), by = std::floor(oy);
  const double fx = ox - bx, fy = oy - by;
  const long long sx = static_cast<long long>(bx), sy = static_cast<long long>(by);
  std::vector<double> added(n, 0.0);
  double off = 0.0;
  const auto put = [&](long long i, long long j, double m) {
    if (m == 0.0) return;
    if (i < 0 || j < 0 || i >= grid_.nx || j >= grid_.ny) {
      off += m;
      return;
    }
    added[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid_.nx) + static_cast<std::size_t>(i)] +=
        m;
  };
  for (int j = 0; j < from.ny; ++j)
    for (int i = 0; i < from.nx; ++i) {
      const double m = mass[from.index(i, j)];
      if (m == 0.0) continue;
      const long long ti = i + sx, tj = j + sy;
      put(ti, tj, (1.0 - fx) * (1.0 - fy) * m);
      put(ti + 1, tj, fx * (1.0 - fy) * m);
      put(ti, tj + 1, (1.0 - fx) * fy * m);
      put(ti + 1, tj + 1, fx * fy * m);
    }
  outside_mass_ += off;
  grid_mass_known_ = false;
  if (layers_ == 1) {
    for (std::size_t c = 0; c < n; ++c) mass_[c] += added[c];
    return;
  }
  // Each layer's mass after, as the shares (set_layers scales each cell's to sum to one).
  std::vector<double> layer(static_cast<std::size_t>(layers_) * n);
  for (int l = 0; l < layers_; ++l)
    for (std::size_t c = 0; c < n; ++c)
      layer[l * n + c] = shares_[l * n + c] * mass_[c] + new_shares[static_cast<std::size_t>(l)] * added[c];
  for (std::size_t c = 0; c < n; ++c) mass_[c] += added[c];
  set_layers(layers_, std::move(layer));
}

double Belief::sum_cells() const {
  // In order, as std::accumulate adds: a sum the filter now rarely needs (it notes the sums it
  // knows), and one whose bits every result that came before it still has.
  double sum = 0.0;
  for (const double m : mass_) sum += m;
  return sum;
}

void Belief::scale(double factor) {
  double sum = 0.0;
  for (double& m : mass_) sum += m *= factor;
  outside_mass_ *= factor;
  note_grid_mass(sum);
}

void Belief::normalize() {
  const double total = total_mass();
  if (!(total > 0.0)) throw std::domain_error("Belief::normalize: total mass is zero");
  scale(1.0 / total);
}

std::array<double, 2> Belief::grid_mean() const {
  double sx = 0.0, sy = 0.0, s = 0.0;
  for (int j = 0; j < grid_.ny; ++j) {
    const double y = grid_.center_y(j);
    for (int i = 0; i < grid_.nx; ++i) {
      const double m = mass_[grid_.index(i, j)];
      s += m;
      sx += m * grid_.center_x(i);
      sy += m * y;
    }
  }
  if (!(s > 0.0)) return {0.0, 0.0};
  return {sx / s, sy / s};
}

std::array<double, 3> Belief::grid_covariance() const {
  const auto [mx, my] = grid_mean();
  double sxx = 0.0, sxy = 0.0, syy = 0.0, s = 0.0;
  for (int j = 0; j < grid_.ny; ++j) {
    const double dy = grid_.center_y(j) - my;
    for (int i = 0; i < grid_.nx; ++i) {
      const double m = mass_[grid_.index(i, j)];
      const double dx = grid_.center_x(i) - mx;
      s += m;
      sxx += m * dx * dx;
      sxy += m * dx * dy;
      syy += m * dy * dy;
    }
  }
  if (!(s > 0.0)) return {0.0, 0.0, 0.0};
  return {sxx / s, sxy / s, syy / s};
}

}  // namespace castaway
