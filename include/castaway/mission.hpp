#pragma once
//! A whole search: plan, move, predict, scan, record — the data flow of the design guide.

#include <array>
#include <atomic>
#include <functional>
#include <vector>

#include "castaway/filter.hpp"
#include "castaway/planner.hpp"

namespace castaway {

struct MissionProgress {
  int step = 0;
  int total_steps = 0;
  double cumulative_pod = 0.0;
  double elapsed_seconds = 0.0;
};

struct MissionOptions {
  double duration = 300.0;                               //!< search time [s]
  double dt = 1.0;                                       //!< scan period [s]
  std::vector<double> snapshot_times;                    //!< times at which to keep a copy of the belief [s]
  std::function<void(const MissionProgress&)> progress;  //!< called after every step if set
  //! When set and raised (e.g. by a signal handler), the mission stops before its next scan and
  //! planners return their best plan so far; the result is marked `interrupted`.
  const std::atomic<bool>* stop = nullptr;
  void validate() const;
};

struct BeliefSnapshot {
  double time = 0.0;  //!< [s]
  int step = 0;
  Belief belief;  //!< posterior after the scan at `time`
};

struct MissionResult {
  std::vector<StepRecord> steps;   //!< one per scan, k = 1..K
  std::vector<Pose> poses;         //!< K + 1 poses, the start first
  std::vector<double> turn_rates;  //!< K commands [rad/s]
  std::vector<BeliefSnapshot> snapshots;
  MeanTimeToDetection mttd;
  int plans = 0;
  int evaluations = 0;
  double planning_seconds = 0.0;
  double filter_seconds = 0.0;
  double wall_seconds = 0.0;
  bool interrupted = false;  //!< stopped on request before the planned duration
  //! Velocity of the belief's frame [m/s]: the mean drift when the grid follows it, else zero.
  std::array<double, 2> frame_velocity{0.0, 0.0};
  [[nodiscard]] double cumulative_pod_at(double time) const;  //!< P at the scan at or before time
};

[[nodiscard]] MissionResult run_mission(const Belief& prior, std::shared_ptr<const MotionModel> motion,
                                        std::shared_ptr<const DetectionTable> detection,
                                        const VehicleParameters& vehicle, const Pose& start, Planner& planner,
                                        const MissionOptions& options);

}  // namespace castaway
