#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "castaway/core/filter.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/vehicle.hpp"

using namespace castaway;

// For a fixed flown path, sample true targets from the prior and detections from the sensor's
// likelihood; the fraction detected by step k must match the filter's P_k. The model the
// samples follow is the filter's own (target at a cell centre, tabulated likelihood, mass off the
// grid never detected), so any difference is sampling noise: with N trials the standard error is
// √(P (1 − P) / N), and each check allows 4.5 standard errors (false alarm ≈ 7e-6 per check).
TEST(MonteCarlo, DetectionFrequencyMatchesCumulativePod) {
  const Grid g = Grid::centered(0.0, 0.0, 3000.0, 3000.0, 25.0);  // 99.7 % of the prior inside
  const Belief prior = make_prior_belief(g, GaussianPrior{});
  auto table = std::make_shared<DetectionTable>(RadarSensor{});
  SearchFilter filter(prior, std::make_shared<StationaryTarget>(), table);

  // A path that crosses the mode and then turns: straight, then a steady left turn.
  std::vector<Pose> path;
  Pose pose{-900.0, -900.0, std::numbers::pi / 4.0};
  std::vector<double> pod;
  for (int k = 1; k <= 120; ++k) {
    pose = advance(pose, k < 40 ? 0.0 : 0.08, 50.0, 1.0);
    path.push_back(pose);
    pod.push_back(filter.observe_no_detection(pose.x, pose.y, k).cumulative_pod);
  }

  std::vector<double> weights(prior.cell_mass());
  weights.push_back(prior.outside_mass());
  std::discrete_distribution<std::size_t> cell(weights.begin(), weights.end());
  std::mt19937_64 rng(20030101);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  constexpr int kTrials = 40000;
  std::vector<int> found_by(121, 0);
  for (int t = 0; t < kTrials; ++t) {
    const std::size_t c = cell(rng);
    if (c == g.cell_count()) continue;  // off the grid: never detected
    const double tx = g.center_x(static_cast<int>(c % g.nx)), ty = g.center_y(static_cast<int>(c / g.nx));
    for (int k = 1; k <= 120; ++k) {
      const double dx = path[k - 1].x - tx, dy = path[k - 1].y - ty;
      if (uniform(rng) < table->detection_probability_sq(dx * dx + dy * dy)) {
        ++found_by[k];
        break;
      }
    }
  }
  int cumulative = 0;
  for (int k = 1; k <= 120; ++k) {
    cumulative += found_by[k];
    if (k % 20 != 0) continue;
    const double freq = static_cast<double>(cumulative) / kTrials;
    const double se = std::sqrt(pod[k - 1] * (1.0 - pod[k - 1]) / kTrials);
    EXPECT_NEAR(freq, pod[k - 1], 4.5 * se) << "at step " << k;
  }
  EXPECT_GT(pod.back(), 0.4);  // the path is a real search, not a trivial case
}
