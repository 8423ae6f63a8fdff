#include "castaway/core/objective.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace castaway {

std::string to_string(Objective objective) {
  return objective == Objective::detection_probability ? "detection_probability" : "mean_time_to_detection";
}

RolloutOutcome rollout(const Belief& belief, const MotionModel& motion, const DetectionTable& detection,
                       const VehicleParameters& vehicle, const Pose& start,
                       std::span<const double> turn_rates, double dt, RolloutWorkspace& workspace) {
  if (motion.is_stationary() || !motion.step_kernel(dt, belief.grid().cell_size)) {
    // The copy is held unnormalised: after each scan it is the joint mass "target here and not
    // yet detected", so the mass a scan removes is exactly p_i (relative to Q_k), Eq. (8).
    Belief& b = workspace.scratch;
    b = belief;
    const double total = b.total_mass();
    const double inv_total = total > 0.0 ? 1.0 / total : 0.0;
    RolloutOutcome out;
    double undetected = 1.0;  // Q_i / Q_k
    Pose pose = start;
    for (const double u : turn_rates) {
      out.expected_undetected_time += undetected * dt;
      pose = advance(pose, u, vehicle.speed, dt);
      if (!motion.is_stationary()) motion.predict(b, dt);
      const double p = detection.apply_no_detection(b.grid(), b.cell_mass(), pose.x, pose.y) * inv_total;
      out.detection_probability += p;
      undetected -= p;
    }
    out.end_pose = pose;
    return out;
  }
  RolloutEngine engine(belief, motion, detection, vehicle, start, dt, static_cast<int>(turn_rates.size()));
  return engine.evaluate(turn_rates);
}

RolloutEngine::RolloutEngine(const Belief& belief, const MotionModel& motion, const DetectionTable& detection,
                             const VehicleParameters& vehicle, const Pose& start, double dt, int horizon,
                             double kernel_threshold)
    : belief_(belief),
      motion_(motion),
      detection_(detection),
      vehicle_(vehicle),
      start_(start),
      dt_(dt),
      horizon_(horizon),
      total_(belief.total_mass()) {
  if (motion.is_stationary()) return;
  kernel_ = motion.step_kernel(dt, belief.grid().cell_size);
  if (!kernel_) return;
  if (kernel_threshold > 0.0) {
    planning_kernel_ = kernel_->truncated(kernel_threshold);
    kernel_ = &planning_kernel_;
  }
  const std::int64_t cells =
      static_cast<std::int64_t>(std::max(0, horizon)) * static_cast<std::int64_t>(belief.grid().cell_count());
  if (cells > kMaxPredictedCells)
    throw std::invalid_argument(
        "planner: a rollout horizon of " + std::to_string(horizon) + " steps on a grid of " +
        std::to_string(belief.grid().cell_count()) + " cells keeps " + std::to_string(cells) +
        " predicted cells, more than " + std::to_string(kMaxPredictedCells) +
        ": shorten the horizon (parameters × steps_per_parameter) or coarsen the planning grid "
        "(planning_cell_factor)");
  predicted_.reserve(horizon);
  Belief a = belief;
  for (int n = 0; n < horizon; ++n) {
    motion.predict(a, dt);
    predicted_.push_back(a);
  }
  removed_.assign(belief.grid().cell_count(), 0.0);
  spread_.assign(belief.grid().cell_count(), 0.0);
  removed_rows_.assign(belief.grid().ny, RowSpan{});
  spread_rows_.assign(belief.grid().ny, RowSpan{});
}

RolloutOutcome RolloutEngine::evaluate(std::span<const double> turn_rates) {
  if (kernel_) return evaluate_kernel(turn_rates.first(std::min<std::size_t>(turn_rates.size(), horizon_)));
  return rollout(belief_, motion_, detection_, vehicle_, start_, turn_rates, dt_, workspace_);
}

RolloutOutcome RolloutEngine::evaluate_kernel(std::span<const double> turn_rates) {
  const Grid& g0 = belief_.grid();
  const DisplacementKernel& k = *kernel_;
  const int nx = g0.nx, ny = g0.ny, rx = k.radius_x(), ry = k.radius_y();
  const double inv_total = total_ > 0.0 ? 1.0 / total_ : 0.0;
  RolloutOutcome out;
  double undetected = 1.0;
  Pose pose = start_;
  // removed_ (e_{n−1}) may be non-zero only within removed_rows_[j] for rows j0 … j1; every row
  // span of spread_ is empty at the start of a step.
  int j0 = ny, j1 = -1;
  // Zeroes removed_ over row j's span and empties the span: the buffer stays zero outside spans.
  const auto clear_removed_row = [&](int j) {
    RowSpan& span = removed_rows_[j];
    if (span.empty()) return;
    std::fill_n(&removed_[g0.index(span.i0, j)], span.i1 - span.i0 + 1, 0.0);
    span = RowSpan{};
  };
  for (std::size_t n = 0; n < turn_rates.size(); ++n) {
    out.expected_undetected_time += undetected * dt_;
    pose = advance(pose, turn_rates[n], vehicle_.speed, dt_);
    const Belief& a = predicted_[n];
    const Grid& g = a.grid();
    // spread_ = K e_{n−1}, clipped to the grid as the shared prediction is.
    int s0 = ny, s1 = -1;
    for (int j = j0; j <= j1; ++j) {
      RowSpan& src_span = removed_rows_[j];
      if (src_span.empty()) continue;
      const double* src = &removed_[g0.index(0, j)];
      const int grown0 = std::max(0, src_span.i0 - rx), grown1 = std::min(nx - 1, src_span.i1 + rx);
      for (int dj = -ry; dj <= ry; ++dj) {
        const int jt = j + dj;
        if (jt < 0 || jt >= ny) continue;
        spread_rows_[jt].include(grown0, grown1);
        s0 = std::min(s0, jt);
        s1 = std::max(s1, jt);
        double* dst = &spread_[g0.index(0, jt)];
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
          const int it0 = std::max(src_span.i0, -di), it1 = std::min(src_span.i1, nx - 1 - di);
          double* d = dst + di;
          for (int i = it0; i <= it1; ++i) d[i] += w * src[i];
        }
      }
      clear_removed_row(j);  // e_{n−1} is consumed
    }
    // The scan: p_n = Σ P (a_n − K e_{n−1}); e_n = K e_{n−1} + P (a_n − K e_{n−1}).
    double p = 0.0;
    const auto& am = a.cell_mass();
    detection_.for_each_cell_in_window(
        g, pose.x, pose.y,
        [&](int j, int i0, int i1) {
          spread_rows_[j].include(i0, i1);
          s0 = std::min(s0, j);
          s1 = std::max(s1, j);
        },
        [&](std::size_t c, double pd) {
          const double d = pd * (am[c] - spread_[c]);
          p += d;
          spread_[c] += d;
        });
    // Outside the window spread_ is K e_{n−1} unchanged: it becomes e_n.
    std::swap(removed_, spread_);
    std::swap(removed_rows_, spread_rows_);
    j0 = s0;
    j1 = s1;
    p *= inv_total;
    out.detection_probability += p;
    undetected -= p;
  }
  for (int j = j0; j <= j1; ++j) clear_removed_row(j);
  out.end_pose = pose;
  return out;
}

}  // namespace castaway
