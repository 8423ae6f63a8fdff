#include "castaway/grid.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace castaway {

void Grid::validate() const {
  if (!std::isfinite(x_min)) throw std::invalid_argument("grid.x_min: must be a finite number [m]");
  if (!std::isfinite(y_min)) throw std::invalid_argument("grid.y_min: must be a finite number [m]");
  if (!(cell_size > 0.0) || !std::isfinite(cell_size))
    throw std::invalid_argument("grid.cell_size: must be a finite number > 0 [m]");
  if (nx <= 0) throw std::invalid_argument("grid.columns: must be an integer > 0");
  if (ny <= 0) throw std::invalid_argument("grid.rows: must be an integer > 0");
  if (static_cast<double>(nx) * ny > static_cast<double>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("grid: columns × rows must stay below 2^31 cells");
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
  g.nx = static_cast<int>(std::ceil(width / cell_size - 1e-9));
  g.ny = static_cast<int>(std::ceil(height / cell_size - 1e-9));
  g.x_min = cx - 0.5 * g.nx * cell_size;
  g.y_min = cy - 0.5 * g.ny * cell_size;
  return g;
}

}  // namespace castaway
