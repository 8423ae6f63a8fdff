#pragma once
//! Regular square-cell grid over the search area, in a local metric frame (x east, y north) [m].

#include <cstddef>
#include <optional>
#include <string>

namespace castaway {

struct CellIndex {
  int i = 0;  //!< column (x)
  int j = 0;  //!< row (y)
};

struct Grid {
  //! Limits of validate(). A cell of 1 cm is finer than any search needs; one of 100 km is coarser
  //! than any sensor's window, so every scan would see at most a few cells.
  static constexpr double kMinCellSize = 0.01;  //!< [m]
  static constexpr double kMaxCellSize = 1e5;   //!< [m]
  //! |x_min|, |y_min| at most this [m]: a local frame 10 000 km across, where coordinates keep
  //! millimetre resolution in double.
  static constexpr double kMaxCoordinate = 1e7;
  //! columns × rows at most this: 800 MB a belief, and a search keeps several.
  static constexpr double kMaxCells = 1e8;

  double x_min = -2000.0;   //!< west edge [m]
  double y_min = -2000.0;   //!< south edge [m]
  double cell_size = 25.0;  //!< side of a square cell [m]
  int nx = 160;             //!< number of columns
  int ny = 160;             //!< number of rows

  //! Throws std::invalid_argument naming the field and the constraint.
  void validate() const;

  [[nodiscard]] std::size_t cell_count() const { return static_cast<std::size_t>(nx) * ny; }
  [[nodiscard]] double x_max() const { return x_min + cell_size * nx; }
  [[nodiscard]] double y_max() const { return y_min + cell_size * ny; }
  [[nodiscard]] double cell_area() const { return cell_size * cell_size; }
  [[nodiscard]] double center_x(int i) const { return x_min + (i + 0.5) * cell_size; }
  [[nodiscard]] double center_y(int j) const { return y_min + (j + 0.5) * cell_size; }
  //! Row-major storage: rows of constant y, x fastest.
  [[nodiscard]] std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx + i; }
  [[nodiscard]] bool contains(double x, double y) const {
    return x >= x_min && x < x_max() && y >= y_min && y < y_max();
  }
  //! The cell holding (x, y), or nothing when the point lies outside the grid.
  [[nodiscard]] std::optional<CellIndex> cell_of(double x, double y) const;

  //! A grid of square cells centred on (cx, cy) covering at least width × height. Throws
  //! ParameterError naming Grid.width or Grid.height when that takes more than kMaxCells
  //! cells; the rest is validate()'s to check (no cells at all for a cell size that is not > 0).
  static Grid centered(double cx, double cy, double width, double height, double cell_size);
};

//! `v` (a cell index computed in double) converted to int after clamping it to [lo, hi] in double,
//! so that a huge or non-finite coordinate cannot overflow the conversion; NaN gives lo.
[[nodiscard]] inline int clamped_index(double v, int lo, int hi) {
  if (!(v > lo)) return lo;
  if (!(v < hi)) return hi;
  return static_cast<int>(v);
}

}  // namespace castaway
