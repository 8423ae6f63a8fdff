// Issue 12: the leeway drift on the AROME-MetCoOp forecast, against a continuous Monte Carlo.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "castaway/core/field.hpp"
#include "castaway/core/leeway_drift.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/netcdf_field.hpp"
#include "castaway/geo/utc_time.hpp"
#include "leeway_moments.hpp"

using namespace castaway;

// Named, not anonymous: the unity build merges the anonymous namespaces of several test sources.
namespace leeway_fields_test {

const std::string kArome = CASTAWAY_SOURCE_DIR "/../shared/data/met/arome-metcoop-20160114-subset.nc";

using leeway_moments::layer_moments;
using leeway_moments::Moments;
using leeway_moments::sample_moments;

// A 4–14 person deep-ballast raft at 61° N, 4° E from 00:00 UTC on 14 January 2016, on the AROME
// 10 m wind (which turns and changes over the area and the two hours) plus a current of 0.2 m/s
// towards the north-east. 100 000 simulated objects move each minute through the file's own
// bilinear wind at their own positions with their own persistent errors; each branch of the belief
// (cells of 50 m, the drift moved every 5 min) keeps its mean within 2 % of the drift and its
// covariance within 5 %, from the 1 NM position error of the example. From a point, where
// the spread is the leeway's alone, the mean holds as well, and the covariance along the wind
// (north-south here); across it the belief spreads 14 % (right) and 20 % (left) wider than the
// objects: the wind turns from 9° west to 12° east of north over the two hours, and the objects'
// error displacements, kept from the old direction, partly cancel (the cloud narrows), which a
// density spread by a diffusion cannot do (docs/model.md, "Leeway drift on the grid"). That case is
// held to 25 %, and the gap is measured, not hidden.
TEST(LeewayDrift, EachBranchKeepsTheMomentsOfTheObjectsOnTheAromeForecast) {
  const geo::LocalFrame frame({61.0, 4.0});
  const std::shared_ptr<const VectorField> wind = geo::read_netcdf_field(
      kArome, geo::FieldQuantity::wind, frame, geo::parse_utc_time("2016-01-14T00:00:00Z"));
  const double c = 0.2 / std::numbers::sqrt2;
  const auto current = std::make_shared<ConstantField>(std::array<double, 2>{c, c});
  LeewayDriftParameters p;
  p.leeway.object_class = "LIFE-RAFT-DB-11";
  const LeewayDrift model(p, wind, current);
  constexpr double kHours = 2.0;
  constexpr int kObjects = 100000;
  const double sigma = 1852.0 / 1.1774;  // IAMSAR: a probable error of 1 NM
  for (const double error : {0.0, sigma}) {
    SCOPED_TRACE(error == 0.0 ? "from a point" : "from a 1 NM position error");
    // The truth first: the grid is then centred on where the objects went.
    std::mt19937_64 rng(error == 0.0 ? 14 : 15);
    std::normal_distribution<double> normal;
    std::vector<SimulatedTarget> targets(kObjects);
    const double step = 60.0;
    for (auto& t : targets) {
      t.position = {error * normal(rng), error * normal(rng)};
      model.start_target(t, rng);
      for (int k = 0; k < static_cast<int>(kHours * 3600.0 / step); ++k)
        model.move_target(t, k * step, step, rng);
    }
    const Moments all_r = sample_moments(targets, LeewayDrift::kRight);
    const double half = 8.0 * std::sqrt(std::max(all_r.covariance[0], all_r.covariance[2])) + 1500.0;
    const Grid g =
        Grid::centered(0.5 * all_r.mean[0], 0.5 * all_r.mean[1], std::abs(all_r.mean[0]) + 2 * half,
                       std::abs(all_r.mean[1]) + 2 * half, 50.0);
    GaussianPrior prior;
    prior.covariance = {error * error, 0.0, error * error};
    Belief b = error == 0.0 ? Belief(g) : make_prior_belief(g, prior);
    if (error == 0.0) {
      const auto cell = g.cell_of(0.0, 0.0);
      b.cell_mass()[g.index(cell->i, cell->j)] = 1.0;
    }
    MotionWorkspace workspace;
    const double interval = p.prediction_interval;
    for (int k = 0; k < static_cast<int>(kHours * 3600.0 / interval); ++k)
      workspace.predict(model, b, k * interval, interval);
    EXPECT_NEAR(b.total_mass(), 1.0, 1e-12);
    EXPECT_LT(b.outside_mass(), 1e-6);
    for (int layer : {LeewayDrift::kRight, LeewayDrift::kLeft}) {
      SCOPED_TRACE(layer == LeewayDrift::kRight ? "right branch" : "left branch");
      const Moments belief = layer_moments(b, layer), truth = sample_moments(targets, layer);
      const double moved = std::hypot(truth.mean[0], truth.mean[1]);
      const double off = std::hypot(belief.mean[0] - truth.mean[0], belief.mean[1] - truth.mean[1]);
      EXPECT_GT(moved, 2000.0);  // the raft drifts kilometres in two hours
      EXPECT_LT(off, 0.02 * moved) << "mean off by " << off << " m of a " << moved << " m drift";
      const auto& bc = belief.covariance;
      const auto& tc = truth.covariance;
      EXPECT_NEAR(bc[0] / tc[0], 1.0, error == 0.0 ? 0.25 : 0.05) << bc[0] << " vs " << tc[0];
      EXPECT_NEAR(bc[2] / tc[2], 1.0, 0.05) << bc[2] << " vs " << tc[2];
      EXPECT_NEAR(bc[1], tc[1], 0.05 * std::sqrt(tc[0] * tc[2])) << bc[1] << " vs " << tc[1];
    }
  }
}

}  // namespace leeway_fields_test
