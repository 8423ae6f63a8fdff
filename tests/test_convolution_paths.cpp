// The direct and separable convolutions on each code path this CPU supports (generic, AVX2,
// AVX-512): every cell the bits of the plain sum over the kernel's offsets, the noted grid mass the
// bits of the plain sum over the cells, the same on every path.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "castaway/core/convolution.hpp"
#include "castaway/core/kernel.hpp"

using namespace castaway;

namespace {

//! Restores the path chosen at start when a test ends.
struct ConvolutionPathGuard {
  ConvolutionPathGuard() = default;
  ConvolutionPathGuard(const ConvolutionPathGuard&) = delete;
  ConvolutionPathGuard& operator=(const ConvolutionPathGuard&) = delete;
  ~ConvolutionPathGuard() { reset_convolution_path(); }
};

std::uint64_t bits_of(double v) { return std::bit_cast<std::uint64_t>(v); }

//! Masses drawn at random on nx × ny cells of 25 m (some zero), an outside mass beside them.
Belief random_belief(int nx, int ny, std::uint64_t seed) {
  Belief b(Grid{0.0, 0.0, 25.0, nx, ny});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double& m : b.cell_mass()) m = u(rng) < 0.1 ? 0.0 : u(rng) * 1e-3;
  b.set_outside_mass(0.125);
  return b;
}

//! The plain sum over the kernel's offsets, dj then di, each weight times `scale`, sources off the
//! grid skipped: the bits every path must give each cell.
std::vector<double> plain_sum(const Belief& b, const DisplacementKernel& k, double scale) {
  const Grid& g = b.grid();
  std::vector<double> out(b.cell_mass().size());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      double a = 0.0;
      for (int dj = -k.radius_y(); dj <= k.radius_y(); ++dj)
        for (int di = -k.radius_x(); di <= k.radius_x(); ++di) {
          const int si = i - di, sj = j - dj;
          if (k.weight(di, dj) != 0.0 && si >= 0 && si < g.nx && sj >= 0 && sj < g.ny)
            a += k.weight(di, dj) * scale * b.cell_mass()[g.index(si, sj)];
        }
      out[g.index(i, j)] = a;
    }
  return out;
}

//! The grid mass as every path sums it: cell after cell in the grid's order (std::accumulate's
//! bits, which the convolution noted before its paths).
double serial_sum(const std::vector<double>& m) {
  double total = 0.0;
  for (double v : m) total += v;
  return total;
}

WindDrift paper_drift_east() {
  WindDrift d;
  d.direction_sd = 10.0 * std::numbers::pi / 180.0;
  return d;
}

WindDrift slanted_drift() {
  WindDrift d;
  d.direction_mean = 0.9;
  d.direction_sd = 0.5;
  d.leeway = 0.5;
  d.max_wind_speed = 40.0;
  return d;
}

}  // namespace

TEST(ConvolutionPaths, GenericIsAlwaysThereAndTheChoiceSticks) {
  ConvolutionPathGuard guard;
  const auto paths = supported_convolution_paths();
  ASSERT_FALSE(paths.empty());
  EXPECT_EQ(paths.front(), ConvolutionPath::generic);
  for (ConvolutionPath p : paths) {
    ASSERT_TRUE(set_convolution_path(p));
    EXPECT_EQ(convolution_path(), p) << to_string(p);
  }
  std::cout << "[          ] convolution paths on this CPU:";
  for (ConvolutionPath p : paths) std::cout << ' ' << to_string(p);
  std::cout << '\n';
}

TEST(ConvolutionPaths, EveryPathGivesThePlainSumsBits) {
  ConvolutionPathGuard guard;
  const std::vector<DisplacementKernel> kernels = {
      wind_drift_kernel(paper_drift_east(), 1.0, 25.0, kKernelTruncation, paper_drift_east().mean_velocity()),
      wind_drift_kernel(slanted_drift(), 1.0, 25.0),
      // Zero weights inside the box, a tall and narrow box, one wider than some grids below.
      DisplacementKernel(1, 3, {0.0, 0.1, 0.0, 0.05, 0.1, 0.0, 0.0, 0.2, 0.1, 0.05, 0.05,
                                0.0, 0.1, 0.0, 0.05, 0.0, 0.1, 0.0, 0.0, 0.1, 0.0}),
      gaussian_displacement_kernel({3.0, -2.0}, {30.0, 0.0, 10.0}, 1.0, 5.0),
  };
  // Widths below, at and beyond a block (64 cells) and its partial tails; heights down to a row.
  const std::vector<std::pair<int, int>> sizes = {{1, 1},  {3, 7},   {8, 2},  {63, 5},
                                                  {64, 9}, {67, 11}, {130, 4}};
  for (std::size_t n = 0; n < kernels.size(); ++n) {
    const DisplacementKernel& k = kernels[n];
    for (const auto& [nx, ny] : sizes) {
      const Belief start = random_belief(nx, ny, 17 * n + static_cast<std::uint64_t>(nx * ny));
      const double scale = 1.0 / 0.7;
      const std::vector<double> plain = plain_sum(start, k, scale);
      std::vector<double> first;
      double first_outside = 0.0;
      for (ConvolutionPath p : supported_convolution_paths()) {
        ASSERT_TRUE(set_convolution_path(p));
        Belief out = start;
        Convolver c;
        c.apply(out, k, ConvolutionMethod::direct, scale);
        const Belief& b = out;  // read only: keeps the noted grid mass
        const std::string where = to_string(p) + " kernel " + std::to_string(n) + " on " +
                                  std::to_string(nx) + " x " + std::to_string(ny);
        for (std::size_t i = 0; i < plain.size(); ++i)
          ASSERT_EQ(bits_of(b.cell_mass()[i]), bits_of(plain[i])) << where << " cell " << i;
        ASSERT_EQ(bits_of(b.grid_mass()), bits_of(serial_sum(plain))) << where;
        // The mass that left the grid is counted outside: nothing lost, nothing made.
        EXPECT_NEAR(b.total_mass(), scale * start.total_mass(), 1e-14 * scale * start.total_mass()) << where;
        if (first.empty()) {
          first = b.cell_mass();
          first_outside = b.outside_mass();
        }
        ASSERT_EQ(bits_of(b.outside_mass()), bits_of(first_outside)) << where;
      }
    }
  }
}

TEST(ConvolutionPaths, SeparablePassesGiveTheSameBitsOnEveryPath) {
  ConvolutionPathGuard guard;
  const DisplacementKernel k = gaussian_displacement_kernel({3.0, -2.0}, {30.0, 0.0, 10.0}, 1.0, 5.0);
  ASSERT_TRUE(k.separable());
  const Belief start = random_belief(100, 37, 5);
  std::vector<double> first;
  double first_grid = 0.0;
  for (ConvolutionPath p : supported_convolution_paths()) {
    ASSERT_TRUE(set_convolution_path(p));
    Belief out = start;
    Convolver c;
    c.apply(out, k, ConvolutionMethod::separable, 2.0);
    const Belief& b = out;  // read only: keeps the noted grid mass
    if (first.empty()) {
      first = b.cell_mass();
      first_grid = b.grid_mass();
    }
    ASSERT_EQ(bits_of(b.grid_mass()), bits_of(first_grid)) << to_string(p);
    for (std::size_t i = 0; i < first.size(); ++i)
      ASSERT_EQ(bits_of(b.cell_mass()[i]), bits_of(first[i])) << to_string(p) << " cell " << i;
    // The noted mass is the cells' plain sum.
    ASSERT_EQ(bits_of(b.grid_mass()), bits_of(serial_sum(b.cell_mass()))) << to_string(p);
  }
}
