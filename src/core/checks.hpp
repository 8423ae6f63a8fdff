#pragma once
// Internal: the range checks of the option structs' validate(), thrown as ParameterError with the
// field ("RadarParameters.p_std") and the constraint ("must be in (lo, hi] unit (got v)") apart,
// which the scenario layer maps to its keys.

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "castaway/core/parameter_error.hpp"

namespace castaway::detail {

//! A value as given: the shortest text that reads back as the same double (4294967306, 1e+15).
inline std::string format_value(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0.0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

//! A bound in a message: six significant digits (3.14159, 1e+07) are enough to read a range by.
inline std::string format_bound(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

//! A count computed in double: exact up to 10^12 (1000003 must not read as 1e+06 next to a limit
//! of 1000000), then to six digits.
inline std::string format_count(double v) {
  if (!(std::abs(v) < 1e12)) return std::isfinite(v) ? format_bound(v) : format_value(v);
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, 0);
  return std::string(buffer, result.ptr);
}

//! The interval [lo, hi], (lo, hi], … written as in a message. (Built by appending: GCC 12 warns
//! falsely, -Wrestrict, about a literal prepended to a temporary string.)
inline std::string describe_interval(double lo, bool lo_closed, double hi, bool hi_closed) {
  std::string text = lo_closed ? "[" : "(";
  text += format_bound(lo);
  text += ", ";
  text += format_bound(hi);
  text += hi_closed ? "]" : ")";
  return text;
}

//! Throws ParameterError(field, "must be in (lo, hi] unit (got v)") unless `value` is a finite number
//! in the interval. `unit` may be empty.
inline void require_in(double value, const std::string& field, double lo, bool lo_closed, double hi,
                       bool hi_closed, const std::string& unit = "") {
  const bool above = lo_closed ? value >= lo : value > lo;
  const bool below = hi_closed ? value <= hi : value < hi;
  if (above && below && std::isfinite(value)) return;
  std::string constraint = std::isfinite(value) ? "must be in " : "must be a finite number in ";
  constraint += describe_interval(lo, lo_closed, hi, hi_closed);
  if (!unit.empty()) {
    constraint += ' ';
    constraint += unit;
  }
  constraint += " (got ";
  constraint += format_value(value);
  constraint += ')';
  throw ParameterError(field, constraint);
}

//! Throws ParameterError(field, "must be an integer in [lo, hi] (got v)") unless lo <= value <= hi.
inline void require_integer_in(long long value, const std::string& field, long long lo, long long hi) {
  if (value >= lo && value <= hi) return;
  std::string constraint = "must be an integer in [";
  constraint += std::to_string(lo);
  constraint += ", ";
  constraint += std::to_string(hi);
  constraint += "] (got ";
  constraint += std::to_string(value);
  constraint += ')';
  throw ParameterError(field, constraint);
}

}  // namespace castaway::detail
