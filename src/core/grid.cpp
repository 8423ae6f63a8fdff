#include "castaway/core/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "checks.hpp"

namespace castaway {

void Grid::validate() const {
  detail::require_in(x_min, "Grid.x_min", -kMaxCoordinate, true, kMaxCoordinate, true, "m");
  detail::require_in(y_min, "Grid.y_min", -kMaxCoordinate, true, kMaxCoordinate, true, "m");
  detail::require_in(cell_size, "Grid.cell_size", kMinCellSize, true, kMaxCellSize, true, "m");
  if (nx <= 0) throw ParameterError("Grid.nx", "must be an integer > 0 (got " + std::to_string(nx) + ")");
  if (ny <= 0) throw ParameterError("Grid.ny", "must be an integer > 0 (got " + std::to_string(ny) + ")");
  const double cells = static_cast<double>(nx) * ny;
  if (cells > kMaxCells)
    throw ParameterError("Grid", "columns × rows must be at most " + detail::format_bound(kMaxCells) +
                                     " cells (got " + detail::format_count(cells) + ")");
}

std::optional<CellIndex> Grid::cell_of(double x, double y) const {
  if (!contains(x, y)) return std::nullopt;
  const int i = std::min(nx - 1, static_cast<int>((x - x_min) / cell_size));
  const int j = std::min(ny - 1, static_cast<int>((y - y_min) / cell_size));
  return CellIndex{i, j};
}

Grid Grid::centered(double cx, double cy, double width, double height, double cell_size) {
  Grid g;
  g.cell_size = cell_size;
  // No cells over a cell size that is not a positive number: validate() names grid.cell_size.
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    g.nx = g.ny = 0;
    return g;
  }
  // Counted in double first: a huge width over a tiny cell must not overflow the conversion.
  auto count = [&](double extent, const char* key) {
    const double n = std::ceil(extent / cell_size - 1e-9);
    if (!(n <= kMaxCells))
      throw ParameterError(std::string(key), "must span at most " + detail::format_bound(kMaxCells) +
                                                 " cells of " + detail::format_value(cell_size) + " m (got " +
                                                 detail::format_count(n) + " cells)");
    return static_cast<int>(std::max(0.0, n));
  };
  g.nx = count(width, "Grid.width");
  g.ny = count(height, "Grid.height");
  g.x_min = cx - 0.5 * g.nx * cell_size;
  g.y_min = cy - 0.5 * g.ny * cell_size;
  return g;
}

}  // namespace castaway
