#include "castaway/core/searcher.hpp"

#include <stdexcept>
#include <utility>

namespace castaway {

void Searcher::validate() const {
  vehicle.validate();
  if (!detection) throw std::invalid_argument("searcher.sensor: a searcher needs a sensor (its detection table)");
}

Searcher make_searcher(const VehicleParameters& vehicle, std::shared_ptr<const DetectionTable> detection,
                       const Pose& start, std::string name) {
  return Searcher{std::move(name), vehicle, std::move(detection), start};
}

}  // namespace castaway
