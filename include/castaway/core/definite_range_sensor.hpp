#pragma once
//! The definite-range ("cookie-cutter") sensor of IAMSAR search planning: a target within range R
//! of the sensor is detected with probability p in each scan, one beyond it never.

#include <memory>
#include <string>

#include "castaway/core/sensor.hpp"

namespace castaway {

class DefiniteRangeSensor;

struct DefiniteRangeParameters {
  using Model = DefiniteRangeSensor;
  //! Limit of validate() on range [m]: 1000 km, beyond any sensor's horizon.
  static constexpr double kMaxRange = 1e6;

  double probability = 1.0;  //!< p, the detection probability of one scan within range
  double range = 500.0;      //!< R, the definite range [m]
  //! Throws ParameterError naming DefiniteRangeParameters.probability or DefiniteRangeParameters.range
  //! unless p is in (0, 1] and R in (0, kMaxRange].
  void validate() const;
};

//! P(D | r) = p for r <= R, 0 beyond. A straight track scanned every s = V dt along it sees a
//! target at lateral range x < R on n = 2 √(R² − x²) / s scans on average (the chord through the
//! range circle), so its lateral range curve is 1 − (1 − p)^n with n ∈ {⌊n⌋, ⌊n⌋ + 1} by the
//! track's phase (lateral_range_probability); with p = 1 and scans closer than the chord, the
//! IAMSAR rectangle of half-width R and the sweep width W = 2 R.
class DefiniteRangeSensor final : public SensorModel {
 public:
  //! Throws std::invalid_argument when `parameters` fail DefiniteRangeParameters::validate().
  explicit DefiniteRangeSensor(DefiniteRangeParameters parameters = {});
  [[nodiscard]] double detection_probability(double ground_range) const override;
  //! R below p, 0 at or above it: the likelihood is p out to R and nothing beyond.
  [[nodiscard]] double range_below(double threshold) const override;
  [[nodiscard]] std::string name() const override { return "definite_range"; }
  [[nodiscard]] std::unique_ptr<SensorModel> clone() const override;
  [[nodiscard]] const DefiniteRangeParameters& parameters() const { return p_; }
  //! The lateral range curve in closed form: the probability that one straight pass at speed
  //! `speed` [m/s], scanning every `dt` [s], detects a target at lateral range `x` [m], averaged
  //! over where along the track the scans fall.
  [[nodiscard]] double lateral_range_probability(double x, double speed, double dt) const;

 private:
  DefiniteRangeParameters p_;
};

}  // namespace castaway
