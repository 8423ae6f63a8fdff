#pragma once
//! Recursive Bayesian search filter on the grid and its detection bookkeeping, Eq. (2)–(10).

#include <memory>
#include <optional>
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

//! How often the filter predicts (SearchFilter::scans_per_prediction).
struct FilterOptions {
  //! Limits of validate(): a displacement of half a cell leaves the scans on a belief that lags
  //! the target by a quarter cell at the worst; a block of 24 h of one-second scans.
  static constexpr double kMaxPredictionDrift = 0.5;
  static constexpr int kMaxScansPerPrediction = 86400;
  //! The most the mass may move over the scans of one prediction, in cells: the mean drift (the
  //! grid's move included) plus one standard deviation of the spread along its widest axis. 0:
  //! predict every scan.
  double prediction_drift = 0.25;
  int max_scans_per_prediction = 3600;  //!< whatever the drift
  //! Throws ParameterError naming the field unless 0 <= prediction_drift <= kMaxPredictionDrift
  //! and 1 <= max_scans_per_prediction <= kMaxScansPerPrediction.
  void validate() const;
};

//! The posterior is kept unnormalised between the predictions that move mass: a scan scales the
//! cells its sensor sees and the filter notes the mass it removed (Belief::note_grid_mass), so that
//! a scan costs the cells it sees, not the grid; a prediction normalises in its own pass over the
//! grid. belief().total_mass() is the normaliser at any time (it costs nothing to read), and the
//! published numbers are ratios to it: q_k and Eq. (5) the detected mass over the total before the
//! scan, P_k = 1 − Π q_k, the outside mass over the total.
//!
//! Prediction blocks: where the target moves much less than a cell in a scan, predicting every scan
//! spends a pass over the grid on nothing the scans can tell apart. For a uniform model with an
//! n-step transition (MotionModel::transition_over), the filter predicts once every n scans over
//! the n steps at once, n the largest (up to FilterOptions::max_scans_per_prediction) for which
//! n |m| + sqrt(n λ) <= FilterOptions::prediction_drift, with m the mean displacement of a step in
//! cells (the frame's move included) and λ the largest eigenvalue of the step kernel's covariance
//! [cells²] (scans_per_prediction). The prediction comes at the block's middle scan (scan
//! ⌊(n − 1)/2⌋ of 0 … n − 1): the scans before it see the belief of the block's start, it and
//! those after that of its end, none more than about half the block away from its own time. The
//! paper's drift (26 m/s on 25 m cells) moves a cell a scan: n = 1, a prediction every scan.
class SearchFilter {
 public:
  //! `sensors`: the detection table of each searcher of the team, by index (Scan::searcher).
  //! Throws ParameterError for invalid options.
  SearchFilter(Belief prior, std::shared_ptr<const MotionModel> motion,
               std::vector<std::shared_ptr<const DetectionTable>> sensors, FilterOptions options = {});
  //! A team of one.
  SearchFilter(Belief prior, std::shared_ptr<const MotionModel> motion,
               std::shared_ptr<const DetectionTable> detection, FilterOptions options = {});

  //! Below this total (the product of the q_k since the last normalisation) the filter normalises
  //! after a scan: a stationary target has no prediction to do it, and masses must stay far from
  //! underflow.
  static constexpr double kNormaliseBelow = 1e-30;

  //! The rule of the prediction blocks: scans per prediction for steps whose transition is `one`
  //! on cells of `cell_size` [m], at most `options.max_scans_per_prediction` (1 for a transition that
  //! is not one uniform kernel).
  [[nodiscard]] static int scans_per_prediction(const Transition& one, double cell_size,
                                                const FilterOptions& options);

  //! Prediction stage over dt [s], from time() to time() + dt, Eq. (1): in a prediction block, the
  //! block's prediction at its middle scan and nothing at the others. Takes over the prediction()
  //! made for this dt, if any.
  void predict(double dt);
  //! The current belief predicted dt [s] ahead, without replacing it: made once and kept until
  //! the belief changes, so a planner can score candidates on it and predict() then reuses it.
  //! For a stationary target, for a step whose transition is the identity, and for a scan of a
  //! prediction block that does not predict, it is the belief itself (unnormalised, as belief()).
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

  //! Information from outside the searchers' own scans, between steps (the search console's
  //! operator inputs). Neither changes the detection bookkeeping (q_k, P_k count the team's scans
  //! only) nor the normaliser: the belief keeps its total, belief().total_mass().
  //!
  //! Mixes a distribution into the belief at `weight` w in (0, 1]: belief ← (1 − w) belief +
  //! w T c, T its total, c `cells` (masses on the belief's grid) and `outside` scaled to sum to
  //! one (a sighting is a new prior component; w = 1 replaces the belief, as a moved datum). The
  //! mass enters as objects that have not moved yet (MotionModel::new_object_shares). Throws
  //! std::invalid_argument, before changing anything, for a count other than the grid's cells, a
  //! negative or non-finite mass, a distribution without mass, or w outside (0, 1].
  void mix_in(std::span<const double> cells, double outside, double weight);
  //! Multiplies each cell's mass by `likelihood` (one value in [0, 1] per cell) and the outside
  //! mass by `outside_likelihood`, then rescales to the old total: the update by evidence that is
  //! not a scan of the team (another unit's search, 1 − POD inside its area; a reported contact).
  //! Returns the share of the belief the evidence removed before the rescaling, in [0, 1). Throws
  //! std::invalid_argument, before changing anything, for a wrong count, a likelihood outside
  //! [0, 1] or not finite, or evidence that leaves no mass.
  double weigh(std::span<const double> likelihood, double outside_likelihood);
  //! Takes over the belief, time and detection bookkeeping of `other`, a filter of the same motion
  //! and sensors (its workspace and prediction stay its own): filtering on from here is what
  //! `other` would do, to the last bit.
  void resume_from(const SearchFilter& other);

  //! The posterior up to a factor: its masses and outside mass sum to belief().total_mass() (one
  //! right after a prediction, the mass not yet detected since then after the scans). Divide by it
  //! for probabilities; planners, which compare masses, read it as it is.
  [[nodiscard]] const Belief& belief() const { return belief_; }
  //! The posterior normalised (a copy: one pass over the grid).
  [[nodiscard]] Belief normalized_belief() const;
  //! Scans per prediction for the dt of the last predict() or prediction() (1 before the first).
  [[nodiscard]] int scans_per_prediction() const { return block_; }
  [[nodiscard]] const FilterOptions& options() const { return options_; }
  [[nodiscard]] const MotionModel& motion() const { return *motion_; }
  //! The detection table of a searcher (throws std::out_of_range for an unknown one).
  [[nodiscard]] const DetectionTable& detection(int searcher = 0) const;
  [[nodiscard]] int searchers() const { return static_cast<int>(detections_.size()); }
  [[nodiscard]] int step() const { return step_; }
  [[nodiscard]] double time() const { return time_; }  //!< time of the belief [s], from the start
  [[nodiscard]] double log_no_detection() const { return log_q_; }  //!< log Q_k
  [[nodiscard]] double cumulative_pod() const;                      //!< P_k

 private:
  //! The transition the next predict(dt) applies (null: none), the block chosen for dt first.
  const Transition* next_step(double dt);
  //! 1 / the belief's total: the scale of a prediction, which normalises in its pass.
  [[nodiscard]] double normaliser() const;

  FilterOptions options_;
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
  // The prediction block: chosen for block_dt_ (0: none yet), block_ scans per prediction over the
  // block_step_ transition (when block_ > 1), block_scan_ predict() calls made since.
  double block_dt_ = 0.0;
  int block_ = 1;
  long long block_scan_ = 0;
  std::optional<Transition> block_step_;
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
