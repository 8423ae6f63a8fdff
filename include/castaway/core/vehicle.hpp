#pragma once
//! Constant-speed, turn-rate-limited vehicle, Eq. (13)–(17).

#include <cmath>
#include <numbers>
#include <optional>

namespace castaway {

struct Pose {
  double x = 0.0;        //!< east [m]
  double y = 0.0;        //!< north [m]
  double heading = 0.0;  //!< direction of travel, counter-clockwise from east [rad]
};

struct VehicleParameters {
  //! Limits of validate(). 1000 m/s is about Mach 3, beyond any search aircraft; a turn rate of
  //! 2π rad/s already turns a full circle in one second (a 1 s scan cannot resolve more).
  static constexpr double kMaxSpeed = 1000.0;                     //!< of speed, min_speed, max_speed [m/s]
  static constexpr double kMaxTurnRate = 2.0 * std::numbers::pi;  //!< [rad/s]

  double speed = 50.0;  //!< constant ground speed V [m/s]
  //! Largest turn-rate magnitude [rad/s]. The paper's 1.1607 rad/s is a 6 g coordinated turn at
  //! 50 m/s: g √(n² − 1) / V with n = 6.
  double max_turn_rate = 1.1607;
  std::optional<double> min_speed;  //!< stall-side limit of the airframe [m/s], if known
  std::optional<double> max_speed;  //!< upper limit of the airframe [m/s], if known
  void validate() const;
};

//! Pose after holding the turn rate `turn_rate` [rad/s] for `dt` [s] at speed `speed` [m/s].
//! Eq. (13)–(15), written with sin(a)/a so that it is exact and continuous as u → 0 (Eq. (16)–(17)).
[[nodiscard]] Pose advance(const Pose& pose, double turn_rate, double speed, double dt);

//! sin(a)/a, exact near zero by its Taylor series.
[[nodiscard]] inline double sinc(double a) {
  if (std::abs(a) < 1e-4) {
    const double a2 = a * a;
    return 1.0 - a2 / 6.0 * (1.0 - a2 / 20.0);
  }
  return std::sin(a) / a;
}

}  // namespace castaway
