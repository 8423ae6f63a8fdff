#pragma once
//! Areas of the local frame (x east, y north) [m]: the land of a coast and the footprints of no-fly
//! zones, with the safe-orbit rule that keeps a constant-speed, turn-rate-limited searcher out of
//! the zones (docs/model.md, "The coast and no-fly zones").

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "castaway/core/belief.hpp"
#include "castaway/core/grid.hpp"
#include "castaway/core/vehicle.hpp"

namespace castaway {

//! A polygon with holes. Each ring lists its vertices once, the first not repeated at the end
//! (a closed GeoJSON ring drops its last position), in either orientation [m].
struct Polygon {
  //! Most vertices over all its rings: a detailed coastline has 10^4 to 10^5.
  static constexpr std::size_t kMaxVertices = 1'000'000;

  std::vector<std::array<double, 2>> outer;
  //! Rings inside `outer`, apart from one another and from it (not checked: a hole that leaves
  //! `outer` is a hole only where it is inside).
  std::vector<std::vector<std::array<double, 2>>> holes;
  //! Throws ParameterError naming Polygon.outer or Polygon.holes (and the hole's index) unless
  //! every ring has at least 3 distinct finite vertices, at most kMaxVertices in all, is simple
  //! (first_self_crossing: no two edges meet but neighbours at their shared vertex) and encloses
  //! a non-zero area.
  void validate() const;
  //! Inside an odd number of its rings: inside `outer` and outside its holes (a point on an edge
  //! may count either way).
  [[nodiscard]] bool contains(std::array<double, 2> p) const;
};

//! A set of polygons: the land of a coast, or one no-fly zone's footprint. A point is in the area
//! when it is in one of them. Immutable once built; safe to share between threads.
class Area {
 public:
  Area() = default;  //!< the empty area: contains nothing
  //! Throws ParameterError as Polygon::validate() does, its constraint prefixed by the index of the
  //! polygon ("polygon 3: ...") when there are several.
  explicit Area(std::vector<Polygon> polygons);

  [[nodiscard]] const std::vector<Polygon>& polygons() const { return polygons_; }
  [[nodiscard]] bool empty() const { return polygons_.empty(); }
  [[nodiscard]] std::size_t vertex_count() const;
  //! {x_min, y_min, x_max, y_max} of every vertex [m]; {inf, inf, −inf, −inf} when empty.
  [[nodiscard]] const std::array<double, 4>& bounds() const { return bounds_; }

  [[nodiscard]] bool contains(std::array<double, 2> p) const;
  //! Whether the closed segment ab touches or enters the area: an end inside, or an edge met.
  [[nodiscard]] bool crosses(std::array<double, 2> a, std::array<double, 2> b) const;
  //! Distance from p to the area [m]: 0 inside, else to the nearest edge; infinite when empty.
  [[nodiscard]] double distance(std::array<double, 2> p) const;
  //! Least distance from the closed segment ab to the area [m]: 0 when it crosses().
  [[nodiscard]] double distance(std::array<double, 2> a, std::array<double, 2> b) const;
  //! One flag a cell of `grid` (Grid::index order): 1 where the cell's centre is in the area.
  //! By scanlines: per row, the crossings of the edges with the row's centre line, sorted and
  //! filled between pairs (the rule of contains() at every centre), in O(rows spanned × polygons +
  //! edges × rows they span + cells filled).
  [[nodiscard]] std::vector<std::uint8_t> cell_mask(const Grid& grid) const;

 private:
  std::vector<Polygon> polygons_;
  std::vector<std::array<double, 4>> polygon_bounds_;  //!< of each polygon's outer ring
  std::array<double, 4> bounds_{
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
};

//! The prior on a coast: the mass of every cell whose centre is on `land` is removed and the rest
//! (the other cells and the mass outside the grid) scaled to the belief's total before, so that
//! the target is taken to be afloat. Returns the share of the total removed, in [0, 1). Throws
//! ParameterError naming SearchProblem.land when the land holds all the grid's mass.
double remove_land(Belief& belief, const Area& land);

//! An area searchers must not fly into, optionally only within an altitude band.
struct NoFlyZone {
  std::string name = "no-fly zone";  //!< a label in messages and outputs
  Area area;
  //! The band it applies in: to a searcher whose altitude lies in [floor, ceiling] [m]. Infinite
  //! ends: every altitude.
  double floor = -std::numeric_limits<double>::infinity();
  double ceiling = std::numeric_limits<double>::infinity();
  //! Throws ParameterError naming NoFlyZone.area (empty), NoFlyZone.floor or NoFlyZone.ceiling
  //! (NaN, or floor above ceiling).
  void validate() const;
  [[nodiscard]] bool applies_at(double altitude) const { return altitude >= floor && altitude <= ceiling; }
};

//! The first of `zones` that applies at `altitude` [m] and contains p; nullptr when none does.
[[nodiscard]] const NoFlyZone* zone_containing(std::span<const NoFlyZone> zones, double altitude,
                                               std::array<double, 2> p);
//! The first of `zones` that applies at `altitude` and that the polyline through `waypoints`
//! crosses (with `closed`, also from the last back to the first), and the index of the leg (leg k
//! runs from waypoint k to k + 1); {nullptr, 0} when none does.
struct ZoneCrossing {
  const NoFlyZone* zone = nullptr;
  std::size_t leg = 0;
};
[[nodiscard]] ZoneCrossing first_zone_crossing(std::span<const NoFlyZone> zones, double altitude,
                                               const std::vector<std::array<double, 2>>& waypoints,
                                               bool closed);

//! The safe-orbit rule of one searcher among the no-fly zones that apply at its altitude. A
//! constant-speed aircraft with a turn-rate limit cannot stop, so a zone ahead can trap it; a pose
//! is *safe* when the orbit at the full turn rate, to the left or to the right, and the disc it
//! encloses keep more than kMargin from every zone. From a safe pose the full turn towards its clear
//! orbit keeps it on that orbit, so a searcher that only takes admitted commands (a step that keeps
//! kMargin / 2 from the zones and ends at a safe pose) never enters a zone and always has one.
//! Every planner and the mission keep to this one rule (mission.cpp corrects each command flown).
class NoFlyGuard {
 public:
  static constexpr double kMargin = 1.0;  //!< [m]
  //! Commands keep_clear() tries in [−u_max, u_max] when the planned one is not admitted.
  static constexpr int kCommands = 41;

  NoFlyGuard() = default;  //!< no zone: every command admitted
  //! The zones of `zones` that apply at `altitude` [m], for a searcher with these `vehicle`
  //! parameters. Keeps pointers to them: the zones must outlive the guard.
  NoFlyGuard(std::span<const NoFlyZone> zones, const VehicleParameters& vehicle, double altitude);

  [[nodiscard]] bool empty() const { return zones_.empty(); }
  //! The zones that apply.
  [[nodiscard]] const std::vector<const NoFlyZone*>& zones() const { return zones_; }
  //! Of the two full-rate orbits from `pose`, the larger clearance: the distance from the orbit's
  //! centre to the nearest zone less the turn radius V / u_max [m]; infinite without zones,
  //! negative when both orbits enter one.
  [[nodiscard]] double orbit_clearance(const Pose& pose) const;
  [[nodiscard]] bool safe(const Pose& pose) const;
  //! Whether the arc flown from `pose` holding `u` [rad/s] for `dt` [s] keeps kMargin / 2 from the
  //! zones (checked on chords within kMargin / 4 of the arc).
  [[nodiscard]] bool step_clear(const Pose& pose, double u, double dt) const;
  //! 0 for an admitted command (step_clear, and a safe pose after it); otherwise how badly it
  //! fails, at least 1: 1, plus 1 when the step comes within kMargin / 2 of a zone, plus the
  //! shortfall of the next pose's orbit_clearance below kMargin in turn radii.
  [[nodiscard]] double violation(const Pose& pose, double u, double dt) const;
  [[nodiscard]] bool admits(const Pose& pose, double u, double dt) const {
    return violation(pose, u, dt) == 0.0;
  }

  //! The command flown instead of `planned`: `planned` when admitted, else the admitted one of
  //! kCommands evenly spaced in [−u_max, u_max] nearest it; `trapped` when none is admitted (the
  //! least violation() is flown then).
  struct Command {
    double u = 0.0;
    bool trapped = false;
  };
  [[nodiscard]] Command keep_clear(const Pose& pose, double planned, double dt) const;

 private:
  //! Least distance from p to the zones, looking no further than `enough` (a larger value
  //! means at least `enough`).
  [[nodiscard]] double distance(std::array<double, 2> p, double enough) const;
  [[nodiscard]] double distance(std::array<double, 2> a, std::array<double, 2> b, double enough) const;

  std::vector<const NoFlyZone*> zones_;
  double speed_ = 0.0;
  double max_turn_rate_ = 0.0;
  double radius_ = 0.0;  //!< V / u_max [m]
};

}  // namespace castaway
