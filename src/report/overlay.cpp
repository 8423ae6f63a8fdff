//! The probability map as a translucent PNG for a KML GroundOverlay, and the corners it is laid on.

#include "castaway/report/overlay.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "plot.hpp"

namespace castaway {

std::string probability_overlay_png(const Belief& belief, int pixels_per_cell) {
  const Grid& g = belief.grid();
  if (g.nx <= 0 || g.ny <= 0 || belief.cell_mass().size() != g.cell_count()) {
    throw std::invalid_argument("probability overlay: the belief has no valid grid (" +
                                std::to_string(belief.cell_mass().size()) + " masses for " +
                                std::to_string(g.nx) + " × " + std::to_string(g.ny) + " cells)");
  }
  constexpr int kMaxSide = 32767;  // [px]
  if (pixels_per_cell < 1 || pixels_per_cell > 64 ||
      static_cast<long long>(std::max(g.nx, g.ny)) * pixels_per_cell > kMaxSide) {
    throw std::invalid_argument(
        "probability overlay: pixels_per_cell must be in [1, 64] and the image at most " +
        std::to_string(kMaxSide) + " pixels a side (got " + std::to_string(pixels_per_cell) +
        " pixels a cell for " + std::to_string(g.nx) + " × " + std::to_string(g.ny) + " cells)");
  }
  double peak = 0.0;
  for (const double m : belief.cell_mass()) {
    if (std::isfinite(m)) peak = std::max(peak, m);
  }
  const int w = g.nx * pixels_per_cell, h = g.ny * pixels_per_cell;
  const plot::SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h), cairo_surface_destroy);
  if (cairo_surface_status(img.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("probability overlay: cannot allocate a " + std::to_string(w) + " × " +
                             std::to_string(h) + " image");
  }
  cairo_surface_flush(img.get());
  unsigned char* data = cairo_image_surface_get_data(img.get());
  const int stride = cairo_image_surface_get_stride(img.get());
  const auto byte = [](double c) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
  };
  for (int r = 0; r < h; ++r) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(r) * stride);
    const int j = g.ny - 1 - r / pixels_per_cell;  // north up
    for (int c = 0; c < w; ++c) {
      const double m = belief.mass(c / pixels_per_cell, j);
      const double t = peak > 0.0 && std::isfinite(m) ? m / peak : 0.0;
      if (!(t >= kOverlayNegligible)) {
        row[c] = 0;
        continue;
      }
      const double alpha = 0.3 + 0.6 * t;
      const plot::Rgb colour = plot::viridis(t);
      // cairo's ARGB32 is premultiplied; its PNG writer divides the alpha out again.
      row[c] = byte(alpha) << 24 | byte(alpha * colour.r) << 16 | byte(alpha * colour.g) << 8 |
               byte(alpha * colour.b);
    }
  }
  cairo_surface_mark_dirty(img.get());
  return plot::png_bytes(img.get(), "probability overlay");
}

std::array<geo::GeoPoint, 4> grid_corners(const Grid& grid, const geo::LocalFrame& frame) {
  return {frame.to_geographic({grid.x_min, grid.y_min}), frame.to_geographic({grid.x_max(), grid.y_min}),
          frame.to_geographic({grid.x_max(), grid.y_max()}), frame.to_geographic({grid.x_min, grid.y_max()})};
}

std::string lat_lon_quad_coordinates(const std::array<geo::GeoPoint, 4>& corners) {
  std::string out;
  for (const geo::GeoPoint& p : corners) {
    std::array<char, 64> buffer{};
    std::snprintf(buffer.data(), buffer.size(), "%s%.9f,%.9f", out.empty() ? "" : " ", p.longitude,
                  p.latitude);
    out += buffer.data();
  }
  return out;
}

}  // namespace castaway
