#pragma once
//! A searcher (one platform: its airframe, its sensor, its start) and a scan (one sweep of its
//! sensor at a time, from a pose).

#include <limits>
#include <memory>
#include <string>

#include "castaway/core/sensor.hpp"
#include "castaway/core/vehicle.hpp"

namespace castaway {

struct Searcher {
  std::string name = "searcher";  //!< a label in outputs
  VehicleParameters vehicle;
  //! The sensor's detection likelihood, tabulated for the filter (DetectionTable of its model).
  std::shared_ptr<const DetectionTable> detection;
  Pose start;
  //! When it enters the search, from the start of the mission [s]: it waits at its start until
  //! then, neither moving nor scanning.
  double launch_time = 0.0;
  //! How long it searches once launched [s]; it leaves (stops moving and scanning) when the time
  //! is up. Infinite: to the end of the mission.
  double endurance = std::numeric_limits<double>::infinity();
  //! Its altitude [m]: which no-fly zones apply to it (NoFlyZone::floor, ceiling); nothing else
  //! depends on it (a sensor keeps its own height).
  double altitude = kDefaultAltitude;
  static constexpr double kDefaultAltitude = 300.0;  //!< [m]
  //! Throws std::invalid_argument naming the field: a valid vehicle, a detection table, a finite
  //! launch time >= 0, an endurance > 0 and a finite altitude.
  void validate() const;
  //! Whether it flies (moves and scans at the end) the step from `time` to `time` + `dt` [s].
  [[nodiscard]] bool flies(double time, double dt) const;
};

//! Whether a searcher launched at `launch_time` with `endurance` [s] flies the step from `time`
//! to `time` + `dt`: the step starts at or after the launch and ends by the end of its endurance
//! (both to 1e-9 of a step, so that steps of 0.1 s count as a clock would).
[[nodiscard]] bool flies_during(double launch_time, double endurance, double time, double dt);

//! One sweep of a searcher's sensor. The scans of one step are independent given the target, so
//! the filter applies them one after another (the product of their no-detection likelihoods).
struct Scan {
  double time = 0.0;  //!< [s] from the start of the mission
  int searcher = 0;   //!< index of the searcher in the team
  Pose pose;          //!< where the sensor swept from
};

//! A team of one searcher.
[[nodiscard]] Searcher make_searcher(const VehicleParameters& vehicle,
                                     std::shared_ptr<const DetectionTable> detection, const Pose& start,
                                     std::string name = "searcher");

}  // namespace castaway
