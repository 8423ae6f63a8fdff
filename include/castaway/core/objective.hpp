#pragma once
//! Planning utilities over a horizon, Eq. (11), evaluated by rolling the filter forward.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "castaway/core/belief.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/searcher.hpp"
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

//! One searcher as a rollout flies it: the likelihood its scans are scored with, its speed and
//! its pose when the rollout starts.
struct RolloutSearcher {
  const DetectionTable* detection = nullptr;
  double speed = 0.0;  //!< [m/s]
  Pose start;
  //! When it flies (Searcher::launch_time, Searcher::endurance) [s], on the mission's clock: a
  //! step it does not fly leaves it where it is, without a scan.
  double launch_time = 0.0;
  double endurance = std::numeric_limits<double>::infinity();
};

//! What a candidate control sequence would achieve from the current belief (scaled so that the
//! current undetected probability Q_k is 1: multiply by Q_k for absolute values).
struct RolloutOutcome {
  double detection_probability = 0.0;     //!< Σ_i p_i over the horizon
  double expected_undetected_time = 0.0;  //!< Σ_{i<N} Q_i dt: E[min(T, N dt)] [s]
  Pose end_pose;                          //!< of the first searcher
};

//! Scratch memory reused by rollouts so that the hot loop does not allocate, and the motion's
//! workspace (its transition kept while it stays the same).
struct RolloutWorkspace {
  Belief scratch;
  MotionWorkspace motion;
  std::vector<Pose> poses;  //!< of each searcher along the rollout
};

//! Rolls out candidate plans from one belief: prepared once per plan, then evaluated for each
//! candidate, with one sequence of turn rates per searcher. The searchers' scans of one step are
//! independent given the target, so they apply one after another (the product of their
//! no-detection likelihoods). Three ways, all exact:
//! - a stationary target: a copy of the belief with the no-detection updates along the paths;
//! - a target whose every transition is one uniform kernel (Transition::uniform_kernel): the
//!   predictions a_n = K^n b of the current belief, shared by every candidate, are computed once; a
//!   candidate only carries the mass its own scans removed, e_n = (1 − P_n) K e_{n−1} + P_n a_n,
//!   which lives in a band around its paths (tracked as one span of columns per row), and detects
//!   p_n = Σ P_n (a_n − K e_{n−1}) in the sensor windows;
//! - any other motion model: a copy predicted and updated at every step.
class RolloutEngine {
 public:
  //! Most cells the shared predictions a_1 … a_N may hold together, horizon × grid cells (2 GB):
  //! the memory of a plan grows with its horizon, and a horizon is an untrusted count.
  static constexpr std::int64_t kMaxPredictedCells = std::int64_t{1} << 28;
  //! `team` in the order its scans apply; `time` of `belief` [s]; `workspace` the caller's, kept
  //! for the engine's lifetime. `kernel_threshold` > 0 lets the removed mass spread with a truncated
  //! copy of the step kernel (DisplacementKernel::truncated): cheaper, no longer exact. 0 keeps the
  //! rollouts exact. Throws std::invalid_argument naming the planner when the shared predictions
  //! would exceed kMaxPredictedCells.
  RolloutEngine(const Belief& belief, const MotionModel& motion, std::vector<RolloutSearcher> team,
                double time, double dt, int horizon, MotionWorkspace& workspace,
                double kernel_threshold = 0.0);
  //! A team of one at time 0, with a workspace of its own.
  RolloutEngine(const Belief& belief, const MotionModel& motion, const DetectionTable& detection,
                const VehicleParameters& vehicle, const Pose& start, double dt, int horizon,
                double kernel_threshold = 0.0);
  //! Another engine for `prepared`'s belief, motion, team, time and horizon, with its own scratch
  //! and `workspace`, sharing `prepared`'s predictions (read only: engines on other threads may
  //! share them, and they live as long as the last engine holding them). Its rollouts give
  //! `prepared`'s bits. The belief and motion model `prepared` was made from must outlive it.
  RolloutEngine(const RolloutEngine& prepared, MotionWorkspace& workspace);
  ~RolloutEngine();
  RolloutEngine(RolloutEngine&&) noexcept;
  RolloutEngine& operator=(RolloutEngine&&) noexcept;

  //! The outcome of flying `controls`, one sequence per searcher, all of one length (at most
  //! `horizon` steps are flown). Throws std::invalid_argument for another count or mixed lengths.
  [[nodiscard]] RolloutOutcome evaluate(std::span<const std::span<const double>> controls);
  //! The outcome of flying `turn_rates` with a team of one.
  [[nodiscard]] RolloutOutcome evaluate(std::span<const double> turn_rates);
  [[nodiscard]] int horizon() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

//! Flies `controls` (one sequence per searcher, one turn rate per step of dt) from the belief at
//! `time`: RolloutEngine for a single candidate.
[[nodiscard]] RolloutOutcome rollout(const Belief& belief, const MotionModel& motion,
                                     std::span<const RolloutSearcher> team,
                                     std::span<const std::span<const double>> controls, double time,
                                     double dt, RolloutWorkspace& workspace);
//! A team of one from time 0.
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
