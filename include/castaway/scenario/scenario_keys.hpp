#pragma once
//! The keys of the scenario format (docs/scenario.md) as data: where each may be written, what it
//! holds and, for numbers, the range it must lie in. The parser takes its allowed keys and ranges
//! from here, the docs list the same ranges, and the tests sweep every key listed.

#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace castaway {

enum class KeyKind {
  section,  //!< a mapping of keys
  text,     //!< a string shown to people (name, description)
  choice,   //!< one word of a fixed set (type, motion, pattern, objective, ...)
  boolean,  //!< true or false
  number,   //!< a finite number in `range`
  integer,  //!< an integer in `range`
  seed,     //!< an integer in [0, 2^64 − 1]
  point,    //!< [x, y], each a number in `range`
  pair,     //!< [a, b], each a number in `range`
  matrix,   //!< [[xx, xy], [yx, yy]], each entry a number in `range`
  times,    //!< a list of times [s], each a number in `range` (and within the mission)
  points,   //!< a list of points [[x, y], ...], each coordinate in `range`
  list,     //!< a list of mappings (the keys of `path` + "[]")
  //! an ISO 8601 date-time with its zone, e.g. 2016-01-14T00:30:00Z (geo::parse_utc_time)
  date_time,
  //! a file's path, relative to the scenario file's folder (the only keys that name files)
  path,
};

//! An interval of the real line, each end open or closed; infinite ends are left out.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  double max = std::numeric_limits<double>::infinity();
  bool max_inclusive = true;
  [[nodiscard]] bool contains(double value) const;
  //! " in (0, 150]", " >= 0", " <= 1", or "" for every finite number.
  [[nodiscard]] std::string describe() const;
};

//! Ranges as the table of keys writes them.
namespace key_range {
inline constexpr NumberRange closed(double lo, double hi) { return {lo, true, hi, true}; }
inline constexpr NumberRange open_closed(double lo, double hi) { return {lo, false, hi, true}; }
inline constexpr NumberRange closed_open(double lo, double hi) { return {lo, true, hi, false}; }
inline constexpr NumberRange open(double lo, double hi) { return {lo, false, hi, false}; }
inline constexpr NumberRange any() { return {}; }
}  // namespace key_range

struct ScenarioKey {
  std::string_view path;      //!< dotted; list items as []: "prior.components[].weight"
  std::string_view variants;  //!< values of the section's choice key it belongs to, '|'-separated ("" = any)
  KeyKind kind;
  NumberRange range{};      //!< numbers: the value, or each item of a point, pair, matrix, times or points
  std::string_view unit{};  //!< SI unit of the number, or degrees for keys ending in _deg
  //! The library's fields this key sets, '|'-separated ("RadarParameters.p_std"): a
  //! ParameterError naming one of them is reported at this key.
  std::string_view fields{};
};

//! Every key of the format, sections first, in the order of docs/scenario.md.
[[nodiscard]] const std::vector<ScenarioKey>& scenario_keys();
//! The key at `path` (list indices written [] or [n]; an item of a point, matrix or list of times
//! is its key's own range); nullptr when there is none.
[[nodiscard]] const ScenarioKey* find_scenario_key(std::string_view path);
//! The key a ParameterError's `field` is reported at: a key that sets the field (of several, the
//! first for which `written` is true, else the first), else the section of a key that sets another
//! field of the same type ("RadarParameters" → "sensor"); empty when no key knows the type.
[[nodiscard]] std::string key_of_field(std::string_view field,
                                       const std::function<bool(std::string_view)>& written = {});
//! The names of the keys a section (its path: "" for the top level, "grid", "prior.components[]",
//! "vehicle.start") allows when its choice key has the value `variant` (empty for sections without).
[[nodiscard]] std::vector<std::string_view> allowed_keys(std::string_view section,
                                                         std::string_view variant = "");

}  // namespace castaway
