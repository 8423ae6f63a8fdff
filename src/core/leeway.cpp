#include "castaway/core/leeway.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "castaway/core/parameter_error.hpp"
#include "castaway/leeway_classes.hpp"
#include "checks.hpp"

namespace castaway {
// Named, not anonymous: the unity build merges the anonymous namespaces of several sources.
namespace leeway_table {

constexpr std::array<std::string_view, 12> kColumns = {"key",
                                                       "id",
                                                       "description",
                                                       "dw_slope_pct",
                                                       "dw_offset_cm_s",
                                                       "dw_std_cm_s",
                                                       "cw_right_slope_pct",
                                                       "cw_right_offset_cm_s",
                                                       "cw_right_std_cm_s",
                                                       "cw_left_slope_pct",
                                                       "cw_left_offset_cm_s",
                                                       "cw_left_std_cm_s"};

//! Sub-classes are marked by up to this many `>`.
constexpr int kMaxDepth = 3;

[[noreturn]] void fail(std::size_t line, const std::string& what) {
  throw std::logic_error("embedded leeway table (data/leeway-classes.csv), line " + std::to_string(line) +
                         ": " + what);
}

//! The fields of one CSV line (RFC 4180: a field in double quotes may hold commas, "" is a quote).
std::vector<std::string> split_fields(std::string_view text, std::size_t line) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (true) {
    std::string field;
    if (i < text.size() && text[i] == '"') {
      ++i;
      while (true) {
        if (i >= text.size()) fail(line, "unterminated quoted field");
        if (text[i] == '"') {
          if (i + 1 < text.size() && text[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += text[i++];
      }
      if (i < text.size() && text[i] != ',') fail(line, "text after a closing quote");
    } else {
      const std::size_t end = std::min(text.find(',', i), text.size());
      field.assign(text.substr(i, end - i));
      if (field.find('"') != std::string::npos) fail(line, "a quote inside an unquoted field");
      i = end;
    }
    fields.push_back(std::move(field));
    if (i >= text.size()) return fields;
    ++i;  // the comma
  }
}

double parse_number(const std::string& field, std::size_t line, std::string_view column) {
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    fail(line, std::string(column) + " is not a finite number: '" + field + "'");
  return value;
}

//! A slope in % and an offset and standard deviation in cm/s, in SI.
LeewayCoefficients coefficients(const std::vector<std::string>& f, std::size_t first, std::size_t line) {
  return {parse_number(f[first], line, kColumns[first]) / 100.0,
          parse_number(f[first + 1], line, kColumns[first + 1]) / 100.0,
          parse_number(f[first + 2], line, kColumns[first + 2]) / 100.0};
}

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& ch : out)
    if (ch >= 'a' && ch <= 'z') ch = static_cast<char>(ch - 'a' + 'A');
  return out;
}

std::vector<LeewayClass> parse(std::string_view text) {
  std::vector<LeewayClass> classes;
  std::size_t line = 0;
  bool header = true;
  int previous_depth = -1;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    std::string_view row = text.substr(0, end);
    text.remove_prefix(std::min(end + 1, text.size()));
    ++line;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    if (row.empty()) continue;
    const std::vector<std::string> f = split_fields(row, line);
    if (f.size() != kColumns.size())
      fail(line, std::to_string(f.size()) + " fields, not " + std::to_string(kColumns.size()));
    if (header) {
      for (std::size_t k = 0; k < kColumns.size(); ++k)
        if (f[k] != kColumns[k])
          fail(line, "column " + std::to_string(k + 1) + " is '" + f[k] + "', not '" +
                         std::string(kColumns[k]) + "'");
      header = false;
      continue;
    }
    LeewayClass c;
    c.key = f[0];
    if (c.key.empty()) fail(line, "empty key");
    const char* id_end = f[1].data() + f[1].size();
    const auto [ptr, ec] = std::from_chars(f[1].data(), id_end, c.id);
    if (ec != std::errc() || ptr != id_end || c.id <= 0)
      fail(line, "id is not a positive integer: '" + f[1] + "'");
    const std::size_t markers = std::min(f[2].find_first_not_of('>'), f[2].size());
    c.depth = static_cast<int>(markers);
    if (c.depth > kMaxDepth || c.depth > previous_depth + 1)
      fail(line, "sub-class marker of depth " + std::to_string(c.depth) + " below a class of depth " +
                     std::to_string(previous_depth));
    previous_depth = c.depth;
    const std::size_t text_start = f[2].find_first_not_of(' ', markers);
    if (text_start == std::string::npos) fail(line, "empty description");
    c.description = f[2].substr(text_start);
    c.downwind = coefficients(f, 3, line);
    c.right = coefficients(f, 6, line);
    c.left = coefficients(f, 9, line);
    try {
      c.validate();
    } catch (const ParameterError& e) {
      fail(line, e.what());
    }
    for (const LeewayClass& other : classes) {
      if (upper(other.key) == upper(c.key)) fail(line, "key '" + c.key + "' repeats '" + other.key + "'");
      if (other.id == c.id) fail(line, "id " + std::to_string(c.id) + " repeats that of " + other.key);
    }
    classes.push_back(std::move(c));
  }
  if (header) fail(line, "no header");
  return classes;
}

//! Levenshtein distance between two upper-cased keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

void require_finite(double value, const char* field, const std::string& key) {
  if (!std::isfinite(value))
    throw ParameterError(
        field, "must be a finite number (got " + detail::format_value(value) + ") in class '" + key + "'");
}

void require_non_negative(double value, const char* field, const char* unit, const std::string& key) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw ParameterError(field, std::string("must be finite and non-negative") + unit + " (got " +
                                    detail::format_value(value) + ") in class '" + key + "'");
}

}  // namespace leeway_table

void LeewayClass::validate() const {
  using leeway_table::require_finite;
  using leeway_table::require_non_negative;
  require_non_negative(downwind.slope, "LeewayClass.downwind.slope", "", key);
  require_finite(downwind.offset, "LeewayClass.downwind.offset", key);
  require_non_negative(downwind.sd, "LeewayClass.downwind.sd", " m/s", key);
  require_finite(right.slope, "LeewayClass.right.slope", key);
  require_finite(right.offset, "LeewayClass.right.offset", key);
  require_non_negative(right.sd, "LeewayClass.right.sd", " m/s", key);
  require_finite(left.slope, "LeewayClass.left.slope", key);
  require_finite(left.offset, "LeewayClass.left.offset", key);
  require_non_negative(left.sd, "LeewayClass.left.sd", " m/s", key);
}

const std::vector<LeewayClass>& leeway_classes() {
  // Initialised once, on first use; C++11 makes that safe from several threads.
  static const std::vector<LeewayClass> classes = leeway_table::parse(generated::kLeewayClassesCsv);
  return classes;
}

const LeewayClass& leeway_class(std::string_view key) {
  const std::vector<LeewayClass>& classes = leeway_classes();
  const std::string wanted = leeway_table::upper(key);
  for (const LeewayClass& c : classes)
    if (leeway_table::upper(c.key) == wanted) return c;
  std::vector<std::pair<std::size_t, std::size_t>> ranked;  // (distance, index): ties in table order
  ranked.reserve(classes.size());
  for (std::size_t k = 0; k < classes.size(); ++k)
    ranked.emplace_back(leeway_table::edit_distance(wanted, leeway_table::upper(classes[k].key)), k);
  const std::size_t shown = std::min<std::size_t>(3, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(shown), ranked.end());
  std::string constraint = "unknown object class '";
  constraint += key;
  constraint += "'; nearest:";
  for (std::size_t k = 0; k < shown; ++k) {
    constraint += k == 0 ? " " : ", ";
    constraint += classes[ranked[k].second].key;
  }
  throw ParameterError("LeewayParameters.object_class", constraint);
}

LeewayResponse leeway_response(const LeewayClass& c, LeewayBranch branch, std::array<double, 2> wind) {
  LeewayResponse response;
  const double speed = std::sqrt(wind[0] * wind[0] + wind[1] * wind[1]);
  if (speed == 0.0) return response;  // calm: no downwind direction, no leeway
  const std::array<double, 2> down = {wind[0] / speed, wind[1] / speed};
  const std::array<double, 2> right = {down[1], -down[0]};  // 90° clockwise from downwind
  const LeewayCoefficients& cross = c.crosswind(branch);
  const double along = c.downwind.slope * speed + c.downwind.offset;
  const double across = cross.slope * speed + cross.offset;
  // The error is split evenly between slope and offset: sd at the reference wind, half at calm.
  const double scale = 0.5 + speed / (2.0 * kLeewaySdReferenceWind);
  for (std::size_t k = 0; k < 2; ++k) {
    response.nominal[k] = along * down[k] + across * right[k];
    response.per_downwind_error[k] = c.downwind.sd * scale * down[k];
    response.per_crosswind_error[k] = cross.sd * scale * right[k];
  }
  return response;
}

std::array<double, 2> leeway_velocity(const LeewayClass& c, LeewayBranch branch, std::array<double, 2> wind) {
  return leeway_response(c, branch, wind).nominal;
}

LeewayErrorMoments leeway_error_moments(const LeewayClass& c) {
  LeewayErrorMoments m;
  if (!(c.downwind.sd > 0.0)) {
    m.downwind_lower = -std::numeric_limits<double>::infinity();
    return m;
  }
  // a_dw + σ z / (2 U_ref) >= 0; the standard normal truncated below at α has mean λ = φ(α) / (1 − Φ(α))
  // and variance 1 + α λ − λ².
  const double alpha = -2.0 * kLeewaySdReferenceWind * c.downwind.slope / c.downwind.sd;
  const double density = std::exp(-0.5 * alpha * alpha) / std::sqrt(2.0 * std::numbers::pi);
  const double kept = 0.5 * std::erfc(alpha / std::numbers::sqrt2);
  const double lambda = density / kept;
  m.downwind_lower = alpha;
  m.downwind_mean = lambda;
  m.downwind_variance = 1.0 + alpha * lambda - lambda * lambda;
  return m;
}

std::array<double, 2> mean_leeway_velocity(const LeewayClass& c, LeewayBranch branch,
                                           std::array<double, 2> wind) {
  const LeewayResponse r = leeway_response(c, branch, wind);
  const double mean = leeway_error_moments(c).downwind_mean;
  return {r.nominal[0] + mean * r.per_downwind_error[0], r.nominal[1] + mean * r.per_downwind_error[1]};
}

std::array<double, 3> leeway_velocity_covariance(const LeewayClass& c, LeewayBranch branch,
                                                 std::array<double, 2> wind) {
  const LeewayResponse r = leeway_response(c, branch, wind);
  const double var = leeway_error_moments(c).downwind_variance;
  const auto& d = r.per_downwind_error;
  const auto& x = r.per_crosswind_error;
  return {var * d[0] * d[0] + x[0] * x[0], var * d[0] * d[1] + x[0] * x[1], var * d[1] * d[1] + x[1] * x[1]};
}

void LeewayParameters::validate() const {
  (void)castaway::leeway_class(object_class);
  detail::require_in(jibing_rate, "LeewayParameters.jibing_rate", 0.0, true, kMaxJibingRate, true, "1/s");
}

double jibe_probability(double jibing_rate, double dt) {
  if (!(jibing_rate >= 0.0) || !std::isfinite(jibing_rate) || !(dt >= 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("jibe_probability: the jibing rate (" + detail::format_value(jibing_rate) +
                                " 1/s) and dt (" + detail::format_value(dt) +
                                " s) must be finite and non-negative");
  return -std::expm1(-jibing_rate * dt);
}

std::array<double, 2> LeewayObject::velocity(const LeewayClass& c, std::array<double, 2> wind) const {
  const LeewayResponse r = leeway_response(c, branch, wind);
  return {
      r.nominal[0] + downwind_error * r.per_downwind_error[0] + crosswind_error * r.per_crosswind_error[0],
      r.nominal[1] + downwind_error * r.per_downwind_error[1] + crosswind_error * r.per_crosswind_error[1]};
}

bool LeewayObject::step_branch(double probability, double uniform) {
  if (!(uniform < probability)) return false;
  branch = other_branch(branch);
  return true;
}

LeewayObject sample_leeway_object(const LeewayClass& c, LeewayBranch branch, std::mt19937_64& rng) {
  c.validate();
  const double lower = leeway_error_moments(c).downwind_lower;
  std::normal_distribution<double> normal(0.0, 1.0);
  LeewayObject object;
  object.branch = branch;
  // lower <= 0 (a_dw >= 0): at least half the draws are kept.
  do {
    object.downwind_error = normal(rng);
  } while (object.downwind_error < lower);
  object.crosswind_error = normal(rng);
  return object;
}

LeewayObject sample_leeway_object(const LeewayClass& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const LeewayBranch branch = uniform(rng) < 0.5 ? LeewayBranch::right : LeewayBranch::left;
  return sample_leeway_object(c, branch, rng);
}

}  // namespace castaway
