#pragma once
// Internal to castaway::scenario: the YAML mechanics of the scenario format. Numbers as YAML 1.2's
// core schema writes them, values located at their key and line, typed reads that refuse with the
// file, line, key and constraint (Reader), and the guards that keep yaml-cpp 0.7 from looping on
// malformed input (load_document). The section parsers build on it; tests/test_yaml_reader.cpp
// tests it on its own.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/utc_time.hpp"
#include "castaway/scenario/scenario.hpp"
#include "castaway/scenario/scenario_keys.hpp"
#include "scenario_detail.hpp"

namespace castaway::detail {

//! Largest scenario accepted: a scenario is a small text file, and its text is echoed in every
//! output.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;
//! Longest name (a label in outputs and figure titles) and description, in characters.
inline constexpr std::size_t kMaxNameLength = 100;
inline constexpr std::size_t kMaxDescriptionLength = 10000;

//! Offset of the first byte where `text` stops being UTF-8 (RFC 3629: no overlong form, no
//! surrogate, nothing beyond U+10FFFF), or npos. Code points go to `out` when given.
[[nodiscard]] std::size_t invalid_utf8_at(std::string_view text, std::u32string* out = nullptr);
//! The first character a label may not hold: a control character (C0, DEL, C1; with
//! `line_breaks`, line breaks and tabs are allowed) or an invisible one that reorders or hides text.
[[nodiscard]] std::optional<char32_t> forbidden_character(const std::u32string& text, bool line_breaks);
//! "U+202E".
[[nodiscard]] std::string code_point_name(char32_t c);
//! "a, b, c".
[[nodiscard]] std::string join(const std::vector<std::string_view>& words);
//! YAML 1.2 core-schema decimal: [-+]? ( \.[0-9]+ | [0-9]+ (\.[0-9]*)? ) ([eE][-+]?[0-9]+)?
[[nodiscard]] bool looks_like_decimal(std::string_view s);
//! [-+]? [0-9]+
[[nodiscard]] bool looks_like_integer(std::string_view s);
//! .inf, -.inf, .nan and the spellings without the dot that strtod would take.
[[nodiscard]] bool looks_like_non_finite(std::string_view s);

enum class ScalarKind { number, non_finite, other };

struct ParsedNumber {
  ScalarKind kind = ScalarKind::other;
  double value = 0.0;
};

//! A scalar read as a number: too small for a double reads as zero, too large as infinite.
[[nodiscard]] ParsedNumber parse_number(std::string_view s);
//! A quoted scalar, or one with an explicit non-numeric tag, is a string even if it looks numeric.
[[nodiscard]] bool tagged_as_string(const YAML::Node& node);
//! The tags castaway honours: none, "!" and the core schema's (!!str, !!int, !!float, ...).
[[nodiscard]] bool known_tag(const std::string& tag);
//! "tag:yaml.org,2002:binary" as written: "!!binary".
[[nodiscard]] std::string tag_as_written(const std::string& tag);
//! How a value reads in a message: " (got X)".
[[nodiscard]] std::string got(const YAML::Node& node);
//! The range of a key, from the table of keys (scenario_keys.hpp); std::logic_error if missing.
[[nodiscard]] const NumberRange& range_of(const std::string& key);
//! 1-based line of a mark; 0 when unknown.
[[nodiscard]] int line_of(const YAML::Mark& mark);

//! A value in the input: the node, its dotted key path, and where it sits.
struct Located {
  YAML::Node node;
  std::string key;   //!< dotted path, e.g. "sensor.altitude" or "mission.report_times[2]"
  int line = 0;      //!< line of the value (that of its key when the value is empty)
  int key_line = 0;  //!< line of the key naming it: where a section's own errors point
};

inline Located at_value(YAML::Node node, std::string key, int key_line) {
  int line = key_line;
  if (!node.IsNull()) {
    const int value_line = line_of(node.Mark());
    if (value_line > 0) line = value_line;
  }
  return {std::move(node), std::move(key), line, key_line};
}

struct Entry {
  std::string name;
  Located value;
};

struct Mapping {
  Located self;
  std::vector<Entry> entries;  //!< in the order written

  [[nodiscard]] const Located* get(std::string_view name) const {
    for (const auto& entry : entries)
      if (entry.name == name) return &entry.value;
    return nullptr;
  }
  //! Position of a key in the input, or npos.
  [[nodiscard]] std::size_t position(std::string_view name) const {
    for (std::size_t k = 0; k < entries.size(); ++k)
      if (entries[k].name == name) return k;
    return std::string::npos;
  }
};

inline std::string child_key(const std::string& parent, std::string_view name) {
  return parent.empty() ? std::string(name) : parent + "." + std::string(name);
}

inline std::string element_key(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// ---------------------------------------------------------------------------------------------
// The reader: typed access with located errors

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[nodiscard]] const std::string& source() const { return source_; }

  [[noreturn]] void fail(int line, const std::string& key, const std::string& constraint) const {
    throw ScenarioError(source_, line, key, constraint);
  }
  [[noreturn]] void fail(const Located& at, const std::string& constraint) const {
    fail(at.line, at.key, constraint);
  }

  //! Runs a struct's own validate() as a backstop behind the per-key checks. Its message, when it
  //! reads "section.key: constraint", is reported at that key if the section wrote it, else at
  //! the section.
  void backstop(int line, const std::string& section, const std::function<void()>& validate,
                const Mapping* map = nullptr) const {
    try {
      validate();
    } catch (const std::logic_error& e) {
      const auto [key,
                  constraint] = split_error(e, section, /*any_section=*/false, [&](std::string_view path) {
        return map && path.starts_with(section + ".") && map->get(path.substr(section.size() + 1)) != nullptr;
      });
      int key_line = line;
      if (map && key.size() > section.size()) {
        if (const Located* v = map->get(std::string_view(key).substr(section.size() + 1))) key_line = v->line;
      }
      fail(key_line, key, constraint);
    }
  }

  [[nodiscard]] Mapping mapping(const Located& at) const {
    if (!at.node.IsMap()) fail(at, "must be a mapping of keys" + got(at.node));
    Mapping map{at, {}};
    std::set<std::string> seen;
    for (auto it = at.node.begin(); it != at.node.end(); ++it) {
      const YAML::Node key = it->first;  // copies: `it->` yields a temporary proxy
      const YAML::Node value = it->second;
      const int key_line = line_of(key.Mark()) > 0 ? line_of(key.Mark()) : at.line;
      if (!key.IsScalar()) fail(key_line, at.key, "keys must be plain words" + got(key));
      const std::string name = key.Scalar();
      if (!seen.insert(name).second) {
        const Located* first = map.get(name);
        fail(key_line, child_key(at.key, name),
             "duplicate key (first given on line " + std::to_string(first->key_line) + ")");
      }
      map.entries.push_back({name, at_value(value, child_key(at.key, name), key_line)});
    }
    return map;
  }

  //! Rejects keys outside `allowed`. `what` qualifies the message ("for a disc sensor").
  //! Rejects keys the table of keys does not allow in `section` ("grid", "prior.components[]") for
  //! the value `variant` of its choice key.
  void allow(const Mapping& map, std::string_view section, std::string_view variant = "",
             const std::string& what = "") const {
    const std::vector<std::string_view> allowed = allowed_keys(section, variant);
    for (const auto& entry : map.entries) {
      if (std::find(allowed.begin(), allowed.end(), entry.name) == allowed.end()) {
        fail(entry.value.key_line, entry.value.key,
             "unknown key" + (what.empty() ? "" : " " + what) + " (allowed: " + join(allowed) + ")");
      }
    }
  }

  //! A number in the range the table of keys gives its key.
  [[nodiscard]] double number(const Located& at) const { return number(at, range_of(at.key)); }

  [[nodiscard]] double number(const Located& at, const NumberRange& range) const {
    const std::string constraint = "must be a number" + range.describe();
    if (!at.node.IsScalar() || tagged_as_string(at.node)) fail(at, constraint + got(at.node));
    const ParsedNumber parsed = parse_number(at.node.Scalar());
    if (parsed.kind == ScalarKind::other) fail(at, constraint + got(at.node));
    if (at.node.Tag() == "tag:yaml.org,2002:int" && !looks_like_integer(at.node.Scalar()))
      fail(at, "is tagged !!int but is not an integer" + got(at.node));
    if (parsed.kind == ScalarKind::non_finite) {
      fail(at, "must be a finite number" + range.describe() + got(at.node));
    }
    if (!range.contains(parsed.value)) fail(at, constraint + got(at.node));
    return parsed.value;
  }

  //! An integer in the range the table of keys gives its key.
  [[nodiscard]] int integer(const Located& at) const {
    const NumberRange& range = range_of(at.key);
    const auto min = static_cast<long long>(range.min), max = static_cast<long long>(range.max);
    const std::string constraint = "must be an integer" + range.describe();
    if (!at.node.IsScalar() || tagged_as_string(at.node)) fail(at, constraint + got(at.node));
    std::string_view text = at.node.Scalar();
    if (!looks_like_integer(text) || at.node.Tag() == "tag:yaml.org,2002:float")
      fail(at, constraint + got(at.node));
    if (text.front() == '+') text.remove_prefix(1);
    long long value = 0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc{} || value < min || value > max) fail(at, constraint + got(at.node));
    return static_cast<int>(value);
  }

  [[nodiscard]] std::uint64_t unsigned_integer(const Located& at) const {
    const std::string constraint = "must be a non-negative integer";
    if (!at.node.IsScalar() || tagged_as_string(at.node)) fail(at, constraint + got(at.node));
    std::string_view text = at.node.Scalar();
    if (!looks_like_integer(text) || text.front() == '-') fail(at, constraint + got(at.node));
    if (text.front() == '+') text.remove_prefix(1);
    std::uint64_t value = 0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc{}) {
      fail(at,
           constraint + " <= " + std::to_string(std::numeric_limits<std::uint64_t>::max()) + got(at.node));
    }
    return value;
  }

  [[nodiscard]] std::string string(const Located& at) const {
    if (!at.node.IsScalar()) fail(at, "must be a string" + got(at.node));
    return at.node.Scalar();
  }

  //! Text shown to people (a name, a description): UTF-8 of at most `max_length` characters, none
  //! of them a control character or an invisible one; `line_breaks` allows line breaks and tabs.
  [[nodiscard]] std::string label(const Located& at, std::size_t max_length, bool line_breaks,
                                  bool non_empty) const {
    std::string text = string(at);
    std::u32string characters;
    if (invalid_utf8_at(text, &characters) != std::string_view::npos) fail(at, "must be UTF-8 text");
    if (non_empty && text.empty()) fail(at, "must not be empty");
    if (characters.size() > max_length) {
      fail(at, "must be at most " + std::to_string(max_length) + " characters long (got " +
                   std::to_string(characters.size()) + ")");
    }
    if (const auto c = forbidden_character(characters, line_breaks)) {
      fail(at, std::string("must not contain control or invisible characters") +
                   (line_breaks ? " other than line breaks and tabs" : "") + " (got " + code_point_name(*c) +
                   ")");
    }
    return text;
  }

  //! YAML 1.2 core-schema booleans only: yes, no, on and off are not booleans here.
  [[nodiscard]] bool boolean(const Located& at) const {
    const std::string& tag = at.node.Tag();
    if (at.node.IsScalar() && (tag == "?" || tag == "tag:yaml.org,2002:bool")) {
      const std::string& text = at.node.Scalar();
      if (text == "true" || text == "True" || text == "TRUE") return true;
      if (text == "false" || text == "False" || text == "FALSE") return false;
    }
    fail(at, "must be true or false" + got(at.node));
  }

  template <class Choice>
  [[nodiscard]] Choice choice(const Located& at,
                              std::initializer_list<std::pair<std::string_view, Choice>> options) const {
    return choice(at, std::span<const std::pair<std::string_view, Choice>>(options.begin(), options.size()));
  }
  //! The value of the word `at` names, of `options`; refused naming every word otherwise.
  template <class Choice>
  [[nodiscard]] Choice choice(const Located& at,
                              std::span<const std::pair<std::string_view, Choice>> options) const {
    std::string names;
    for (const auto& [name, value] : options) names += (names.empty() ? "" : ", ") + std::string(name);
    if (at.node.IsScalar()) {
      for (const auto& [name, value] : options)
        if (at.node.Scalar() == name) return value;
    }
    fail(at, "must be one of: " + names + got(at.node));
  }

  [[nodiscard]] std::vector<Located> list(const Located& at, const std::string& constraint) const {
    if (!at.node.IsSequence()) fail(at, constraint + got(at.node));
    std::vector<Located> items;
    std::size_t index = 0;
    for (auto it = at.node.begin(); it != at.node.end(); ++it) {
      const YAML::Node item = *it;
      items.push_back(at_value(item, element_key(at.key, index), at.line));
      ++index;
    }
    return items;
  }

  //! [x, y] [m]
  [[nodiscard]] std::array<double, 2> point(const Located& at) const {
    const std::string constraint = "must be a list of 2 numbers [x, y]";
    const auto items = list(at, constraint);
    if (items.size() != 2) {
      fail(at, constraint + " (got " + std::to_string(items.size()) + " items)");
    }
    return {number(items[0]), number(items[1])};
  }

  //! The local metric frame geographic positions are converted into (geography.origin, or the
  //! prior's geographic mean or datum position); none until set.
  void set_frame(const geo::LocalFrame& frame) { frame_ = frame; }
  [[nodiscard]] const std::optional<geo::LocalFrame>& frame() const { return frame_; }

  //! {latitude, longitude} [deg]: both required, no other key; latitude in [-90, 90], longitude
  //! in [-180, 180] (the ranges of geography.origin.*).
  [[nodiscard]] geo::GeoPoint geo_point(const Located& at) const {
    const Mapping map = mapping(at);
    for (const auto& entry : map.entries)
      if (entry.name != "latitude" && entry.name != "longitude")
        fail(entry.value.key_line, entry.value.key,
             "unknown key in a geographic position (allowed: latitude, longitude)");
    const Located* latitude = map.get("latitude");
    const Located* longitude = map.get("longitude");
    if (!latitude || !longitude)
      fail(at.key_line, at.key, "a geographic position needs both latitude and longitude [deg]");
    return {number(*latitude, range_of("geography.origin.latitude")),
            number(*longitude, range_of("geography.origin.longitude"))};
  }

  //! `point` in the local frame [m], each coordinate in `range`; refused at `at` when there is no
  //! frame or the point lies outside the range.
  [[nodiscard]] std::array<double, 2> to_local(const Located& at, const geo::GeoPoint& point,
                                               const NumberRange& range) const {
    if (!frame_)
      fail(at,
           "a geographic position needs the origin of the local frame: give geography.origin: "
           "{latitude, longitude}, or a geographic prior mean (gaussian) or position (datum_point)");
    std::array<double, 2> local{};
    try {
      local = frame_->to_local(point);
    } catch (const std::exception& e) {
      fail(at, e.what());
    }
    if (!range.contains(local[0]) || !range.contains(local[1]))
      fail(at, "lies at x " + format_number(local[0]) + " m, y " + format_number(local[1]) +
                   " m of the origin: each must be" + range.describe());
    return local;
  }

  //! A position: [x, y] [m] in the local frame, or {latitude, longitude} [deg] converted into it.
  [[nodiscard]] std::array<double, 2> position(const Located& at) const {
    if (!at.node.IsMap()) return point(at);
    if (!at.node["latitude"] && !at.node["longitude"])
      fail(at, "must be a list of 2 numbers [x, y] [m] or a geographic position {latitude, longitude} [deg]" +
                   got(at.node));
    return to_local(at, geo_point(at), range_of(at.key));
  }

  //! An ISO 8601 date-time with its zone (geo::parse_utc_time), refused with its message.
  [[nodiscard]] geo::UtcTime utc_time(const Located& at) const {
    if (!at.node.IsScalar())
      fail(at, "must be an ISO 8601 date-time such as 2016-01-14T00:30:00Z" + got(at.node));
    try {
      return geo::parse_utc_time(at.node.Scalar());
    } catch (const std::invalid_argument& e) {
      fail(at, e.what());
    }
  }

 private:
  std::string source_;
  std::optional<geo::LocalFrame> frame_;
};

//! Refuses a tag castaway does not honour anywhere in the document, at its key (known_tag).
void check_tags(const Reader& reader, const YAML::Node& node, const std::string& key);

//! The one YAML document of `text`, after the checks that keep bad input from reaching yaml-cpp
//! (size, control characters, UTF-8, a second document) and those of what it read (empty, a
//! syntax error, a tag castaway does not honour). Every refusal is a ScenarioError at its line.
[[nodiscard]] YAML::Node load_document(const Reader& reader, const std::string& text);

}  // namespace castaway::detail
