// Sampling a wind field read from NetCDF onto the cells of a grid: once per grid (each point's
// place in the source grid and its rotation), then once per time (a bilinear sum a point).
// The AROME forecast of ../shared/data (MET Norway, 2.5 km Lambert conformal grid).
#include <benchmark/benchmark.h>

#include <array>
#include <string>
#include <vector>

#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/netcdf_field.hpp"
#include "castaway/geo/utc_time.hpp"

using namespace castaway;

namespace {

const std::string kArome = CASTAWAY_SOURCE_DIR "/../shared/data/met/arome-metcoop-20160114-subset.nc";

//! n × n points 200 m apart about 61° N 4° E.
std::vector<std::array<double, 2>> points(int n) {
  std::vector<std::array<double, 2>> p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.push_back({-0.5 * n * 200.0 + 200.0 * i, -0.5 * n * 200.0 + 200.0 * j});
  return p;
}

std::unique_ptr<VectorField> arome() {
  const geo::LocalFrame frame({61.0, 4.0});
  return geo::read_netcdf_field(kArome, geo::FieldQuantity::wind, frame,
                                geo::parse_utc_time("2016-01-14T00:00:00Z"));
}

}  // namespace

static void BM_FieldSamplerBuild(benchmark::State& s) {
  const auto field = arome();
  const auto p = points(static_cast<int>(s.range(0)));
  for (auto _ : s) benchmark::DoNotOptimize(field->sampler(p));
  s.SetItemsProcessed(s.iterations() * static_cast<std::int64_t>(p.size()));
}

static void BM_FieldSamplerSample(benchmark::State& s) {
  const auto field = arome();
  const auto p = points(static_cast<int>(s.range(0)));
  const auto sampler = field->sampler(p);
  std::vector<std::array<double, 2>> out(p.size());
  double t = 0.0;
  for (auto _ : s) {
    sampler->sample(t, out);
    benchmark::DoNotOptimize(out.data());
    t = t < 7000.0 ? t + 60.0 : 0.0;
  }
  s.SetItemsProcessed(s.iterations() * static_cast<std::int64_t>(p.size()));
}

BENCHMARK(BM_FieldSamplerBuild)->Arg(100)->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FieldSamplerSample)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
