#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "castaway/core/mission.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"

using namespace castaway;

namespace {

Belief gaussian_belief(const Grid& g, double mx, double my, double sigma) {
  GaussianPrior p;
  p.mean = {mx, my};
  p.covariance = {sigma * sigma, 0.0, sigma * sigma};
  return make_prior_belief(g, p);
}

double max_difference(const Belief& a, const Belief& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.cell_mass().size(); ++k)
    d = std::max(d, std::abs(a.cell_mass()[k] - b.cell_mass()[k]));
  return d;
}

WindDrift test_drift() {
  WindDrift d;
  d.direction_mean = 0.9;
  d.direction_sd = 0.5;
  d.leeway = 0.5;
  d.max_wind_speed = 40.0;
  return d;
}

}  // namespace

TEST(Convolver, FftEqualsDirect) {
  const Grid g = Grid::centered(0.0, 0.0, 3000.0, 2500.0, 25.0);
  const DisplacementKernel k = wind_drift_kernel(test_drift(), 10.0, g.cell_size);
  ASSERT_GT(k.width() * k.height(), Convolver::kDirectLimit);
  EXPECT_FALSE(k.separable());
  EXPECT_EQ(Convolver::choose(k), ConvolutionMethod::fft);
  Belief direct = gaussian_belief(g, 800.0, -300.0, 400.0), fft = direct;  // mass runs off the east edge
  Convolver c;
  c.apply(direct, k, ConvolutionMethod::direct);
  c.apply(fft, k, ConvolutionMethod::fft);
  EXPECT_LT(max_difference(direct, fft), 1e-12);
  EXPECT_NEAR(direct.outside_mass(), fft.outside_mass(), 1e-12);
  // Again with the plan and kernel spectrum reused.
  c.apply(direct, k, ConvolutionMethod::direct);
  c.apply(fft, k, ConvolutionMethod::fft);
  EXPECT_LT(max_difference(direct, fft), 1e-12);
}

TEST(Convolver, SeparableEqualsDirect) {
  const Grid g = Grid::centered(0.0, 0.0, 2000.0, 2000.0, 20.0);
  const DisplacementKernel k =
      gaussian_displacement_kernel({4.0, 2.0}, {300.0, 0.0, 150.0}, 10.0, g.cell_size);
  ASSERT_TRUE(k.separable());
  Belief direct = gaussian_belief(g, 0.0, 0.0, 300.0), separable = direct, fft = direct;
  Convolver c;
  c.apply(direct, k, ConvolutionMethod::direct);
  c.apply(separable, k, ConvolutionMethod::separable);
  c.apply(fft, k, ConvolutionMethod::fft);
  EXPECT_LT(max_difference(direct, separable), 1e-12);
  EXPECT_LT(max_difference(direct, fft), 1e-12);
}

TEST(Convolver, ConservesMassAndAccountsForWhatLeavesTheGrid) {
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  Belief b = gaussian_belief(g, 300.0, 0.0, 150.0);
  const double outside0 = b.outside_mass();
  KernelMotion drift(std::array<double, 2>{20.0, 0.0}, std::array<double, 3>{50.0, 0.0, 50.0},
                     ConvolutionMethod::automatic, /*follow_drift=*/false);
  for (int k = 0; k < 30; ++k) drift.predict(b, k * 1.0, 1.0);
  EXPECT_NEAR(b.total_mass(), 1.0, 1e-12);
  for (double m : b.cell_mass()) ASSERT_GE(m, 0.0);
  EXPECT_GT(b.outside_mass(), outside0 + 0.2);  // the mass pushed past the east edge is kept
}

TEST(Convolver, TranslationMovesTheMeanExactly) {
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  for (bool follow : {false, true})           // mass moving over a fixed grid, or the grid moving with it
    for (double speed : {50.0, 10.0, 3.3}) {  // whole cells, and sub-cell moves
      Belief b = gaussian_belief(g, -500.0, 200.0, 200.0);
      const auto m0 = b.grid_mean();
      KernelMotion translate(std::array<double, 2>{speed, -0.5 * speed}, std::array<double, 3>{0.0, 0.0, 0.0},
                             ConvolutionMethod::automatic, follow);
      for (int k = 0; k < 20; ++k) translate.predict(b, k * 1.0, 1.0);
      const auto m1 = b.grid_mean();
      EXPECT_NEAR(m1[0] - m0[0], 20.0 * speed, 1e-6) << "speed " << speed << " follow " << follow;
      EXPECT_NEAR(m1[1] - m0[1], -10.0 * speed, 1e-6);
      EXPECT_NEAR(b.total_mass(), 1.0, 1e-12);
    }
}

TEST(Convolver, FollowingTheDriftGivesTheSameBeliefAsAFixedGrid) {
  // Whole-cell mean drift per step: both frames discretise the same motion, so the moved grid's
  // cells hold exactly the masses the fixed grid has at the same places.
  const Grid g = Grid::centered(0.0, 0.0, 3000.0, 3000.0, 25.0);
  Belief fixed = gaussian_belief(g, -300.0, 0.0, 250.0), moving = fixed;
  KernelMotion a(std::array<double, 2>{25.0, 0.0}, std::array<double, 3>{40.0, 0.0, 40.0},
                 ConvolutionMethod::automatic, false);
  KernelMotion b(std::array<double, 2>{25.0, 0.0}, std::array<double, 3>{40.0, 0.0, 40.0},
                 ConvolutionMethod::automatic, true);
  for (int k = 0; k < 12; ++k) {
    a.predict(fixed, 0.0, 1.0);
    b.predict(moving, 0.0, 1.0);
  }
  EXPECT_NEAR(moving.grid().x_min - fixed.grid().x_min, 300.0, 1e-9);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 30; i + 12 < g.nx; ++i)  // away from the trailing edge, where the moving grid drops mass
      ASSERT_NEAR(moving.mass(i, j), fixed.mass(i + 12, j), 1e-15);
}

// Sample targets from the prior, drift each with its own wind (Eq. (18)) for 20 s, and compare
// the histogram over 200 m blocks with the predicted belief (on its grid, which has moved with the
// mean drift): every block's count within 5 standard errors of N × its predicted mass.
TEST(MonteCarlo, PredictedBeliefMatchesTheHistogramOfDriftedTargets) {
  const Grid g = Grid::centered(0.0, 0.0, 3200.0, 3200.0, 25.0);
  const double sigma = 300.0, dt = 20.0;
  Belief b = gaussian_belief(g, -200.0, -100.0, sigma);
  const WindDrift d = test_drift();
  KernelMotion motion(d);
  motion.predict(b, 0.0, dt);

  std::mt19937_64 rng(1959);
  std::normal_distribution<double> nx(-200.0, sigma), ny(-100.0, sigma),
      dir(d.direction_mean, d.direction_sd);
  std::gamma_distribution<double> ga(d.speed_shape_a, 1.0), gb(d.speed_shape_b, 1.0);
  constexpr int kBlock = 8, kTrials = 200000;
  const int bx = g.nx / kBlock, by = g.ny / kBlock;
  std::vector<double> count(static_cast<std::size_t>(bx) * by, 0.0);
  for (int t = 0; t < kTrials; ++t) {
    const double x = ga(rng), y = gb(rng);
    const double v = d.leeway * d.max_wind_speed * x / (x + y), th = dir(rng);
    const double px = nx(rng) + v * dt * std::cos(th), py = ny(rng) + v * dt * std::sin(th);
    if (const auto c = b.grid().cell_of(px, py))
      count[static_cast<std::size_t>(c->j / kBlock) * bx + c->i / kBlock] += 1.0;
  }
  int checked = 0;
  for (int J = 0; J < by; ++J)
    for (int I = 0; I < bx; ++I) {
      double p = 0.0;
      for (int j = J * kBlock; j < (J + 1) * kBlock; ++j)
        for (int i = I * kBlock; i < (I + 1) * kBlock; ++i) p += b.mass(i, j);
      const double expected = kTrials * p;
      if (expected < 20.0) continue;
      ++checked;
      EXPECT_NEAR(count[static_cast<std::size_t>(J) * bx + I], expected, 5.0 * std::sqrt(expected))
          << "block " << I << ", " << J;
    }
  EXPECT_GT(checked, 50);
}

// Issue 9: a drift too fast for the grid is refused with the target named, never a crash.
TEST(KernelMotion, ExtremeDriftsAreRefusedBeforeTheMission) {
  WindDrift fast;
  fast.leeway = 1e10;  // crashed the kernel (int overflow) before it was refused
  EXPECT_THROW(KernelMotion{fast}, std::invalid_argument);
  fast = WindDrift{};
  fast.max_wind_speed = 1e15;
  EXPECT_THROW(KernelMotion{fast}, std::invalid_argument);
  // A constant drift at 1e15 m/s over a fixed grid is a finite velocity, but its kernel on 25 m
  // cells is not a kernel.
  const KernelMotion gaussian({1e15, 0.0}, {1.0, 0.0, 1.0}, ConvolutionMethod::automatic, false);
  try {
    (void)gaussian.kernel(1.0, 25.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("KernelMotion:", 0), 0u) << e.what();
  }
  // Following the drift, the same velocity only spreads the mass: the kernel is small and works.
  const KernelMotion following({1e3, 0.0}, {1.0, 0.0, 1.0}, ConvolutionMethod::automatic, true);
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  Belief b = gaussian_belief(g, 0.0, 0.0, 100.0);
  following.predict(b, 0.0, 1.0);
  EXPECT_NEAR(b.total_mass(), 1.0, 1e-12);
  EXPECT_NEAR(b.grid().x_min, g.x_min + 1e3, 1e-9);
  // An infinite diffusion is refused at construction, with the field named.
  try {
    const KernelMotion bad({0.0, 0.0}, {std::numeric_limits<double>::infinity(), 0.0, 1.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("KernelMotion.diffusion", 0), 0u) << e.what();
  }
}

TEST(Convolver, AKernelWiderThanTheGridPadsNoFurtherThanTheGrid) {
  // 600 001 columns of offsets over a grid of 40: the FFT used to pad to 600 041 columns (and a
  // few such kernels to gigabytes). Offsets beyond the grid only carry mass off it.
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 750.0, 25.0);
  constexpr int rx = 300'000, ry = 2;
  std::vector<double> w(static_cast<std::size_t>(2 * rx + 1) * (2 * ry + 1), 0.0);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int dj = -ry; dj <= ry; ++dj)
    for (int di = -60; di <= 60; ++di)
      w[static_cast<std::size_t>(dj + ry) * (2 * rx + 1) + (di + rx)] = u(rng);
  for (int dj = -ry; dj <= ry; ++dj) w[static_cast<std::size_t>(dj + ry) * (2 * rx + 1)] = 0.5;  // far west
  double total = 0.0;
  for (double v : w) total += v;
  for (double& v : w) v /= total;
  const DisplacementKernel k(rx, ry, std::move(w));
  ASSERT_FALSE(k.separable());
  Belief direct = gaussian_belief(g, 100.0, 0.0, 200.0), fft = direct;
  Convolver c;
  c.apply(direct, k, ConvolutionMethod::direct);
  c.apply(fft, k, ConvolutionMethod::fft);
  EXPECT_LT(max_difference(direct, fft), 1e-12);
  EXPECT_NEAR(direct.outside_mass(), fft.outside_mass(), 1e-12);
  EXPECT_NEAR(fft.total_mass(), 1.0, 1e-12);
  EXPECT_GT(fft.outside_mass(), 0.1);  // the far offsets and the wide ones carried mass away
}

// Issue 12: on the paper's drift (25 m cells, each one-second step moving the mass less than a
// cell about the mean drift), the belief spreads as Eq. (18) says: its covariance grows by the
// drift's per-step covariance along and across the wind, within 1 % (the issue asks for 5 %; the
// tent kernel spread it 2.2 and 3.9 times as fast, 2.1 and 4.9 at 34°).
TEST(KernelMotion, PaperDriftSpreadsTheBeliefAsEquation18Says) {
  WindDrift d;
  d.direction_mean = 0.0;  // towards the east, as the examples
  d.direction_sd = 10.0 * std::numbers::pi / 180.0;
  d.speed_shape_a = 4.0;
  d.speed_shape_b = 5.0;
  d.max_wind_speed = 60.0;
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  for (double bearing : {0.0, 0.6}) {  // along the grid's axes, and across them
    d.direction_mean = bearing;
    Belief b = gaussian_belief(g, 0.0, 0.0, 200.0);  // 10 σ from the edges: no tail is cut
    const auto before = b.grid_covariance();
    KernelMotion motion(d);
    MotionWorkspace workspace;
    constexpr int kSteps = 200;
    for (int k = 0; k < kSteps; ++k) workspace.predict(motion, b, k * 1.0, 1.0);
    const auto after = b.grid_covariance();
    const auto c = d.velocity_covariance();
    const double cs = std::cos(bearing), sn = std::sin(bearing);
    // Per-step growth along (u) and across (w) the mean drift.
    auto along = [&](const std::array<double, 3>& m) {
      return cs * cs * m[0] + 2 * cs * sn * m[1] + sn * sn * m[2];
    };
    auto across = [&](const std::array<double, 3>& m) {
      return sn * sn * m[0] - 2 * cs * sn * m[1] + cs * cs * m[2];
    };
    const double grown_along = (along(after) - along(before)) / kSteps;
    const double grown_across = (across(after) - across(before)) / kSteps;
    EXPECT_NEAR(grown_along / along(c), 1.0, 0.01) << "bearing " << bearing;
    EXPECT_NEAR(grown_across / across(c), 1.0, 0.01) << "bearing " << bearing;
    EXPECT_NEAR(b.total_mass(), 1.0, 1e-12);
  }
}

// Issue 12: the Monte Carlo truth moves targets in continuous space with the model's own
// displacement: its sample moments are Eq. (18)'s and the Gaussian's (5 standard errors, seeded).
TEST(KernelMotion, ContinuousStepsHaveTheModelsMoments) {
  std::mt19937_64 rng(2003);
  auto check = [&](const MotionModel& motion, std::array<double, 2> mean, std::array<double, 3> cov,
                   double dt) {
    constexpr int kDraws = 200000;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (int n = 0; n < kDraws; ++n) {
      SimulatedTarget target{{100.0, -50.0}};
      motion.move_target(target, 0.0, dt, rng);
      const auto p = target.position;
      const double x = p[0] - 100.0 - mean[0] * dt, y = p[1] + 50.0 - mean[1] * dt;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      syy += y * y;
    }
    const double vx = cov[0] * dt * dt, vy = cov[2] * dt * dt;
    EXPECT_NEAR(sx / kDraws, 0.0, 5.0 * std::sqrt(vx / kDraws)) << motion.name();
    EXPECT_NEAR(sy / kDraws, 0.0, 5.0 * std::sqrt(vy / kDraws)) << motion.name();
    EXPECT_NEAR(sxx / kDraws / vx, 1.0, 0.02) << motion.name();
    EXPECT_NEAR(syy / kDraws / vy, 1.0, 0.02) << motion.name();
    EXPECT_NEAR(sxy / kDraws, cov[1] * dt * dt, 0.02 * std::sqrt(vx * vy)) << motion.name();
  };
  const WindDrift d = test_drift();
  check(KernelMotion(d), d.mean_velocity(), d.velocity_covariance(), 3.0);
  // Drift with diffusion: a covariance D dt per step, so the velocity "covariance" is D / dt.
  const double dt = 4.0;
  check(KernelMotion({2.0, -1.0}, {9.0, 3.0, 4.0}), {2.0, -1.0}, {9.0 / dt, 3.0 / dt, 4.0 / dt}, dt);
  StationaryTarget still;
  SimulatedTarget target{{1.0, 2.0}};
  still.move_target(target, 0.0, 1.0, rng);
  EXPECT_EQ(target.position, (std::array<double, 2>{1.0, 2.0}));
}

// A prior hours old is aged in one convolution with the composed kernel of its whole steps: the
// same belief as step by step (far from the grid's edges, where step by step would lose mass that
// the composed kernel brings back), on the grid moved by the whole mean drift.
TEST(KernelMotion, AnOldPriorIsAgedInOneConvolution) {
  WindDrift d = test_drift();
  SearchProblem problem;
  const Grid g = Grid::centered(0.0, 0.0, 6000.0, 6000.0, 25.0);
  problem.prior = gaussian_belief(g, 0.0, 0.0, 150.0);
  problem.motion = std::make_shared<KernelMotion>(d);
  problem.options.duration = 10.0;
  problem.prior_age = 600.5;
  Belief stepwise = problem.prior;
  MotionWorkspace workspace;
  for (const auto& [t, step] : prior_age_steps(problem.prior_age, problem.options.dt))
    workspace.predict(*problem.motion, stepwise, t, step);
  const Belief aged = aged_prior(problem);
  EXPECT_NEAR(aged.grid().x_min, stepwise.grid().x_min, 1e-6);
  EXPECT_NEAR(aged.grid().y_min, stepwise.grid().y_min, 1e-6);
  EXPECT_LT(max_difference(aged, stepwise),
            1e-10);  // of cell masses up to 2e-3: the crops at 1e-12, FFT rounding
  EXPECT_NEAR(aged.total_mass(), 1.0, 1e-12);
  EXPECT_LT(aged.outside_mass(), 1e-9);
}
