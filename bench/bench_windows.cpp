// The sensor-window loops on each code path, per cell, beside the machine's limits (never run by
// the tests). Run on one core:
//   taskset -c 1 build/bench/castaway_windows_bench --benchmark_repetitions=5
// docs/performance.md records the figures and states each loop as a multiple of BM_WindowBound.
//
// The windows: the paper's radar over its 160 × 160 grid of 25 m cells, with the whole table
// (threshold 1e-5, the filter's: 4 500 cells), the greedy planner's (1e-4: 2 860 cells) and the
// piecewise-constant planner's (1e-3: 1 660 cells); the sensor at 8 positions 50 m apart (eight
// scans of one flight) about the prior's centre, so that the mass, the likelihoods of BM_WindowBound
// and the table stay in L1/L2.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "castaway/core/prior.hpp"
#include "castaway/core/sensor.hpp"
#include "window_kernels.hpp"  // src/core: the loop of BM_WindowBound

using namespace castaway;

namespace {

constexpr int kPositions = 8;

struct WindowSetup {
  Grid grid;
  std::vector<double> mass, other;
  std::vector<DetectionTable> tables;
  std::vector<std::pair<double, double>> at;
  WindowSetup() {
    const Belief prior = make_prior_belief(grid, GaussianPrior{});  // σ 500 m at the origin
    mass = prior.cell_mass();
    other = mass;
    for (double& v : other) v *= 0.25;  // the mass a rollout's earlier scans removed
    const DetectionTable full{RadarSensor{}};
    tables = {full, full.truncated(1e-4), full.truncated(1e-3)};
    for (int k = 0; k < kPositions; ++k) at.emplace_back(-180.0 + 50.0 * k, 37.0 + 3.0 * k);
  }
};

const WindowSetup& setup() {
  static const WindowSetup s;
  return s;
}

const char* const kTableNames[] = {"1e-5", "1e-4", "1e-3"};

//! Forces the path of range(0) (skipping the benchmark where the CPU lacks it) and names it.
bool use_path(benchmark::State& state) {
  const auto path = static_cast<WindowPath>(state.range(0));
  if (!set_window_path(path)) {
    state.SkipWithError(("this CPU cannot run the " + to_string(path) + " path").c_str());
    return false;
  }
  state.SetLabel(to_string(path) + " threshold " + kTableNames[state.range(1)]);
  return true;
}

//! Cells of the 8 windows of table t.
std::size_t cells_of(const DetectionTable& t) {
  const auto& s = setup();
  std::size_t n = 0;
  for (const auto& [x, y] : s.at) t.for_each_cell_in_window(s.grid, x, y, [&](std::size_t, double) { ++n; });
  return n;
}

void per_cell(benchmark::State& state, std::size_t cells) {
  state.counters["cells"] = static_cast<double>(cells) / kPositions;
  state.counters["ns_per_cell"] =
      benchmark::Counter(static_cast<double>(cells) * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

//! One iteration: the loop `f(table, k, m)` at the 8 positions. The mass is restored every 16
//! iterations (128 scans: the cells the windows share fall by 1e-80 at most, far from subnormal),
//! a copy of 200 kB timed with the loops (under 2 % of their time; PauseTiming costs more).
template <class F>
void window_loop(benchmark::State& state, F f) {
  if (!use_path(state)) return;
  const auto& s = setup();
  const DetectionTable& t = s.tables[static_cast<std::size_t>(state.range(1))];
  std::vector<double> m = s.mass;
  double sum = 0.0;
  int since = 0;
  for (auto _ : state) {
    for (int k = 0; k < kPositions; ++k) sum += f(t, k, m);
    benchmark::DoNotOptimize(sum);
    if (++since == 16) {
      std::copy(s.mass.begin(), s.mass.end(), m.begin());
      since = 0;
    }
  }
  per_cell(state, cells_of(t));
  reset_window_path();
}

void window_args(benchmark::internal::Benchmark* b) {
  for (int table = 0; table < 3; ++table)
    for (int path = 0; path < 3; ++path) b->Args({path, table});
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The machine's limits.

//! DRAM bandwidth: the STREAM triad a = b + s·c over three arrays of 128 MiB (far beyond L3); 24
//! bytes a element counted (the write's read-for-ownership not).
static void BM_LimitTriad(benchmark::State& state) {
  const std::size_t n = (128u << 20) / sizeof(double);
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 0.5;
  for (auto _ : state) {
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n) * 24);
  // The mass update streams 16 bytes a cell (read and write back) where its data is not cached.
  state.counters["ns_per_16B"] =
      benchmark::Counter(static_cast<double>(n) * 24.0 / 16.0 * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LimitTriad)->Unit(benchmark::kMillisecond);

//! The latency of a dependent floating-point add: today's serial sums (before the 8 partial
//! sums) add one cell a latency.
static void BM_LimitDependentAdd(benchmark::State& state) {
  constexpr int kAdds = 4096;
  double x = 0.0;
  double y = 1e-300;
  benchmark::DoNotOptimize(y);
  for (auto _ : state) {
    for (int k = 0; k < kAdds; k += 8) {
      x += y;
      x += y;
      x += y;
      x += y;
      x += y;
      x += y;
      x += y;
      x += y;
    }
    benchmark::DoNotOptimize(x);
  }
  state.counters["ns_per_add"] = benchmark::Counter(
      kAdds * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LimitDependentAdd);

//! The in-cache bound of the window loop: the no-detection update of the same cells, the
//! likelihood of each cell precomputed (no table lookup), everything in L1/L2, on the path given.
static void BM_WindowBound(benchmark::State& state) {
  const auto& s = setup();
  const DetectionTable& t = s.tables[static_cast<std::size_t>(state.range(1))];
  std::vector<std::vector<double>> given(kPositions);
  for (int k = 0; k < kPositions; ++k)
    t.for_each_cell_in_window(s.grid, s.at[k].first, s.at[k].second,
                              [&](std::size_t, double p) { given[k].push_back(p); });
  window_loop(state, [&](const DetectionTable& table, int k, std::vector<double>& m) {
    // The window loop of apply_no_detection (its rows, its masks, its 8 partial sums) with a load
    // where the lookup was.
    detail::WindowJob job;
    job.grid = &s.grid;
    job.x = s.at[k].first;
    job.y = s.at[k].second;
    job.radius = table.window_radius();
    job.dst = m.data();
    job.given = given[k].data();
    return detail::run_window(detail::WindowOp::given, job);
  });
}
BENCHMARK(BM_WindowBound)->Apply(window_args);

//! The same bound without the rows: as many cells as the window of range(1)'s table, as one row
//! (a grid of one row under a disc wider than it), the same loop. What BM_WindowBound adds to it
//! is the cost of the window's rows (their extents, ends and masks).
static void BM_WindowBoundOneRow(benchmark::State& state) {
  if (!use_path(state)) return;
  const auto& s = setup();
  const auto cells =
      static_cast<int>(cells_of(s.tables[static_cast<std::size_t>(state.range(1))]) / kPositions);
  const Grid row{0.0, 0.0, 1.0, cells, 1};
  const DetectionTable disc{DiscSensor(DiscParameters{0.9, 2.0 * cells, 1.0})};
  std::vector<double> given(static_cast<std::size_t>(cells), 0.5), m(given.size(), 1.0);
  detail::WindowJob job;
  job.grid = &row;
  job.x = 0.5 * cells;
  job.y = 0.5;
  job.radius = disc.window_radius();
  job.dst = m.data();
  job.given = given.data();
  double sum = 0.0;
  int since = 0;
  for (auto _ : state) {
    for (int k = 0; k < kPositions; ++k) sum += detail::run_window(detail::WindowOp::given, job);
    benchmark::DoNotOptimize(sum);
    if (++since == 16) {
      std::fill(m.begin(), m.end(), 1.0);
      since = 0;
    }
  }
  per_cell(state, static_cast<std::size_t>(cells) * kPositions);
  reset_window_path();
}
BENCHMARK(BM_WindowBoundOneRow)->Apply(window_args);

// ---------------------------------------------------------------------------------------------
// The window loops.

//! The filter's and the static rollout's no-detection update (apply_no_detection).
static void BM_WindowNoDetection(benchmark::State& state) {
  const auto& s = setup();
  window_loop(state, [&](const DetectionTable& t, int k, std::vector<double>& m) {
    return t.apply_no_detection(s.grid, m, s.at[k].first, s.at[k].second);
  });
}
BENCHMARK(BM_WindowNoDetection)->Apply(window_args);

//! Candidate scoring: the mass one scan would detect (detected_mass).
static void BM_WindowDetectedMass(benchmark::State& state) {
  const auto& s = setup();
  window_loop(state, [&](const DetectionTable& t, int k, std::vector<double>& m) {
    return t.detected_mass(s.grid, m, s.at[k].first, s.at[k].second);
  });
}
BENCHMARK(BM_WindowDetectedMass)->Apply(window_args);

//! The rollout scan of a drifting target's kernel rollout (apply_no_detection_difference).
static void BM_WindowRolloutScan(benchmark::State& state) {
  const auto& s = setup();
  window_loop(state, [&](const DetectionTable& t, int k, std::vector<double>& m) {
    int rows = 0;
    const double d = t.apply_no_detection_difference(s.grid, s.other, m, s.at[k].first, s.at[k].second,
                                                     [&](int, int, int) { ++rows; });
    return d + rows;
  });
}
BENCHMARK(BM_WindowRolloutScan)->Apply(window_args);

//! Per-cell access: the likelihood of each window cell to a callback (for_each_cell_in_window).
static void BM_WindowForEachCell(benchmark::State& state) {
  const auto& s = setup();
  window_loop(state, [&](const DetectionTable& t, int k, std::vector<double>& m) {
    double sum = 0.0;
    t.for_each_cell_in_window(s.grid, s.at[k].first, s.at[k].second,
                              [&](std::size_t c, double p) { sum += m[c] * p; });
    return sum;
  });
}
BENCHMARK(BM_WindowForEachCell)->Apply(window_args);

BENCHMARK_MAIN();
