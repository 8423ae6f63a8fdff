// Google Benchmark programs for the paper's static scenario (never run by the tests).
// Run: build/bench/castaway_bench  (docs/performance.md records the figures)
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/objective.hpp"
#include "castaway/scenario/scenario.hpp"

using namespace castaway;

namespace {

struct PaperSetup {
  Scenario scenario = paper_scenario();
  PreparedScenario prepared = prepare(scenario);
};

const PaperSetup& paper() {
  static const PaperSetup setup;
  return setup;
}

//! The cells of `table`'s window about (x, y) on the paper's grid.
double window_cells(const DetectionTable& table, double x, double y) {
  double n = 0.0;
  table.for_each_cell_in_window(paper().prepared.prior().grid(), x, y, [&](std::size_t, double) { ++n; });
  return n;
}

//! ns per window cell as a counter, for `cells` cells an iteration; the window loops' path as the
//! label.
void per_cell(benchmark::State& state, double cells) {
  state.counters["ns_per_cell"] = benchmark::Counter(
      cells * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(to_string(window_path()));
}

SearchProblem with_options(const SearchProblem& problem, const MissionOptions& options) {
  SearchProblem copy = problem;
  copy.options = options;
  return copy;
}

}  // namespace

static void BM_DetectedMassOneScan(benchmark::State& state) {
  const auto& p = paper().prepared;
  double x = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.detection().detected_mass(p.prior().grid(), p.prior().cell_mass(), x, 100.0));
    x = x > 500.0 ? 0.0 : x + 7.0;
  }
  double cells = 0.0;
  int n = 0;
  for (double at = 0.0; at <= 504.0; at += 7.0, ++n) cells += window_cells(p.detection(), at, 100.0);
  per_cell(state, cells / n);
}
BENCHMARK(BM_DetectedMassOneScan);

static void BM_GreedyStep(benchmark::State& state) {
  const auto& s = paper();
  GreedyPlanner greedy;
  const SoloPlanningProblem problem(s.prepared.prior(), s.prepared.motion(), s.prepared.detection(),
                                    s.scenario.vehicle, s.scenario.start, s.scenario.dt, 300);
  int evaluations = 0;
  for (auto _ : state) evaluations = greedy.plan(problem).evaluations;
  state.counters["evaluations"] = evaluations;
  // Each evaluation scores one window of the planning table (about the start: the whole window
  // lies on the grid).
  const DetectionTable planning = s.prepared.detection().truncated(GreedyOptions{}.planning_threshold);
  per_cell(state, evaluations * window_cells(planning, s.scenario.start.x, s.scenario.start.y));
}
BENCHMARK(BM_GreedyStep)->Unit(benchmark::kMicrosecond);

static void BM_GreedyMission300s(benchmark::State& state) {
  const auto& s = paper();
  double pod = 0.0;
  for (auto _ : state) {
    GreedyPlanner greedy;
    MissionOptions o;
    o.duration = 300.0;
    const auto r = run_mission(with_options(s.prepared.problem, o), greedy);
    pod = r.steps.back().cumulative_pod;
  }
  state.counters["P300"] = pod;
}
BENCHMARK(BM_GreedyMission300s)->Unit(benchmark::kMillisecond);

static void BM_PiecewiseConstant12x10(benchmark::State& state) {
  const auto& s = paper();
  const SoloPlanningProblem problem(s.prepared.prior(), s.prepared.motion(), s.prepared.detection(),
                                    s.scenario.vehicle, s.scenario.start, s.scenario.dt, 120);
  double utility = 0.0;
  int evaluations = 0;
  PiecewiseConstantOptions options;  // defaults: 12 parameters × 10 s, 6000 evaluations
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    PiecewiseConstantPlanner planner(options);
    const Plan plan = planner.plan(problem);
    utility = plan.utility;
    evaluations = plan.evaluations;
  }
  state.counters["J_P"] = utility;
  state.counters["evaluations"] = evaluations;
  // Each evaluation a rollout of 120 scans, each a no-detection update of one window of the
  // planning table (counted at the grid's centre: windows at the edge have fewer cells).
  const DetectionTable planning =
      s.prepared.detection().truncated(PiecewiseConstantOptions{}.planning_threshold);
  per_cell(state, evaluations * 120.0 * window_cells(planning, 0.0, 0.0));
}
// The starts on 1 or 2 threads (the same plan): real time, the work runs on the planner's threads.
BENCHMARK(BM_PiecewiseConstant12x10)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

// Monte Carlo trials of the greedy 300 s mission on the paper's static scenario, one thread.
static void BM_EvaluationTrialsGreedyStatic(benchmark::State& state) {
  const auto& s = paper();
  GreedyPlanner greedy;
  MissionOptions o;
  o.duration = 300.0;
  const auto mission = run_mission(with_options(s.prepared.problem, o), greedy);
  TrialOptions t;
  t.trials = static_cast<int>(state.range(0));
  t.threads = 1;
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_mission(s.prepared.problem, mission, t));
  state.SetItemsProcessed(state.iterations() * state.range(0));  // trials per second
}
BENCHMARK(BM_EvaluationTrialsGreedyStatic)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();  // trials run on a worker thread

// The paper's drifting target, whole 300 s missions (examples/paper-drift-*.yaml).
//! Flies an example scenario once per iteration; its P at the end as a counter.
static void example_mission(benchmark::State& state, const char* file) {
  const Scenario s = load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/" + file);
  double pod = 0.0;
  for (auto _ : state) pod = run_scenario(s).steps.back().cumulative_pod;
  state.counters["P_end"] = pod;
}
static void BM_DriftingGreedy300s(benchmark::State& state) {
  example_mission(state, "paper-drift-greedy.yaml");
}
static void BM_DriftingRecedingHorizon300s(benchmark::State& state) {
  example_mission(state, "paper-drift-receding.yaml");
}
// One 30 s rollout of a candidate plan (three turn rates held 10 s) against the paper's drifting
// target, as the receding-horizon planner scores it: the cost of one objective evaluation.
static void BM_DriftingRollout30s(benchmark::State& state) {
  const Scenario s =
      load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/paper-drift-receding.yaml");
  const PreparedScenario p = prepare(s);
  const auto& o = std::get<PiecewiseConstantOptions>(s.planner.options);
  const DetectionTable table = p.detection().truncated(o.planning_threshold);
  RolloutEngine engine(p.prior(), p.motion(), table, s.vehicle, s.start, s.dt, 30,
                       o.planning_kernel_threshold);
  std::vector<double> u(30);
  for (int i = 0; i < 30; ++i) u[i] = (i < 10 ? 0.0 : i < 20 ? 0.3 : -0.2);
  double j = 0.0;
  for (auto _ : state) j = engine.evaluate(u).detection_probability;
  state.counters["J_P"] = j;
}
BENCHMARK(BM_DriftingRollout30s)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DriftingGreedy300s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DriftingRecedingHorizon300s)->Unit(benchmark::kSecond)->Iterations(1);

// Team greedy: one plan for N aircraft on a ring of 600 m about the datum, each heading along the
// ring (neighbouring windows overlap, so coordinate ascent runs). Compare the time per plan with
// N × BM_TeamGreedyStep/1.
static void BM_TeamGreedyStep(benchmark::State& state) {
  const auto& s = paper();
  const int n = static_cast<int>(state.range(0));
  std::vector<SearcherState> team;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * 3.141592653589793 * k / n;
    team.push_back({s.prepared.detection(),
                    s.scenario.vehicle,
                    Pose{600.0 * std::cos(a), 600.0 * std::sin(a), a + 1.5707963267948966},
                    {}});
  }
  PlanningProblem problem{s.prepared.prior(), s.prepared.motion(), team, 1.0, 300};
  problem.separation = 150.0;
  GreedyPlanner greedy;
  int evaluations = 0;
  for (auto _ : state) evaluations = greedy.plan(problem).evaluations;
  state.counters["evaluations"] = evaluations;
  state.counters["aircraft"] = n;
}
BENCHMARK(BM_TeamGreedyStep)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);

static void BM_TeamGreedyBehind300s(benchmark::State& state) {
  example_mission(state, "paper-static-team-behind.yaml");
}
static void BM_TeamPiecewise2x12(benchmark::State& state) {
  example_mission(state, "paper-static-team-behind-piecewise.yaml");
}
static void BM_MixedTeamRaft2h(benchmark::State& state) { example_mission(state, "raft-2h-mixed-team.yaml"); }
BENCHMARK(BM_TeamGreedyBehind300s)->Unit(benchmark::kMillisecond);

// A decentralised team over lossy links, its searchers' filters and plans on 1 or 2 threads.
static void BM_DecentralisedLossy300s(benchmark::State& state) {
  const Scenario scenario =
      load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/paper-static-team-behind-lossy.yaml");
  PreparedScenario prepared = prepare(scenario);
  prepared.problem.options.threads = static_cast<int>(state.range(0));
  double pod = 0.0;
  for (auto _ : state) pod = run_mission(prepared.problem, *prepared.planner).steps.back().cumulative_pod;
  state.counters["P_end"] = pod;
}
BENCHMARK(BM_DecentralisedLossy300s)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TeamPiecewise2x12)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_MixedTeamRaft2h)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
