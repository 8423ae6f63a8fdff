#include "castaway/core/searcher.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "castaway/core/parameter_error.hpp"

namespace castaway {

void Searcher::validate() const {
  vehicle.validate();
  if (!detection)
    throw ParameterError("Searcher.detection", "a searcher needs a sensor (its detection table)");
  if (!(launch_time >= 0.0 && std::isfinite(launch_time)))
    throw ParameterError("Searcher.launch_time", "must be a finite time >= 0 s");
  if (!(endurance > 0.0))
    throw ParameterError("Searcher.endurance", "must be > 0 s (infinite: to the end of the mission)");
  if (!std::isfinite(altitude)) throw ParameterError("Searcher.altitude", "must be a finite altitude [m]");
}

bool Searcher::flies(double time, double dt) const { return flies_during(launch_time, endurance, time, dt); }

bool flies_during(double launch_time, double endurance, double time, double dt) {
  const double slack = 1e-9 * dt;
  if (time < launch_time - slack) return false;
  return time + dt <= launch_time + endurance + slack;
}

Searcher make_searcher(const VehicleParameters& vehicle, std::shared_ptr<const DetectionTable> detection,
                       const Pose& start, std::string name) {
  return Searcher{std::move(name), vehicle, std::move(detection), start};
}

}  // namespace castaway
