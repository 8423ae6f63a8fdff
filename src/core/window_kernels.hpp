#pragma once
//! The sensor-window loops of DetectionTable (sensor.cpp), vectorised per instruction set and chosen
//! at run time (window_kernels.cpp). Every path computes each cell's likelihood with the same
//! rounded operations and sums in one fixed order (WindowSum), so every path gives the same bits.

#include <cstddef>
#include <cstdint>

#include "castaway/core/grid.hpp"

namespace castaway::detail {

//! One row of a sensor window: the cells i0 … i1 of row j, the first at index `first`, the offset
//! dx0 = centre_x(i0) − x of its first cell and dy2 = (centre_y(j) − y)². Cell i0 + q lies at
//! dx = dx0 + q·cell (one rounding: the same on every path).
struct WindowRow {
  std::size_t first = 0;
  int j = 0, i0 = 0, i1 = -1;
  double dx0 = 0.0, dy2 = 0.0;
};

//! The rows of the window of radius `radius` about (x, y), row by row from the south, in batches.
class WindowRows {
 public:
  static constexpr int kBatch = 64;
  WindowRows(const Grid& g, double x, double y, double radius);
  //! Up to kBatch more rows into `out`; how many (0 once the window is done). Inlined into each
  //! path's loop (window_kernels.cpp), so that the vector paths round with their own instructions:
  //! the same exact ceil, floor and sqrt, so the same rows.
  inline int next(WindowRow* out);

 private:
  const Grid& g_;
  double x_, y_, r2max_, inv_c_;
  int j_, j1_;
};

//! The tabulated likelihood as the loops read it: nodes[2k] = P(D) at node k, nodes[2k + 1] the
//! difference to the next node (0 at the last).
struct WindowTable {
  const double* nodes = nullptr;
  double inv_step = 0.0;
  double last = 0.0;  //!< the last node's index, as a double
  std::int64_t last_index = 0;
};

//! What a window loop does with each cell's likelihood P and returns summed (d over the cells):
//! detected      d = src·P                               (src unchanged)
//! no_detection  d = dst·P, dst ← dst − d
//! detection     d = src·P, dst ← d
//! difference    d = P·(src − dst), dst ← dst + d
//! given         as no_detection with P read from `given`, one value per window cell in order
//!               (the in-cache bound of the loop: no table lookup)
enum class WindowOp : int { detected, no_detection, detection, difference, given };

struct WindowJob {
  WindowTable table;
  const Grid* grid = nullptr;
  double x = 0.0, y = 0.0, radius = 0.0;
  const double* src = nullptr;
  double* dst = nullptr;
  const double* given = nullptr;
  void (*row)(void* context, int j, int i0, int i1) = nullptr;  //!< called for each row, if set
  void* context = nullptr;
};

//! The window loop `op` on the path in use; Σ d over the window's cells, summed as WindowSum.
double run_window(WindowOp op, const WindowJob& job);

//! Calls row(context, j, i0, i1) for each window row (if set), then cells(context, first cell,
//! count, P) for its cells, up to 256 at a time, P on the path in use.
void visit_window(const WindowTable& table, const Grid& grid, double x, double y, double radius,
                  void (*row)(void*, int, int, int), void (*cells)(void*, std::size_t, int, const double*),
                  void* context);

//! P for the cells q0 … q0 + count − 1 of a row (dx = dx0 + q·cell), into out[0 … count − 1].
void window_likelihoods(const WindowTable& table, double cell, double dx0, double dy2, int q0, int count,
                        double* out);

//! The sum every path forms: cell q of a row (q from 0 at its first cell) goes to partial sum
//! q mod 8, each partial sum in cell order over the rows; then ((s0 + s4) + (s2 + s6)) +
//! ((s1 + s5) + (s3 + s7)).
inline double combine_partial_sums(const double* s) {
  return ((s[0] + s[4]) + (s[2] + s[6])) + ((s[1] + s[5]) + (s[3] + s[7]));
}

}  // namespace castaway::detail
