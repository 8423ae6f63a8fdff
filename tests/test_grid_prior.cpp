#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "castaway/core/prior.hpp"

using namespace castaway;

TEST(Grid, GeometryAndLookup) {
  const Grid g = Grid::centered(100.0, -50.0, 4000.0, 2000.0, 25.0);
  EXPECT_EQ(g.nx, 160);
  EXPECT_EQ(g.ny, 80);
  EXPECT_DOUBLE_EQ(g.x_min, 100.0 - 2000.0);
  EXPECT_DOUBLE_EQ(g.center_x(0), g.x_min + 12.5);
  const auto c = g.cell_of(g.x_min + 30.0, g.y_min + 60.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->i, 1);
  EXPECT_EQ(c->j, 2);
  EXPECT_FALSE(g.cell_of(g.x_max(), 0.0).has_value());
  EXPECT_FALSE(g.cell_of(0.0, g.y_min - 1.0).has_value());
}

TEST(Grid, ValidateNamesTheField) {
  Grid g;
  g.cell_size = -1.0;
  try {
    g.validate();
    FAIL() << "negative cell size accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Grid.cell_size"), std::string::npos);
  }
  g = Grid{};
  g.nx = 0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
}

TEST(Prior, GaussianCellIntegralsAreExact) {
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  const Belief b = make_prior_belief(g, GaussianPrior{});
  // Mass on a ±2000 m square of a σ = 500 m Gaussian: erf(2000 / (500 √2))².
  const double inside = std::pow(std::erf(2000.0 / (500.0 * std::numbers::sqrt2)), 2);
  EXPECT_NEAR(b.grid_mass(), inside, 1e-12);
  EXPECT_NEAR(b.outside_mass(), 1.0 - inside, 1e-12);
  EXPECT_NEAR(b.total_mass(), 1.0, 1e-12);
  EXPECT_GE(b.grid_mass(), 0.999);  // the paper's default grid holds ≥ 99.9 % of the prior
  // One cell, by hand: the cell [0, 25) × [0, 25).
  const double fx = 0.5 * (std::erf(25.0 / (500.0 * std::numbers::sqrt2)));
  EXPECT_NEAR(b.mass(80, 80), fx * fx, 1e-15);
  const auto mean = b.grid_mean();
  EXPECT_NEAR(mean[0], 0.0, 1e-9);
  EXPECT_NEAR(mean[1], 0.0, 1e-9);
  for (double m : b.cell_mass()) ASSERT_GE(m, 0.0);
}

TEST(Prior, CorrelatedGaussianKeepsItsCovariance) {
  const Grid g = Grid::centered(200.0, -100.0, 6000.0, 6000.0, 25.0);
  GaussianPrior p;
  p.mean = {200.0, -100.0};
  p.covariance = {400.0 * 400.0, 0.6 * 400.0 * 300.0, 300.0 * 300.0};
  const Belief b = make_prior_belief(g, p);
  EXPECT_NEAR(b.total_mass(), 1.0, 1e-9);
  const auto mean = b.grid_mean();
  EXPECT_NEAR(mean[0], 200.0, 1e-3);
  EXPECT_NEAR(mean[1], -100.0, 1e-3);
  const auto cov = b.grid_covariance();
  // Cell-centre moments of cell integrals: Sheppard's correction h²/12 on the variances.
  const double sheppard = 25.0 * 25.0 / 12.0;
  EXPECT_NEAR(cov[0], p.covariance[0] + sheppard, 0.5);
  EXPECT_NEAR(cov[1], p.covariance[1], 0.5);
  EXPECT_NEAR(cov[2], p.covariance[2] + sheppard, 0.5);
}

TEST(Prior, MixtureIsTheWeightedSumOfItsComponents) {
  const Grid g = Grid::centered(0.0, 0.0, 3000.0, 3000.0, 50.0);
  GaussianPrior a, c;
  a.mean = {-500.0, 0.0};
  a.covariance = {200.0 * 200.0, 0.0, 300.0 * 300.0};
  c.mean = {600.0, 400.0};
  c.covariance = {250.0 * 250.0, 0.0, 250.0 * 250.0};
  const Belief ba = make_prior_belief(g, a), bc = make_prior_belief(g, c);
  const Belief mix = make_prior_belief(g, GaussianMixturePrior{{{3.0, a}, {1.0, c}}});
  for (std::size_t k = 0; k < g.cell_count(); ++k)
    ASSERT_NEAR(mix.cell_mass()[k], 0.75 * ba.cell_mass()[k] + 0.25 * bc.cell_mass()[k], 1e-15);
  EXPECT_NEAR(mix.total_mass(), 1.0, 1e-12);
}

TEST(Prior, RectangleIsExactAndCountsWhatFallsOffTheGrid) {
  const Grid g{0.0, 0.0, 10.0, 10, 10};  // 100 m × 100 m
  const Belief inside = make_prior_belief(g, RectanglePrior{{20.0, 20.0}, {60.0, 40.0}});
  EXPECT_NEAR(inside.mass(2, 2), 1.0 / 8.0, 1e-15);
  EXPECT_NEAR(inside.mass(5, 3), 1.0 / 8.0, 1e-15);
  EXPECT_DOUBLE_EQ(inside.mass(6, 2), 0.0);
  EXPECT_NEAR(inside.outside_mass(), 0.0, 1e-15);
  // Half of [50, 150) × [0, 100) lies east of the grid; a partially covered cell gets its share.
  const Belief half = make_prior_belief(g, RectanglePrior{{50.0, 0.0}, {150.0, 100.0}});
  EXPECT_NEAR(half.outside_mass(), 0.5, 1e-12);
  const Belief part = make_prior_belief(g, RectanglePrior{{15.0, 0.0}, {25.0, 10.0}});
  EXPECT_NEAR(part.mass(1, 0), 0.5, 1e-12);
  EXPECT_NEAR(part.mass(2, 0), 0.5, 1e-12);
}

TEST(Prior, PolygonOverlapAreas) {
  const std::vector<std::array<double, 2>> tri{{0.0, 0.0}, {10.0, 0.0}, {0.0, 10.0}};
  EXPECT_NEAR(polygon_area(tri), 50.0, 1e-12);
  EXPECT_NEAR(polygon_rectangle_overlap(tri, 0.0, 0.0, 5.0, 5.0), 25.0, 1e-12);
  EXPECT_NEAR(polygon_rectangle_overlap(tri, 5.0, 5.0, 10.0, 10.0), 0.0, 1e-12);
  EXPECT_NEAR(polygon_rectangle_overlap(tri, -5.0, -5.0, 20.0, 20.0), 50.0, 1e-12);
  // A non-convex (L-shaped) polygon, clockwise.
  const std::vector<std::array<double, 2>> ell{{0, 0}, {0, 20}, {10, 20}, {10, 10}, {20, 10}, {20, 0}};
  EXPECT_NEAR(std::abs(polygon_area(ell)), 300.0, 1e-12);
  EXPECT_NEAR(polygon_rectangle_overlap(ell, 10.0, 10.0, 20.0, 20.0), 0.0, 1e-12);
  EXPECT_NEAR(polygon_rectangle_overlap(ell, 5.0, 5.0, 15.0, 15.0), 75.0, 1e-12);
}

TEST(Prior, PolygonPriorIntegratesToOne) {
  const Grid g = Grid::centered(0.0, 0.0, 2000.0, 2000.0, 20.0);
  const Belief b = make_prior_belief(g, PolygonPrior{{{-700, -300}, {800, -500}, {300, 600}, {-200, 200}}});
  EXPECT_NEAR(b.grid_mass(), 1.0, 1e-12);
  for (double m : b.cell_mass()) ASSERT_GE(m, 0.0);
  const Belief sq = make_prior_belief(g, PolygonPrior{{{-100, -100}, {100, -100}, {100, 100}, {-100, 100}}});
  const Belief rect = make_prior_belief(g, RectanglePrior{{-100, -100}, {100, 100}});
  for (std::size_t k = 0; k < g.cell_count(); ++k) ASSERT_NEAR(sq.cell_mass()[k], rect.cell_mass()[k], 1e-15);
}

TEST(Prior, NoMassOnTheGridIsAnError) {
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  GaussianPrior far;
  far.mean = {50000.0, 0.0};
  far.covariance = {100.0, 0.0, 100.0};
  EXPECT_THROW((void)make_prior_belief(g, far), std::invalid_argument);
  EXPECT_THROW((void)make_prior_belief(g, RectanglePrior{{5000, 5000}, {6000, 6000}}), std::invalid_argument);
}

TEST(Belief, CoarsenedSumsEachBlockAndKeepsTheCorner) {
  // 5 × 3 cells into blocks of 2: the last column and row are partial blocks, summed whole.
  Grid g;
  g.x_min = -100.0;
  g.y_min = 40.0;
  g.cell_size = 10.0;
  g.nx = 5;
  g.ny = 3;
  std::vector<double> m(g.cell_count());
  std::iota(m.begin(), m.end(), 1.0);  // row-major 1 … 15
  const Belief fine(g, m, 0.25);
  const Belief coarse = fine.coarsened(2);
  EXPECT_EQ(coarse.grid().nx, 3);
  EXPECT_EQ(coarse.grid().ny, 2);
  EXPECT_EQ(coarse.grid().cell_size, 20.0);
  EXPECT_EQ(coarse.grid().x_min, -100.0);
  EXPECT_EQ(coarse.grid().y_min, 40.0);
  EXPECT_EQ(coarse.mass(0, 0), 1.0 + 2.0 + 6.0 + 7.0);
  EXPECT_EQ(coarse.mass(2, 0), 5.0 + 10.0);
  EXPECT_EQ(coarse.mass(1, 1), 13.0 + 14.0);
  EXPECT_EQ(coarse.mass(2, 1), 15.0);
  EXPECT_EQ(coarse.outside_mass(), 0.25);
  EXPECT_DOUBLE_EQ(coarse.total_mass(), fine.total_mass());
  EXPECT_EQ(fine.coarsened(1).cell_mass(), fine.cell_mass());
  EXPECT_THROW((void)fine.coarsened(0), std::invalid_argument);
}

TEST(Belief, CoarsenedGaussianKeepsItsMeanAndAddsABlockOfVariance) {
  // Summing into cells of side c moves each fine cell's mass to its block centre: the mean stays
  // and the variance changes by at most the block's own spread (c² / 12 per axis, in expectation).
  const Grid g = Grid::centered(130.0, -70.0, 6000.0, 6000.0, 25.0);  // no truncation
  const Belief fine = make_prior_belief(g, GaussianPrior{});
  const Belief coarse = fine.coarsened(4);
  const auto mf = fine.grid_mean(), mc = coarse.grid_mean();
  EXPECT_NEAR(mc[0], mf[0], 0.01);
  EXPECT_NEAR(mc[1], mf[1], 0.01);
  const auto cf = fine.grid_covariance(), cc = coarse.grid_covariance();
  const double block = 100.0 * 100.0 / 12.0 - 25.0 * 25.0 / 12.0;
  EXPECT_NEAR(cc[0] - cf[0], block, 0.05 * block);
  EXPECT_NEAR(cc[2] - cf[2], block, 0.05 * block);
}

// Issue 9: extremes that cannot crash or lie.

TEST(Grid, ValidateKeepsEachValueInItsPhysicalRange) {
  auto key = [](const Grid& g) {
    try {
      g.validate();
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      return what.substr(0, what.find(':'));
    }
    return std::string();
  };
  Grid g;
  EXPECT_EQ(key(g), "");
  g.cell_size = 1e-3;
  EXPECT_EQ(key(g), "Grid.cell_size");
  g.cell_size = 1e6;
  EXPECT_EQ(key(g), "Grid.cell_size");
  g = Grid{};
  g.x_min = 1e8;
  EXPECT_EQ(key(g), "Grid.x_min");
  g = Grid{};
  g.y_min = -std::numeric_limits<double>::max();
  EXPECT_EQ(key(g), "Grid.y_min");
  g = Grid{};
  g.nx = g.ny = 20000;  // 4e8 cells
  EXPECT_EQ(key(g), "Grid");
  g.nx = 5001;  // just above 10^8 cells
  EXPECT_EQ(key(g), "Grid");
  g.nx = 5000;  // 10^8 cells: the limit itself
  EXPECT_EQ(key(g), "");
}

TEST(Grid, CenteredCountsItsCellsBeforeConvertingThem) {
  try {
    (void)Grid::centered(0.0, 0.0, 1e300, 1000.0, 25.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("Grid.width:", 0), 0u) << e.what();
  }
  EXPECT_THROW((void)Grid::centered(0.0, 0.0, 1000.0, std::nan(""), 25.0), std::invalid_argument);
  // No cell size: no cells, and validate() names the cell size, not the columns.
  const Grid none = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 0.0);
  try {
    none.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("Grid.cell_size:", 0), 0u) << e.what();
  }
}

TEST(Prior, APolygonFarLargerThanTheGridCoversAllOfIt) {
  // A uniform prior 2·10^11 m wide: its extent in cells overflows an int, which used to leave the
  // grid without mass ("no mass on the grid"). Each cell holds its share of the area.
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  const RectanglePrior wide{{-1e11, -600.0}, {1e11, 600.0}};
  const Belief b = make_prior_belief(g, wide);
  const double share = g.cell_area() / (2e11 * 1200.0);
  for (double m : b.cell_mass()) ASSERT_NEAR(m, share, 1e-9 * share);
  EXPECT_NEAR(b.outside_mass(), 1.0 - share * static_cast<double>(g.cell_count()), 1e-12);
}

// Issue 12: IAMSAR's datum line, a track between waypoints with a cross-track error.

namespace {

double phi(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }
//! ∫ Φ(z) dz = z Φ(z) + φ(z).
double integral_of_phi(double z) {
  return z * phi(z) + std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
}

//! Mass of a uniform segment [a, b] smoothed by N(0, sd²) in [x0, x1], divided by nothing: the
//! along-track factor of an axis-aligned segment's cell mass (erf differences, integrated).
double smoothed_segment_mass(double x0, double x1, double a, double b, double sd) {
  const auto integral = [&](double c) {
    return sd * (integral_of_phi((x1 - c) / sd) - integral_of_phi((x0 - c) / sd));
  };
  return (integral(a) - integral(b)) / (b - a);
}

//! The closed form of a segment along x from (a, y) to (b, y), a < b, on grid g: erf products.
std::vector<double> along_x_masses(const Grid& g, double a, double b, double y, double sd_across,
                                   double sd_along) {
  std::vector<double> out(g.cell_count());
  for (int j = 0; j < g.ny; ++j) {
    const double y0 = g.y_min + j * g.cell_size;
    const double fy = phi((y0 + g.cell_size - y) / sd_across) - phi((y0 - y) / sd_across);
    for (int i = 0; i < g.nx; ++i) {
      const double x0 = g.x_min + i * g.cell_size;
      out[g.index(i, j)] = smoothed_segment_mass(x0, x0 + g.cell_size, a, b, sd_along) * fy;
    }
  }
  return out;
}

}  // namespace

TEST(LinePrior, AnAxisAlignedSegmentMatchesTheErfProductsInEveryCell) {
  // The segment runs off the east edge: what falls outside is the outside mass. Cells of σ/10, σ,
  // 2 σ and 20 σ; an isotropic error and a longer one along the track.
  for (const double sd : {100.0, 10.0}) {
    for (const double cell : {sd / 10.0, sd, 200.0}) {
      for (const std::optional<double> along : {std::optional<double>{}, std::optional<double>{2.5 * sd}}) {
        const Grid g{-1000.0, -600.0, cell, static_cast<int>(2000.0 / cell), static_cast<int>(1200.0 / cell)};
        LinePrior p;
        p.waypoints = {{-300.0, 37.0}, {1200.0, 37.0}};
        p.cross_track_sd = sd;
        p.along_track_sd = along;
        const Belief b = make_prior_belief(g, p);
        const auto expected = along_x_masses(g, -300.0, 1200.0, 37.0, sd, p.along_sd());
        double worst = 0.0;
        for (std::size_t k = 0; k < g.cell_count(); ++k)
          worst = std::max(worst, std::abs(b.cell_mass()[k] - expected[k]));
        EXPECT_LT(worst, 1e-9) << "sd " << sd << ", cell " << cell;
        const double on_grid = smoothed_segment_mass(g.x_min, g.x_max(), -300.0, 1200.0, p.along_sd()) *
                               (phi((g.y_max() - 37.0) / sd) - phi((g.y_min - 37.0) / sd));
        EXPECT_NEAR(b.grid_mass(), on_grid, 1e-9);
        EXPECT_NEAR(b.outside_mass(), 1.0 - on_grid, 1e-9);
        // The 200 m of 1500 m east of the grid, when the east end's rounding (σa) is short of it.
        if (!along) {
          EXPECT_NEAR(on_grid, 1300.0 / 1500.0, 0.01);
        }
        for (double m : b.cell_mass()) ASSERT_GE(m, 0.0);
      }
    }
  }
}

TEST(LinePrior, ASegmentAlongYEitherWayIsTheTransposeOfOneAlongX) {
  const Grid g = Grid::centered(0.0, 0.0, 2000.0, 2000.0, 20.0);
  LinePrior east{{{-400.0, 60.0}, {500.0, 60.0}}, 80.0, 120.0};
  LinePrior south{{{60.0, 500.0}, {60.0, -400.0}}, 80.0, 120.0};
  const Belief be = make_prior_belief(g, east), bs = make_prior_belief(g, south);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) ASSERT_NEAR(bs.mass(j, i), be.mass(i, j), 1e-12);
}

TEST(LinePrior, AnObliqueSegmentHasTheMeanAndCovarianceOfTheClosedForm) {
  // A uniform segment of length L has variance L²/12 along it; the error adds σa² along and σc²
  // across. Cell-centre moments add Sheppard's h²/12 to each variance; cells of σ/10.
  const double sd = 100.0, cell = 10.0;
  const std::array<double, 2> a{-400.0, -300.0}, c{500.0, 450.0};
  const double length = std::hypot(c[0] - a[0], c[1] - a[1]);
  const std::array<double, 2> d{(c[0] - a[0]) / length, (c[1] - a[1]) / length};
  const Grid g = Grid::centered(50.0, 75.0, 3200.0, 3000.0, cell);  // 9 σ clear of the track
  for (const double along : {sd, 1.5 * sd}) {
    const LinePrior p{{a, c}, sd, along};
    const Belief b = make_prior_belief(g, p);
    EXPECT_NEAR(b.grid_mass(), 1.0, 1e-9);
    const auto mean = b.grid_mean();
    EXPECT_NEAR(mean[0], 50.0, 1e-6);
    EXPECT_NEAR(mean[1], 75.0, 1e-6);
    const auto pm = prior_mean(p);
    EXPECT_NEAR(pm[0], 50.0, 1e-12);
    EXPECT_NEAR(pm[1], 75.0, 1e-12);
    const double var_along = length * length / 12.0 + along * along, var_across = sd * sd;
    const double sheppard = cell * cell / 12.0;
    const std::array<double, 3> expected{
        var_along * d[0] * d[0] + var_across * d[1] * d[1] + sheppard,
        (var_along - var_across) * d[0] * d[1],
        var_along * d[1] * d[1] + var_across * d[0] * d[0] + sheppard,
    };
    const auto cov = b.grid_covariance();
    // Sheppard's correction is exact to far below the cell's own h²/12 for a density this smooth.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(cov[k], expected[k], 0.01 * sheppard) << k;
  }
}

TEST(LinePrior, CellsFarLargerOrSmallerThanTheErrorGiveTheSameMassesOnTheSameCells) {
  // The quadrature on cells of 5 σ against cells of σ/2 summed ten by ten: the same integrals,
  // computed on panels of different shapes, agree to well within 1e-6 of the mass.
  const double sd = 20.0;
  LinePrior p{{{-330.0, -210.0}, {170.0, 260.0}, {390.0, -120.0}}, sd, 35.0};
  const Grid fine{-600.0, -500.0, 0.5 * sd, 120, 100};
  const Grid coarse{-600.0, -500.0, 5.0 * sd, 12, 10};
  const Belief bf = make_prior_belief(fine, p).coarsened(10), bc = make_prior_belief(coarse, p);
  for (std::size_t k = 0; k < coarse.cell_count(); ++k)
    ASSERT_NEAR(bf.cell_mass()[k], bc.cell_mass()[k], 1e-9);
  EXPECT_NEAR(bc.grid_mass(), 1.0, 1e-9);
}

TEST(LinePrior, EachSegmentCarriesItsShareOfTheTracksLength) {
  const Grid g = Grid::centered(0.0, 0.0, 2000.0, 2000.0, 10.0);
  const double sd = 20.0;
  const LinePrior track{{{-600.0, 0.0}, {0.0, 0.0}, {0.0, 300.0}}, sd, std::nullopt};
  const Belief b = make_prior_belief(g, track);
  const Belief first = make_prior_belief(g, LinePrior{{{-600.0, 0.0}, {0.0, 0.0}}, sd, std::nullopt});
  const Belief second = make_prior_belief(g, LinePrior{{{0.0, 0.0}, {0.0, 300.0}}, sd, std::nullopt});
  for (std::size_t k = 0; k < g.cell_count(); ++k)
    ASSERT_NEAR(b.cell_mass()[k], (600.0 * first.cell_mass()[k] + 300.0 * second.cell_mass()[k]) / 900.0,
                1e-15);
  // Away from the corner each part of the track holds its length over 900 m: 500 m of the first
  // segment west of x = −100 m, 200 m of the second north of y = 100 m (5 σ from the other one;
  // the rounding at the far ends keeps the mass within the part).
  double west = 0.0, north = 0.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (g.center_x(i) < -100.0) west += b.mass(i, j);
      if (g.center_y(j) > 100.0) north += b.mass(i, j);
    }
  EXPECT_NEAR(west, 500.0 / 900.0, 1e-6);
  EXPECT_NEAR(north, 200.0 / 900.0, 1e-6);
  const auto mean = prior_mean(track);
  EXPECT_NEAR(mean[0], 600.0 / 900.0 * -300.0, 1e-12);
  EXPECT_NEAR(mean[1], 300.0 / 900.0 * 150.0, 1e-12);
}

TEST(LinePrior, ValidateNamesTheField) {
  auto field = [](const LinePrior& p) {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      return what.substr(0, what.find(':'));
    }
    return std::string();
  };
  LinePrior p{{{0.0, 0.0}, {100.0, 0.0}}, 50.0, std::nullopt};
  EXPECT_EQ(field(p), "");
  EXPECT_EQ(p.along_sd(), 50.0);
  p.waypoints = {{0.0, 0.0}};
  EXPECT_EQ(field(p), "LinePrior.waypoints");
  p.waypoints = {{0.0, 0.0}, {100.0, 0.0}, {100.0, 0.0}};
  EXPECT_EQ(field(p), "LinePrior.waypoints");
  p.waypoints = {{0.0, 0.0}, {std::nan(""), 0.0}};
  EXPECT_EQ(field(p), "LinePrior.waypoints");
  p.waypoints = {{-1e308, 0.0}, {1e308, 0.0}};
  EXPECT_EQ(field(p), "LinePrior.waypoints");
  p.waypoints = {{0.0, 0.0}, {100.0, 0.0}};
  p.cross_track_sd = 0.0;
  EXPECT_EQ(field(p), "LinePrior.cross_track_sd");
  p.cross_track_sd = 50.0;
  p.along_track_sd = -1.0;
  EXPECT_EQ(field(p), "LinePrior.along_track_sd");
  p.along_track_sd = 2e7;
  EXPECT_EQ(field(p), "LinePrior.along_track_sd");
  EXPECT_THROW((void)make_prior_belief(Grid{}, p), std::invalid_argument);
}
