#pragma once
//! Planning utilities over a horizon, Eq. (11), evaluated by rolling the filter forward.

#include <span>
#include <string>
#include <vector>

#include "castaway/belief.hpp"
#include "castaway/motion.hpp"
#include "castaway/sensor.hpp"
#include "castaway/vehicle.hpp"

namespace castaway {

enum class Objective {
  //! J_P = P_{k+N} − P_k: probability of detection within the horizon, Eq. (11) left.
  detection_probability,
  //! J_T = −E[min(T, N)]: the truncated mean time to detection. Eq. (11) right, Σ i p_i, plus the
  //! censoring term N Q_N; without that term an undetecting plan would score best.
  mean_time_to_detection,
};

[[nodiscard]] std::string to_string(Objective objective);

//! What a candidate control sequence would achieve from the current belief (scaled so that the
//! current undetected probability Q_k is 1: multiply by Q_k for absolute values).
struct RolloutOutcome {
  double detection_probability = 0.0;  //!< Σ_i p_i over the horizon
  double expected_undetected_time = 0.0;  //!< Σ_{i<N} Q_i dt: E[min(T, N dt)] [s]
  Pose end_pose;
};

//! Scratch memory reused by rollouts so that the hot loop does not allocate.
struct RolloutWorkspace {
  Belief scratch;
};

//! Flies `turn_rates` (one per step of dt) from `start`, applying prediction and no-detection
//! updates to a copy of `belief` (held unnormalised: the mass a scan removes is exactly p_i).
[[nodiscard]] RolloutOutcome rollout(const Belief& belief, const MotionModel& motion,
                                     const DetectionTable& detection, const VehicleParameters& vehicle,
                                     const Pose& start, std::span<const double> turn_rates, double dt,
                                     RolloutWorkspace& workspace);

//! The utility to maximise, Eq. (11)–(12).
[[nodiscard]] inline double utility(Objective objective, const RolloutOutcome& outcome) {
  return objective == Objective::detection_probability ? outcome.detection_probability
                                                       : -outcome.expected_undetected_time;
}

}  // namespace castaway
