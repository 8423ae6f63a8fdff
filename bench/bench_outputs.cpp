// The geographic outputs of one snapshot on grids of 10^4 to 10^6 cells (a bimodal drifted belief):
// the 50/90/95 % regions (one sort, three outlines), the NetCDF map of one frame, the overlay image.
#include <benchmark/benchmark.h>

#include "castaway/core/prior.hpp"
#include "castaway/core/regions.hpp"
#include "castaway/report/geo_outputs.hpp"
#include "castaway/report/netcdf_map.hpp"
#include "castaway/report/overlay.hpp"

using namespace castaway;

namespace {

//! n × n cells of 50 m with two Gaussian modes, as a drifted leeway belief has.
Belief bimodal(int n) {
  const double half = 25.0 * n;
  const Grid grid = Grid::centered(0.0, 0.0, 2.0 * half, 2.0 * half, 50.0);
  GaussianMixturePrior prior;
  const double sd = 0.12 * half;
  prior.components = {{1.0, {{-0.2 * half, 0.1 * half}, {sd * sd, 0.2 * sd * sd, sd * sd}}},
                      {0.8, {{0.25 * half, -0.1 * half}, {sd * sd, 0.0, 1.5 * sd * sd}}}};
  return make_prior_belief(grid, prior);
}

void BM_ProbabilityRegions(benchmark::State& state) {
  const Belief belief = bimodal(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(probability_regions(belief, kRegionLevels));
  state.counters["cells"] = static_cast<double>(belief.grid().cell_count());
}
BENCHMARK(BM_ProbabilityRegions)->Arg(100)->Arg(400)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_ProbabilityMapNetcdfFrame(benchmark::State& state) {
  const BeliefSnapshot frame{600.0, 600, bimodal(static_cast<int>(state.range(0)))};
  const geo::LocalFrame local(geo::GeoPoint{61.0, 4.0});
  for (auto _ : state)
    benchmark::DoNotOptimize(probability_map_netcdf(std::span(&frame, 1), local, std::nullopt));
}
BENCHMARK(BM_ProbabilityMapNetcdfFrame)->Arg(100)->Arg(400)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_ProbabilityOverlay(benchmark::State& state) {
  const Belief belief = bimodal(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(probability_overlay_png(belief));
}
BENCHMARK(BM_ProbabilityOverlay)->Arg(100)->Arg(400)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
