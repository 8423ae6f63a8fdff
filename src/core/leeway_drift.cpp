#include "castaway/core/leeway_drift.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <utility>

#include "castaway/core/parameter_error.hpp"
#include "checks.hpp"

namespace castaway {

namespace {

//! The narrowest spread Selling's decomposition is asked for, as a fraction of the trace: the
//! stencil's directions then reach at most about ten cells (an anisotropy of 1:100 in variance).
constexpr double kLeastSpreadShare = 0.01;
//! Most of a cell's mass one sub-step of the spread moves (the rest stays): the spread runs in
//! ceil(Σ weights / kMostSpreadPerSubstep) equal sub-steps, each stencil non-negative.
constexpr double kMostSpreadPerSubstep = 0.9;
//! Grids of at least this many cells move their two branches on two threads.
constexpr std::size_t kThreadedCells = 20000;
//! A cell holding less than this share of its layer's mass does not move: the far tails of the
//! density (a total of at most 1e-30 per cell of the grid) stay where they are instead of being
//! spread to every cell of the grid, at no cost in mass.
constexpr double kStillShare = 1e-30;

//! The nearest positive semi-definite covariance {xx, xy, yy}: a negative eigenvalue raised to zero.
std::array<double, 3> positive_part(std::array<double, 3> s) {
  const auto [a, b, d] = s;
  const double mean = 0.5 * (a + d), radius = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  const double large = mean + radius, small = mean - radius;
  if (small >= 0.0) return s;
  if (large <= 0.0) return {0.0, 0.0, 0.0};
  // The eigenvector of the large eigenvalue.
  std::array<double, 2> v =
      a >= d ? std::array<double, 2>{large - d, b} : std::array<double, 2>{b, large - a};
  const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1]);
  if (!(norm > 0.0)) return {std::max(a, 0.0), 0.0, std::max(d, 0.0)};
  v = {v[0] / norm, v[1] / norm};
  return {large * v[0] * v[0], large * v[0] * v[1], large * v[1] * v[1]};
}

//! The lattice where the fields are sampled: every `step`-th cell centre of each axis and the last.
std::vector<int> lattice_axis(int n, int step) {
  std::vector<int> at;
  for (int i = 0; i < n; i += step) at.push_back(i);
  if (at.back() != n - 1) at.push_back(n - 1);
  return at;
}

//! Where cell i lies between two lattice nodes: the lower node's index and the fraction.
struct AxisWeight {
  int node = 0;
  double fraction = 0.0;
};
std::vector<AxisWeight> axis_weights(const std::vector<int>& nodes, int n) {
  std::vector<AxisWeight> w(static_cast<std::size_t>(n));
  std::size_t a = 0;
  for (int i = 0; i < n; ++i) {
    while (a + 2 < nodes.size() && nodes[a + 1] <= i) ++a;
    if (nodes.size() == 1) {
      w[static_cast<std::size_t>(i)] = {0, 0.0};
      continue;
    }
    const double f = static_cast<double>(i - nodes[a]) / (nodes[a + 1] - nodes[a]);
    w[static_cast<std::size_t>(i)] = {static_cast<int>(a), std::clamp(f, 0.0, 1.0)};
  }
  return w;
}

//! What one interval of drift does at a lattice node, per branch, in cells: the mean move and the
//! covariance the spread must reach.
struct NodeMove {
  std::array<double, 2> move{0.0, 0.0};
  std::array<double, 3> spread{0.0, 0.0, 0.0};
};

//! One interval of drift: its nodes' moves per branch.
struct Interval {
  std::array<std::vector<NodeMove>, 2> nodes;  // per branch, node-major (row of nodes after row)
  double jibe = 0.0;                           // share of a branch's mass that jibes
};

//! One cell's spread for one sub-step: the share of its mass sent each way along its three lattice
//! directions, and the directions as offsets in the padded grid.
//! 24 bytes, read at every sub-step: the sub-steps' memory traffic is mostly these.
struct CellSpread {
  std::array<float, 3> half{0.0F, 0.0F, 0.0F};
  std::array<std::int32_t, 3> offset{0, 0, 0};
};

//! A branch's scratch for the spread at sea.
struct Padded {
  std::vector<CellSpread> cells;
  std::vector<std::array<std::int8_t, 6>> directions;  // each cell's three lattice directions
  std::vector<double> a, b;
};

class LeewayStep final : public CellTransition {
 public:
  LeewayStep(const Grid& grid, std::vector<int> nodes_x, std::vector<int> nodes_y,
             std::shared_ptr<const std::vector<std::uint8_t>> land, std::vector<Interval> intervals)
      : grid_(grid),
        nodes_x_(std::move(nodes_x)),
        nodes_y_(std::move(nodes_y)),
        wx_(axis_weights(nodes_x_, grid.nx)),
        wy_(axis_weights(nodes_y_, grid.ny)),
        land_(std::move(land)),
        intervals_(std::move(intervals)) {}

  void apply(Belief& belief) const override {
    const Grid& g = belief.grid();
    if (g.nx != grid_.nx || g.ny != grid_.ny || g.cell_size != grid_.cell_size || g.x_min != grid_.x_min ||
        g.y_min != grid_.y_min)
      throw std::logic_error("LeewayDrift: a transition applied to a belief on another grid");
    const std::size_t n = g.cell_count();
    const auto& total = belief.cell_mass();
    std::array<std::vector<double>, LeewayDrift::kLayers> layer;
    if (belief.layer_count() == LeewayDrift::kLayers) {
      for (int l = 0; l < LeewayDrift::kLayers; ++l) layer[l] = belief.layer_mass(l);
    } else {
      // A belief not yet predicted: half on each branch, none stranded.
      layer[LeewayDrift::kRight].resize(n);
      for (std::size_t c = 0; c < n; ++c) layer[LeewayDrift::kRight][c] = 0.5 * total[c];
      layer[LeewayDrift::kLeft] = layer[LeewayDrift::kRight];
      layer[LeewayDrift::kStranded].assign(n, 0.0);
    }
    double outside = belief.outside_mass();
    // Each branch moves on its own (its own scratch, and what it strands or loses kept apart until
    // both are done): on two threads when the grid is large enough to pay for one.
    struct Work {
      std::vector<double> scratch, stranded;
      std::vector<LatticeSpread> spread;
      std::vector<std::uint8_t> ready;
      Padded padded;
      double outside = 0.0;
    };
    // Kept by the thread from one transition to the next: a 1 M-cell grid's scratch is a few
    // hundred MB that would otherwise be faulted in afresh at every interval.
    thread_local std::array<Work, 2> kept;
    // A reference, so that the other thread works in this thread's scratch, not in a thread_local of
    // its own.
    std::array<Work, 2>& work = kept;
    for (Work& w : work) {
      w.scratch.resize(n);
      w.stranded.assign(n, 0.0);
      if (land_) {
        w.spread.resize(n);
        w.ready.resize(n);
      }
      w.outside = 0.0;
    }
    const bool threaded = n >= kThreadedCells;
    for (const Interval& interval : intervals_) {
      const auto run = [&](std::size_t b) {
        Work& w = work[b];
        move(interval.nodes[b], layer[b], w.stranded, w.outside, w.scratch, w.spread, w.ready, w.padded);
      };
      if (threaded) {
        std::thread left(run, std::size_t{1});
        run(0);
        left.join();
      } else {
        run(0);
        run(1);
      }
      if (interval.jibe > 0.0) {
        auto& r = layer[LeewayDrift::kRight];
        auto& l = layer[LeewayDrift::kLeft];
        const double p = interval.jibe;
        for (std::size_t c = 0; c < n; ++c) {
          const double to_left = p * r[c], to_right = p * l[c];
          r[c] += to_right - to_left;
          l[c] += to_left - to_right;
        }
      }
    }
    for (Work& w : work) {
      for (std::size_t c = 0; c < n; ++c) layer[LeewayDrift::kStranded][c] += w.stranded[c];
      outside += w.outside;
    }
    auto& mass = belief.cell_mass();
    std::vector<double> shares(LeewayDrift::kLayers * n);
    for (std::size_t c = 0; c < n; ++c) {
      const double sum = layer[0][c] + layer[1][c] + layer[2][c];
      mass[c] = sum;
      for (int l = 0; l < LeewayDrift::kLayers; ++l)
        shares[l * n + c] =
            sum > 0.0 ? layer[static_cast<std::size_t>(l)][c] / sum : 1.0 / LeewayDrift::kLayers;
    }
    belief.set_outside_mass(outside);
    belief.set_layers(LeewayDrift::kLayers, std::move(shares));
  }

 private:
  //! The node values at cell (i, j), bilinear between its four lattice nodes.
  NodeMove at(const std::vector<NodeMove>& nodes, int i, int j) const {
    const AxisWeight ax = wx_[static_cast<std::size_t>(i)], ay = wy_[static_cast<std::size_t>(j)];
    const std::size_t mx = nodes_x_.size();
    const std::size_t i1 = std::min<std::size_t>(static_cast<std::size_t>(ax.node) + 1, mx - 1);
    const std::size_t j1 = std::min<std::size_t>(static_cast<std::size_t>(ay.node) + 1, nodes_y_.size() - 1);
    const NodeMove& a = nodes[static_cast<std::size_t>(ay.node) * mx + static_cast<std::size_t>(ax.node)];
    const NodeMove& b = nodes[static_cast<std::size_t>(ay.node) * mx + i1];
    const NodeMove& c = nodes[j1 * mx + static_cast<std::size_t>(ax.node)];
    const NodeMove& d = nodes[j1 * mx + i1];
    const double fx = ax.fraction, fy = ay.fraction;
    const double wa = (1 - fx) * (1 - fy), wb = fx * (1 - fy), wc = (1 - fx) * fy, wd = fx * fy;
    NodeMove m;
    for (int k = 0; k < 2; ++k) m.move[k] = wa * a.move[k] + wb * b.move[k] + wc * c.move[k] + wd * d.move[k];
    for (int k = 0; k < 3; ++k)
      m.spread[k] = wa * a.spread[k] + wb * b.spread[k] + wc * c.spread[k] + wd * d.spread[k];
    return m;
  }

  //! Adds `m` from cell `from` to cell (i, j): outside the grid to `outside`; on land, to the
  //! stranded layer at `from` (the mean move: the drift takes it ashore) or back to `from` itself
  //! (the spread: reflected at the coast, which it reaches by the mean move at a later interval).
  enum class AtCoast { strand, reflect };
  void deposit(std::vector<double>& to, std::vector<double>& stranded, double& outside, std::size_t from,
               int i, int j, double m, AtCoast at_coast) const {
    if (i < 0 || j < 0 || i >= grid_.nx || j >= grid_.ny) {
      outside += m;
      return;
    }
    const std::size_t c = grid_.index(i, j);
    if (land_ && (*land_)[c]) {
      (at_coast == AtCoast::strand ? stranded : to)[from] += m;
      return;
    }
    to[c] += m;
  }

  //! The spread without a coast, on a copy of the grid padded by the stencils' reach: no bounds to
  //! check in the sub-steps, and what reaches the padding is outside the grid.
  void spread_at_sea(const std::vector<NodeMove>& nodes, std::vector<double>& mass, double& outside,
                     double still, Padded& padded) const {
    const int nx = grid_.nx, ny = grid_.ny;
    auto& cells = padded.cells;
    auto& directions = padded.directions;
    cells.resize(static_cast<std::size_t>(nx) * ny);
    directions.resize(cells.size());
    double most = 0.0;
    int reach = 0;
    // First each cell's weights and directions (in cells), then the sub-steps' shares and offsets.
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = grid_.index(i, j);
        const NodeMove here = at(nodes, i, j);
        const double fx = here.move[0] - std::floor(here.move[0]);
        const double fy = here.move[1] - std::floor(here.move[1]);
        const LatticeSpread sp = selling_decomposition(
            positive_part({here.spread[0] - fx * (1 - fx), here.spread[1], here.spread[2] - fy * (1 - fy)}));
        for (int k = 0; k < 3; ++k) {
          cells[c].half[k] = static_cast<float>(sp.weight[k]);
          // Selling's directions for a spread no narrower than 1 % of its trace stay within about
          // ten cells; one beyond an int8 spreads nothing (its weight is dropped with it).
          const auto [ex, ey] = sp.direction[k];
          if (std::abs(ex) > 127 || std::abs(ey) > 127) {
            cells[c].half[k] = 0.0F;
            directions[c][2 * k] = directions[c][2 * k + 1] = 0;
            continue;
          }
          directions[c][2 * k] = static_cast<std::int8_t>(ex);
          directions[c][2 * k + 1] = static_cast<std::int8_t>(ey);
          if (sp.weight[k] > 0.0) reach = std::max({reach, std::abs(ex), std::abs(ey)});
        }
        if (mass[c] >= still) most = std::max(most, sp.weight[0] + sp.weight[1] + sp.weight[2]);
      }
    if (!(most > 0.0)) return;
    const int substeps = static_cast<int>(std::ceil(most / kMostSpreadPerSubstep));
    const double per = 1.0 / substeps;
    const int pad = reach;
    const std::size_t width = static_cast<std::size_t>(nx + 2 * pad);
    const std::size_t height = static_cast<std::size_t>(ny + 2 * pad);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      CellSpread& cs = cells[c];
      const double total = per * (static_cast<double>(cs.half[0]) + cs.half[1] + cs.half[2]);
      // A cell that asks for more than its mass in one sub-step (a field that changes that fast
      // over a cell, where no mass was when the sub-steps were counted) moves all of it.
      const double scale = total > 1.0 ? 1.0 / total : 1.0;
      for (int k = 0; k < 3; ++k) {
        cs.half[k] = static_cast<float>(cs.half[k] * 0.5 * scale * per);
        cs.offset[k] = static_cast<std::int32_t>(
            directions[c][2 * k + 1] * static_cast<std::ptrdiff_t>(width) + directions[c][2 * k]);
      }
    }
    auto& a = padded.a;
    auto& b = padded.b;
    a.assign(width * height, 0.0);
    b.resize(width * height);
    for (int j = 0; j < ny; ++j)
      std::copy_n(&mass[grid_.index(0, j)], nx, &a[(static_cast<std::size_t>(j) + pad) * width + pad]);
    // Row r of b receives from rows r − reach … r + reach of a: it is cleared just before the first
    // of them is spread (the rows of the top padding and the first 2 reach before any).
    const auto clear_row = [&](std::size_t r) {
      if (r < height) std::fill_n(&b[r * width], width, 0.0);
    };
    for (int s = 0; s < substeps; ++s) {
      for (std::size_t r = 0; r < 2 * static_cast<std::size_t>(pad); ++r) clear_row(r);
      for (int j = 0; j < ny; ++j) {
        clear_row(static_cast<std::size_t>(j) + 2 * static_cast<std::size_t>(pad));
        const std::size_t row = (static_cast<std::size_t>(j) + pad) * width + pad;
        const CellSpread* sp = &cells[grid_.index(0, j)];
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = row + static_cast<std::size_t>(i);
          const double m = a[c];
          if (m == 0.0) continue;
          if (m < still) {
            b[c] += m;
            continue;
          }
          const CellSpread& cs = sp[i];
          const double a0 = m * static_cast<double>(cs.half[0]), a1 = m * static_cast<double>(cs.half[1]),
                       a2 = m * static_cast<double>(cs.half[2]);
          b[c] += m - 2.0 * (a0 + a1 + a2);
          b[c + cs.offset[0]] += a0;
          b[c - cs.offset[0]] += a0;
          b[c + cs.offset[1]] += a1;
          b[c - cs.offset[1]] += a1;
          b[c + cs.offset[2]] += a2;
          b[c - cs.offset[2]] += a2;
        }
      }
      // What reached the padding has left the grid.
      if (pad > 0) {
        for (std::size_t j = 0; j < height; ++j) {
          const bool edge_row = j < static_cast<std::size_t>(pad) || j >= height - pad;
          for (std::size_t i = 0; i < width; ++i) {
            if (!edge_row && i == static_cast<std::size_t>(pad)) i = width - pad;
            outside += b[j * width + i];
          }
        }
      }
      a.swap(b);
    }
    for (int j = 0; j < ny; ++j)
      std::copy_n(&a[(static_cast<std::size_t>(j) + pad) * width + pad], nx, &mass[grid_.index(0, j)]);
  }

  void move(const std::vector<NodeMove>& nodes, std::vector<double>& mass, std::vector<double>& stranded,
            double& outside, std::vector<double>& scratch, std::vector<LatticeSpread>& spread,
            std::vector<std::uint8_t>& ready, Padded& padded) const {
    const int nx = grid_.nx, ny = grid_.ny;
    double layer_mass = 0.0;
    for (double m : mass) layer_mass += m;
    const double still = kStillShare * layer_mass;
    // 1. The mean move, split over the four cells around each destination.
    std::fill(scratch.begin(), scratch.end(), 0.0);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = grid_.index(i, j);
        const double m = mass[c];
        if (m == 0.0) continue;
        if (m < still) {
          scratch[c] += m;
          continue;
        }
        const auto [x, y] = at(nodes, i, j).move;
        const double fx = x - std::floor(x), fy = y - std::floor(y);
        const int i0 = clamped_index(std::floor(i + x), -2, nx + 1);
        const int j0 = clamped_index(std::floor(j + y), -2, ny + 1);
        deposit(scratch, stranded, outside, c, i0, j0, m * (1 - fx) * (1 - fy), AtCoast::strand);
        deposit(scratch, stranded, outside, c, i0 + 1, j0, m * fx * (1 - fy), AtCoast::strand);
        deposit(scratch, stranded, outside, c, i0, j0 + 1, m * (1 - fx) * fy, AtCoast::strand);
        deposit(scratch, stranded, outside, c, i0 + 1, j0 + 1, m * fx * fy, AtCoast::strand);
      }
    mass.swap(scratch);
    // 2. The spread still to add once the move's own f (1 − f) per axis is paid, at every cell the
    // mass reaches (what came there moved as the cell's own centre would), in sub-steps along the
    // cell's three lattice directions.
    if (!land_) {
      spread_at_sea(nodes, mass, outside, still, padded);
      return;
    }
    // With a coast: a cell's stencil is worked out when mass first reaches it, and every deposit
    // asks whether it lands ashore.
    std::fill(ready.begin(), ready.end(), std::uint8_t{0});
    const auto stencil = [&](std::size_t c, int i, int j) -> const LatticeSpread& {
      if (!ready[c]) {
        const NodeMove here = at(nodes, i, j);
        const double fx = here.move[0] - std::floor(here.move[0]);
        const double fy = here.move[1] - std::floor(here.move[1]);
        spread[c] = selling_decomposition(
            positive_part({here.spread[0] - fx * (1 - fx), here.spread[1], here.spread[2] - fy * (1 - fy)}));
        ready[c] = 1;
      }
      return spread[c];
    };
    double most = 0.0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = grid_.index(i, j);
        if (mass[c] < still) continue;
        const auto& w = stencil(c, i, j).weight;
        most = std::max(most, w[0] + w[1] + w[2]);
      }
    if (!(most > 0.0)) return;
    const int substeps = static_cast<int>(std::ceil(most / kMostSpreadPerSubstep));
    const double per = 1.0 / substeps;
    for (int s = 0; s < substeps; ++s) {
      std::copy(mass.begin(), mass.end(), scratch.begin());
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = grid_.index(i, j);
          const double m = mass[c];
          if (m < still || m == 0.0) continue;
          const LatticeSpread& sp = stencil(c, i, j);
          // A cell first reached in a sub-step may ask for more than its mass (a field that changes
          // that fast over a cell): it then moves all of it.
          const double total = per * (sp.weight[0] + sp.weight[1] + sp.weight[2]);
          const double scale = total > 1.0 ? 1.0 / total : 1.0;
          for (int k = 0; k < 3; ++k) {
            const double half = 0.5 * scale * per * sp.weight[k] * m;
            if (half == 0.0) continue;
            const auto [ex, ey] = sp.direction[k];
            scratch[c] -= 2.0 * half;
            deposit(scratch, stranded, outside, c, i + ex, j + ey, half, AtCoast::reflect);
            deposit(scratch, stranded, outside, c, i - ex, j - ey, half, AtCoast::reflect);
          }
        }
      mass.swap(scratch);
    }
  }

  Grid grid_;
  std::vector<int> nodes_x_, nodes_y_;
  std::vector<AxisWeight> wx_, wy_;
  std::shared_ptr<const std::vector<std::uint8_t>> land_;
  std::vector<Interval> intervals_;
};

}  // namespace

namespace {

//! The leeway of one interval at a lattice node: the branch's mean velocity [m/s] and its response
//! to the object's errors, {e_dw, e_cw} (x, y each) [m/s per unit error] (LeewayResponse).
struct NodeLeeway {
  std::array<double, 2> velocity{0.0, 0.0};
  std::array<double, 4> response{0.0, 0.0, 0.0, 0.0};
};
using BranchNodes = std::array<std::vector<NodeLeeway>, 2>;

//! Where a continuous cell coordinate lies on a lattice axis (clamped to its ends).
AxisWeight on_axis(const std::vector<int>& nodes, double c) {
  if (nodes.size() == 1) return {0, 0.0};
  c = std::clamp(c, static_cast<double>(nodes.front()), static_cast<double>(nodes.back()));
  std::size_t a = static_cast<std::size_t>(std::upper_bound(nodes.begin(), nodes.end(), c) - nodes.begin());
  a = std::clamp<std::size_t>(a, 1, nodes.size() - 1) - 1;
  return {static_cast<int>(a), (c - nodes[a]) / (nodes[a + 1] - nodes[a])};
}

}  // namespace

//! ∫ E dt [m per unit error] of each node, per branch: {dw x, dw y, cw x, cw y}.
struct LeewayDrift::Accumulated {
  std::array<std::vector<std::array<double, 4>>, 2> branch;
};

struct LeewayDrift::Samplers {
  Grid grid;
  std::vector<int> nodes_x, nodes_y;
  std::unique_ptr<FieldSampler> wind, current;
  std::shared_ptr<const std::vector<std::uint8_t>> land;
  //! accumulated[k]: ∫ E dt from the drift's start to t0 + k Δ along the mean path that reaches each
  //! node then, per branch (worked out interval after interval as transitions ask for them).
  mutable std::mutex mutex;
  mutable std::vector<std::shared_ptr<const Accumulated>> accumulated;
};

void LeewayDriftParameters::validate() const {
  leeway.validate();
  if (!std::isfinite(drift_start))
    throw ParameterError("LeewayDriftParameters.drift_start", "must be finite [s]");
  if (error_start && !(std::isfinite(*error_start) && *error_start >= drift_start))
    throw ParameterError("LeewayDriftParameters.error_start",
                         "must be finite and at or after drift_start [s]");
  detail::require_in(prediction_interval, "LeewayDriftParameters.prediction_interval", kMinPredictionInterval,
                     true, kMaxPredictionInterval, true, "s");
}

LeewayDrift::LeewayDrift(LeewayDriftParameters parameters, std::shared_ptr<const VectorField> wind,
                         std::shared_ptr<const VectorField> current, std::shared_ptr<const Area> land)
    : parameters_(std::move(parameters)),
      class_(nullptr),
      wind_(std::move(wind)),
      current_(std::move(current)),
      land_(std::move(land)) {
  parameters_.validate();
  if (!wind_) throw std::invalid_argument("LeewayDrift: a wind field is needed");
  class_ = &parameters_.leeway.leeway_class();
}

std::string LeewayDrift::name() const { return "leeway"; }

std::unique_ptr<MotionModel> LeewayDrift::clone() const {
  return std::make_unique<LeewayDrift>(parameters_, wind_, current_, land_);
}

LeewayDrift::LocalDrift LeewayDrift::local_drift(LeewayBranch branch, double x, double y, double t) const {
  const std::array<double, 2> wind = wind_->value(x, y, t);
  std::array<double, 2> current{0.0, 0.0};
  if (current_) current = current_->value(x, y, t);
  LocalDrift d;
  const auto leeway = mean_leeway_velocity(*class_, branch, wind);
  d.velocity = {current[0] + leeway[0], current[1] + leeway[1]};
  d.covariance = leeway_velocity_covariance(*class_, branch, wind);
  return d;
}

std::shared_ptr<const LeewayDrift::Samplers> LeewayDrift::samplers(const Grid& grid) const {
  {
    std::lock_guard lock(kept_mutex_);
    if (kept_ && kept_->grid.nx == grid.nx && kept_->grid.ny == grid.ny &&
        kept_->grid.cell_size == grid.cell_size && kept_->grid.x_min == grid.x_min &&
        kept_->grid.y_min == grid.y_min)
      return kept_;
  }
  auto s = std::make_shared<Samplers>();
  s->grid = grid;
  const int step =
      std::max(1, static_cast<int>(std::floor(LeewayDriftParameters::kFieldSampleSpacing / grid.cell_size)));
  s->nodes_x = lattice_axis(grid.nx, step);
  s->nodes_y = lattice_axis(grid.ny, step);
  std::vector<std::array<double, 2>> points;
  points.reserve(s->nodes_x.size() * s->nodes_y.size());
  for (int j : s->nodes_y)
    for (int i : s->nodes_x) points.push_back({grid.center_x(i), grid.center_y(j)});
  s->wind = wind_->sampler(points);
  if (current_) s->current = current_->sampler(points);
  if (land_ && !land_->empty())
    s->land = std::make_shared<const std::vector<std::uint8_t>>(land_->cell_mask(grid));
  std::lock_guard lock(kept_mutex_);
  kept_ = s;
  return s;
}

namespace {

BranchNodes node_leeway(const LeewayClass& c, const FieldSampler& wind_sampler,
                        const FieldSampler* current_sampler, double t) {
  const std::size_t n = wind_sampler.size();
  std::vector<std::array<double, 2>> wind(n), current(n, {0.0, 0.0});
  wind_sampler.sample(t, wind);
  if (current_sampler) current_sampler->sample(t, current);
  const LeewayErrorMoments errors = leeway_error_moments(c);
  BranchNodes out;
  for (int b = 0; b < 2; ++b) {
    const LeewayBranch branch = b == LeewayDrift::kRight ? LeewayBranch::right : LeewayBranch::left;
    auto& nodes = out[static_cast<std::size_t>(b)];
    nodes.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
      const LeewayResponse r = leeway_response(c, branch, wind[p]);
      const auto& e = r.per_downwind_error;
      const auto& x = r.per_crosswind_error;
      nodes[p].velocity = {current[p][0] + r.nominal[0] + errors.downwind_mean * e[0],
                           current[p][1] + r.nominal[1] + errors.downwind_mean * e[1]};
      nodes[p].response = {e[0], e[1], x[0], x[1]};
    }
  }
  return out;
}

}  // namespace

std::shared_ptr<const LeewayDrift::Accumulated> LeewayDrift::accumulated_response(const Samplers& s,
                                                                                  long long k) const {
  std::lock_guard lock(s.mutex);
  const std::size_t n = s.nodes_x.size() * s.nodes_y.size();
  if (s.accumulated.empty()) {
    auto zero = std::make_shared<Accumulated>();
    for (auto& branch : zero->branch) branch.assign(n, {0.0, 0.0, 0.0, 0.0});
    s.accumulated.push_back(std::move(zero));
  }
  const double span = parameters_.prediction_interval;
  const double inv_cell = 1.0 / s.grid.cell_size;
  const std::size_t mx = s.nodes_x.size();
  while (static_cast<long long>(s.accumulated.size()) <= k) {
    const long long j = static_cast<long long>(s.accumulated.size()) - 1;
    const Accumulated& before = *s.accumulated.back();
    const BranchNodes leeway = node_leeway(*class_, *s.wind, s.current.get(),
                                           parameters_.drift_start + (static_cast<double>(j) + 0.5) * span);
    const double counted = error_share(j);  // of the interval, after the errors' start
    auto next = std::make_shared<Accumulated>();
    for (std::size_t b = 0; b < 2; ++b) {
      auto& out = next->branch[b];
      out.resize(n);
      for (std::size_t q = 0; q < s.nodes_y.size(); ++q)
        for (std::size_t p = 0; p < mx; ++p) {
          const std::size_t node = q * mx + p;
          const NodeLeeway& here = leeway[b][node];
          // What reaches the node came from where the mean velocity leads back to (semi-Lagrangian).
          const AxisWeight ax = on_axis(s.nodes_x, s.nodes_x[p] - here.velocity[0] * span * inv_cell);
          const AxisWeight ay = on_axis(s.nodes_y, s.nodes_y[q] - here.velocity[1] * span * inv_cell);
          const std::size_t i1 = std::min<std::size_t>(static_cast<std::size_t>(ax.node) + 1, mx - 1);
          const std::size_t j1 =
              std::min<std::size_t>(static_cast<std::size_t>(ay.node) + 1, s.nodes_y.size() - 1);
          const auto& m = before.branch[b];
          const auto& m00 = m[static_cast<std::size_t>(ay.node) * mx + static_cast<std::size_t>(ax.node)];
          const auto& m10 = m[static_cast<std::size_t>(ay.node) * mx + i1];
          const auto& m01 = m[j1 * mx + static_cast<std::size_t>(ax.node)];
          const auto& m11 = m[j1 * mx + i1];
          const double fx = ax.fraction, fy = ay.fraction;
          for (std::size_t c = 0; c < 4; ++c)
            out[node][c] = (1 - fy) * ((1 - fx) * m00[c] + fx * m10[c]) +
                           fy * ((1 - fx) * m01[c] + fx * m11[c]) + here.response[c] * span * counted;
        }
    }
    s.accumulated.push_back(std::move(next));
  }
  return s.accumulated[static_cast<std::size_t>(k)];
}

double LeewayDrift::error_share(long long k) const {
  const double span = parameters_.prediction_interval;
  if (!parameters_.error_start) return 1.0;
  const double end = parameters_.drift_start + (static_cast<double>(k) + 1.0) * span;
  return std::clamp((end - *parameters_.error_start) / span, 0.0, 1.0);
}

Transition LeewayDrift::transition(const Grid& grid, double t, double dt) const {
  const double span = parameters_.prediction_interval;
  const double t0 = parameters_.drift_start;
  const double eps = 1e-9 * std::max(dt, 1.0);
  // Intervals k >= 0 whose midpoint t0 + (k + 1/2) Δ lies in (t, t + dt].
  const double first = std::max(0.0, std::floor((t + eps - t0) / span - 0.5) + 1.0);
  if (!(t0 + (first + 0.5) * span <= t + dt + eps)) return {};
  const auto s = samplers(grid);
  const std::size_t nodes = s->nodes_x.size() * s->nodes_y.size();
  const double inv_cell = 1.0 / grid.cell_size;
  const double var = leeway_error_moments(*class_).downwind_variance;
  std::vector<Interval> intervals;
  for (double k = first; t0 + (k + 0.5) * span <= t + dt + eps; k += 1.0) {
    const double mid = t0 + (k + 0.5) * span;
    const BranchNodes leeway = node_leeway(*class_, *s->wind, s->current.get(), mid);
    const auto accumulated = accumulated_response(*s, static_cast<long long>(k));
    Interval interval;
    interval.jibe = jibe_probability(parameters_.leeway.jibing_rate, span);
    for (std::size_t b = 0; b < 2; ++b) {
      auto& out = interval.nodes[b];
      out.resize(nodes);
      for (std::size_t p = 0; p < nodes; ++p) {
        const auto& v = leeway[b][p].velocity;
        const auto& e = leeway[b][p].response;      // e_dw = (e[0], e[1]), e_cw = (e[2], e[3])
        const auto& m = accumulated->branch[b][p];  // ∫ E dt so far, the same layout
        // The error displacement's covariance grows from M Cz Mᵀ to (M + E Δ) Cz (M + E Δ)ᵀ,
        // Cz = diag(Var z_dw, 1): by Δ (E Cz Mᵀ + M Cz Eᵀ) + Δ² E Cz Eᵀ. In a steady wind M = a E and
        // this is (2 a Δ + Δ²) E Cz Eᵀ; where the wind has turned, M remembers the old direction.
        // Only the part of the interval after error_start counts (all of it but with a distress window).
        const double counted = span * error_share(static_cast<long long>(k));
        const auto grow = [&](int r, int c) {
          const double cross =
              var * (e[r] * m[c] + m[r] * e[c]) + (e[2 + r] * m[2 + c] + m[2 + r] * e[2 + c]);
          const double own = var * e[r] * e[c] + e[2 + r] * e[2 + c];
          return (counted * cross + counted * counted * own) * inv_cell * inv_cell;
        };
        out[p].move = {v[0] * span * inv_cell, v[1] * span * inv_cell};
        out[p].spread = {grow(0, 0), grow(0, 1), grow(1, 1)};
      }
    }
    intervals.push_back(std::move(interval));
  }
  Transition step;
  step.varying =
      std::make_shared<const LeewayStep>(grid, s->nodes_x, s->nodes_y, s->land, std::move(intervals));
  return step;
}

void LeewayDrift::start_target(SimulatedTarget& target, std::mt19937_64& rng) const {
  const LeewayObject object = sample_leeway_object(*class_, rng);
  target.layer = object.branch == LeewayBranch::right ? kRight : kLeft;
  target.traits = {object.downwind_error, object.crosswind_error};
}

void LeewayDrift::move_target(SimulatedTarget& target, double t, double dt, std::mt19937_64& rng) const {
  if (target.layer == kStranded) return;
  const double from = std::max(t, parameters_.drift_start);
  const double span = t + dt - from;
  if (!(span > 0.0)) return;
  const double mid = from + 0.5 * span;
  auto& p = target.position;
  LeewayObject object{target.layer == kRight ? LeewayBranch::right : LeewayBranch::left, target.traits[0],
                      target.traits[1]};
  const auto leeway = object.velocity(*class_, wind_->value(p[0], p[1], mid));
  std::array<double, 2> current{0.0, 0.0};
  if (current_) current = current_->value(p[0], p[1], mid);
  const std::array<double, 2> next{p[0] + (leeway[0] + current[0]) * span,
                                   p[1] + (leeway[1] + current[1]) * span};
  if (land_ && land_->contains(next)) {
    target.layer = kStranded;
    return;
  }
  p = next;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (object.step_branch(jibe_probability(parameters_.leeway.jibing_rate, span), uniform(rng)))
    target.layer = object.branch == LeewayBranch::right ? kRight : kLeft;
}

LatticeSpread selling_decomposition(std::array<double, 3> covariance) {
  // Plain names, not a structured binding: clang 14 does not let a lambda capture one.
  double xx = covariance[0], xy = covariance[1], yy = covariance[2];
  const double trace = xx + yy;
  LatticeSpread out;
  if (!(trace > 0.0)) return out;
  // Keep the narrowest axis at kLeastSpreadShare of the trace or more: the smaller eigenvalue of a
  // PSD matrix raised by adding the missing amount along the identity (it then has at least that).
  const double half_gap = std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
  const double smallest = 0.5 * trace - half_gap;
  const double least = kLeastSpreadShare * trace;
  if (smallest < least) {
    xx += least - smallest;
    yy += least - smallest;
  }
  const auto dot = [&](std::array<int, 2> a, std::array<int, 2> b) {
    return a[0] * (xx * b[0] + xy * b[1]) + a[1] * (xy * b[0] + yy * b[1]);
  };
  // Selling's algorithm: from the superbase (1, 0), (0, 1), (−1, −1), flip any pair that is not
  // obtuse for the covariance until all three are (it ends for a positive definite one).
  std::array<std::array<int, 2>, 3> v{{{1, 0}, {0, 1}, {-1, -1}}};
  for (int iteration = 0; iteration < 64; ++iteration) {
    bool obtuse = true;
    for (int a = 0; a < 3 && obtuse; ++a)
      for (int b = a + 1; b < 3; ++b)
        if (dot(v[a], v[b]) > 1e-14 * trace) {
          const int c = 3 - a - b;
          const std::array<int, 2> va = v[a], vb = v[b];
          v[a] = {-va[0], -va[1]};
          v[c] = {va[0] - vb[0], va[1] - vb[1]};
          obtuse = false;
          break;
        }
    if (obtuse) break;
  }
  // covariance = Σ_k −<v_i, D v_j> e_k e_kᵀ, e_k perpendicular to v_k, {i, j, k} = {0, 1, 2}.
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    out.weight[k] = std::max(0.0, -dot(v[a], v[b]));
    out.direction[k] = {-v[k][1], v[k][0]};
  }
  return out;
}

}  // namespace castaway
