#include "castaway/core/definite_range_sensor.hpp"

#include <cmath>
#include <stdexcept>

#include "checks.hpp"

namespace castaway {

void DefiniteRangeParameters::validate() const {
  detail::require_in(probability, "DefiniteRangeParameters.probability", 0.0, false, 1.0, true);
  detail::require_in(range, "DefiniteRangeParameters.range", 0.0, false, kMaxRange, true, "m");
}

DefiniteRangeSensor::DefiniteRangeSensor(DefiniteRangeParameters parameters) : p_(parameters) {
  p_.validate();
}

double DefiniteRangeSensor::detection_probability(double ground_range) const {
  return ground_range <= p_.range ? p_.probability : 0.0;
}

double DefiniteRangeSensor::range_below(double threshold) const {
  return threshold < p_.probability ? p_.range : 0.0;
}

std::unique_ptr<SensorModel> DefiniteRangeSensor::clone() const {
  return std::make_unique<DefiniteRangeSensor>(*this);
}

double DefiniteRangeSensor::lateral_range_probability(double x, double speed, double dt) const {
  if (!(speed > 0.0) || !(dt > 0.0) || !std::isfinite(speed * dt))
    throw std::invalid_argument("lateral_range_probability: speed and dt must be finite numbers > 0");
  const double r = p_.range;
  if (!(std::abs(x) < r)) return 0.0;
  // Scans a distance s apart fall in a chord of length L either ⌊L/s⌋ or ⌊L/s⌋ + 1 times, the
  // second with probability frac(L/s) over a uniformly distributed phase.
  const double chord = 2.0 * std::sqrt(r * r - x * x);
  const double scans = chord / (speed * dt);
  const double whole = std::floor(scans);
  const double frac = scans - whole;
  const double miss = std::pow(1.0 - p_.probability, whole);
  return 1.0 - ((1.0 - frac) * miss + frac * miss * (1.0 - p_.probability));
}

}  // namespace castaway
