// Areas (the coast's land, no-fly zones): polygon checks, containment, crossing and distance,
// the scanline cell mask against containment at every centre, the prior on land removed and
// renormalised, the safe-orbit rule, and every planner flown next to a no-fly zone.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/core/prior.hpp"

using namespace castaway;

// Named, not anonymous: the unity build compiles this file with others.
namespace area_test {

using Point = std::array<double, 2>;

Polygon rectangle(double x0, double y0, double x1, double y1) {
  return Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

//! A star-shaped ring of n vertices about (cx, cy), radii in [r0, r1], seeded.
std::vector<Point> star(std::size_t n, double cx, double cy, double r0, double r1, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> radius(r0, r1);
  std::vector<Point> ring;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    const double r = radius(rng);
    ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return ring;
}

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.field() + ": " + e.constraint();
  }
  return "";
}

const Grid kPaperGrid = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);

std::shared_ptr<const DetectionTable> paper_radar() {
  static const auto table = std::make_shared<const DetectionTable>(RadarSensor{});
  return table;
}

//! The paper's static search with the paper's aircraft at `starts`, for `duration`, and a no-fly
//! zone east of the prior's mean (x in [300, 1300] m, y in [-400, 400] m: about a fifth of the mass
//! lies under it).
SearchProblem beside_a_zone(const std::vector<Pose>& starts, double duration) {
  SearchProblem problem;
  problem.prior = make_prior_belief(kPaperGrid, GaussianPrior{});
  problem.motion = std::make_shared<StationaryTarget>();
  for (std::size_t k = 0; k < starts.size(); ++k)
    problem.searchers.push_back(
        make_searcher(VehicleParameters{}, paper_radar(), starts[k], "radar-" + std::to_string(k + 1)));
  problem.options.duration = duration;
  problem.no_fly.push_back({"range", Area({rectangle(300.0, -400.0, 1300.0, 400.0)})});
  return problem;
}

//! Every pose of every track outside `area`, and every straight segment between two poses clear
//! of it.
void expect_clear(const MissionResult& result, const Area& area) {
  for (const Track& t : result.tracks) {
    for (std::size_t k = 0; k < t.poses.size(); ++k) {
      const Point p{t.poses[k].x, t.poses[k].y};
      ASSERT_FALSE(area.contains(p)) << t.searcher << " pose " << k << " at " << p[0] << ", " << p[1];
      if (k > 0) {
        ASSERT_FALSE(area.crosses({t.poses[k - 1].x, t.poses[k - 1].y}, p))
            << t.searcher << " step " << k << " to " << p[0] << ", " << p[1];
      }
    }
  }
}

bool enters(const MissionResult& result, const Area& area) {
  for (const Track& t : result.tracks)
    for (const Pose& p : t.poses)
      if (area.contains({p.x, p.y})) return true;
  return false;
}

const Pose kStart{-900.0, -900.0, 0.0};

}  // namespace area_test

using namespace area_test;

TEST(Polygon, ValidateNamesTheRingAndWhatIsWrong) {
  EXPECT_EQ(field_of([] { rectangle(0, 0, 1, 1).validate(); }), "");
  EXPECT_NE(field_of([] {
              Polygon{{{0, 0}, {1, 0}}, {}}.validate();
            }).find("Polygon.outer: needs at least 3"),
            std::string::npos);
  EXPECT_NE(field_of([] {
              Polygon{{{0, 0}, {1, 0}, {NAN, 1}}, {}}.validate();
            }).find("vertex 2 must be finite"),
            std::string::npos);
  // A bow tie: edges 0 and 2 cross.
  EXPECT_NE(field_of([] {
              Polygon{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}, {}}.validate();
            }).find("must be a simple polygon: edge 0 (vertices 0 to 1) meets edge 2"),
            std::string::npos);
  EXPECT_NE(field_of([] {
              Polygon{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}, {}}.validate();
            }).find("repeats vertex"),
            std::string::npos);
  EXPECT_NE(field_of([] {
              Polygon{{{0, 0}, {1, 0}, {2, 0}}, {}}.validate();
            }).find("Polygon.outer: must be"),
            std::string::npos);
  Polygon holed = rectangle(0, 0, 10, 10);
  holed.holes.push_back({{2, 2}, {4, 2}});
  EXPECT_NE(field_of([&] { holed.validate(); }).find("Polygon.holes: hole 0: needs at least 3"),
            std::string::npos);
  // An area of several names the polygon.
  EXPECT_NE(field_of([] {
              (void)Area({rectangle(0, 0, 1, 1), Polygon{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}, {}}});
            }).find("polygon 1: must be a simple polygon"),
            std::string::npos);
}

//! A pairwise reference for first_self_crossing(): the first repeated vertex or fold, else the
//! lowest pair of edges that meet, testing every pair.
std::optional<SelfCrossing> pairwise_self_crossing(const std::vector<Point>& v) {
  const auto cross = [](Point o, Point a, Point b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  const auto on = [](Point a, Point b, Point p) {
    return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= p[1] &&
           p[1] <= std::max(a[1], b[1]);
  };
  const auto meet = [&](Point a, Point b, Point c, Point d) {
    const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
    return (d1 == 0 && on(c, d, a)) || (d2 == 0 && on(c, d, b)) || (d3 == 0 && on(a, b, c)) ||
           (d4 == 0 && on(a, b, d));
  };
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];
    if (a == b) return SelfCrossing{i, i};
    if (n > 2 && cross(a, b, c) == 0 && (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]) > 0.0)
      return SelfCrossing{i, (i + 1) % n};
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (meet(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n])) return SelfCrossing{i, j};
    }
  return std::nullopt;
}

TEST(Polygon, TheSweepFindsTheCrossingsThePairwiseCheckFinds) {
  // Random rings on a coarse lattice, many of them not simple (repeated vertices, folds, collinear
  // touches): the sweep of first_self_crossing (Polygon::validate, PolygonPrior::validate) names the
  // same defect as a pairwise check of every pair, and Polygon::validate says whether each is simple.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(0.0, 10.0);
  int defective = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Point> ring(4 + trial % 9);
    for (auto& p : ring) p = {std::round(coordinate(rng)), std::round(coordinate(rng))};
    const auto pairwise = pairwise_self_crossing(ring);
    const auto swept = first_self_crossing(ring);
    ASSERT_EQ(pairwise.has_value(), swept.has_value()) << trial;
    if (pairwise) {
      ++defective;
      EXPECT_EQ(swept->first_edge, pairwise->first_edge) << trial;
      EXPECT_EQ(swept->second_edge, pairwise->second_edge) << trial;
    }
    const std::string validated = field_of([&] { Polygon{ring, {}}.validate(); });
    if (pairwise) {
      EXPECT_NE(validated.find("must be a simple polygon"), std::string::npos) << trial << ": " << validated;
    } else {
      EXPECT_EQ(validated.find("simple"), std::string::npos) << trial << ": " << validated;
    }
  }
  EXPECT_GT(defective, 1000);
}

TEST(Area, ContainsCrossesAndDistanceOfASquareWithAHole) {
  Polygon p = rectangle(0, 0, 10, 10);
  p.holes.push_back({{4, 4}, {6, 4}, {6, 6}, {4, 6}});
  const Area a({p, rectangle(20, 0, 21, 1)});
  EXPECT_TRUE(a.contains({1, 1}));
  EXPECT_FALSE(a.contains({5, 5}));  // in the hole
  EXPECT_TRUE(a.contains({20.5, 0.5}));
  EXPECT_FALSE(a.contains({15, 5}));
  EXPECT_FALSE(a.contains({-1, 5}));
  EXPECT_TRUE(a.crosses({-5, 5}, {-1, 5}) == false);
  EXPECT_TRUE(a.crosses({-5, 5}, {1, 5}));          // enters
  EXPECT_TRUE(a.crosses({-5, -5}, {15, 15}));       // through
  EXPECT_TRUE(a.crosses({-5, 10}, {0, 10}));        // touches a corner
  EXPECT_TRUE(a.crosses({4.5, 4.5}, {5.5, 7}));     // from the hole across its edge
  EXPECT_FALSE(a.crosses({4.5, 4.5}, {5.5, 5.5}));  // within the hole
  EXPECT_FALSE(a.crosses({11, -1}, {19, 3}));
  EXPECT_DOUBLE_EQ(a.distance(Point{-3, 5}), 3.0);
  EXPECT_DOUBLE_EQ(a.distance(Point{13, 14}), 5.0);
  EXPECT_DOUBLE_EQ(a.distance(Point{5, 5}), 1.0);
  EXPECT_DOUBLE_EQ(a.distance(Point{2, 2}), 0.0);
  EXPECT_DOUBLE_EQ(a.distance({-3, -5}, {-3, 50}), 3.0);
  EXPECT_DOUBLE_EQ(a.distance({-3, -5}, {3, 5}), 0.0);
  EXPECT_EQ(a.vertex_count(), 12u);
  EXPECT_TRUE(std::isinf(Area{}.distance(Point{0, 0})));
}

TEST(Area, TheScanlineMaskIsContainmentAtEveryCellCentre) {
  // A ragged coast of 2000 vertices with a hole, and a second island, on a grid it overhangs.
  Polygon coast{star(2000, 0.0, 0.0, 600.0, 1000.0, 3), {star(300, 100.0, -50.0, 150.0, 300.0, 4)}};
  const Area land({coast, Polygon{star(50, 1200.0, 900.0, 80.0, 200.0, 5), {}}});
  const Grid grid{-1100.0, -1300.0, 13.7, 180, 170};
  const auto mask = land.cell_mask(grid);
  ASSERT_EQ(mask.size(), grid.cell_count());
  std::size_t inside = 0;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const bool in = land.contains({grid.center_x(i), grid.center_y(j)});
      ASSERT_EQ(mask[grid.index(i, j)] != 0, in) << i << ", " << j;
      inside += in;
    }
  EXPECT_GT(inside, 1000u);
  EXPECT_LT(inside, grid.cell_count());
}

TEST(Area, TheMaskOfATenThousandVertexCoastOnAMillionCellsIsQuick) {
  const Area land({Polygon{star(10000, 0.0, 0.0, 10000.0, 20000.0, 11), {}}});
  const Grid grid = Grid::centered(5000.0, 0.0, 50000.0, 50000.0, 50.0);  // 10^6 cells
  const auto started = std::chrono::steady_clock::now();
  const auto mask = land.cell_mask(grid);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_LT(seconds, 2.0);  // about 20 ms in a Release build; generous for the sanitizers
  // Spot checks against containment.
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> column(0, grid.nx - 1), row(0, grid.ny - 1);
  for (int k = 0; k < 2000; ++k) {
    const int i = column(rng), j = row(rng);
    ASSERT_EQ(mask[grid.index(i, j)] != 0, land.contains({grid.center_x(i), grid.center_y(j)}));
  }
}

TEST(RemoveLand, TheMassOnLandIsRemovedReportedAndTheRestRenormalised) {
  Belief prior = make_prior_belief(kPaperGrid, GaussianPrior{});
  const double total = prior.total_mass();
  const Belief before = prior;
  // Land east of x = 0: half the Gaussian, less the cells whose centre is west of it.
  const Area land({rectangle(0.0, -5000.0, 5000.0, 5000.0)});
  const double removed = remove_land(prior, land);
  EXPECT_NEAR(removed, 0.5, 0.01);
  EXPECT_NEAR(prior.total_mass(), total, 1e-12);
  const auto mask = land.cell_mask(prior.grid());
  double on_land = 0.0;
  for (std::size_t c = 0; c < mask.size(); ++c) {
    if (mask[c]) {
      EXPECT_EQ(prior.cell_mass()[c], 0.0);
      on_land += before.cell_mass()[c];
    } else {
      EXPECT_NEAR(prior.cell_mass()[c], before.cell_mass()[c] / (1.0 - removed), 1e-15);
    }
  }
  EXPECT_NEAR(removed, on_land / total, 1e-12);
  // No land under the prior: nothing changes.
  Belief untouched = before;
  EXPECT_EQ(remove_land(untouched, Area({rectangle(3000, 3000, 4000, 4000)})), 0.0);
  EXPECT_EQ(untouched.cell_mass(), before.cell_mass());
  // All of it on land: refused.
  Belief drowned = before;
  EXPECT_NE(field_of([&] {
              (void)remove_land(drowned, Area({rectangle(-3000, -3000, 3000, 3000)}));
            }).find("SearchProblem.land"),
            std::string::npos);
}

TEST(NoFlyGuard, AFullTurnTowardsTheClearOrbitKeepsASafePoseSafe) {
  const NoFlyZone zone{"box", Area({rectangle(0.0, -100.0, 200.0, 100.0)})};
  const VehicleParameters v;  // 50 m/s, 1.1607 rad/s: a turn radius of 43 m
  const NoFlyGuard guard(std::span(&zone, 1), v, 300.0);
  ASSERT_FALSE(guard.empty());
  const double r = v.speed / v.max_turn_rate;
  // Heading east 200 m west of the zone: both orbits are clear.
  EXPECT_NEAR(guard.orbit_clearance({-200.0, 0.0, 0.0}), 200.0 - r, 1e-9);
  EXPECT_TRUE(guard.safe({-200.0, 0.0, 0.0}));
  // 30 m west of it heading east, on its centre line: neither orbit is clear.
  EXPECT_FALSE(guard.safe({-30.0, 0.0, 0.0}));
  // Heading east by its north-west corner: the left orbit is clear.
  EXPECT_TRUE(guard.safe({-30.0, 150.0, 0.0}));
  // From safe poses all around the zone, the full turn towards a clear orbit is admitted and
  // leaves a safe pose, step after step.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> x(-300.0, 500.0), y(-400.0, 400.0), h(-3.2, 3.2);
  int tried = 0;
  for (int k = 0; k < 2000 && tried < 300; ++k) {
    Pose p{x(rng), y(rng), h(rng)};
    if (!guard.safe(p)) continue;
    ++tried;
    // The left orbit's centre (counter-clockwise, u > 0).
    const Point left{p.x - r * std::sin(p.heading), p.y + r * std::cos(p.heading)};
    const double u = zone.area.distance(left) >= r + NoFlyGuard::kMargin ? v.max_turn_rate : -v.max_turn_rate;
    for (int step = 0; step < 20; ++step) {
      ASSERT_TRUE(guard.admits(p, u, 1.0));
      p = advance(p, u, v.speed, 1.0);
    }
  }
  EXPECT_EQ(tried, 300);
  // keep_clear: the planned command when admitted, else an admitted one.
  const Pose heading_in{-150.0, 0.0, 0.0};
  ASSERT_TRUE(guard.safe(heading_in));
  EXPECT_EQ(guard.keep_clear(heading_in, 0.3, 1.0).u, 0.3);
  const Pose close{-80.0, 0.0, 0.0};  // straight on would end 30 m from it: not safe
  const auto c = guard.keep_clear(close, 0.0, 1.0);
  EXPECT_FALSE(c.trapped);
  EXPECT_NE(c.u, 0.0);
  EXPECT_TRUE(guard.admits(close, c.u, 1.0));
  // A zone below the searcher does not apply.
  const NoFlyZone low{"low", Area({rectangle(0.0, -100.0, 200.0, 100.0)}), 0.0, 150.0};
  EXPECT_TRUE(NoFlyGuard(std::span(&low, 1), v, 300.0).empty());
  EXPECT_FALSE(NoFlyGuard(std::span(&low, 1), v, 100.0).empty());
}

TEST(NoFly, AStartInsideAZoneThatAppliesIsRefusedNamingTheSearcherAndTheZone) {
  SearchProblem problem = beside_a_zone({{500.0, 0.0, 0.0}}, 10.0);
  EXPECT_NE(field_of([&] {
              problem.validate();
            }).find("Searcher.start: searcher 'radar-1' starts inside no-fly zone 'range'"),
            std::string::npos);
  problem.no_fly.front().ceiling = 200.0;  // below the searcher's 300 m: it may start there
  EXPECT_EQ(field_of([&] { problem.validate(); }), "");
  problem.no_fly.front().floor = 250.0;  // floor above the ceiling
  EXPECT_NE(field_of([&] { problem.validate(); }).find("NoFlyZone.ceiling"), std::string::npos);
}

TEST(NoFly, EveryPlannerFliesNextToAZoneWithoutEnteringItAndStillDetects) {
  const SearchProblem alone = beside_a_zone({kStart}, 200.0);
  const Area& zone = alone.no_fly.front().area;
  // Without the zone, greedy flies right through it: the zone is where the search would go.
  {
    SearchProblem free = alone;
    free.no_fly.clear();
    GreedyPlanner greedy;
    ASSERT_TRUE(enters(run_mission(free, greedy), zone));
  }
  struct Case {
    std::string name;
    std::function<std::unique_ptr<Planner>()> make;
    bool corrections_allowed = false;  // an open-loop optimiser's commands may be corrected
  };
  PiecewiseConstantOptions receding;
  receding.parameters = 3;
  receding.steps_per_parameter = 10;
  receding.replan_period = 10;
  receding.budget.max_evaluations = 200;
  PiecewiseConstantOptions open_loop;
  open_loop.parameters = 10;
  open_loop.steps_per_parameter = 20;
  open_loop.budget.max_evaluations = 600;
  // The patterns laid west of the zone (their legs clear of it), with a spacing of 200 m.
  const auto pattern = [](Pattern kind) {
    PatternOptions o;
    o.pattern = kind;
    o.datum = {-450.0, 0.0};
    o.track_spacing = 200.0;
    o.half_extent = {350.0, 450.0};
    o.follow_drift = false;
    return o;
  };
  const std::vector<Case> cases{
      {"greedy", [] { return std::make_unique<GreedyPlanner>(); }},
      {"receding_horizon", [&] { return std::make_unique<PiecewiseConstantPlanner>(receding); }, true},
      {"piecewise_constant", [&] { return std::make_unique<PiecewiseConstantPlanner>(open_loop); }, true},
      {"expanding_square",
       [&] { return std::make_unique<PatternPlanner>(pattern(Pattern::expanding_square)); }},
      {"sector", [&] { return std::make_unique<PatternPlanner>(pattern(Pattern::sector)); }},
      {"parallel_track", [&] { return std::make_unique<PatternPlanner>(pattern(Pattern::parallel_track)); }},
      {"lawnmower", [&] { return std::make_unique<PatternPlanner>(pattern(Pattern::lawnmower)); }},
      {"random_walk", [] { return std::make_unique<RandomWalkPlanner>(1, 10); }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto planner = c.make();
    const MissionResult r = run_mission(alone, *planner);
    expect_clear(r, zone);
    EXPECT_EQ(r.no_fly_trapped, 0);
    if (!c.corrections_allowed) {
      EXPECT_EQ(r.no_fly_corrections, 0);
    }
    EXPECT_GT(r.steps.back().cumulative_pod, c.name == "random_walk" ? 0.01 : 0.2);
  }
  // Teams: two aircraft, one starting on the zone's far side, planned centrally (greedy's joint
  // choice, a receding horizon) and each on its own belief (decentralised, perfect links and none).
  const SearchProblem team = beside_a_zone({kStart, {1500.0, 900.0, std::numbers::pi}}, 150.0);
  struct TeamCase {
    std::string name;
    std::function<std::unique_ptr<Planner>()> make;
    std::optional<Communication> comms;
  };
  Communication none;
  none.loss = 1.0;
  none.plans = PlanKnowledge::none;
  none.positions_known = false;
  const std::vector<TeamCase> team_cases{
      {"centralised greedy", [] { return std::make_unique<GreedyPlanner>(); }, std::nullopt},
      {"centralised receding horizon", [&] { return std::make_unique<PiecewiseConstantPlanner>(receding); },
       std::nullopt},
      {"decentralised greedy", [] { return std::make_unique<GreedyPlanner>(); }, Communication{}},
      {"independent greedy", [] { return std::make_unique<GreedyPlanner>(); }, none},
      {"team lawnmower", [&] { return std::make_unique<PatternPlanner>(pattern(Pattern::lawnmower)); },
       std::nullopt},
  };
  for (const TeamCase& c : team_cases) {
    SCOPED_TRACE(c.name);
    SearchProblem p = team;
    p.communication = c.comms;
    auto planner = c.make();
    const MissionResult r = run_mission(p, *planner);
    expect_clear(r, zone);
    EXPECT_EQ(r.no_fly_trapped, 0);
    EXPECT_GT(r.steps.back().cumulative_pod, 0.2);
  }
}

TEST(NoFly, AZoneOutsideTheSearchersAltitudeBandChangesNothing) {
  SearchProblem below = beside_a_zone({kStart}, 120.0);
  below.no_fly.front().floor = 0.0;
  below.no_fly.front().ceiling = 200.0;  // the searcher flies at 300 m
  SearchProblem free = below;
  free.no_fly.clear();
  GreedyPlanner a, b;
  const MissionResult with_zone = run_mission(below, a), without = run_mission(free, b);
  EXPECT_EQ(with_zone.track().turn_rates, without.track().turn_rates);
  EXPECT_EQ(with_zone.no_fly_corrections, 0);
  // The same zone at the searcher's altitude applies.
  SearchProblem within = below;
  within.searchers.front().altitude = 150.0;
  GreedyPlanner c;
  const MissionResult kept_out = run_mission(within, c);
  expect_clear(kept_out, within.no_fly.front().area);
  EXPECT_NE(kept_out.track().turn_rates, without.track().turn_rates);
}

TEST(NoFly, APatternWhoseLegsCrossAZoneIsRefusedNamingTheLegAndTheZone) {
  const SearchProblem problem = beside_a_zone({kStart}, 30.0);
  PatternOptions o;
  o.pattern = Pattern::lawnmower;
  o.track_spacing = 200.0;
  o.half_extent = {1000.0, 500.0};  // over the zone
  PatternPlanner planner(o);
  try {
    (void)run_mission(problem, planner);
    ADD_FAILURE() << "a lawnmower across the zone was flown";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "PatternOptions");
    EXPECT_NE(e.constraint().find("the lawnmower pattern's leg 0"), std::string::npos) << e.what();
    EXPECT_NE(e.constraint().find("crosses no-fly zone 'range'"), std::string::npos) << e.what();
  }
}
