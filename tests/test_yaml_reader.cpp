// The YAML mechanics of the scenario format on their own (src/scenario/yaml_reader.hpp): the
// number grammar, UTF-8 and label checks, located typed reads, and the guards of load_document.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "yaml_reader.hpp"

namespace castaway::detail {
namespace {

TEST(YamlNumbers, TheCoreSchemaGrammarAndNothingElse) {
  for (const char* ok : {"250", "-900", "0.004", ".004", "4e-3", "1.0e-5", "+1", "1.", "1E+07"})
    EXPECT_TRUE(looks_like_decimal(ok)) << ok;
  for (const char* no : {"", ".", "e5", "1e", "0x10", "1_000", "inf", "1,5", " 1", "1 ", "--1", "1e5.0"})
    EXPECT_FALSE(looks_like_decimal(no)) << no;
  for (const char* ok : {"160", "-1", "+7", "0"}) EXPECT_TRUE(looks_like_integer(ok)) << ok;
  for (const char* no : {"160.0", "1.6e2", "", "+", "1 6"}) EXPECT_FALSE(looks_like_integer(no)) << no;
  for (const char* nonfinite : {".inf", "-.inf", ".NaN", "inf", "Infinity", "+.inf"})
    EXPECT_TRUE(looks_like_non_finite(nonfinite)) << nonfinite;
}

TEST(YamlNumbers, OutOfRangeReadsAsZeroOrInfinite) {
  EXPECT_EQ(parse_number("1e400").kind, ScalarKind::non_finite);
  EXPECT_TRUE(std::isinf(parse_number("-1e400").value));
  EXPECT_EQ(parse_number("1e-400").kind, ScalarKind::number);
  EXPECT_EQ(parse_number("1e-400").value, 0.0);
  EXPECT_EQ(parse_number("4.9406564584124654e-324").value, 4.9406564584124654e-324);
  EXPECT_EQ(parse_number("+250").value, 250.0);
  EXPECT_EQ(parse_number(".nan").kind, ScalarKind::non_finite);
  EXPECT_EQ(parse_number("abc").kind, ScalarKind::other);
}

TEST(YamlText, Utf8IsCheckedAsRfc3629Says) {
  EXPECT_EQ(invalid_utf8_at("\xc3\x8ele d'Yeu \xe2\x82\xac \xf0\x9f\x9b\x9f"), std::string_view::npos);
  EXPECT_EQ(invalid_utf8_at("\xc0\xaf"), 0u);          // overlong '/'
  EXPECT_EQ(invalid_utf8_at("ok\xed\xa0\x80"), 2u);    // a surrogate
  EXPECT_EQ(invalid_utf8_at("ab\xe2\x82"), 2u);        // cut short
  EXPECT_EQ(invalid_utf8_at("\xf4\x90\x80\x80"), 0u);  // beyond U+10FFFF
  EXPECT_EQ(invalid_utf8_at("caf\xe9"), 3u);           // Latin-1
  std::u32string points;
  EXPECT_EQ(invalid_utf8_at("a\xc3\xa9", &points), std::string_view::npos);
  EXPECT_EQ(points, U"a\u00e9");
}

TEST(YamlText, LabelsHoldNoControlOrInvisibleCharacters) {
  EXPECT_EQ(forbidden_character(U"plain label", false), std::nullopt);
  EXPECT_EQ(forbidden_character(U"\x1b[2J", false), U'\x1b');
  EXPECT_EQ(forbidden_character(U"two\nlines", false), U'\n');
  EXPECT_EQ(forbidden_character(U"two\nlines\tand a tab", true), std::nullopt);
  EXPECT_EQ(forbidden_character(U"right\u202eleft", true), U'\u202e');
  EXPECT_EQ(forbidden_character(U"c1\u009b", true), U'\u009b');
  EXPECT_EQ(code_point_name(U'\u202e'), "U+202E");
}

TEST(YamlReader, ValuesAreReadAtTheirKeyAndLineWithTheirRange) {
  const Reader reader("r.yaml");
  const YAML::Node doc = load_document(reader, "sensor:\n  altitude: 2e5\n  p_std: 0.8\n");
  const Mapping root = reader.mapping(at_value(doc, "", 1));
  const Mapping sensor = reader.mapping(*root.get("sensor"));
  EXPECT_EQ(reader.number(*sensor.get("p_std")), 0.8);
  try {
    (void)reader.number(*sensor.get("altitude"));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "r.yaml:2: sensor.altitude: must be a number in (0, 100000] (got 2e5)");
  }
}

TEST(YamlReader, DuplicateKeysNameTheFirst) {
  const Reader reader("d.yaml");
  const YAML::Node doc = load_document(reader, "name: a\nname: b\n");
  try {
    (void)reader.mapping(at_value(doc, "", 1));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.constraint(), "duplicate key (first given on line 1)");
  }
}

TEST(YamlReader, ALongValueIsShortenedInMessages) {
  const YAML::Node node = YAML::Load(std::string(100, 'x'));
  EXPECT_EQ(got(node), " (got \"" + std::string(37, 'x') + "...\")");
  EXPECT_EQ(got(YAML::Load("[1, 2]")), " (got a list)");
  EXPECT_EQ(got(YAML::Load("250")), " (got 250)");
  EXPECT_EQ(got(YAML::Load("'250'")), " (got \"250\")");
}

TEST(YamlDocument, TheGuardsAnswerAtTheirLine) {
  const Reader reader("g.yaml");
  const auto line_of_refusal = [&](const std::string& text) {
    try {
      (void)load_document(reader, text);
      return -1;
    } catch (const ScenarioError& e) {
      return e.line();
    }
  };
  EXPECT_EQ(line_of_refusal("a: 1\nb: 2\nc: \x01\n"), 3);          // a control character
  EXPECT_EQ(line_of_refusal("a: 1\n# caf\xe9\n"), 2);              // not UTF-8
  EXPECT_EQ(line_of_refusal("a: 1\n---\nb: 2\n"), 3);              // a second document
  EXPECT_EQ(line_of_refusal("a: 1\n...\nb: 2\n"), 3);              // content after the end
  EXPECT_EQ(line_of_refusal("a: !!binary aGk=\n"), 1);             // a tag castaway does not read
  EXPECT_EQ(line_of_refusal(""), 0);                               // nothing at all
  EXPECT_EQ(line_of_refusal(std::string((1 << 20) + 1, '#')), 0);  // too large
  EXPECT_EQ(line_of_refusal("%YAML 1.2\n---\na: 1\n"), -1);        // a directive is fine
  EXPECT_EQ(load_document(reader, "%YAML 1.2\n---\na: 1\n")["a"].as<int>(), 1);
}

TEST(YamlMessages, ValidateMessagesSplitIntoKeyAndConstraint) {
  EXPECT_EQ(split_message("sensor.altitude: must be > 0", "sensor"),
            (std::pair<std::string, std::string>{"sensor.altitude", "must be > 0"}));
  // A message naming another section stays whole under this one, unless any section is allowed.
  EXPECT_EQ(split_message("grid.x_min: must be finite", "sensor").first, "sensor");
  EXPECT_EQ(split_message("grid.x_min: must be finite", "sensor", true).first, "grid.x_min");
  EXPECT_EQ(split_message("no key here", "target"),
            (std::pair<std::string, std::string>{"target", "no key here"}));
}

}  // namespace
}  // namespace castaway::detail
