#include "castaway/core/patterns.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "checks.hpp"
#include "separation.hpp"

namespace castaway {
namespace {

using Point = std::array<double, 2>;

Point along(double angle, double length) { return {length * std::cos(angle), length * std::sin(angle)}; }
Point operator+(const Point& a, const Point& b) { return {a[0] + b[0], a[1] + b[1]}; }

}  // namespace

std::string to_string(Pattern pattern) {
  switch (pattern) {
    case Pattern::expanding_square:
      return "expanding_square";
    case Pattern::sector:
      return "sector";
    case Pattern::parallel_track:
      return "parallel_track";
    case Pattern::lawnmower:
      return "lawnmower";
  }
  return "unknown";
}

namespace {

constexpr int kLateral = 800, kPhases = 16;

void check_pass(double speed, double dt, const char* what) {
  if (!(speed > 0.0) || !std::isfinite(speed) || !(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument(std::string(what) + ": speed and dt must be finite numbers > 0");
}

//! LRC(x) without the checks of lateral_range().
double lateral_range_at(const DetectionTable& detection, double spacing, double x) {
  const double r = detection.window_radius();
  // Scans a side within the window, counted in double: a slow vehicle scans the window so densely
  // that their count would overflow an int, and the work would have no bound.
  const double scans = std::ceil(r / spacing) + 1.0;
  if (scans <= kMaxSweepScans) {
    const int reach = static_cast<int>(scans);
    double lrc = 0.0;
    for (int f = 0; f < kPhases; ++f) {
      const double phase = (f + 0.5) / kPhases * spacing;
      double miss = 1.0;
      for (int k = -reach; k <= reach; ++k) {
        const double y = k * spacing + phase;
        miss *= 1.0 - detection.detection_probability_sq(x * x + y * y);
      }
      lrc += 1.0 - miss;
    }
    return lrc / kPhases;
  }
  // Dense scans: Σ_k log(1 − P(x, y_k)) → (1 / spacing) ∫ log(1 − P(x, y)) dy, by the midpoint rule
  // on kMaxSweepScans points a side, each standing for h / spacing scans (h > spacing here).
  const double h = r / kMaxSweepScans;
  const double scans_per_point = h / spacing;
  double log_miss = 0.0;
  for (int k = 0; k < kMaxSweepScans; ++k) {
    const double y = (k + 0.5) * h;
    log_miss += 2.0 * std::log1p(-detection.detection_probability_sq(x * x + y * y));  // y and −y
  }
  return -std::expm1(scans_per_point * log_miss);
}

}  // namespace

double lateral_range(const DetectionTable& detection, double speed, double dt, double x) {
  check_pass(speed, dt, "lateral_range");
  if (!std::isfinite(x)) throw std::invalid_argument("lateral_range: x must be finite");
  return lateral_range_at(detection, speed * dt, std::abs(x));
}

double sweep_width(const DetectionTable& detection, double speed, double dt) {
  check_pass(speed, dt, "sweep_width");
  const double dx = detection.window_radius() / kLateral;
  double width = 0.0;
  for (int i = 0; i < kLateral; ++i)
    width += 2.0 * lateral_range_at(detection, speed * dt, (i + 0.5) * dx) * dx;
  return width;  // both sides of the track
}

namespace {

//! What laying the waypoints needs, with the spacing and sector radius as resolved: >= 0 and finite,
//! and allowed past the user's limits (a sweep width is the sensor's, not a typing error).
void check_layout(const PatternOptions& o) {
  const double d = PatternOptions::kMaxDatum;
  detail::require_in(o.datum[0], "PatternOptions.datum", -d, true, d, true, "m");
  detail::require_in(o.datum[1], "PatternOptions.datum", -d, true, d, true, "m");
  if (!std::isfinite(o.orientation))
    throw ParameterError("PatternOptions.orientation",
                         "must be finite (got " + detail::format_value(o.orientation) + ")");
  for (const double e : o.half_extent)
    detail::require_in(e, "PatternOptions.half_extent", 0.0, false, PatternOptions::kMaxHalfExtent, true,
                       "m");
  if (!(o.track_spacing >= 0.0) || !std::isfinite(o.track_spacing))
    throw ParameterError("PatternOptions.track_spacing",
                         "must be a finite number >= 0 (0 = the sweep width) (got " +
                             detail::format_value(o.track_spacing) + ")");
  if (!(o.sector_radius >= 0.0) || !std::isfinite(o.sector_radius))
    throw ParameterError("PatternOptions.sector_radius",
                         "must be a finite number >= 0 (0 = 3 track spacings) (got " +
                             detail::format_value(o.sector_radius) + ")");
}

//! How many waypoints pattern_waypoints() lays for a resolved spacing S > 0, counted in double (to
//! within one) so that a tiny spacing is refused before anything is allocated or an int overflows.
double waypoint_count(const PatternOptions& o) {
  const double s = o.track_spacing;
  switch (o.pattern) {
    case Pattern::expanding_square: {
      // The datum, then legs of m S for m = 1, 1, 2, 2, … while m S <= limit + S.
      const double limit = 2.0 * std::max(o.half_extent[0], o.half_extent[1]);
      return 1.0 + 2.0 * std::floor(limit / s + 1.0);
    }
    case Pattern::sector:
      return 10.0;
    case Pattern::parallel_track:
    case Pattern::lawnmower:
      return 2.0 * std::max(1.0, std::ceil(2.0 * o.half_extent[1] / s));
  }
  return 0.0;
}

void check_waypoint_count(const PatternOptions& o) {
  const double count = waypoint_count(o);
  if (!(count <= static_cast<double>(PatternOptions::kMaxWaypoints)))
    throw ParameterError(
        "PatternOptions.track_spacing",
        "the " + to_string(o.pattern) + " pattern would take " + detail::format_count(count) +
            " waypoints, more than " + std::to_string(PatternOptions::kMaxWaypoints) +
            ": widen the spacing or shrink the area (got " + detail::format_value(o.track_spacing) + " m)");
}

}  // namespace

void PatternOptions::validate() const {
  check_layout(*this);
  detail::require_in(track_spacing, "PatternOptions.track_spacing", 0.0, true, kMaxTrackSpacing, true, "m");
  detail::require_in(sector_radius, "PatternOptions.sector_radius", 0.0, true, kMaxSectorRadius, true, "m");
  if (track_spacing > 0.0) check_waypoint_count(*this);
}

PatternOptions resolve_pattern(const PatternOptions& options, const DetectionTable& detection, double speed,
                               double dt) {
  options.validate();
  PatternOptions resolved = options;
  if (resolved.track_spacing == 0.0) {
    const double width = sweep_width(detection, speed, dt);
    if (!(width > 0.0) || !std::isfinite(width))
      throw ParameterError(
          "PatternOptions.track_spacing",
          "0 lays the tracks one sweep width apart, but the sensor flown at " + detail::format_value(speed) +
              " m/s with a scan every " + detail::format_value(dt) +
              " s sweeps nothing (a pattern whose sensor sweeps nothing): give a track_spacing > 0");
    resolved.track_spacing = width;
  }
  if (resolved.sector_radius == 0.0) resolved.sector_radius = 3.0 * resolved.track_spacing;
  check_waypoint_count(resolved);
  return resolved;
}

PatternOptions place_pattern(PatternOptions o, const Prior& prior, const Grid& grid,
                             std::optional<double> drift_direction, PatternPlacement which) {
  if (which.datum) o.datum = prior_mean(prior);
  if (which.orientation) {
    o.orientation = 0.0;  // east
    if (o.pattern != Pattern::lawnmower) o.orientation = drift_direction.value_or(0.0);
  }
  if (which.half_extent) {
    std::array<double, 3> c{};
    if (const auto* gaussian = std::get_if<GaussianPrior>(&prior)) {
      c = gaussian->covariance;
    } else {
      c = make_prior_belief(grid, prior).grid_covariance();
    }
    const auto [xx, xy, yy] = c;
    const double cs = std::cos(o.orientation);
    const double sn = std::sin(o.orientation);
    const double along = xx * cs * cs + 2.0 * xy * cs * sn + yy * sn * sn;
    const double across = xx * sn * sn - 2.0 * xy * cs * sn + yy * cs * cs;
    // A prior of one cell has no spread: keep half a cell, so the area is not empty.
    const double floor = 0.5 * grid.cell_size;
    o.half_extent = {std::max(2.0 * std::sqrt(std::max(along, 0.0)), floor),
                     std::max(2.0 * std::sqrt(std::max(across, 0.0)), floor)};
  }
  return o;
}

std::vector<Point> pattern_waypoints(const PatternOptions& o) {
  check_layout(o);
  const double s = o.track_spacing;
  if (!(s > 0.0)) throw std::invalid_argument("pattern_waypoints: the track spacing must be resolved (> 0)");
  check_waypoint_count(o);
  const double h = o.orientation;
  std::vector<Point> w;
  switch (o.pattern) {
    case Pattern::expanding_square: {
      // Legs S, S, 2S, 2S, … each turning 90° right, until the square spans the area.
      Point p = o.datum;
      w.push_back(p);
      const double limit = 2.0 * std::max(o.half_extent[0], o.half_extent[1]);
      for (int leg = 1;; ++leg) {
        const double length = s * ((leg + 1) / 2);
        if (length > limit + s) break;
        p = p + along(h - (leg - 1) * std::numbers::pi / 2.0, length);
        w.push_back(p);
      }
      break;
    }
    case Pattern::sector: {
      // Three equilateral triangles with a vertex at the datum, each rotated 30° right.
      const double r = o.sector_radius > 0.0 ? o.sector_radius : 3.0 * s;
      w.push_back(o.datum);
      for (int t = 0; t < 3; ++t) {
        const double base = h - t * std::numbers::pi / 6.0;
        const Point a = o.datum + along(base, r);
        w.push_back(a);
        w.push_back(a + along(base - 2.0 * std::numbers::pi / 3.0, r));
        w.push_back(o.datum);
      }
      break;
    }
    case Pattern::parallel_track:
    case Pattern::lawnmower: {
      // Tracks along the orientation, S apart across it, flown alternately, over the rectangle
      // of half-sizes half_extent about the datum; the first track half a spacing inside its edge.
      const double across = h + std::numbers::pi / 2.0;
      const int tracks = std::max(1, static_cast<int>(std::ceil(2.0 * o.half_extent[1] / s)));
      for (int k = 0; k < tracks; ++k) {
        const double offset = -o.half_extent[1] + (k + 0.5) * (2.0 * o.half_extent[1] / tracks);
        const Point centre = o.datum + along(across, offset);
        const Point a = centre + along(h, -o.half_extent[0]), b = centre + along(h, o.half_extent[0]);
        if (k % 2 == 0) {
          w.push_back(a);
          w.push_back(b);
        } else {
          w.push_back(b);
          w.push_back(a);
        }
      }
      break;
    }
  }
  return w;
}

PatternOptions sub_area(const PatternOptions& options, std::size_t index, std::size_t count) {
  if (count == 0 || index >= count)
    throw std::invalid_argument("sub_area: searcher " + std::to_string(index) + " of a team of " +
                                std::to_string(count));
  PatternOptions o = options;
  if (count == 1) return o;
  const double share = static_cast<double>(index) / static_cast<double>(count);
  switch (o.pattern) {
    case Pattern::parallel_track:
    case Pattern::lawnmower: {
      // Strips across the tracks, from the right of their direction to the left.
      const double width = 2.0 * o.half_extent[1] / static_cast<double>(count);
      const double offset = -o.half_extent[1] + (static_cast<double>(index) + 0.5) * width;
      const double across = o.orientation + std::numbers::pi / 2.0;
      o.datum = {o.datum[0] + offset * std::cos(across), o.datum[1] + offset * std::sin(across)};
      o.half_extent[1] = 0.5 * width;
      break;
    }
    case Pattern::expanding_square:
      o.orientation -= share * std::numbers::pi / 2.0;
      break;
    case Pattern::sector:
      o.orientation -= share * std::numbers::pi / 3.0;
      break;
  }
  return o;
}

void check_pattern_clear(Pattern pattern, const std::vector<std::array<double, 2>>& waypoints,
                         std::span<const NoFlyZone> zones, double altitude, std::array<double, 2> offset) {
  if (zones.empty()) return;
  std::vector<std::array<double, 2>> laid(waypoints);
  for (auto& p : laid) p = {p[0] + offset[0], p[1] + offset[1]};
  const ZoneCrossing crossing = first_zone_crossing(zones, altitude, laid, /*closed=*/true);
  if (!crossing.zone) return;
  const std::size_t a = crossing.leg, b = (crossing.leg + 1) % laid.size();
  const auto at = [&](std::size_t k) {
    return "(" + detail::format_value(std::round(laid[k][0])) + ", " +
           detail::format_value(std::round(laid[k][1])) + ") m";
  };
  throw ParameterError("PatternOptions",
                       "the " + to_string(pattern) + " pattern's leg " + std::to_string(a) + " (waypoint " +
                           std::to_string(a) + " " + at(a) + " to waypoint " + std::to_string(b) + " " +
                           at(b) + ") crosses no-fly zone '" + crossing.zone->name +
                           "': a pattern is flown as laid, not routed around a zone; move it (datum, "
                           "orientation) or make it smaller");
}

PatternPlanner::PatternPlanner(PatternOptions options) : given_(options) {
  given_.validate();
  reset();
}

void PatternPlanner::reset() {
  legs_.clear();
  start_origin_ = {0.0, 0.0};
  origin_known_ = false;
  // A given spacing lays the pattern of a team of one now (waypoints() before the first plan).
  if (given_.track_spacing > 0.0) legs_.push_back({given_, pattern_waypoints(given_), 0, true});
}

const std::vector<std::array<double, 2>>& PatternPlanner::waypoints(std::size_t searcher) const {
  static const std::vector<std::array<double, 2>> none;
  return searcher < legs_.size() ? legs_[searcher].waypoints : none;
}

Plan PatternPlanner::plan(const PlanningProblem& problem) {
  const std::size_t n = problem.team.size();
  if (n == 0) throw std::invalid_argument("planner " + name() + ": a team without searchers");
  if (legs_.size() != n) {
    legs_.clear();
    for (std::size_t s = 0; s < n; ++s) legs_.push_back({sub_area(given_, s, n), {}, 0, false});
  }
  if (!origin_known_) {
    start_origin_ = {problem.belief.grid().x_min, problem.belief.grid().y_min};
    origin_known_ = true;
  }
  // The pattern moves as the belief's grid has moved since the first plan (with the mean drift,
  // when the grid follows it).
  const std::array<double, 2> moved =
      given_.follow_drift ? std::array<double, 2>{problem.belief.grid().x_min - start_origin_[0],
                                                  problem.belief.grid().y_min - start_origin_[1]}
                          : std::array<double, 2>{0.0, 0.0};
  Plan plan;
  plan.controls.assign(n, std::vector<double>(1, 0.0));
  for (std::size_t s = 0; s < n; ++s) {
    const SearcherState& me = problem.team[s];
    if (me.role != SearcherRole::planned) {
      plan.controls[s] = {me.assumed_command(0)};
      continue;
    }
    Leg& leg = legs_[s];
    if (!leg.resolved) {
      // The same resolution a caller can run before the mission (resolve_pattern).
      leg.options = resolve_pattern(leg.options, me.detection, me.vehicle.speed, problem.dt);
      leg.waypoints = pattern_waypoints(leg.options);
      leg.resolved = true;
    }
    if (!leg.checked) {
      check_pattern_clear(leg.options.pattern, leg.waypoints, problem.no_fly, me.altitude, moved);
      leg.checked = true;
    }
    const double u_max = me.vehicle.max_turn_rate;
    const double turn_radius = me.vehicle.speed / u_max;
    const Pose& pose = me.pose;
    auto target = [&](std::size_t k) {
      const auto& p = leg.waypoints[k % leg.waypoints.size()];
      return Point{p[0] + moved[0], p[1] + moved[1]};
    };
    auto heading_error = [&](const Point& t) {
      return std::remainder(std::atan2(t[1] - pose.y, t[0] - pose.x) - pose.heading, 2.0 * std::numbers::pi);
    };
    // Advance past waypoints reached: within a turn radius, or abeam/behind and close (a turn-rate
    // limited vehicle cannot always hit a point it passes).
    for (int guard = 0; guard < static_cast<int>(leg.waypoints.size()); ++guard) {
      const Point t = target(leg.next);
      const double d = std::hypot(t[0] - pose.x, t[1] - pose.y);
      if (d < turn_radius || (std::abs(heading_error(t)) > std::numbers::pi / 2.0 && d < 3.0 * turn_radius)) {
        ++leg.next;
        continue;
      }
      break;
    }
    plan.controls[s] = {std::clamp(heading_error(target(leg.next)) / problem.dt, -u_max, u_max)};
  }
  // A team keeps apart on its way between the sub-areas: each searcher in turn turns as little as
  // it must from its pattern's command, given the others' commands of this step.
  if (n > 1 && problem.separation > 0.0) {
    const int horizon = detail::separation_horizon(problem.team, problem.dt);
    std::vector<detail::Other> others;
    for (std::size_t s = 0; s < n; ++s) {
      const SearcherState& me = problem.team[s];
      if (me.role != SearcherRole::planned || !me.flies(problem.time, problem.dt)) continue;
      others.clear();
      for (std::size_t o = 0; o < n; ++o)
        if (o != s && problem.team[o].flies(problem.time, problem.dt))
          others.push_back({problem.team[o].pose, plan.controls[o].front(), problem.team[o].vehicle.speed});
      plan.controls[s] = {detail::keep_apart(me.pose, plan.controls[s].front(), me.vehicle.speed,
                                             me.vehicle.max_turn_rate, others, problem.separation, horizon,
                                             problem.dt)};
    }
  }
  // The no-fly rule has the last word.
  if (!problem.no_fly.empty())
    for (std::size_t s = 0; s < n; ++s)
      if (problem.team[s].role == SearcherRole::planned && problem.team[s].flies(problem.time, problem.dt))
        plan.controls[s] = {
            problem.guard(s).keep_clear(problem.team[s].pose, plan.controls[s].front(), problem.dt).u};
  return plan;
}

RandomWalkPlanner::RandomWalkPlanner(std::uint64_t seed, int hold) : seed_(seed), rng_(seed), hold_(hold) {
  detail::require_integer_in(hold, "RandomWalkPlanner.hold", 1, kMaxHold);
}

Plan RandomWalkPlanner::plan(const PlanningProblem& problem) {
  Plan plan;
  // Commands past the mission's end would never be flown: a huge hold must not allocate them.
  const auto steps = static_cast<std::size_t>(std::clamp(problem.steps_remaining, 1, hold_));
  for (std::size_t s = 0; s < problem.team.size(); ++s) {
    const SearcherState& me = problem.team[s];
    std::uniform_real_distribution<double> u(-me.vehicle.max_turn_rate, me.vehicle.max_turn_rate);
    auto& controls =
        plan.controls.emplace_back(steps, me.role == SearcherRole::planned ? u(rng_) : me.assumed_command(0));
    if (me.role != SearcherRole::planned || problem.no_fly.empty()) continue;
    // Each step of the held turn as the no-fly rule allows, along the path it flies.
    const NoFlyGuard guard = problem.guard(s);
    Pose pose = me.pose;
    for (std::size_t i = 0; i < steps; ++i) {
      const double t = problem.time + static_cast<double>(i) * problem.dt;
      if (!me.flies(t, problem.dt)) continue;
      controls[i] = guard.keep_clear(pose, controls[i], problem.dt).u;
      pose = advance(pose, controls[i], me.vehicle.speed, problem.dt);
    }
  }
  return plan;
}

}  // namespace castaway
