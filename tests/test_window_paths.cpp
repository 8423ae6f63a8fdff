// The window loops of DetectionTable on each code path this CPU supports (generic, AVX2, AVX-512):
// the same bits on every path, and close to a plain serial sum over the same cells.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "castaway/core/definite_range_sensor.hpp"
#include "castaway/core/sensor.hpp"

using namespace castaway;

namespace {

//! Restores the path chosen at start when a test ends.
struct PathGuard {
  PathGuard() = default;
  PathGuard(const PathGuard&) = delete;
  PathGuard& operator=(const PathGuard&) = delete;
  ~PathGuard() { reset_window_path(); }
};

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

//! Everything the window loops give for one sensor position on one path.
struct Outcome {
  double detected = 0.0, removed = 0.0, kept = 0.0, difference = 0.0;
  std::vector<double> after_no_detection, after_detection, after_difference;
  std::vector<std::size_t> cells;
  std::vector<double> likelihoods;
  std::vector<int> rows;          // j, i0, i1 of each row, from the difference loop
  std::vector<int> rows_visited;  // the same from for_each_cell_in_window
};

Outcome outcome_of(const DetectionTable& table, const Grid& g, const std::vector<double>& mass,
                   const std::vector<double>& other, double x, double y) {
  Outcome o;
  o.detected = table.detected_mass(g, mass, x, y);
  o.after_no_detection = mass;
  o.removed = table.apply_no_detection(g, o.after_no_detection, x, y);
  o.after_detection = mass;
  o.kept = table.apply_detection(g, o.after_detection, x, y);
  o.after_difference = other;
  o.difference =
      table.apply_no_detection_difference(g, mass, o.after_difference, x, y, [&](int j, int i0, int i1) {
        o.rows.insert(o.rows.end(), {j, i0, i1});
      });
  table.for_each_cell_in_window(
      g, x, y,
      [&](int j, int i0, int i1) {
        o.rows_visited.insert(o.rows_visited.end(), {j, i0, i1});
      },
      [&](std::size_t c, double p) {
        o.cells.push_back(c);
        o.likelihoods.push_back(p);
      });
  return o;
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(bits(a[k]), bits(b[k])) << what << " at " << k;
}

void expect_same(const Outcome& a, const Outcome& b, const std::string& where) {
  EXPECT_EQ(bits(a.detected), bits(b.detected)) << where << " detected_mass";
  EXPECT_EQ(bits(a.removed), bits(b.removed)) << where << " apply_no_detection";
  EXPECT_EQ(bits(a.kept), bits(b.kept)) << where << " apply_detection";
  EXPECT_EQ(bits(a.difference), bits(b.difference)) << where << " apply_no_detection_difference";
  expect_same_bits(a.after_no_detection, b.after_no_detection, where + " mass after no detection");
  expect_same_bits(a.after_detection, b.after_detection, where + " mass after detection");
  expect_same_bits(a.after_difference, b.after_difference, where + " removed mass after the scan");
  expect_same_bits(a.likelihoods, b.likelihoods, where + " likelihoods");
  EXPECT_EQ(a.cells, b.cells) << where;
  EXPECT_EQ(a.rows, b.rows) << where;
  EXPECT_EQ(a.rows, a.rows_visited) << where;
}

//! The plain serial sums over the cells for_each_cell_in_window visits, with its likelihoods,
//! within 1e-13 of Σ |term| of the loops' (an 8-way sum differs from the serial one by rounding).
void expect_near_serial(const Outcome& o, const std::vector<double>& mass, const std::vector<double>& other,
                        const std::string& where) {
  double detected = 0.0, scale = 0.0, difference = 0.0, difference_scale = 0.0;
  std::vector<double> after = mass, after_difference = other;
  for (std::size_t n = 0; n < o.cells.size(); ++n) {
    const std::size_t c = o.cells[n];
    const double p = o.likelihoods[n];
    detected += mass[c] * p;
    scale += std::abs(mass[c] * p);
    const double d = mass[c] * p;
    after[c] -= d;
    const double e = p * (mass[c] - other[c]);
    difference += e;
    difference_scale += std::abs(e);
    after_difference[c] += e;
  }
  const double tolerance = 1e-13 * scale + std::numeric_limits<double>::min();
  EXPECT_NEAR(o.detected, detected, tolerance) << where;
  EXPECT_NEAR(o.removed, detected, tolerance) << where;
  EXPECT_NEAR(o.kept, detected, tolerance) << where;
  EXPECT_NEAR(o.difference, difference, 1e-13 * difference_scale + std::numeric_limits<double>::min())
      << where;
  // The cells themselves are updated exactly as the serial loop does, with the likelihoods that
  // for_each_cell_in_window gives (the greedy team's rebuild divides them out again).
  expect_same_bits(o.after_no_detection, after, where + " cells after no detection");
  expect_same_bits(o.after_difference, after_difference, where + " cells after the scan");
}

struct Case {
  std::string name;
  Grid grid;
  std::shared_ptr<const DetectionTable> table;
};

std::vector<Case> cases() {
  const RadarSensor radar;
  const auto full = std::make_shared<const DetectionTable>(radar);
  const auto planning = std::make_shared<const DetectionTable>(full->truncated(1e-3));
  // A disc wider than any of the grids, a definite-range sensor, and a table of 16 nodes.
  const auto huge = std::make_shared<const DetectionTable>(DiscSensor(DiscParameters{0.9, 5e4, 100.0}));
  const auto definite =
      std::make_shared<const DetectionTable>(DefiniteRangeSensor(DefiniteRangeParameters{0.6, 130.0}));
  const auto coarse = std::make_shared<const DetectionTable>(radar, 1e-4, 16);
  Grid paper;  // 160 × 160 cells of 25 m
  Grid odd{-333.3, 917.25, 17.5, 61, 37};
  Grid narrow{-1000.0, -12.5, 25.0, 80, 1};
  Grid column{-12.5, -1000.0, 25.0, 1, 80};
  Grid tiny{-10.0, -10.0, 20.0, 1, 1};
  Grid fine{-300.0, -300.0, 3.0, 200, 200};
  // Rows of 300 cells under the huge disc: longer than the AVX-512 path's runs of 128 placed cells.
  Grid wide{-3000.0, -30.0, 20.0, 300, 3};
  return {{"paper/full", paper, full},       {"paper/planning", paper, planning},
          {"odd/full", odd, full},           {"odd/definite", odd, definite},
          {"narrow/full", narrow, full},     {"column/planning", column, planning},
          {"tiny/full", tiny, full},         {"paper/huge", paper, huge},
          {"odd/huge", odd, huge},           {"fine/coarse", fine, coarse},
          {"fine/definite", fine, definite}, {"wide/huge", wide, huge}};
}

//! Sensor positions: uniformly over and around the grid, at its corners and edges, at cell centres
//! and cell edges, and far away.
std::vector<std::pair<double, double>> positions(const Grid& g, std::mt19937_64& rng, int random) {
  std::vector<std::pair<double, double>> at;
  std::uniform_real_distribution<double> ux(g.x_min - 1200.0, g.x_max() + 1200.0),
      uy(g.y_min - 1200.0, g.y_max() + 1200.0);
  for (int k = 0; k < random; ++k) at.emplace_back(ux(rng), uy(rng));
  for (double x : {g.x_min, g.x_max(), 0.5 * (g.x_min + g.x_max())})
    for (double y : {g.y_min, g.y_max(), 0.5 * (g.y_min + g.y_max())}) at.emplace_back(x, y);
  at.emplace_back(g.center_x(0), g.center_y(0));
  at.emplace_back(g.center_x(g.nx / 2), g.center_y(g.ny / 2));
  at.emplace_back(g.x_min + g.cell_size * (g.nx / 3), g.y_min + g.cell_size * (g.ny / 3));
  at.emplace_back(1e6, 1e6);
  at.emplace_back(-1e300, 1e300);
  return at;
}

std::vector<double> random_mass(const Grid& g, std::mt19937_64& rng) {
  std::vector<double> m(g.cell_count());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double& v : m) v = u(rng) * u(rng);
  return m;
}

}  // namespace

TEST(WindowPaths, TheBestPathIsChosenAndEachSupportedOneCanBeForced) {
  PathGuard guard;
  const std::vector<WindowPath> paths = supported_window_paths();
  ASSERT_FALSE(paths.empty());
  EXPECT_EQ(paths.front(), WindowPath::generic);
  EXPECT_TRUE(window_path_supported(WindowPath::generic));
  for (WindowPath p : paths) {
    EXPECT_TRUE(set_window_path(p)) << to_string(p);
    EXPECT_EQ(window_path(), p);
  }
  for (WindowPath p : {WindowPath::avx2, WindowPath::avx512}) {
    if (!window_path_supported(p)) {
      EXPECT_FALSE(set_window_path(p)) << to_string(p);
    }
  }
  EXPECT_EQ(to_string(WindowPath::generic), "generic");
  EXPECT_EQ(to_string(WindowPath::avx2), "avx2");
  EXPECT_EQ(to_string(WindowPath::avx512), "avx512");
  std::cout << "window loop paths on this CPU:";
  for (WindowPath p : paths) std::cout << ' ' << to_string(p);
  std::cout << '\n';
}

TEST(WindowPaths, EveryPathGivesTheGenericPathsBits) {
  PathGuard guard;
  const std::vector<WindowPath> paths = supported_window_paths();
  if (paths.size() < 2) GTEST_SKIP() << "this CPU runs only the generic path";
  std::mt19937_64 rng(20261215);
  for (const Case& c : cases()) {
    const std::vector<double> mass = random_mass(c.grid, rng), other = random_mass(c.grid, rng);
    for (const auto& [x, y] : positions(c.grid, rng, 30)) {
      ASSERT_TRUE(set_window_path(WindowPath::generic));
      const Outcome generic = outcome_of(*c.table, c.grid, mass, other, x, y);
      for (std::size_t k = 1; k < paths.size(); ++k) {
        ASSERT_TRUE(set_window_path(paths[k]));
        expect_same(
            outcome_of(*c.table, c.grid, mass, other, x, y), generic,
            c.name + " at (" + std::to_string(x) + ", " + std::to_string(y) + ") on " + to_string(paths[k]));
      }
    }
  }
}

TEST(WindowPaths, EveryPathIsCloseToASerialSumAndVisitsTheWindowsCells) {
  PathGuard guard;
  std::mt19937_64 rng(7);
  for (WindowPath path : supported_window_paths()) {
    ASSERT_TRUE(set_window_path(path));
    for (const Case& c : cases()) {
      const Grid& g = c.grid;
      const std::vector<double> mass = random_mass(g, rng), other = random_mass(g, rng);
      for (const auto& [x, y] : positions(g, rng, 12)) {
        const std::string where = c.name + " on " + to_string(path);
        const Outcome o = outcome_of(*c.table, g, mass, other, x, y);
        expect_near_serial(o, mass, other, where);
        // The cells are those whose centres lie within the radius (up to rounding at its edge),
        // each once, with the table's likelihood at its centre.
        const double r = c.table->window_radius();
        std::vector<char> seen(g.cell_count(), 0);
        for (std::size_t n = 0; n < o.cells.size(); ++n) {
          const std::size_t cell = o.cells[n];
          ASSERT_LT(cell, g.cell_count());
          ASSERT_FALSE(seen[cell]) << where;
          seen[cell] = 1;
          const double dx = g.center_x(static_cast<int>(cell % g.nx)) - x,
                       dy = g.center_y(static_cast<int>(cell / g.nx)) - y;
          const double r2 = dx * dx + dy * dy;
          ASSERT_LE(r2, r * r * (1.0 + 1e-12)) << where;
          if (r2 < r * r * (1.0 - 1e-12)) {
            ASSERT_NEAR(o.likelihoods[n], c.table->detection_probability_sq(r2), 1e-12) << where;
          }
        }
        if (std::abs(x) < 1e7 && std::abs(y) < 1e7) {
          for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
              const double dx = g.center_x(i) - x, dy = g.center_y(j) - y;
              if (dx * dx + dy * dy < r * r * (1.0 - 1e-12)) {
                ASSERT_TRUE(seen[g.index(i, j)]) << where << " " << i << ", " << j;
              }
            }
        }
      }
    }
  }
}

TEST(WindowPaths, EmptyWindowsAndNonFinitePositionsTouchNothing) {
  PathGuard guard;
  const DetectionTable table{RadarSensor{}};
  const Grid g;
  const std::vector<double> mass(g.cell_count(), 1.0);
  for (WindowPath path : supported_window_paths()) {
    ASSERT_TRUE(set_window_path(path));
    for (const auto& [x, y] :
         std::vector<std::pair<double, double>>{{1e5, 1e5},
                                                {std::nan(""), 0.0},
                                                {0.0, std::nan("")},
                                                {std::numeric_limits<double>::infinity(), 0.0}}) {
      std::vector<double> m = mass;
      EXPECT_EQ(table.detected_mass(g, m, x, y), 0.0) << to_string(path);
      EXPECT_EQ(table.apply_no_detection(g, m, x, y), 0.0) << to_string(path);
      EXPECT_EQ(m, mass);
      int visited = 0;
      table.for_each_cell_in_window(g, x, y, [&](std::size_t, double) { ++visited; });
      EXPECT_EQ(visited, 0);
    }
  }
}
