// Google Benchmark programs for prediction (never run by the tests).
// Run: build/bench/castaway_prediction_bench  (docs/performance.md records the figures)
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"

using namespace castaway;

namespace {

//! The paper's drift (a = 4, b = 5, v_max = 60 m/s, leeway 1) towards the east, σθ = 10°,
//! relative to the frame that follows its mean: the per-step kernel of the drifting examples.
DisplacementKernel paper_step_kernel(double cell_size, bool follow) {
  WindDrift d;
  d.direction_sd = 10.0 * std::numbers::pi / 180.0;
  return wind_drift_kernel(d, 1.0, cell_size, kKernelTruncation,
                           follow ? d.mean_velocity() : std::array<double, 2>{});
}

Belief belief_on(int n) {
  const Grid g = Grid::centered(0.0, 0.0, 25.0 * n, 25.0 * n, 25.0);
  return make_prior_belief(g, GaussianPrior{{0.0, 0.0}, {std::pow(6.0 * n, 2), 0.0, std::pow(6.0 * n, 2)}});
}

void run(benchmark::State& state, ConvolutionMethod method, const DisplacementKernel& k) {
  Belief b = belief_on(static_cast<int>(state.range(0)));
  const Belief start = b;
  Convolver c;
  for (auto _ : state) {
    c.apply(b, k, method);
    benchmark::DoNotOptimize(b.cell_mass().data());
    state.PauseTiming();
    b = start;
    state.ResumeTiming();
  }
  state.counters["kernel_cells"] = k.width() * k.height();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(b.grid().cell_count()));
}

}  // namespace

// The moving-frame step kernel (5 × 5 on 25 m cells): what every drifting prediction uses.
static void BM_PredictFollowingDirect(benchmark::State& s) {
  run(s, ConvolutionMethod::direct, paper_step_kernel(25.0, true));
}
static void BM_PredictFollowingFft(benchmark::State& s) {
  run(s, ConvolutionMethod::fft, paper_step_kernel(25.0, true));
}
// The same drift over a fixed grid: the kernel carries the mean motion too (3 × 3 larger).
static void BM_PredictFixedDirect(benchmark::State& s) {
  run(s, ConvolutionMethod::direct, paper_step_kernel(25.0, false));
}
static void BM_PredictFixedFft(benchmark::State& s) {
  run(s, ConvolutionMethod::fft, paper_step_kernel(25.0, false));
}
// Ten steps at once (the kernel convolved with itself ten times): a large kernel, FFT territory.
static void BM_PredictTenStepsDirect(benchmark::State& s) {
  run(s, ConvolutionMethod::direct, repeated(paper_step_kernel(25.0, false), 10));
}
static void BM_PredictTenStepsFft(benchmark::State& s) {
  run(s, ConvolutionMethod::fft, repeated(paper_step_kernel(25.0, false), 10));
}

BENCHMARK(BM_PredictFollowingDirect)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PredictFollowingFft)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PredictFixedDirect)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PredictFixedFft)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PredictTenStepsDirect)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PredictTenStepsFft)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);

// Building one step's kernel (once per mission and cell size): the paper's drift on 25 m cells
// following its mean (the tent deposit, then the tilt to the exact moments since issue 12), on
// 10 m cells, and a drift with diffusion (separable, tilted axis by axis).
static void BM_KernelPaperDrift(benchmark::State& s) {
  for (auto _ : s) benchmark::DoNotOptimize(paper_step_kernel(static_cast<double>(s.range(0)), true));
}
static void BM_KernelDriftDiffusion(benchmark::State& s) {
  for (auto _ : s)
    benchmark::DoNotOptimize(gaussian_displacement_kernel({0.5, 0.2}, {0.05, 0.0, 0.02}, 1.0, 10.0));
}
BENCHMARK(BM_KernelPaperDrift)->Arg(25)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KernelDriftDiffusion)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
