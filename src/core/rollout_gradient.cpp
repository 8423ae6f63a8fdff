#include "castaway/core/rollout_gradient.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace castaway {

namespace {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
// Built twice, for AVX2 and for the baseline, chosen when the program loads (an ifunc: not under the
// sanitizers, whose runtimes are not ready when the resolvers run), as convolution.cpp's rows. No
// FMA: each multiply and add rounds as on the baseline, so the gradient has the same bits on every
// machine.
#define CASTAWAY_RUN_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CASTAWAY_RUN_CLONES
#endif

//! Where one run of cells is recorded: its cells' fields, one array each.
struct RunFields {
  float* detection;
  float* before;
  float* dp_dx;
  float* dp_dy;
};

//! The forward pass over one run of `count` cells of a window row (columns i0 …, their
//! likelihoods `pd`, their undetected masses `mass`, the row dy = cell − sensor [m]): records each
//! cell's P, mass before the scan and ∂P/∂(sensor x, y), removes its detected mass, and returns
//! `detected` plus that mass, added cell after cell (the bits of a cell-by-cell loop). `scratch`
//! holds 3 × count doubles.
CASTAWAY_RUN_CLONES double record_run(const Grid& g, const DetectionTable& table, int i0, int count,
                                      double sensor_x, double dy, const double* __restrict pd,
                                      double* __restrict mass, double* __restrict scratch, RunFields out,
                                      double detected) {
  double* __restrict const dxs = scratch;
  double* __restrict const slopes = scratch + count;
  double* __restrict const removed = scratch + 2 * count;
  // P(r²) with r² = dx² + dy², dx = cell − sensor: ∂r²/∂x_sensor = −2 dx.
  for (int q = 0; q < count; ++q) {
    const double dx = g.center_x(i0 + q) - sensor_x;
    dxs[q] = dx;
    removed[q] = dx * dx + dy * dy;
  }
  table.detection_slopes_sq(removed, count, slopes);
  float* __restrict const detection = out.detection;
  float* __restrict const before = out.before;
  float* __restrict const dp_dx = out.dp_dx;
  float* __restrict const dp_dy = out.dp_dy;
  for (int q = 0; q < count; ++q) {
    const double m = mass[q];
    const double d = m * pd[q];
    detection[q] = static_cast<float>(pd[q]);
    before[q] = static_cast<float>(m);
    dp_dx[q] = static_cast<float>(-2.0 * dxs[q] * slopes[q]);
    dp_dy[q] = static_cast<float>(-2.0 * dy * slopes[q]);
    removed[q] = d;
    mass[q] = m - d;
  }
  for (int q = 0; q < count; ++q) detected += removed[q];
  return detected;
}

}  // namespace

double sinc_derivative(double a) {
  // Below 1e-2 the series' first omitted term, a⁷/45360, is below 1e-18 of the value; above it
  // the cancellation of a cos a − sin a ≈ −a³/3 costs at most ~1e-12 of it.
  if (std::abs(a) < 1e-2) {
    const double a2 = a * a;
    return -a / 3.0 * (1.0 - a2 / 10.0 * (1.0 - a2 / 28.0));
  }
  return (a * std::cos(a) - std::sin(a)) / (a * a);
}

AdvanceJacobian advance_jacobian(double heading, double turn_rate, double speed, double dt) {
  // advance(): chord L = V dt sinc(u dt/2) along φ = θ + u dt/2.
  const double half_turn = 0.5 * turn_rate * dt;
  const double chord = speed * dt * sinc(half_turn);
  const double dchord = speed * dt * 0.5 * dt * sinc_derivative(half_turn);
  const double phi = heading + half_turn;
  const double c = std::cos(phi), s = std::sin(phi);
  AdvanceJacobian j;
  j.dx_dheading = -chord * s;
  j.dy_dheading = chord * c;
  j.dx_dturn = dchord * c - chord * s * 0.5 * dt;
  j.dy_dturn = dchord * s + chord * c * 0.5 * dt;
  return j;
}

StaticRolloutGradient::StaticRolloutGradient(const Belief& belief, std::vector<RolloutSearcher> team,
                                             double time, double dt)
    : belief_(belief),
      team_(std::move(team)),
      time_(time),
      dt_(dt),
      total_(belief.total_mass()),
      mass_(belief.cell_mass().begin(), belief.cell_mass().end()),
      adjoint_(belief.grid().cell_count(), 0.0),
      pose_gradient_(team_.size()) {
  for (const auto& s : team_)
    if (s.detection == nullptr) throw std::invalid_argument("rollout: a searcher without a detection table");
  if (belief.grid().cell_count() > std::size_t{0xFFFFFFFF})
    throw std::invalid_argument("rollout gradient: more than 2^32 cells");
}

RolloutOutcome StaticRolloutGradient::evaluate(std::span<const std::span<const double>> controls,
                                               Objective objective) {
  if (controls.size() != team_.size())
    throw std::invalid_argument("rollout gradient: " + std::to_string(controls.size()) +
                                " control sequences for " + std::to_string(team_.size()) + " searchers");
  const std::size_t steps = controls.empty() ? 0 : controls.front().size();
  for (const auto& c : controls)
    if (c.size() != steps)
      throw std::invalid_argument("rollout gradient: the searchers' control sequences differ in length");
  const Grid& g = belief_.grid();
  const double inv_total = total_ > 0.0 ? 1.0 / total_ : 0.0;
  cell_count_ = 0;
  runs_.clear();
  scans_.clear();
  RolloutOutcome out;
  double undetected = 1.0;
  for (std::size_t s = 0; s < team_.size(); ++s) {
    pose_gradient_[s].assign(steps, PoseGradient{});
    if (s == 0) out.end_pose = team_[s].start;
  }
  // The forward pass, scan for scan as rollout() makes them.
  std::vector<Pose>& poses = poses_;
  poses.clear();
  for (const auto& s : team_) poses.push_back(s.start);
  for (std::size_t n = 0; n < steps; ++n) {
    out.expected_undetected_time += undetected * dt_;
    // J_P counts every detection once; J_T = −dt Σ_{i<N} Q_i gains dt for every later step that
    // the detection leaves undetected mass out of.
    const double weight =
        (objective == Objective::detection_probability ? 1.0 : dt_ * static_cast<double>(steps - 1 - n)) *
        inv_total;
    const double t = time_ + static_cast<double>(n) * dt_;
    double p = 0.0;
    for (std::size_t s = 0; s < team_.size(); ++s) {
      if (!flies_during(team_[s].launch_time, team_[s].endurance, t, dt_)) continue;
      const DetectionTable& table = *team_[s].detection;
      Pose& pose = poses[s];
      pose = advance(pose, controls[s][n], team_[s].speed, dt_);
      const std::size_t begin = cell_count_, first_run = runs_.size();
      std::size_t row = 0;
      double dy = 0.0;
      table.for_each_run_in_window(
          g, pose.x, pose.y,
          [&](int j, int, int) {
            row = g.index(0, j);
            dy = g.center_y(j) - pose.y;
          },
          [&](std::size_t first, int count, const double* pd) {
            const std::size_t at = cell_count_;
            reserve_cells(at + static_cast<std::size_t>(count));
            if (scratch_.size() < 3 * static_cast<std::size_t>(count))
              scratch_.resize(3 * static_cast<std::size_t>(count));
            runs_.push_back({static_cast<std::uint32_t>(first), count});
            p = record_run(g, table, static_cast<int>(first - row), count, pose.x, dy, pd,
                           mass_.data() + first, scratch_.data(),
                           {cell_detection_.data() + at, cell_mass_.data() + at, cell_dp_dx_.data() + at,
                            cell_dp_dy_.data() + at},
                           p);
            cell_count_ = at + static_cast<std::size_t>(count);
          });
      scans_.push_back({s, n, begin, first_run, runs_.size(), weight});
    }
    p *= inv_total;
    out.detection_probability += p;
    undetected -= p;
  }
  if (!poses.empty()) out.end_pose = poses.front();
  // The reverse pass; then the mass and the adjoint are restored where the windows touched them.
  for (auto scan = scans_.rbegin(); scan != scans_.rend(); ++scan) {
    PoseGradient grad;
    const double w = scan->weight;
    std::size_t k = scan->begin;
    for (std::size_t r = scan->first_run; r < scan->end_run; ++r) {
      double* const adjoint = adjoint_.data() + runs_[r].first;
      for (int q = 0; q < runs_[r].count; ++q, ++k) {
        double& lambda = adjoint[q];
        const double dj_dp = cell_mass_[k] * (w - lambda);
        grad.x += dj_dp * cell_dp_dx_[k];
        grad.y += dj_dp * cell_dp_dy_[k];
        lambda += cell_detection_[k] * (w - lambda);
      }
    }
    PoseGradient& pg = pose_gradient_[scan->searcher][scan->step];
    pg.x += grad.x;
    pg.y += grad.y;
  }
  // Whole copies: the windows of a plan touch each cell several times, the grid once.
  std::copy(belief_.cell_mass().begin(), belief_.cell_mass().end(), mass_.begin());
  std::fill(adjoint_.begin(), adjoint_.end(), 0.0);
  return out;
}

void StaticRolloutGradient::reserve_cells(std::size_t count) {
  if (count <= cell_detection_.size()) return;
  // Grown geometrically and never shrunk: after the first plans, a rollout writes into place.
  const std::size_t size = std::max(count, 2 * cell_detection_.size());
  cell_detection_.resize(size);
  cell_mass_.resize(size);
  cell_dp_dx_.resize(size);
  cell_dp_dy_.resize(size);
}

void StaticRolloutGradient::turn_rate_gradient(std::size_t s, std::span<const double> turn_rates,
                                               std::span<double> gradient) {
  const RolloutSearcher& searcher = team_[s];
  const std::span<const PoseGradient> pg = pose_gradient_[s];
  const std::size_t steps = std::min(turn_rates.size(), pg.size());
  // The headings before each step, forward; then the adjoint (X, Y, Θ) of the pose, backward:
  // pose n depends on u_n directly and on every earlier turn rate through the heading.
  double heading = searcher.start.heading;
  double x = 0.0, y = 0.0, theta = 0.0;
  // Stored in `gradient` on the way forward (each entry is read once, before it is overwritten).
  for (std::size_t n = 0; n < steps; ++n) {
    gradient[n] = heading;
    if (flies_during(searcher.launch_time, searcher.endurance, time_ + static_cast<double>(n) * dt_, dt_))
      heading = std::remainder(heading + turn_rates[n] * dt_, 2.0 * std::numbers::pi);
  }
  for (std::size_t n = steps; n-- > 0;) {
    x += pg[n].x;
    y += pg[n].y;
    const double before = gradient[n];
    if (!flies_during(searcher.launch_time, searcher.endurance, time_ + static_cast<double>(n) * dt_, dt_)) {
      gradient[n] = 0.0;
      continue;
    }
    const AdvanceJacobian jac = advance_jacobian(before, turn_rates[n], searcher.speed, dt_);
    gradient[n] = x * jac.dx_dturn + y * jac.dy_dturn + theta * dt_;
    theta += x * jac.dx_dheading + y * jac.dy_dheading;
  }
  for (std::size_t n = steps; n < gradient.size(); ++n) gradient[n] = 0.0;
}

}  // namespace castaway
