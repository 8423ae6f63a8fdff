//! PNG figures drawn with cairo: belief heat maps (the paper's Fig. 4a–d) and detection curves
//! (Fig. 4e–f, 5c, 8). A small private plotting layer first, then the three public figures.

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "castaway/report/report.hpp"

namespace castaway {
namespace {

// ---------------------------------------------------------------- colours, text, numbers

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

constexpr Rgb hex(std::uint32_t v) {
  return {((v >> 16) & 0xffu) / 255.0, ((v >> 8) & 0xffu) / 255.0, (v & 0xffu) / 255.0};
}

constexpr Rgb kInk = hex(0x222222);
constexpr Rgb kMutedInk = hex(0x555555);
constexpr Rgb kFrame = hex(0x333333);
constexpr Rgb kGridLine = hex(0xe2e2e2);
constexpr Rgb kWhite = hex(0xffffff);
//! Distinct line colours (matplotlib's "tab10").
constexpr std::array<Rgb, 6> kPalette{hex(0x1f77b4), hex(0xd62728), hex(0x2ca02c),
                                      hex(0xff7f0e), hex(0x9467bd), hex(0x8c564b)};

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

//! Viridis (perceptually uniform, readable in grey and by the colour-blind), sampled at nine
//! points and interpolated linearly. t ∈ [0, 1]; NaN counts as 0.
Rgb viridis(double t) {
  static constexpr std::array<Rgb, 9> table{hex(0x440154), hex(0x472c7a), hex(0x3b528b),
                                            hex(0x2c728e), hex(0x21918c), hex(0x28ae80),
                                            hex(0x5ec962), hex(0xaddc30), hex(0xfde725)};
  t = t > 0.0 ? std::min(t, 1.0) : 0.0;
  const double s = t * static_cast<double>(table.size() - 1);
  const auto k = std::min(static_cast<std::size_t>(s), table.size() - 2);
  const double f = s - static_cast<double>(k);
  const Rgb a = table[k], b = table[k + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

constexpr double kTitleSize = 17.0;
constexpr double kLabelSize = 14.0;
constexpr double kTickSize = 12.5;

void select_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false) {
  select_font(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

//! Draws UTF-8 text in the current colour with its anchor at (x, y) [px]. ax: 0 left, 0.5 centre,
//! 1 right; ay: 0 top of the capitals, 0.5 their middle, 1 baseline. `angle` turns it about the anchor.
void text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double size,
          bool bold = false, double angle = 0.0) {
  const double width = text_width(cr, s, size, bold);
  const double cap_height = 0.73 * size;  // DejaVu Sans
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -ax * width, (1.0 - ay) * cap_height);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

//! Fixed-point with a true minus sign and no "−0".
std::string format_number(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", decimals, v);
  std::string s = buf.data();
  if (!s.empty() && s.front() == '-') s.replace(0, 1, "\u2212");
  return s;
}

//! "×10⁻³" for exponent −3.
std::string power_of_ten(int exponent) {
  static const std::array<const char*, 10> digits{"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = "×10";
  if (exponent < 0) s += "⁻";
  for (const char c : std::to_string(std::abs(exponent))) s += digits[static_cast<std::size_t>(c - '0')];
  return s;
}

//! Seconds without a useless ".0".
std::string format_time(double t) {
  return format_number(t, std::abs(t - std::round(t)) < 1e-9 ? 0 : 1) + " s";
}

// ---------------------------------------------------------------- ticks and axes

struct Ticks {
  std::vector<double> values;
  double step = 1.0;
  int decimals = 0;  //!< enough to tell neighbouring ticks apart
};

//! The smallest of 1, 2, 5 × 10ⁿ that cuts `range` into at most about `target` intervals.
double nice_step(double range, int target) {
  if (!(range > 0.0) || !std::isfinite(range)) return 1.0;
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw * (1.0 - 1e-9)) return m * magnitude;
  }
  return 10.0 * magnitude;
}

Ticks nice_ticks(double lo, double hi, int target) {
  Ticks t;
  t.step = nice_step(hi - lo, target);
  t.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(t.step) + 1e-9)));
  const double first = std::ceil(lo / t.step - 1e-9) * t.step;
  for (int k = 0; k <= 4 * target; ++k) {
    const double v = first + k * t.step;
    if (v > hi + 1e-9 * t.step) break;
    t.values.push_back(v);
  }
  return t;
}

//! The upper end of a [0, hi] axis that shows `data_max` with a little room: a multiple of the tick step.
double nice_upper(double data_max, int target) {
  if (!(data_max > 0.0) || !std::isfinite(data_max)) return 1.0;
  const double step = nice_step(data_max * 1.05, target);
  return std::ceil(data_max * 1.05 / step - 1e-9) * step;
}

struct Rect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;  //!< top-left corner and size [px]
  [[nodiscard]] double right() const { return x + w; }
  [[nodiscard]] double bottom() const { return y + h; }
};

//! Maps data coordinates into a pixel rectangle, y up.
struct Axes {
  Rect box;
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;

  Axes(Rect b, double x0, double x1, double y0, double y1) : box(b), x_lo(x0), x_hi(x1), y_lo(y0), y_hi(y1) {
    if (!(x_hi > x_lo)) x_hi = x_lo + 1.0;
    if (!(y_hi > y_lo)) y_hi = y_lo + 1.0;
  }
  [[nodiscard]] double px(double x) const { return box.x + (x - x_lo) / (x_hi - x_lo) * box.w; }
  [[nodiscard]] double py(double y) const { return box.bottom() - (y - y_lo) / (y_hi - y_lo) * box.h; }
  void clip(cairo_t* cr) const {
    cairo_rectangle(cr, box.x, box.y, box.w, box.h);
    cairo_clip(cr);
  }
};

//! Pixel-aligned so that 1 px lines and the heat map stay crisp.
Rect snapped(Rect r) { return {std::round(r.x), std::round(r.y), std::round(r.w), std::round(r.h)}; }

void draw_frame(cairo_t* cr, const Axes& ax) {
  set_colour(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, ax.box.x - 0.5, ax.box.y - 0.5, ax.box.w + 1.0, ax.box.h + 1.0);
  cairo_stroke(cr);
}

void draw_gridlines(cairo_t* cr, const Axes& ax, const Ticks& xt, const Ticks& yt) {
  set_colour(cr, kGridLine);
  cairo_set_line_width(cr, 1.0);
  for (const double x : xt.values) {
    const double p = std::round(ax.px(x)) + 0.5;
    cairo_move_to(cr, p, ax.box.y);
    cairo_line_to(cr, p, ax.box.bottom());
  }
  for (const double y : yt.values) {
    const double p = std::round(ax.py(y)) + 0.5;
    cairo_move_to(cr, ax.box.x, p);
    cairo_line_to(cr, ax.box.right(), p);
  }
  cairo_stroke(cr);
}

constexpr double kTickLength = 5.0;

//! Ticks below the box; labels and the axis title only when `title` is not empty.
void draw_x_axis(cairo_t* cr, const Axes& ax, const Ticks& t, const std::string& title) {
  set_colour(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  for (const double x : t.values) {
    const double p = std::round(ax.px(x)) + 0.5;
    cairo_move_to(cr, p, ax.box.bottom() + 0.5);
    cairo_line_to(cr, p, ax.box.bottom() + kTickLength);
  }
  cairo_stroke(cr);
  if (title.empty()) return;
  set_colour(cr, kInk);
  for (const double x : t.values) {
    text(cr, format_number(x, t.decimals), ax.px(x), ax.box.bottom() + kTickLength + 4.0, 0.5, 0.0,
         kTickSize);
  }
  text(cr, title, ax.box.x + 0.5 * ax.box.w, ax.box.bottom() + kTickLength + 38.0, 0.5, 1.0, kLabelSize);
}

//! Ticks left of the box with labels; the axis title `title_offset` px left of the box, turned.
void draw_y_axis(cairo_t* cr, const Axes& ax, const Ticks& t, const std::string& title, double title_offset) {
  set_colour(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  for (const double y : t.values) {
    const double p = std::round(ax.py(y)) + 0.5;
    cairo_move_to(cr, ax.box.x - 0.5, p);
    cairo_line_to(cr, ax.box.x - kTickLength, p);
  }
  cairo_stroke(cr);
  set_colour(cr, kInk);
  for (const double y : t.values) {
    text(cr, format_number(y, t.decimals), ax.box.x - kTickLength - 4.0, ax.py(y), 1.0, 0.5, kTickSize);
  }
  text(cr, title, ax.box.x - title_offset, ax.box.y + 0.5 * ax.box.h, 0.5, 1.0, kLabelSize, false,
       -std::numbers::pi / 2.0);
}

struct LineStyle {
  Rgb colour;
  bool dashed = false;
  double width = 2.0;
};

void apply(cairo_t* cr, const LineStyle& s) {
  set_colour(cr, s.colour);
  cairo_set_line_width(cr, s.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, s.dashed ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
  static constexpr std::array<double, 2> dash{7.0, 4.0};
  cairo_set_dash(cr, dash.data(), s.dashed ? 2 : 0, 0.0);
}

//! A polyline through the finite points, broken where a value is not; clipped to the box.
void plot_line(cairo_t* cr, const Axes& ax, const std::vector<double>& xs, const std::vector<double>& ys,
               const LineStyle& style) {
  cairo_save(cr);
  ax.clip(cr);
  bool pen_down = false;
  for (std::size_t k = 0; k < std::min(xs.size(), ys.size()); ++k) {
    if (!std::isfinite(xs[k]) || !std::isfinite(ys[k])) {
      pen_down = false;
      continue;
    }
    if (pen_down) {
      cairo_line_to(cr, ax.px(xs[k]), ax.py(ys[k]));
    } else {
      cairo_move_to(cr, ax.px(xs[k]), ax.py(ys[k]));
      pen_down = true;
    }
  }
  apply(cr, style);
  cairo_stroke(cr);
  cairo_restore(cr);
}

struct LegendEntry {
  std::string label;
  LineStyle style;
};

enum class Corner { top_left, top_right, bottom_right };

void draw_legend(cairo_t* cr, const Axes& ax, const std::vector<LegendEntry>& entries, Corner corner) {
  if (entries.empty()) return;
  constexpr double pad = 8.0, swatch = 28.0, gap = 8.0, row = 20.0, inset = 10.0;
  double label_width = 0.0;
  for (const auto& e : entries) label_width = std::max(label_width, text_width(cr, e.label, kTickSize));
  const double w = pad + swatch + gap + label_width + pad;
  const double h = 2.0 * pad + row * static_cast<double>(entries.size()) - 6.0;
  const double x = corner == Corner::top_left ? ax.box.x + inset : ax.box.right() - inset - w;
  const double y = corner == Corner::bottom_right ? ax.box.bottom() - inset - h : ax.box.y + inset;
  cairo_save(cr);
  cairo_rectangle(cr, std::round(x) + 0.5, std::round(y) + 0.5, std::round(w), std::round(h));
  set_colour(cr, kWhite, 0.9);
  cairo_fill_preserve(cr);
  set_colour(cr, hex(0xbbbbbb));
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const double yc = y + pad + 7.0 + row * static_cast<double>(k);
    cairo_move_to(cr, x + pad, yc);
    cairo_line_to(cr, x + pad + swatch, yc);
    apply(cr, entries[k].style);
    cairo_stroke(cr);
    set_colour(cr, kInk);
    text(cr, entries[k].label, x + pad + swatch + gap, yc, 0.0, 0.5, kTickSize);
  }
  cairo_restore(cr);
}

void draw_title(cairo_t* cr, double width, const std::string& title, const std::string& subtitle) {
  set_colour(cr, kInk);
  text(cr, title, 0.5 * width, 30.0, 0.5, 1.0, kTitleSize, true);
  if (subtitle.empty()) return;
  set_colour(cr, kMutedInk);
  text(cr, subtitle, 0.5 * width, 52.0, 0.5, 1.0, kLabelSize);
}

// ---------------------------------------------------------------- canvas

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

//! A white image and its drawing context; `save` writes it as PNG.
class Canvas {
 public:
  Canvas(int width, int height)
      : width_(width),
        height_(height),
        surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height), cairo_surface_destroy),
        cr_(cairo_create(surface_.get()), cairo_destroy) {
    set_colour(cr(), kWhite);
    cairo_paint(cr());
  }
  [[nodiscard]] cairo_t* cr() const { return cr_.get(); }
  [[nodiscard]] double width() const { return width_; }
  [[nodiscard]] double height() const { return height_; }

  //! The image as PNG bytes (written to a file by the caller, whose writes are checked).
  [[nodiscard]] std::string png(const std::string& what) const {
    if (const cairo_status_t s = cairo_status(cr_.get()); s != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error("cannot draw the " + what + ": " + cairo_status_to_string(s));
    }
    cairo_surface_flush(surface_.get());
    std::string bytes;
    const auto append = [](void* closure, const unsigned char* data, unsigned int length) -> cairo_status_t {
      static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
      return CAIRO_STATUS_SUCCESS;
    };
    if (const cairo_status_t s = cairo_surface_write_to_png_stream(surface_.get(), append, &bytes);
        s != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error("cannot encode the " + what + " as PNG: " + cairo_status_to_string(s));
    }
    return bytes;
  }

 private:
  double width_, height_;
  SurfacePtr surface_;
  ContextPtr cr_;
};

// ---------------------------------------------------------------- belief figure parts

//! Cell masses as an image of blocks of bx × by cells, each coloured by its largest mass on the
//! scale 0 … `scale`, so that a hot cell never vanishes when cells are smaller than pixels.
//! Blocks start at cell (0, 0); image row 0 is the northernmost block row.
SurfacePtr belief_image(const Belief& belief, double scale, int bx, int by) {
  const Grid& g = belief.grid();
  const int w = (g.nx + bx - 1) / bx, h = (g.ny + by - 1) / by;
  SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), cairo_surface_destroy);
  cairo_surface_flush(img.get());
  unsigned char* data = cairo_image_surface_get_data(img.get());
  if (data == nullptr) throw std::runtime_error("cannot allocate a belief image");
  const int stride = cairo_image_surface_get_stride(img.get());
  const auto byte = [](double c) { return static_cast<std::uint32_t>(std::lround(c * 255.0)); };
  for (int r = 0; r < h; ++r) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(r) * stride);
    const int j0 = (h - 1 - r) * by, j1 = std::min(g.ny, j0 + by);
    for (int c = 0; c < w; ++c) {
      const int i0 = c * bx, i1 = std::min(g.nx, i0 + bx);
      double block_max = 0.0;
      for (int j = j0; j < j1; ++j) {
        for (int i = i0; i < i1; ++i) block_max = std::max(block_max, belief.mass(i, j));
      }
      const Rgb colour = viridis(block_max / scale);
      row[c] = 0xff000000u | byte(colour.r) << 16 | byte(colour.g) << 8 | byte(colour.b);
    }
  }
  cairo_surface_mark_dirty(img.get());
  return img;
}

void draw_heat_map(cairo_t* cr, const Axes& ax, const Belief& belief, double scale) {
  const Grid& g = belief.grid();
  const double cell_w = ax.px(g.x_min + g.cell_size) - ax.px(g.x_min);  // [px]
  const double cell_h = ax.py(g.y_min) - ax.py(g.y_min + g.cell_size);
  const int bx = std::max(1, static_cast<int>(std::ceil(1.0 / cell_w))),
            by = std::max(1, static_cast<int>(std::ceil(1.0 / cell_h)));
  const SurfacePtr img = belief_image(belief, scale, bx, by);
  const int rows = cairo_image_surface_get_height(img.get());
  cairo_save(cr);
  ax.clip(cr);  // a partial last block overshoots the grid's north and east edges
  cairo_translate(cr, ax.px(g.x_min), ax.py(g.y_min) - rows * by * cell_h);
  cairo_scale(cr, bx * cell_w, by * cell_h);
  cairo_set_source_surface(cr, img.get(), 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);  // cells as crisp squares
  cairo_paint(cr);
  cairo_restore(cr);
}

//! Vertical colour bar for 0 … `scale`, labelled in a power of ten when the values are small.
void draw_colour_bar(cairo_t* cr, Rect bar, double scale) {
  const int exponent = scale < 0.01 ? static_cast<int>(std::floor(std::log10(scale))) : 0;
  const double unit = std::pow(10.0, exponent);
  const Axes ax(bar, 0.0, 1.0, 0.0, scale / unit);
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0.0, bar.bottom(), 0.0, bar.y);
  for (int k = 0; k <= 32; ++k) {
    const double t = k / 32.0;
    const Rgb c = viridis(t);
    cairo_pattern_add_color_stop_rgb(gradient, t, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
  cairo_set_source(cr, gradient);
  cairo_fill(cr);
  cairo_pattern_destroy(gradient);
  draw_frame(cr, ax);

  const Ticks t = nice_ticks(0.0, scale / unit, std::max(3, static_cast<int>(bar.h / 70.0)));
  set_colour(cr, kFrame);
  for (const double v : t.values) {
    const double p = std::round(ax.py(v)) + 0.5;
    cairo_move_to(cr, bar.right() + 0.5, p);
    cairo_line_to(cr, bar.right() + kTickLength, p);
  }
  cairo_stroke(cr);
  set_colour(cr, kInk);
  double label_width = 0.0;
  for (const double v : t.values) {
    const std::string label = format_number(v, t.decimals);
    label_width = std::max(label_width, text_width(cr, label, kTickSize));
    text(cr, label, bar.right() + kTickLength + 4.0, ax.py(v), 0.0, 0.5, kTickSize);
  }
  const std::string title =
      exponent == 0 ? "probability per cell" : "probability per cell  [" + power_of_ten(exponent) + "]";
  text(cr, title, bar.right() + kTickLength + 4.0 + label_width + 10.0, bar.y + 0.5 * bar.h, 0.5, 0.0,
       kLabelSize, false, -std::numbers::pi / 2.0);
}

//! The path flown as a light line with a dark halo (legible over dark and bright cells), the
//! start as a circle and the vehicle as a triangle pointing along its heading.
void draw_path(cairo_t* cr, const Axes& ax, const std::vector<Pose>& poses, std::size_t last) {
  if (poses.empty()) return;
  last = std::min(last, poses.size() - 1);
  cairo_save(cr);
  ax.clip(cr);
  for (std::size_t k = 0; k <= last; ++k) cairo_line_to(cr, ax.px(poses[k].x), ax.py(poses[k].y));
  cairo_path_t* path = cairo_copy_path(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  set_colour(cr, hex(0x000000), 0.55);
  cairo_set_line_width(cr, 4.5);
  cairo_stroke(cr);
  cairo_append_path(cr, path);
  cairo_path_destroy(path);
  set_colour(cr, kWhite);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);

  const auto marker = [cr] {
    set_colour(cr, kWhite);
    cairo_fill_preserve(cr);
    set_colour(cr, hex(0x000000));
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  };
  const Pose& start = poses.front();
  cairo_new_sub_path(cr);
  cairo_arc(cr, ax.px(start.x), ax.py(start.y), 5.5, 0.0, 2.0 * std::numbers::pi);
  marker();

  // Pixel y grows downwards, so the heading turns the other way on screen.
  const Pose& now = poses[last];
  const double cx = ax.px(now.x), cy = ax.py(now.y), a = -now.heading;
  constexpr double tip = 12.0, back = 8.0, spread = 2.4;  // [px], [px], [rad]
  cairo_move_to(cr, cx + tip * std::cos(a), cy + tip * std::sin(a));
  cairo_line_to(cr, cx + back * std::cos(a + spread), cy + back * std::sin(a + spread));
  cairo_line_to(cr, cx + back * std::cos(a - spread), cy + back * std::sin(a - spread));
  cairo_close_path(cr);
  marker();
  cairo_restore(cr);
}

// ---------------------------------------------------------------- curve figure parts

struct Series {
  std::vector<double> time, conditional, first, cumulative;  //!< t_k [s], 1 − q_k, p_k, P_k
};

//! The detection record as plottable columns; P starts from P_0 = 0 at t = 0.
Series series_of(const MissionResult& result) {
  Series s;
  s.time.push_back(0.0);
  s.cumulative.push_back(0.0);
  for (const StepRecord& r : result.steps) {
    s.time.push_back(r.time);
    s.conditional.push_back(1.0 - r.no_detection);
    s.first.push_back(r.first_detection);
    s.cumulative.push_back(r.cumulative_pod);
  }
  return s;
}

double finite_max(const std::vector<double>& v, double fallback) {
  double m = fallback;
  for (const double x : v) {
    if (std::isfinite(x)) m = std::max(m, x);
  }
  return m;
}

//! The top corner for a legend: above the half of the curve that stays lower.
Corner quieter_top_corner(const std::vector<double>& xs, const std::vector<double>& ys) {
  if (xs.empty()) return Corner::top_right;
  const double middle = 0.5 * (xs.front() + xs.back());
  double left = 0.0, right = 0.0;
  for (std::size_t k = 0; k < std::min(xs.size(), ys.size()); ++k) {
    double& side = xs[k] < middle ? left : right;
    if (std::isfinite(ys[k])) side = std::max(side, ys[k]);
  }
  return right > left ? Corner::top_left : Corner::top_right;
}

double end_time(const MissionResult& result) { return result.steps.empty() ? 0.0 : result.steps.back().time; }

//! "P = 0.425 at 120 s", or "no scans".
std::string final_pod(const MissionResult& result) {
  if (result.steps.empty()) return "no scans";
  const StepRecord& last = result.steps.back();
  return "P = " + format_number(last.cumulative_pod, 3) + " at " + format_time(last.time);
}

}  // namespace

// ---------------------------------------------------------------- public figures

std::string belief_figure(const BeliefSnapshot& snapshot, const MissionResult& result,
                          const std::string& title) {
  const Belief& belief = snapshot.belief;
  const Grid& g = belief.grid();
  if (g.nx <= 0 || g.ny <= 0 || !(g.cell_size > 0.0) || belief.cell_mass().size() != g.cell_count()) {
    throw std::invalid_argument("belief figure: the belief has no valid grid (" +
                                std::to_string(belief.cell_mass().size()) + " masses for " +
                                std::to_string(g.nx) + " × " + std::to_string(g.ny) + " cells)");
  }
  const double peak = finite_max(belief.cell_mass(), 0.0);
  // All-zero belief: a nominal scale, so every cell gets the bottom colour.
  const double colour_scale = peak > 0.0 ? peak : 1.0;

  std::string subtitle = "t = " + format_time(snapshot.time);
  if (snapshot.step == 0) {
    subtitle += ", P = 0.000";
  } else if (snapshot.step >= 1 && static_cast<std::size_t>(snapshot.step) <= result.steps.size()) {
    subtitle +=
        ", P = " + format_number(result.steps[static_cast<std::size_t>(snapshot.step) - 1].cumulative_pod, 3);
  }
  if (!(peak > 0.0)) subtitle += ", no probability mass on the grid";
  // A path drawn in a drifting frame needs each pose's time: one scan record per pose after the start.
  const bool drifting = (result.frame_velocity[0] != 0.0 || result.frame_velocity[1] != 0.0) &&
                        result.poses.size() <= result.steps.size() + 1;
  if (drifting) subtitle += ", path drawn relative to the drifting grid";

  Canvas canvas(800, 700);
  cairo_t* cr = canvas.cr();
  draw_title(cr, canvas.width(), title, subtitle);

  // Equal aspect: the largest box of the grid's shape in the space left of the colour bar.
  const Rect space{92.0, 72.0, canvas.width() - 92.0 - 160.0, canvas.height() - 72.0 - 62.0};
  const double gw = g.x_max() - g.x_min, gh = g.y_max() - g.y_min;
  const double scale = std::min(space.w / gw, space.h / gh);
  const Rect box = snapped({space.x + 0.5 * (space.w - gw * scale), space.y + 0.5 * (space.h - gh * scale),
                            gw * scale, gh * scale});
  const Axes ax(box, g.x_min, g.x_max(), g.y_min, g.y_max());

  draw_heat_map(cr, ax, belief, colour_scale);
  if (snapshot.step >= 0) {
    const auto last = static_cast<std::size_t>(snapshot.step);
    if (drifting) {
      // The grid has moved with the mean drift since each scan: so has the band that scan swept.
      // Drawn in the grid's frame, the path lies on its bands.
      std::vector<Pose> relative(
          result.poses.begin(),
          result.poses.begin() + static_cast<std::ptrdiff_t>(std::min(last + 1, result.poses.size())));
      for (std::size_t k = 0; k < relative.size(); ++k) {
        const double t = k == 0 ? 0.0 : result.steps[k - 1].time;
        relative[k].x += result.frame_velocity[0] * (snapshot.time - t);
        relative[k].y += result.frame_velocity[1] * (snapshot.time - t);
      }
      draw_path(cr, ax, relative, last);
    } else {
      draw_path(cr, ax, result.poses, last);
    }
  }
  draw_frame(cr, ax);
  const Ticks xt = nice_ticks(g.x_min, g.x_max(), std::max(3, static_cast<int>(box.w / 90.0)));
  const Ticks yt = nice_ticks(g.y_min, g.y_max(), std::max(3, static_cast<int>(box.h / 70.0)));
  draw_x_axis(cr, ax, xt, "x east [m]");
  draw_y_axis(cr, ax, yt, "y north [m]", 62.0);
  draw_colour_bar(cr, snapped({box.right() + 24.0, box.y, 18.0, box.h}), colour_scale);
  return canvas.png("belief figure");
}

std::string detection_curves_figure(const MissionResult& result, const std::string& title) {
  Canvas canvas(900, 700);
  cairo_t* cr = canvas.cr();
  draw_title(cr, canvas.width(), title, final_pod(result));

  const Series s = series_of(result);
  const double t_end = end_time(result);
  const double left = 84.0, right = canvas.width() - 28.0, top = 74.0, bottom = canvas.height() - 62.0;
  const double gap = 22.0, panel_h = 0.5 * (bottom - top - gap);

  // Top: per-scan probabilities, Fig. 4e.
  const double y_top = nice_upper(std::max(finite_max(s.conditional, 0.0), finite_max(s.first, 0.0)), 5);
  const Axes upper(snapped({left, top, right - left, panel_h}), 0.0, t_end, 0.0, y_top);
  const Ticks tt = nice_ticks(upper.x_lo, upper.x_hi, 10), ut = nice_ticks(0.0, y_top, 5);
  draw_gridlines(cr, upper, tt, ut);
  const std::vector<double> scan_times(s.time.begin() + 1, s.time.end());
  const LineStyle conditional{kPalette[0], false, 2.0}, first{kPalette[1], true, 2.0};
  plot_line(cr, upper, scan_times, s.conditional, conditional);
  plot_line(cr, upper, scan_times, s.first, first);
  draw_frame(cr, upper);
  draw_x_axis(cr, upper, tt, "");
  draw_y_axis(cr, upper, ut, "probability per scan", 62.0);
  draw_legend(
      cr, upper,
      {{"1 − qₖ  detection at scan k if none before", conditional}, {"pₖ  first detection at scan k", first}},
      quieter_top_corner(scan_times, s.conditional));

  // Bottom: cumulative probability of detection, Fig. 4f.
  const Axes lower(snapped({left, top + panel_h + gap, right - left, panel_h}), 0.0, t_end, 0.0, 1.0);
  const Ticks lt = nice_ticks(0.0, 1.0, 5);
  draw_gridlines(cr, lower, tt, lt);
  const LineStyle cumulative{kPalette[2], false, 2.4};
  plot_line(cr, lower, s.time, s.cumulative, cumulative);
  draw_frame(cr, lower);
  draw_x_axis(cr, lower, tt, "time [s]");
  draw_y_axis(cr, lower, lt, "cumulative probability", 62.0);
  draw_legend(cr, lower, {{"Pₖ  detected by scan k", cumulative}}, Corner::bottom_right);
  return canvas.png("detection curves");
}

std::string pod_comparison_figure(const std::vector<std::pair<std::string, const MissionResult*>>& runs,
                                  const std::string& title) {
  double t_end = 0.0;
  for (const auto& [name, run] : runs) {
    if (run == nullptr) throw std::invalid_argument("POD comparison: run '" + name + "' is null");
    t_end = std::max(t_end, end_time(*run));
  }
  Canvas canvas(900, 600);
  cairo_t* cr = canvas.cr();
  draw_title(cr, canvas.width(), title, "cumulative probability of detection");

  const Axes ax(snapped({84.0, 74.0, canvas.width() - 84.0 - 28.0, canvas.height() - 74.0 - 62.0}), 0.0,
                t_end, 0.0, 1.0);
  const Ticks xt = nice_ticks(ax.x_lo, ax.x_hi, 10), yt = nice_ticks(0.0, 1.0, 5);
  draw_gridlines(cr, ax, xt, yt);
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    // Colours first; dashes once they are used up.
    const LineStyle style{kPalette[k % kPalette.size()], (k / kPalette.size()) % 2 == 1, 2.4};
    const Series s = series_of(*runs[k].second);
    plot_line(cr, ax, s.time, s.cumulative, style);
    legend.push_back({runs[k].first + "  (" + final_pod(*runs[k].second) + ")", style});
  }
  draw_frame(cr, ax);
  draw_x_axis(cr, ax, xt, "time [s]");
  draw_y_axis(cr, ax, yt, "Pₖ  cumulative probability", 62.0);
  draw_legend(cr, ax, legend, Corner::bottom_right);
  return canvas.png("P_k comparison");
}

std::string evaluation_figure(const Evaluation& e, const std::string& title) {
  const double t_end = e.time.empty() ? 1.0 : e.time.back();
  Canvas canvas(900, 600);
  cairo_t* cr = canvas.cr();
  draw_title(cr, canvas.width(), title,
             std::to_string(e.trials) + " Monte Carlo trials against the filter's prediction");
  const Axes ax(snapped({84.0, 74.0, canvas.width() - 84.0 - 28.0, canvas.height() - 74.0 - 62.0}), 0.0,
                t_end, 0.0, 1.0);
  const Ticks xt = nice_ticks(ax.x_lo, ax.x_hi, 10), yt = nice_ticks(0.0, 1.0, 5);
  draw_gridlines(cr, ax, xt, yt);
  // The empirical band, filled.
  if (!e.time.empty()) {
    cairo_move_to(cr, ax.px(0.0), ax.py(0.0));
    for (std::size_t k = 0; k < e.time.size(); ++k) cairo_line_to(cr, ax.px(e.time[k]), ax.py(e.upper[k]));
    for (std::size_t k = e.time.size(); k-- > 0;) cairo_line_to(cr, ax.px(e.time[k]), ax.py(e.lower[k]));
    cairo_close_path(cr);
    set_colour(cr, kPalette[1], 0.25);
    cairo_fill(cr);
  }
  const LineStyle predicted{kPalette[0], false, 2.2}, empirical{kPalette[1], true, 1.6};
  std::vector<double> t{0.0}, pred{0.0}, emp{0.0};
  t.insert(t.end(), e.time.begin(), e.time.end());
  pred.insert(pred.end(), e.predicted.begin(), e.predicted.end());
  emp.insert(emp.end(), e.empirical.begin(), e.empirical.end());
  plot_line(cr, ax, t, pred, predicted);
  plot_line(cr, ax, t, emp, empirical);
  draw_frame(cr, ax);
  draw_x_axis(cr, ax, xt, "time [s]");
  draw_y_axis(cr, ax, yt, "cumulative probability of detection", 62.0);
  draw_legend(cr, ax,
              {{"predicted by the filter (Pₖ)", predicted},
               {"detected in the trials (shaded: 95 % band)", empirical}},
              Corner::bottom_right);
  return canvas.png("evaluation figure");
}

}  // namespace castaway
