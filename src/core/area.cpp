#include "castaway/core/area.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "castaway/core/parameter_error.hpp"
#include "castaway/core/prior.hpp"  // SelfCrossing
#include "checks.hpp"
#include "segments.hpp"

namespace castaway {

namespace {

using Point = std::array<double, 2>;
using Ring = std::vector<Point>;
using Box = std::array<double, 4>;  // {x_min, y_min, x_max, y_max}

constexpr double kInf = std::numeric_limits<double>::infinity();

using detail::orientation;
using detail::segments_meet;
using detail::within;

double point_segment_distance(const Point& p, const Point& a, const Point& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0.0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

//! Distance between two closed segments that do not meet: the least of an end to the other.
double segment_distance(const Point& a, const Point& b, const Point& c, const Point& d) {
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

Box bounds_of(const Ring& ring) {
  Box b{kInf, kInf, -kInf, -kInf};
  for (const Point& p : ring) {
    b[0] = std::min(b[0], p[0]);
    b[1] = std::min(b[1], p[1]);
    b[2] = std::max(b[2], p[0]);
    b[3] = std::max(b[3], p[1]);
  }
  return b;
}

//! Distance from p to the box (0 inside).
double box_distance(const Box& b, const Point& p) {
  const double dx = std::max({b[0] - p[0], 0.0, p[0] - b[2]});
  const double dy = std::max({b[1] - p[1], 0.0, p[1] - b[3]});
  return std::hypot(dx, dy);
}

//! Distance from the box of segment ab to the box b (0 where they overlap).
double box_distance(const Box& b, const Point& a, const Point& c) {
  const Box s{std::min(a[0], c[0]), std::min(a[1], c[1]), std::max(a[0], c[0]), std::max(a[1], c[1])};
  const double dx = std::max({b[0] - s[2], 0.0, s[0] - b[2]});
  const double dy = std::max({b[1] - s[3], 0.0, s[1] - b[3]});
  return std::hypot(dx, dy);
}

//! Calls f(a, b) for every edge of every ring of `polygon`.
template <class F>
void for_each_edge(const Polygon& polygon, F&& f) {
  const auto ring_edges = [&](const Ring& ring) {
    const std::size_t n = ring.size();
    for (std::size_t k = 0; k < n; ++k) f(ring[k], ring[(k + 1) % n]);
  };
  ring_edges(polygon.outer);
  for (const Ring& hole : polygon.holes) ring_edges(hole);
}

void validate_ring(const Ring& ring, const std::string& field, const std::string& what) {
  if (ring.size() < 3)
    throw ParameterError(field, what + "needs at least 3 vertices (got " + std::to_string(ring.size()) + ")");
  for (std::size_t k = 0; k < ring.size(); ++k)
    if (!std::isfinite(ring[k][0]) || !std::isfinite(ring[k][1]))
      throw ParameterError(field, what + "vertex " + std::to_string(k) + " must be finite [m]");
  if (const auto crossing = first_self_crossing(ring))
    throw ParameterError(field, what + "must be a simple polygon: " + crossing->describe(ring.size()));
  if (!(std::abs(polygon_area(ring)) > 0.0)) throw ParameterError(field, what + "encloses no area");
}

//! The x at which edge ab crosses the line y, for an edge that crosses it ((a.y <= y) != (b.y <= y)).
double crossing_x(const Point& a, const Point& b, double y) {
  return a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
}

}  // namespace

void Polygon::validate() const {
  std::size_t count = outer.size();
  for (const Ring& hole : holes) count += hole.size();
  if (count > kMaxVertices)
    throw ParameterError("Polygon.outer", "may have at most " + std::to_string(kMaxVertices) +
                                              " vertices over its rings (got " + std::to_string(count) + ")");
  validate_ring(outer, "Polygon.outer", "");
  for (std::size_t h = 0; h < holes.size(); ++h)
    validate_ring(holes[h], "Polygon.holes", "hole " + std::to_string(h) + ": ");
}

bool Polygon::contains(std::array<double, 2> p) const {
  bool inside = false;
  for_each_edge(*this, [&](const Point& a, const Point& b) {
    if ((a[1] <= p[1]) != (b[1] <= p[1]) && p[0] < crossing_x(a, b, p[1])) inside = !inside;
  });
  return inside;
}

Area::Area(std::vector<Polygon> polygons) : polygons_(std::move(polygons)) {
  for (std::size_t k = 0; k < polygons_.size(); ++k) {
    try {
      polygons_[k].validate();
    } catch (const ParameterError& e) {
      if (polygons_.size() == 1) throw;
      throw ParameterError(e.field(), "polygon " + std::to_string(k) + ": " + e.constraint());
    }
    const Box b = bounds_of(polygons_[k].outer);
    polygon_bounds_.push_back(b);
    bounds_ = {std::min(bounds_[0], b[0]), std::min(bounds_[1], b[1]), std::max(bounds_[2], b[2]),
               std::max(bounds_[3], b[3])};
  }
}

std::size_t Area::vertex_count() const {
  std::size_t n = 0;
  for (const Polygon& p : polygons_) {
    n += p.outer.size();
    for (const Ring& h : p.holes) n += h.size();
  }
  return n;
}

bool Area::contains(std::array<double, 2> p) const {
  for (std::size_t k = 0; k < polygons_.size(); ++k) {
    const Box& b = polygon_bounds_[k];
    if (p[0] < b[0] || p[0] > b[2] || p[1] < b[1] || p[1] > b[3]) continue;
    if (polygons_[k].contains(p)) return true;
  }
  return false;
}

bool Area::crosses(std::array<double, 2> a, std::array<double, 2> b) const {
  for (std::size_t k = 0; k < polygons_.size(); ++k) {
    if (box_distance(polygon_bounds_[k], a, b) > 0.0) continue;
    if (polygons_[k].contains(a) || polygons_[k].contains(b)) return true;
    bool met = false;
    for_each_edge(polygons_[k],
                  [&](const Point& p, const Point& q) { met = met || segments_meet(a, b, p, q); });
    if (met) return true;
  }
  return false;
}

double Area::distance(std::array<double, 2> p) const {
  if (contains(p)) return 0.0;
  double least = kInf;
  for (std::size_t k = 0; k < polygons_.size(); ++k) {
    if (box_distance(polygon_bounds_[k], p) >= least) continue;
    for_each_edge(polygons_[k], [&](const Point& a, const Point& b) {
      least = std::min(least, point_segment_distance(p, a, b));
    });
  }
  return least;
}

double Area::distance(std::array<double, 2> a, std::array<double, 2> b) const {
  if (crosses(a, b)) return 0.0;
  double least = kInf;
  for (std::size_t k = 0; k < polygons_.size(); ++k) {
    if (box_distance(polygon_bounds_[k], a, b) >= least) continue;
    for_each_edge(polygons_[k], [&](const Point& p, const Point& q) {
      least = std::min(least, segment_distance(a, b, p, q));
    });
  }
  return least;
}

std::vector<std::uint8_t> Area::cell_mask(const Grid& grid) const {
  std::vector<std::uint8_t> mask(grid.cell_count(), 0);
  if (grid.nx <= 0 || grid.ny <= 0) return mask;
  // The first row (column) whose centre is at or above (east of) v: centre(k) = min + (k + ½) size.
  const auto first_at_or_after = [](double v, double min, double size, int count, auto centre) {
    int k = clamped_index(std::ceil((v - min) / size - 0.5), 0, count);
    while (k > 0 && centre(k - 1) >= v) --k;
    while (k < count && centre(k) < v) ++k;
    return k;
  };
  const auto row_centre = [&](int j) { return grid.center_y(j); };
  const auto column_centre = [&](int i) { return grid.center_x(i); };
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < polygons_.size(); ++k) {
    const Box& b = polygon_bounds_[k];
    // The rows whose centre line the polygon spans; an edge crosses the line y when y is in
    // [its south end, its north end), the rule of Polygon::contains().
    const int j0 = first_at_or_after(b[1], grid.y_min, grid.cell_size, grid.ny, row_centre);
    const int j1 = first_at_or_after(b[3], grid.y_min, grid.cell_size, grid.ny, row_centre);
    if (j0 >= j1) continue;
    rows.resize(static_cast<std::size_t>(j1 - j0));
    for (auto& r : rows) r.clear();
    for_each_edge(polygons_[k], [&](const Point& p, const Point& q) {
      if (p[1] == q[1]) return;
      const double south = std::min(p[1], q[1]), north = std::max(p[1], q[1]);
      const int a = std::max(j0, first_at_or_after(south, grid.y_min, grid.cell_size, grid.ny, row_centre));
      const int e = std::min(j1, first_at_or_after(north, grid.y_min, grid.cell_size, grid.ny, row_centre));
      for (int j = a; j < e; ++j)
        rows[static_cast<std::size_t>(j - j0)].push_back(crossing_x(p, q, grid.center_y(j)));
    });
    for (int j = j0; j < j1; ++j) {
      auto& xs = rows[static_cast<std::size_t>(j - j0)];
      std::sort(xs.begin(), xs.end());
      // A centre x is inside when an odd number of crossings lie at or west of it: the spans
      // [xs[2m], xs[2m + 1]).
      for (std::size_t m = 0; m + 1 < xs.size(); m += 2) {
        const int i0 = first_at_or_after(xs[m], grid.x_min, grid.cell_size, grid.nx, column_centre);
        const int i1 = first_at_or_after(xs[m + 1], grid.x_min, grid.cell_size, grid.nx, column_centre);
        for (int i = i0; i < i1; ++i) mask[grid.index(i, j)] = 1;
      }
    }
  }
  return mask;
}

double remove_land(Belief& belief, const Area& land) {
  if (land.empty()) return 0.0;
  const std::vector<std::uint8_t> mask = land.cell_mask(belief.grid());
  auto& mass = belief.cell_mass();
  const double total = belief.total_mass();
  double removed = 0.0, afloat = 0.0;
  for (std::size_t c = 0; c < mass.size(); ++c) (mask[c] ? removed : afloat) += mass[c];
  if (!(removed > 0.0)) return 0.0;
  if (!(afloat > 0.0))
    throw ParameterError(
        "SearchProblem.land",
        "the prior has all its mass on the grid on land: no cell of the sea holds any (is the "
        "coast or the prior where it should be?)");
  const double scale = total / (total - removed);
  for (std::size_t c = 0; c < mass.size(); ++c) mass[c] = mask[c] ? 0.0 : mass[c] * scale;
  belief.set_outside_mass(belief.outside_mass() * scale);
  return removed / total;
}

void NoFlyZone::validate() const {
  if (area.empty()) throw ParameterError("NoFlyZone.area", "no-fly zone '" + name + "' has no polygon");
  if (std::isnan(floor)) throw ParameterError("NoFlyZone.floor", "must be a number [m] (got nan)");
  if (std::isnan(ceiling)) throw ParameterError("NoFlyZone.ceiling", "must be a number [m] (got nan)");
  if (!(floor <= ceiling))
    throw ParameterError("NoFlyZone.ceiling", "must be at least the floor, " + detail::format_value(floor) +
                                                  " m (got " + detail::format_value(ceiling) + " m for '" +
                                                  name + "')");
}

const NoFlyZone* zone_containing(std::span<const NoFlyZone> zones, double altitude, std::array<double, 2> p) {
  for (const NoFlyZone& z : zones)
    if (z.applies_at(altitude) && z.area.contains(p)) return &z;
  return nullptr;
}

ZoneCrossing first_zone_crossing(std::span<const NoFlyZone> zones, double altitude,
                                 const std::vector<std::array<double, 2>>& waypoints, bool closed) {
  const std::size_t n = waypoints.size();
  const std::size_t legs = n < 2 ? 0 : closed ? n : n - 1;
  for (std::size_t k = 0; k < legs; ++k)
    for (const NoFlyZone& z : zones)
      if (z.applies_at(altitude) && z.area.crosses(waypoints[k], waypoints[(k + 1) % n])) return {&z, k};
  if (n == 1)
    if (const NoFlyZone* z = zone_containing(zones, altitude, waypoints.front())) return {z, 0};
  return {};
}

NoFlyGuard::NoFlyGuard(std::span<const NoFlyZone> zones, const VehicleParameters& vehicle, double altitude)
    : speed_(vehicle.speed),
      max_turn_rate_(vehicle.max_turn_rate),
      radius_(vehicle.speed / vehicle.max_turn_rate) {
  for (const NoFlyZone& z : zones)
    if (z.applies_at(altitude) && !z.area.empty()) zones_.push_back(&z);
}

double NoFlyGuard::distance(std::array<double, 2> p, double enough) const {
  double least = kInf;
  for (const NoFlyZone* z : zones_) {
    const double near = box_distance(z->area.bounds(), p);
    if (near >= enough || near >= least) continue;
    least = std::min(least, z->area.distance(p));
  }
  return least;
}

double NoFlyGuard::distance(std::array<double, 2> a, std::array<double, 2> b, double enough) const {
  double least = kInf;
  for (const NoFlyZone* z : zones_) {
    const double near = box_distance(z->area.bounds(), a, b);
    if (near >= enough || near >= least) continue;
    least = std::min(least, z->area.distance(a, b));
  }
  return least;
}

namespace {
//! The centres of the full-rate orbits from `pose`: to its left (counter-clockwise, u > 0), then
//! to its right.
std::array<Point, 2> orbit_centres(const Pose& pose, double radius) {
  const double s = std::sin(pose.heading), c = std::cos(pose.heading);
  return {Point{pose.x - radius * s, pose.y + radius * c}, Point{pose.x + radius * s, pose.y - radius * c}};
}
}  // namespace

double NoFlyGuard::orbit_clearance(const Pose& pose) const {
  if (zones_.empty()) return kInf;
  double best = -kInf;
  for (const Point& c : orbit_centres(pose, radius_)) best = std::max(best, distance(c, kInf) - radius_);
  return best;
}

bool NoFlyGuard::safe(const Pose& pose) const {
  if (zones_.empty()) return true;
  const double needed = radius_ + kMargin;
  for (const Point& c : orbit_centres(pose, radius_))
    if (distance(c, needed) >= needed) return true;
  return false;
}

bool NoFlyGuard::step_clear(const Pose& pose, double u, double dt) const {
  if (zones_.empty()) return true;
  const double reach = speed_ * dt;
  const double keep = 0.5 * kMargin;
  // Nothing within a step's length: the whole arc is clear.
  if (distance(Point{pose.x, pose.y}, reach + keep) >= reach + keep) return true;
  // Chords within kMargin / 4 of the arc: a chord of angle θ on radius r lies r (1 − cos(θ/2)) inside it.
  const double turn = std::abs(u) * dt;
  int chords = 1;
  if (turn > 0.0) {
    const double r = speed_ / std::abs(u);
    const double sagitta = 0.25 * kMargin;
    const double theta = sagitta >= 2.0 * r ? std::numbers::pi : 2.0 * std::acos(1.0 - sagitta / r);
    chords = static_cast<int>(std::clamp(std::ceil(turn / theta), 1.0, 1024.0));
  }
  Pose a = pose;
  for (int k = 1; k <= chords; ++k) {
    const Pose b = advance(pose, u, speed_, dt * k / chords);
    if (distance(Point{a.x, a.y}, Point{b.x, b.y}, keep) < keep) return false;
    a = b;
  }
  return true;
}

double NoFlyGuard::violation(const Pose& pose, double u, double dt) const {
  if (zones_.empty()) return 0.0;
  const Pose next = advance(pose, u, speed_, dt);
  const bool clear = step_clear(pose, u, dt);
  if (clear && safe(next)) return 0.0;
  return 1.0 + (clear ? 0.0 : 1.0) + std::max(0.0, kMargin - orbit_clearance(next)) / radius_;
}

NoFlyGuard::Command NoFlyGuard::keep_clear(const Pose& pose, double planned, double dt) const {
  if (zones_.empty() || admits(pose, planned, dt)) return {planned, false};
  double best = planned, best_violation = kInf, best_turn = kInf;
  for (int k = 0; k < kCommands; ++k) {
    const double u = max_turn_rate_ * (-1.0 + 2.0 * k / (kCommands - 1));
    // Every admitted command counts alike: the least turn from the plan wins.
    const double v = violation(pose, u, dt);
    const double turn = std::abs(u - planned);
    if (v < best_violation || (v == best_violation && turn < best_turn)) {
      best = u;
      best_violation = v;
      best_turn = turn;
    }
  }
  return {best, best_violation > 0.0};
}

}  // namespace castaway
