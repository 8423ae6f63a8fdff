// Routes an autopilot flies: re-filtering tracks (filter_tracks), Douglas–Peucker thinning, the P a
// route loses against its plan, and the QGroundControl / MAVLink files (checked by an independent
// strict reader, tests/check_routes.py).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "castaway/core/mission.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/report/report.hpp"
#include "castaway/report/routes.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {
namespace {

const std::filesystem::path kSource = CASTAWAY_SOURCE_DIR;
const std::filesystem::path kExamples = kSource / "examples";

struct Flown {
  PreparedScenario prepared;
  MissionResult result;
};

Flown fly(const Scenario& scenario) {
  Flown f{prepare(scenario), {}};
  f.result = run_mission(f.prepared.problem, *f.prepared.planner);
  return f;
}

Scenario shortened(const std::string& example, double duration) {
  Scenario s = load_scenario_file((kExamples / example).string());
  s.duration = duration;
  s.report_times = {duration};
  s.snapshot_times = {};
  return s;
}

void expect_same_steps(const std::vector<StepRecord>& a, const std::vector<StepRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k + 1));
    EXPECT_EQ(a[k].step, b[k].step);
    EXPECT_EQ(a[k].time, b[k].time);
    EXPECT_EQ(a[k].no_detection, b[k].no_detection);
    EXPECT_EQ(a[k].first_detection, b[k].first_detection);
    EXPECT_EQ(a[k].cumulative_pod, b[k].cumulative_pod);
    EXPECT_EQ(a[k].log_no_detection, b[k].log_no_detection);
    EXPECT_EQ(a[k].outside_mass, b[k].outside_mass);
  }
}

TEST(FilterTracks, RefilteringRunMissionsTracksReproducesItsStepsExactly) {
  for (const char* example : {"paper-drift-greedy.yaml", "paper-drift-team.yaml"}) {
    SCOPED_TRACE(example);
    const Flown f = fly(shortened(example, 120.0));
    ASSERT_GT(f.result.steps.back().cumulative_pod, 0.0);
    expect_same_steps(filter_tracks(f.prepared.problem, f.result.tracks), f.result.steps);
  }
}

TEST(FilterTracks, OtherTracksGiveOtherSteps) {
  const Flown f = fly(shortened("paper-drift-greedy.yaml", 60.0));
  std::vector<Track> moved = f.result.tracks;
  for (Pose& p : moved.front().poses) p.x += 500.0;
  EXPECT_NE(filter_tracks(f.prepared.problem, moved).back().cumulative_pod,
            f.result.steps.back().cumulative_pod);
  // No scan at all: nothing found.
  std::vector<Track> idle = f.result.tracks;
  idle.front().scanned.assign(idle.front().scanned.size(), false);
  EXPECT_EQ(filter_tracks(f.prepared.problem, idle).back().cumulative_pod, 0.0);
}

TEST(FilterTracks, ThrowsForAWrongNumberOfTracksPosesOrFlags) {
  const Flown f = fly(shortened("paper-drift-team.yaml", 20.0));
  const SearchProblem& problem = f.prepared.problem;
  std::vector<Track> one(f.result.tracks.begin(), f.result.tracks.begin() + 1);
  EXPECT_THROW((void)filter_tracks(problem, one), std::invalid_argument);
  std::vector<Track> short_poses = f.result.tracks;
  short_poses[1].poses.pop_back();
  EXPECT_THROW((void)filter_tracks(problem, short_poses), std::invalid_argument);
  std::vector<Track> long_flags = f.result.tracks;
  long_flags[0].scanned.push_back(true);
  EXPECT_THROW((void)filter_tracks(problem, long_flags), std::invalid_argument);
}

// A track flown at `speed` with the turn rate `turn(k)` at step k, launched at step `launch` and
// leaving after step `leave` (scanned flags false outside).
Track synthetic_track(int steps, double dt, double speed, const std::function<double(int)>& turn,
                      int launch = 0, int leave = -1) {
  if (leave < 0) leave = steps;
  Track t;
  t.searcher = "synthetic";
  t.poses.push_back(Pose{100.0, -200.0, 0.3});
  for (int k = 0; k < steps; ++k) {
    const bool flies = k >= launch && k < leave;
    const double u = flies ? turn(k) : 0.0;
    t.poses.push_back(flies ? advance(t.poses.back(), u, speed, dt) : t.poses.back());
    t.turn_rates.push_back(u);
    t.scanned.push_back(flies);
    t.detected.push_back(0.0);
  }
  return t;
}

double segment_distance(const Pose& p, const Waypoint& a, const Waypoint& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double u = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(p.x - a.x - u * dx, p.y - a.y - u * dy);
}

TEST(ThinTrack, AStraightTrackIsTwoWaypoints) {
  const Track t = synthetic_track(1000, 1.0, 50.0, [](int) { return 0.0; });
  const Route r = thin_track(t, 1.0);
  ASSERT_EQ(r.waypoints.size(), 2u);
  EXPECT_EQ(r.waypoints.front().time, 0.0);
  EXPECT_EQ(r.waypoints.back().time, 1000.0);
  EXPECT_NEAR(r.deviation, 0.0, 1e-6);
  EXPECT_NEAR(r.timed_deviation, 0.0, 1e-6);
  EXPECT_EQ(r.planned_positions, 1001u);
}

TEST(ThinTrack, EveryPlannedPositionStaysWithinToleranceOfTheRoute) {
  // Turns that change every few steps, at up to the paper's turn rate: a greedy search's track.
  const auto turn = [](int k) { return 1.1607 * std::sin(0.37 * k) * std::cos(0.011 * k); };
  const Track t = synthetic_track(6000, 1.0, 50.0, turn, 30, 5900);
  for (double tolerance : {1.0, 10.0, 25.0, 100.0}) {
    SCOPED_TRACE(tolerance);
    const Route r = thin_track(t, 1.0, {.tolerance = tolerance});
    ASSERT_GE(r.waypoints.size(), 2u);
    EXPECT_LT(r.waypoints.size(), tolerance >= 25.0 ? r.planned_positions / 2 : r.planned_positions);
    // First: the pose at launch; last: the last scanned pose.
    EXPECT_EQ(r.waypoints.front().time, 30.0);
    EXPECT_EQ(r.waypoints.front().x, t.poses[30].x);
    EXPECT_EQ(r.waypoints.back().time, 5900.0);
    EXPECT_EQ(r.waypoints.back().y, t.poses[5900].y);
    for (std::size_t j = 1; j < r.waypoints.size(); ++j)
      ASSERT_GT(r.waypoints[j].time, r.waypoints[j - 1].time);
    EXPECT_LE(r.deviation, r.timed_deviation);
    EXPECT_LE(r.timed_deviation, tolerance);
    EXPECT_GT(r.timed_deviation, 0.5 * tolerance);  // not thinned far less than allowed
    // Checked here apart from thin_track's own bookkeeping: each pose to the polyline, and to
    // where the route flies at its time.
    const Track f = follow_route(r, t, 1.0);
    double worst = 0.0;
    for (std::size_t i = 30; i <= 5900; ++i) {
      double nearest = INFINITY;
      for (std::size_t j = 0; j + 1 < r.waypoints.size(); ++j)
        nearest = std::min(nearest, segment_distance(t.poses[i], r.waypoints[j], r.waypoints[j + 1]));
      worst = std::max(worst, nearest);
      ASSERT_LE(std::hypot(f.poses[i].x - t.poses[i].x, f.poses[i].y - t.poses[i].y), tolerance + 1e-9) << i;
    }
    EXPECT_LE(worst, r.deviation + 1e-9);
  }
}

TEST(ThinTrack, ATrackThatNeverFliesHasNoRouteAndNoFiles) {
  const Track t = synthetic_track(
      50, 1.0, 50.0, [](int) { return 0.0; }, 60);
  const Route r = thin_track(t, 1.0);
  EXPECT_TRUE(r.waypoints.empty());
  const geo::LocalFrame frame({61.0, 4.0});
  EXPECT_THROW((void)qgc_plan(r, Searcher{}, frame), std::invalid_argument);
  EXPECT_THROW((void)waypoint_list(r, Searcher{}, frame), std::invalid_argument);
  EXPECT_EQ(follow_route(r, t, 1.0).poses.back().x, t.poses.back().x);
}

TEST(ThinTrack, RefusesBadOptionsAndTracks) {
  const Track t = synthetic_track(10, 1.0, 50.0, [](int) { return 0.1; });
  EXPECT_NO_THROW(RouteOptions{}.validate());
  try {
    (void)thin_track(t, 1.0, {.tolerance = 0.0});
    FAIL() << "a tolerance of 0 was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "RouteOptions.tolerance");
  }
  EXPECT_THROW((void)thin_track(t, 1.0, {.tolerance = NAN}), ParameterError);
  EXPECT_THROW((void)thin_track(t, 0.0), std::invalid_argument);
  Track bad = t;
  bad.poses.pop_back();
  EXPECT_THROW((void)thin_track(bad, 1.0), std::invalid_argument);
}

TEST(FollowRoute, ReachesEachWaypointAtItsTimeNeverFasterThanPlanned) {
  const auto turn = [](int k) { return k % 40 < 20 ? 0.9 : -0.4; };
  const double dt = 0.5, speed = 50.0;
  const Track t = synthetic_track(4000, dt, speed, turn, 10, 3900);
  const Route r = thin_track(t, dt, {.tolerance = 25.0});
  const Track f = follow_route(r, t, dt);
  ASSERT_EQ(f.poses.size(), t.poses.size());
  EXPECT_EQ(f.scanned, t.scanned);
  for (const Waypoint& w : r.waypoints) {
    const auto k = static_cast<std::size_t>(std::llround(w.time / dt));
    EXPECT_EQ(f.poses[k].x, w.x);
    EXPECT_EQ(f.poses[k].y, w.y);
  }
  for (std::size_t k = 0; k + 1 < f.poses.size(); ++k) {
    const double step = std::hypot(f.poses[k + 1].x - f.poses[k].x, f.poses[k + 1].y - f.poses[k].y);
    ASSERT_LE(step, speed * dt * (1.0 + 1e-9)) << k;
    if (k < 10 || k >= 3900) {
      EXPECT_EQ(f.poses[k + 1].x, t.poses[k + 1].x);  // waiting before launch, left after its endurance
      EXPECT_EQ(step, 0.0);
    } else {
      // Heading along the leg.
      const double along = std::atan2(f.poses[k + 1].y - f.poses[k].y, f.poses[k + 1].x - f.poses[k].x);
      EXPECT_NEAR(std::remainder(along - f.poses[k + 1].heading, 2.0 * std::numbers::pi), 0.0, 1e-9);
    }
  }
  Route late = r;
  late.waypoints.back().time = 1e6;
  EXPECT_THROW((void)follow_route(late, t, dt), std::invalid_argument);
  Route back = r;
  std::swap(back.waypoints[1], back.waypoints[2]);
  EXPECT_THROW((void)follow_route(back, t, dt), std::invalid_argument);
}

// The examples: what flying the routes instead of the plans costs, and the files.
void expect_small_loss(const std::string& example, double duration = 0.0) {
  SCOPED_TRACE(example);
  Scenario s = load_scenario_file((kExamples / example).string());
  if (duration > 0.0) s = shortened(example, duration);
  const Flown f = fly(s);
  std::vector<Route> routes;
  const SearchProblem& problem = f.prepared.problem;
  for (std::size_t i = 0; i < f.result.tracks.size(); ++i)
    routes.push_back(thin_track(f.result.tracks[i], problem.options.dt, {}, problem.no_fly,
                                problem.searchers[i].altitude));
  const RouteCheck check = check_routes(f.prepared.problem, f.result, routes);
  for (std::size_t i = 0; i < routes.size(); ++i) {
    const Route& r = routes[i];
    std::cout << example << " " << r.searcher << ": " << r.waypoints.size() << " waypoints for "
              << r.planned_positions << " poses, deviation " << r.deviation << " m, timed deviation "
              << r.timed_deviation << " m\n";
    EXPECT_LE(r.timed_deviation, r.tolerance);
    EXPECT_LT(r.waypoints.size(), r.planned_positions / 3);
    EXPECT_EQ(route_zone_crossing(r, f.prepared.problem.no_fly, f.prepared.problem.searchers[i].altitude),
              nullptr);
  }
  std::cout << example << ": P planned " << check.planned_pod << ", route " << check.route_pod << ", loss "
            << check.loss() << "\n";
  EXPECT_GT(check.planned_pod, 0.05);
  EXPECT_LE(std::abs(check.loss()), 0.005);
}

TEST(CheckRoutes, TheGeographicExamplesRoutesLoseAtMostHalfAPercentOfP) {
  expect_small_loss("raft-geo-point.yaml");
  expect_small_loss("raft-arome-leeway-team.yaml");
  expect_small_loss("raft-coast-nofly.yaml");
}

TEST(CheckRoutes, ALegThatCutsIntoANoFlyZoneIsSplit) {
  const Flown f = fly(load_scenario_file((kExamples / "raft-coast-nofly.yaml").string()));
  const SearchProblem& problem = f.prepared.problem;
  ASSERT_FALSE(problem.no_fly.empty());
  const double altitude = problem.searchers.front().altitude;
  // Thinned without the zones, the route at 25 m cuts a corner into the zone; with them it does not.
  const Route blind = thin_track(f.result.track(0), 1.0);
  EXPECT_NE(route_zone_crossing(blind, problem.no_fly, altitude), nullptr);
  const Route aware = thin_track(f.result.track(0), 1.0, {}, problem.no_fly, altitude);
  EXPECT_EQ(route_zone_crossing(aware, problem.no_fly, altitude), nullptr);
  EXPECT_GT(aware.waypoints.size(), blind.waypoints.size());
  EXPECT_LE(aware.timed_deviation, blind.tolerance);
  // Zones above the aircraft do not apply.
  const Route above = thin_track(f.result.track(0), 1.0, {}, problem.no_fly, 1e6);
  EXPECT_EQ(above.waypoints.size(), blind.waypoints.size());
}

TEST(CheckRoutes, ThrowsForRoutesOfAnotherTeam) {
  const Flown f = fly(shortened("paper-drift-team.yaml", 20.0));
  std::vector<Route> routes;
  for (const Track& t : f.result.tracks) routes.push_back(thin_track(t, 1.0));
  EXPECT_THROW((void)check_routes(f.prepared.problem, f.result, std::span(routes).first(1)),
               std::invalid_argument);
  std::swap(routes[0], routes[1]);
  EXPECT_THROW((void)check_routes(f.prepared.problem, f.result, routes), std::invalid_argument);
}

std::filesystem::path test_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("castaway-routes-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

int check_files(const std::filesystem::path& dir, const std::string& extra = "") {
  const std::string command = "/usr/bin/python3 " + (kSource / "tests" / "check_routes.py").string() +
                              " --plan " + (dir / "route.plan").string() + " --waypoints " +
                              (dir / "route.waypoints").string() + extra;
  return std::system(command.c_str());
}

TEST(RouteFiles, TheIndependentReaderAcceptsThemAndFindsThemOnThePlannedTrack) {
  const Flown f = fly(shortened("raft-geo-point.yaml", 300.0));
  ASSERT_TRUE(f.prepared.origin);
  const geo::LocalFrame frame(*f.prepared.origin);
  const Searcher& aircraft = f.prepared.problem.searchers.front();
  const Route r = thin_track(f.result.track(0), 1.0);
  // A no-fly zone beside the track (its fence polygon), and one at another altitude (left out).
  NoFlyZone zone{"wind farm", Area({Polygon{{{5000, 5000}, {6000, 5000}, {6000, 6500}, {5000, 6000}}, {}}})};
  NoFlyZone high = zone;
  high.floor = 5000.0;
  const std::vector<NoFlyZone> zones{zone, high};
  const std::string plan = qgc_plan(r, aircraft, frame, zones);
  const std::string list = waypoint_list(r, aircraft, frame);
  const auto dir = test_dir("files");
  write(dir / "route.plan", plan);
  write(dir / "route.waypoints", list);
  write(dir / "trajectory.csv", trajectory_csv(f.result));
  const auto origin = *f.prepared.origin;
  std::ostringstream extra;
  extra.precision(12);
  extra << " --trajectory " << (dir / "trajectory.csv").string() << " --vehicle " << aircraft.name
        << " --origin " << origin.latitude << "," << origin.longitude << " --tolerance "
        << r.deviation + 1e-3;
  EXPECT_EQ(check_files(dir, extra.str()), 0);
  const auto json = nlohmann::json::parse(plan);
  EXPECT_EQ(json["mission"]["items"].size(), r.waypoints.size());
  EXPECT_EQ(json["mission"]["cruiseSpeed"], aircraft.vehicle.speed);
  EXPECT_EQ(json["mission"]["items"][0]["params"][6], aircraft.altitude);
  ASSERT_EQ(json["geoFence"]["polygons"].size(), 1u);
  EXPECT_EQ(json["geoFence"]["polygons"][0]["polygon"].size(), 4u);
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'), static_cast<long>(r.waypoints.size()) + 2);
  // A tolerance tighter than the route's deviation is caught.
  if (r.deviation > 1.0) {
    EXPECT_NE(
        check_files(dir, std::regex_replace(extra.str(), std::regex("--tolerance .*"), "--tolerance 0.5")),
        0);
  }
}

TEST(RouteFiles, TheIndependentReaderRefusesBrokenFiles) {
  const Track t = synthetic_track(200, 1.0, 50.0, [](int k) { return k < 100 ? 0.5 : -0.2; });
  const Route r = thin_track(t, 1.0);
  const geo::LocalFrame frame({61.0, 4.0});
  const std::string plan = qgc_plan(r, Searcher{}, frame);
  const std::string list = waypoint_list(r, Searcher{}, frame);
  const auto dir = test_dir("broken");
  const auto check = [&](const std::string& p, const std::string& l) {
    write(dir / "route.plan", p);
    write(dir / "route.waypoints", l);
    return check_files(dir);
  };
  EXPECT_EQ(check(plan, list), 0);
  auto json = nlohmann::json::parse(plan);
  for (const char* key : {"firmwareType", "plannedHomePosition", "items"}) {
    auto broken = json;
    broken["mission"].erase(key);
    EXPECT_NE(check(broken.dump(), list), 0) << key;
  }
  for (const char* key : {"geoFence", "rallyPoints", "groundStation"}) {
    auto broken = json;
    broken.erase(key);
    EXPECT_NE(check(broken.dump(), list), 0) << key;
  }
  auto wrong_type = json;
  wrong_type["mission"]["items"][1]["autoContinue"] = 1;
  EXPECT_NE(check(wrong_type.dump(), list), 0);
  auto short_params = json;
  short_params["mission"]["items"][0]["params"].erase(6);
  EXPECT_NE(check(short_params.dump(), list), 0);
  auto far = json;
  far["mission"]["items"][0]["params"][4] = 91.0;
  EXPECT_NE(check(far.dump(), list), 0);
  // The waypoint list: spaces for tabs, a missing field, home not first, another header.
  EXPECT_NE(check(plan, std::regex_replace(list, std::regex("\t"), " ")), 0);
  EXPECT_NE(check(plan, std::regex_replace(list, std::regex("\t1\n"), "\n")), 0);
  EXPECT_NE(check(plan, std::regex_replace(list, std::regex("\n0\t1\t0"), "\n0\t0\t0")), 0);
  EXPECT_NE(check(plan, std::regex_replace(list, std::regex("QGC WPL 110"), "QGC WPL 120")), 0);
  // Numbers as text.
  EXPECT_NE(check(plan, std::regex_replace(list, std::regex("\t16\t"), "\tWAYPOINT\t")), 0);
}

}  // namespace
}  // namespace castaway
