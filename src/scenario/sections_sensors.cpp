// The sensor section: one parser per sensor model, and the table of the models a file may name.
#include <string>
#include <string_view>

#include "castaway/core/definite_range_sensor.hpp"
#include "castaway/core/sensor.hpp"
#include "sections.hpp"

namespace castaway::detail {
namespace {

using K = KeyKind;
using namespace key_range;

SensorParameters parse_radar(const Reader& reader, const Mapping& map) {
  RadarParameters p;
  if (const auto* v = map.get("p_std")) p.p_std = reader.number(*v);
  if (const auto* v = map.get("d_std")) p.d_std = reader.number(*v);
  // > 0, not >= 0: at zero altitude Eq. (21) is infinite directly below the sensor.
  if (const auto* v = map.get("altitude")) p.altitude = reader.number(*v);
  if (const auto* v = map.get("alpha")) p.alpha = reader.number(*v);
  if (const auto* v = map.get("alpha_std")) p.alpha_std = reader.number(*v);
  return p;
}

SensorParameters parse_disc(const Reader& reader, const Mapping& map) {
  DiscParameters p;
  if (const auto* v = map.get("p_max")) p.p_max = reader.number(*v);
  if (const auto* v = map.get("radius")) p.radius = reader.number(*v);
  if (const auto* v = map.get("edge_width")) p.edge_width = reader.number(*v);
  return p;
}

SensorParameters parse_definite_range(const Reader& reader, const Mapping& map) {
  DefiniteRangeParameters p;
  if (const auto* v = map.get("probability")) p.probability = reader.number(*v);
  if (const auto* v = map.get("range")) p.range = reader.number(*v);
  return p;
}

}  // namespace

const std::vector<SensorType>& sensor_types() {
  static const std::vector<SensorType> types{
      {"radar",
       {{"sensor.p_std", "radar", K::number, open_closed(0, 1), "", "RadarParameters.p_std"},
        {"sensor.d_std", "radar", K::number, open_closed(0, RadarParameters::kMaxDistance), "m",
         "RadarParameters.d_std"},
        {"sensor.altitude", "radar", K::number, open_closed(0, RadarParameters::kMaxDistance), "m",
         "RadarParameters.altitude"},
        {"sensor.alpha", "radar", K::number, closed(0, RadarParameters::kMaxAttenuation), "1/m",
         "RadarParameters.alpha"},
        {"sensor.alpha_std", "radar", K::number, closed(0, RadarParameters::kMaxAttenuation), "1/m",
         "RadarParameters.alpha_std"}},
       parse_radar},
      {"disc",
       {{"sensor.p_max", "disc", K::number, open_closed(0, 1), "", "DiscParameters.p_max"},
        {"sensor.radius", "disc", K::number, closed(0, DiscParameters::kMaxRange), "m",
         "DiscParameters.radius"},
        {"sensor.edge_width", "disc", K::number, open_closed(0, DiscParameters::kMaxRange), "m",
         "DiscParameters.edge_width"}},
       parse_disc},
      {"definite_range",
       {{"sensor.probability", "definite_range", K::number, open_closed(0, 1), "",
         "DefiniteRangeParameters.probability"},
        {"sensor.range", "definite_range", K::number, open_closed(0, DefiniteRangeParameters::kMaxRange), "m",
         "DefiniteRangeParameters.range"}},
       parse_definite_range},
  };
  return types;
}

SensorSpec parse_sensor(const Reader& reader, const Located& at, std::string_view section) {
  const Mapping map = reader.mapping(at);
  const SensorType* type = &sensor_types().front();  // the paper's radar unless named
  if (const auto* v = map.get("type")) {
    std::vector<std::pair<std::string_view, const SensorType*>> names;
    for (const auto& t : sensor_types()) names.emplace_back(t.name, &t);
    type = reader.choice<const SensorType*>(*v, names);
  }
  const std::string name(type->name);
  reader.allow(map, section, name, "for a " + name + " sensor");
  SensorSpec spec{type->parse(reader, map)};
  reader.backstop(
      at.key_line, at.key, [&] { (void)spec.model.make(); }, &map);
  if (const auto* v = map.get("threshold")) spec.threshold = reader.number(*v);
  return spec;
}

}  // namespace castaway::detail
