#include "castaway/objective.hpp"

namespace castaway {

std::string to_string(Objective objective) {
  return objective == Objective::detection_probability ? "detection_probability" : "mean_time_to_detection";
}

RolloutOutcome rollout(const Belief& belief, const MotionModel& motion, const DetectionTable& detection,
                       const VehicleParameters& vehicle, const Pose& start, std::span<const double> turn_rates,
                       double dt, RolloutWorkspace& workspace) {
  // The copy is held unnormalised: after each scan it is the joint mass "target here and not yet
  // detected", so the mass a scan removes is exactly p_i (relative to Q_k), Eq. (8).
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

}  // namespace castaway
