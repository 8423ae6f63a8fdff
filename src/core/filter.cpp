#include "castaway/core/filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "checks.hpp"

namespace castaway {

void FilterOptions::validate() const {
  detail::require_in(prediction_drift, "FilterOptions.prediction_drift", 0.0, true, kMaxPredictionDrift, true,
                     "cells");
  detail::require_integer_in(max_scans_per_prediction, "FilterOptions.max_scans_per_prediction", 1,
                             kMaxScansPerPrediction);
}

SearchFilter::SearchFilter(Belief prior, std::shared_ptr<const MotionModel> motion,
                           std::vector<std::shared_ptr<const DetectionTable>> sensors, FilterOptions options)
    : options_(options),
      belief_(std::move(prior)),
      motion_(std::move(motion)),
      detections_(std::move(sensors)) {
  options_.validate();
  if (!motion_ || detections_.empty() || std::ranges::any_of(detections_, [](const auto& d) { return !d; }))
    throw std::invalid_argument("SearchFilter: motion and detection models are required");
  belief_.normalize();
}

SearchFilter::SearchFilter(Belief prior, std::shared_ptr<const MotionModel> motion,
                           std::shared_ptr<const DetectionTable> detection, FilterOptions options)
    : SearchFilter(std::move(prior), std::move(motion),
                   std::vector<std::shared_ptr<const DetectionTable>>{std::move(detection)}, options) {}

int SearchFilter::scans_per_prediction(const Transition& one, double cell_size,
                                       const FilterOptions& options) {
  if (!one.uniform_kernel() || !(cell_size > 0.0)) return 1;
  const auto mean = one.kernel->mean();
  const auto [xx, xy, yy] = one.kernel->covariance();
  // The mass's mean move in a step relative to the ground, where the sensor looks [cells].
  const double drift =
      std::hypot(one.frame_shift[0] / cell_size + mean[0], one.frame_shift[1] / cell_size + mean[1]);
  // The spread's widest axis: the covariance's largest eigenvalue [cells²].
  const double widest = std::max(0.0, 0.5 * (xx + yy) + std::hypot(0.5 * (xx - yy), xy));
  const auto moved = [&](int n) { return n * drift + std::sqrt(n * widest); };
  int n = 1;
  while (n < options.max_scans_per_prediction && moved(n + 1) <= options.prediction_drift) ++n;
  return n;
}

const Transition* SearchFilter::next_step(double dt) {
  if (dt != block_dt_) {
    block_dt_ = dt;
    block_scan_ = 0;
    block_ = 1;
    block_step_.reset();
    if (motion_->is_uniform()) {
      const Grid& grid = belief_.grid();
      const int n =
          scans_per_prediction(workspace_.transition(*motion_, grid, time_, dt), grid.cell_size, options_);
      if (n > 1) {
        // A model without an n-step transition (or one too large to build) predicts every scan.
        try {
          block_step_ = motion_->transition_over(grid, time_, dt, n);
        } catch (const std::invalid_argument&) {
          block_step_.reset();
        }
        if (block_step_) block_ = n;
      }
    }
  }
  if (block_ == 1) {
    const Transition& step = workspace_.transition(*motion_, belief_.grid(), time_, dt);
    return step.is_identity() ? nullptr : &step;
  }
  return block_scan_ % block_ == (block_ - 1) / 2 ? &*block_step_ : nullptr;
}

double SearchFilter::normaliser() const {
  const double total = belief_.total_mass();
  return total > 0.0 && std::isfinite(1.0 / total) ? 1.0 / total : 1.0;
}

Belief SearchFilter::normalized_belief() const {
  Belief b = belief_;
  if (b.total_mass() > 0.0) b.normalize();
  return b;
}

const DetectionTable& SearchFilter::detection(int searcher) const {
  if (searcher < 0 || static_cast<std::size_t>(searcher) >= detections_.size())
    throw std::out_of_range("SearchFilter: no searcher " + std::to_string(searcher) + " among " +
                            std::to_string(detections_.size()));
  return *detections_[static_cast<std::size_t>(searcher)];
}

void SearchFilter::predict(double dt) {
  if (!motion_->is_stationary()) {
    if (has_prediction_ && predicted_dt_ == dt) {
      if (!prediction_is_belief_) std::swap(belief_, predicted_);
    } else if (const Transition* step = next_step(dt)) {
      step->apply(belief_, workspace_.convolver(), normaliser());
    }
    ++block_scan_;
  }
  has_prediction_ = false;
  time_ += dt;
}

const Belief& SearchFilter::prediction(double dt) {
  if (motion_->is_stationary()) return belief_;
  if (!has_prediction_ || predicted_dt_ != dt) {
    // A step that moves nothing (a leeway model between the midpoints of its intervals, 299 scans
    // of 300; a scan of a prediction block away from its middle) predicts the belief itself: no
    // copy of it and its layers.
    const Transition* step = next_step(dt);
    prediction_is_belief_ = step == nullptr;
    if (!prediction_is_belief_) {
      step->apply(belief_, predicted_, workspace_.convolver(), normaliser());
    }
    has_prediction_ = true;
    predicted_dt_ = dt;
  }
  return prediction_is_belief_ ? belief_ : predicted_;
}

void SearchFilter::resume_from(const SearchFilter& other) {
  belief_ = other.belief_;
  has_prediction_ = false;
  time_ = other.time_;
  step_ = other.step_;
  log_q_ = other.log_q_;
  block_dt_ = other.block_dt_;
  block_ = other.block_;
  block_scan_ = other.block_scan_;
  block_step_ = other.block_step_;
}

void SearchFilter::mix_in(std::span<const double> cells, double outside, double weight) {
  const std::size_t n = belief_.grid().cell_count();
  if (cells.size() != n)
    throw std::invalid_argument("SearchFilter::mix_in: " + std::to_string(cells.size()) + " masses for " +
                                std::to_string(n) + " cells");
  if (!(weight > 0.0 && weight <= 1.0))
    throw std::invalid_argument("SearchFilter::mix_in: the weight must be in (0, 1] (got " +
                                std::to_string(weight) + ")");
  double sum = outside;
  if (!(std::isfinite(outside) && outside >= 0.0))
    throw std::invalid_argument("SearchFilter::mix_in: the outside mass must be finite and >= 0");
  for (double m : cells) {
    if (!(std::isfinite(m) && m >= 0.0))
      throw std::invalid_argument("SearchFilter::mix_in: every mass must be finite and >= 0");
    sum += m;
  }
  if (!(sum > 0.0)) throw std::invalid_argument("SearchFilter::mix_in: the distribution has no mass");
  const double total = belief_.total_mass();
  const double scale = weight * total / sum;
  std::vector<double> added(cells.begin(), cells.end());
  for (double& m : added) m *= scale;
  const double outside_before = belief_.outside_mass();
  belief_.scale(1.0 - weight);
  belief_.add_new_mass(belief_.grid(), added, motion_->new_object_shares());
  belief_.set_outside_mass((1.0 - weight) * outside_before + scale * outside);
  has_prediction_ = false;
}

double SearchFilter::weigh(std::span<const double> likelihood, double outside_likelihood) {
  const std::size_t n = belief_.grid().cell_count();
  if (likelihood.size() != n)
    throw std::invalid_argument("SearchFilter::weigh: " + std::to_string(likelihood.size()) +
                                " likelihoods for " + std::to_string(n) + " cells");
  const auto admissible = [](double l) { return std::isfinite(l) && l >= 0.0 && l <= 1.0; };
  if (!admissible(outside_likelihood) || !std::all_of(likelihood.begin(), likelihood.end(), admissible))
    throw std::invalid_argument("SearchFilter::weigh: every likelihood must be in [0, 1]");
  const std::vector<double>& mass = std::as_const(belief_).cell_mass();
  const double before = belief_.total_mass();
  double kept = belief_.outside_mass() * outside_likelihood;
  for (std::size_t i = 0; i < n; ++i) kept += mass[i] * likelihood[i];
  if (!(kept > 0.0)) throw std::invalid_argument("SearchFilter::weigh: the evidence leaves no mass");
  std::vector<double>& cells = belief_.cell_mass();
  for (std::size_t i = 0; i < n; ++i) cells[i] *= likelihood[i];
  belief_.set_outside_mass(belief_.outside_mass() * outside_likelihood);
  belief_.scale(before / kept);
  has_prediction_ = false;
  return std::clamp(1.0 - kept / before, 0.0, 1.0);
}

double SearchFilter::cumulative_pod() const { return -std::expm1(log_q_); }

StepRecord SearchFilter::observe_no_detection(double x, double y, double time) {
  const Scan scan{time, 0, Pose{x, y, 0.0}};
  return observe(std::span(&scan, 1));
}

StepRecord SearchFilter::observe(std::span<const Scan> scans) { return observe(scans, {}); }

StepRecord SearchFilter::observe(std::span<const Scan> scans, std::span<double> shares) {
  for (const Scan& s : scans) (void)detection(s.searcher);  // every searcher known, before any change
  if (!shares.empty() && shares.size() != scans.size())
    throw std::invalid_argument("SearchFilter::observe: " + std::to_string(shares.size()) + " shares for " +
                                std::to_string(scans.size()) + " scans");
  // What each scan alone would detect, before any is applied: the weights of the shares.
  if (shares.size() > 1)
    for (std::size_t k = 0; k < scans.size(); ++k)
      shares[k] = detections_[static_cast<std::size_t>(scans[k].searcher)]->detected_mass(
          belief_.grid(), std::as_const(belief_).cell_mass(), scans[k].pose.x, scans[k].pose.y);
  has_prediction_ = false;
  ++step_;
  // The detected mass over the total before the scan is 1 − q_k exactly, Eq. (5); computing it
  // directly keeps its precision when q_k is close to one. The scans are independent given the
  // target: applied one after another, their no-detection likelihoods multiply. The grid mass
  // after is the one before less what the scans removed: noted, not summed over the grid.
  const double grid_before = belief_.grid_mass();
  const double total_before = grid_before + belief_.outside_mass();
  auto& mass = belief_.cell_mass();
  double removed = 0.0;
  for (const Scan& s : scans)
    removed += detections_[static_cast<std::size_t>(s.searcher)]->apply_no_detection(belief_.grid(), mass,
                                                                                     s.pose.x, s.pose.y);
  belief_.note_grid_mass(std::max(0.0, grid_before - removed));
  const double detected = total_before > 0.0 ? removed / total_before : 0.0;
  const double time = scans.empty() ? time_ : scans.front().time;
  const double q = 1.0 - detected;
  StepRecord rec;
  rec.step = step_;
  rec.time = time;
  rec.no_detection = q;
  const double q_prev = std::exp(log_q_);
  rec.first_detection = q_prev * detected;  // Eq. (8)
  if (q > 0.0) {
    log_q_ += std::log1p(-detected);  // Eq. (6), in log space
    // Eq. (2)–(3), K = 1 / q_k, is left to the next prediction's pass (the belief's total carries
    // it), unless the total nears underflow.
    if (belief_.total_mass() < kNormaliseBelow) belief_.normalize();
  } else {
    // Certain detection: no target can remain undetected. The conditional belief is undefined;
    // the (zero) masses are kept and Q_k becomes exactly zero.
    log_q_ = -std::numeric_limits<double>::infinity();
  }
  rec.log_no_detection = log_q_;
  rec.cumulative_pod = 0.0 - std::expm1(log_q_);  // Eq. (7); 0 − 0 is +0, where −expm1(0) is −0
  const double total_after = belief_.total_mass();
  rec.outside_mass = total_after > 0.0 ? belief_.outside_mass() / total_after : belief_.outside_mass();
  if (shares.size() == 1) {
    shares[0] = rec.first_detection;
  } else if (!shares.empty()) {
    double alone = 0.0;
    for (double a : shares) alone += a;
    for (double& a : shares) a = alone > 0.0 ? rec.first_detection * (a / alone) : 0.0;
  }
  return rec;
}

double SearchFilter::observe_detection(double x, double y) {
  return observe_detection(Scan{time_, 0, Pose{x, y, 0.0}});
}

double SearchFilter::observe_detection(const Scan& scan) {
  const DetectionTable& table = detection(scan.searcher);
  has_prediction_ = false;
  auto& mass = belief_.cell_mass();
  const double total_before = belief_.total_mass();
  const double p = table.apply_detection(belief_.grid(), mass, scan.pose.x, scan.pose.y) / total_before;
  belief_.set_outside_mass(0.0);  // a detection rules out the undetectable region
  if (p > 0.0) belief_.normalize();
  return p;
}

MeanTimeToDetection mean_time_to_detection(std::span<const StepRecord> steps, double dt, int tail_window) {
  MeanTimeToDetection m;
  for (const auto& s : steps) m.within_search += s.time * s.first_detection;
  if (steps.empty()) {
    m.undetected = 1.0;
    m.lower_bound = dt;
    m.estimate = std::numeric_limits<double>::infinity();
    return m;
  }
  const auto& last = steps.back();
  m.undetected = std::exp(last.log_no_detection);
  m.lower_bound = m.within_search + m.undetected * (last.time + dt);
  const std::size_t n =
      std::min<std::size_t>(steps.size(), static_cast<std::size_t>(std::max(1, tail_window)));
  double h = 0.0;
  for (std::size_t k = steps.size() - n; k < steps.size(); ++k) h += 1.0 - steps[k].no_detection;
  m.tail_hazard = h / static_cast<double>(n);
  if (m.undetected == 0.0) {
    m.estimate = m.within_search;
  } else if (m.tail_hazard > 0.0) {
    // Geometric tail: first detection after t_K at rate h per scan, E = t_K + dt / h.
    m.estimate = m.within_search + m.undetected * (last.time + dt / m.tail_hazard);
  } else {
    m.estimate = std::numeric_limits<double>::infinity();
  }
  return m;
}

}  // namespace castaway
