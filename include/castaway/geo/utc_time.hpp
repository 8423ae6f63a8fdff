#pragma once
//! Instants in UTC, read and written as ISO 8601 date-times.

#include <compare>
#include <string>
#include <string_view>

namespace castaway::geo {

//! An instant: seconds since 1970-01-01T00:00:00Z, without leap seconds (POSIX time) [s].
struct UtcTime {
  double seconds = 0.0;
  friend auto operator<=>(const UtcTime&, const UtcTime&) = default;
};

//! Seconds from `from` to `to` [s].
[[nodiscard]] inline double seconds_between(UtcTime from, UtcTime to) { return to.seconds - from.seconds; }

//! Reads `YYYY-MM-DDThh:mm[:ss[.fraction]]` followed by a zone, `Z`, `±hh:mm`, `±hhmm` or `±hh`
//! (converted to UTC). Throws std::invalid_argument saying what is wrong and showing the expected
//! form: a time without a zone, an impossible date or time of day, trailing text. A leap second
//! (ss = 60) is refused: UtcTime counts no leap seconds, so 23:59:60 has no value of its own.
[[nodiscard]] UtcTime parse_utc_time(std::string_view text);

//! "2016-01-14T00:30:00Z"; a fraction of a second, rounded to microseconds, only when non-zero
//! ("2016-01-14T00:30:00.5Z").
[[nodiscard]] std::string format_utc_time(UtcTime time);

}  // namespace castaway::geo
