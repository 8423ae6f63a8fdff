#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "castaway/core/kernel.hpp"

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
    // The tent integral keeps the mean exactly, and the tilt of its weights gives back the
    // displacement's covariance, without the up to a quarter cell² per axis that spreading each
    // displacement over its neighbouring cells adds.
    const auto m = d.mean_velocity();
    const auto c = d.velocity_covariance();
    const auto km = k.mean();
    const auto kc = k.covariance();
    EXPECT_NEAR(km[0] * h, m[0] * dt, 1e-6 * h) << "dt " << dt;
    EXPECT_NEAR(km[1] * h, m[1] * dt, 1e-6 * h);
    // On a fixed grid a spread narrower than the sub-cell part of the mean move cannot be held by
    // non-negative weights (at least frac(m)(1 − frac(m)) cells² per axis): the kernel comes within
    // 1 % of that bound.
    for (int e : {0, 2}) {
      const double f = km[e / 2] - std::floor(km[e / 2]);
      const double least = f * (1.0 - f) * h * h;
      EXPECT_GE(kc[e] * h * h, c[e] * dt * dt * (1.0 - 1e-7)) << "dt " << dt << ", " << e;
      EXPECT_LE(kc[e] * h * h, std::max(c[e] * dt * dt * (1.0 + 1e-7), 1.011 * least))
          << "dt " << dt << ", " << e;
    }
    // Following the mean drift (as the filter's grid does), the covariance is the displacement's.
    const DisplacementKernel following = wind_drift_kernel(d, dt, h, kKernelTruncation, m);
    for (int e : {0, 1, 2})
      EXPECT_NEAR(following.covariance()[e] * h * h, c[e] * dt * dt, 1e-7 * (c[0] + c[2]) * dt * dt) << e;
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

// Issue 12: a spread narrower than a cell (a raft's leeway, the paper's drift on 25 m cells) keeps
// its variance exactly, along and across the drift, in any direction; where no non-negative kernel
// can hold it (a spread below the sub-cell part of the mean move) the kernel comes as close as the
// cells allow, never below the displacement's variance and never with a negative weight.
TEST(WindDriftKernel, SubCellSpreadKeepsItsVarianceInEveryDirection) {
  WindDrift d;  // the paper's wind, the examples' 10° spread
  d.direction_sd = 10.0 * std::numbers::pi / 180.0;
  d.speed_shape_a = 4.0;
  d.speed_shape_b = 5.0;
  d.max_wind_speed = 60.0;
  for (int bearing = 0; bearing < 360; bearing += 15) {
    d.direction_mean = bearing * std::numbers::pi / 180.0;
    const double h = 25.0;
    const DisplacementKernel k = wind_drift_kernel(d, 1.0, h, kKernelTruncation, d.mean_velocity());
    const auto c = d.velocity_covariance();
    const auto kc = k.covariance();
    for (int e : {0, 1, 2}) EXPECT_NEAR(kc[e] * h * h, c[e], 1e-7 * (c[0] + c[2])) << bearing << "° " << e;
    EXPECT_NEAR(k.mean()[0], 0.0, 1e-9);
    EXPECT_NEAR(k.mean()[1], 0.0, 1e-9);
    for (double w : k.weights()) ASSERT_GE(w, 0.0);
  }
  // 0.4 cell a second with almost no spread: the least variance of non-negative weights with that
  // mean is 0.4 × 0.6 cell².
  WindDrift steady;
  steady.direction_sd = 0.0;
  steady.speed_shape_a = steady.speed_shape_b = 1e3;
  steady.max_wind_speed = 20.0;  // 10 m/s, on 25 m cells: 0.4 cell
  const DisplacementKernel k = wind_drift_kernel(steady, 1.0, 25.0);
  EXPECT_NEAR(k.mean()[0], 0.4, 1e-9);
  EXPECT_GE(k.covariance()[0], steady.velocity_covariance()[0] / 625.0);
  EXPECT_NEAR(k.covariance()[0], 0.24, 0.011 * 0.24);
  for (double w : k.weights()) ASSERT_GE(w, 0.0);
}

TEST(GaussianKernel, ClosedFormMomentsAndSeparability) {
  const double h = 50.0;
  const DisplacementKernel k = gaussian_displacement_kernel({3.0, -1.5}, {400.0, 0.0, 900.0}, 10.0, h);
  EXPECT_TRUE(k.separable());
  EXPECT_NEAR(total(k), 1.0, 1e-12);
  EXPECT_NEAR(k.mean()[0] * h, 30.0, 1e-9);
  EXPECT_NEAR(k.mean()[1] * h, -15.0, 1e-9);
  // Tent spreading of a Gaussian adds h²/6 per axis (the variance of a tent); the kernel takes it
  // back and keeps the displacement's covariance, and stays separable.
  EXPECT_NEAR(k.covariance()[0] * h * h, 4000.0, 1e-3);
  EXPECT_NEAR(k.covariance()[2] * h * h, 9000.0, 1e-3);
  const DisplacementKernel tilted = gaussian_displacement_kernel({0.0, 0.0}, {400.0, 300.0, 900.0}, 10.0, h);
  EXPECT_FALSE(tilted.separable());
  EXPECT_NEAR(tilted.covariance()[0] * h * h, 4000.0, 1e-3);
  EXPECT_NEAR(tilted.covariance()[1] * h * h, 3000.0, 1e-3);
  EXPECT_NEAR(tilted.covariance()[2] * h * h, 9000.0, 1e-3);
  for (double w : tilted.weights()) ASSERT_GE(w, 0.0);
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

// Issue 9: extremes that cannot crash or lie.

TEST(WindDrift, ValidateRefusesWhatIsNotPhysical) {
  auto message = [](const WindDrift& d) {
    try {
      d.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(WindDrift{}), "");
  WindDrift d;
  d.max_wind_speed = 1e15;
  EXPECT_EQ(message(d), "WindDrift.max_wind_speed: must be in (0, 150] m/s (got 1e+15)");
  d = WindDrift{};
  d.leeway = 1e10;
  EXPECT_EQ(message(d).rfind("WindDrift.leeway: must be in (0, 2]", 0), 0u) << message(d);
  d = WindDrift{};
  d.direction_sd = 4.0;  // beyond π
  EXPECT_EQ(message(d).rfind("WindDrift.direction_sd:", 0), 0u) << message(d);
  d = WindDrift{};
  d.speed_shape_a = 0.5;  // an infinite density at calm
  EXPECT_EQ(message(d).rfind("WindDrift.speed_shape_a:", 0), 0u) << message(d);
  d = WindDrift{};
  d.speed_shape_b = 1001.0;
  EXPECT_EQ(message(d).rfind("WindDrift.speed_shape_b:", 0), 0u) << message(d);
  d = WindDrift{};
  d.leeway = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(d).find("finite"), std::string::npos) << message(d);
}

TEST(WindDriftKernel, MassAndMeanHoldOverTheWholeRangeOfSpeedShapes) {
  // The kernel's mean must be the model's, a v_max E[θ] a / (a + b), for every shape the limits
  // allow: from a uniform speed (1, 1) to a nearly constant one (1000, 1000), skewed either way,
  // over a sub-cell step (the fewest speed panels) and one of several cells.
  for (const double a : {1.0, 1.1, 2.0, 4.0, 30.0, 999.0, 1000.0})
    for (const double b : {1.0, 1.5, 5.0, 100.0, 1000.0})
      for (const double leeway : {0.037, 1.0}) {
        WindDrift d;
        d.direction_mean = 0.3;
        d.direction_sd = 0.2;
        d.speed_shape_a = a;
        d.speed_shape_b = b;
        d.leeway = leeway;
        const double h = 25.0, dt = 2.0;
        const DisplacementKernel k = wind_drift_kernel(d, dt, h);
        EXPECT_NEAR(total(k), 1.0, 1e-12);
        EXPECT_LT(k.truncated_mass(), 1e-9);
        const auto m = d.mean_velocity();
        const double speed = std::hypot(m[0], m[1]) * dt / h;  // [cells]
        const auto km = k.mean();
        EXPECT_NEAR(km[0], m[0] * dt / h, 1e-3 * speed) << "a " << a << ", b " << b << ", leeway " << leeway;
        EXPECT_NEAR(km[1], m[1] * dt / h, 1e-3 * speed) << "a " << a << ", b " << b << ", leeway " << leeway;
      }
}

TEST(WindDriftKernel, AKernelBeyondItsCapIsRefusedNotOverflowed) {
  // Within every limit of the model, a wind of 150 m/s at leeway 2 crosses 10^8 cells of 1 cm in
  // an hour: the kernel is refused before anything is allocated (it used to overflow an int).
  WindDrift d;
  d.max_wind_speed = WindDrift::kMaxWindSpeed;
  d.leeway = WindDrift::kMaxLeeway;
  try {
    (void)wind_drift_kernel(d, 3600.0, 0.01);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("KernelMotion: the displacement kernel", 0), 0u) << e.what();
  }
  // A frame velocity that moves the kernel far off its centre is counted too.
  EXPECT_THROW((void)wind_drift_kernel(WindDrift{}, 1.0, 25.0, kKernelTruncation, {1e12, 0.0}),
               std::invalid_argument);
}

TEST(GaussianKernel, AKernelBeyondItsCapOrWithoutMassIsRefused) {
  EXPECT_THROW((void)gaussian_displacement_kernel({1e15, 0.0}, {1.0, 0.0, 1.0}, 1.0, 25.0),
               std::invalid_argument);
  EXPECT_THROW((void)gaussian_displacement_kernel({0.0, 0.0}, {1e300, 0.0, 1e300}, 1.0, 25.0),
               std::invalid_argument);
  EXPECT_THROW((void)gaussian_displacement_kernel({0.0, 0.0}, {1e300, 1e-300, 1e300}, 1.0, 25.0),
               std::invalid_argument);
  try {
    (void)gaussian_displacement_kernel({0.0, 0.0}, {std::numeric_limits<double>::infinity(), 0.0, 1.0}, 1.0,
                                       25.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("KernelMotion.diffusion", 0), 0u) << e.what();
  }
  // Both products of the determinant overflow: still positive definite, and refused only for size.
  EXPECT_NO_THROW(validate_diffusion({1e200, 1e199, 1e200}));
  EXPECT_THROW(validate_diffusion({1e200, 2e200, 1e200}), std::invalid_argument);
}

TEST(DisplacementKernel, RefusesAKernelThatMovesNoMassOrIsTooLarge) {
  EXPECT_THROW(DisplacementKernel(0, 0, {0.0}), std::invalid_argument);
  EXPECT_THROW(DisplacementKernel(0, 0, {std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
  EXPECT_THROW(DisplacementKernel(0, 0, {std::numeric_limits<double>::infinity()}), std::invalid_argument);
  EXPECT_THROW(DisplacementKernel(1, 0, {0.5, -0.5, 1.0}), std::invalid_argument);
  // Radii whose box overflows an int are refused before the weights are even looked at.
  EXPECT_THROW(DisplacementKernel(std::numeric_limits<int>::max(), 0, {1.0}), std::invalid_argument);
  EXPECT_THROW(DisplacementKernel(1 << 20, 1 << 20, {1.0}), std::invalid_argument);
  EXPECT_NO_THROW(DisplacementKernel(1, 0, {0.25, 0.5, 0.25}));
  // Composing past the cap is refused before the result is allocated.
  const DisplacementKernel wide(1 << 20, 0, std::vector<double>((2u << 20) + 1, 1.0));
  const DisplacementKernel tall(0, 1, {0.25, 0.5, 0.25});
  EXPECT_THROW((void)compose(wide, tall), std::invalid_argument);
}
