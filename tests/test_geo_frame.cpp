// The local metric frame (round trips, distances against GeographicLib's geodesics, the rotation of
// vector axes) and UTC times (ISO 8601 parsing and formatting).

#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "castaway/core/parameter_error.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/utc_time.hpp"

namespace geo_frame_test {

using castaway::ParameterError;
using castaway::geo::format_utc_time;
using castaway::geo::GeoPoint;
using castaway::geo::LocalFrame;
using castaway::geo::parse_utc_time;
using castaway::geo::UtcTime;

constexpr double kDeg = std::numbers::pi / 180.0;

//! A point within `radius` [m] of `origin`, uniform over the disc (by geodesic direct).
GeoPoint random_point_near(const GeoPoint& origin, double radius, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double distance = radius * std::sqrt(unit(rng));
  const double azimuth = 360.0 * unit(rng);
  double lat = 0.0, lon = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(origin.latitude, origin.longitude, azimuth, distance, lat, lon);
  return {lat, lon};
}

double geodesic_distance(const GeoPoint& a, const GeoPoint& b) {
  double s = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latitude, a.longitude, b.latitude, b.longitude, s);
  return s;
}

const GeoPoint kOrigins[] = {{61.0, 4.0}, {0.0, 0.0}, {80.0, -30.0}, {-45.0, 170.0}};

TEST(LocalFrame, RoundTripWithinAMillimetre) {
  std::mt19937_64 rng(12);
  for (const double radius : {100e3, 1000e3}) {
    double worst = 0.0, worst_local = 0.0;
    for (const auto& origin : kOrigins) {
      const LocalFrame frame(origin);
      for (int k = 0; k < 2000; ++k) {
        const GeoPoint p = random_point_near(origin, radius, rng);
        const auto local = frame.to_local(p);
        const GeoPoint back = frame.to_geographic(local);
        worst = std::max(worst, geodesic_distance(p, back));
        const auto again = frame.to_local(back);
        worst_local = std::max(worst_local, std::hypot(again[0] - local[0], again[1] - local[1]));
      }
    }
    EXPECT_LE(worst, 1e-3) << "within " << radius << " m";
    EXPECT_LE(worst_local, 1e-3) << "within " << radius << " m";
    std::printf("round trip within %.0f km: worst %.3g m on the ground, %.3g m in the frame\n", radius / 1e3,
                worst, worst_local);
  }
}

// The frame is azimuthal equidistant: distances from the origin are geodesic ones, and between
// points the map's scale across the radius, (r/R)/sin(r/R) ≈ 1 + r²/6R², errs by at most 4e-5 at
// 100 km, below the 1e-4 (the tangent plane would miss it: 1.1e-4).
double worst_distance_error(double radius, bool from_origin, std::mt19937_64& rng) {
  double worst = 0.0;
  for (const auto& origin : kOrigins) {
    const LocalFrame frame(origin);
    for (int k = 0; k < 4000; ++k) {
      const GeoPoint a = from_origin ? origin : random_point_near(origin, radius, rng);
      const GeoPoint b = random_point_near(origin, radius, rng);
      const double geodesic = geodesic_distance(a, b);
      if (geodesic < 1.0) continue;
      const auto pa = frame.to_local(a), pb = frame.to_local(b);
      const double euclidean = std::hypot(pa[0] - pb[0], pa[1] - pb[1]);
      worst = std::max(worst, std::abs(euclidean - geodesic) / geodesic);
    }
  }
  return worst;
}

TEST(LocalFrame, DistancesNearTheOriginMatchGeodesics) {
  std::mt19937_64 rng(7);
  const double within_90 = worst_distance_error(90e3, false, rng);
  const double within_100 = worst_distance_error(100e3, false, rng);
  const double from_origin = worst_distance_error(100e3, true, rng);
  EXPECT_LE(within_90, 1e-4);
  EXPECT_LE(within_100, 1e-4);
  EXPECT_LE(from_origin, 1e-9);
  std::printf(
      "worst relative distance error: %.3g between points within 90 km, %.3g within 100 km, %.3g "
      "from the origin to 100 km\n",
      within_90, within_100, from_origin);
}

TEST(LocalFrame, AxesAreTheOriginsEastAndNorth) {
  const LocalFrame frame({61.0, 4.0});
  const auto north = frame.to_local({61.01, 4.0});
  const auto east = frame.to_local({61.0, 4.01});
  EXPECT_NEAR(north[0], 0.0, 1e-6);
  EXPECT_GT(north[1], 1000.0);
  EXPECT_GT(east[0], 500.0);
  EXPECT_NEAR(east[1], 0.0, 0.1);  // the parallel curves below the tangent plane's x axis
  EXPECT_NEAR(frame.axis_rotation({61.0, 4.0}), 0.0, 1e-12);
}

TEST(LocalFrame, AxisRotationIsTheConvergenceOfTheMeridians) {
  // 100 km east of 61° N: the local north leans towards the pole, which lies on the frame's y axis,
  // by about Δλ sin φ (1.6°).
  const GeoPoint origin{61.0, 4.0};
  const LocalFrame frame(origin);
  double lat = 0.0, lon = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(origin.latitude, origin.longitude, 90.0, 100e3, lat, lon);
  const double angle = frame.axis_rotation({lat, lon});
  const double expected = (lon - origin.longitude) * kDeg * std::sin(lat * kDeg);
  EXPECT_NEAR(angle, expected, 0.02 * expected);
  EXPECT_NEAR(angle / kDeg, 1.6, 0.05);
  // A wind blowing to true north there has a negative x component in the frame; the map back
  // restores it and lengths are kept.
  const auto v = frame.to_frame_axes({lat, lon}, {0.0, 10.0});
  EXPECT_LT(v[0], -0.2);
  EXPECT_NEAR(std::hypot(v[0], v[1]), 10.0, 1e-12);
  const auto back = frame.to_east_north({lat, lon}, v);
  EXPECT_NEAR(back[0], 0.0, 1e-12);
  EXPECT_NEAR(back[1], 10.0, 1e-12);
  // The rotation is that of the map: a small step along the local north moves the frame point
  // along the rotated axis.
  double lat2 = 0.0, lon2 = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(lat, lon, 0.0, 10.0, lat2, lon2);
  const auto p1 = frame.to_local({lat, lon}), p2 = frame.to_local({lat2, lon2});
  EXPECT_NEAR(std::atan2(p2[1] - p1[1], p2[0] - p1[0]), std::numbers::pi / 2 + angle, 1e-5);
}

TEST(LocalFrame, RefusesInvalidPointsNamingTheField) {
  try {
    (void)LocalFrame({91.0, 0.0});
    FAIL() << "latitude 91 accepted";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.field(), "GeoPoint.latitude");
    EXPECT_NE(std::string(error.what()).find("must be in [-90, 90] degrees (got 91)"), std::string::npos)
        << error.what();
  }
  const LocalFrame frame({61.0, 4.0});
  EXPECT_THROW((void)frame.to_local({-90.5, 0.0}), ParameterError);
  EXPECT_THROW((void)frame.to_local({std::nan(""), 0.0}), ParameterError);
  try {
    (void)frame.to_local({0.0, INFINITY});
    FAIL();
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.field(), "GeoPoint.longitude");
  }
  EXPECT_THROW((void)frame.to_geographic({std::nan(""), 0.0}), std::invalid_argument);
  EXPECT_THROW((void)frame.to_geographic({1.1e7, 0.0}), std::invalid_argument);
}

TEST(LocalFrame, LongitudesWrap) {
  const LocalFrame frame({10.0, 179.9});
  const auto a = frame.to_local({10.0, -179.9});
  const auto b = frame.to_local({10.0, 180.1});
  EXPECT_NEAR(a[0], b[0], 1e-6);
  EXPECT_NEAR(a[1], b[1], 1e-6);
  EXPECT_NEAR(a[0], 0.2 * kDeg * 6378137.0 * std::cos(10.0 * kDeg), 100.0);
}

TEST(UtcTime, KnownEpochValues) {
  EXPECT_EQ(parse_utc_time("1970-01-01T00:00:00Z").seconds, 0.0);
  EXPECT_EQ(parse_utc_time("2016-01-14T00:00:00Z").seconds, 1452729600.0);
  EXPECT_EQ(parse_utc_time("2016-01-14T00:30Z").seconds, 1452729600.0 + 1800.0);
  EXPECT_EQ(parse_utc_time("2016-02-29T12:00:00Z").seconds, 1456747200.0);
  EXPECT_EQ(parse_utc_time("1969-12-31T23:59:59Z").seconds, -1.0);
  EXPECT_EQ(parse_utc_time("2016-01-14T00:00:00.25Z").seconds, 1452729600.25);
}

TEST(UtcTime, ZonesAreConvertedToUtc) {
  const double utc = parse_utc_time("2016-01-14T00:30:00Z").seconds;
  EXPECT_EQ(parse_utc_time("2016-01-14T01:30:00+01:00").seconds, utc);
  EXPECT_EQ(parse_utc_time("2016-01-14T01:30:00+0100").seconds, utc);
  EXPECT_EQ(parse_utc_time("2016-01-14T01:30:00+01").seconds, utc);
  EXPECT_EQ(parse_utc_time("2016-01-13T21:00:00-03:30").seconds, utc);
  EXPECT_EQ(parse_utc_time("2016-01-14T00:30:00+00:00").seconds, utc);
}

TEST(UtcTime, FormatsAndRoundTrips) {
  EXPECT_EQ(format_utc_time(UtcTime{1452731400.0}), "2016-01-14T00:30:00Z");
  EXPECT_EQ(format_utc_time(UtcTime{1452731400.5}), "2016-01-14T00:30:00.5Z");
  EXPECT_EQ(format_utc_time(UtcTime{-1.0}), "1969-12-31T23:59:59Z");
  EXPECT_EQ(format_utc_time(UtcTime{0.0}), "1970-01-01T00:00:00Z");
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<long long> seconds(-2208988800LL, 4102444800LL);  // 1900 to 2100
  for (int k = 0; k < 2000; ++k) {
    const UtcTime t{static_cast<double>(seconds(rng))};
    const std::string text = format_utc_time(t);
    EXPECT_EQ(parse_utc_time(text), t) << text;
    EXPECT_EQ(format_utc_time(parse_utc_time(text)), text);
  }
  EXPECT_LT(parse_utc_time("2016-01-14T00:00:00Z"), parse_utc_time("2016-01-14T00:00:01Z"));
}

TEST(UtcTime, RefusesWhatIsNotAnIsoUtcDateTime) {
  const char* bad[] = {
      "2016-01-14T00:30:00",       // no zone
      "2016-02-30T00:00:00Z",      // no such day
      "2015-02-29T00:00:00Z",      // not a leap year
      "2016-13-01T00:00:00Z",      // month 13
      "2016-00-01T00:00:00Z",      // month 0
      "2016-01-14T25:00:00Z",      // hour 25
      "2016-01-14T24:00:00Z",      // hour 24
      "2016-01-14T00:60:00Z",      // minute 60
      "2016-01-14T00:00:61Z",      // second 61
      "2016-12-31T23:59:60Z",      // leap second
      "2016-01-14T00:30:00Zjunk",  // trailing text
      "2016-01-14 00:30:00Z",      // no T
      "2016-1-14T00:30:00Z",       // one-digit month
      "2016-01-14",                // no time
      "2016-01-14T00:30:00.Z",     // no fraction digits
      "2016-01-14T00:30:00+25:00",
      "",
  };
  for (const char* text : bad) {
    try {
      (void)parse_utc_time(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("2016-01-14T00:30:00Z"), std::string::npos) << message;
      EXPECT_NE(message.find(std::string("\"") + text + "\""), std::string::npos) << message;
    }
  }
  try {
    (void)parse_utc_time("2016-02-30T00:00:00Z");
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("no day 30"), std::string::npos) << error.what();
  }
  try {
    (void)parse_utc_time("2016-01-14T00:30:00");
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("zone is missing"), std::string::npos) << error.what();
  }
}

}  // namespace geo_frame_test
