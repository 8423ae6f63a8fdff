#include "castaway/objective.hpp"

#include <algorithm>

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
  predicted_.reserve(horizon);
  Belief a = belief;
  for (int n = 0; n < horizon; ++n) {
    motion.predict(a, dt);
    predicted_.push_back(a);
  }
  removed_.assign(belief.grid().cell_count(), 0.0);
  spread_.assign(belief.grid().cell_count(), 0.0);
}

RolloutOutcome RolloutEngine::evaluate(std::span<const double> turn_rates) {
  if (kernel_) return evaluate_kernel(turn_rates.first(std::min<std::size_t>(turn_rates.size(), horizon_)));
  return rollout(belief_, motion_, detection_, vehicle_, start_, turn_rates, dt_, workspace_);
}

RolloutOutcome RolloutEngine::evaluate_kernel(std::span<const double> turn_rates) {
  const Grid& g0 = belief_.grid();
  const DisplacementKernel& k = *kernel_;
  const double inv_total = total_ > 0.0 ? 1.0 / total_ : 0.0;
  RolloutOutcome out;
  double undetected = 1.0;
  Pose pose = start_;
  Box box;  // where removed_ (e_{n−1}) may be non-zero
  for (std::size_t n = 0; n < turn_rates.size(); ++n) {
    out.expected_undetected_time += undetected * dt_;
    pose = advance(pose, turn_rates[n], vehicle_.speed, dt_);
    const Belief& a = predicted_[n];
    const Grid& g = a.grid();
    // spread_ = K e_{n−1} over the box grown by the kernel's reach (clipped to the grid, as the
    // shared prediction is).
    Box grown;
    if (!box.empty()) {
      grown = {std::max(0, box.i0 - k.radius_x()), std::min(g.nx - 1, box.i1 + k.radius_x()),
               std::max(0, box.j0 - k.radius_y()), std::min(g.ny - 1, box.j1 + k.radius_y())};
      for (int j = box.j0; j <= box.j1; ++j)
        for (int dj = -k.radius_y(); dj <= k.radius_y(); ++dj) {
          const int jt = j + dj;
          if (jt < 0 || jt >= g.ny) continue;
          for (int di = -k.radius_x(); di <= k.radius_x(); ++di) {
            const double w = k.weight(di, dj);
            if (w == 0.0) continue;
            const int it0 = std::max(box.i0, -di), it1 = std::min(box.i1, g.nx - 1 - di);
            const double* src = &removed_[g0.index(0, j)];
            double* dst = &spread_[g0.index(0, jt)] + di;
            for (int i = it0; i <= it1; ++i) dst[i] += w * src[i];
          }
        }
      for (int j = box.j0; j <= box.j1; ++j)  // e_{n−1} is consumed: keep the buffer zero outside boxes
        std::fill_n(&removed_[g0.index(box.i0, j)], box.i1 - box.i0 + 1, 0.0);
    }
    // The scan: p_n = Σ P (a_n − K e_{n−1}); e_n = K e_{n−1} + P (a_n − K e_{n−1}).
    double p = 0.0;
    Box window{g.nx, -1, g.ny, -1};
    const auto& am = a.cell_mass();
    detection_.for_each_cell_in_window(g, pose.x, pose.y, [&](std::size_t c, double pd) {
      const double d = pd * (am[c] - spread_[c]);
      p += d;
      spread_[c] += d;
      const int i = static_cast<int>(c % g.nx), j = static_cast<int>(c / g.nx);
      window.i0 = std::min(window.i0, i);
      window.i1 = std::max(window.i1, i);
      window.j0 = std::min(window.j0, j);
      window.j1 = std::max(window.j1, j);
    });
    // Outside the window spread_ is K e_{n−1} unchanged: it becomes e_n.
    Box next = grown;
    if (!window.empty()) {
      next = next.empty() ? window
                          : Box{std::min(next.i0, window.i0), std::max(next.i1, window.i1),
                                std::min(next.j0, window.j0), std::max(next.j1, window.j1)};
    }
    std::swap(removed_, spread_);
    box = next;
    p *= inv_total;
    out.detection_probability += p;
    undetected -= p;
  }
  for (int j = box.j0; j <= box.j1 && !box.empty(); ++j)
    std::fill_n(&removed_[g0.index(box.i0, j)], box.i1 - box.i0 + 1, 0.0);
  out.end_pose = pose;
  return out;
}

}  // namespace castaway
