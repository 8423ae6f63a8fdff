#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "castaway/kernel.hpp"

using namespace castaway;

namespace {
double total(const DisplacementKernel& k) {
  double s = 0.0;
  for (double w : k.weights()) s += w;
  return s;
}
}  // namespace

TEST(WindDrift, AnalyticMomentsAgreeWithSampling) {
  WindDrift d;
  d.direction_mean = 0.7;
  d.direction_sd = 0.4;
  d.leeway = 0.05;
  std::mt19937_64 rng(18);
  std::gamma_distribution<double> ga(d.speed_shape_a, 1.0), gb(d.speed_shape_b, 1.0);
  std::normal_distribution<double> dir(d.direction_mean, d.direction_sd);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  constexpr int n = 400000;
  for (int k = 0; k < n; ++k) {
    const double x = ga(rng), y = gb(rng);
    const double v = d.leeway * d.max_wind_speed * x / (x + y);  // Beta(a, b) on [0, v_max]
    const double th = dir(rng);
    const double vx = v * std::cos(th), vy = v * std::sin(th);
    sx += vx;
    sy += vy;
    sxx += vx * vx;
    sxy += vx * vy;
    syy += vy * vy;
  }
  const auto m = d.mean_velocity();
  const auto c = d.velocity_covariance();
  EXPECT_NEAR(m[0], sx / n, 3e-3);
  EXPECT_NEAR(m[1], sy / n, 3e-3);
  EXPECT_NEAR(c[0], sxx / n - (sx / n) * (sx / n), 3e-3);
  EXPECT_NEAR(c[1], sxy / n - (sx / n) * (sy / n), 3e-3);
  EXPECT_NEAR(c[2], syy / n - (sy / n) * (sy / n), 3e-3);
  // The paper's mean wind speed a v_max / (a + b) = 26.7 m/s for a = 4, b = 5, v_max = 60.
  WindDrift paper;
  paper.direction_sd = 0.0;
  EXPECT_NEAR(paper.mean_velocity()[0], 60.0 * 4.0 / 9.0, 1e-12);
}

TEST(WindDriftKernel, MassAndMomentsMatchEquation18) {
  WindDrift d;
  d.direction_mean = 2.0;
  d.direction_sd = 0.35;
  for (double dt : {1.0, 10.0}) {
    const double h = 25.0;
    const DisplacementKernel k = wind_drift_kernel(d, dt, h);
    EXPECT_NEAR(total(k), 1.0, 1e-12);
    EXPECT_LT(k.truncated_mass(), 1e-9);
    for (double w : k.weights()) ASSERT_GE(w, 0.0);
    // The tent integral keeps the mean exactly; the variance gains at most a quarter cell² per
    // axis from spreading each displacement over its neighbouring cells.
    const auto m = d.mean_velocity();
    const auto c = d.velocity_covariance();
    const auto km = k.mean();
    const auto kc = k.covariance();
    EXPECT_NEAR(km[0] * h, m[0] * dt, 1e-6 * h) << "dt " << dt;
    EXPECT_NEAR(km[1] * h, m[1] * dt, 1e-6 * h);
    EXPECT_GE(kc[0] * h * h, c[0] * dt * dt - 1e-6 * h * h);
    EXPECT_LE(kc[0] * h * h, c[0] * dt * dt + 0.25 * h * h);
    EXPECT_GE(kc[2] * h * h, c[2] * dt * dt - 1e-6 * h * h);
    EXPECT_LE(kc[2] * h * h, c[2] * dt * dt + 0.25 * h * h);
    EXPECT_NEAR(kc[1] * h * h, c[1] * dt * dt, 0.25 * h * h);
  }
}

TEST(WindDriftKernel, SubCellMotionMovesTheMatchingFraction) {
  // A raft at 3.7 % leeway in the paper's wind moves about 1 m a second: on 100 m cells that must
  // move 1 % of the mass, not nothing.
  WindDrift d;
  d.direction_sd = 0.0;
  d.leeway = 0.037;
  d.speed_shape_a = d.speed_shape_b = 1e3;  // nearly constant speed: v_max / 2
  const DisplacementKernel k = wind_drift_kernel(d, 1.0, 100.0);
  EXPECT_NEAR(k.weight(1, 0), 0.037 * 30.0 / 100.0, 1e-4);
  EXPECT_NEAR(k.mean()[0] * 100.0, 0.037 * 30.0, 1e-6);
}

TEST(GaussianKernel, ClosedFormMomentsAndSeparability) {
  const double h = 50.0;
  const DisplacementKernel k = gaussian_displacement_kernel({3.0, -1.5}, {400.0, 0.0, 900.0}, 10.0, h);
  EXPECT_TRUE(k.separable());
  EXPECT_NEAR(total(k), 1.0, 1e-12);
  EXPECT_NEAR(k.mean()[0] * h, 30.0, 1e-9);
  EXPECT_NEAR(k.mean()[1] * h, -15.0, 1e-9);
  // Tent spreading of a Gaussian adds exactly h²/6 per axis (the variance of a tent).
  EXPECT_NEAR(k.covariance()[0] * h * h, 4000.0 + h * h / 6.0, 1e-3);
  EXPECT_NEAR(k.covariance()[2] * h * h, 9000.0 + h * h / 6.0, 1e-3);
  const DisplacementKernel tilted = gaussian_displacement_kernel({0.0, 0.0}, {400.0, 300.0, 900.0}, 10.0, h);
  EXPECT_FALSE(tilted.separable());
  EXPECT_NEAR(tilted.covariance()[1] * h * h, 3000.0, 30.0);
}

TEST(Kernels, ComposingStepsAddsMeansAndCovariances) {
  WindDrift d;
  d.direction_mean = -0.5;
  d.leeway = 0.2;
  const DisplacementKernel one = wind_drift_kernel(d, 1.0, 10.0);
  const DisplacementKernel five = repeated(one, 5);
  EXPECT_NEAR(total(five), 1.0, 1e-12);
  for (int axis : {0, 1}) EXPECT_NEAR(five.mean()[axis], 5.0 * one.mean()[axis], 1e-9);
  for (int c : {0, 1, 2}) EXPECT_NEAR(five.covariance()[c], 5.0 * one.covariance()[c], 1e-9);
  const DisplacementKernel two = compose(one, one);
  EXPECT_NEAR(two.weight(0, 0), repeated(one, 2).weight(0, 0), 1e-15);
}
