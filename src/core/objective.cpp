#include "castaway/core/objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "castaway/core/parameter_error.hpp"

namespace castaway {

std::string to_string(Objective objective) {
  return objective == Objective::detection_probability ? "detection_probability" : "mean_time_to_detection";
}

// Named, not anonymous: RolloutEngine::State holds RowSpans, and a unity build would otherwise
// give a class with linkage a member of a type without (-Wsubobject-linkage).
namespace rollout_rows {

//! The columns i0 … i1 of one row; empty when i1 < i0.
struct RowSpan {
  int i0 = 0, i1 = -1;
  [[nodiscard]] bool empty() const { return i1 < i0; }
  void include(int a, int b) {
    if (empty()) {
      i0 = a;
      i1 = b;
    } else {
      i0 = std::min(i0, a);
      i1 = std::max(i1, b);
    }
  }
};

}  // namespace rollout_rows
using rollout_rows::RowSpan;

namespace {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
// Built for AVX2 and for the baseline, chosen when the program loads (an ifunc: not under the
// sanitizers, whose runtimes are not ready when the resolvers run). No FMA: the same bits on
// every machine.
#define CASTAWAY_SPREAD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CASTAWAY_SPREAD_CLONES
#endif

//! dst[i] = ((t_0 + t_1) + t_2) for i = i0 … i1 (inner cells: i − 1 and i + 1 in the row), t_r =
//! w_r[0] src_r[i + 1] + w_r[1] src_r[i] + w_r[2] src_r[i − 1].
CASTAWAY_SPREAD_CLONES void spread_row_three_by_three(double* __restrict dst, const double* const src[3],
                                                      const double* const w[3], int i0, int i1) {
  const double *a0 = src[0], *a1 = src[1], *a2 = src[2];
  const double e0 = w[0][0], h0 = w[0][1], v0 = w[0][2];
  const double e1 = w[1][0], h1 = w[1][1], v1 = w[1][2];
  const double e2 = w[2][0], h2 = w[2][1], v2 = w[2][2];
  for (int i = i0; i <= i1; ++i)
    dst[i] =
        ((e0 * a0[i + 1] + h0 * a0[i] + v0 * a0[i - 1]) + (e1 * a1[i + 1] + h1 * a1[i] + v1 * a1[i - 1])) +
        (e2 * a2[i + 1] + h2 * a2[i] + v2 * a2[i - 1]);
}

//! The number of steps every sequence of `controls` has; throws unless there is one per searcher
//! and they are of one length.
std::size_t common_length(std::span<const std::span<const double>> controls, std::size_t team) {
  if (controls.size() != team)
    throw std::invalid_argument("rollout: " + std::to_string(controls.size()) + " control sequences for " +
                                std::to_string(team) + " searchers");
  const std::size_t n = controls.empty() ? 0 : controls.front().size();
  for (const auto& c : controls)
    if (c.size() != n)
      throw std::invalid_argument("rollout: the searchers' control sequences differ in length");
  return n;
}

}  // namespace

RolloutOutcome rollout(const Belief& belief, const MotionModel& motion, std::span<const RolloutSearcher> team,
                       std::span<const std::span<const double>> controls, double time, double dt,
                       RolloutWorkspace& workspace) {
  const std::size_t steps = common_length(controls, team.size());
  // The copy is held unnormalised: after each scan it is the joint mass "target here and not yet
  // detected", so the mass a scan removes is exactly p_i (relative to Q_k), Eq. (8).
  Belief& b = workspace.scratch;
  b = belief;
  const double total = b.total_mass();
  const double inv_total = total > 0.0 ? 1.0 / total : 0.0;
  RolloutOutcome out;
  double undetected = 1.0;  // Q_i / Q_k
  std::vector<Pose>& poses = workspace.poses;
  poses.clear();
  for (const auto& s : team) poses.push_back(s.start);
  for (std::size_t n = 0; n < steps; ++n) {
    out.expected_undetected_time += undetected * dt;
    if (!motion.is_stationary()) workspace.motion.predict(motion, b, time + static_cast<double>(n) * dt, dt);
    double p = 0.0;
    const double t = time + static_cast<double>(n) * dt;
    for (std::size_t s = 0; s < team.size(); ++s) {
      if (!flies_during(team[s].launch_time, team[s].endurance, t, dt)) continue;
      poses[s] = advance(poses[s], controls[s][n], team[s].speed, dt);
      p += team[s].detection->apply_no_detection(b.grid(), b.cell_mass(), poses[s].x, poses[s].y);
    }
    p *= inv_total;
    out.detection_probability += p;
    undetected -= p;
  }
  if (!poses.empty()) out.end_pose = poses.front();
  return out;
}

RolloutOutcome rollout(const Belief& belief, const MotionModel& motion, const DetectionTable& detection,
                       const VehicleParameters& vehicle, const Pose& start,
                       std::span<const double> turn_rates, double dt, RolloutWorkspace& workspace) {
  const RolloutSearcher one{&detection, vehicle.speed, start};
  const std::span<const double> controls[] = {turn_rates};
  if (motion.is_stationary() || !motion.is_uniform())
    return rollout(belief, motion, std::span(&one, 1), controls, 0.0, dt, workspace);
  RolloutEngine engine(belief, motion, {one}, 0.0, dt, static_cast<int>(turn_rates.size()), workspace.motion);
  return engine.evaluate(turn_rates);
}

struct RolloutEngine::State {
  const Belief& belief;
  const MotionModel& motion;
  std::vector<RolloutSearcher> team;
  double time;
  double dt;
  int horizon;
  double total;
  MotionWorkspace own_workspace;  // when the caller gave none
  MotionWorkspace& workspace;
  std::shared_ptr<const DisplacementKernel> kernel;  // the uniform kernel; null: no fast path
  // a_1 … a_N, each on its (moving) frame; read only, shared by the engines made from this one.
  std::shared_ptr<const std::vector<Belief>> predicted;
  std::vector<double> removed, spread;  // e_{n−1} and K e_{n−1}, zero outside their row spans
  std::vector<RowSpan> removed_rows, spread_rows;
  std::vector<std::span<const double>> first_steps;  // the controls cut to the horizon
  RolloutWorkspace scratch;
  // Of the candidate being evaluated: each step's poses (flown[n·team + s]: whether searcher s
  // scans at step n), and needed[n·ny + j], the columns of row j where K e_{n−1} must be right.
  std::vector<Pose> track;
  std::vector<char> flown;
  std::vector<RowSpan> needed;
  std::vector<double> zero_row;  // a row of zeros: the neighbour of a row without removed mass
  //! Per searcher: for the rows k = 0, 1, … away from the row nearest the sensor, the largest half
  //! width of its window there [cells], with a cell to spare (its centre is within half a cell
  //! of that row's, the window loops round on their own).
  std::vector<std::vector<double>> window_halves;

  State(const Belief& b, const MotionModel& m, std::vector<RolloutSearcher> t, double time0, double step,
        int steps, MotionWorkspace* given)
      : belief(b),
        motion(m),
        team(std::move(t)),
        time(time0),
        dt(step),
        horizon(steps),
        total(b.total_mass()),
        workspace(given != nullptr ? *given : own_workspace) {}

  void prepare(double kernel_threshold);
  void size_buffers();
  void plan_needed_cells(std::span<const std::span<const double>> controls, std::size_t steps);
  void spread_three_by_three(const RowSpan* need, int j0, int j1, int& s0, int& s1);
  RolloutOutcome evaluate_kernel(std::span<const std::span<const double>> controls, std::size_t steps);
};

void RolloutEngine::State::prepare(double kernel_threshold) {
  for (const auto& s : team)
    if (s.detection == nullptr) throw std::invalid_argument("rollout: a searcher without a detection table");
  if (motion.is_stationary() || !motion.is_uniform()) return;
  const Transition& step = workspace.transition(motion, belief.grid(), time, dt);
  if (!step.uniform_kernel()) return;
  kernel = step.kernel;
  if (kernel_threshold > 0.0)
    kernel = std::make_shared<const DisplacementKernel>(kernel->truncated(kernel_threshold));
  const std::int64_t cells =
      static_cast<std::int64_t>(std::max(0, horizon)) * static_cast<std::int64_t>(belief.grid().cell_count());
  if (cells > kMaxPredictedCells)
    throw ParameterError(
        "PiecewiseConstantOptions",
        "a rollout horizon of " + std::to_string(horizon) + " steps on a grid of " +
            std::to_string(belief.grid().cell_count()) + " cells keeps " + std::to_string(cells) +
            " predicted cells, more than " + std::to_string(kMaxPredictedCells) +
            ": shorten the horizon (parameters × steps_per_parameter) or coarsen the planning grid "
            "(planning_cell_factor)");
  auto beliefs = std::make_shared<std::vector<Belief>>();
  beliefs->reserve(horizon);
  Belief a = belief;
  for (int n = 0; n < horizon; ++n) {
    workspace.predict(motion, a, time + n * dt, dt);
    beliefs->push_back(a);
  }
  predicted = std::move(beliefs);
  for (const auto& s : team) {
    const double r = s.detection->window_radius() / belief.grid().cell_size;
    std::vector<double>& halves = window_halves.emplace_back();
    for (int k = 0; k <= static_cast<int>(std::ceil(r + 0.5)) + 1; ++k) {
      const double dy = std::max(0.0, k - 1.5);
      halves.push_back(std::sqrt(std::max(0.0, r * r - dy * dy)));
    }
  }
  size_buffers();
}

void RolloutEngine::State::size_buffers() {
  removed.assign(belief.grid().cell_count(), 0.0);
  spread.assign(belief.grid().cell_count(), 0.0);
  removed_rows.assign(belief.grid().ny, RowSpan{});
  spread_rows.assign(belief.grid().ny, RowSpan{});
}

RolloutEngine::RolloutEngine(const Belief& belief, const MotionModel& motion,
                             std::vector<RolloutSearcher> team, double time, double dt, int horizon,
                             MotionWorkspace& workspace, double kernel_threshold)
    : state_(std::make_unique<State>(belief, motion, std::move(team), time, dt, horizon, &workspace)) {
  state_->prepare(kernel_threshold);
}

RolloutEngine::RolloutEngine(const Belief& belief, const MotionModel& motion, const DetectionTable& detection,
                             const VehicleParameters& vehicle, const Pose& start, double dt, int horizon,
                             double kernel_threshold)
    : state_(std::make_unique<State>(belief, motion,
                                     std::vector{RolloutSearcher{&detection, vehicle.speed, start}}, 0.0, dt,
                                     horizon, nullptr)) {
  state_->prepare(kernel_threshold);
}

RolloutEngine::RolloutEngine(const RolloutEngine& prepared, MotionWorkspace& workspace) {
  const State& p = *prepared.state_;
  state_ = std::make_unique<State>(p.belief, p.motion, p.team, p.time, p.dt, p.horizon, &workspace);
  State& s = *state_;
  s.kernel = p.kernel;
  if (!s.kernel) return;
  s.predicted = p.predicted;
  s.window_halves = p.window_halves;
  s.size_buffers();
}

RolloutEngine::~RolloutEngine() = default;
RolloutEngine::RolloutEngine(RolloutEngine&&) noexcept = default;
RolloutEngine& RolloutEngine::operator=(RolloutEngine&&) noexcept = default;

int RolloutEngine::horizon() const { return state_->horizon; }

RolloutOutcome RolloutEngine::evaluate(std::span<const double> turn_rates) {
  const std::span<const double> controls[] = {turn_rates};
  return evaluate(controls);
}

RolloutOutcome RolloutEngine::evaluate(std::span<const std::span<const double>> controls) {
  State& s = *state_;
  const std::size_t steps = std::min<std::size_t>(common_length(controls, s.team.size()), s.horizon);
  if (s.kernel) return s.evaluate_kernel(controls, steps);
  s.first_steps.assign(controls.begin(), controls.end());
  for (auto& c : s.first_steps) c = c.first(steps);
  return rollout(s.belief, s.motion, s.team, s.first_steps, s.time, s.dt, s.scratch);
}

void RolloutEngine::State::plan_needed_cells(std::span<const std::span<const double>> controls,
                                             std::size_t steps) {
  // The candidate's poses are known before its first scan, so are the cells its scans will read:
  // a_n − K e_{n−1} in the windows of step n, and K e_{n−1} (which becomes e_n outside them) only
  // where a later window reads it through the kernel. Backwards from the last step: K e_{n−1} is
  // needed on W_n ∪ E_n, where E_n, the cells of e_n read later, is empty at the last step and
  // E_{n−1} = (W_n ∪ E_n) grown by the kernel's radii. The removed mass behind the searchers
  // (most of the band their paths sweep) then spreads no further: p_n is the same sum of the same
  // terms, only the cells no later scan reads are left out.
  const Grid& g0 = belief.grid();
  const int nx = g0.nx, ny = g0.ny, rx = kernel->radius_x(), ry = kernel->radius_y();
  const std::size_t m = team.size();
  track.resize(steps * m);
  flown.resize(steps * m);
  std::vector<Pose>& poses = scratch.poses;
  poses.clear();
  for (const auto& searcher : team) poses.push_back(searcher.start);
  for (std::size_t n = 0; n < steps; ++n) {
    const double t = time + static_cast<double>(n) * dt;
    for (std::size_t s = 0; s < m; ++s) {
      const bool flies = flies_during(team[s].launch_time, team[s].endurance, t, dt);
      if (flies) poses[s] = advance(poses[s], controls[s][n], team[s].speed, dt);
      track[n * m + s] = poses[s];
      flown[n * m + s] = flies ? 1 : 0;
    }
  }
  // Empty spans as [kFar, −kFar]: the union of spans is then a min and a max, without branches.
  constexpr int kFar = 1 << 29;
  needed.resize(steps * static_cast<std::size_t>(ny));
  for (std::size_t n = steps; n-- > 0;) {
    RowSpan* need = &needed[n * static_cast<std::size_t>(ny)];
    if (n + 1 < steps) {  // E_n: what step n + 1 needs, grown by the kernel
      const RowSpan* later = &needed[(n + 1) * static_cast<std::size_t>(ny)];
      // Row jt needs what rows jt − ry … jt + ry need later, widened by rx (loops over whole rows,
      // which vectorise).
      std::copy_n(later, ny, need);
      for (int dj = 1; dj <= std::min(ry, ny - 1); ++dj) {
        for (int jt = 0; jt + dj < ny; ++jt) {
          need[jt].i0 = std::min(need[jt].i0, later[jt + dj].i0);
          need[jt].i1 = std::max(need[jt].i1, later[jt + dj].i1);
        }
        for (int jt = dj; jt < ny; ++jt) {
          need[jt].i0 = std::min(need[jt].i0, later[jt - dj].i0);
          need[jt].i1 = std::max(need[jt].i1, later[jt - dj].i1);
        }
      }
      for (int jt = 0; jt < ny; ++jt) {
        const bool empty = need[jt].empty();
        const int i0 = std::max(0, need[jt].i0 - rx), i1 = std::min(nx - 1, need[jt].i1 + rx);
        need[jt] = {empty ? kFar : i0, empty ? -kFar : i1};
      }
    } else {
      std::fill_n(need, ny, RowSpan{kFar, -kFar});
    }
    // W_n: each window's cells (DetectionTable: those whose centres lie within its radius), from
    // the searcher's window profile (prepare), a superset of what the window loops visit.
    const Grid& g = (*predicted)[n].grid();
    const double inv_c = 1.0 / g.cell_size;
    for (std::size_t s = 0; s < m; ++s) {
      if (flown[n * m + s] == 0) continue;
      const Pose& pose = track[n * m + s];
      const double row = (pose.y - g.y_min) * inv_c - 0.5, col = (pose.x - g.x_min) * inv_c - 0.5;
      const std::vector<double>& halves = window_halves[s];
      const double reach = static_cast<double>(halves.size());
      if (!(row > -reach && row < ny - 1 + reach) || !(col > -2.0 * reach && col < nx - 1 + 2.0 * reach))
        continue;  // not finite, or no cell of the window on the grid
      const int centre = static_cast<int>(std::lround(row)), last = static_cast<int>(halves.size()) - 1;
      for (int j = std::max(0, centre - last); j <= std::min(ny - 1, centre + last); ++j) {
        const double half = halves[static_cast<std::size_t>(std::abs(j - centre))];
        const int c0 = static_cast<int>(std::ceil(col - half)) - 1,
                  c1 = static_cast<int>(std::floor(col + half)) + 1;
        if (c1 < 0 || c0 > nx - 1) continue;
        need[j].i0 = std::min(need[j].i0, std::max(0, c0));
        need[j].i1 = std::max(need[j].i1, std::min(nx - 1, c1));
      }
    }
  }
}

void RolloutEngine::State::spread_three_by_three(const RowSpan* need, int j0, int j1, int& s0, int& s1) {
  // spread = K e_{n−1} for the usual 3 × 3 planning kernel, one destination row at a time, each
  // cell written once: ((t_{j−1} + t_j) + t_{j+1}), t_r = w_e src_r[i + 1] + w_h src_r[i] +
  // w_w src_r[i − 1] with row r's weights. These are the bits of adding the source rows' terms one
  // row after another to a zero buffer: a source row is zero outside its span (it adds +0.0).
  const Grid& g0 = belief.grid();
  const DisplacementKernel& k = *kernel;
  const int nx = g0.nx, ny = g0.ny;
  zero_row.assign(static_cast<std::size_t>(nx), 0.0);
  // Row dj of the kernel moves mass from source row jt − dj to destination row jt.
  double w[3][3];
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) w[dj + 1][di + 1] = k.weight(di, dj);
  for (int jt = std::max(0, j0 - 1); jt <= std::min(ny - 1, j1 + 1); ++jt) {
    if (need[jt].empty()) continue;
    // The source rows jt − 1, jt, jt + 1, in the order the row-by-row spread adds them.
    const double* src[3];
    const double* wt[3];
    int lo = nx, hi = -1;
    for (int r = 0; r < 3; ++r) {
      const int j = jt - 1 + r;
      src[r] = zero_row.data();
      wt[r] = w[2 - r];
      if (j < 0 || j >= ny || j < j0 || j > j1 || removed_rows[j].empty()) continue;
      src[r] = &removed[g0.index(0, j)];
      lo = std::min(lo, removed_rows[j].i0 - 1);
      hi = std::max(hi, removed_rows[j].i1 + 1);
    }
    lo = std::max({0, lo, need[jt].i0});
    hi = std::min({nx - 1, hi, need[jt].i1});
    if (hi < lo) continue;
    spread_rows[jt].include(lo, hi);
    s0 = std::min(s0, jt);
    s1 = std::max(s1, jt);
    double* dst = &spread[g0.index(0, jt)];
    // wt[r] = {w_w, w_h, w_e}: weight(−1, ·) from the east neighbour, weight(1, ·) from the west.
    const auto term = [&](int r, int i) {
      const double* a = src[r];
      const double* c = wt[r];
      const double east = i + 1 < nx ? c[0] * a[i + 1] : 0.0;
      const double west = i > 0 ? c[2] * a[i - 1] : 0.0;
      if (i + 1 >= nx) return i > 0 ? c[1] * a[i] + west : c[1] * a[i];
      return i > 0 ? east + c[1] * a[i] + west : east + c[1] * a[i];
    };
    if (lo == 0) dst[0] = (term(0, 0) + term(1, 0)) + term(2, 0);
    spread_row_three_by_three(dst, src, wt, std::max(1, lo), std::min(nx - 2, hi));
    if (hi == nx - 1 && nx > 1) dst[nx - 1] = (term(0, nx - 1) + term(1, nx - 1)) + term(2, nx - 1);
  }
}

RolloutOutcome RolloutEngine::State::evaluate_kernel(std::span<const std::span<const double>> controls,
                                                     std::size_t steps) {
  const Grid& g0 = belief.grid();
  const DisplacementKernel& k = *kernel;
  const int nx = g0.nx, ny = g0.ny, rx = k.radius_x(), ry = k.radius_y();
  const double inv_total = total > 0.0 ? 1.0 / total : 0.0;
  RolloutOutcome out;
  double undetected = 1.0;
  plan_needed_cells(controls, steps);
  const std::size_t m = team.size();
  // removed (e_{n−1}) may be non-zero only within removed_rows[j] for rows j0 … j1; every row
  // span of spread is empty at the start of a step.
  int j0 = ny, j1 = -1;
  // Zeroes removed over row j's span and empties the span: the buffer stays zero outside spans.
  const auto clear_removed_row = [&](int j) {
    RowSpan& span = removed_rows[j];
    if (span.empty()) return;
    std::fill_n(&removed[g0.index(span.i0, j)], span.i1 - span.i0 + 1, 0.0);
    span = RowSpan{};
  };
  for (std::size_t n = 0; n < steps; ++n) {
    out.expected_undetected_time += undetected * dt;
    const Belief& a = (*predicted)[n];
    const Grid& g = a.grid();
    // spread = K e_{n−1}, clipped to the grid as the shared prediction is.
    // Only on the cells a scan reads, now or later (plan_needed_cells): elsewhere spread stays zero.
    const RowSpan* need = &needed[n * static_cast<std::size_t>(ny)];
    int s0 = ny, s1 = -1;
    if (rx == 1 && ry == 1 && j1 >= j0) {
      spread_three_by_three(need, j0, j1, s0, s1);
      for (int j = j0; j <= j1; ++j) clear_removed_row(j);  // e_{n−1} is consumed
    }
    for (int j = (rx == 1 && ry == 1) ? ny : j0; j <= j1; ++j) {
      RowSpan& src_span = removed_rows[j];
      if (src_span.empty()) continue;
      const double* src = &removed[g0.index(0, j)];
      for (int dj = -ry; dj <= ry; ++dj) {
        const int jt = j + dj;
        if (jt < 0 || jt >= ny || need[jt].empty()) continue;
        const int grown0 = std::max({0, src_span.i0 - rx, need[jt].i0});
        const int grown1 = std::min({nx - 1, src_span.i1 + rx, need[jt].i1});
        if (grown1 < grown0) continue;
        spread_rows[jt].include(grown0, grown1);
        s0 = std::min(s0, jt);
        s1 = std::max(s1, jt);
        double* dst = &spread[g0.index(0, jt)];
        if (rx == 1) {
          // One pass per row for the usual 3-wide planning kernel: dst[i] += Σ w(di) src[i − di],
          // reading src beyond its span, where it is zero, but never beyond its row.
          const double from_east = k.weight(-1, dj), here = k.weight(0, dj), from_west = k.weight(1, dj);
          const int lo = std::max(1, grown0), hi = std::min(nx - 2, grown1);
          if (grown0 == 0) dst[0] += (nx > 1 ? from_east * src[1] : 0.0) + here * src[0];
          for (int i = lo; i <= hi; ++i)
            dst[i] += from_east * src[i + 1] + here * src[i] + from_west * src[i - 1];
          if (grown1 == nx - 1 && nx > 1) dst[nx - 1] += here * src[nx - 1] + from_west * src[nx - 2];
          continue;
        }
        for (int di = -rx; di <= rx; ++di) {
          const double w = k.weight(di, dj);
          if (w == 0.0) continue;
          // Destination columns grown0 … grown1 from source columns i = destination − di.
          const int it0 = std::max({src_span.i0, -di, grown0 - di});
          const int it1 = std::min({src_span.i1, nx - 1 - di, grown1 - di});
          double* d = dst + di;
          for (int i = it0; i <= it1; ++i) d[i] += w * src[i];
        }
      }
      clear_removed_row(j);  // e_{n−1} is consumed
    }
    // The scans, one searcher after another: p_n = Σ P (a_n − c), c ← c + P (a_n − c), from
    // c = K e_{n−1}; what is left in c is e_n.
    double p = 0.0;
    const auto& am = a.cell_mass();
    for (std::size_t s = 0; s < m; ++s) {
      if (flown[n * m + s] == 0) continue;
      const Pose& pose = track[n * m + s];
      p += team[s].detection->apply_no_detection_difference(g, am, spread, pose.x, pose.y,
                                                            [&](int j, int i0, int i1) {
                                                              spread_rows[j].include(i0, i1);
                                                              s0 = std::min(s0, j);
                                                              s1 = std::max(s1, j);
                                                            });
    }
    // Outside the windows spread is K e_{n−1} unchanged: it becomes e_n.
    std::swap(removed, spread);
    std::swap(removed_rows, spread_rows);
    j0 = s0;
    j1 = s1;
    p *= inv_total;
    out.detection_probability += p;
    undetected -= p;
  }
  for (int j = j0; j <= j1; ++j) clear_removed_row(j);
  if (!scratch.poses.empty()) out.end_pose = scratch.poses.front();
  return out;
}

}  // namespace castaway
