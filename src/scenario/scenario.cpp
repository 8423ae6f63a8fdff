#include "castaway/scenario/scenario.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "castaway/core/motion.hpp"
#include "castaway/paper_scenario.hpp"  // generated from examples/paper-static-greedy.yaml
#include "castaway/scenario/resources.hpp"
#include "castaway/scenario/scenario_keys.hpp"

namespace castaway {

namespace {

std::string compose_message(const std::string& file, int line, const std::string& key,
                            const std::string& constraint) {
  std::string message = file;
  if (line > 0) message += ":" + std::to_string(line);
  message += ": ";
  if (!key.empty()) message += key + ": ";
  message += constraint;
  return message;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key, std::string constraint)
    : std::runtime_error(compose_message(file, line, key, constraint)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      constraint_(std::move(constraint)) {}

namespace {

// ---------------------------------------------------------------------------------------------
// Text helpers

//! Shortest text that reads back as the same double.
std::string format_number(double value) {
  std::array<char, 32> buffer{};
  if (value == std::trunc(value) && std::abs(value) < 1e15) {  // whole numbers without an exponent
    const auto result =
        std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::fixed);
    return {buffer.data(), result.ptr};
  }
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return {buffer.data(), result.ptr};
}

//! Largest scenario accepted: a scenario is a small text file, and its text is echoed in every
//! output.
constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;
//! Longest name (a label in outputs and figure titles) and description, in characters.
constexpr std::size_t kMaxNameLength = 100;
constexpr std::size_t kMaxDescriptionLength = 10000;

//! Offset of the first byte where `text` stops being UTF-8 (RFC 3629: no overlong form, no
//! surrogate, nothing beyond U+10FFFF), or npos. Code points go to `out` when given.
std::size_t invalid_utf8_at(std::string_view text, std::u32string* out = nullptr) {
  std::size_t k = 0;
  while (k < text.size()) {
    const auto b0 = static_cast<unsigned char>(text[k]);
    int length = 0;
    char32_t cp = 0, min = 0;
    if (b0 < 0x80) {
      length = 1, cp = b0;
    } else if ((b0 & 0xe0) == 0xc0) {
      length = 2, cp = b0 & 0x1fu, min = 0x80;
    } else if ((b0 & 0xf0) == 0xe0) {
      length = 3, cp = b0 & 0x0fu, min = 0x800;
    } else if ((b0 & 0xf8) == 0xf0) {
      length = 4, cp = b0 & 0x07u, min = 0x10000;
    } else {
      return k;
    }
    if (k + static_cast<std::size_t>(length) > text.size()) return k;
    for (int c = 1; c < length; ++c) {
      const auto b = static_cast<unsigned char>(text[k + static_cast<std::size_t>(c)]);
      if ((b & 0xc0) != 0x80) return k;
      cp = (cp << 6) | (b & 0x3fu);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return k;
    if (out) out->push_back(cp);
    k += static_cast<std::size_t>(length);
  }
  return std::string_view::npos;
}

//! Characters a label may not hold: control characters (C0, DEL, C1; a description may hold line
//! breaks and tabs) and the invisible ones that reorder or hide text on a terminal.
std::optional<char32_t> forbidden_character(const std::u32string& text, bool line_breaks) {
  for (const char32_t c : text) {
    if ((c == U'\n' || c == U'\t') && line_breaks) continue;
    const bool control = c < 0x20 || (c >= 0x7f && c <= 0x9f);
    const bool invisible = (c >= 0x200b && c <= 0x200f) || (c >= 0x202a && c <= 0x202e) ||
                           (c >= 0x2066 && c <= 0x2069) || c == 0x2028 || c == 0x2029 || c == 0xfeff;
    if (control || invisible) return c;
  }
  return std::nullopt;
}

std::string code_point_name(char32_t c) {
  char text[16];
  std::snprintf(text, sizeof text, "U+%04X", static_cast<unsigned>(c));
  return text;
}

std::string join(const std::vector<std::string_view>& words) {
  std::string text;
  for (const auto word : words) {
    if (!text.empty()) text += ", ";
    text += word;
  }
  return text;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; });
  return out;
}

//! YAML 1.2 core-schema decimal: [-+]? ( \.[0-9]+ | [0-9]+ (\.[0-9]*)? ) ([eE][-+]?[0-9]+)?
bool looks_like_decimal(std::string_view s) {
  std::size_t k = 0;
  if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
  std::size_t digits = 0;
  while (k < s.size() && is_digit(s[k])) ++k, ++digits;
  if (k < s.size() && s[k] == '.') {
    ++k;
    while (k < s.size() && is_digit(s[k])) ++k, ++digits;
  }
  if (digits == 0) return false;
  if (k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
    ++k;
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    std::size_t exponent_digits = 0;
    while (k < s.size() && is_digit(s[k])) ++k, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return k == s.size();
}

//! [-+]? [0-9]+
bool looks_like_integer(std::string_view s) {
  std::size_t k = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (k == s.size()) return false;
  for (; k < s.size(); ++k)
    if (!is_digit(s[k])) return false;
  return true;
}

//! .inf, -.inf, .nan and the spellings without the dot that strtod would take.
bool looks_like_non_finite(std::string_view s) {
  std::string t = lower(s);
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
  if (!t.empty() && t[0] == '.') t.erase(0, 1);
  return t == "inf" || t == "infinity" || t == "nan";
}

enum class ScalarKind { number, non_finite, other };

struct ParsedNumber {
  ScalarKind kind = ScalarKind::other;
  double value = 0.0;
};

ParsedNumber parse_number(std::string_view s) {
  if (looks_like_non_finite(s)) return {ScalarKind::non_finite, std::numeric_limits<double>::quiet_NaN()};
  if (!looks_like_decimal(s)) return {};
  if (s.front() == '+') s.remove_prefix(1);
  double value = 0.0;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (result.ec == std::errc::result_out_of_range) {
    // Too small for a double reads as zero; too large is not finite.
    const auto e = s.find_first_of("eE");
    const std::string_view mantissa = s.substr(0, std::min(e, s.find('.')));
    const bool tiny = (e != std::string_view::npos && e + 1 < s.size() && s[e + 1] == '-') ||
                      mantissa.find_first_not_of("-0") == std::string_view::npos;
    if (tiny) return {ScalarKind::number, 0.0};
    return {ScalarKind::non_finite, std::numeric_limits<double>::infinity()};
  }
  if (result.ec != std::errc{} || result.ptr != s.data() + s.size()) return {};
  return {ScalarKind::number, value};
}

//! A quoted scalar, or one with an explicit non-numeric tag, is a string even if it looks numeric.
bool tagged_as_string(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag != "?" && tag != "tag:yaml.org,2002:float" && tag != "tag:yaml.org,2002:int";
}

//! YAML tags castaway honours: none, the non-specific "!" of a quoted scalar, and those of the core
//! schema (a !!str value is a string, !!int and !!float numbers, !!bool a boolean, ...). Any other
//! (!!binary, !custom) is refused, since the value would otherwise be read as if it had none.
bool known_tag(const std::string& tag) {
  static const std::set<std::string> known{"",
                                           "?",
                                           "!",
                                           "tag:yaml.org,2002:str",
                                           "tag:yaml.org,2002:int",
                                           "tag:yaml.org,2002:float",
                                           "tag:yaml.org,2002:bool",
                                           "tag:yaml.org,2002:null",
                                           "tag:yaml.org,2002:map",
                                           "tag:yaml.org,2002:seq"};
  return known.contains(tag);
}

std::string tag_as_written(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  return tag.starts_with(core) ? "!!" + tag.substr(core.size()) : tag;
}

//! How a value reads in a message: `(got X)`.
std::string got(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return " (got an empty value)";
    case YAML::NodeType::Sequence:
      return " (got a list)";
    case YAML::NodeType::Map:
      return " (got a mapping)";
    case YAML::NodeType::Scalar:
      break;
  }
  std::string text = node.Scalar();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  const bool numeric = !tagged_as_string(node) && parse_number(text).kind != ScalarKind::other;
  return numeric ? " (got " + text + ")" : " (got \"" + text + "\")";
}

//! The validate() methods of the option structs write "section.key: constraint": split that into
//! key and constraint when the key lies within `section` (or names any key, with `any_section`),
//! else keep the message whole under `section`.
std::pair<std::string, std::string> split_message(const std::string& message, const std::string& section,
                                                  bool any_section = false) {
  const auto colon = message.find(": ");
  if (colon != std::string::npos && colon > 0) {
    const std::string key = message.substr(0, colon);
    const bool key_like =
        key.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_./[]") == std::string::npos;
    if (key_like && (any_section || key == section || key.starts_with(section + "."))) {
      return {key, message.substr(colon + 2)};
    }
  }
  return {section, message};
}

// ---------------------------------------------------------------------------------------------
// Ranges, as used in messages

//! The range of a key, from the table of keys (scenario_keys.hpp).
const NumberRange& range_of(const std::string& key) {
  const ScenarioKey* spec = find_scenario_key(key);
  if (spec == nullptr) throw std::logic_error("scenario key " + key + " is missing from scenario_keys()");
  return spec->range;
}

// ---------------------------------------------------------------------------------------------
// Located values and mappings

int line_of(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }

//! A value in the input: the node, its dotted key path, and where it sits.
struct Located {
  YAML::Node node;
  std::string key;   //!< dotted path, e.g. "sensor.altitude" or "mission.report_times[2]"
  int line = 0;      //!< line of the value (that of its key when the value is empty)
  int key_line = 0;  //!< line of the key naming it: where a section's own errors point
};

Located at_value(YAML::Node node, std::string key, int key_line) {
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

std::string child_key(const std::string& parent, std::string_view name) {
  return parent.empty() ? std::string(name) : parent + "." + std::string(name);
}

std::string element_key(const std::string& parent, std::size_t index) {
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
      const auto [key, constraint] = split_message(e.what(), section);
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

 private:
  std::string source_;
};

//! Refuses a tag castaway does not honour anywhere in the document, at its key (known_tag).
void check_tags(const Reader& reader, const YAML::Node& node, const std::string& key) {
  if (!known_tag(node.Tag())) {
    reader.fail(line_of(node.Mark()), key,
                "has the YAML tag " + tag_as_written(node.Tag()) +
                    ", which castaway does not read: remove it (values are plain numbers, words, lists and "
                    "mappings)");
  }
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node k = it->first;
      const YAML::Node v = it->second;
      check_tags(reader, k, key);
      check_tags(reader, v, child_key(key, k.IsScalar() ? k.Scalar() : "?"));
    }
  } else if (node.IsSequence()) {
    std::size_t index = 0;
    for (auto it = node.begin(); it != node.end(); ++it) check_tags(reader, *it, element_key(key, index++));
  }
}

// ---------------------------------------------------------------------------------------------
// Sections

Grid parse_grid(const Reader& reader, const Located& at) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "grid");

  // The two forms: which one the first form-specific key picks, and no key of the other.
  const auto is_corner = [](const std::string& k) {
    return k == "x_min" || k == "y_min" || k == "columns" || k == "rows";
  };
  const auto is_centred = [](const std::string& k) { return k == "center" || k == "width" || k == "height"; };
  std::optional<bool> centred;
  for (const auto& entry : map.entries) {
    const bool corner_key = is_corner(entry.name);
    const bool centred_key = is_centred(entry.name);
    if (!corner_key && !centred_key) continue;
    if (!centred) {
      centred = centred_key;
    } else if (*centred != centred_key) {
      reader.fail(entry.value.key_line, entry.value.key,
                  "the corner form (x_min, y_min, columns, rows) and the centred form (center, width, "
                  "height) cannot be mixed");
    }
  }

  Grid grid;
  if (const auto* v = map.get("cell_size")) grid.cell_size = reader.number(*v);
  const std::string too_many =
      "must have at most " + format_number(Grid::kMaxCells) + " cells (800 MB a belief)";
  // A search keeps several beliefs (filter, planner copies, snapshots): say what this grid would need.
  auto memory = [](double cells) {
    return ": at 8 bytes a cell one belief alone would take " +
           format_number(std::round(cells * 8.0 / 1e9 * 10.0) / 10.0) + " GB";
  };
  if (centred.value_or(false)) {
    std::array<double, 2> center{0.0, 0.0};
    const Grid paper;  // the default extent, 4 km x 4 km, whatever the cell size
    double width = paper.x_max() - paper.x_min;
    double height = paper.y_max() - paper.y_min;
    if (const auto* v = map.get("center")) center = reader.point(*v);
    if (const auto* v = map.get("width")) width = reader.number(*v);
    if (const auto* v = map.get("height")) height = reader.number(*v);
    const double cells = std::ceil(width / grid.cell_size) * std::ceil(height / grid.cell_size);
    if (!(cells <= Grid::kMaxCells)) {
      reader.fail(at.key_line, at.key,
                  too_many + " (got about " + format_number(cells) + memory(cells) + ")");
    }
    grid = Grid::centered(center[0], center[1], width, height, grid.cell_size);
  } else {
    if (const auto* v = map.get("x_min")) grid.x_min = reader.number(*v);
    if (const auto* v = map.get("y_min")) grid.y_min = reader.number(*v);
    if (const auto* v = map.get("columns")) grid.nx = reader.integer(*v);
    if (const auto* v = map.get("rows")) grid.ny = reader.integer(*v);
    const double cells = static_cast<double>(grid.nx) * grid.ny;
    if (cells > Grid::kMaxCells) {
      reader.fail(at.key_line, at.key, too_many + " (got " + format_number(cells) + memory(cells) + ")");
    }
    if (!std::isfinite(grid.x_max()) || !std::isfinite(grid.y_max())) {
      reader.fail(at.key_line, at.key, "must have finite edges");
    }
  }
  reader.backstop(
      at.key_line, at.key, [&] { grid.validate(); }, &map);
  return grid;
}

struct SymmetricMatrix {
  double xx = 0.0, xy = 0.0, yy = 0.0;
  std::string written;  //!< " (got [[xx, xy], [yx, yy]])", as given
};

//! A 2 x 2 matrix [[xx, xy], [xy, yy]] in `unit`, symmetric to rounding (xy is then the mean of
//! the two off-diagonal entries). Definiteness is the caller's to check.
SymmetricMatrix read_symmetric_matrix(const Reader& reader, const Located& at, const std::string& unit) {
  const std::string constraint = "must be a 2x2 matrix [[xx, xy], [xy, yy]] in " + unit;
  const auto rows = reader.list(at, constraint);
  if (rows.size() != 2) reader.fail(at, constraint + " (got " + std::to_string(rows.size()) + " rows)");
  std::array<std::array<double, 2>, 2> c{};
  for (std::size_t r = 0; r < 2; ++r) {
    const auto row = reader.list(rows[r], constraint);
    if (row.size() != 2) {
      reader.fail(rows[r], constraint + " (got a row of " + std::to_string(row.size()) + ")");
    }
    c[r] = {reader.number(row[0]), reader.number(row[1])};
  }
  const double xx = c[0][0];
  const double yy = c[1][1];
  const double xy = c[0][1];
  const double yx = c[1][0];
  SymmetricMatrix m{xx, 0.5 * (xy + yx), yy,
                    " (got [[" + format_number(xx) + ", " + format_number(xy) + "], [" + format_number(yx) +
                        ", " + format_number(yy) + "]])"};
  if (std::abs(xy - yx) > 1e-12 * std::max({std::abs(xx), std::abs(yy), std::abs(xy), std::abs(yx)})) {
    reader.fail(at, "must be symmetric" + m.written);
  }
  return m;
}

//! mean, and sigma or covariance, of a Gaussian (the prior itself or a mixture component).
GaussianPrior parse_gaussian(const Reader& reader, const Mapping& map) {
  GaussianPrior gaussian;
  if (const auto* v = map.get("mean")) gaussian.mean = reader.point(*v);

  const Located* sigma = map.get("sigma");
  const Located* covariance = map.get("covariance");
  if (sigma && covariance) {
    const Located* second = map.position("sigma") > map.position("covariance") ? sigma : covariance;
    reader.fail(second->key_line, second->key, "give either sigma or covariance, not both");
  }
  if (sigma) {
    const double s = reader.number(*sigma);
    const double variance = s * s;
    if (!std::isfinite(variance) || variance <= 0.0) {
      reader.fail(*sigma,
                  "must be a number > 0 whose square is a finite, non-zero double" + got(sigma->node));
    }
    gaussian.covariance = {variance, 0.0, variance};
  }
  if (covariance) {
    const SymmetricMatrix c = read_symmetric_matrix(reader, *covariance, "m^2");
    const double determinant = c.xx * c.yy - c.xy * c.xy;
    if (!(c.xx > 0.0 && c.yy > 0.0 && determinant > 0.0) || !std::isfinite(determinant)) {
      reader.fail(*covariance, "must be positive definite (xx > 0, yy > 0, xx*yy - xy^2 > 0)" + c.written);
    }
    gaussian.covariance = {c.xx, c.xy, c.yy};
  }
  return gaussian;
}

Prior parse_prior(const Reader& reader, const Located& at) {
  enum class Kind { gaussian, mixture, rectangle, polygon };
  const Mapping map = reader.mapping(at);
  Kind kind = Kind::gaussian;
  if (const auto* v = map.get("type")) {
    kind = reader.choice<Kind>(*v, {{"gaussian", Kind::gaussian},
                                    {"mixture", Kind::mixture},
                                    {"rectangle", Kind::rectangle},
                                    {"polygon", Kind::polygon}});
  }

  Prior prior;
  switch (kind) {
    case Kind::gaussian: {
      reader.allow(map, "prior", "gaussian", "for a gaussian prior");
      prior = parse_gaussian(reader, map);
      break;
    }
    case Kind::mixture: {
      reader.allow(map, "prior", "mixture", "for a mixture prior");
      const Located* components = map.get("components");
      if (!components) reader.fail(at.key_line, at.key, "a mixture prior needs components: [...]");
      const auto items =
          reader.list(*components, "must be a non-empty list of {weight, mean, sigma | covariance}");
      if (items.empty())
        reader.fail(*components, "must be a non-empty list of {weight, mean, sigma | covariance}");
      GaussianMixturePrior mixture;
      for (const auto& item : items) {
        const Mapping component = reader.mapping(item);
        reader.allow(component, "prior.components[]", "", "for a mixture component");
        MixtureComponent c;
        if (const auto* v = component.get("weight")) c.weight = reader.number(*v);
        c.gaussian = parse_gaussian(reader, component);
        mixture.components.push_back(c);
      }
      prior = std::move(mixture);
      break;
    }
    case Kind::rectangle: {
      reader.allow(map, "prior", "rectangle", "for a rectangle prior");
      RectanglePrior rectangle;
      const Located* min = map.get("min");
      const Located* max = map.get("max");
      if (min) rectangle.min = reader.point(*min);
      if (max) rectangle.max = reader.point(*max);
      if (!(rectangle.max[0] > rectangle.min[0] && rectangle.max[1] > rectangle.min[1])) {
        const Located& where = max ? *max : (min ? *min : at);
        reader.fail(where.key_line, child_key(at.key, "max"),
                    "must exceed min in both coordinates (got min [" + format_number(rectangle.min[0]) +
                        ", " + format_number(rectangle.min[1]) + "], max [" +
                        format_number(rectangle.max[0]) + ", " + format_number(rectangle.max[1]) + "])");
      }
      prior = rectangle;
      break;
    }
    case Kind::polygon: {
      reader.allow(map, "prior", "polygon", "for a polygon prior");
      const Located* vertices = map.get("vertices");
      if (!vertices) reader.fail(at.key_line, at.key, "a polygon prior needs vertices: [[x, y], ...]");
      const std::string constraint = "must be a list of at least 3 vertices [[x, y], ...]";
      const auto items = reader.list(*vertices, constraint);
      if (items.size() < 3) {
        reader.fail(*vertices, constraint + " (got " + std::to_string(items.size()) + ")");
      }
      if (items.size() > PolygonPrior::kMaxVertices) {
        reader.fail(*vertices, "must have at most " + std::to_string(PolygonPrior::kMaxVertices) +
                                   " vertices (got " + std::to_string(items.size()) + ")");
      }
      PolygonPrior polygon;
      for (const auto& item : items) polygon.vertices.push_back(reader.point(item));
      if (const auto crossing = first_self_crossing(polygon.vertices))
        reader.fail(*vertices, "must be a simple polygon: " + crossing->describe(polygon.vertices.size()));
      const double area = polygon_area(polygon.vertices);
      if (!(std::abs(area) > 0.0) || !std::isfinite(area)) {
        reader.fail(*vertices, "must enclose a non-zero, finite area (got " + format_number(area) + " m^2)");
      }
      prior = std::move(polygon);
      break;
    }
  }
  reader.backstop(
      at.key_line, at.key, [&] { std::visit([](const auto& p) { p.validate(); }, prior); }, &map);
  return prior;
}

SensorSpec parse_sensor(const Reader& reader, const Located& at) {
  const Mapping map = reader.mapping(at);
  bool disc = false;
  if (const auto* v = map.get("type")) disc = reader.choice<bool>(*v, {{"radar", false}, {"disc", true}});

  SensorSpec spec;
  if (disc) {
    reader.allow(map, "sensor", "disc", "for a disc sensor");
    DiscParameters p;
    if (const auto* v = map.get("p_max")) p.p_max = reader.number(*v);
    if (const auto* v = map.get("radius")) p.radius = reader.number(*v);
    if (const auto* v = map.get("edge_width")) p.edge_width = reader.number(*v);
    reader.backstop(
        at.key_line, at.key, [&] { p.validate(); }, &map);
    spec.model = p;
  } else {
    reader.allow(map, "sensor", "radar", "for a radar sensor");
    RadarParameters p;
    if (const auto* v = map.get("p_std")) p.p_std = reader.number(*v);
    if (const auto* v = map.get("d_std")) p.d_std = reader.number(*v);
    // > 0, not >= 0: at zero altitude Eq. (21) is infinite directly below the sensor.
    if (const auto* v = map.get("altitude")) p.altitude = reader.number(*v);
    if (const auto* v = map.get("alpha")) p.alpha = reader.number(*v);
    if (const auto* v = map.get("alpha_std")) p.alpha_std = reader.number(*v);
    reader.backstop(
        at.key_line, at.key, [&] { p.validate(); }, &map);
    spec.model = p;
  }
  if (const auto* v = map.get("threshold")) spec.threshold = reader.number(*v);
  return spec;
}

double degrees_to_radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

//! Of two keys that exclude each other, the one written second (where the error is reported).
const Located& second_of(const Mapping& map, std::string_view a, std::string_view b) {
  return map.position(a) > map.position(b) ? *map.get(a) : *map.get(b);
}

//! The scenario's σθ when none is given [deg]: the paper's value was lost (docs/scenario.md).
constexpr double kDefaultDirectionSdDeg = 15.0;

WindDrift parse_wind_drift(const Reader& reader, const Located& at, const Mapping& map) {
  WindDrift drift;  // a, b, v_max and leeway default to the paper's values
  drift.direction_sd = degrees_to_radians(kDefaultDirectionSdDeg);
  const Located* from = map.get("wind_from_deg");
  const Located* towards = map.get("drift_towards_deg");
  if (from && towards) {
    const Located& second = second_of(map, "wind_from_deg", "drift_towards_deg");
    reader.fail(second.key_line, second.key,
                "give either wind_from_deg (where the wind blows from) or drift_towards_deg (where the "
                "target drifts to), not both");
  }
  if (!from && !towards) {
    reader.fail(at.key_line, at.key,
                "a wind_drift target needs its direction: wind_from_deg (where the wind blows from) or "
                "drift_towards_deg (where the target drifts to), a compass bearing in degrees clockwise "
                "from north");
  }
  drift.direction_mean =
      from ? drift_direction_from_bearing(reader.number(*from), BearingConvention::wind_from)
           : drift_direction_from_bearing(reader.number(*towards), BearingConvention::drift_towards);
  if (const auto* v = map.get("direction_sd_deg")) {
    drift.direction_sd = degrees_to_radians(reader.number(*v));
  }
  if (const auto* v = map.get("speed_shape_a")) drift.speed_shape_a = reader.number(*v);
  if (const auto* v = map.get("speed_shape_b")) drift.speed_shape_b = reader.number(*v);
  if (const auto* v = map.get("max_wind_speed")) drift.max_wind_speed = reader.number(*v);
  if (const auto* v = map.get("leeway")) drift.leeway = reader.number(*v);
  reader.backstop(
      at.key_line, at.key, [&] { drift.validate(); }, &map);
  return drift;
}

DriftDiffusionSpec parse_drift_diffusion(const Reader& reader, const Located& at, const Mapping& map) {
  DriftDiffusionSpec spec;
  const Located* velocity = map.get("velocity");
  const Located* towards = map.get("drift_towards_deg");
  const Located* speed = map.get("drift_speed");
  if (velocity && (towards || speed)) {
    const Located& second = second_of(map, "velocity", towards ? "drift_towards_deg" : "drift_speed");
    reader.fail(second.key_line, second.key,
                "give the drift either as velocity: [vx, vy] or as drift_towards_deg with drift_speed, "
                "not both");
  }
  if (!velocity && !towards && !speed) {
    reader.fail(at.key_line, at.key,
                "a drift_diffusion target needs a drift: velocity: [vx, vy] in m/s, or drift_towards_deg "
                "(compass degrees) with drift_speed (m/s); velocity: [0, 0] for none");
  }
  if (velocity) {
    spec.velocity = reader.point(*velocity);
  } else {
    if (!towards)
      reader.fail(speed->key_line, speed->key, "needs drift_towards_deg, the direction of the drift");
    if (!speed)
      reader.fail(towards->key_line, towards->key, "needs drift_speed, the speed of the drift [m/s]");
    const double direction =
        drift_direction_from_bearing(reader.number(*towards), BearingConvention::drift_towards);
    const double v = reader.number(*speed);
    spec.velocity = {v * std::cos(direction), v * std::sin(direction)};
  }

  const Located* isotropic = map.get("diffusion");
  const Located* covariance = map.get("diffusion_covariance");
  if (isotropic && covariance) {
    const Located& second = second_of(map, "diffusion", "diffusion_covariance");
    reader.fail(second.key_line, second.key, "give either diffusion or diffusion_covariance, not both");
  }
  if (!isotropic && !covariance) {
    reader.fail(at.key_line, at.key,
                "a drift_diffusion target needs a diffusion: diffusion (isotropic, m^2/s) or "
                "diffusion_covariance [[xx, xy], [xy, yy]] (m^2/s); diffusion: 0 for none");
  }
  if (isotropic) {
    const double d = reader.number(*isotropic);
    spec.diffusion = {d, 0.0, d};
  } else {
    const SymmetricMatrix c = read_symmetric_matrix(reader, *covariance, "m^2/s");
    const double determinant = c.xx * c.yy - c.xy * c.xy;
    if (!(c.xx >= 0.0 && c.yy >= 0.0 && determinant >= 0.0) || !std::isfinite(determinant)) {
      reader.fail(*covariance,
                  "must be positive semi-definite (xx >= 0, yy >= 0, xx*yy - xy^2 >= 0)" + c.written);
    }
    spec.diffusion = {c.xx, c.xy, c.yy};
  }
  reader.backstop(
      at.key_line, at.key, [&] { spec.validate(); }, &map);
  return spec;
}

//! `convolution_line`: where target.convolution was written (0 when not), for the check across
//! sections.
MotionSpec parse_target(const Reader& reader, const Located& at, int& convolution_line) {
  enum class Kind { stationary, wind_drift, drift_diffusion };
  const Mapping map = reader.mapping(at);
  Kind kind = Kind::stationary;
  if (const auto* v = map.get("motion")) {
    kind = reader.choice<Kind>(*v, {{"static", Kind::stationary},
                                    {"wind_drift", Kind::wind_drift},
                                    {"drift_diffusion", Kind::drift_diffusion}});
  }

  MotionSpec spec;
  switch (kind) {
    case Kind::stationary:
      reader.allow(map, "target", "static", "for a static target");
      return spec;
    case Kind::wind_drift:
      reader.allow(map, "target", "wind_drift", "for a wind_drift target");
      spec.model = parse_wind_drift(reader, at, map);
      break;
    case Kind::drift_diffusion:
      reader.allow(map, "target", "drift_diffusion", "for a drift_diffusion target");
      spec.model = parse_drift_diffusion(reader, at, map);
      break;
  }
  if (const auto* v = map.get("convolution")) {
    spec.convolution = reader.choice<ConvolutionMethod>(*v, {{"automatic", ConvolutionMethod::automatic},
                                                             {"direct", ConvolutionMethod::direct},
                                                             {"separable", ConvolutionMethod::separable},
                                                             {"fft", ConvolutionMethod::fft}});
    convolution_line = v->line;
  }
  if (const auto* v = map.get("follow_drift")) spec.follow_drift = reader.boolean(*v);
  return spec;
}

//! The kernel model of a drifting target; nullptr for a stationary one. Throws
//! std::invalid_argument for invalid parameters.
std::unique_ptr<KernelMotion> make_kernel_motion(const MotionSpec& motion) {
  return std::visit(
      [&](const auto& model) -> std::unique_ptr<KernelMotion> {
        using M = std::decay_t<decltype(model)>;
        if constexpr (std::is_same_v<M, StationaryTargetSpec>) {
          return nullptr;
        } else if constexpr (std::is_same_v<M, WindDrift>) {
          return std::make_unique<KernelMotion>(model, motion.convolution, motion.follow_drift);
        } else {
          model.validate();
          return std::make_unique<KernelMotion>(model.velocity, model.diffusion, motion.convolution,
                                                motion.follow_drift);
        }
      },
      motion.model);
}

//! convolution: separable needs a kernel that factors into an x and a y part at the scenario's
//! step and cell size; otherwise the first prediction would fail mid-mission.
void check_convolution(const Scenario& s) {
  if (s.motion.convolution != ConvolutionMethod::separable) return;
  const auto motion = make_kernel_motion(s.motion);
  if (!motion || motion->kernel(s.dt, s.grid.cell_size).separable()) return;
  throw std::invalid_argument(
      "target.convolution: separable needs a displacement kernel that factors into x and y parts, and "
      "this one does not for a " +
      format_number(s.dt) + " s step on " + format_number(s.grid.cell_size) +
      " m cells (a wind drift with direction_sd_deg > 0, or a correlated diffusion_covariance): use "
      "automatic, direct or fft");
}

void parse_vehicle(const Reader& reader, const Located& at, VehicleParameters& vehicle, Pose& start,
                   int& start_line) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "vehicle");
  if (const auto* v = map.get("speed")) vehicle.speed = reader.number(*v);
  if (const auto* v = map.get("min_speed")) vehicle.min_speed = reader.number(*v);
  if (const auto* v = map.get("max_speed")) vehicle.max_speed = reader.number(*v);
  if (const auto* v = map.get("max_turn_rate")) vehicle.max_turn_rate = reader.number(*v);
  reader.backstop(
      at.key_line, at.key, [&] { vehicle.validate(); }, &map);
  if (const auto* s = map.get("start")) {
    const Mapping pose = reader.mapping(*s);
    reader.allow(pose, "vehicle.start");
    if (const auto* v = pose.get("x")) start.x = reader.number(*v);
    if (const auto* v = pose.get("y")) start.y = reader.number(*v);
    // Wrapped to [-180°, 180°] in degrees first, where it is exact, so that any finite angle works.
    if (const auto* v = pose.get("heading_deg"))
      start.heading = degrees_to_radians(std::remainder(reader.number(*v), 360.0));
    start_line = s->key_line;
  }
}

PlanningBudget parse_budget(const Reader& reader, const Mapping& map, PlanningBudget budget) {
  if (const auto* v = map.get("max_evaluations")) budget.max_evaluations = reader.integer(*v);
  if (const auto* v = map.get("max_seconds")) budget.max_seconds = reader.number(*v);
  return budget;
}

//! 0 (the filter's table) or in (0, 1).
double parse_planning_threshold(const Reader& reader, const Mapping& map, double threshold) {
  if (const auto* v = map.get("planning_threshold")) {
    threshold = reader.number(*v);
  }
  return threshold;
}

//! Which of a pattern's placement keys were written: those not written are resolved from the
//! prior and the target once all sections are read (resolve_pattern_defaults).
struct PatternKeys {
  bool datum = false;
  bool orientation = false;
  bool half_extent = false;
};

PatternOptions parse_pattern(const Reader& reader, const Located& at, const Mapping& map, PatternKeys& keys) {
  reader.allow(map, "planner", "pattern", "for the pattern planner");
  PatternOptions o;
  if (const auto* v = map.get("pattern")) {
    o.pattern = reader.choice<Pattern>(*v, {{"expanding_square", Pattern::expanding_square},
                                            {"sector", Pattern::sector},
                                            {"parallel_track", Pattern::parallel_track},
                                            {"lawnmower", Pattern::lawnmower}});
  }
  if (const auto* v = map.get("datum")) {
    o.datum = reader.point(*v);
    keys.datum = true;
  }
  if (const auto* v = map.get("orientation_deg")) {
    // A compass bearing, like the target's drift keys: 90 (east) is 0 rad.
    o.orientation = drift_direction_from_bearing(reader.number(*v), BearingConvention::drift_towards);
    keys.orientation = true;
  }
  if (const auto* v = map.get("track_spacing")) o.track_spacing = reader.number(*v);
  if (const auto* v = map.get("sector_radius")) o.sector_radius = reader.number(*v);
  if (const auto* v = map.get("half_extent")) {
    const std::string constraint = "must be a list of 2 numbers > 0 [along, across] [m]";
    const auto items = reader.list(*v, constraint);
    if (items.size() != 2) reader.fail(*v, constraint + " (got " + std::to_string(items.size()) + " items)");
    o.half_extent = {reader.number(items[0]), reader.number(items[1])};
    keys.half_extent = true;
  }
  if (const auto* v = map.get("follow_drift")) o.follow_drift = reader.boolean(*v);
  reader.backstop(
      at.key_line, at.key, [&] { o.validate(); }, &map);
  return o;
}

RandomWalkSpec parse_random_walk(const Reader& reader, const Mapping& map) {
  reader.allow(map, "planner", "random_walk", "for the random_walk planner");
  RandomWalkSpec spec;
  if (const auto* v = map.get("seed")) spec.seed = reader.unsigned_integer(*v);
  if (const auto* v = map.get("hold")) spec.hold = reader.integer(*v);
  return spec;
}

//! `pattern_keys`: which placement keys a pattern planner was given (unused for other types).
PlannerSpec parse_planner(const Reader& reader, const Located& at, PatternKeys& pattern_keys) {
  enum class Kind { greedy, piecewise_constant, pattern, random_walk };
  const Mapping map = reader.mapping(at);
  Kind kind = Kind::greedy;
  if (const auto* v = map.get("type")) {
    kind = reader.choice<Kind>(*v, {{"greedy", Kind::greedy},
                                    {"piecewise_constant", Kind::piecewise_constant},
                                    {"pattern", Kind::pattern},
                                    {"random_walk", Kind::random_walk}});
  }

  PlannerSpec spec;
  if (kind == Kind::pattern) {
    spec.options = parse_pattern(reader, at, map, pattern_keys);
    return spec;
  }
  if (kind == Kind::random_walk) {
    spec.options = parse_random_walk(reader, map);
    return spec;
  }
  if (kind == Kind::greedy) {
    reader.allow(map, "planner", "greedy", "for the greedy planner");
    GreedyOptions o;
    if (const auto* v = map.get("coarse_samples")) o.coarse_samples = reader.integer(*v);
    if (const auto* v = map.get("turn_rate_tolerance")) o.turn_rate_tolerance = reader.number(*v);
    o.planning_threshold = parse_planning_threshold(reader, map, o.planning_threshold);
    o.budget = parse_budget(reader, map, o.budget);
    reader.backstop(
        at.key_line, at.key, [&] { o.validate(); }, &map);
    spec.options = o;
    return spec;
  }

  reader.allow(map, "planner", "piecewise_constant", "for the piecewise_constant planner");
  PiecewiseConstantOptions o;
  if (const auto* v = map.get("parameters")) o.parameters = reader.integer(*v);
  if (const auto* v = map.get("steps_per_parameter")) o.steps_per_parameter = reader.integer(*v);
  const long long horizon = static_cast<long long>(o.parameters) * o.steps_per_parameter;
  if (horizon > PiecewiseConstantOptions::kMaxHorizonSteps) {
    reader.fail(at.key_line, at.key,
                "parameters x steps_per_parameter must be at most " +
                    std::to_string(PiecewiseConstantOptions::kMaxHorizonSteps) + " steps (got " +
                    std::to_string(horizon) + ")");
  }
  if (const auto* v = map.get("objective")) {
    o.objective =
        reader.choice<Objective>(*v, {{"detection_probability", Objective::detection_probability},
                                      {"mean_time_to_detection", Objective::mean_time_to_detection}});
  }
  if (const auto* v = map.get("replan_period")) {
    o.replan_period = reader.integer(*v);
    if (o.replan_period > horizon) {
      reader.fail(*v, "must be at most the horizon, parameters x steps_per_parameter = " +
                          std::to_string(horizon) + " steps" + got(v->node));
    }
  }
  if (const auto* v = map.get("global")) {
    o.global = reader.choice<GlobalOptimizer>(*v, {{"cross_entropy", GlobalOptimizer::cross_entropy},
                                                   {"crs2", GlobalOptimizer::crs2},
                                                   {"none", GlobalOptimizer::none}});
  }
  if (const auto* v = map.get("population")) o.population = reader.integer(*v);
  if (const auto* v = map.get("elite_fraction")) o.elite_fraction = reader.number(*v);
  if (const auto* v = map.get("global_share")) o.global_share = reader.number(*v);
  if (const auto* v = map.get("restarts")) o.restarts = reader.integer(*v);
  if (const auto* v = map.get("local_tolerance")) o.local_tolerance = reader.number(*v);
  o.planning_threshold = parse_planning_threshold(reader, map, o.planning_threshold);
  if (const auto* v = map.get("planning_cell_factor")) o.planning_cell_factor = reader.integer(*v);
  if (const auto* v = map.get("seed")) o.seed = reader.unsigned_integer(*v);
  o.budget = parse_budget(reader, map, o.budget);
  reader.backstop(
      at.key_line, at.key, [&] { o.validate(); }, &map);
  spec.options = o;
  return spec;
}

//! The mean of the prior [m]: a Gaussian's mean, the weighted mean of a mixture's means, a
//! rectangle's centre, a polygon's area centroid.
std::array<double, 2> prior_mean(const Prior& prior) {
  return std::visit(
      [](const auto& p) -> std::array<double, 2> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, GaussianPrior>) {
          return p.mean;
        } else if constexpr (std::is_same_v<P, GaussianMixturePrior>) {
          double total = 0.0;
          std::array<double, 2> mean{0.0, 0.0};
          for (const auto& c : p.components) {
            total += c.weight;
            mean[0] += c.weight * c.gaussian.mean[0];
            mean[1] += c.weight * c.gaussian.mean[1];
          }
          return {mean[0] / total, mean[1] / total};
        } else if constexpr (std::is_same_v<P, RectanglePrior>) {
          return {0.5 * (p.min[0] + p.max[0]), 0.5 * (p.min[1] + p.max[1])};
        } else {
          const auto& v = p.vertices;
          const double area = polygon_area(v);
          std::array<double, 2> centroid{0.0, 0.0};
          for (std::size_t k = 0; k < v.size(); ++k) {
            const auto& a = v[k];
            const auto& b = v[(k + 1) % v.size()];
            const double cross = a[0] * b[1] - b[0] * a[1];
            centroid[0] += (a[0] + b[0]) * cross;
            centroid[1] += (a[1] + b[1]) * cross;
          }
          return {centroid[0] / (6.0 * area), centroid[1] / (6.0 * area)};
        }
      },
      prior);
}

//! Direction of the target's mean drift, counter-clockwise from east [rad]; nullopt for a static
//! target or a drift_diffusion target without drift.
std::optional<double> drift_direction(const MotionSpec& motion) {
  if (const auto* drift = std::get_if<WindDrift>(&motion.model)) return drift->direction_mean;
  if (const auto* drift = std::get_if<DriftDiffusionSpec>(&motion.model)) {
    if (drift->velocity[0] != 0.0 || drift->velocity[1] != 0.0) {
      return std::atan2(drift->velocity[1], drift->velocity[0]);
    }
  }
  return std::nullopt;
}

//! The placement keys a pattern planner was not given: the datum at the prior's mean; the first
//! leg / the tracks along the drift (the lawnmower's, and a static target's, east); the area 2 σ
//! of the prior along and across the tracks (the Gaussian's own covariance, else the covariance of
//! the prior's mass on the grid). Runs after the prior is known to put mass on the grid.
void resolve_pattern_defaults(Scenario& s, const PatternKeys& keys) {
  auto* o = std::get_if<PatternOptions>(&s.planner.options);
  if (!o) return;
  if (!keys.datum) o->datum = prior_mean(s.prior);
  if (!keys.orientation) {
    o->orientation = 0.0;  // east
    if (o->pattern != Pattern::lawnmower) o->orientation = drift_direction(s.motion).value_or(0.0);
  }
  if (!keys.half_extent) {
    std::array<double, 3> c{};
    if (const auto* gaussian = std::get_if<GaussianPrior>(&s.prior)) {
      c = gaussian->covariance;
    } else {
      c = make_prior_belief(s.grid, s.prior).grid_covariance();
    }
    const auto [xx, xy, yy] = c;
    const double cs = std::cos(o->orientation);
    const double sn = std::sin(o->orientation);
    const double along = xx * cs * cs + 2.0 * xy * cs * sn + yy * sn * sn;
    const double across = xx * sn * sn - 2.0 * xy * cs * sn + yy * cs * cs;
    // A prior of one cell has no spread: keep half a cell, so the area is not empty.
    const double floor = 0.5 * s.grid.cell_size;
    o->half_extent = {std::max(2.0 * std::sqrt(std::max(along, 0.0)), floor),
                      std::max(2.0 * std::sqrt(std::max(across, 0.0)), floor)};
  }
}

long long scan_of(double time, double dt) { return scan_at_or_before(time, dt); }

//! Times in [dt, duration], sorted, duplicates dropped, each on a scan of its own (scan_of): the
//! first scan comes at dt, and two times on one scan would report one result twice [s].
std::vector<double> parse_times(const Reader& reader, const Located& at, double duration, double dt) {
  const auto items = reader.list(at, "must be a list of times [s]");
  const NumberRange range{0.0, false, duration, true};
  std::vector<std::pair<double, const Located*>> given;
  for (const auto& item : items) {
    const double t = reader.number(item, range);
    if (scan_of(t, dt) < 1) {
      reader.fail(item, "must be at least dt = " + format_number(dt) + " s, the time of the first scan" +
                            got(item.node));
    }
    given.emplace_back(t, &item);
  }
  std::stable_sort(given.begin(), given.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> times;
  for (std::size_t k = 0; k < given.size(); ++k) {
    if (k > 0 && given[k].first == given[k - 1].first) continue;
    if (k > 0 && scan_of(given[k].first, dt) == scan_of(given[k - 1].first, dt)) {
      reader.fail(*given[k].second,
                  "falls on the same scan as " + format_number(given[k - 1].first) + " s (the scan of " +
                      format_number(static_cast<double>(scan_of(given[k].first, dt)) * dt) + " s, dt = " +
                      format_number(dt) + " s): give times on distinct scans" + got(given[k].second->node));
    }
    times.push_back(given[k].first);
  }
  return times;
}

//! The default times that fall within the mission, one a scan, closed by the mission's end.
std::vector<double> clip_times(const std::vector<double>& defaults, double duration, double dt) {
  std::vector<double> times;
  for (const double t : defaults) {
    if (t > duration || scan_of(t, dt) < 1) continue;
    if (!times.empty() && scan_of(t, dt) == scan_of(times.back(), dt)) continue;
    times.push_back(t);
  }
  if (!times.empty() && scan_of(times.back(), dt) == scan_of(duration, dt)) times.pop_back();
  times.push_back(duration);
  return times;
}

void parse_mission(const Reader& reader, const Located& at, Scenario& s) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "mission");
  if (const auto* v = map.get("duration")) s.duration = reader.number(*v);
  const Located* dt = map.get("dt");
  if (dt) s.dt = reader.number(*dt);
  if (s.dt > s.duration) {
    if (dt)
      reader.fail(*dt, "must be at most the duration, " + format_number(s.duration) + " s" + got(dt->node));
    const Located& duration = *map.get("duration");  // only a given duration can be below the default dt
    reader.fail(duration, "must be at least dt, " + format_number(s.dt) + " s" + got(duration.node));
  }
  if (const auto* v = map.get("report_times")) {
    s.report_times = parse_times(reader, *v, s.duration, s.dt);
  } else {
    s.report_times = clip_times(s.report_times, s.duration, s.dt);
  }
  if (const auto* v = map.get("snapshot_times")) {
    s.snapshot_times = parse_times(reader, *v, s.duration, s.dt);
  } else {
    s.snapshot_times = clip_times(s.snapshot_times, s.duration, s.dt);
  }
  reader.backstop(
      at.key_line, at.key, [&] { mission_options(s).validate(); }, &map);
}

int first_positive(std::initializer_list<int> lines) {
  for (const int line : lines)
    if (line > 0) return line;
  return 0;
}

}  // namespace

MissionOptions mission_options(const Scenario& s) {
  MissionOptions options;
  options.duration = s.duration;
  options.dt = s.dt;
  options.snapshot_times = s.snapshot_times;
  return options;
}

Scenario parse_scenario(const std::string& text, const std::string& source) {
  const Reader reader(source);
  if (text.size() > kMaxScenarioBytes) {
    reader.fail(0, "",
                "is larger than " + std::to_string(kMaxScenarioBytes >> 20) +
                    " MiB: a scenario is a small text file (is this the right file?)");
  }

  // YAML is printable text: control characters other than tab and line breaks are invalid, and
  // yaml-cpp 0.7 can loop without end on some (a NUL after a comma, found by fuzzing). Refuse them
  // before parsing, at their line.
  int line = 1;
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte == '\n') ++line;
    if ((byte < 0x20 && byte != '\t' && byte != '\n' && byte != '\r') || byte == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", byte);
      reader.fail(line, "",
                  std::string("contains the control character ") + code +
                      ": a scenario is a YAML text file (is this a binary file?)");
    }
  }

  if (const std::size_t at = invalid_utf8_at(text); at != std::string_view::npos) {
    const auto byte_line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    char code[8];
    std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned char>(text[at]));
    reader.fail(
        static_cast<int>(byte_line), "",
        std::string("is not UTF-8 text (byte ") + code + "): a scenario is a YAML text file in UTF-8");
  }

  // One document only. yaml-cpp 0.7's LoadAll can loop without end on some malformed streams (a
  // stray ','; fixed upstream in 2024), so the document markers are counted here and the single
  // document is read with Load, which reads one document and stops.
  {
    bool content = false, ended = false;
    int at_line = 0, second = 0;  // second: the marker line of a second document
    std::size_t begin = 0;
    while (begin <= text.size()) {
      const std::size_t end = std::min(text.find('\n', begin), text.size());
      std::string_view l(text.data() + begin, end - begin);
      ++at_line;
      if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
      const bool start_marker = l == "---" || l.starts_with("--- ") || l.starts_with("---\t");
      const bool end_marker = l == "..." || l.starts_with("... ");
      const auto first = l.find_first_not_of(" \t");
      const bool blank = first == std::string_view::npos || l[first] == '#';
      // A directive (%YAML 1.2) belongs to the document whose "---" follows it.
      const bool directive = l.starts_with('%') && !content;
      const bool body = !blank && !start_marker && !end_marker && !directive;
      if ((second > 0 && body) || (ended && body))
        reader.fail(at_line, "", "expected a single YAML document (a second one starts here)");
      if (start_marker && content) second = at_line;
      if (end_marker) ended = true;
      if (body) content = true;
      begin = end + 1;
    }
    if (second > 0) reader.fail(second, "", "expected a single YAML document (a second one starts here)");
  }
  YAML::Node document;
  try {
    document = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    reader.fail(line_of(e.mark), "", "YAML syntax error: " + e.msg);
  }
  if (!document.IsDefined() || document.IsNull()) {
    // Nothing read: an empty file, or one whose first content yaml-cpp could not start a document
    // with (it returns an empty document rather than an error for some, such as a leading ',').
    int at_line = 0, first_content = 0;
    for (std::size_t begin = 0; begin <= text.size() && first_content == 0;) {
      const std::size_t end = std::min(text.find('\n', begin), text.size());
      const std::string_view l(text.data() + begin, end - begin);
      ++at_line;
      const auto first = l.find_first_not_of(" \t\r");
      if (first != std::string_view::npos && l[first] != '#' && !l.starts_with("---"))
        first_content = at_line;
      begin = end + 1;
    }
    if (first_content > 0)
      reader.fail(first_content, "", "YAML syntax error: no document could be read from this line on");
    reader.fail(0, "", "the file is empty: expected a mapping of scenario keys (see docs/scenario.md)");
  }
  const YAML::Node& root_node = document;
  check_tags(reader, root_node, "");

  if (!root_node.IsMap()) {
    reader.fail(line_of(root_node.Mark()), "",
                "the top level must be a mapping of scenario keys" + got(root_node));
  }
  const Mapping root = reader.mapping(at_value(root_node, "", line_of(root_node.Mark())));
  reader.allow(root, "");

  Scenario s;
  s.source = source;
  s.text = text;
  if (const auto* v = root.get("name")) s.name = reader.label(*v, kMaxNameLength, false, true);
  if (const auto* v = root.get("description"))
    s.description = reader.label(*v, kMaxDescriptionLength, true, false);

  const auto section_line = [&](std::string_view name) {
    const Located* v = root.get(name);
    return v ? v->key_line : 0;
  };

  if (const auto* v = root.get("grid")) s.grid = parse_grid(reader, *v);
  if (const auto* v = root.get("prior")) s.prior = parse_prior(reader, *v);
  if (const auto* v = root.get("sensor")) s.sensor = parse_sensor(reader, *v);
  int convolution_line = 0;
  if (const auto* v = root.get("target")) s.motion = parse_target(reader, *v, convolution_line);
  int start_line = 0;
  if (const auto* v = root.get("vehicle")) parse_vehicle(reader, *v, s.vehicle, s.start, start_line);
  PatternKeys pattern_keys;
  if (const auto* v = root.get("planner")) s.planner = parse_planner(reader, *v, pattern_keys);
  if (const auto* v = root.get("mission")) {
    parse_mission(reader, *v, s);
  } else {
    reader.backstop(0, "mission", [&] { mission_options(s).validate(); });
  }

  // Checks across sections. A default value that clashes with a given one is reported where the
  // given one was written.
  if (!s.grid.contains(s.start.x, s.start.y)) {
    reader.fail(first_positive({start_line, section_line("vehicle"), section_line("grid")}), "vehicle.start",
                "must lie inside the grid, x in [" + format_number(s.grid.x_min) + ", " +
                    format_number(s.grid.x_max()) + ") m and y in [" + format_number(s.grid.y_min) + ", " +
                    format_number(s.grid.y_max()) + ") m (got x " + format_number(s.start.x) + ", y " +
                    format_number(s.start.y) + ")");
  }
  reader.backstop(first_positive({convolution_line, section_line("target")}), "target",
                  [&] { check_convolution(s); });
  // Memory before the first belief is built: a grid too large for this machine is refused, with
  // the estimate, instead of running out of memory.
  WorkEstimate work;
  reader.backstop(first_positive({section_line("target"), section_line("sensor"), 1}), "target",
                  [&] { work = estimate_work(s); });
  try {
    check_work(s, work, memory_limit(), 0.0);
  } catch (const ScenarioError& e) {
    reader.fail(first_positive({section_line(e.key().substr(0, e.key().find('.'))), 1}), e.key(),
                e.constraint());
  }
  // A piecewise-constant plan of a drifting target keeps a predicted belief per step it looks
  // ahead, on its planning grid: refused here, not at the first plan.
  if (const auto* pc = std::get_if<PiecewiseConstantOptions>(&s.planner.options);
      pc && !s.motion.is_stationary()) {
    const double f = pc->planning_cell_factor;
    const double cells = std::ceil(s.grid.nx / f) * std::ceil(s.grid.ny / f);
    const double steps = std::min(static_cast<double>(pc->horizon_steps()), std::round(s.duration / s.dt));
    if (steps * cells > static_cast<double>(RolloutEngine::kMaxPredictedCells)) {
      reader.fail(first_positive({section_line("planner"), 1}), "planner.parameters",
                  "a plan of " + format_number(steps) + " steps on " + format_number(cells) +
                      " planning cells keeps " + format_number(steps * cells) +
                      " predicted cells, more than " +
                      format_number(static_cast<double>(RolloutEngine::kMaxPredictedCells)) +
                      ": shorten the horizon (parameters x steps_per_parameter) or coarsen the planning grid "
                      "(planning_cell_factor)");
    }
  }
  reader.backstop(first_positive({section_line("prior"), section_line("grid")}), "prior",
                  [&] { (void)make_prior_belief(s.grid, s.prior); });
  resolve_pattern_defaults(s, pattern_keys);
  if (const auto* pattern = std::get_if<PatternOptions>(&s.planner.options)) {
    reader.backstop(first_positive({section_line("planner"), 1}), "planner", [&] {
      const auto sensor = make_sensor(s);
      (void)resolve_pattern(*pattern, DetectionTable(*sensor, s.sensor.threshold), s.vehicle.speed, s.dt);
    });
  }
  return s;
}

Scenario load_scenario_file(const std::string& path) {
  std::error_code ignored;
  // A directory opens as a stream on Linux, and then reads as empty.
  if (std::filesystem::is_directory(path, ignored)) throw ScenarioError(path, 0, "", "cannot read file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "", "cannot read file");
  // Read no more than one byte past the limit, whatever the file is (/dev/zero never ends).
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ScenarioError(path, 0, "", "cannot read file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  return parse_scenario(text, path);
}

double drift_direction_from_bearing(double bearing_deg, BearingConvention convention) {
  const double towards = convention == BearingConvention::wind_from ? bearing_deg + 180.0 : bearing_deg;
  // Wrapped in degrees, where multiples of 90 are exact: wind from 270° is exactly 0 rad.
  return degrees_to_radians(std::remainder(90.0 - towards, 360.0));
}

void DriftDiffusionSpec::validate() const {
  for (const double v : velocity) {
    if (!(std::abs(v) <= kMaxSpeed))
      throw std::invalid_argument("target.velocity: each component must be in [-100, 100] m/s (got " +
                                  format_number(v) + ")");
  }
  for (const double d : diffusion) {
    if (!(std::abs(d) <= kMaxDiffusion))
      throw std::invalid_argument("target.diffusion: each entry must be in [-1e6, 1e6] m^2/s (got " +
                                  format_number(d) + ")");
  }
  validate_diffusion(diffusion);
}

const std::string& paper_scenario_text() {
  static const std::string text{generated::kPaperScenarioText};
  return text;
}

Scenario paper_scenario() { return parse_scenario(paper_scenario_text(), "<embedded paper scenario>"); }

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names{"greedy",           "receding_horizon", "piecewise_constant",
                                              "expanding_square", "sector",           "parallel_track",
                                              "lawnmower",        "random_walk"};
  return names;
}

Scenario with_named_planner(const Scenario& scenario, const std::string& name) {
  Scenario s = scenario;
  s.name = scenario.name + "/" + name;
  if (name == "greedy") {
    s.planner.options = GreedyOptions{};
  } else if (name == "receding_horizon") {
    PiecewiseConstantOptions o;
    o.parameters = 3;
    o.steps_per_parameter = 10;
    o.replan_period = 10;
    o.budget.max_evaluations = 300;
    s.planner.options = o;
  } else if (name == "piecewise_constant") {
    PiecewiseConstantOptions o;
    // Ten seconds a turn rate, clamped before the conversion (a scan period may be tiny).
    o.steps_per_parameter = static_cast<int>(std::clamp(
        std::round(10.0 / s.dt), 1.0, static_cast<double>(PiecewiseConstantOptions::kMaxStepsPerParameter)));
    o.parameters =
        static_cast<int>(std::clamp(std::ceil(s.duration / (o.steps_per_parameter * s.dt)), 1.0, 12.0));
    s.planner.options = o;
  } else if (name == "random_walk") {
    s.planner.options = RandomWalkSpec{};
  } else {
    const std::map<std::string, Pattern> patterns{{"expanding_square", Pattern::expanding_square},
                                                  {"sector", Pattern::sector},
                                                  {"parallel_track", Pattern::parallel_track},
                                                  {"lawnmower", Pattern::lawnmower}};
    const auto it = patterns.find(name);
    if (it == patterns.end()) throw std::invalid_argument("unknown planner '" + name + "'");
    PatternOptions o;
    o.pattern = it->second;
    s.planner.options = o;
    resolve_pattern_defaults(s, PatternKeys{});
  }
  return s;
}

std::unique_ptr<SensorModel> make_sensor(const Scenario& scenario) {
  return std::visit(
      [](const auto& parameters) -> std::unique_ptr<SensorModel> {
        using P = std::decay_t<decltype(parameters)>;
        if constexpr (std::is_same_v<P, RadarParameters>) {
          return std::make_unique<RadarSensor>(parameters);
        } else {
          return std::make_unique<DiscSensor>(parameters);
        }
      },
      scenario.sensor.model);
}

std::unique_ptr<MotionModel> make_motion(const Scenario& scenario) {
  if (auto motion = make_kernel_motion(scenario.motion)) return motion;
  return std::make_unique<StationaryTarget>();
}

std::unique_ptr<Planner> make_planner(const Scenario& scenario) {
  return std::visit(
      [](const auto& options) -> std::unique_ptr<Planner> {
        using O = std::decay_t<decltype(options)>;
        if constexpr (std::is_same_v<O, GreedyOptions>) {
          return std::make_unique<GreedyPlanner>(options);
        } else if constexpr (std::is_same_v<O, PiecewiseConstantOptions>) {
          return std::make_unique<PiecewiseConstantPlanner>(options);
        } else if constexpr (std::is_same_v<O, PatternOptions>) {
          return std::make_unique<PatternPlanner>(options);
        } else {
          return std::make_unique<RandomWalkPlanner>(options.seed, options.hold);
        }
      },
      scenario.planner.options);
}

namespace {
//! The rule parse_times() applies to a file's times, for times set in code: each in
//! [dt, duration], sorted, each on a scan of its own.
void check_times(const std::vector<double>& times, const Scenario& s, const std::string& key) {
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    if (!(t <= s.duration) || scan_of(t, s.dt) < 1)
      throw std::invalid_argument(key + ": each must lie in [dt, duration] = [" + format_number(s.dt) + ", " +
                                  format_number(s.duration) + "] s (got " + format_number(t) + ")");
    if (k > 0 && !(scan_of(t, s.dt) > scan_of(times[k - 1], s.dt)))
      throw std::invalid_argument(key + ": must be increasing, each on a scan of its own (got " +
                                  format_number(times[k - 1]) + " then " + format_number(t) + " s)");
  }
}
}  // namespace

PreparedScenario prepare(const Scenario& scenario) {
  // A Scenario built in code carries no line numbers: errors here point at the key only.
  const auto at_key = [&](const std::string& key, const auto& build) {
    try {
      return build();
    } catch (const std::invalid_argument& e) {
      auto [named, constraint] = split_message(e.what(), key, /*any_section=*/true);
      throw ScenarioError(scenario.source, 0, std::move(named), std::move(constraint));
    }
  };
  // What parsing checks across sections, checked here too: a Scenario built in code is refused
  // for what a file would be.
  at_key("grid", [&] {
    scenario.grid.validate();
    return 0;
  });
  at_key("mission", [&] {
    mission_options(scenario).validate();
    check_times(scenario.report_times, scenario, "mission.report_times");
    check_times(scenario.snapshot_times, scenario, "mission.snapshot_times");
    return 0;
  });
  at_key("vehicle", [&] {
    scenario.vehicle.validate();
    if (!scenario.grid.contains(scenario.start.x, scenario.start.y) || !std::isfinite(scenario.start.heading))
      throw std::invalid_argument("vehicle.start: must lie inside the grid, with a finite heading");
    return 0;
  });
  PreparedScenario prepared;
  prepared.prior = at_key("prior", [&] { return make_prior_belief(scenario.grid, scenario.prior); });
  prepared.motion = at_key("target", [&] {
    check_convolution(scenario);
    return std::shared_ptr<const MotionModel>(make_motion(scenario));
  });
  prepared.sensor =
      at_key("sensor", [&] { return std::shared_ptr<const SensorModel>(make_sensor(scenario)); });
  prepared.detection = at_key("sensor", [&] {
    return std::make_shared<const DetectionTable>(*prepared.sensor, scenario.sensor.threshold);
  });
  prepared.planner = at_key("planner", [&] {
    // A pattern's spacing comes from its sensor's sweep width: one that sweeps nothing is refused now.
    if (const auto* pattern = std::get_if<PatternOptions>(&scenario.planner.options))
      (void)resolve_pattern(*pattern, *prepared.detection, scenario.vehicle.speed, scenario.dt);
    return make_planner(scenario);
  });
  return prepared;
}

MissionResult run_scenario(const Scenario& scenario, std::function<void(const MissionProgress&)> progress,
                           const std::atomic<bool>* stop) {
  PreparedScenario prepared = prepare(scenario);
  MissionOptions options = mission_options(scenario);
  options.progress = std::move(progress);
  options.stop = stop;
  return run_mission(prepared.prior, prepared.motion, prepared.detection, scenario.vehicle, scenario.start,
                     *prepared.planner, options);
}

}  // namespace castaway
