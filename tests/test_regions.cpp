#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "castaway/core/prior.hpp"
#include "castaway/core/regions.hpp"

namespace castaway {
namespace {

double signed_area(const std::vector<std::array<double, 2>>& ring) {
  double twice = 0.0;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const auto& a = ring[k];
    const auto& b = ring[(k + 1) % ring.size()];
    twice += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * twice;
}

double region_area(const ProbabilityRegion& r) {
  double area = 0.0;
  for (const auto& p : r.polygons) {
    area += signed_area(p.outer);
    for (const auto& h : p.holes) area += signed_area(h);
  }
  return area;
}

// A belief with unit masses on the cells marked 'X', rows listed north first.
Belief marked(const std::vector<std::string>& rows) {
  Grid grid;
  grid.x_min = 1000.0;
  grid.y_min = -500.0;
  grid.cell_size = 10.0;
  grid.nx = static_cast<int>(rows.front().size());
  grid.ny = static_cast<int>(rows.size());
  Belief b(grid);
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i)
      b.cell_mass()[grid.index(i, j)] =
          rows[static_cast<std::size_t>(grid.ny - 1 - j)][static_cast<std::size_t>(i)] == 'X' ? 1.0 : 0.0;
  return b;
}

TEST(ProbabilityRegion, HoldsTheLevelWithTheFewestCellsAndItsOutlineHoldsExactlyThem) {
  Grid grid;
  grid.x_min = -3000.0;
  grid.y_min = -2000.0;
  grid.cell_size = 50.0;
  grid.nx = 120;
  grid.ny = 90;
  GaussianMixturePrior prior;
  prior.components = {{1.0, {{-800.0, 0.0}, {400.0 * 400.0, 1e4, 300.0 * 300.0}}},
                      {0.6, {{900.0, 300.0}, {300.0 * 300.0, 0.0, 500.0 * 500.0}}}};
  Belief belief = make_prior_belief(grid, prior);
  belief.set_outside_mass(0.01);
  for (const double level : {0.5, 0.9, 0.95}) {
    const ProbabilityRegion r = probability_region(belief, level);
    const auto& m = belief.cell_mass();
    const double total = belief.total_mass();
    // Which cells the outline encloses, read from the polygons alone.
    std::vector<double> inside, outside;
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        const std::array<double, 2> c{grid.center_x(i), grid.center_y(j)};
        const bool in = std::any_of(r.polygons.begin(), r.polygons.end(),
                                    [&](const Polygon& p) { return p.contains(c); });
        (in ? inside : outside).push_back(m[grid.index(i, j)]);
      }
    }
    ASSERT_EQ(inside.size(), r.cells) << level;
    const double held = std::accumulate(inside.begin(), inside.end(), 0.0) / total;
    EXPECT_NEAR(held, r.mass, 1e-12);
    EXPECT_GE(r.mass, level);
    const double least_in = *std::min_element(inside.begin(), inside.end());
    EXPECT_LT(r.mass - least_in / total, level);  // one cell fewer would not hold it
    EXPECT_LE(*std::max_element(outside.begin(), outside.end()), least_in);  // the densest cells
    EXPECT_NEAR(region_area(r), r.area, 1e-6 * r.area);
    EXPECT_DOUBLE_EQ(r.area, static_cast<double>(r.cells) * 2500.0);
    for (const auto& p : r.polygons) {
      EXPECT_GT(signed_area(p.outer), 0.0);  // counter-clockwise
      for (const auto& h : p.holes) EXPECT_LT(signed_area(h), 0.0);
      EXPECT_NO_THROW(p.validate());
    }
  }
  // Two separate modes at 50 %, one region at 95 %.
  EXPECT_EQ(probability_region(belief, 0.5).polygons.size(), 2u);
  EXPECT_EQ(probability_region(belief, 0.95).polygons.size(), 1u);
}

TEST(ProbabilityRegion, CellsMeetingAtACornerAreSeparatePolygonsAndHolesAreKept) {
  // Two cells touching at a corner: two squares, no vertex where the outline runs straight.
  const ProbabilityRegion two = probability_region(marked({"X.", ".X"}), 1.0);
  ASSERT_EQ(two.polygons.size(), 2u);
  for (const auto& p : two.polygons) {
    EXPECT_EQ(p.outer.size(), 4u);
    EXPECT_TRUE(p.holes.empty());
  }
  // A ring of cells: one polygon with one hole.
  const ProbabilityRegion ring = probability_region(marked({"XXX", "X.X", "XXX"}), 1.0);
  ASSERT_EQ(ring.polygons.size(), 1u);
  EXPECT_EQ(ring.polygons[0].outer.size(), 4u);
  ASSERT_EQ(ring.polygons[0].holes.size(), 1u);
  EXPECT_NEAR(signed_area(ring.polygons[0].holes[0]), -100.0, 1e-9);
  // The hole touches the outside at a corner: still a hole (touching its outer ring at one point),
  // every ring simple.
  const ProbabilityRegion notch = probability_region(marked({"XX.", "X.X", "XXX"}), 1.0);
  ASSERT_EQ(notch.polygons.size(), 1u);
  ASSERT_EQ(notch.polygons[0].holes.size(), 1u);
  EXPECT_NEAR(signed_area(notch.polygons[0].holes[0]), -100.0, 1e-9);
  EXPECT_NEAR(region_area(notch), 700.0, 1e-9);
  EXPECT_NO_THROW(notch.polygons[0].validate());
  // Checkerboard: every cell its own square.
  EXPECT_EQ(probability_region(marked({"X.X.", ".X.X", "X.X."}), 1.0).polygons.size(), 6u);
}

TEST(ProbabilityRegion, RefusesALevelOutsideZeroToOneAndIsEmptyWithoutMass) {
  const Belief b = marked({"X.", ".."});
  EXPECT_THROW((void)probability_region(b, 0.0), std::invalid_argument);
  EXPECT_THROW((void)probability_region(b, 1.5), std::invalid_argument);
  EXPECT_THROW((void)probability_region(b, std::nan("")), std::invalid_argument);
  const ProbabilityRegion none = probability_region(marked({"..", ".."}), 0.5);
  EXPECT_TRUE(none.polygons.empty());
  EXPECT_EQ(none.cells, 0u);
  // Most of the mass outside the grid: the region is every cell with mass, and says it holds less.
  Belief mostly_outside = marked({"X.", ".X"});
  mostly_outside.set_outside_mass(8.0);
  const ProbabilityRegion short_of = probability_region(mostly_outside, 0.9);
  EXPECT_EQ(short_of.cells, 2u);
  EXPECT_NEAR(short_of.mass, 0.2, 1e-15);
}

}  // namespace
}  // namespace castaway
