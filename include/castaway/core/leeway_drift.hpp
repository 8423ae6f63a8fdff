#pragma once
//! A drifting object's motion through wind and current that vary over the area and the hours: its
//! leeway by object class (castaway/core/leeway.hpp) plus the surface current, predicted on a
//! belief with one layer per crosswind branch and one for the objects stranded on the coast
//! (docs/model.md, "Leeway drift on the grid").

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/field.hpp"
#include "castaway/core/grid.hpp"
#include "castaway/core/leeway.hpp"
#include "castaway/core/motion.hpp"

namespace castaway {

struct LeewayDriftParameters {
  //! Limits of validate(): the drift is applied at least every hour (a raft moves a few kilometres
  //! in an hour, and the fields change) and at most every second (the scan period's limit).
  static constexpr double kMinPredictionInterval = 1.0;     //!< [s]
  static constexpr double kMaxPredictionInterval = 3600.0;  //!< [s]
  //! Spacing of the points where the fields are sampled for the prediction [m]; the grid's cells in
  //! between interpolate them bilinearly. A forecast resolves kilometres (AROME-MetCoOp: 2.5 km), so
  //! 250 m loses nothing and spares sampling the files at every cell of a fine grid.
  static constexpr double kFieldSampleSpacing = 250.0;

  LeewayParameters leeway;  //!< the object class and its jibing rate
  //! When the object started drifting, on the mission clock [s]: the datum's time (−prior_age for a
  //! prior that holds at the datum), or the start of the distress window
  //! (SearchProblem::distress_window). Before it nothing moves; the intervals are counted from it.
  double drift_start = 0.0;
  //! When the objects' persistent leeway errors start to displace them, on average [s]: unset,
  //! drift_start. With a distress window, its midpoint: the belief's spread then grows as that of an
  //! object of the objects' mean age, (t − error_start)² C in a steady wind, short of their mean
  //! square age by the window's W² / 12 (docs/model.md, "A distress window"). The Monte Carlo truth
  //! counts each object's errors from its own start.
  std::optional<double> error_start;
  //! The prediction moves the mass once per interval of this length [s], counted from drift_start:
  //! the drift of [t0 + k Δ, t0 + (k + 1) Δ] is applied at the scan that holds its midpoint, so
  //! the belief at any time is the prediction at the nearest interval end (within Δ / 2 of the
  //! object's motion, 45 m at 0.3 m/s and the default), and the sub-cell part of the move, which
  //! the grid cannot hold, is paid once per interval instead of once per scan.
  double prediction_interval = 300.0;
  //! Throws ParameterError naming a field of LeewayParameters (see LeewayParameters::validate),
  //! LeewayDriftParameters.drift_start (finite), LeewayDriftParameters.error_start (finite, at or
  //! after drift_start) or LeewayDriftParameters.prediction_interval (in
  //! [kMinPredictionInterval, kMaxPredictionInterval]).
  void validate() const;
};

//! Leeway plus current on the grid. An object on branch b at x moves at
//!   v = current(x, t) + L_b(wind(x, t)) + (its persistent leeway error),
//! with L_b the class's mean leeway on that branch (mean_leeway_velocity) and the error's velocity
//! covariance C_b(wind) (leeway_velocity_covariance). Since an object keeps its errors, its
//! displacement error after a time a of drift has covariance a² C_b; the belief, one density per
//! layer, spreads each interval [a, a + Δ] of drift by (2 a Δ + Δ²) C_b, which gives each layer's
//! density exactly that covariance in a steady wind (the marginals of the objects' positions; a
//! Markov density cannot remember which objects drew which errors). Per layer and interval:
//!   1. each cell's mass moves by v Δ (v at the cell's centre and the interval's midpoint time),
//!      split over the four cells around the destination by the sub-cell fractions (f, 1 − f);
//!   2. it spreads by the interval's covariance less the f (1 − f) cells² per axis that step 1
//!      added (when that is negative, by none: the spread is then f (1 − f), within a cell), with
//!      a non-negative stencil along the three lattice directions of Selling's decomposition of the
//!      covariance (Fehrenbach and Mirebeau 2014), so that every covariance, however elongated
//!      across the grid's axes, is met exactly;
//!   3. the branches exchange the share 1 − exp(−rate Δ) of their mass (jibing).
//! Mass that step 1 would put on land stays in its cell in the stranded layer, which no longer moves
//! and stays searchable; mass that step 2 would put on land stays in its cell on its branch (the
//! spread is reflected at the coast, which the mean move reaches later); mass leaving the grid joins
//! the outside mass. Each branch moves on a thread of its own on grids of 20 000 cells or more.
//! Immutable; safe to use from several threads.
class LeewayDrift final : public MotionModel {
 public:
  //! The belief's layers (Belief::layer_count() == kLayers once predicted).
  static constexpr int kRight = 0;     //!< on the right crosswind branch
  static constexpr int kLeft = 1;      //!< on the left crosswind branch
  static constexpr int kStranded = 2;  //!< ashore: stays where it stranded
  static constexpr int kLayers = 3;

  //! `wind`: the 10 m wind [m/s] in frame axes; `current`: the surface current (null: none);
  //! `land`: where objects strand (null: none; a cell is land when its centre is, Area::cell_mask).
  //! Throws as parameters.validate() and std::invalid_argument when `wind` is null.
  LeewayDrift(LeewayDriftParameters parameters, std::shared_ptr<const VectorField> wind,
              std::shared_ptr<const VectorField> current = nullptr,
              std::shared_ptr<const Area> land = nullptr);

  //! The steps whose interval of scans [t, t + dt] holds interval midpoints move the mass over those
  //! intervals; the others are the identity. Throws FieldCoverageError (naming the field) where a
  //! field has no data at a cell's centre at an interval's midpoint.
  [[nodiscard]] Transition transition(const Grid& grid, double t, double dt) const override;
  [[nodiscard]] bool is_uniform() const override { return false; }
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] std::unique_ptr<MotionModel> clone() const override;
  //! A branch drawn with probability 1/2 each and the object's errors (sample_leeway_object).
  void start_target(SimulatedTarget& target, std::mt19937_64& rng) const override;
  //! Half on each branch, none stranded: as the prediction reads a belief without layers.
  [[nodiscard]] std::vector<double> new_object_shares() const override { return {0.5, 0.5, 0.0}; }
  //! The object's own velocity (current + its leeway with its errors, at its position and the step's
  //! midpoint time) over the step, then a jibe with probability jibe_probability(rate, dt). A step
  //! that would end on land leaves it where it was, stranded for good. No motion before drift_start.
  void move_target(SimulatedTarget& target, double t, double dt, std::mt19937_64& rng) const override;

  //! The mean velocity [m/s] and the velocity covariance of the leeway error {xx, xy, yy} [m²/s²] of
  //! the objects on `branch` at (x, y) at time t.
  struct LocalDrift {
    std::array<double, 2> velocity{0.0, 0.0};
    std::array<double, 3> covariance{0.0, 0.0, 0.0};
  };
  [[nodiscard]] LocalDrift local_drift(LeewayBranch branch, double x, double y, double t) const;

  [[nodiscard]] const LeewayDriftParameters& parameters() const { return parameters_; }
  [[nodiscard]] const LeewayClass& object_class() const { return *class_; }
  [[nodiscard]] const std::shared_ptr<const VectorField>& wind() const { return wind_; }
  [[nodiscard]] const std::shared_ptr<const VectorField>& current() const { return current_; }
  [[nodiscard]] const std::shared_ptr<const Area>& land() const { return land_; }

 private:
  struct Samplers;
  struct Accumulated;
  //! The samplers of the fields at the lattice of `grid` (kept for the last grid asked).
  std::shared_ptr<const Samplers> samplers(const Grid& grid) const;
  //! The share of interval k after error_start: 1 without one.
  [[nodiscard]] double error_share(long long k) const;
  //! ∫ E dt to the lattice's nodes at the start of interval k, kept in `samplers` (docs/model.md).
  std::shared_ptr<const Accumulated> accumulated_response(const Samplers& samplers, long long k) const;

  LeewayDriftParameters parameters_;
  const LeewayClass* class_;
  std::shared_ptr<const VectorField> wind_;
  std::shared_ptr<const VectorField> current_;
  std::shared_ptr<const Area> land_;
  mutable std::mutex kept_mutex_;
  mutable std::shared_ptr<const Samplers> kept_;
};

//! Selling's decomposition of a 2 × 2 covariance {xx, xy, yy} (positive semi-definite) into three
//! non-negative weights along lattice directions: covariance = Σ_k weight_k e_k e_kᵀ with e_k integer
//! vectors. Exact for a positive definite covariance; a semi-definite one is first widened by 1e-9
//! of its trace across its null direction. Empty weights for a zero covariance.
struct LatticeSpread {
  std::array<double, 3> weight{0.0, 0.0, 0.0};
  std::array<std::array<int, 2>, 3> direction{};
};
[[nodiscard]] LatticeSpread selling_decomposition(std::array<double, 3> covariance);

}  // namespace castaway
