#pragma once
//! Recursive Bayesian search filter on the grid and its detection bookkeeping, Eq. (2)–(10).

#include <memory>
#include <span>
#include <vector>

#include "castaway/core/belief.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/searcher.hpp"
#include "castaway/core/sensor.hpp"

namespace castaway {

//! What one scan without a detection tells, Eq. (5)–(9).
struct StepRecord {
  int step = 0;                   //!< k, counting scans from 1
  double time = 0.0;              //!< k · dt [s]
  double no_detection = 1.0;      //!< q_k = P(no detection at k | none before), Eq. (5)
  double first_detection = 0.0;   //!< p_k = Q_{k−1} (1 − q_k), Eq. (8)
  double cumulative_pod = 0.0;    //!< P_k = 1 − Q_k, Eq. (7)
  double log_no_detection = 0.0;  //!< log Q_k = Σ log q_i, Eq. (6): stays finite past 1e-300
  double outside_mass = 0.0;      //!< posterior mass outside the grid after the update
};

class SearchFilter {
 public:
  //! `sensors`: the detection table of each searcher of the team, by index (Scan::searcher).
  SearchFilter(Belief prior, std::shared_ptr<const MotionModel> motion,
               std::vector<std::shared_ptr<const DetectionTable>> sensors);
  //! A team of one.
  SearchFilter(Belief prior, std::shared_ptr<const MotionModel> motion,
               std::shared_ptr<const DetectionTable> detection);

  //! Prediction stage over dt [s], from time() to time() + dt, Eq. (1). Takes over the
  //! prediction() made for this dt, if any.
  void predict(double dt);
  //! The current belief predicted dt [s] ahead, without replacing it: made once and kept until
  //! the belief changes, so a planner can score candidates on it and predict() then reuses it.
  //! For a stationary target, and for a step whose transition is the identity, it is the belief
  //! itself.
  [[nodiscard]] const Belief& prediction(double dt);
  //! Update with the scans of one step, none of which detected anything, Eq. (2)–(5): one q_k for
  //! all of them (the product of their no-detection likelihoods), and the bookkeeping of
  //! Eq. (6)–(9). The first scan's time is recorded [s]. Throws std::out_of_range for a scan by a
  //! searcher the filter has no sensor for, before changing anything.
  StepRecord observe(std::span<const Scan> scans);
  //! observe(), also splitting p_k over the scans: `shares[i]` receives scan i's share, p_k in
  //! proportion to the mass that scan alone would have detected (every share is p_k for a single
  //! scan; a scan that sees nothing gets 0). `shares` must hold one entry per scan.
  StepRecord observe(std::span<const Scan> scans, std::span<double> shares);
  //! observe() with one scan of searcher 0 from (x, y) at `time` [s].
  StepRecord observe_no_detection(double x, double y, double time);
  //! Update with a scan from (x, y) that detected the target: the posterior ∝ prior · P(D | x).
  //! Returns the probability of that detection, 1 − q_k. The no-detection bookkeeping stops
  //! being meaningful after a detection.
  double observe_detection(const Scan& scan);
  //! observe_detection() of searcher 0 from (x, y).
  double observe_detection(double x, double y);

  //! Takes over the belief, time and detection bookkeeping of `other`, a filter of the same motion
  //! and sensors (its workspace and prediction stay its own): filtering on from here is what
  //! `other` would do, to the last bit.
  void resume_from(const SearchFilter& other);

  [[nodiscard]] const Belief& belief() const { return belief_; }
  [[nodiscard]] const MotionModel& motion() const { return *motion_; }
  //! The detection table of a searcher (throws std::out_of_range for an unknown one).
  [[nodiscard]] const DetectionTable& detection(int searcher = 0) const;
  [[nodiscard]] int searchers() const { return static_cast<int>(detections_.size()); }
  [[nodiscard]] int step() const { return step_; }
  [[nodiscard]] double time() const { return time_; }  //!< time of the belief [s], from the start
  [[nodiscard]] double log_no_detection() const { return log_q_; }  //!< log Q_k
  [[nodiscard]] double cumulative_pod() const;                      //!< P_k

 private:
  Belief belief_;
  Belief predicted_;  // belief_ predicted predicted_dt_ ahead, while has_prediction_
  bool has_prediction_ = false;
  bool prediction_is_belief_ = false;  // the prediction made is the identity: belief_ itself
  double predicted_dt_ = 0.0;
  std::shared_ptr<const MotionModel> motion_;
  std::vector<std::shared_ptr<const DetectionTable>> detections_;
  MotionWorkspace workspace_;
  double time_ = 0.0;
  int step_ = 0;
  double log_q_ = 0.0;
};

//! Mean time to detection, Eq. (10), from a finite search.
struct MeanTimeToDetection {
  double within_search = 0.0;  //!< Σ_{k≤K} t_k p_k: the part of Eq. (10) the search covers [s]
  //! Σ t_k p_k + Q_K t_{K+1}: the tail charged as if found right after the search ends; a lower
  //! bound of the true MTTD [s].
  double lower_bound = 0.0;
  //! Lower bound plus a geometric tail: detection continuing at the mean hazard h of the last
  //! `tail_window` steps, E[T | T > t_K] = t_K + dt / h. Infinite if h = 0 [s].
  double estimate = 0.0;
  double tail_hazard = 0.0;  //!< h, mean of 1 − q_k over the tail window
  double undetected = 1.0;   //!< Q_K
};

[[nodiscard]] MeanTimeToDetection mean_time_to_detection(std::span<const StepRecord> steps, double dt,
                                                         int tail_window = 30);

}  // namespace castaway
