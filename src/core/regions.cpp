#include "castaway/core/regions.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace castaway {
namespace {

// Directions of a boundary edge: east, north, west, south. The region lies on the edge's left.
constexpr std::array<int, 4> kDi{1, 0, -1, 0};
constexpr std::array<int, 4> kDj{0, 1, 0, -1};

struct Edge {
  std::uint64_t start = 0;  // lattice vertex j · (nx + 1) + i
  int direction = 0;
};

//! The region of `level`, from the cells with mass by decreasing mass.
ProbabilityRegion region_of(const Belief& belief, const std::vector<std::uint32_t>& order, double level) {
  ProbabilityRegion region;
  region.level = level;
  const Grid& grid = belief.grid();
  const std::vector<double>& mass = belief.cell_mass();
  const double total = belief.total_mass();
  if (!(total > 0.0)) return region;
  // The cells by decreasing mass, until they hold the level.
  std::vector<std::uint8_t> in(mass.size(), 0);
  long double held = 0.0L;
  const long double wanted = static_cast<long double>(level) * total;
  for (const std::uint32_t c : order) {
    in[c] = 1;
    held += mass[c];
    ++region.cells;
    if (held >= wanted) break;
  }
  region.mass = static_cast<double>(held / total);
  region.area = static_cast<double>(region.cells) * grid.cell_area();

  const int nx = grid.nx;
  const int ny = grid.ny;
  const auto selected = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < nx && j < ny && in[grid.index(i, j)] != 0;
  };
  // 4-connected groups of cells, numbered in the order of their first cell.
  std::vector<int> group(mass.size(), -1);
  int groups = 0;
  std::vector<std::array<int, 2>> stack;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (!selected(i, j) || group[grid.index(i, j)] >= 0) continue;
      group[grid.index(i, j)] = groups;
      stack.push_back({i, j});
      while (!stack.empty()) {
        const auto [ci, cj] = stack.back();
        stack.pop_back();
        for (int d = 0; d < 4; ++d) {
          const int ni = ci + kDi[static_cast<std::size_t>(d)];
          const int nj = cj + kDj[static_cast<std::size_t>(d)];
          if (selected(ni, nj) && group[grid.index(ni, nj)] < 0) {
            group[grid.index(ni, nj)] = groups;
            stack.push_back({ni, nj});
          }
        }
      }
      ++groups;
    }
  }

  // The boundary: each side of a selected cell whose neighbour is not, counter-clockwise around it.
  const auto vertex = [&](int i, int j) {
    return static_cast<std::uint64_t>(j) * static_cast<std::uint64_t>(nx + 1) + static_cast<std::uint64_t>(i);
  };
  std::vector<Edge> edges;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (!selected(i, j)) continue;
      if (!selected(i, j - 1)) edges.push_back({vertex(i, j), 0});
      if (!selected(i + 1, j)) edges.push_back({vertex(i + 1, j), 1});
      if (!selected(i, j + 1)) edges.push_back({vertex(i + 1, j + 1), 2});
      if (!selected(i - 1, j)) edges.push_back({vertex(i, j + 1), 3});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return a.start != b.start ? a.start < b.start : a.direction < b.direction;
  });
  const auto end_of = [&](const Edge& e) {
    const auto i = static_cast<int>(e.start % static_cast<std::uint64_t>(nx + 1));
    const auto j = static_cast<int>(e.start / static_cast<std::uint64_t>(nx + 1));
    return vertex(i + kDi[static_cast<std::size_t>(e.direction)],
                  j + kDj[static_cast<std::size_t>(e.direction)]);
  };
  // The cell on an edge's left: the one it bounds.
  constexpr std::array<std::array<int, 2>, 4> kLeftCell{{{0, 0}, {-1, 0}, {-1, -1}, {0, -1}}};
  const auto group_left_of = [&](const Edge& e) {
    const auto i = static_cast<int>(e.start % static_cast<std::uint64_t>(nx + 1));
    const auto j = static_cast<int>(e.start / static_cast<std::uint64_t>(nx + 1));
    const auto& offset = kLeftCell[static_cast<std::size_t>(e.direction)];
    return group[grid.index(i + offset[0], j + offset[1])];
  };
  // The edge that follows `e`: the one leaving its end or, where two leave (two cells of the region
  // meet at a corner, two outside cells at the other), the one that keeps the outline simple: on
  // across the corner when the two cells are of one group (so that the outside cells on either side,
  // a hole and the outside say, keep rings of their own, touching at the corner), else around the
  // cell `e` bounds (so that the two groups keep theirs).
  const auto next_of = [&](const Edge& e) {
    const std::uint64_t v = end_of(e);
    auto first = std::lower_bound(edges.begin(), edges.end(), v,
                                  [](const Edge& a, std::uint64_t s) { return a.start < s; });
    auto last = first;
    while (last != edges.end() && last->start == v) ++last;
    if (last - first == 1) return static_cast<std::size_t>(first - edges.begin());
    const int left = (e.direction + 1) % 4;
    const int right = (e.direction + 3) % 4;
    auto turn_left = last, turn_right = last;
    for (auto it = first; it != last; ++it) {
      if (it->direction == left) turn_left = it;
      if (it->direction == right) turn_right = it;
    }
    if (turn_left == last || turn_right == last)
      throw std::logic_error("probability_region: a corner of the outline without its two ways on");
    const auto chosen = group_left_of(*turn_right) == group_left_of(e) ? turn_right : turn_left;
    return static_cast<std::size_t>(chosen - edges.begin());
  };

  region.polygons.resize(static_cast<std::size_t>(groups));
  std::vector<std::uint8_t> used(edges.size(), 0);
  std::vector<std::size_t> ring;
  for (std::size_t e0 = 0; e0 < edges.size(); ++e0) {
    if (used[e0] != 0) continue;
    ring.clear();
    for (std::size_t e = e0; used[e] == 0; e = next_of(edges[e])) {
      used[e] = 1;
      ring.push_back(e);
    }
    // Its corners: where the direction changes.
    std::vector<std::array<double, 2>> corners;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Edge& e = edges[ring[k]];
      const Edge& before = edges[ring[(k + ring.size() - 1) % ring.size()]];
      if (e.direction == before.direction) continue;
      const auto i = static_cast<double>(e.start % static_cast<std::uint64_t>(nx + 1));
      const auto j = static_cast<double>(e.start / static_cast<std::uint64_t>(nx + 1));
      corners.push_back({grid.x_min + i * grid.cell_size, grid.y_min + j * grid.cell_size});
    }
    double twice_area = 0.0;  // about the first corner: exact in cell units far from the origin
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
      const double ax = corners[k][0] - corners[0][0], ay = corners[k][1] - corners[0][1];
      const double bx = corners[k + 1][0] - corners[0][0], by = corners[k + 1][1] - corners[0][1];
      twice_area += ax * by - bx * ay;
    }
    // Every cell on a ring's left is of one group: the ring is that group's outline or a hole in it.
    Polygon& polygon = region.polygons[static_cast<std::size_t>(group_left_of(edges[ring.front()]))];
    if (twice_area > 0.0) {
      polygon.outer = std::move(corners);
    } else {
      polygon.holes.push_back(std::move(corners));
    }
  }
  return region;
}

}  // namespace

std::vector<ProbabilityRegion> probability_regions(const Belief& belief, std::span<const double> levels) {
  for (const double level : levels)
    if (!(level > 0.0 && level <= 1.0))
      throw std::invalid_argument("probability_region: level must be in (0, 1], got " +
                                  std::to_string(level));
  const std::vector<double>& mass = belief.cell_mass();
  std::vector<std::uint32_t> order;
  for (std::size_t c = 0; c < mass.size(); ++c)
    if (mass[c] > 0.0) order.push_back(static_cast<std::uint32_t>(c));
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return mass[a] != mass[b] ? mass[a] > mass[b] : a < b; });
  std::vector<ProbabilityRegion> regions;
  for (const double level : levels) regions.push_back(region_of(belief, order, level));
  return regions;
}

ProbabilityRegion probability_region(const Belief& belief, double level) {
  return probability_regions(belief, std::span(&level, 1)).front();
}

}  // namespace castaway
