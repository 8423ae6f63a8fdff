#pragma once
//! Planning utilities over a horizon, Eq. (11), evaluated by rolling the filter forward.

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "castaway/core/belief.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/sensor.hpp"
#include "castaway/core/vehicle.hpp"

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
  double detection_probability = 0.0;     //!< Σ_i p_i over the horizon
  double expected_undetected_time = 0.0;  //!< Σ_{i<N} Q_i dt: E[min(T, N dt)] [s]
  Pose end_pose;
};

//! Scratch memory reused by rollouts so that the hot loop does not allocate.
struct RolloutWorkspace {
  Belief scratch;
};

//! Rolls out candidate plans from one belief: prepared once per plan, then evaluated for each
//! candidate. Three ways, all exact:
//! - a stationary target: a copy of the belief with the no-detection updates along the path;
//! - a target predicted by a kernel (MotionModel::step_kernel): the predictions a_n = K^n b of the
//!   current belief, shared by every candidate, are computed once; a candidate only carries the
//!   mass its own scans removed, e_n = (1 − P_n) K e_{n−1} + P_n a_n, which lives in a band around
//!   its path (tracked as one span of columns per row), and detects p_n = Σ P_n (a_n − K e_{n−1}) in the
//!   sensor window;
//! - any other motion model: a copy predicted and updated at every step.
class RolloutEngine {
 public:
  //! Most cells the shared predictions a_1 … a_N may hold together, horizon × grid cells (2 GB):
  //! the memory of a plan grows with its horizon, and a horizon is an untrusted count.
  static constexpr std::int64_t kMaxPredictedCells = std::int64_t{1} << 28;
  //! `kernel_threshold` > 0 lets the removed mass spread with a truncated copy of the step kernel
  //! (DisplacementKernel::truncated): cheaper, no longer exact. 0 keeps the rollouts exact.
  //! Throws std::invalid_argument naming the planner when the shared predictions would exceed
  //! kMaxPredictedCells.
  RolloutEngine(const Belief& belief, const MotionModel& motion, const DetectionTable& detection,
                const VehicleParameters& vehicle, const Pose& start, double dt, int horizon,
                double kernel_threshold = 0.0);
  //! The outcome of flying `turn_rates` (at most `horizon` of them).
  [[nodiscard]] RolloutOutcome evaluate(std::span<const double> turn_rates);
  [[nodiscard]] int horizon() const { return horizon_; }

 private:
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
  RolloutOutcome evaluate_kernel(std::span<const double> turn_rates);

  const Belief& belief_;
  const MotionModel& motion_;
  const DetectionTable& detection_;
  const VehicleParameters& vehicle_;
  Pose start_;
  double dt_;
  int horizon_;
  double total_;
  const DisplacementKernel* kernel_ = nullptr;
  DisplacementKernel planning_kernel_;
  std::vector<Belief> predicted_;         // a_1 … a_N, each on its (moving) frame
  std::vector<double> removed_, spread_;  // e_{n−1} and K e_{n−1}, zero outside their row spans
  std::vector<RowSpan> removed_rows_, spread_rows_;
  RolloutWorkspace workspace_;
};

//! Flies `turn_rates` (one per step of dt) from `start`: RolloutEngine for a single candidate.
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
