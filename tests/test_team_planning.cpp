// Several aircraft planning together: the joint greedy choice against brute force, the separation
// kept on every flown path, the transit to a distant datum, launch and endurance, decentralised
// beliefs against the centralised one, and the scenario keys of a team.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/scenario/scenario.hpp"

using namespace castaway;

// Named, not anonymous: the unity build compiles this file with test_team.cpp.
namespace team_planning_test {

const Grid kPaperGrid = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);

std::shared_ptr<const DetectionTable> paper_radar() {
  static const auto table = std::make_shared<const DetectionTable>(RadarSensor{});
  return table;
}

//! The paper's static case with a team of the paper's aircraft at `starts`.
SearchProblem paper_team(const std::vector<Pose>& starts, double duration = 300.0) {
  SearchProblem problem;
  problem.prior = make_prior_belief(kPaperGrid, GaussianPrior{});
  problem.motion = std::make_shared<StationaryTarget>();
  for (std::size_t k = 0; k < starts.size(); ++k)
    problem.searchers.push_back(
        make_searcher(VehicleParameters{}, paper_radar(), starts[k], "radar-" + std::to_string(k + 1)));
  problem.options.duration = duration;
  return problem;
}

const Pose kFirst{-900.0, -900.0, 0.0};
const Pose kBehind{-1100.0, -900.0, 0.0};
const Pose kOpposite{900.0, 900.0, std::numbers::pi};

//! `text` with its first `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

//! Mass detected at the next scan by two searchers flying turn rates (u1, u2), on the planning
//! tables greedy scores with.
double joint_detected(const Belief& b, const DetectionTable& t, const Pose& p1, double u1, const Pose& p2,
                      double u2) {
  Belief r = b;
  const Pose a = advance(p1, u1, 50.0, 1.0), c = advance(p2, u2, 50.0, 1.0);
  double d = t.apply_no_detection(r.grid(), r.cell_mass(), a.x, a.y);
  d += t.apply_no_detection(r.grid(), r.cell_mass(), c.x, c.y);
  return d;
}

}  // namespace team_planning_test

using namespace team_planning_test;

TEST(TeamGreedy, TheJointChoiceIsAsGoodAsBruteForceOnACoarseGridOfJointTurnRates) {
  const Belief prior = make_prior_belief(kPaperGrid, GaussianPrior{});
  const DetectionTable planning = paper_radar()->truncated(GreedyOptions{}.planning_threshold);
  const VehicleParameters v;
  // Pairs whose windows overlap, so that the choices interact.
  const std::vector<std::pair<Pose, Pose>> pairs{{{-300.0, -200.0, 0.3}, {-150.0, -250.0, 0.8}},
                                                 {{-100.0, 0.0, 0.0}, {100.0, 0.0, std::numbers::pi}},
                                                 {{200.0, 300.0, -1.5}, {250.0, 150.0, 2.0}}};
  for (const auto& [p1, p2] : pairs) {
    SCOPED_TRACE(p1.x);
    const SearcherState team[] = {{*paper_radar(), v, p1, {}}, {*paper_radar(), v, p2, {}}};
    PlanningProblem problem{prior, StationaryTarget{}, team, 1.0, 10};
    problem.separation = 0.0;
    GreedyPlanner joint;
    const Plan plan = joint.plan(problem);
    const double found = joint_detected(prior, planning, p1, plan.controls[0][0], p2, plan.controls[1][0]);
    EXPECT_NEAR(found, plan.utility * prior.total_mass(), 1e-12);
    // Brute force on 41 × 41 joint turn rates.
    double best = 0.0;
    constexpr int kSamples = 41;
    for (int i = 0; i < kSamples; ++i)
      for (int j = 0; j < kSamples; ++j) {
        const double u1 = v.max_turn_rate * (-1.0 + 2.0 * i / (kSamples - 1));
        const double u2 = v.max_turn_rate * (-1.0 + 2.0 * j / (kSamples - 1));
        best = std::max(best, joint_detected(prior, planning, p1, u1, p2, u2));
      }
    EXPECT_GE(found, best * (1.0 - 1e-4)) << "joint " << found << ", brute force " << best;
    // Coordinate ascent starts from the sequential choice: never worse than it.
    GreedyOptions o;
    o.team = TeamChoice::sequential;
    GreedyPlanner sequential(o);
    const Plan s = sequential.plan(problem);
    EXPECT_GE(found, joint_detected(prior, planning, p1, s.controls[0][0], p2, s.controls[1][0]) - 1e-15);
  }
}

TEST(TeamGreedy, NoFlownPathBreaksTheSeparation) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coordinate(-1500.0, 1500.0), heading(-3.14, 3.14);
  std::vector<std::vector<Pose>> teams{{kFirst, kBehind}, {kFirst, kOpposite}};
  // Random teams of two and three, started at least the separation apart, often heading at each other.
  while (teams.size() < 8) {
    std::vector<Pose> t;
    const std::size_t n = teams.size() % 2 == 0 ? 2 : 3;
    while (t.size() < n) {
      const Pose p{coordinate(rng), coordinate(rng), heading(rng)};
      bool apart = true;
      for (const Pose& q : t) apart = apart && std::hypot(p.x - q.x, p.y - q.y) > 200.0;
      if (apart) t.push_back(p);
    }
    teams.push_back(t);
  }
  for (const auto& starts : teams) {
    SearchProblem problem = paper_team(starts, 150.0);
    GreedyPlanner greedy;
    const MissionResult r = run_mission(problem, greedy);
    EXPECT_GE(r.least_separation, problem.separation) << starts.size() << " from " << starts[0].x;
    EXPECT_GT(r.steps.back().cumulative_pod, 0.5);
  }
  // The patterns split into sub-areas keep it on their way between them.
  for (const Pattern pattern : {Pattern::expanding_square, Pattern::sector, Pattern::parallel_track}) {
    PatternOptions o;
    o.pattern = pattern;
    PatternPlanner planner(o);
    const SearchProblem problem = paper_team({kFirst, kBehind}, 300.0);
    EXPECT_GE(run_mission(problem, planner).least_separation, problem.separation) << to_string(pattern);
  }
  // A team piecewise-constant plan keeps it too.
  SearchProblem problem = paper_team({kFirst, kBehind}, 60.0);
  PiecewiseConstantOptions o;
  o.parameters = 3;
  o.steps_per_parameter = 10;
  o.replan_period = 10;
  o.budget.max_evaluations = 300;
  PiecewiseConstantPlanner receding(o);
  EXPECT_GE(run_mission(problem, receding).least_separation, problem.separation);
}

TEST(TeamGreedy, WithoutCoordinationATeamLaunchedTogetherFliesOnePath) {
  SearchProblem problem = paper_team({kFirst, kFirst}, 120.0);
  problem.separation = 0.0;
  GreedyOptions o;
  o.team = TeamChoice::uncoordinated;
  GreedyPlanner uncoordinated(o);
  const MissionResult together = run_mission(problem, uncoordinated);
  for (std::size_t k = 0; k < together.track(0).poses.size(); ++k) {
    ASSERT_EQ(together.track(0).poses[k].x, together.track(1).poses[k].x);
    ASSERT_EQ(together.track(0).poses[k].y, together.track(1).poses[k].y);
  }
  // The joint choice separates them, and finds more.
  GreedyPlanner joint;
  const MissionResult apart = run_mission(problem, joint);
  double widest = 0.0;
  for (std::size_t k = 0; k < apart.track(0).poses.size(); ++k)
    widest = std::max(widest, std::hypot(apart.track(0).poses[k].x - apart.track(1).poses[k].x,
                                         apart.track(0).poses[k].y - apart.track(1).poses[k].y));
  EXPECT_GT(widest, 500.0);
  EXPECT_GT(apart.steps.back().cumulative_pod, together.steps.back().cumulative_pod + 0.03);
}

TEST(TeamGreedy, ASearcherFarFromTheDatumHeadsStraightForItAndThenSearches) {
  SearchProblem problem;
  const Grid wide = Grid::centered(-5000.0, 0.0, 14000.0, 4000.0, 25.0);
  problem.prior = make_prior_belief(wide, GaussianPrior{});
  problem.motion = std::make_shared<StationaryTarget>();
  const Pose start{-10000.0, 0.0, std::numbers::pi / 2.0};  // 10 km west, heading north
  problem.searchers.push_back(make_searcher(VehicleParameters{}, paper_radar(), start));
  problem.options.duration = 400.0;
  GreedyPlanner greedy;
  const MissionResult r = run_mission(problem, greedy);
  const auto& poses = r.track().poses;
  // The flight until it first comes within 300 m of the datum, against the straight line there.
  double flown = 0.0;
  std::size_t k = 1;
  for (; k < poses.size() && std::hypot(poses[k - 1].x, poses[k - 1].y) > 300.0; ++k)
    flown += std::hypot(poses[k].x - poses[k - 1].x, poses[k].y - poses[k - 1].y);
  ASSERT_LT(k, poses.size()) << "it never reached the datum";
  const double straight = std::hypot(poses[k - 1].x - start.x, poses[k - 1].y - start.y);
  EXPECT_LE(flown, 1.05 * straight);
  const double arrived = r.steps[k - 2].cumulative_pod;
  EXPECT_LT(arrived, 0.2);
  EXPECT_GT(r.steps.back().cumulative_pod, arrived + 0.3);
}

TEST(Team, ASearcherFliesOnlyBetweenItsLaunchAndTheEndOfItsEndurance) {
  SearchProblem problem = paper_team({kFirst, kOpposite}, 120.0);
  problem.searchers[1].launch_time = 30.0;
  problem.searchers[1].endurance = 60.0;
  GreedyPlanner greedy;
  const MissionResult r = run_mission(problem, greedy);
  const Track& late = r.track(1);
  for (std::size_t k = 0; k < late.scanned.size(); ++k) {
    const bool flies = k >= 30 && k < 90;  // steps 31 … 90
    EXPECT_EQ(late.scanned[k], flies) << k;
    if (!flies) {
      EXPECT_EQ(late.detected[k], 0.0);
      EXPECT_EQ(late.poses[k + 1].x, late.poses[k].x);
    }
  }
  EXPECT_EQ(late.poses[30].x, kOpposite.x);
  EXPECT_NE(late.poses[31].x, kOpposite.x);
  // The shares add up to the team's p_k at every step.
  for (std::size_t k = 0; k < r.steps.size(); ++k)
    EXPECT_NEAR(r.track(0).detected[k] + late.detected[k], r.steps[k].first_detection, 1e-15);
  EXPECT_GT(late.detected_total(), 0.05);
}

TEST(Team, TheTrialsSeeNoScanOfASearcherNotYetLaunched) {
  // The second waits at the datum for 30 s: scans there would find most of the mass.
  SearchProblem problem = paper_team({kFirst, Pose{0.0, 0.0, 0.0}}, 60.0);
  problem.searchers[1].launch_time = 30.0;
  GreedyPlanner greedy;
  const MissionResult r = run_mission(problem, greedy);
  EXPECT_LT(r.cumulative_pod_at(30.0), 0.3);
  TrialOptions t;
  t.trials = 10000;
  EXPECT_LT(evaluate_mission(problem, r, t).largest_z(), 4.5);
}

TEST(Decentralised, WithPerfectLinksEverySearcherHoldsTheCentralisedBeliefAndPlan) {
  WindDrift drift;
  drift.direction_sd = 0.3;
  for (const bool drifting : {false, true}) {
    SCOPED_TRACE(drifting ? "drifting" : "static");
    SearchProblem central = paper_team({kFirst, kOpposite}, 120.0);
    if (drifting) central.motion = std::make_shared<KernelMotion>(drift);
    SearchProblem decentral = central;
    decentral.communication = Communication{};
    GreedyPlanner greedy;
    const MissionResult a = run_mission(central, greedy);
    const MissionResult b = run_mission(decentral, greedy);
    ASSERT_TRUE(b.communication);
    EXPECT_EQ(b.communication->delivered, b.communication->sent);
    for (double d : b.communication->max_divergence) EXPECT_LE(d, 1e-12);
    ASSERT_EQ(a.steps.size(), b.steps.size());
    for (std::size_t k = 0; k < a.steps.size(); ++k)
      EXPECT_NEAR(a.steps[k].cumulative_pod, b.steps[k].cumulative_pod, 1e-12);
    for (std::size_t s = 0; s < 2; ++s)
      EXPECT_NEAR(a.track(s).poses.back().x, b.track(s).poses.back().x, 1e-9);
  }
}

TEST(Decentralised, ALateScanIsFusedOnceAtTheTimeItWasMade) {
  WindDrift drift;
  drift.direction_sd = 0.3;
  for (const bool drifting : {false, true}) {
    SCOPED_TRACE(drifting ? "drifting" : "static");
    SearchProblem problem = paper_team({kFirst, kOpposite}, 60.0);
    if (drifting) problem.motion = std::make_shared<KernelMotion>(drift);
    problem.searchers[1].endurance = 50.0;  // its last scans reach the first within the mission
    Communication links;
    links.latency = 3;
    problem.communication = links;
    GreedyPlanner greedy;
    const MissionResult r = run_mission(problem, greedy);
    const CommunicationRecord& c = *r.communication;
    // The first searcher lagged while the second scanned, and holds the team's belief once the
    // last scans have arrived: each fused once, at its own step.
    EXPECT_GT(c.max_divergence[0], 1e-3);
    EXPECT_LE(c.final_divergence[0], 1e-12);
    // The second stopped scanning, but hears the first 3 scans late: it still lags.
    EXPECT_GT(c.final_divergence[1], 1e-4);
  }
}

TEST(Decentralised, LostMessagesCostTheTeamAndTheLinksSaySo) {
  SearchProblem problem = paper_team({kFirst, kOpposite}, 120.0);
  Communication links;
  links.loss = 0.5;
  links.latency = 2;
  problem.communication = links;
  GreedyPlanner greedy;
  const MissionResult r = run_mission(problem, greedy);
  const CommunicationRecord& c = *r.communication;
  EXPECT_EQ(c.sent, 2 * 120);
  // 240 draws at 1/2: within 5 standard deviations (7.7) of 120 lost.
  EXPECT_NEAR(static_cast<double>(c.dropped), 120.0, 40.0);
  // Those sent in the last two steps are still in flight at the end.
  EXPECT_LE(c.delivered + c.dropped + c.out_of_range, c.sent);
  EXPECT_GE(c.delivered + c.dropped + c.out_of_range + 4, c.sent);
  EXPECT_GT(c.max_divergence[0], 0.01);
  // The two plans of the team disagree, yet each keeps apart from the other as it sees it fly.
  EXPECT_GE(r.least_separation, problem.separation);
  for (const PlanKnowledge plans : {PlanKnowledge::last_received, PlanKnowledge::none}) {
    SearchProblem behind = paper_team({kFirst, kBehind}, 120.0);
    Communication lossy = links;
    lossy.plans = plans;
    behind.communication = lossy;
    EXPECT_GE(run_mission(behind, greedy).least_separation, behind.separation) << to_string(plans);
  }
  // Out of range: nothing arrives.
  links.loss = 0.0;
  links.range = 10.0;
  problem.communication = links;
  const MissionResult far = run_mission(problem, greedy);
  EXPECT_EQ(far.communication->delivered, 0);
  EXPECT_EQ(far.communication->out_of_range, far.communication->sent);
}

namespace team_planning_test {

std::string team_yaml(const std::string& extra) {
  return R"(name: team
vehicles:
  - name: radar-1
    start: {x: -900, y: -900, heading_deg: 0}
  - name: heli
    speed: 30
    max_turn_rate: 0.5
    start: {x: 900, y: 900, heading_deg: 180}
    sensor: {type: disc, p_max: 0.8, radius: 150, edge_width: 80}
)" + extra;
}

void expect_refused(const std::string& yaml, const std::string& key, int line, const std::string& words) {
  try {
    (void)parse_scenario(yaml, "team.yaml");
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace team_planning_test

TEST(TeamScenario, AMixedTeamIsReadWithItsOwnSensorsAndFlies) {
  const Scenario s =
      parse_scenario(team_yaml("team: {separation: 200}\nmission: {duration: 60}\n"), "team.yaml");
  ASSERT_EQ(s.vehicles.size(), 2u);
  EXPECT_EQ(s.vehicles[1].name, "heli");
  EXPECT_EQ(s.vehicles[1].vehicle.speed, 30.0);
  ASSERT_TRUE(s.vehicles[1].sensor);
  EXPECT_NE(s.vehicles[1].sensor->model.get_if<DiscParameters>(), nullptr);
  EXPECT_FALSE(s.vehicles[0].sensor);  // the scenario's radar
  const PreparedScenario p = prepare(s);
  EXPECT_EQ(p.problem.separation, 200.0);
  EXPECT_NE(p.problem.searchers[0].detection, p.problem.searchers[1].detection);
  const MissionResult r = run_scenario(s);
  EXPECT_EQ(r.tracks.size(), 2u);
  // The helicopter flies its own 30 m/s.
  EXPECT_NEAR(std::hypot(r.track(1).poses[1].x - 900.0, r.track(1).poses[1].y - 900.0), 30.0, 1.0);
  EXPECT_GE(r.least_separation, 200.0);
}

TEST(TeamScenario, BadTeamsAreRefusedAtTheirLineAndKey) {
  expect_refused("vehicles: []\n", "vehicles", 1, "at least one vehicle");
  expect_refused(team_yaml("  - name: heli\n    start: {x: 0, y: 0}\n"), "vehicles[2].name", 10,
                 "must differ");
  expect_refused(team_yaml("vehicle: {speed: 40}\n"), "vehicle", 10, "cannot both be given");
  expect_refused(replaced(team_yaml("mission: {duration: 100}\n"), "    speed: 30\n",
                          "    speed: 30\n    launch_time: 100\n"),
                 "vehicles[1].launch_time", 7, "before the mission's end");
  expect_refused(team_yaml("team: {separation: 3000}\n"), "team.separation", 10, "at least the separation");
  expect_refused(team_yaml("comms: {loss: 0.5}\n"), "comms", 10, "team.planning to decentralised");
  expect_refused(team_yaml("team: {planning: decentralised}\ncomms: {loss: 2}\n"), "comms.loss", 11,
                 "in [0, 1]");
  // Accepted: the same links with decentralised planning.
  EXPECT_NO_THROW((void)parse_scenario(
      team_yaml("team: {planning: decentralised}\ncomms: {loss: 0.5, latency: 2}\n"), "team.yaml"));
}

TEST(Patterns, ATeamSplitsAParallelTrackAreaIntoStripsAndRotatesASquare) {
  PatternOptions o;
  o.pattern = Pattern::parallel_track;
  o.datum = {100.0, 200.0};
  o.half_extent = {1000.0, 900.0};  // tracks east, 1800 m across
  for (int k = 0; k < 3; ++k) {
    const PatternOptions strip = sub_area(o, k, 3);
    EXPECT_NEAR(strip.half_extent[0], 1000.0, 1e-12);
    EXPECT_NEAR(strip.half_extent[1], 300.0, 1e-12);
    EXPECT_NEAR(strip.datum[0], 100.0, 1e-9);
    EXPECT_NEAR(strip.datum[1], 200.0 - 600.0 + 600.0 * k, 1e-9);  // the first to the right (south)
  }
  EXPECT_EQ(sub_area(o, 0, 1).datum, o.datum);
  o.pattern = Pattern::expanding_square;
  EXPECT_NEAR(sub_area(o, 1, 2).orientation, o.orientation - std::numbers::pi / 4.0, 1e-15);
  EXPECT_THROW((void)sub_area(o, 2, 2), std::invalid_argument);
}
