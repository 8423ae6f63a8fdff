// Google Benchmark programs for one step of the search filter and whole drifting searches
// (never run by the tests). Run: build/bench/castaway_filter_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "castaway/core/filter.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/sensor.hpp"
#include "castaway/scenario/scenario.hpp"

using namespace castaway;

namespace {

//! An n × n grid of 25 m cells with a Gaussian prior whose mass reaches every cell.
Belief belief_on(int n) {
  const Grid g = Grid::centered(0.0, 0.0, 25.0 * n, 25.0 * n, 25.0);
  return make_prior_belief(g, GaussianPrior{{0.0, 0.0}, {std::pow(6.0 * n, 2), 0.0, std::pow(6.0 * n, 2)}});
}

}  // namespace

// The reference: one read-modify-write pass over the same belief's masses (a scaling), the least
// any step that touches every cell costs.
static void BM_SinglePass(benchmark::State& state) {
  Belief b = belief_on(static_cast<int>(state.range(0)));
  auto& m = b.cell_mass();
  for (auto _ : state) {
    for (double& v : m) v *= 1.0000001;
    benchmark::DoNotOptimize(m.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(m.size()));
}

// One filter step of the paper's drift (a = 4, b = 5, v_max = 60 m/s, σθ = 10°, 1 s, the grid
// following the mean drift: 26 m/s on 25 m cells) on n × n cells: the prediction and one radar
// scan's update, as run_mission makes them every scan.
static void BM_FilterStepPaperDrift(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  WindDrift d;
  d.direction_sd = 10.0 * std::numbers::pi / 180.0;
  const auto motion = std::make_shared<KernelMotion>(d);
  const auto table = std::make_shared<DetectionTable>(RadarSensor());
  SearchFilter filter(belief_on(n), motion, table);
  double t = 0.0;
  for (auto _ : state) {
    filter.predict(1.0);
    t += 1.0;
    const Grid& g = filter.belief().grid();
    // A scan at the grid's centre, which moves with the drift.
    benchmark::DoNotOptimize(
        filter.observe_no_detection(g.x_min + 12.5 * n, g.y_min + 12.5 * n, t).cumulative_pod);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n) * n);
}

BENCHMARK(BM_SinglePass)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterStepPaperDrift)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);

// Issue 14: examples/raft-2h-greedy.yaml (the life raft at 0.55 m/s, the paper's radar, greedy)
// on a 50 km × 50 km area at 50 m cells (1 M cells) for state.range(0) hours, a scan every second.
// Counters: the mission's own split of its time into planning and filter.
static void BM_RaftGreedyMillionCells(benchmark::State& state) {
  Scenario s = load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/raft-2h-greedy.yaml");
  s.grid = Grid::centered(0.0, 0.0, 50000.0, 50000.0, 50.0);
  s.duration = 3600.0 * static_cast<double>(state.range(0));
  s.report_times = {s.duration};
  s.snapshot_times = {};
  const PreparedScenario p = prepare(s);
  MissionResult r;
  for (auto _ : state) r = run_mission(p.problem, *p.planner);
  state.counters["cells"] = static_cast<double>(s.grid.cell_count());
  state.counters["P_end"] = r.steps.back().cumulative_pod;
  state.counters["planning_s"] = r.planning_seconds;
  state.counters["filter_s"] = r.filter_seconds;
}
BENCHMARK(BM_RaftGreedyMillionCells)->Arg(6)->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
