//! PNG figures drawn with cairo: belief heat maps (the paper's Fig. 4a–d) and detection curves
//! (Fig. 4e–f, 5c, 8), on the plotting layer of plot.hpp: the parts of each figure, then the figures.

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "castaway/core/regions.hpp"
#include "castaway/report/geo_outputs.hpp"
#include "castaway/report/graticule.hpp"
#include "castaway/report/report.hpp"
#include "plot.hpp"

namespace castaway {
namespace {

using namespace plot;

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

//! The path flown in the vehicle's line (light or coloured, over a dark halo: legible over dark and
//! bright cells), the start as a circle and the vehicle as a triangle pointing along its heading,
//! both filled in its colour. A vehicle that has not launched yet waits at its start: the circle only.
void draw_path(cairo_t* cr, const Axes& ax, const std::vector<Pose>& poses, std::size_t last,
               const LineStyle& style, bool launched) {
  if (poses.empty()) return;
  last = std::min(last, poses.size() - 1);
  cairo_save(cr);
  ax.clip(cr);
  if (launched) {
    for (std::size_t k = 0; k <= last; ++k) cairo_line_to(cr, ax.px(poses[k].x), ax.py(poses[k].y));
    stroke(cr, style);
  }

  cairo_set_dash(cr, nullptr, 0, 0.0);  // the markers' outlines are whole for a dashed path too
  const auto marker = [cr, &style] {
    set_colour(cr, style.colour);
    cairo_fill_preserve(cr);
    set_colour(cr, hex(0x000000));
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  };
  const Pose& start = poses.front();
  cairo_new_sub_path(cr);
  cairo_arc(cr, ax.px(start.x), ax.py(start.y), 5.5, 0.0, 2.0 * std::numbers::pi);
  marker();
  if (launched) {
    // Pixel y grows downwards, so the heading turns the other way on screen.
    const Pose& now = poses[last];
    const double cx = ax.px(now.x), cy = ax.py(now.y), a = -now.heading;
    constexpr double tip = 12.0, back = 8.0, spread = 2.4;  // [px], [px], [rad]
    cairo_move_to(cr, cx + tip * std::cos(a), cy + tip * std::sin(a));
    cairo_line_to(cr, cx + back * std::cos(a + spread), cy + back * std::sin(a + spread));
    cairo_line_to(cr, cx + back * std::cos(a - spread), cy + back * std::sin(a - spread));
    cairo_close_path(cr);
    marker();
  }
  cairo_restore(cr);
}

//! Whether the searcher of `track` is flying or has flown by step `last`: it scanned at one of the
//! steps 1 … max(last, 1) (at the start, whether it flies from the start). A track without its
//! flags, as built by hand, flies from the start.
bool launched_by(const Track& track, std::size_t last) {
  if (track.scanned.empty()) return true;
  const auto end = track.scanned.begin() + static_cast<std::ptrdiff_t>(std::min(
                                               std::max<std::size_t>(last, 1), track.scanned.size()));
  return std::find(track.scanned.begin(), end, true) != end;
}

//! The name a legend gives the `index`-th searcher of a team: its own, or its place if it has none.
std::string searcher_label(const Track& track, std::size_t index) {
  return track.searcher.empty() ? "searcher " + std::to_string(index + 1) : track.searcher;
}

//! How much of a figure a legend would hide in each corner of the axes: weighted points [px] under
//! each corner's box add up, and the corner that hides least takes the legend.
class LegendPlacer {
 public:
  LegendPlacer(cairo_t* cr, const Axes& ax, const std::vector<LegendEntry>& entries) : ax_(ax) {
    for (std::size_t c = 0; c < kCorners.size(); ++c) boxes_[c] = legend_box(cr, ax, entries, kCorners[c]);
  }

  void add(double px, double py, double weight) {
    for (std::size_t c = 0; c < kCorners.size(); ++c) hidden_[c] += under(c, px, py) ? weight : 0.0;
  }

  //! The polyline through the finite points (xs, ys) [data], sampled about every 3 px, so that a leg
  //! crossing a corner counts however few scans it has; `weight` in all.
  void add_line(const std::vector<double>& xs, const std::vector<double>& ys, double weight) {
    std::array<double, 4> hidden{};
    double samples = 0.0;
    const auto sample = [&](double px, double py) {
      samples += 1.0;
      for (std::size_t c = 0; c < kCorners.size(); ++c) hidden[c] += under(c, px, py) ? 1.0 : 0.0;
    };
    bool pen_down = false;
    double x0 = 0.0, y0 = 0.0;
    for (std::size_t k = 0; k < std::min(xs.size(), ys.size()); ++k) {
      if (!std::isfinite(xs[k]) || !std::isfinite(ys[k])) {
        pen_down = false;
        continue;
      }
      const double x1 = ax_.px(xs[k]), y1 = ax_.py(ys[k]);
      if (pen_down) {
        const double n = std::clamp(std::ceil(std::hypot(x1 - x0, y1 - y0) / 3.0), 1.0, 1e4);
        for (double i = 1.0; i <= n; i += 1.0) sample(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n);
      } else {
        sample(x1, y1);
      }
      pen_down = true;
      x0 = x1;
      y0 = y1;
    }
    if (samples == 0.0) return;
    for (std::size_t c = 0; c < kCorners.size(); ++c) hidden_[c] += weight * hidden[c] / samples;
  }

  //! The first of `preferred` that hides least.
  [[nodiscard]] Corner best(std::initializer_list<Corner> preferred) const {
    Corner chosen = *preferred.begin();
    double least = std::numeric_limits<double>::infinity();
    for (const Corner corner : preferred) {
      const auto c =
          static_cast<std::size_t>(std::find(kCorners.begin(), kCorners.end(), corner) - kCorners.begin());
      if (hidden_[c] < least) {
        least = hidden_[c];
        chosen = corner;
      }
    }
    return chosen;
  }

 private:
  [[nodiscard]] bool under(std::size_t c, double px, double py) const {
    const Rect& b = boxes_[c];
    return px >= b.x && px <= b.right() && py >= b.y && py <= b.bottom();
  }

  static constexpr std::array<Corner, 4> kCorners{Corner::top_left, Corner::top_right, Corner::bottom_right,
                                                  Corner::bottom_left};
  Axes ax_;
  std::array<Rect, 4> boxes_{};
  std::array<double, 4> hidden_{};
};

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

//! The rings of `polygons` as one cairo path (even-odd fill: holes stay open), vertices clamped far
//! outside the plot so that cairo's fixed-point coordinates cannot overflow.
void area_path(cairo_t* cr, const Axes& ax, std::span<const Polygon> polygons) {
  constexpr double kFar = 1e6;  // [px]
  const auto ring = [&](const std::vector<std::array<double, 2>>& vertices) {
    cairo_new_sub_path(cr);
    for (const auto& v : vertices)
      cairo_line_to(cr, std::clamp(ax.px(v[0]), -kFar, kFar), std::clamp(ax.py(v[1]), -kFar, kFar));
    cairo_close_path(cr);
  };
  for (const Polygon& polygon : polygons) {
    ring(polygon.outer);
    for (const auto& hole : polygon.holes) ring(hole);
  }
}

//! The outlines of the smallest regions holding 50, 90 and 95 % of the probability (kRegionLevels:
//! red, pink dashed, cyan dotted, as search.kml draws them), inside the axes.
void draw_regions(cairo_t* cr, const Axes& ax, const Belief& belief) {
  static constexpr std::uint32_t kColours[] = {0xff3030, 0xff66ff, 0x66ffff};
  static constexpr double kDashes[][2] = {{1.0, 0.0}, {6.0, 3.0}, {2.0, 2.5}};
  const auto regions = probability_regions(belief, kRegionLevels);
  cairo_save(cr);
  ax.clip(cr);
  cairo_set_line_width(cr, 1.3);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    cairo_new_path(cr);
    area_path(cr, ax, regions[r].polygons);
    set_colour(cr, hex(kColours[r % 3]));
    cairo_set_dash(cr, kDashes[r % 3], r % 3 == 0 ? 0 : 2, 0.0);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

//! Land filled grey, no-fly zones outlined red over a light red fill, inside the axes.
void draw_areas(cairo_t* cr, const Axes& ax, const MapAreas& areas) {
  cairo_save(cr);
  ax.clip(cr);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  if (areas.land != nullptr) {
    cairo_new_path(cr);
    area_path(cr, ax, areas.land->polygons());
    set_colour(cr, hex(0x8c8c8c), 0.75);  // mass stranded at the coast still shows through
    cairo_fill(cr);
  }
  for (const NoFlyZone& zone : areas.no_fly) {
    cairo_new_path(cr);
    area_path(cr, ax, zone.area.polygons());
    set_colour(cr, hex(0xd62728), 0.18);
    cairo_fill_preserve(cr);
    set_colour(cr, hex(0xd62728));
    cairo_set_line_width(cr, 2.0);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

namespace {

//! The graticule over the map: thin grey parallels and meridians, each labelled on a light box just
//! inside the edge where GraticuleLine::label_at puts it (meridians north, parallels west).
void draw_graticule(cairo_t* cr, const Axes& ax, const Grid& grid, const geo::LocalFrame& frame) {
  const Graticule graticule = graticule_lines(grid, frame);
  constexpr double kFar = 1e6;  // [px], as area_path: far outside, but within cairo's fixed point
  cairo_save(cr);
  ax.clip(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, 1.0);
  set_colour(cr, hex(0xc8c8c8), 0.8);
  for (const auto* lines : {&graticule.parallels, &graticule.meridians}) {
    for (const GraticuleLine& line : *lines) {
      cairo_new_sub_path(cr);
      for (const auto& p : line.points) {
        cairo_line_to(cr, std::clamp(ax.px(p[0]), -kFar, kFar), std::clamp(ax.py(p[1]), -kFar, kFar));
      }
    }
  }
  cairo_stroke(cr);
  constexpr double size = 11.0, pad = 2.5, inset = 3.0;  // [px]
  std::vector<Rect> drawn;  // label boxes so far: a label that would overlap one is left out
  const auto label = [&](const GraticuleLine& line) {
    if (!line.label_at) return;
    const double w = text_width(cr, line.label, size), h = 0.73 * size;
    const double px = ax.px((*line.label_at)[0]), py = ax.py((*line.label_at)[1]);
    // Just inside the edge the line meets, centred on the line.
    double left = px - 0.5 * w, top = py - 0.5 * h;
    switch (line.label_edge) {
      case MapEdge::west:
        left = ax.box.x + inset + pad;
        break;
      case MapEdge::east:
        left = ax.box.right() - inset - pad - w;
        break;
      case MapEdge::north:
        top = ax.box.y + inset + pad;
        break;
      case MapEdge::south:
        top = ax.box.bottom() - inset - pad - h;
        break;
    }
    cairo_rectangle(cr, left - pad, top - pad, w + 2.0 * pad, h + 2.0 * pad);
    set_colour(cr, kWhite, 0.75);
    cairo_fill(cr);
    set_colour(cr, kInk);
    text(cr, line.label, left, top, 0.0, 0.0, size);
  };
  for (const GraticuleLine& line : graticule.parallels) label(line);
  for (const GraticuleLine& line : graticule.meridians) label(line);
  cairo_restore(cr);
}

}  // namespace

std::string belief_figure(const BeliefSnapshot& snapshot, const MissionResult& result,
                          const std::string& title, const MapAreas& areas) {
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
  // A path drawn in a drifting frame needs the grid's origin at each pose and at the snapshot.
  const std::size_t pose_count = result.tracks.empty() ? 0 : result.tracks.front().poses.size();
  const bool drifting = result.grid_moved() && result.grid_origins.size() == pose_count &&
                        static_cast<std::size_t>(snapshot.step) < result.grid_origins.size();
  if (drifting) subtitle += ", path drawn relative to the drifting grid";
  if (areas.land != nullptr) subtitle += ", land grey";
  if (!areas.no_fly.empty()) subtitle += ", no-fly zones red";
  if (areas.regions) subtitle += ", regions of 50/90/95 %: red, pink, cyan";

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
  draw_areas(cr, ax, areas);
  if (areas.frame != nullptr) draw_graticule(cr, ax, g, *areas.frame);
  if (areas.regions) draw_regions(cr, ax, belief);
  // Each vehicle of the team in its own line, named in a legend when there are several.
  if (snapshot.step >= 0) {
    const auto last = static_cast<std::size_t>(snapshot.step);
    std::vector<std::vector<Pose>> paths;  // as drawn: up to the snapshot, in the grid's frame
    std::vector<bool> launched;
    for (const Track& track : result.tracks) {
      std::vector<Pose>& path = paths.emplace_back(
          track.poses.begin(),
          track.poses.begin() + static_cast<std::ptrdiff_t>(std::min(last + 1, track.poses.size())));
      if (drifting && track.poses.size() == pose_count) {
        // The grid has moved with the mean drift since each scan: so has the band that scan swept.
        // Drawn in the grid's frame, the path lies on its bands.
        const auto& now = result.grid_origins[last];
        for (std::size_t k = 0; k < path.size(); ++k) {
          path[k].x += now[0] - result.grid_origins[k][0];
          path[k].y += now[1] - result.grid_origins[k][1];
        }
      }
      launched.push_back(launched_by(track, last));
    }
    for (std::size_t v = 0; v < paths.size(); ++v) {
      draw_path(cr, ax, paths[v], last, vehicle_style(v), launched[v]);
    }
    if (result.tracks.size() >= 2) {
      std::vector<LegendEntry> legend;
      for (std::size_t v = 0; v < result.tracks.size(); ++v) {
        legend.push_back({searcher_label(result.tracks[v], v) + (launched[v] ? "" : "  (not launched yet)"),
                          vehicle_style(v)});
      }
      // The legend goes where it hides the least of the belief's mass and of the paths.
      LegendPlacer placer(cr, ax, legend);
      double total = 0.0;
      for (const double m : belief.cell_mass()) total += std::isfinite(m) && m > 0.0 ? m : 0.0;
      for (int j = 0; total > 0.0 && j < g.ny; ++j) {
        for (int i = 0; i < g.nx; ++i) {
          const double m = belief.mass(i, j);
          if (!(m > 0.0) || !std::isfinite(m)) continue;
          placer.add(ax.px(g.center_x(i)), ax.py(g.center_y(j)), m / total);
        }
      }
      for (const auto& path : paths) {
        std::vector<double> xs, ys;
        for (const Pose& p : path) {
          xs.push_back(p.x);
          ys.push_back(p.y);
        }
        placer.add_line(xs, ys, 1.0);
      }
      draw_legend(
          cr, ax, legend,
          placer.best({Corner::top_right, Corner::top_left, Corner::bottom_right, Corner::bottom_left}));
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
  std::vector<LegendEntry> legend{{"Pₖ  detected by scan k", cumulative}};
  // A team: each vehicle's share of Pₖ, Σ of its shares of p_1 … p_k, in its colour of the belief
  // maps; under the team's curve, which is their sum. A track without one share per scan (built by
  // hand) has none to draw.
  std::vector<std::vector<double>> shares;
  if (result.tracks.size() >= 2) {
    for (std::size_t v = 0; v < result.tracks.size(); ++v) {
      const Track& track = result.tracks[v];
      if (result.steps.empty() || track.detected.size() != result.steps.size()) continue;
      std::vector<double>& share = shares.emplace_back(1, 0.0);
      for (const double d : track.detected) share.push_back(share.back() + d);
      plot_line(cr, lower, s.time, share, vehicle_style(v));
      legend.push_back({searcher_label(track, v) + " share", vehicle_style(v)});
    }
  }
  plot_line(cr, lower, s.time, s.cumulative, cumulative);
  draw_frame(cr, lower);
  draw_x_axis(cr, lower, tt, "time [s]");
  draw_y_axis(cr, lower, lt, "cumulative probability", 62.0);
  Corner corner = Corner::bottom_right;
  if (!shares.empty()) {
    // The shares end low, where a lone Pₖ leaves the bottom right free: the corner that hides least.
    LegendPlacer placer(cr, lower, legend);
    placer.add_line(s.time, s.cumulative, 1.0);
    for (const auto& share : shares) placer.add_line(s.time, share, 1.0);
    corner = placer.best({Corner::bottom_right, Corner::top_left, Corner::top_right, Corner::bottom_left});
  }
  draw_legend(cr, lower, legend, corner);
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
