#pragma once
//! What a search's coordinator adds while it runs (the search console's operator inputs), read
//! from a JSON object by the scenario file's own rules: a sighting, a datum, an area another unit
//! searched, a contact, an aircraft joining, leaving or sent home, a request to plan again.

#include <optional>
#include <string>
#include <string_view>

#include "castaway/core/prior.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {

enum class InputKind {
  sighting,        //!< a new prior component (its weight and error) mixed into the belief
  datum,           //!< a new or moved datum: the belief becomes its prior
  area_searched,   //!< another unit searched an area with a probability of detection
  detection,       //!< a reported detection: the belief times the contact's density
  false_alarm,     //!< a contact that proved not to be the target
  add_vehicle,     //!< an aircraft joins the team
  remove_vehicle,  //!< an aircraft leaves the search
  send_home,       //!< an aircraft stops searching and returns to its base
  replan,          //!< plan the team again before the next step
};

//! "sighting", "area_searched", ... as requests write them.
[[nodiscard]] std::string to_string(InputKind kind);

struct OperatorInput {
  //! Limits of the fields.
  static constexpr std::size_t kMaxBytes = 64 * 1024;  //!< of the JSON text
  static constexpr std::size_t kMaxLabelLength = 100;  //!< of `unit` and `name`

  InputKind kind = InputKind::replan;
  //! When it applies, on the mission clock [s]: at the first step boundary at or after it. Unset:
  //! now. Written as seconds or, where the scenario has mission.start_time, as an ISO 8601 time.
  std::optional<double> time;
  //! sighting and datum: the prior (`prior`); area_searched: the area (`area`, a rectangle or
  //! polygon prior); detection and false_alarm: the contact's position density (`contact`, a
  //! gaussian or datum_point prior). Each written as a scenario's `prior:` section.
  Prior distribution;
  double weight = 1.0;  //!< sighting: its share of the belief after it, in (0, 1]
  //! area_searched, false_alarm: the probability that the other unit (or the investigation)
  //! would have found the target there, in (0, 1].
  double pod = 1.0;
  std::string unit;     //!< area_searched: who searched it (a label)
  std::string name;     //!< remove_vehicle, send_home: the aircraft (a name of the team)
  VehicleSpec vehicle;  //!< add_vehicle: as an item of the scenario's `vehicles:` list
};

//! Reads one operator input from `json`, a JSON object, for a search of `scenario` (its local
//! frame for {latitude, longitude} positions, its start time for ISO 8601 times, its duration).
//! Throws ScenarioError naming `source`, the field (as the request writes it: "prior.error_nm",
//! "vehicle.speed") and the constraint: malformed JSON, a text over kMaxBytes, an unknown kind or
//! field, a field missing, a value out of its range. What depends on the search's state (a name of
//! the team, a position on the grid now, a time not yet passed) is checked where it is applied.
[[nodiscard]] OperatorInput parse_operator_input(const Scenario& scenario, std::string_view json,
                                                 const std::string& source = "request");

}  // namespace castaway
