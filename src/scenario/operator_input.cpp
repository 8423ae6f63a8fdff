// Operator inputs (operator_input.hpp): a JSON object checked as strict JSON, then read by the
// scenario file's YAML reader and section parsers (JSON is YAML), so that a sighting's prior or a
// new aircraft is refused exactly where a scenario file would be.
#include "castaway/scenario/operator_input.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sections.hpp"
#include "yaml_reader.hpp"

namespace castaway {

using namespace detail;

namespace {

struct KindName {
  InputKind kind;
  std::string_view name;
  std::vector<std::string_view> keys;  // besides kind and time
};

const std::vector<KindName>& kinds() {
  static const std::vector<KindName> table{
      {InputKind::sighting, "sighting", {"prior", "weight"}},
      {InputKind::datum, "datum", {"prior"}},
      {InputKind::area_searched, "area_searched", {"area", "pod", "unit"}},
      {InputKind::detection, "detection", {"contact"}},
      {InputKind::false_alarm, "false_alarm", {"contact", "pod"}},
      {InputKind::add_vehicle, "add_vehicle", {"vehicle"}},
      {InputKind::remove_vehicle, "remove_vehicle", {"name"}},
      {InputKind::send_home, "send_home", {"name"}},
      {InputKind::replan, "replan", {}},
  };
  return table;
}

//! Runs `parse`, which reads the field written `written` under the scenario key `parsed_as` (the
//! section whose grammar it follows), and reports its errors at the field as written.
template <class Parse>
auto as_written(const std::string& written, const std::string& parsed_as, Parse&& parse) {
  try {
    return parse();
  } catch (const ScenarioError& e) {
    std::string key = e.key();
    if (key.starts_with(parsed_as)) key = written + key.substr(parsed_as.size());
    throw ScenarioError(e.file(), e.line(), key, e.constraint());
  }
}

const Located& required(const Reader& reader, const Mapping& map, std::string_view name,
                        std::string_view kind, std::string_view what) {
  const Located* v = map.get(name);
  if (!v)
    reader.fail(
        map.self.line, std::string(name),
        "a " + std::string(kind) + " input needs its " + std::string(name) + ": " + std::string(what));
  return *v;
}

//! A prior as a scenario's `prior:` section writes it, at field `written`.
Prior read_prior(const Reader& reader, const Located& at, const std::string& written) {
  return as_written(written, "prior", [&] {
    PriorTime time;
    Located as_prior = at;
    as_prior.key = "prior";
    Prior prior = parse_prior(reader, as_prior, time);
    if (time.time || time.distress_until)
      reader.fail(time.line > 0 ? time.line : at.line, "prior.time",
                  "an input holds from its own `time` (give that instead)");
    return prior;
  });
}

double probability(const Reader& reader, const Located& at) {
  return reader.number(at, key_range::open_closed(0.0, 1.0));
}

}  // namespace

std::string to_string(InputKind kind) {
  for (const auto& k : kinds())
    if (k.kind == kind) return std::string(k.name);
  return "unknown";
}

OperatorInput parse_operator_input(const Scenario& scenario, std::string_view json,
                                   const std::string& source) {
  Reader reader(source);
  if (json.size() > OperatorInput::kMaxBytes)
    reader.fail(0, "",
                "is larger than " + std::to_string(OperatorInput::kMaxBytes / 1024) +
                    " KiB: an input is a small JSON object");
  try {
    const nlohmann::json parsed = nlohmann::json::parse(json);
    if (!parsed.is_object()) reader.fail(1, "", "must be a JSON object {\"kind\": ..., ...}");
  } catch (const nlohmann::json::parse_error& e) {
    reader.fail(0, "", std::string("is not JSON: ") + e.what());
  }
  if (scenario.origin) reader.set_frame(geo::LocalFrame(*scenario.origin));
  const std::string text(json);
  const YAML::Node document = load_document(reader, text);
  const Mapping map = reader.mapping(at_value(document, "", line_of(document.Mark())));

  OperatorInput input;
  const Located* kind_at = map.get("kind");
  if (!kind_at)
    reader.fail(map.self.line, "kind", "an input needs its kind (sighting, datum, area_searched, ...)");
  std::vector<std::pair<std::string_view, InputKind>> choices;
  for (const auto& k : kinds()) choices.emplace_back(k.name, k.kind);
  input.kind =
      reader.choice<InputKind>(*kind_at, std::span<const std::pair<std::string_view, InputKind>>(choices));
  const KindName& kind =
      *std::find_if(kinds().begin(), kinds().end(), [&](const KindName& k) { return k.kind == input.kind; });
  std::vector<std::string_view> allowed{"kind", "time"};
  allowed.insert(allowed.end(), kind.keys.begin(), kind.keys.end());
  for (const auto& entry : map.entries)
    if (std::find(allowed.begin(), allowed.end(), entry.name) == allowed.end())
      reader.fail(
          entry.value.key_line, entry.value.key,
          "unknown field for a " + std::string(kind.name) + " input (allowed: " + join(allowed) + ")");

  if (const Located* t = map.get("time")) {
    const NumberRange within = key_range::closed(0.0, scenario.duration);
    if (t->node.IsScalar() && !tagged_as_string(t->node) &&
        parse_number(t->node.Scalar()).kind != ScalarKind::other) {
      input.time = reader.number(*t, within);
    } else {
      if (!scenario.start_time)
        reader.fail(
            *t,
            "must be a time on the mission clock [s] (the scenario has no mission.start_time for a date)" +
                got(t->node));
      const double seconds = geo::seconds_between(*scenario.start_time, reader.utc_time(*t));
      if (!within.contains(seconds))
        reader.fail(*t,
                    "must lie within the mission, " + geo::format_utc_time(*scenario.start_time) + " to " +
                        geo::format_utc_time(geo::UtcTime{scenario.start_time->seconds + scenario.duration}) +
                        got(t->node));
      input.time = seconds;
    }
  }

  const std::string name(kind.name);
  switch (input.kind) {
    case InputKind::sighting:
      input.distribution = read_prior(
          reader, required(reader, map, "prior", name, "a prior, as a scenario's prior: section"), "prior");
      input.weight =
          probability(reader, required(reader, map, "weight", name, "its share of the belief, in (0, 1]"));
      break;
    case InputKind::datum:
      input.distribution = read_prior(
          reader, required(reader, map, "prior", name, "a prior, as a scenario's prior: section"), "prior");
      break;
    case InputKind::area_searched: {
      const Located& area =
          required(reader, map, "area", name, "a rectangle or polygon, as a scenario's prior");
      input.distribution = read_prior(reader, area, "area");
      if (!std::holds_alternative<RectanglePrior>(input.distribution) &&
          !std::holds_alternative<PolygonPrior>(input.distribution))
        reader.fail(area, "must be an area: type rectangle (min, max) or polygon (vertices)");
      input.pod =
          probability(reader, required(reader, map, "pod", name, "the probability of detection, in (0, 1]"));
      if (const Located* u = map.get("unit"))
        input.unit = reader.label(*u, OperatorInput::kMaxLabelLength, false, true);
      break;
    }
    case InputKind::detection:
    case InputKind::false_alarm: {
      const Located& contact =
          required(reader, map, "contact", name, "its position and error: a gaussian or datum_point prior");
      input.distribution = read_prior(reader, contact, "contact");
      if (!std::holds_alternative<GaussianPrior>(input.distribution))
        reader.fail(contact, "must be a position with its error: type gaussian or datum_point");
      if (input.kind == InputKind::false_alarm)
        input.pod =
            probability(reader, required(reader, map, "pod", name,
                                         "how surely the investigation would have found it, in (0, 1]"));
      break;
    }
    case InputKind::add_vehicle: {
      const Located& vehicle = required(reader, map, "vehicle", name, "an aircraft, as an item of vehicles:");
      if (!vehicle.node.IsMap())
        reader.fail(vehicle, "must be a mapping, as an item of vehicles:" + got(vehicle.node));
      if (!vehicle.node["name"]) reader.fail(vehicle, "a new aircraft needs its name (vehicle.name)");
      YAML::Node list(YAML::NodeType::Sequence);
      list.push_back(vehicle.node);
      input.vehicle = as_written("vehicle", "vehicles[0]", [&] {
        std::vector<VehicleLines> lines;
        return parse_vehicles(reader, Located{list, "vehicles", vehicle.line, vehicle.key_line}, lines,
                              scenario.start_time)
            .front();
      });
      break;
    }
    case InputKind::remove_vehicle:
    case InputKind::send_home:
      input.name = reader.label(required(reader, map, "name", name, "the aircraft's name"),
                                OperatorInput::kMaxLabelLength, false, true);
      break;
    case InputKind::replan:
      break;
  }
  return input;
}

}  // namespace castaway
