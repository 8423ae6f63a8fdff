#include "castaway/core/searcher.hpp"

#include <stdexcept>
#include <utility>

#include "castaway/core/parameter_error.hpp"

namespace castaway {

void Searcher::validate() const {
  vehicle.validate();
  if (!detection)
    throw ParameterError("Searcher.detection", "a searcher needs a sensor (its detection table)");
}

Searcher make_searcher(const VehicleParameters& vehicle, std::shared_ptr<const DetectionTable> detection,
                       const Pose& start, std::string name) {
  return Searcher{std::move(name), vehicle, std::move(detection), start};
}

}  // namespace castaway
