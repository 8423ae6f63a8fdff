#pragma once
//! What an autopilot flies: each aircraft's planned track thinned to waypoints (Douglas–Peucker),
//! how far the waypoint route strays from the plan and what flying it instead costs in P, and the
//! route as a QGroundControl plan file and as a MAVLink waypoint list (QGC WPL 110).

#include <span>
#include <string>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/searcher.hpp"
#include "castaway/geo/local_frame.hpp"

namespace castaway {

struct RouteOptions {
  //! Limits of validate(): below a centimetre a route keeps every scan; beyond 10 km it says
  //! nothing of where the aircraft searched.
  static constexpr double kMinTolerance = 0.01;     //!< [m]
  static constexpr double kMaxTolerance = 10000.0;  //!< [m]
  //! The most a route may stray from the plan [m]: every planned scan position lies within this
  //! distance of where the route puts the aircraft at that scan's time (Route::timed_deviation).
  //! 25 m, about half the paper's aircraft's 43 m turn radius, gives a waypoint every 7 to 12 s of
  //! flight and loses 7e-4 of P on raft-geo-point (0.802 planned), 4e-5 on raft-arome-leeway-team:
  //! a seventh of the 0.005 allowed. The loss is not monotone in the tolerance (corners cut over
  //! the likeliest cells cost most): 35 m lost 2e-3 there, 75 m 8e-3; 10 m lost 2e-4 with 1.6 times
  //! the waypoints (a long search then holds thousands, more than older autopilots store).
  double tolerance = 25.0;
  //! Throws ParameterError naming RouteOptions.tolerance unless it lies in [kMinTolerance, kMaxTolerance].
  void validate() const;
};

//! A point of a route: where the aircraft is to be, and when on the plan.
struct Waypoint {
  double time = 0.0;  //!< on the mission clock [s]: a multiple of the scan period
  double x = 0.0;     //!< east in the local frame [m]
  double y = 0.0;     //!< north in the local frame [m]
};

//! One aircraft's route: its planned track from its launch to its last scan, thinned to waypoints.
struct Route {
  std::string searcher;  //!< the searcher's name (Track::searcher)
  //! The pose at launch first, the last scanned pose last, times increasing; empty for a track
  //! that never flew.
  std::vector<Waypoint> waypoints;
  double tolerance = 0.0;  //!< RouteOptions::tolerance it was thinned to [m]
  //! The largest distance from a planned scan position to the leg of the route flown at its time
  //! [m]: at least its distance to the route's polyline as a whole; at most timed_deviation.
  double deviation = 0.0;
  //! The largest distance between a planned scan position and the route's position at the same
  //! time (follow_route) [m]: at most the tolerance.
  double timed_deviation = 0.0;
  std::size_t planned_positions = 0;  //!< the poses thinned, from launch to the last scan
};

//! `track` thinned to waypoints by Douglas–Peucker on the time-synchronous distance (Meratnia and
//! de By's TD-TR): a pose is left out when the route, flown linearly in time between the waypoints
//! kept around it, passes within `options.tolerance` of it at its time. Bounding the distance at
//! the same time (not merely to the polyline) bounds how far each scan moves, which is what the
//! filter sees. The first (the pose at launch, before the first scanned step) and the last scanned
//! pose are kept; each waypoint keeps its planned time (pose i at i · dt). A leg that crosses one
//! of `no_fly` applying at `altitude` [m] (the aircraft's: Searcher::altitude) is split too, down
//! to single steps if need be: the plan keeps clear of the zones, but a chord cutting its corner
//! may not (raft-coast-nofly.yaml's route at 25 m did); route_zone_crossing() says whether one is
//! left. Legs have no length limit: a leg is a straight line whatever its length, and the autopilot
//! flies it as one. Iterative (tracks have 10^5 poses and more); O(n log n) for tracks that turn
//! often, O(n²) at worst. Throws std::invalid_argument for dt <= 0, mismatched poses and flags, and
//! as options.validate().
[[nodiscard]] Route thin_track(const Track& track, double dt, const RouteOptions& options = {},
                               std::span<const NoFlyZone> no_fly = {}, double altitude = 0.0);

//! The track an aircraft flies on `route`, reaching each waypoint at its time: between two
//! waypoints its position is linear in time (never faster than planned, a chord being no longer
//! than its arc), its heading along the leg (the planned heading at the launch pose and on a leg of
//! no length). Poses before the first waypoint and after the last are `planned`'s, as are the
//! scanned flags; the turn rates are the heading changes over dt, and the detected shares zeros
//! (filter_tracks gives the record). An empty route gives `planned`. Throws std::invalid_argument
//! when the route's times are not increasing multiples of dt within the planned track.
[[nodiscard]] Track follow_route(const Route& route, const Track& planned, double dt);

//! The team's P at the end of the plan flying the planned tracks and flying the routes.
struct RouteCheck {
  double planned_pod = 0.0;  //!< P_K of the planned tracks (MissionResult::steps, = filter_tracks)
  double route_pod = 0.0;    //!< P_K of the routes flown by follow_route, through filter_tracks
  [[nodiscard]] double loss() const { return planned_pod - route_pod; }  //!< may be negative
};

//! Flies `routes` (one per searcher, in the team's order) through `problem`'s filter in place of
//! `planned`'s tracks. Throws std::invalid_argument for an interrupted mission (its tracks are
//! short), a wrong number of routes or a route of another searcher.
[[nodiscard]] RouteCheck check_routes(const SearchProblem& problem, const MissionResult& planned,
                                      std::span<const Route> routes);

//! The first of `zones` that applies at `altitude` [m] and that one of the route's legs crosses
//! (the plan keeps clear of them; a leg cutting a corner may not); nullptr when none does.
[[nodiscard]] const NoFlyZone* route_zone_crossing(const Route& route, std::span<const NoFlyZone> zones,
                                                   double altitude);

//! `route` as a QGroundControl plan file (JSON; QGC's "Plan File Format", fileType "Plan",
//! version 1; mission version 2): ArduPilot firmware (3: ArduPlane flies fixed-wing missions, reads
//! the same WPL files, and fences exclusion polygons), a fixed-wing vehicle (1) cruising at the
//! aircraft's speed (also the hover speed, unused by a fixed wing); its planned home the route's
//! first waypoint at altitude 0; one MAV_CMD_NAV_WAYPOINT (16) per waypoint at the aircraft's
//! altitude relative to home (frame 3, altitude mode 1), with an acceptance radius of the route's
//! tolerance, no hold and no pass radius; the no-fly zones that apply at its altitude as exclusion
//! polygons (their outer rings: a hole cannot be said, so the fence is larger, never smaller); no
//! rally points. Coordinates as JSON doubles (17 significant digits, nanometres). Throws
//! std::invalid_argument for a route with fewer than 2 waypoints.
[[nodiscard]] std::string qgc_plan(const Route& route, const Searcher& aircraft, const geo::LocalFrame& frame,
                                   std::span<const NoFlyZone> no_fly = {});

//! `route` as a MAVLink waypoint list, "QGC WPL 110" (the format of ArduPilot, Mission Planner,
//! MAVProxy and QGroundControl): one line an item of 12 TAB-separated fields, INDEX, CURRENT WP,
//! COORD FRAME, COMMAND, PARAM1..4, LATITUDE, LONGITUDE, ALTITUDE, AUTOCONTINUE. Item 0 is home
//! (current 1, frame 0: absolute, altitude 0) at the first waypoint, then one waypoint item (frame
//! 3, command 16, the same parameters as qgc_plan's, yaw 0) per waypoint; latitudes and longitudes
//! with 9 decimals (a tenth of a millimetre), altitudes with 3. Throws as qgc_plan does.
[[nodiscard]] std::string waypoint_list(const Route& route, const Searcher& aircraft,
                                        const geo::LocalFrame& frame);

}  // namespace castaway
