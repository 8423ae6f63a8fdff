// PNG figures: PNG images of the promised size, and the heat map shows the belief the
// right way up with the colour scale's ends where they belong; a team's vehicles each in their
// own colour, on the maps and as their shares of the detection curve.

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/report/graticule.hpp"
#include "castaway/report/overlay.hpp"
#include "castaway/report/report.hpp"

namespace castaway {
namespace {

namespace fs = std::filesystem;

using Rgb = std::array<int, 3>;
constexpr Rgb kColormapTop{0xfd, 0xe7, 0x25};     // viridis at 1
constexpr Rgb kColormapBottom{0x44, 0x01, 0x54};  // viridis at 0

bool near(const Rgb& a, const Rgb& b, int tolerance = 3) {
  for (std::size_t c = 0; c < 3; ++c) {
    if (std::abs(a[c] - b[c]) > tolerance) return false;
  }
  return true;
}

class Image {
 public:
  explicit Image(const fs::path& png)
      : surface_(cairo_image_surface_create_from_png(png.c_str()), cairo_surface_destroy) {}
  [[nodiscard]] bool ok() const { return cairo_surface_status(surface_.get()) == CAIRO_STATUS_SUCCESS; }
  [[nodiscard]] int width() const { return cairo_image_surface_get_width(surface_.get()); }
  [[nodiscard]] int height() const { return cairo_image_surface_get_height(surface_.get()); }
  //! Opaque figures: premultiplied ARGB equals plain RGB.
  [[nodiscard]] Rgb pixel(int x, int y) const {
    const unsigned char* row =
        cairo_image_surface_get_data(surface_.get()) +
        static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(surface_.get());
    const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(row)[x];
    return {static_cast<int>((v >> 16) & 0xff), static_cast<int>((v >> 8) & 0xff),
            static_cast<int>(v & 0xff)};
  }
  //! Opacity of a pixel, 0 … 255 (cairo reads a PNG's alpha into the top byte).
  [[nodiscard]] int alpha(int x, int y) const {
    const unsigned char* row =
        cairo_image_surface_get_data(surface_.get()) +
        static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(surface_.get());
    return static_cast<int>(reinterpret_cast<const std::uint32_t*>(row)[x] >> 24);
  }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
};

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("castaway_figures_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

//! Writes a figure's bytes to `png`, to read them back as an image.
void save(const fs::path& png, const std::string& bytes) { std::ofstream(png, std::ios::binary) << bytes; }

bool has_png_signature(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<char, 8> head{};
  in.read(head.data(), head.size());
  return in && std::string(head.data(), head.size()) == std::string("\x89PNG\r\n\x1a\n", 8);
}

constexpr Grid kGrid{.x_min = -1000.0, .y_min = -800.0, .cell_size = 50.0, .nx = 40, .ny = 32};
constexpr int kPeakI = 24, kPeakJ = 18;  // off centre both ways, so a flipped image fails

//! A Gaussian blob (σ = 4 cells) cut to zero beyond 10 cells: the outer cells are exactly zero.
Belief blob_belief() {
  std::vector<double> mass(kGrid.cell_count(), 0.0);
  double total = 0.0;
  for (int j = 0; j < kGrid.ny; ++j) {
    for (int i = 0; i < kGrid.nx; ++i) {
      const double r2 = std::pow(i - kPeakI, 2) + std::pow(j - kPeakJ, 2);
      if (r2 <= 100.0) total += mass[kGrid.index(i, j)] = std::exp(-r2 / 32.0);
    }
  }
  for (double& m : mass) m /= total;
  return Belief(kGrid, mass, 0.0);
}

//! K scans along a straight leg, away from the peak and the map's west column and top row, with
//! q_k, p_k and P_k related as in Eq. (5)–(9).
MissionResult straight_leg_mission(int scans, double hazard_scale) {
  MissionResult result;
  double q_product = 1.0;
  result.tracks.resize(1);
  result.tracks[0].poses.push_back({-600.0, -500.0, 0.2});
  for (int k = 1; k <= scans; ++k) {
    result.tracks[0].poses.push_back({-600.0 + 15.0 * k, -500.0 + 3.0 * k, 0.2});
    StepRecord r;
    r.step = k;
    r.time = k;
    r.no_detection = 1.0 - hazard_scale * (1.0 + std::sin(0.1 * k));
    r.first_detection = q_product * (1.0 - r.no_detection);
    q_product *= r.no_detection;
    r.cumulative_pod = 1.0 - q_product;
    r.log_no_detection = std::log(q_product);
    result.steps.push_back(r);
  }
  return result;
}

//! Inclusive pixel bounds of the heat map, found from its zero cells: the leftmost pixel of the
//! bottom colour lies in the map's west column (the colour bar is further east), and that column
//! and the top row of cells are all zero.
struct PixelBox {
  int left = 0, top = 0, right = 0, bottom = 0;
};

PixelBox find_heat_map(const Image& img) {
  PixelBox b{img.width(), 0, 0, 0};
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < b.left; ++x) {
      if (near(img.pixel(x, y), kColormapBottom, 0)) b.left = x;
    }
  }
  const int column = b.left + 2;
  while (b.top < img.height() && !near(img.pixel(column, b.top), kColormapBottom, 0)) ++b.top;
  b.bottom = b.top;
  while (b.bottom + 1 < img.height() && near(img.pixel(column, b.bottom + 1), kColormapBottom, 0)) ++b.bottom;
  b.right = b.left;
  while (b.right + 1 < img.width() && near(img.pixel(b.right + 1, b.top + 2), kColormapBottom, 0)) ++b.right;
  return b;
}

//! Pixel at the centre of cell (i, j), row 0 at the bottom.
std::array<int, 2> cell_centre(const PixelBox& b, int i, int j) {
  const double cw = (b.right - b.left + 1.0) / kGrid.nx, ch = (b.bottom - b.top + 1.0) / kGrid.ny;
  return {static_cast<int>(b.left + (i + 0.5) * cw), static_cast<int>(b.bottom + 1 - (j + 0.5) * ch)};
}

TEST(BeliefFigure, WritesPngOfPromisedSize) {
  const fs::path png = fresh_dir("size") / "belief.png";
  const MissionResult result = straight_leg_mission(60, 0.01);
  save(png, belief_figure(BeliefSnapshot{60.0, 60, blob_belief()}, result, "test blob"));
  ASSERT_TRUE(fs::exists(png));
  EXPECT_TRUE(has_png_signature(png));
  const Image img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 800);
  EXPECT_EQ(img.height(), 700);
}

TEST(BeliefFigure, LandIsFilledGreyAndANoFlyZoneOutlinedRed) {
  const fs::path dir = fresh_dir("areas");
  const MissionResult result = straight_leg_mission(60, 0.01);
  // Land over the east quarter of the grid, a zone in its south-west.
  const Area land({Polygon{{{500.0, -900.0}, {1100.0, -900.0}, {1100.0, 900.0}, {500.0, 900.0}}, {}}});
  const std::vector<NoFlyZone> zones{
      {"z", Area({Polygon{{{-900.0, -700.0}, {-600.0, -700.0}, {-600.0, -400.0}, {-900.0, -400.0}}, {}}})}};
  save(dir / "plain.png", belief_figure(BeliefSnapshot{60.0, 60, blob_belief()}, result, "plain"));
  save(dir / "areas.png",
       belief_figure(BeliefSnapshot{60.0, 60, blob_belief()}, result, "areas", MapAreas{&land, zones}));
  const Image plain(dir / "plain.png"), areas(dir / "areas.png");
  ASSERT_TRUE(plain.ok() && areas.ok());
  const PixelBox box = find_heat_map(plain);
  const auto on_land = cell_centre(box, 36, 16);  // x = 825 m, y = 25 m
  // Grey over the heat map, translucent: far less saturated than the map alone.
  const auto spread = [](const Rgb& c) {
    return std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]});
  };
  const Rgb over = areas.pixel(on_land[0], on_land[1]), under = plain.pixel(on_land[0], on_land[1]);
  EXPECT_LT(2 * spread(over), spread(under)) << over[0] << " " << over[1] << " " << over[2];
  EXPECT_GT(over[1], under[1] + 50);
  // Along the zone's west edge (x = −900 m, a cell boundary) the outline is red.
  const auto west = cell_centre(box, 2, 4);  // x = −875 m, y = −575 m
  const int edge_x = west[0] - static_cast<int>((box.right - box.left + 1.0) / kGrid.nx / 2.0);
  bool red = false;
  for (int dx = -2; dx <= 2; ++dx) {
    const Rgb c = areas.pixel(edge_x + dx, west[1]);
    red = red || (c[0] > 180 && c[1] < 90 && c[2] < 90);
  }
  EXPECT_TRUE(red);
}

TEST(BeliefFigure, HottestCellHasTopColourAndZeroCellsBottomColourRightWayUp) {
  const fs::path png = fresh_dir("colours") / "belief.png";
  const MissionResult result = straight_leg_mission(60, 0.01);
  save(png, belief_figure(BeliefSnapshot{60.0, 60, blob_belief()}, result, "test blob"));
  const Image img(png);
  ASSERT_TRUE(img.ok());
  const PixelBox box = find_heat_map(img);
  ASSERT_LT(box.left, img.width() / 2);
  ASSERT_GT(box.right - box.left, 200);

  // Equal aspect ratio: the 2000 m × 1600 m grid keeps its shape.
  const double aspect = (box.right - box.left + 1.0) / (box.bottom - box.top + 1.0);
  EXPECT_NEAR(aspect, 40.0 / 32.0, 0.01);

  const auto [px, py] = cell_centre(box, kPeakI, kPeakJ);
  EXPECT_TRUE(near(img.pixel(px, py), kColormapTop)) << "hottest cell at pixel " << px << ", " << py;
  // The same column, mirrored north–south, is a different (cooler) cell: the map is not upside down.
  const auto [mx, my] = cell_centre(box, kPeakI, kGrid.ny - 1 - kPeakJ);
  EXPECT_FALSE(near(img.pixel(mx, my), kColormapTop, 30));

  const auto [zx, zy] = cell_centre(box, kGrid.nx - 2, 2);
  EXPECT_TRUE(near(img.pixel(zx, zy), kColormapBottom));
}

TEST(BeliefFigure, AllZeroBeliefAndEmptyMissionDrawAtBottomColour) {
  const fs::path png = fresh_dir("zero") / "belief.png";
  const Belief zero(kGrid, std::vector<double>(kGrid.cell_count(), 0.0), 1.0);
  ASSERT_NO_THROW(save(png, belief_figure(BeliefSnapshot{0.0, 0, zero}, MissionResult{}, "nothing")));
  const Image img(png);
  ASSERT_TRUE(img.ok());
  const PixelBox box = find_heat_map(img);
  const auto [cx, cy] = cell_centre(box, kGrid.nx / 2, kGrid.ny / 2);
  EXPECT_TRUE(near(img.pixel(cx, cy), kColormapBottom));
}

//! Pixel of the point (x, y) [m] on the heat map.
std::array<int, 2> world_pixel(const PixelBox& b, double x, double y) {
  const double sx = (b.right - b.left + 1.0) / (kGrid.x_max() - kGrid.x_min);
  const double sy = (b.bottom - b.top + 1.0) / (kGrid.y_max() - kGrid.y_min);
  return {static_cast<int>(std::lround(b.left + (x - kGrid.x_min) * sx)),
          static_cast<int>(std::lround(b.bottom + 1 - (y - kGrid.y_min) * sy))};
}

TEST(BeliefFigure, DriftingGridDrawsThePathWhereItsScansNowLie) {
  // A grid following a 5 m/s eastward drift: at t = 60 s the scan of t = 30 s lies 150 m east of
  // where it was made, and the path is drawn through it, not through the pose.
  const Belief zero(kGrid, std::vector<double>(kGrid.cell_count(), 0.0), 1.0);
  MissionResult result = straight_leg_mission(60, 0.01);
  const fs::path fixed_png = fresh_dir("fixed_frame") / "belief.png";
  save(fixed_png, belief_figure(BeliefSnapshot{60.0, 60, zero}, result, "fixed"));
  result.grid_origins.clear();
  for (std::size_t k = 0; k < result.track().poses.size(); ++k) {
    const double t = k == 0 ? 0.0 : result.steps[k - 1].time;
    result.grid_origins.push_back({kGrid.x_min + 5.0 * t, kGrid.y_min});
  }
  const fs::path drifting_png = fresh_dir("drifting_frame") / "belief.png";
  save(drifting_png, belief_figure(BeliefSnapshot{60.0, 60, zero}, result, "drifting"));
  const Image fixed(fixed_png), drifting(drifting_png);
  ASSERT_TRUE(fixed.ok() && drifting.ok());
  const PixelBox box = find_heat_map(drifting);
  const Pose& at30 = result.track().poses[30];  // (-150, -410)
  const auto [px, py] = world_pixel(box, at30.x, at30.y);
  const auto [qx, qy] = world_pixel(box, at30.x + 150.0, at30.y);
  const Rgb white{255, 255, 255};
  EXPECT_TRUE(near(fixed.pixel(px, py), white, 40)) << "fixed frame: path through the pose";
  EXPECT_TRUE(near(drifting.pixel(qx, qy), white, 40)) << "drifting frame: path 150 m downwind";
  EXPECT_TRUE(near(drifting.pixel(px, py), kColormapBottom)) << "drifting frame: nothing at the pose";
  // The vehicle itself is where it is now: the last pose does not move.
  const auto [vx, vy] = world_pixel(box, result.track().poses.back().x, result.track().poses.back().y);
  EXPECT_TRUE(near(drifting.pixel(vx, vy), white, 40));
}

// ---------------------------------------------------------------- teams

constexpr Rgb kSecondVehicle{0xff, 0x7f, 0x0e};  // tab10 orange: the second vehicle's colour
constexpr Rgb kWhite{255, 255, 255};             // the first's, as a lone vehicle has always been drawn

//! Pixels within `radius` of (x, y) [px] that are near `colour`.
int count_near(const Image& img, int x, int y, int radius, const Rgb& colour, int tolerance) {
  int n = 0;
  for (int v = std::max(0, y - radius); v <= std::min(img.height() - 1, y + radius); ++v) {
    for (int u = std::max(0, x - radius); u <= std::min(img.width() - 1, x + radius); ++u) {
      n += near(img.pixel(u, v), colour, tolerance) ? 1 : 0;
    }
  }
  return n;
}

//! Pixels of the image, or of rows [y0, y1), near `colour`.
int count_colour(const Image& img, const Rgb& colour, int tolerance, int y0 = 0, int y1 = -1) {
  int n = 0;
  for (int y = y0; y < (y1 < 0 ? img.height() : y1); ++y) {
    for (int x = 0; x < img.width(); ++x) n += near(img.pixel(x, y), colour, tolerance) ? 1 : 0;
  }
  return n;
}

//! The straight leg of straight_leg_mission flown by "aircraft", and "helicopter" flying east
//! along y = 500 m from (−700, 500) at 20 m per scan after waiting `wait` scans at its start, far
//! from the first. Each flew its scans and detected a share of p_k: 70 % the aircraft, 30 % the
//! helicopter once launched.
MissionResult two_vehicle_mission(int scans, int wait = 0) {
  MissionResult result = straight_leg_mission(scans, 0.01);
  result.tracks.resize(2);
  Track &aircraft = result.tracks[0], &helicopter = result.tracks[1];
  aircraft.searcher = "aircraft";
  helicopter.searcher = "helicopter";
  helicopter.poses.push_back({-700.0, 500.0, 0.0});
  for (int k = 1; k <= scans; ++k) {
    const double p = result.steps[static_cast<std::size_t>(k) - 1].first_detection;
    const bool launched = k > wait;
    helicopter.poses.push_back({-700.0 + 20.0 * std::max(0, k - wait), 500.0, 0.0});
    helicopter.scanned.push_back(launched);
    helicopter.detected.push_back(launched ? 0.3 * p : 0.0);
    aircraft.scanned.push_back(true);
    aircraft.detected.push_back(p - helicopter.detected.back());
  }
  return result;
}

TEST(BeliefFigure, EachVehicleOfATeamInItsOwnColourTheFirstAsALoneVehicle) {
  const Belief zero(kGrid, std::vector<double>(kGrid.cell_count(), 0.0), 1.0);
  const MissionResult team = two_vehicle_mission(60);
  MissionResult alone = team;  // the helicopter's path flown by a team of one
  alone.tracks.erase(alone.tracks.begin());
  const fs::path dir = fresh_dir("team");
  save(dir / "team.png", belief_figure(BeliefSnapshot{60.0, 60, zero}, team, "team"));
  save(dir / "alone.png", belief_figure(BeliefSnapshot{60.0, 60, zero}, alone, "alone"));
  const Image team_img(dir / "team.png"), alone_img(dir / "alone.png");
  ASSERT_TRUE(team_img.ok() && alone_img.ok());
  const PixelBox box = find_heat_map(team_img);

  // Half way along the helicopter's leg: its colour in the team, white alone.
  const auto [hx, hy] = world_pixel(box, -100.0, 500.0);
  EXPECT_GT(count_near(team_img, hx, hy, 2, kSecondVehicle, 40), 0) << "the second vehicle's path";
  EXPECT_EQ(count_near(team_img, hx, hy, 2, kWhite, 40), 0);
  EXPECT_GT(count_near(alone_img, hx, hy, 2, kWhite, 40), 0) << "a lone vehicle's path is white";
  EXPECT_EQ(count_colour(alone_img, kSecondVehicle, 40), 0) << "no second colour for a team of one";
  // The aircraft, first of the team, is drawn as before: white.
  const Pose& at30 = team.track(0).poses[30];
  const auto [ax, ay] = world_pixel(box, at30.x, at30.y);
  EXPECT_GT(count_near(team_img, ax, ay, 1, kWhite, 40), 0) << "the first vehicle's path";

  // Its markers in its colour: the start circle behind the path's start, the triangle ahead of its
  // end, where the path does not reach.
  const auto [sx, sy] = world_pixel(box, -700.0, 500.0);
  EXPECT_TRUE(near(team_img.pixel(sx - 3, sy), kSecondVehicle, 10)) << "start circle";
  const auto [ex, ey] = world_pixel(box, team.track(1).poses.back().x, 500.0);
  EXPECT_TRUE(near(team_img.pixel(ex + 5, ey), kSecondVehicle, 10)) << "heading triangle";
  EXPECT_TRUE(near(alone_img.pixel(sx - 3, sy), kWhite, 10));

  // The legend, a translucent white box over the bottom colour, names the vehicles of a team only.
  const Rgb legend_box{236, 229, 238};
  EXPECT_GT(count_colour(team_img, legend_box, 3), 2000);
  EXPECT_EQ(count_colour(alone_img, legend_box, 3), 0);
}

TEST(BeliefFigure, AVehicleNotLaunchedYetIsItsStartOnly) {
  const Belief zero(kGrid, std::vector<double>(kGrid.cell_count(), 0.0), 1.0);
  const MissionResult team = two_vehicle_mission(60, 30);  // the helicopter waits 30 scans
  const fs::path dir = fresh_dir("team_waiting");
  save(dir / "before.png", belief_figure(BeliefSnapshot{20.0, 20, zero}, team, "before launch"));
  save(dir / "after.png", belief_figure(BeliefSnapshot{60.0, 60, zero}, team, "after launch"));
  const Image before(dir / "before.png"), after(dir / "after.png");
  ASSERT_TRUE(before.ok() && after.ok());
  const PixelBox box = find_heat_map(before);
  const auto [sx, sy] = world_pixel(box, -700.0, 500.0);
  EXPECT_TRUE(near(before.pixel(sx - 3, sy), kSecondVehicle, 10)) << "waiting at its start";
  // No heading triangle at the start: its tip would reach 12 px east along the heading.
  EXPECT_EQ(count_near(before, sx + 10, sy, 2, kSecondVehicle, 60), 0);
  const auto [hx, hy] = world_pixel(box, -200.0, 500.0);
  EXPECT_EQ(count_near(before, hx, hy, 2, kSecondVehicle, 40), 0);
  EXPECT_GT(count_near(after, hx, hy, 2, kSecondVehicle, 40), 0);
}

TEST(BeliefFigure, NamesThatAreNotUtf8StillDraw) {
  const Belief zero(kGrid, std::vector<double>(kGrid.cell_count(), 0.0), 1.0);
  MissionResult team = two_vehicle_mission(20);
  team.tracks[0].searcher = "h\xc3licopt\xe8re \xff";  // Latin-1, not UTF-8
  team.tracks[1].searcher = std::string("tab\tand\0nul", 11);
  const fs::path png = fresh_dir("team_names") / "belief.png";
  ASSERT_NO_THROW(save(png, belief_figure(BeliefSnapshot{20.0, 20, zero}, team, "odd names \xff")));
  EXPECT_TRUE(Image(png).ok());
}

TEST(BeliefFigure, BeliefWithoutMatchingMassesIsRejected) {
  const fs::path png = fresh_dir("invalid") / "belief.png";
  EXPECT_THROW(save(png, belief_figure(BeliefSnapshot{}, MissionResult{}, "no cells")),
               std::invalid_argument);
}

TEST(DetectionCurves, WritesPngOfPromisedSizeWithTheCumulativeCurve) {
  const fs::path png = fresh_dir("curves") / "detection.png";
  save(png, detection_curves_figure(straight_leg_mission(120, 0.01), "test curves"));
  ASSERT_TRUE(has_png_signature(png));
  const Image img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 900);
  EXPECT_EQ(img.height(), 700);
  // The P_k line (tab10 green) is drawn somewhere in the lower half.
  int green = 0;
  for (int y = img.height() / 2; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) green += near(img.pixel(x, y), {0x2c, 0xa0, 0x2c}, 2) ? 1 : 0;
  }
  EXPECT_GT(green, 100);
}

TEST(DetectionCurves, EmptyMissionDraws) {
  const fs::path png = fresh_dir("curves_empty") / "detection.png";
  ASSERT_NO_THROW(save(png, detection_curves_figure(MissionResult{}, "no scans")));
  EXPECT_TRUE(has_png_signature(png));
}

TEST(DetectionCurves, ATeamAddsEachVehiclesCumulativeShareInItsColour) {
  const MissionResult team = two_vehicle_mission(120);
  MissionResult alone = team;
  alone.tracks.resize(1);
  const fs::path dir = fresh_dir("curves_team");
  save(dir / "team.png", detection_curves_figure(team, "curves"));
  save(dir / "alone.png", detection_curves_figure(alone, "curves"));
  const Image team_img(dir / "team.png"), alone_img(dir / "alone.png");
  ASSERT_TRUE(team_img.ok() && alone_img.ok());
  const int h = team_img.height(), w = team_img.width();
  EXPECT_GT(count_colour(team_img, kSecondVehicle, 2, h / 2, h), 300) << "the helicopter's share";
  EXPECT_EQ(count_colour(alone_img, kSecondVehicle, 2), 0) << "a team of one has no shares";
  // The shares are drawn on the cumulative panel only: the per-scan panel is unchanged.
  int upper_differs = 0;
  for (int y = 0; y < h / 2; ++y) {
    for (int x = 0; x < w; ++x) upper_differs += team_img.pixel(x, y) != alone_img.pixel(x, y) ? 1 : 0;
  }
  EXPECT_EQ(upper_differs, 0);

  // In the right half, away from the legend: the share rises as it accumulates, and stays under
  // the team's Pₖ (tab10 green), of which it is 30 %.
  const Rgb green{0x2c, 0xa0, 0x2c};
  const auto topmost = [&](int x, const Rgb& colour) {
    for (int y = h / 2; y < h; ++y) {
      if (near(team_img.pixel(x, y), colour, 2)) return y;
    }
    return -1;
  };
  const int early = topmost(w / 2 + 20, kSecondVehicle), late = topmost(w - 60, kSecondVehicle);
  ASSERT_GT(early, 0);
  ASSERT_GT(late, 0);
  EXPECT_LT(late, early - 20) << "a cumulative share, not a per-scan one";
  const int team_late = topmost(w - 60, green);
  ASSERT_GT(team_late, 0);
  EXPECT_LT(team_late, late - 20) << "the team's Pₖ above the share";
}

TEST(DetectionCurves, TracksWithoutOneShareEachScanAreLeftOut) {
  MissionResult team = two_vehicle_mission(60);
  team.tracks[1].detected.pop_back();  // one short
  team.tracks[0].detected.clear();
  const fs::path png = fresh_dir("curves_team_no_shares") / "detection.png";
  ASSERT_NO_THROW(save(png, detection_curves_figure(team, "no shares")));
  const Image img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(count_colour(img, kSecondVehicle, 2), 0);
  MissionResult no_scans;
  no_scans.tracks.resize(3);
  no_scans.tracks[2].detected.assign(5, 0.1);
  EXPECT_NO_THROW(save(png, detection_curves_figure(no_scans, "no scans")));
}

//! Flies every searcher in a gentle left turn.
class GentleTurns final : public Planner {
 public:
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override {
    Plan plan;
    plan.controls.assign(problem.team.size(), std::vector<double>(1, 0.02));
    return plan;
  }
  void reset() override {}
  [[nodiscard]] int replan_period() const override { return 1; }
  [[nodiscard]] std::string name() const override { return "gentle_turns"; }
};

TEST(DetectionCurves, AFlownTeamShowsBothVehiclesOnBothFigures) {
  // Two aircraft from opposite sides of the prior's mean, as run_mission flies and records them.
  SearchProblem problem;
  const Grid grid = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  problem.prior = make_prior_belief(grid, GaussianPrior{});
  problem.motion = std::make_shared<StationaryTarget>();
  const auto radar = std::make_shared<const DetectionTable>(RadarSensor{});
  problem.searchers.push_back(make_searcher(VehicleParameters{}, radar, Pose{-900.0, -300.0, 0.3}, "west"));
  problem.searchers.push_back(
      make_searcher(VehicleParameters{}, radar, Pose{900.0, 300.0, std::numbers::pi}, "east"));
  problem.options.duration = 60.0;
  problem.options.snapshot_times = {60.0};
  GentleTurns planner;
  const MissionResult result = run_mission(problem, planner);
  ASSERT_EQ(result.snapshots.size(), 1u);
  ASSERT_GT(result.track(1).detected_total(), 0.0);
  const fs::path dir = fresh_dir("flown_team");
  save(dir / "belief.png", belief_figure(result.snapshots.front(), result, "flown team"));
  save(dir / "detection.png", detection_curves_figure(result, "flown team"));
  const Image belief(dir / "belief.png"), curves(dir / "detection.png");
  ASSERT_TRUE(belief.ok() && curves.ok());
  EXPECT_GT(count_colour(belief, kSecondVehicle, 10), 200);
  EXPECT_GT(count_colour(curves, kSecondVehicle, 2, curves.height() / 2, curves.height()), 300);
}

TEST(PodComparison, WritesPngOfPromisedSizeAndRejectsNullRuns) {
  const fs::path png = fresh_dir("comparison") / "pod.png";
  const MissionResult slow = straight_leg_mission(120, 0.005), fast = straight_leg_mission(90, 0.012);
  save(png, pod_comparison_figure({{"greedy", &slow}, {"piecewise constant", &fast}}, "test comparison"));
  const Image img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 900);
  EXPECT_EQ(img.height(), 600);
  EXPECT_THROW(save(png, pod_comparison_figure({{"missing", nullptr}}, "x")), std::invalid_argument);
  EXPECT_NO_THROW(save(png, pod_comparison_figure({}, "no runs")));
}

// ---------------------------------------------------------------- graticule

TEST(Graticule, SpacingIsTheFinestOfTheChartStepsThatKeepsSevenLinesOrFewer) {
  constexpr double minute = 1.0 / 60.0;
  EXPECT_DOUBLE_EQ(graticule_spacing(7.6 * minute), 2.0 * minute);   // 14 km north–south
  EXPECT_DOUBLE_EQ(graticule_spacing(15.6 * minute), 5.0 * minute);  // 14 km east–west at 61° N
  EXPECT_DOUBLE_EQ(graticule_spacing(3.0 * minute), 0.5 * minute);   // 6 intervals: 7 lines
  EXPECT_DOUBLE_EQ(graticule_spacing(3.01 * minute), 1.0 * minute);
  EXPECT_DOUBLE_EQ(graticule_spacing(0.3 * minute), 0.1 * minute);
  EXPECT_DOUBLE_EQ(graticule_spacing(80.0 * minute), 15.0 * minute);  // 10′ would give 8 intervals
  EXPECT_DOUBLE_EQ(graticule_spacing(20.0), 5.0);
  EXPECT_DOUBLE_EQ(graticule_spacing(400.0), 45.0);
}

TEST(Graticule, LabelsInDegreesAndMinutesWithTheHemisphere) {
  constexpr double minute = 1.0 / 60.0;
  EXPECT_EQ(graticule_label(61.0 + 5.0 * minute, true, 5.0 * minute), "61°05′N");
  EXPECT_EQ(graticule_label(4.0 + 10.0 * minute, false, 5.0 * minute), "4°10′E");
  EXPECT_EQ(graticule_label(-(3.0 + 57.5 * minute), false, 0.5 * minute), "3°57.5′W");
  EXPECT_EQ(graticule_label(-(61.5), true, 30.0 * minute), "61°30′S");
  EXPECT_EQ(graticule_label(61.0, true, 1.0), "61°N");
  EXPECT_EQ(graticule_label(364.0, false, 2.0), "4°E");  // longitudes wrap
  EXPECT_EQ(graticule_label(-180.0, false, 1.0), "180°");
  EXPECT_EQ(graticule_label(0.0, true, 1.0 * minute), "0°00′");
  // 59.96′ is 60.0′ at tenths: a whole degree, not "60°60.0′".
  EXPECT_EQ(graticule_label(60.0 + 59.96 * minute, true, 0.1 * minute), "61°00.0′N");
}

//! Checks every line of `graticule` over `grid`: it lies on its latitude or longitude, crosses the
//! map, and its label sits on the right edge at the right place.
void expect_lines_on_their_coordinates(const Graticule& graticule, const Grid& grid,
                                       const geo::LocalFrame& frame) {
  for (const bool parallel : {true, false}) {
    const auto& lines = parallel ? graticule.parallels : graticule.meridians;
    EXPECT_GE(lines.size(), 3u);
    EXPECT_LE(lines.size(), 7u);
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const GraticuleLine& line = lines[k];
      const double spacing = parallel ? graticule.parallel_spacing : graticule.meridian_spacing;
      EXPECT_NEAR(std::remainder(line.degrees, spacing), 0.0, 1e-9) << line.label;
      if (k > 0) {
        // In order, none missing (a longitude wraps at 180°).
        EXPECT_NEAR(std::remainder(line.degrees - lines[k - 1].degrees, 360.0), spacing, 1e-9);
      }
      EXPECT_EQ(line.label, graticule_label(line.degrees, parallel, spacing));
      bool inside = false;
      for (const auto& p : line.points) {
        const geo::GeoPoint g = frame.to_geographic(p);
        EXPECT_NEAR(std::remainder((parallel ? g.latitude : g.longitude) - line.degrees, 360.0), 0.0, 1e-9)
            << line.label;
        inside = inside || grid.contains(p[0], p[1]);
      }
      EXPECT_TRUE(inside) << line.label << " does not cross the map";
      ASSERT_TRUE(line.label_at.has_value()) << line.label;
      const auto& at = *line.label_at;
      if (parallel) {
        ASSERT_TRUE(line.label_edge == MapEdge::west || line.label_edge == MapEdge::east);
        EXPECT_DOUBLE_EQ(at[0], line.label_edge == MapEdge::west ? grid.x_min : grid.x_max());
        EXPECT_TRUE(at[1] >= grid.y_min && at[1] <= grid.y_max());
      } else {
        ASSERT_TRUE(line.label_edge == MapEdge::north || line.label_edge == MapEdge::south);
        EXPECT_DOUBLE_EQ(at[1], line.label_edge == MapEdge::north ? grid.y_max() : grid.y_min);
        EXPECT_TRUE(at[0] >= grid.x_min && at[0] <= grid.x_max());
      }
      const geo::GeoPoint g = frame.to_geographic(at);  // on the line to well under a metre
      EXPECT_NEAR(std::remainder((parallel ? g.latitude : g.longitude) - line.degrees, 360.0), 0.0, 1e-6)
          << line.label;
    }
  }
}

TEST(Graticule, RaftMapGetsParallelsEveryTwoMinutesAndMeridiansEveryFive) {
  const geo::LocalFrame frame({61.0, 4.0});
  const Grid grid = Grid::centered(0.0, 0.0, 14000.0, 14000.0, 100.0);  // examples/raft-geo-point.yaml
  const Graticule graticule = graticule_lines(grid, frame);
  EXPECT_DOUBLE_EQ(graticule.parallel_spacing, 2.0 / 60.0);
  EXPECT_DOUBLE_EQ(graticule.meridian_spacing, 5.0 / 60.0);
  expect_lines_on_their_coordinates(graticule, grid, frame);
  // 61°00′N through the origin, straight along the frame's x axis there; 4°00′E along its y axis.
  const auto at = [](const std::vector<GraticuleLine>& lines, const std::string& label) {
    const auto it = std::find_if(lines.begin(), lines.end(), [&](const auto& l) { return l.label == label; });
    return it == lines.end() ? nullptr : &*it;
  };
  const GraticuleLine* parallel = at(graticule.parallels, "61°00′N");
  const GraticuleLine* meridian = at(graticule.meridians, "4°00′E");
  ASSERT_TRUE(parallel != nullptr && meridian != nullptr);
  // A parallel is not a geodesic: 7 km west it lies x² tan φ / 2N = 6.91 m north of the frame's
  // x axis (N: the prime vertical's radius of curvature at 61°, 6394.6 km).
  EXPECT_EQ(parallel->label_edge, MapEdge::west);
  EXPECT_NEAR((*parallel->label_at)[1],
              7000.0 * 7000.0 * std::tan(61.0 * std::numbers::pi / 180.0) / (2.0 * 6394.6e3), 0.05);
  for (const auto& p : meridian->points) EXPECT_NEAR(p[0], 0.0, 1e-6);
  EXPECT_NE(at(graticule.meridians, "4°05′E"), nullptr);
  EXPECT_NE(at(graticule.parallels, "61°02′N"), nullptr);
}

TEST(Graticule, AMapFarFromTheOriginHasCurvedTiltedLinesStillOnTheirCoordinates) {
  // 120 km east and 60 km north of the origin: meridians converge visibly (the frame's axes turn by
  // about 1.9° there), and the lines are no longer straight in the frame.
  const geo::LocalFrame frame({61.0, 4.0});
  const Grid grid = Grid::centered(120000.0, 60000.0, 30000.0, 20000.0, 200.0);
  const Graticule graticule = graticule_lines(grid, frame);
  expect_lines_on_their_coordinates(graticule, grid, frame);
  const GraticuleLine& meridian = graticule.meridians.front();
  const auto& a = meridian.points.front();
  const auto& b = meridian.points.back();
  EXPECT_GT(std::abs(b[0] - a[0]), 0.01 * std::abs(b[1] - a[1])) << "a meridian here is not parallel to y";
}

TEST(Graticule, AcrossTheAntimeridianLongitudesWrapAndKeepTheirHemispheres) {
  const geo::LocalFrame frame({10.0, 180.0});
  const Grid grid = Grid::centered(0.0, 0.0, 20000.0, 20000.0, 100.0);  // ±5.5′ of longitude: every 2′
  const Graticule graticule = graticule_lines(grid, frame);
  expect_lines_on_their_coordinates(graticule, grid, frame);
  std::vector<std::string> labels;
  for (const GraticuleLine& line : graticule.meridians) labels.push_back(line.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"179°56′E", "179°58′E", "180°00′", "179°58′W", "179°56′W"}));
  EXPECT_DOUBLE_EQ(graticule.meridians[2].degrees, 180.0);
  EXPECT_NEAR(graticule.meridians[3].degrees, -(179.0 + 58.0 / 60.0), 1e-9);
}

TEST(Graticule, AMapHoldingAPoleHasParallelsAndNoMeridians) {
  const geo::LocalFrame frame({89.95, 30.0});
  const Grid grid = Grid::centered(0.0, 0.0, 30000.0, 30000.0, 100.0);
  const Graticule graticule = graticule_lines(grid, frame);
  EXPECT_TRUE(graticule.meridians.empty());
  EXPECT_FALSE(graticule.parallels.empty());
  for (const GraticuleLine& line : graticule.parallels) EXPECT_LT(line.degrees, 90.0);
}

TEST(BeliefFigure, AFrameAddsAGraticuleAlongItsMeridiansAndNothingElsewhere) {
  const fs::path dir = fresh_dir("graticule");
  const MissionResult result = straight_leg_mission(60, 0.01);
  const geo::LocalFrame frame({61.0, 4.0});  // 4°00′E is x = 0, a cell boundary of kGrid
  MapAreas areas;
  areas.frame = &frame;
  save(dir / "plain.png", belief_figure(BeliefSnapshot{60.0, 60, blob_belief()}, result, "plain"));
  save(dir / "graticule.png",
       belief_figure(BeliefSnapshot{60.0, 60, blob_belief()}, result, "graticule", areas));
  const Image plain(dir / "plain.png"), framed(dir / "graticule.png");
  ASSERT_TRUE(plain.ok() && framed.ok());
  const PixelBox box = find_heat_map(plain);
  // Cell row 29 is empty (bottom colour) and clear of the parallels (every 0.2′, 370 m) and labels.
  const auto [x0, y] = world_pixel(box, 0.0, 675.0);
  bool lighter = false;
  for (int dx = -1; dx <= 1; ++dx) {
    const Rgb on = framed.pixel(x0 + dx, y), off = plain.pixel(x0 + dx, y);
    lighter = lighter || (on[1] > off[1] + 40 && std::abs(on[0] - on[1]) < std::abs(off[0] - off[1]));
  }
  EXPECT_TRUE(lighter) << "no grey line along 4°00′E";
  // 225 m west, between 4°00′E and 3°59.5′E: untouched.
  const auto [xw, yw] = world_pixel(box, -225.0, 675.0);
  EXPECT_EQ(framed.pixel(xw, yw), plain.pixel(xw, yw));
  // The hottest cell's centre, between lines, keeps its colour.
  const auto [px, py] = cell_centre(box, kPeakI, kPeakJ);
  EXPECT_TRUE(near(framed.pixel(px, py), kColormapTop));
}

// ---------------------------------------------------------------- KML overlay

//! blob_belief with two faint cells in its empty south-west: 0.5 % and 2 % of the peak.
Belief blob_with_faint_cells() {
  Belief b = blob_belief();
  const double peak = b.mass(kPeakI, kPeakJ);
  b.cell_mass()[kGrid.index(2, 2)] = 0.005 * peak;
  b.cell_mass()[kGrid.index(3, 2)] = 0.02 * peak;
  return b;
}

TEST(ProbabilityOverlay, OnePixelPerCellNorthUpMostOpaqueAtTheMaximumAndClearWhereNegligible) {
  const fs::path png = fresh_dir("overlay") / "overlay.png";
  save(png, probability_overlay_png(blob_with_faint_cells()));
  ASSERT_TRUE(has_png_signature(png));
  const Image img(png);
  ASSERT_TRUE(img.ok());
  ASSERT_EQ(img.width(), kGrid.nx);
  ASSERT_EQ(img.height(), kGrid.ny);
  // Cell (i, j) is pixel (i, ny − 1 − j): the top row is the northernmost.
  const int peak_row = kGrid.ny - 1 - kPeakJ;
  const int peak_alpha = img.alpha(kPeakI, peak_row);
  EXPECT_NEAR(peak_alpha, 0.9 * 255.0, 1.0);
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      if (x != kPeakI || y != peak_row) {
        EXPECT_LT(img.alpha(x, y), peak_alpha) << x << ", " << y;
      }
    }
  }
  // Premultiplied by cairo: the colour at the peak is viridis' top colour times its opacity.
  const Rgb c = img.pixel(kPeakI, peak_row);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(c[k] * 255.0 / peak_alpha, kColormapTop[k], 3.0);
  EXPECT_EQ(img.alpha(2, kGrid.ny - 1 - 2), 0);   // 0.5 % of the peak: negligible
  EXPECT_GT(img.alpha(3, kGrid.ny - 1 - 2), 70);  // 2 %: shown, faintly (0.3 + 0.6 · 0.02)
  EXPECT_EQ(img.alpha(0, 0), 0);                  // no mass
}

TEST(ProbabilityOverlay, AnIntegerScaleRepeatsEachCellAndBadScalesAreRefused) {
  const fs::path png = fresh_dir("overlay_scaled") / "overlay.png";
  save(png, probability_overlay_png(blob_belief(), 3));
  const Image img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 3 * kGrid.nx);
  EXPECT_EQ(img.height(), 3 * kGrid.ny);
  const int row = 3 * (kGrid.ny - 1 - kPeakJ);
  const int peak_alpha = img.alpha(3 * kPeakI, row);
  EXPECT_NEAR(peak_alpha, 0.9 * 255.0, 1.0);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(img.alpha(3 * kPeakI + d, row + 2 - d), peak_alpha);
  EXPECT_LT(img.alpha(3 * kPeakI + 3, row), peak_alpha);
  EXPECT_LT(img.alpha(3 * kPeakI, row + 3), peak_alpha);
  EXPECT_THROW((void)probability_overlay_png(blob_belief(), 0), std::invalid_argument);
  EXPECT_THROW((void)probability_overlay_png(blob_belief(), 65), std::invalid_argument);
  Belief short_of_masses(kGrid);
  short_of_masses.cell_mass().resize(3);
  EXPECT_THROW((void)probability_overlay_png(short_of_masses), std::invalid_argument);
  // No mass on the grid: all clear.
  save(png, probability_overlay_png(Belief(kGrid, std::vector<double>(kGrid.cell_count(), 0.0), 1.0)));
  const Image clear(png);
  ASSERT_TRUE(clear.ok());
  EXPECT_EQ(clear.alpha(kPeakI, kGrid.ny - 1 - kPeakJ), 0);
}

TEST(ProbabilityOverlay, CornersAreTheGridsInLatLonQuadOrderAndRoundTrip) {
  const geo::LocalFrame frame({61.0, 4.0});
  const Grid grid = Grid::centered(3000.0, -2000.0, 14000.0, 10000.0, 100.0);
  const auto corners = grid_corners(grid, frame);
  const std::array<std::array<double, 2>, 4> local{{{grid.x_min, grid.y_min},
                                                    {grid.x_max(), grid.y_min},
                                                    {grid.x_max(), grid.y_max()},
                                                    {grid.x_min, grid.y_max()}}};
  for (std::size_t k = 0; k < 4; ++k) {
    const auto back = frame.to_local(corners[k]);
    EXPECT_NEAR(back[0], local[k][0], 1e-6);
    EXPECT_NEAR(back[1], local[k][1], 1e-6);
  }
  // Lower-left, lower-right, upper-right, upper-left: west to east along the south edge, and so on.
  EXPECT_LT(corners[0].longitude, corners[1].longitude);
  EXPECT_LT(corners[1].latitude, corners[2].latitude);
  EXPECT_GT(corners[2].longitude, corners[3].longitude);
  EXPECT_GT(corners[3].latitude, corners[0].latitude);
  const std::string text = lat_lon_quad_coordinates(corners);
  EXPECT_EQ(std::count(text.begin(), text.end(), ' '), 3);
  EXPECT_EQ(std::count(text.begin(), text.end(), ','), 4);
  double lon = 0.0, lat = 0.0;
  ASSERT_EQ(std::sscanf(text.c_str(), "%lf,%lf", &lon, &lat), 2);
  EXPECT_NEAR(lon, corners[0].longitude, 1e-9);
  EXPECT_NEAR(lat, corners[0].latitude, 1e-9);
}

}  // namespace
}  // namespace castaway
