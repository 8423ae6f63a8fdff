#include "castaway/geo/utc_time.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

namespace castaway::geo {

namespace utc_time_detail {

constexpr const char* kExpectedForm =
    "expected an ISO 8601 UTC date-time such as 2016-01-14T00:30:00Z (YYYY-MM-DDThh:mm[:ss[.fraction]] "
    "and a zone: Z, +hh:mm, -hh:mm, +hhmm or +hh)";

[[noreturn]] void refuse(std::string_view text, const std::string& problem) {
  std::string message = "invalid date-time \"";
  message += text;
  message += "\": ";
  message += problem;
  message += "; ";
  message += kExpectedForm;
  throw std::invalid_argument(message);
}

//! Reads exactly `count` decimal digits at `at`, advancing it; -1 when they are not there.
int read_digits(std::string_view text, std::size_t& at, int count) {
  int value = 0;
  for (int k = 0; k < count; ++k) {
    if (at >= text.size() || text[at] < '0' || text[at] > '9') return -1;
    value = value * 10 + (text[at] - '0');
    ++at;
  }
  return value;
}

void expect(std::string_view text, std::size_t& at, char c, const char* what) {
  if (at >= text.size() || text[at] != c) {
    refuse(text, std::string("expected '") + c + "' " + what + " at position " + std::to_string(at + 1));
  }
  ++at;
}

int field(std::string_view text, std::size_t& at, int count, const char* name) {
  const int value = read_digits(text, at, count);
  if (value < 0) {
    refuse(text, std::string("the ") + name + " must be " + std::to_string(count) + " digits (at position " +
                     std::to_string(at + 1) + ")");
  }
  return value;
}

}  // namespace utc_time_detail

UtcTime parse_utc_time(std::string_view text) {
  using namespace utc_time_detail;
  std::size_t at = 0;
  const int year = field(text, at, 4, "year");
  expect(text, at, '-', "after the year");
  const int month = field(text, at, 2, "month");
  expect(text, at, '-', "after the month");
  const int day = field(text, at, 2, "day");
  if (at >= text.size()) refuse(text, "the time of day and the zone are missing");
  if (text[at] != 'T' && text[at] != 't') refuse(text, "expected 'T' between the date and the time of day");
  ++at;
  const int hour = field(text, at, 2, "hour");
  expect(text, at, ':', "after the hour");
  const int minute = field(text, at, 2, "minute");
  int second = 0;
  double fraction = 0.0;
  if (at < text.size() && text[at] == ':') {
    ++at;
    second = field(text, at, 2, "second");
    if (at < text.size() && (text[at] == '.' || text[at] == ',')) {
      ++at;
      double scale = 0.1;
      const std::size_t first = at;
      while (at < text.size() && text[at] >= '0' && text[at] <= '9') {
        fraction += scale * (text[at] - '0');
        scale *= 0.1;
        ++at;
      }
      if (at == first) refuse(text, "no digits after the decimal point of the seconds");
    }
  }

  const std::chrono::year_month_day date{std::chrono::year{year},
                                         std::chrono::month{static_cast<unsigned>(month)},
                                         std::chrono::day{static_cast<unsigned>(day)}};
  if (month < 1 || month > 12) refuse(text, "the month must be 01 to 12 (got " + std::to_string(month) + ")");
  if (!date.ok()) refuse(text, "there is no day " + std::to_string(day) + " in that month");
  if (hour > 23) refuse(text, "the hour must be 00 to 23 (got " + std::to_string(hour) + ")");
  if (minute > 59) refuse(text, "the minute must be 00 to 59 (got " + std::to_string(minute) + ")");
  if (second == 60) refuse(text, "leap seconds (second 60) are not counted by UTC seconds since 1970");
  if (second > 59) refuse(text, "the second must be 00 to 59 (got " + std::to_string(second) + ")");

  if (at >= text.size()) refuse(text, "the zone is missing (a time without a zone is ambiguous)");
  int offset_minutes = 0;
  if (text[at] == 'Z' || text[at] == 'z') {
    ++at;
  } else if (text[at] == '+' || text[at] == '-') {
    const int sign = text[at] == '-' ? -1 : 1;
    ++at;
    const int offset_hours = field(text, at, 2, "zone's hours");
    int offset_mins = 0;
    if (at < text.size() && text[at] == ':') {
      ++at;
      offset_mins = field(text, at, 2, "zone's minutes");
    } else if (at < text.size()) {
      offset_mins = field(text, at, 2, "zone's minutes");
    }
    if (offset_hours > 23 || offset_mins > 59) refuse(text, "the zone's offset is not a time of day");
    offset_minutes = sign * (offset_hours * 60 + offset_mins);
  } else {
    refuse(text, "expected the zone (Z, +hh:mm or -hh:mm) at position " + std::to_string(at + 1));
  }
  if (at != text.size()) refuse(text, "unexpected text after the zone at position " + std::to_string(at + 1));

  const std::chrono::sys_days days{date};
  const std::int64_t whole = static_cast<std::int64_t>(days.time_since_epoch().count()) * 86400 +
                             hour * 3600 + minute * 60 + second - offset_minutes * 60;
  return UtcTime{static_cast<double>(whole) + fraction};
}

std::string format_utc_time(UtcTime time) {
  if (!std::isfinite(time.seconds)) throw std::invalid_argument("format_utc_time: the time is not finite");
  const auto microseconds = static_cast<std::int64_t>(std::llround(time.seconds * 1e6));
  const std::chrono::sys_time<std::chrono::microseconds> instant{std::chrono::microseconds{microseconds}};
  const auto days = std::chrono::floor<std::chrono::days>(instant);
  const std::chrono::year_month_day date{days};
  const std::chrono::hh_mm_ss clock{instant - days};
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%04d-%02u-%02uT%02d:%02d:%02d", static_cast<int>(date.year()),
                static_cast<unsigned>(date.month()), static_cast<unsigned>(date.day()),
                static_cast<int>(clock.hours().count()), static_cast<int>(clock.minutes().count()),
                static_cast<int>(clock.seconds().count()));
  std::string text = buffer;
  const auto fraction = static_cast<long long>(clock.subseconds().count());
  if (fraction != 0) {
    std::snprintf(buffer, sizeof buffer, ".%06lld", fraction);
    std::string digits = buffer;
    while (digits.back() == '0') digits.pop_back();
    text += digits;
  }
  text += 'Z';
  return text;
}

}  // namespace castaway::geo
