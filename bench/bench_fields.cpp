// Sampling a wind field read from NetCDF onto the cells of a grid: once per grid (each point's
// place in the source grid and its rotation), then once per time (a bilinear sum a point).
// The AROME forecast of ../shared/data (MET Norway, 2.5 km Lambert conformal grid).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "castaway/core/leeway_drift.hpp"
#include "castaway/core/prior.hpp"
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

namespace {

//! A wind that turns and strengthens over the area and the hours (10 m/s ± 3 m/s, its direction
//! ±30° over 50 km and 6 h): a field that varies over the grid and in time, as a forecast does.
class TurningWind final : public castaway::VectorField {
 public:
  [[nodiscard]] std::array<double, 2> value(double x, double y, double t) const override {
    const double speed = 10.0 + 3.0 * std::sin(x / 20e3) * std::cos(t / 20e3);
    const double towards = 1.2 + 0.5 * std::sin(y / 25e3 + t / 30e3);
    return {speed * std::cos(towards), speed * std::sin(towards)};
  }
  [[nodiscard]] bool covers(double, double, double) const override { return true; }
  [[nodiscard]] std::array<double, 2> time_coverage() const override {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  [[nodiscard]] std::string description() const override { return "turning wind"; }
};

// Issue 12: predicting a square area of side state.range(0) km at 50 m cells (50 km: 1 M cells)
// through state.range(1) hours of the turning wind plus a current, the life raft's leeway in two
// branches, from a Gaussian datum of 8 km (the mass reaches every cell).
void BM_LeewayDriftPrediction(benchmark::State& state) {
  const double side = 1000.0 * static_cast<double>(state.range(0));
  const double hours = static_cast<double>(state.range(1));
  castaway::LeewayDriftParameters p;
  p.leeway.object_class = "LIFE-RAFT-DB-11";
  const castaway::LeewayDrift model(
      p, std::make_shared<TurningWind>(),
      std::make_shared<castaway::ConstantField>(std::array<double, 2>{0.1, 0.1}));
  const castaway::Grid g = castaway::Grid::centered(0.0, 0.0, side, side, 50.0);
  castaway::GaussianPrior prior;
  prior.covariance = {0.1 * side * side / 4.0, 0.0, 0.1 * side * side / 4.0};
  const castaway::Belief start = castaway::make_prior_belief(g, prior);
  for (auto _ : state) {
    castaway::Belief b = start;
    castaway::MotionWorkspace workspace;
    const double step = p.prediction_interval;
    for (int k = 0; k < static_cast<int>(hours * 3600.0 / step); ++k)
      workspace.predict(model, b, k * step, step);
    benchmark::DoNotOptimize(b.cell_mass().data());
  }
  state.counters["cells"] = static_cast<double>(g.cell_count());
}
BENCHMARK(BM_LeewayDriftPrediction)
    ->Args({10, 1})
    ->Args({10, 6})
    ->Args({50, 1})
    ->Args({50, 6})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
