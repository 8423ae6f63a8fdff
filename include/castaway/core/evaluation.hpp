#pragma once
//! Monte Carlo evaluation of a flown search: is the filter telling the truth?

#include <cstdint>
#include <string>
#include <vector>

#include "castaway/core/mission.hpp"

namespace castaway {

struct TrialOptions {
  //! Limits of validate(). 10^8 trials resolve a probability to 1e-4 at 95 % and already take
  //! 800 MB of detection times; 1024 threads are more cores than any one machine offers (the trials
  //! are split over at most min(threads, trials) workers).
  static constexpr int kMaxTrials = 100'000'000;
  static constexpr int kMaxThreads = 1024;

  int trials = 10000;
  std::uint64_t seed = 1;
  int threads = 0;           //!< 0 = every hardware thread (at most kMaxThreads)
  double confidence = 0.95;  //!< of the empirical band (Wilson score interval)
  //! Run only the trials t with t mod partition_count = partition_index (the others are marked
  //! kTrialNotRun): one share of the trials, for splitting them over processes (MPI ranks).
  int partition_index = 0;
  int partition_count = 1;
  void validate() const;
  //! The threads asked for: `threads`, or every hardware thread for 0 (at least 1, at most
  //! kMaxThreads). The trials of a share run on at most as many workers as it has trials.
  [[nodiscard]] int resolved_threads() const;
};

//! Empirical against predicted detection, trial by trial.
//!
//! Every trial samples a true target from the prior (a cell by its mass, then a point uniformly in
//! it; the mass off the grid never detectable), drifts it over the prior's age, moves it each scan in
//! continuous space with the motion model's own displacement (MotionModel::move_target: for wind drift a wind
//! drawn each step, as Eq. (18) says, never the grid's kernel), and draws each scan's detection of every
//! searcher from its sensor's likelihood at the target's true distance; the first detection ends the trial.
//! The trials thus check the filter's discretisation (cells, kernels, the sensor at cell centres) instead of
//! sharing it. A planner sees only its own no-detection history, which is the same in every trial until it
//! ends, so the path is the mission's: planners are flown once, and the trials sample the truth along that
//! path. Trial i draws from its own generator seeded by (seed, i), so the results do not depend on the number
//! of threads.
struct Evaluation {
  static constexpr double kTrialNotRun = -2.0;  //!< detection_time of a trial another share ran
  int trials = 0;
  int detected = 0;                    //!< trials that ended in a detection
  std::vector<double> detection_time;  //!< per trial [s]; negative when not detected
  std::vector<double> time;            //!< t_k [s]
  std::vector<double> predicted;       //!< the filter's P_k
  std::vector<double> empirical;       //!< share of trials detected by t_k
  std::vector<double> lower, upper;    //!< Wilson band of `empirical` at the chosen confidence
  //! E[min(T, t_K)]: the mean time to detection restricted to the search (an undetected trial
  //! counts t_K), empirical and predicted (Σ t_k p_k + Q_K t_K) [s].
  double restricted_mttd_empirical = 0.0;
  double restricted_mttd_predicted = 0.0;
  double restricted_mttd_standard_error = 0.0;
  double seconds = 0.0;  //!< wall time of the trials
  //! Index of the last scan at or before `time` [s] (scan_at_or_before; the first scan if `time`
  //! precedes it).
  [[nodiscard]] std::size_t scan_at(double time) const;
  //! Largest |empirical − predicted| in units of the binomial standard error of the prediction.
  [[nodiscard]] double largest_z() const;
};

//! Recomputes the curves and summaries of `e` from its detection_time (after the shares of a
//! partitioned evaluation have been merged into it).
void summarize(Evaluation& e, const MissionResult& mission, double dt, double confidence);

//! The trials of `mission`, flown on `problem` by run_mission. Throws std::invalid_argument for
//! invalid options, a problem that fails validate(), or a mission with another number of tracks.
[[nodiscard]] Evaluation evaluate_mission(const SearchProblem& problem, const MissionResult& mission,
                                          const TrialOptions& options);

}  // namespace castaway
