#pragma once
// Internal to castaway::report: a small plotting layer on cairo, for the figures of figures.cpp:
// colours (viridis, a line palette, the vehicles' colours), text, nice ticks, axes, lines, legends and
// a canvas that encodes itself as PNG bytes.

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
#include <string_view>
#include <vector>

namespace castaway::plot {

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

inline void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

//! Viridis (perceptually uniform, readable in grey and by the colour-blind), sampled at nine
//! points and interpolated linearly. t ∈ [0, 1]; NaN counts as 0.
inline Rgb viridis(double t) {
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

//! `s` with every byte that does not begin or continue a UTF-8 character (RFC 3629: no overlong
//! form, no surrogate, at most U+10FFFF) and every control character replaced by U+FFFD: cairo
//! refuses such text and would fail the whole figure for one odd byte in a searcher's name.
inline std::string drawable(std::string_view s) {
  static constexpr std::string_view replacement = "\uFFFD";
  std::string out;
  out.reserve(s.size());
  std::size_t k = 0;
  while (k < s.size()) {
    const auto lead = static_cast<unsigned char>(s[k]);
    const std::size_t length = lead < 0x80                    ? 1
                               : lead >= 0xc2 && lead <= 0xdf ? 2
                               : lead >= 0xe0 && lead <= 0xef ? 3
                               : lead >= 0xf0 && lead <= 0xf4 ? 4
                                                              : 0;
    bool valid = length > 0 && k + length <= s.size();
    std::uint32_t code = length == 1 ? lead : lead & (0x7fu >> length);
    for (std::size_t c = 1; valid && c < length; ++c) {
      const auto next = static_cast<unsigned char>(s[k + c]);
      valid = (next & 0xc0u) == 0x80u;
      code = code << 6 | (next & 0x3fu);
    }
    valid = valid && !(length == 3 && (code < 0x800 || (code >= 0xd800 && code <= 0xdfff))) &&
            !(length == 4 && (code < 0x10000 || code > 0x10ffff));
    const bool control = valid && (code < 0x20 || (code >= 0x7f && code <= 0x9f));
    if (valid && !control) {
      out.append(s.substr(k, length));
      k += length;
    } else {
      out.append(replacement);
      k += valid ? length : 1;
    }
  }
  return out;
}

inline void select_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

inline double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false) {
  select_font(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, drawable(s).c_str(), &e);
  return e.x_advance;
}

//! Draws UTF-8 text in the current colour with its anchor at (x, y) [px]. ax: 0 left, 0.5 centre,
//! 1 right; ay: 0 top of the capitals, 0.5 their middle, 1 baseline. `angle` turns it about the anchor.
//! What is not drawable (see drawable()) shows as U+FFFD.
inline void text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double size,
                 bool bold = false, double angle = 0.0) {
  const double width = text_width(cr, s, size, bold);
  const double cap_height = 0.73 * size;  // DejaVu Sans
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -ax * width, (1.0 - ay) * cap_height);
  cairo_show_text(cr, drawable(s).c_str());
  cairo_restore(cr);
}

//! Fixed-point with a true minus sign and no "−0".
inline std::string format_number(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", decimals, v);
  std::string s = buf.data();
  if (!s.empty() && s.front() == '-') s.replace(0, 1, "\u2212");
  return s;
}

//! "×10⁻³" for exponent −3.
inline std::string power_of_ten(int exponent) {
  static const std::array<const char*, 10> digits{"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = "×10";
  if (exponent < 0) s += "⁻";
  for (const char c : std::to_string(std::abs(exponent))) s += digits[static_cast<std::size_t>(c - '0')];
  return s;
}

//! Seconds without a useless ".0".
inline std::string format_time(double t) {
  return format_number(t, std::abs(t - std::round(t)) < 1e-9 ? 0 : 1) + " s";
}

// ---------------------------------------------------------------- ticks and axes

struct Ticks {
  std::vector<double> values;
  double step = 1.0;
  int decimals = 0;  //!< enough to tell neighbouring ticks apart
};

//! The smallest of 1, 2, 5 × 10ⁿ that cuts `range` into at most about `target` intervals.
inline double nice_step(double range, int target) {
  if (!(range > 0.0) || !std::isfinite(range)) return 1.0;
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw * (1.0 - 1e-9)) return m * magnitude;
  }
  return 10.0 * magnitude;
}

inline Ticks nice_ticks(double lo, double hi, int target) {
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
inline double nice_upper(double data_max, int target) {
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
inline Rect snapped(Rect r) { return {std::round(r.x), std::round(r.y), std::round(r.w), std::round(r.h)}; }

inline void draw_frame(cairo_t* cr, const Axes& ax) {
  set_colour(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, ax.box.x - 0.5, ax.box.y - 0.5, ax.box.w + 1.0, ax.box.h + 1.0);
  cairo_stroke(cr);
}

inline void draw_gridlines(cairo_t* cr, const Axes& ax, const Ticks& xt, const Ticks& yt) {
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
inline void draw_x_axis(cairo_t* cr, const Axes& ax, const Ticks& t, const std::string& title) {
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
inline void draw_y_axis(cairo_t* cr, const Axes& ax, const Ticks& t, const std::string& title,
                        double title_offset) {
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
  //! Drawn over a dark halo 2.5 px wider, as the paths on the belief maps are: legible over dark
  //! and bright cells alike, and white lines stay visible on white.
  bool halo = false;
};

//! The halo under a haloed line: translucent black.
constexpr Rgb kHalo = hex(0x000000);
constexpr double kHaloAlpha = 0.55, kHaloExtraWidth = 2.5;  // [1], [px]

inline void apply(cairo_t* cr, const LineStyle& s) {
  set_colour(cr, s.colour);
  cairo_set_line_width(cr, s.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, s.dashed ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
  static constexpr std::array<double, 2> dash{7.0, 4.0};
  cairo_set_dash(cr, dash.data(), s.dashed ? 2 : 0, 0.0);
}

//! Strokes the current path in `s`, its halo first if it has one; the path is consumed.
inline void stroke(cairo_t* cr, const LineStyle& s) {
  if (s.halo) {
    cairo_path_t* path = cairo_copy_path(cr);
    apply(cr, s);
    set_colour(cr, kHalo, kHaloAlpha);
    cairo_set_line_width(cr, s.width + kHaloExtraWidth);
    cairo_stroke(cr);
    cairo_append_path(cr, path);
    cairo_path_destroy(path);
  }
  apply(cr, s);
  cairo_stroke(cr);
}

//! The line of the k-th vehicle of a team (0-based), the same on the belief maps and the detection
//! curves: the first white as a lone vehicle has always been drawn, then the palette's colours
//! that stand out from viridis and from the team's green Pₖ curve; dashed once they are used up.
inline LineStyle vehicle_style(std::size_t k) {
  static constexpr std::array<Rgb, 5> after_the_first{kPalette[3], kPalette[1], kPalette[4], kPalette[0],
                                                      kPalette[5]};
  static constexpr std::size_t colours = after_the_first.size() + 1;
  const Rgb colour = k % colours == 0 ? kWhite : after_the_first[k % colours - 1];
  return {colour, (k / colours) % 2 == 1, 2.0, true};
}

//! A polyline through the finite points, broken where a value is not; clipped to the box.
inline void plot_line(cairo_t* cr, const Axes& ax, const std::vector<double>& xs,
                      const std::vector<double>& ys, const LineStyle& style) {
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
  stroke(cr, style);
  cairo_restore(cr);
}

struct LegendEntry {
  std::string label;
  LineStyle style;
};

enum class Corner { top_left, top_right, bottom_right, bottom_left };

namespace legend_layout {
constexpr double pad = 8.0, swatch = 28.0, gap = 8.0, row = 20.0, inset = 10.0;  // [px]
}

//! Where draw_legend puts the box of `entries` in `corner` of the axes' box [px].
inline Rect legend_box(cairo_t* cr, const Axes& ax, const std::vector<LegendEntry>& entries, Corner corner) {
  using namespace legend_layout;
  double label_width = 0.0;
  for (const auto& e : entries) label_width = std::max(label_width, text_width(cr, e.label, kTickSize));
  const double w = pad + swatch + gap + label_width + pad;
  const double h = 2.0 * pad + row * static_cast<double>(entries.size()) - 6.0;
  const bool left = corner == Corner::top_left || corner == Corner::bottom_left;
  const bool bottom = corner == Corner::bottom_right || corner == Corner::bottom_left;
  return {left ? ax.box.x + inset : ax.box.right() - inset - w,
          bottom ? ax.box.bottom() - inset - h : ax.box.y + inset, w, h};
}

inline void draw_legend(cairo_t* cr, const Axes& ax, const std::vector<LegendEntry>& entries, Corner corner) {
  if (entries.empty()) return;
  using namespace legend_layout;
  const Rect box = legend_box(cr, ax, entries, corner);
  const double x = box.x, y = box.y, w = box.w, h = box.h;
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
    stroke(cr, entries[k].style);
    set_colour(cr, kInk);
    text(cr, entries[k].label, x + pad + swatch + gap, yc, 0.0, 0.5, kTickSize);
  }
  cairo_restore(cr);
}

inline void draw_title(cairo_t* cr, double width, const std::string& title, const std::string& subtitle) {
  set_colour(cr, kInk);
  text(cr, title, 0.5 * width, 30.0, 0.5, 1.0, kTitleSize, true);
  if (subtitle.empty()) return;
  set_colour(cr, kMutedInk);
  text(cr, subtitle, 0.5 * width, 52.0, 0.5, 1.0, kLabelSize);
}

// ---------------------------------------------------------------- canvas

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

//! An image surface as PNG bytes; throws std::runtime_error naming `what` when cairo cannot encode it.
inline std::string png_bytes(cairo_surface_t* surface, const std::string& what) {
  std::string bytes;
  const auto append = [](void* closure, const unsigned char* data, unsigned int length) -> cairo_status_t {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  if (const cairo_status_t s = cairo_surface_write_to_png_stream(surface, append, &bytes);
      s != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot encode the " + what + " as PNG: " + cairo_status_to_string(s));
  }
  return bytes;
}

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
    return png_bytes(surface_.get(), what);
  }

 private:
  double width_, height_;
  SurfacePtr surface_;
  ContextPtr cr_;
};

}  // namespace castaway::plot
