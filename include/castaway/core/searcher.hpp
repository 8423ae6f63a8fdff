#pragma once
//! A searcher (one platform: its airframe, its sensor, its start) and a scan (one sweep of its
//! sensor at a time, from a pose).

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
  //! Throws std::invalid_argument naming the field: a valid vehicle and a detection table.
  void validate() const;
};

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
