// Internal to castaway::scenario: the YAML mechanics (yaml_reader.hpp).
#include "yaml_reader.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "castaway/core/parameter_error.hpp"

namespace castaway::detail {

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

//! Offset of the first byte where `text` stops being UTF-8 (RFC 3629: no overlong form, no
//! surrogate, nothing beyond U+10FFFF), or npos. Code points go to `out` when given.
std::size_t invalid_utf8_at(std::string_view text, std::u32string* out) {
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
                                                  bool any_section) {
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

std::pair<std::string, std::string> split_error(const std::logic_error& error, const std::string& section,
                                                bool any_section,
                                                const std::function<bool(std::string_view)>& written) {
  if (const auto* p = dynamic_cast<const ParameterError*>(&error)) {
    std::string key = key_of_field(p->field(), written);
    if (key.empty() || !(any_section || key == section || key.starts_with(section + ".")))
      return {section, p->field() + ": " + p->constraint()};
    // A key the file gives in degrees for a field the library keeps in radians: the constraint
    // is the field's, and says so.
    const ScenarioKey* spec = find_scenario_key(key);
    if (spec != nullptr && spec->unit == "deg") return {key, p->field() + " " + p->constraint()};
    // A field no key sets, reported at its section: the constraint names it.
    if (spec != nullptr && spec->kind == KeyKind::section && p->field().find('.') != std::string::npos)
      return {key, p->field() + ": " + p->constraint()};
    return {key, p->constraint()};
  }
  return split_message(error.what(), section, any_section);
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

YAML::Node load_document(const Reader& reader, const std::string& text) {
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
  check_tags(reader, document, "");
  return document;
}

}  // namespace castaway::detail
