#include "castaway/core/vehicle.hpp"

#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "checks.hpp"

namespace castaway {
namespace {
std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

void VehicleParameters::validate() const {
  detail::require_in(speed, "VehicleParameters.speed", 0.0, false, kMaxSpeed, true, "m/s");
  detail::require_in(max_turn_rate, "VehicleParameters.max_turn_rate", 0.0, false, kMaxTurnRate, true,
                     "rad/s");
  if (min_speed)
    detail::require_in(*min_speed, "VehicleParameters.min_speed", 0.0, true, kMaxSpeed, true, "m/s");
  if (max_speed)
    detail::require_in(*max_speed, "VehicleParameters.max_speed", 0.0, true, kMaxSpeed, true, "m/s");
  if (min_speed && max_speed && *max_speed < *min_speed)
    throw ParameterError("VehicleParameters.max_speed", "must be >= min_speed [m/s]");
  if (min_speed && speed < *min_speed)
    throw ParameterError("VehicleParameters.speed", "must be >= min_speed (" + format(*min_speed) + " m/s)");
  if (max_speed && speed > *max_speed)
    throw ParameterError("VehicleParameters.speed", "must be <= max_speed (" + format(*max_speed) + " m/s)");
}

Pose advance(const Pose& pose, double turn_rate, double speed, double dt) {
  // Eq. (13)–(15): chord of length 2V/u sin(u dt/2) along the mean heading θ + u dt/2.
  const double half_turn = 0.5 * turn_rate * dt;
  const double chord = speed * dt * sinc(half_turn);
  const double mid_heading = pose.heading + half_turn;
  return Pose{pose.x + chord * std::cos(mid_heading), pose.y + chord * std::sin(mid_heading),
              std::remainder(pose.heading + turn_rate * dt, 2.0 * std::numbers::pi)};
}

}  // namespace castaway
