#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/field.hpp"
#include "castaway/core/leeway_drift.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/sensor.hpp"
#include "leeway_moments.hpp"

using namespace castaway;

// Named, not anonymous: the unity build merges the anonymous namespaces of several test sources.
namespace leeway_drift_test {

using leeway_moments::layer_moments;
using leeway_moments::Moments;
using leeway_moments::sample_moments;

//! The acceptance: per branch, the belief's mean within 2 % of the displacement and its
//! covariance within 5 % (the cross term within 5 % of sqrt(xx yy)).
void expect_branch_agrees(const Moments& belief, const Moments& truth, std::array<double, 2> start,
                          const char* what) {
  const double moved = std::hypot(truth.mean[0] - start[0], truth.mean[1] - start[1]);
  const double off = std::hypot(belief.mean[0] - truth.mean[0], belief.mean[1] - truth.mean[1]);
  EXPECT_LT(off, 0.02 * moved) << what << ": mean off by " << off << " m of a " << moved << " m drift";
  const auto& b = belief.covariance;
  const auto& t = truth.covariance;
  EXPECT_NEAR(b[0] / t[0], 1.0, 0.05) << what << ": xx " << b[0] << " vs " << t[0];
  EXPECT_NEAR(b[2] / t[2], 1.0, 0.05) << what << ": yy " << b[2] << " vs " << t[2];
  EXPECT_NEAR(b[1], t[1], 0.05 * std::sqrt(t[0] * t[2])) << what << ": xy " << b[1] << " vs " << t[1];
}

TEST(SellingDecomposition, RebuildsEveryCovarianceWithNonNegativeWeights) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi), log_ratio(-4.0, 4.0);
  for (int n = 0; n < 2000; ++n) {
    const double a = angle(rng), ratio = std::exp(log_ratio(rng));
    const double l1 = 3.0, l2 = std::max(3.0 * ratio, 0.0);
    const double c = std::cos(a), s = std::sin(a);
    std::array<double, 3> cov{l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c};
    const LatticeSpread d = selling_decomposition(cov);
    std::array<double, 3> back{0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(d.weight[k], 0.0);
      const auto [ex, ey] = d.direction[k];
      back[0] += d.weight[k] * ex * ex;
      back[1] += d.weight[k] * ex * ey;
      back[2] += d.weight[k] * ey * ey;
    }
    const double trace = cov[0] + cov[2];
    // Exact unless the narrow axis is below 1 % of the trace, which is then raised to it.
    const double widened = std::min(l1, l2) < 0.01 * trace ? 0.011 * trace : 1e-12 * trace;
    EXPECT_NEAR(back[0], cov[0], widened) << n;
    EXPECT_NEAR(back[1], cov[1], widened) << n;
    EXPECT_NEAR(back[2], cov[2], widened) << n;
  }
}

//! Predicts a point datum at the origin through `hours` of the model, interval by interval, and
//! drifts `objects` simulated objects alongside in steps of the same length.
struct Drifted {
  Belief belief;
  std::vector<SimulatedTarget> targets;
};

Drifted drift_both(const LeewayDrift& model, const Grid& g, double hours, int objects, std::uint64_t seed) {
  Belief b(g);
  const auto cell = g.cell_of(0.0, 0.0);
  b.cell_mass()[g.index(cell->i, cell->j)] = 1.0;
  const std::array<double, 2> start{g.center_x(cell->i), g.center_y(cell->j)};
  const double step = model.parameters().prediction_interval;
  const int steps = static_cast<int>(std::lround(hours * 3600.0 / step));
  MotionWorkspace workspace;
  for (int k = 0; k < steps; ++k) workspace.predict(model, b, k * step, step);
  std::mt19937_64 rng(seed);
  std::vector<SimulatedTarget> targets(static_cast<std::size_t>(objects));
  for (auto& t : targets) {
    t.position = start;
    model.start_target(t, rng);
    for (int k = 0; k < steps; ++k) model.move_target(t, k * step, step, rng);
  }
  return {std::move(b), std::move(targets)};
}

// Issue 12: a 4–14 person deep-ballast raft in a steady 10 m/s wind for 24 h. Against 100 000
// simulated objects with the same coefficients (their errors kept for life, jibing at 4 % an hour),
// each branch of the belief keeps its mean within 2 % of the drift and its covariance within 5 %.
TEST(LeewayDrift, EachBranchKeepsTheMomentsOfTheObjectsInASteadyWind) {
  LeewayDriftParameters p;
  p.leeway.object_class = "LIFE-RAFT-DB-11";
  // Cells of 300 m and the drift moved every 10 min: a 24 h old datum spreads over tens of
  // kilometres. (The grid's own spread, a quarter of a cell² per axis at most per interval, is paid
  // only in the first hours, while the objects' errors have spread them less than that.)
  p.prediction_interval = 600.0;
  // A wind from the south-south-west (towards 20° east of north): the branches' axes lie across the
  // grid's.
  const double towards = (90.0 - 20.0) * std::numbers::pi / 180.0;
  auto wind = std::make_shared<ConstantField>(
      std::array<double, 2>{10.0 * std::cos(towards), 10.0 * std::sin(towards)});
  auto current = std::make_shared<ConstantField>(std::array<double, 2>{0.10, -0.05});
  const LeewayDrift model(p, wind, current);
  const Grid g = Grid::centered(18000.0, 23000.0, 64000.0, 64000.0, 300.0);
  const Drifted d = drift_both(model, g, 24.0, 100000, 12);
  EXPECT_NEAR(d.belief.total_mass(), 1.0, 1e-12);
  EXPECT_LT(d.belief.outside_mass(), 1e-6);
  const auto cell = g.cell_of(0.0, 0.0);
  const std::array<double, 2> start{g.center_x(cell->i), g.center_y(cell->j)};
  for (int layer : {LeewayDrift::kRight, LeewayDrift::kLeft}) {
    const Moments belief = layer_moments(d.belief, layer);
    const Moments truth = sample_moments(d.targets, layer);
    // Jibing at 4 % an hour leaves each branch half the objects.
    EXPECT_NEAR(belief.weight, truth.weight / 100000.0, 0.01);
    expect_branch_agrees(belief, truth, start, layer == LeewayDrift::kRight ? "right" : "left");
  }
}

// Issue 12: mass drifting ashore strands at the coast and stays searchable. A westerly of 10 m/s
// drives the raft onto a straight coast 3 km east of its datum: the belief's stranded layer holds
// what the simulated objects that reached the coast hold (within 0.02), it lies in the sea cells
// along the coast, no mass is ever on land, and none is lost.
TEST(LeewayDrift, MassDrivenAshoreStrandsAtTheCoastAsTheObjectsDo) {
  LeewayDriftParameters p;
  p.leeway.object_class = "LIFE-RAFT-DB-11";
  auto wind = std::make_shared<ConstantField>(std::array<double, 2>{10.0, 0.0});
  constexpr double kCoast = 3000.0;
  auto land = std::make_shared<const Area>(std::vector<Polygon>{
      Polygon{{{kCoast, -40000.0}, {60000.0, -40000.0}, {60000.0, 40000.0}, {kCoast, 40000.0}}, {}}});
  const LeewayDrift model(p, wind, nullptr, land);
  const Grid g = Grid::centered(0.0, 0.0, 16000.0, 16000.0, 100.0);  // cell edges at multiples of 100 m
  Belief b(g);
  const auto cell = g.cell_of(50.0, 50.0);
  b.cell_mass()[g.index(cell->i, cell->j)] = 1.0;
  std::mt19937_64 rng(2);
  std::vector<SimulatedTarget> targets(20000);
  for (auto& t : targets) {
    t.position = {g.center_x(cell->i), g.center_y(cell->j)};
    model.start_target(t, rng);
  }
  const std::vector<std::uint8_t> on_land = land->cell_mask(g);
  MotionWorkspace workspace;
  const double step = p.prediction_interval;
  int checked = 0;
  for (int k = 0; k < 12 * 3600 / static_cast<int>(step); ++k) {
    workspace.predict(model, b, k * step, step);
    for (auto& t : targets)
      for (int s = 0; s < 5; ++s) model.move_target(t, k * step + s * step / 5, step / 5, rng);
    if ((k + 1) % 12 != 0) continue;  // each hour
    ++checked;
    double stranded_objects = 0.0;
    for (const auto& t : targets) stranded_objects += t.layer == LeewayDrift::kStranded ? 1.0 : 0.0;
    stranded_objects /= static_cast<double>(targets.size());
    const std::vector<double> stranded = b.layer_mass(LeewayDrift::kStranded);
    double held = 0.0, on_land_mass = 0.0, x = 0.0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t c = g.index(i, j);
        held += stranded[c];
        x += stranded[c] * g.center_x(i);
        if (on_land[c]) on_land_mass += b.cell_mass()[c];
      }
    EXPECT_NEAR(b.total_mass(), 1.0, 1e-12);
    EXPECT_EQ(on_land_mass, 0.0);
    EXPECT_NEAR(held, stranded_objects, 0.02) << "after " << (k + 1) * step / 3600.0 << " h";
    // At the coast: the last sea cells, within the spread's reach of the shore line.
    if (held > 0.01) {
      EXPECT_GT(x / held, kCoast - 500.0);
    }
  }
  EXPECT_EQ(checked, 12);
  // Twelve hours of a 0.33 m/s drift towards a coast 3 km away: nearly everything is ashore.
  const std::vector<double> stranded = b.layer_mass(LeewayDrift::kStranded);
  EXPECT_GT(std::accumulate(stranded.begin(), stranded.end(), 0.0), 0.9);
}

// Issue 12: a distress window. The raft sat at its datum until it began to drift at a time uniform
// in the window's 3 h of a 6 h old datum: the aged prior keeps its branches (half each, none
// stranded at sea), each branch's mean where the objects' is, and its spread theirs within 5 % (the
// belief counts the leeway errors from the window's midpoint, the objects' mean start; the objects
// each from their own).
TEST(LeewayDrift, AWindowedStartKeepsTheBranchesAndTheObjectsMeans) {
  constexpr double kAge = 6.0 * 3600.0, kWindow = 3.0 * 3600.0;
  LeewayDriftParameters p;
  p.leeway.object_class = "LIFE-RAFT-DB-11";
  p.prediction_interval = 600.0;
  p.drift_start = -kAge;
  p.error_start = -kAge + 0.5 * kWindow;
  auto wind = std::make_shared<ConstantField>(std::array<double, 2>{10.0, 0.0});
  auto model = std::make_shared<const LeewayDrift>(p, wind);
  const Grid g = Grid::centered(5000.0, 0.0, 30000.0, 30000.0, 300.0);
  SearchProblem problem;
  problem.prior = Belief(g);
  const auto cell = g.cell_of(0.0, 0.0);
  problem.prior.cell_mass()[g.index(cell->i, cell->j)] = 1.0;
  problem.motion = model;
  problem.options.dt = 600.0;
  problem.options.duration = 600.0;
  problem.prior_age = kAge;
  problem.distress_window = kWindow;
  const Belief aged = aged_prior(problem);
  ASSERT_EQ(aged.layer_count(), LeewayDrift::kLayers);
  EXPECT_NEAR(aged.total_mass(), 1.0, 1e-12);
  const std::vector<double> stranded = aged.layer_mass(LeewayDrift::kStranded);
  EXPECT_LT(std::accumulate(stranded.begin(), stranded.end(), 0.0), 1e-12);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<SimulatedTarget> targets(40000);
  const std::array<double, 2> start{g.center_x(cell->i), g.center_y(cell->j)};
  const auto steps = prior_age_steps(kAge, problem.options.dt);
  for (auto& t : targets) {
    t.position = start;
    model->start_target(t, rng);
    const double begins = -kAge + kWindow * uniform(rng);
    for (const auto& [time, step] : steps) {
      if (time + step <= begins) continue;
      if (time < begins) {
        model->move_target(t, begins, time + step - begins, rng);
      } else {
        model->move_target(t, time, step, rng);
      }
    }
  }
  for (int layer : {LeewayDrift::kRight, LeewayDrift::kLeft}) {
    const Moments belief = layer_moments(aged, layer);
    const Moments truth = sample_moments(targets, layer);
    EXPECT_NEAR(belief.weight, truth.weight / 40000.0, 0.02);
    const double moved = std::hypot(truth.mean[0] - start[0], truth.mean[1] - start[1]);
    const double off = std::hypot(belief.mean[0] - truth.mean[0], belief.mean[1] - truth.mean[1]);
    EXPECT_LT(off, 0.03 * moved) << "mean off by " << off << " m of a " << moved << " m drift";
    // An object adrift for a has error variance a² C: on average (ā² + W² / 12) C, 21 h² C here; the
    // belief, counting from the mean start, ā² C = 20.25 h² C (measured: along the drift 1.5 % and
    // 1.8 % over the objects', across 2.7 % and 4.3 %; counting from the window's start it was 30 %).
    EXPECT_NEAR(belief.covariance[0] / truth.covariance[0], 1.0, 0.05);
    EXPECT_NEAR(belief.covariance[2] / truth.covariance[2], 1.0, 0.06);
  }
}

}  // namespace leeway_drift_test

namespace castaway {
namespace {

// The filter's prediction between a leeway model's intervals is the belief itself (no copy of it
// and its layers), and filtering with predictions made for the planner gives, to the bit, what
// predicting each step directly gives.
TEST(LeewayDrift, TheFilterPredictsTheBeliefItselfBetweenIntervals) {
  LeewayDriftParameters p;
  p.leeway.object_class = "LIFE-RAFT-DB-11";
  p.prediction_interval = 60.0;  // midpoints at 30 s, 90 s, ...
  auto wind = std::make_shared<ConstantField>(std::array<double, 2>{6.0, 8.0});
  auto model = std::make_shared<LeewayDrift>(p, wind, nullptr);
  const Grid g = Grid::centered(0.0, 0.0, 6000.0, 6000.0, 100.0);
  GaussianPrior prior;
  prior.covariance = {600.0 * 600.0, 0.0, 600.0 * 600.0};
  const Belief start = make_prior_belief(g, prior);
  std::shared_ptr<const DetectionTable> table = std::make_shared<DetectionTable>(RadarSensor{});
  SearchFilter with_predictions(start, model, table);
  SearchFilter direct(start, model, table);
  int identities = 0;
  for (int k = 1; k <= 100; ++k) {
    const Belief& predicted = with_predictions.prediction(1.0);
    if (&predicted == &with_predictions.belief()) ++identities;
    with_predictions.predict(1.0);
    direct.predict(1.0);
    const double x = -1500.0 + 20.0 * k;
    (void)with_predictions.observe_no_detection(x, 0.0, k);
    (void)direct.observe_no_detection(x, 0.0, k);
  }
  EXPECT_EQ(identities, 98);  // every scan but those holding the midpoints at 30 s and 90 s
  EXPECT_EQ(with_predictions.belief().cell_mass(), direct.belief().cell_mass());
  for (int layer = 0; layer < direct.belief().layer_count(); ++layer) {
    const auto a = with_predictions.belief().layer_shares(layer);
    const auto b = direct.belief().layer_shares(layer);
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << layer;
  }
  EXPECT_EQ(with_predictions.cumulative_pod(), direct.cumulative_pod());
}

}  // namespace
}  // namespace castaway
