#include "castaway/report/routes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "castaway/core/parameter_error.hpp"

namespace castaway {

void RouteOptions::validate() const {
  if (!(tolerance >= kMinTolerance && tolerance <= kMaxTolerance)) {
    char text[128];
    std::snprintf(text, sizeof text, "must be in [%g, %g] m (got %g)", kMinTolerance, kMaxTolerance,
                  tolerance);
    throw ParameterError("RouteOptions.tolerance", text);
  }
}

namespace {

//! Distance from p to the closed segment ab [m].
double segment_distance(std::array<double, 2> p, std::array<double, 2> a, std::array<double, 2> b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length2 = dx * dx + dy * dy;
  double u = length2 > 0.0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + u * dx), p[1] - (a[1] + u * dy));
}

//! Where a route flown linearly in time from pose `lo` to pose `hi` is at pose i's time.
std::array<double, 2> synchronous(const Pose& a, const Pose& b, std::size_t lo, std::size_t hi,
                                  std::size_t i) {
  const double u = static_cast<double>(i - lo) / static_cast<double>(hi - lo);
  return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)};
}

//! The flying part of a track: {pose at launch, last scanned pose}; {1, 0} when it never flew.
std::pair<std::size_t, std::size_t> flying_span(const Track& track) {
  const auto first = std::find(track.scanned.begin(), track.scanned.end(), true);
  if (first == track.scanned.end()) return {1, 0};
  const auto last = std::find(track.scanned.rbegin(), track.scanned.rend(), true);
  return {static_cast<std::size_t>(first - track.scanned.begin()),
          static_cast<std::size_t>(track.scanned.rend() - last)};
}

void check_track(const Track& track, double dt, const char* who) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument(std::string(who) + ": the scan period must be positive and finite");
  if (track.poses.size() != track.scanned.size() + 1)
    throw std::invalid_argument(std::string(who) + ": the track of " + track.searcher + " has " +
                                std::to_string(track.poses.size()) + " poses for " +
                                std::to_string(track.scanned.size()) + " scanned flags");
}

std::string format_fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void require_waypoints(const Route& route, const char* who) {
  if (route.waypoints.size() < 2)
    throw std::invalid_argument(std::string(who) + ": the route of " + route.searcher + " has " +
                                std::to_string(route.waypoints.size()) + " waypoints, fewer than 2");
}

}  // namespace

Route thin_track(const Track& track, double dt, const RouteOptions& options,
                 std::span<const NoFlyZone> no_fly, double altitude) {
  options.validate();
  check_track(track, dt, "thin_track");
  Route route;
  route.searcher = track.searcher;
  route.tolerance = options.tolerance;
  const auto [first, last] = flying_span(track);
  if (first > last) return route;
  const auto& poses = track.poses;
  route.planned_positions = last - first + 1;
  std::vector<const NoFlyZone*> zones;
  for (const NoFlyZone& zone : no_fly)
    if (zone.applies_at(altitude)) zones.push_back(&zone);
  const auto crosses_zone = [&](std::size_t lo, std::size_t hi) {
    const std::array<double, 2> a{poses[lo].x, poses[lo].y}, b{poses[hi].x, poses[hi].y};
    return std::any_of(zones.begin(), zones.end(), [&](const NoFlyZone* z) { return z->area.crosses(a, b); });
  };
  // Douglas–Peucker on a stack of spans {lo, hi} whose ends are kept: split at the pose farthest
  // from where the leg lo–hi puts the aircraft at that pose's time, while it is beyond tolerance
  // or the leg crosses a zone.
  std::vector<bool> keep(poses.size(), false);
  keep[first] = keep[last] = true;
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  if (last > first + 1) spans.emplace_back(first, last);
  while (!spans.empty()) {
    const auto [lo, hi] = spans.back();
    spans.pop_back();
    double farthest = -1.0;
    std::size_t at = lo;
    for (std::size_t i = lo + 1; i < hi; ++i) {
      const auto p = synchronous(poses[lo], poses[hi], lo, hi, i);
      const double d = std::hypot(poses[i].x - p[0], poses[i].y - p[1]);
      if (d > farthest) {
        farthest = d;
        at = i;
      }
    }
    if (farthest <= options.tolerance && !(!zones.empty() && crosses_zone(lo, hi))) continue;
    keep[at] = true;
    if (at > lo + 1) spans.emplace_back(lo, at);
    if (hi > at + 1) spans.emplace_back(at, hi);
  }
  std::size_t previous = first;
  for (std::size_t i = first; i <= last; ++i) {
    if (!keep[i]) continue;
    route.waypoints.push_back({static_cast<double>(i) * dt, poses[i].x, poses[i].y});
    // The deviations of the poses on the leg that ends here.
    for (std::size_t j = previous + 1; j < i; ++j) {
      const std::array<double, 2> p{poses[j].x, poses[j].y};
      const auto q = synchronous(poses[previous], poses[i], previous, i, j);
      route.deviation = std::max(route.deviation, segment_distance(p, {poses[previous].x, poses[previous].y},
                                                                   {poses[i].x, poses[i].y}));
      route.timed_deviation = std::max(route.timed_deviation, std::hypot(p[0] - q[0], p[1] - q[1]));
    }
    previous = i;
  }
  return route;
}

Track follow_route(const Route& route, const Track& planned, double dt) {
  check_track(planned, dt, "follow_route");
  Track flown = planned;
  if (route.waypoints.empty()) return flown;
  std::vector<std::size_t> at;  // the pose index of each waypoint
  for (const Waypoint& w : route.waypoints) {
    const double k = std::round(w.time / dt);
    if (!(k >= 0.0 && k < static_cast<double>(planned.poses.size())) || std::abs(w.time - k * dt) > 1e-6 * dt)
      throw std::invalid_argument("follow_route: waypoint time " + std::to_string(w.time) +
                                  " s is not a scan of the planned track of " + planned.searcher);
    if (!at.empty() && static_cast<std::size_t>(k) <= at.back())
      throw std::invalid_argument("follow_route: the route's waypoint times must increase");
    at.push_back(static_cast<std::size_t>(k));
  }
  flown.poses[at.front()].x = route.waypoints.front().x;
  flown.poses[at.front()].y = route.waypoints.front().y;
  for (std::size_t leg = 0; leg + 1 < at.size(); ++leg) {
    const Waypoint& a = route.waypoints[leg];
    const Waypoint& b = route.waypoints[leg + 1];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const bool still = dx == 0.0 && dy == 0.0;
    for (std::size_t i = at[leg] + 1; i <= at[leg + 1]; ++i) {
      const double u = static_cast<double>(i - at[leg]) / static_cast<double>(at[leg + 1] - at[leg]);
      Pose& pose = flown.poses[i];
      pose.x = a.x + u * dx;
      pose.y = a.y + u * dy;
      if (!still) pose.heading = std::atan2(dy, dx);
    }
  }
  // Exactly the waypoints, not their interpolation's rounding.
  for (std::size_t j = 0; j < at.size(); ++j) {
    flown.poses[at[j]].x = route.waypoints[j].x;
    flown.poses[at[j]].y = route.waypoints[j].y;
  }
  flown.turn_rates.assign(planned.scanned.size(), 0.0);
  for (std::size_t k = 0; k < planned.scanned.size(); ++k) {
    if (!planned.scanned[k]) continue;
    const double turn =
        std::remainder(flown.poses[k + 1].heading - flown.poses[k].heading, 2.0 * std::numbers::pi);
    flown.turn_rates[k] = turn / dt;
  }
  flown.detected.assign(planned.scanned.size(), 0.0);
  return flown;
}

RouteCheck check_routes(const SearchProblem& problem, const MissionResult& planned,
                        std::span<const Route> routes) {
  if (planned.interrupted || planned.steps.empty())
    throw std::invalid_argument("check_routes: the mission was interrupted: its tracks are short");
  if (routes.size() != planned.tracks.size())
    throw std::invalid_argument("check_routes: " + std::to_string(routes.size()) + " routes for " +
                                std::to_string(planned.tracks.size()) + " tracks");
  std::vector<Track> flown;
  flown.reserve(routes.size());
  for (std::size_t s = 0; s < routes.size(); ++s) {
    if (routes[s].searcher != planned.tracks[s].searcher)
      throw std::invalid_argument("check_routes: route " + std::to_string(s) + " is of " +
                                  routes[s].searcher + ", not of " + planned.tracks[s].searcher);
    flown.push_back(follow_route(routes[s], planned.tracks[s], problem.options.dt));
  }
  RouteCheck check;
  check.planned_pod = planned.steps.back().cumulative_pod;
  check.route_pod = filter_tracks(problem, flown).back().cumulative_pod;
  return check;
}

const NoFlyZone* route_zone_crossing(const Route& route, std::span<const NoFlyZone> zones, double altitude) {
  std::vector<std::array<double, 2>> points;
  points.reserve(route.waypoints.size());
  for (const Waypoint& w : route.waypoints) points.push_back({w.x, w.y});
  if (points.size() < 2) return nullptr;
  return first_zone_crossing(zones, altitude, points, false).zone;
}

std::string qgc_plan(const Route& route, const Searcher& aircraft, const geo::LocalFrame& frame,
                     std::span<const NoFlyZone> no_fly) {
  require_waypoints(route, "qgc_plan");
  using nlohmann::json;
  const double altitude = aircraft.altitude;
  json items = json::array();
  int jump = 1;
  for (const Waypoint& w : route.waypoints) {
    const geo::GeoPoint g = frame.to_geographic({w.x, w.y});
    items.push_back({{"type", "SimpleItem"},
                     {"autoContinue", true},
                     {"command", 16},
                     {"doJumpId", jump++},
                     {"frame", 3},
                     {"params", {0.0, route.tolerance, 0.0, nullptr, g.latitude, g.longitude, altitude}},
                     {"AMSLAltAboveTerrain", nullptr},
                     {"Altitude", altitude},
                     {"AltitudeMode", 1}});
  }
  const geo::GeoPoint home = frame.to_geographic({route.waypoints.front().x, route.waypoints.front().y});
  json polygons = json::array();
  for (const NoFlyZone& zone : no_fly) {
    if (!zone.applies_at(altitude)) continue;
    for (const Polygon& polygon : zone.area.polygons()) {
      json ring = json::array();
      for (const auto& v : polygon.outer) {
        const geo::GeoPoint g = frame.to_geographic(v);
        ring.push_back({g.latitude, g.longitude});
      }
      polygons.push_back({{"inclusion", false}, {"polygon", std::move(ring)}, {"version", 1}});
    }
  }
  const json plan = {
      {"fileType", "Plan"},
      {"version", 1},
      {"groundStation", "QGroundControl"},
      {"mission",
       {{"version", 2},
        {"firmwareType", 3},
        {"vehicleType", 1},
        {"cruiseSpeed", aircraft.vehicle.speed},
        {"hoverSpeed", aircraft.vehicle.speed},
        {"globalPlanAltitudeMode", 1},
        {"plannedHomePosition", {home.latitude, home.longitude, 0.0}},
        {"items", std::move(items)}}},
      {"geoFence", {{"version", 2}, {"circles", json::array()}, {"polygons", std::move(polygons)}}},
      {"rallyPoints", {{"version", 2}, {"points", json::array()}}},
  };
  return plan.dump(4) + "\n";
}

std::string waypoint_list(const Route& route, const Searcher& aircraft, const geo::LocalFrame& frame) {
  require_waypoints(route, "waypoint_list");
  std::string text = "QGC WPL 110\n";
  const auto line = [&](std::size_t index, int current, int coordinate_frame, double acceptance,
                        const geo::GeoPoint& g, double altitude) {
    text += std::to_string(index) + '\t' + std::to_string(current) + '\t' + std::to_string(coordinate_frame) +
            "\t16\t0\t" + format_fixed(acceptance, 3) + "\t0\t0\t" + format_fixed(g.latitude, 9) + '\t' +
            format_fixed(g.longitude, 9) + '\t' + format_fixed(altitude, 3) + "\t1\n";
  };
  line(0, 1, 0, 0.0, frame.to_geographic({route.waypoints.front().x, route.waypoints.front().y}), 0.0);
  for (std::size_t i = 0; i < route.waypoints.size(); ++i) {
    const Waypoint& w = route.waypoints[i];
    line(i + 1, 0, 3, route.tolerance, frame.to_geographic({w.x, w.y}), aircraft.altitude);
  }
  return text;
}

}  // namespace castaway
