#include "castaway/core/prior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "castaway/core/parameter_error.hpp"
#include "quadrature.hpp"
#include "segments.hpp"

namespace castaway {
namespace {

bool finite2(const std::array<double, 2>& v) { return std::isfinite(v[0]) && std::isfinite(v[1]); }

using detail::kGaussNodes;
using detail::kGaussWeights;
using detail::normal_cdf;

//! Mass of N(mean, sd²) in each of the n intervals [edge0 + k·h, edge0 + (k+1)·h).
std::vector<double> interval_masses(double edge0, double h, int n, double mean, double sd) {
  std::vector<double> out(n);
  double lower = normal_cdf((edge0 - mean) / sd);
  for (int k = 0; k < n; ++k) {
    const double upper = normal_cdf((edge0 + (k + 1) * h - mean) / sd);
    out[k] = std::max(0.0, upper - lower);
    lower = upper;
  }
  return out;
}

void add_gaussian(const Grid& g, const GaussianPrior& p, double weight, std::vector<double>& mass) {
  const auto [sxx, sxy, syy] = p.covariance;
  if (sxy == 0.0) {  // separable: exact cell integrals
    const auto fx = interval_masses(g.x_min, g.cell_size, g.nx, p.mean[0], std::sqrt(sxx));
    const auto fy = interval_masses(g.y_min, g.cell_size, g.ny, p.mean[1], std::sqrt(syy));
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) mass[g.index(i, j)] += weight * fx[i] * fy[j];
    return;
  }
  const double det = sxx * syy - sxy * sxy;
  const double ixx = syy / det, ixy = -sxy / det, iyy = sxx / det;
  const double norm = weight / (2.0 * std::numbers::pi * std::sqrt(det));
  const double half = 0.5 * g.cell_size;
  const double jac = half * half;
  for (int j = 0; j < g.ny; ++j) {
    const double yc = g.center_y(j) - p.mean[1];
    for (int i = 0; i < g.nx; ++i) {
      const double xc = g.center_x(i) - p.mean[0];
      double s = 0.0;
      for (std::size_t a = 0; a < kGaussNodes.size(); ++a) {
        const double dy = yc + half * kGaussNodes[a];
        for (std::size_t b = 0; b < kGaussNodes.size(); ++b) {
          const double dx = xc + half * kGaussNodes[b];
          const double e = ixx * dx * dx + 2.0 * ixy * dx * dy + iyy * dy * dy;
          s += kGaussWeights[a] * kGaussWeights[b] * std::exp(-0.5 * e);
        }
      }
      mass[g.index(i, j)] += norm * jac * s;
    }
  }
}

//! The part of a simple polygon inside the axis-aligned rectangle [x0, x1] × [y0, y1]:
//! Sutherland–Hodgman against its four half-planes, exact as far as the clipped area is concerned
//! (for a convex subject polygon, the intersection itself). Fewer than 3 vertices: none.
std::vector<std::array<double, 2>> clipped_to_rectangle(const std::vector<std::array<double, 2>>& polygon,
                                                        double x0, double y0, double x1, double y1) {
  std::vector<std::array<double, 2>> in = polygon, out;
  auto clip = [&](auto inside, auto intersect) {
    out.clear();
    const std::size_t n = in.size();
    for (std::size_t k = 0; k < n; ++k) {
      const auto& cur = in[k];
      const auto& prev = in[(k + n - 1) % n];
      const bool ci = inside(cur), pi = inside(prev);
      if (ci) {
        if (!pi) out.push_back(intersect(prev, cur));
        out.push_back(cur);
      } else if (pi) {
        out.push_back(intersect(prev, cur));
      }
    }
    std::swap(in, out);
  };
  using P = std::array<double, 2>;
  auto at_x = [](double x) {
    return [x](const P& a, const P& b) {
      const double t = (x - a[0]) / (b[0] - a[0]);
      return P{x, a[1] + t * (b[1] - a[1])};
    };
  };
  auto at_y = [](double y) {
    return [y](const P& a, const P& b) {
      const double t = (y - a[1]) / (b[1] - a[1]);
      return P{a[0] + t * (b[0] - a[0]), y};
    };
  };
  clip([x0](const P& p) { return p[0] >= x0; }, at_x(x0));
  if (!in.empty()) clip([x1](const P& p) { return p[0] <= x1; }, at_x(x1));
  if (!in.empty()) clip([y0](const P& p) { return p[1] >= y0; }, at_y(y0));
  if (!in.empty()) clip([y1](const P& p) { return p[1] <= y1; }, at_y(y1));
  if (in.size() < 3) in.clear();
  return in;
}

//! Reach of a line prior's error [σ]: beyond 9 σ a segment's density holds under 1e-18 of its mass.
constexpr double kLineReach = 9.0;

//! Φ(hi) − Φ(lo) for lo ≤ hi, from the tail nearer both so that no mass is lost to rounding.
double normal_mass(double lo, double hi) {
  return lo > 0.0 ? normal_cdf(-lo) - normal_cdf(-hi) : normal_cdf(hi) - normal_cdf(lo);
}

//! Adds one segment a → b of a line prior, carrying `weight` of the mass, to the cells near it.
//! Each cell is mapped into the segment's frame (u along, v across), clipped to the band where the
//! density lives, and cut into slices between its vertices in u, where the cell's extent across
//! the segment [v_lo(u), v_hi(u)] is linear: the v integral is exact, the u integral 8-point
//! Gauss–Legendre on panels no wider than σa where the density changes along u (the ends) and
//! no longer than a change of σc in v_lo or v_hi.
void add_segment(const Grid& g, const std::array<double, 2>& a, const std::array<double, 2>& b,
                 double sd_across, double sd_along, double weight, std::vector<double>& mass) {
  using P = std::array<double, 2>;
  const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
  const P d{(b[0] - a[0]) / length, (b[1] - a[1]) / length};
  const auto to_segment = [&](const P& p) {
    const double x = p[0] - a[0], y = p[1] - a[1];
    return P{x * d[0] + y * d[1], -x * d[1] + y * d[0]};
  };
  const double u_lo = -kLineReach * sd_along, u_hi = length + kLineReach * sd_along;
  const double v_reach = kLineReach * sd_across;
  // The density changes along u only within the reach of the ends; between them it is 1 / L.
  const double end_lo = kLineReach * sd_along, end_hi = length - kLineReach * sd_along;
  const auto along = [&](double u) {  // [Φ(u / σa) − Φ((u − L) / σa)] / L, symmetric about L / 2
    const double w = 0.5 * length - std::abs(u - 0.5 * length);
    return (normal_cdf(w / sd_along) - normal_cdf((w - length) / sd_along)) / length;
  };

  // The band in the grid's frame, to bound the rows and, row by row, the columns.
  std::vector<P> band;
  for (const auto& [u, v] : {P{u_lo, -v_reach}, P{u_hi, -v_reach}, P{u_hi, v_reach}, P{u_lo, v_reach}})
    band.push_back({a[0] + u * d[0] - v * d[1], a[1] + u * d[1] + v * d[0]});
  double by0 = band[0][1], by1 = by0;
  for (const auto& p : band) {
    by0 = std::min(by0, p[1]);
    by1 = std::max(by1, p[1]);
  }
  const int j0 = clamped_index(std::floor((by0 - g.y_min) / g.cell_size), 0, g.ny);
  const int j1 = clamped_index(std::floor((by1 - g.y_min) / g.cell_size), -1, g.ny - 1);
  std::vector<double> cuts;
  for (int j = j0; j <= j1; ++j) {
    const double y0 = g.y_min + j * g.cell_size, y1 = y0 + g.cell_size;
    const auto strip = clipped_to_rectangle(band, g.x_min, y0, g.x_max(), y1);
    if (strip.empty()) continue;
    double sx0 = strip[0][0], sx1 = sx0;
    for (const auto& p : strip) {
      sx0 = std::min(sx0, p[0]);
      sx1 = std::max(sx1, p[0]);
    }
    const int i0 = clamped_index(std::floor((sx0 - g.x_min) / g.cell_size), 0, g.nx);
    const int i1 = clamped_index(std::floor((sx1 - g.x_min) / g.cell_size), -1, g.nx - 1);
    for (int i = i0; i <= i1; ++i) {
      const double x0 = g.x_min + i * g.cell_size, x1 = x0 + g.cell_size;
      const auto cell = clipped_to_rectangle(
          {to_segment({x0, y0}), to_segment({x1, y0}), to_segment({x1, y1}), to_segment({x0, y1})}, u_lo,
          -v_reach, u_hi, v_reach);
      if (cell.empty()) continue;
      // The cell's extent across the segment at u: linear between the vertices' u.
      const auto across = [&cell](double u) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t k = 0; k < cell.size(); ++k) {
          const P& p = cell[k];
          const P& q = cell[(k + 1) % cell.size()];
          if ((u < p[0] && u < q[0]) || (u > p[0] && u > q[0])) continue;
          const double v = p[0] == q[0] ? p[1] : p[1] + (u - p[0]) / (q[0] - p[0]) * (q[1] - p[1]);
          const double w = p[0] == q[0] ? q[1] : v;
          lo = std::min({lo, v, w});
          hi = std::max({hi, v, w});
        }
        return P{lo, hi};
      };
      cuts.clear();
      for (const auto& p : cell) cuts.push_back(p[0]);
      std::sort(cuts.begin(), cuts.end());
      for (double c : {end_lo, end_hi})
        if (c > cuts.front() && c < cuts.back()) cuts.push_back(c);
      std::sort(cuts.begin(), cuts.end());
      double sum = 0.0;
      for (std::size_t s = 0; s + 1 < cuts.size(); ++s) {
        const double s0 = cuts[s], s1 = cuts[s + 1];
        if (!(s1 > s0)) continue;
        // Just inside the slice's ends: at a vertical edge the extent jumps.
        const double inset = 1e-9 * (s1 - s0), t0 = s0 + inset, t1 = s1 - inset;
        const P e0 = across(t0), e1 = across(t1);
        const bool changes_along = s0 < end_lo || s1 > end_hi;
        const double spread =
            std::max({changes_along ? (s1 - s0) / sd_along : 0.0, std::abs(e1[0] - e0[0]) / sd_across,
                      std::abs(e1[1] - e0[1]) / sd_across});
        const int panels = std::max(1, static_cast<int>(std::ceil(spread)));
        const double h = (s1 - s0) / panels;
        for (int k = 0; k < panels; ++k) {
          const double mid = s0 + (k + 0.5) * h;
          for (std::size_t n = 0; n < kGaussNodes.size(); ++n) {
            const double u = mid + 0.5 * h * kGaussNodes[n];
            const double t = (u - t0) / (t1 - t0);
            const double lo = e0[0] + t * (e1[0] - e0[0]), hi = e0[1] + t * (e1[1] - e0[1]);
            sum += 0.5 * h * kGaussWeights[n] * along(u) * normal_mass(lo / sd_across, hi / sd_across);
          }
        }
      }
      mass[g.index(i, j)] += weight * sum;
    }
  }
}

void add_line(const Grid& g, const LinePrior& p, double weight, std::vector<double>& mass) {
  const auto& w = p.waypoints;
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < w.size(); ++k)
    total += std::hypot(w[k + 1][0] - w[k][0], w[k + 1][1] - w[k][1]);
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    const double share = std::hypot(w[k + 1][0] - w[k][0], w[k + 1][1] - w[k][1]) / total;
    add_segment(g, w[k], w[k + 1], p.cross_track_sd, p.along_sd(), weight * share, mass);
  }
}

void add_polygon(const Grid& g, const std::vector<std::array<double, 2>>& poly, double weight,
                 std::vector<double>& mass) {
  double px0 = poly[0][0], px1 = px0, py0 = poly[0][1], py1 = py0;
  for (const auto& v : poly) {
    px0 = std::min(px0, v[0]);
    px1 = std::max(px1, v[0]);
    py0 = std::min(py0, v[1]);
    py1 = std::max(py1, v[1]);
  }
  // Clamped to the grid in double before the conversion: a polygon far larger than the grid
  // covers all of it instead of overflowing an int.
  const int i0 = clamped_index(std::floor((px0 - g.x_min) / g.cell_size), 0, g.nx);
  const int i1 = clamped_index(std::floor((px1 - g.x_min) / g.cell_size), -1, g.nx - 1);
  const int j0 = clamped_index(std::floor((py0 - g.y_min) / g.cell_size), 0, g.ny);
  const int j1 = clamped_index(std::floor((py1 - g.y_min) / g.cell_size), -1, g.ny - 1);
  for (int j = j0; j <= j1; ++j) {
    const double y0 = g.y_min + j * g.cell_size;
    for (int i = i0; i <= i1; ++i) {
      const double x0 = g.x_min + i * g.cell_size;
      mass[g.index(i, j)] +=
          weight * polygon_rectangle_overlap(poly, x0, y0, x0 + g.cell_size, y0 + g.cell_size);
    }
  }
}

void add_prior(const Grid& g, const Prior& prior, double weight, std::vector<double>& mass) {
  if (const auto* gp = std::get_if<GaussianPrior>(&prior)) {
    add_gaussian(g, *gp, weight, mass);
  } else if (const auto* mp = std::get_if<GaussianMixturePrior>(&prior)) {
    double total = 0.0;
    for (const auto& c : mp->components) total += c.weight;
    for (const auto& c : mp->components) add_gaussian(g, c.gaussian, weight * c.weight / total, mass);
  } else if (const auto* rp = std::get_if<RectanglePrior>(&prior)) {
    const std::vector<std::array<double, 2>> poly{{rp->min[0], rp->min[1]},
                                                  {rp->max[0], rp->min[1]},
                                                  {rp->max[0], rp->max[1]},
                                                  {rp->min[0], rp->max[1]}};
    add_polygon(g, poly, weight / polygon_area(poly), mass);
  } else if (const auto* lp = std::get_if<LinePrior>(&prior)) {
    add_line(g, *lp, weight, mass);
  } else {
    const auto& poly = std::get<PolygonPrior>(prior).vertices;
    add_polygon(g, poly, weight / std::abs(polygon_area(poly)), mass);
  }
}

}  // namespace

void GaussianPrior::validate() const {
  if (!finite2(mean)) throw ParameterError("GaussianPrior.mean", "must be two finite numbers [m]");
  const auto [sxx, sxy, syy] = covariance;
  if (!std::isfinite(sxx) || !std::isfinite(sxy) || !std::isfinite(syy))
    throw ParameterError("GaussianPrior.covariance", "must be finite [m²]");
  if (sxx > kMaxSigma * kMaxSigma || syy > kMaxSigma * kMaxSigma)
    throw ParameterError("GaussianPrior.covariance", "a standard deviation must be at most 1e7 m");
  if (!(sxx > 0.0) || !(syy > 0.0) || !(sxx * syy - sxy * sxy > 0.0))
    throw ParameterError("GaussianPrior.covariance", "must be symmetric positive definite [m²]");
}

void GaussianMixturePrior::validate() const {
  if (components.empty())
    throw ParameterError("GaussianMixturePrior.components", "must hold at least one component");
  if (components.size() > kMaxComponents)
    throw ParameterError("GaussianMixturePrior.components",
                         "may hold at most " + std::to_string(kMaxComponents) + " components (got " +
                             std::to_string(components.size()) + ")");
  for (const auto& c : components) {
    if (!(c.weight > 0.0) || !(c.weight <= MixtureComponent::kMaxWeight))
      throw ParameterError("MixtureComponent.weight", "must be a number in (0, 1e9]");
    c.gaussian.validate();
  }
}

void RectanglePrior::validate() const {
  if (!finite2(min) || !finite2(max)) throw ParameterError("RectanglePrior.min", "must be finite [m]");
  if (!(max[0] > min[0]) || !(max[1] > min[1]))
    throw ParameterError("RectanglePrior.max", "must exceed min in both x and y");
}

void PolygonPrior::validate() const {
  if (vertices.size() < 3)
    throw ParameterError("PolygonPrior.vertices", "a polygon needs at least 3 vertices");
  if (vertices.size() > kMaxVertices)
    throw ParameterError("PolygonPrior.vertices", "a polygon may have at most " +
                                                      std::to_string(kMaxVertices) + " vertices (got " +
                                                      std::to_string(vertices.size()) + ")");
  for (const auto& v : vertices)
    if (!finite2(v)) throw ParameterError("PolygonPrior.vertices", "must be finite [m]");
  if (const auto crossing = first_self_crossing(vertices))
    throw ParameterError("PolygonPrior.vertices",
                         "must be a simple polygon: " + crossing->describe(vertices.size()));
  if (!(std::abs(polygon_area(vertices)) > 0.0))
    throw ParameterError("PolygonPrior.vertices", "the polygon has zero area");
}

void LinePrior::validate() const {
  if (waypoints.size() < 2) throw ParameterError("LinePrior.waypoints", "a track needs at least 2 waypoints");
  if (waypoints.size() > kMaxWaypoints)
    throw ParameterError("LinePrior.waypoints", "a track may have at most " + std::to_string(kMaxWaypoints) +
                                                    " waypoints (got " + std::to_string(waypoints.size()) +
                                                    ")");
  for (const auto& v : waypoints)
    if (!finite2(v)) throw ParameterError("LinePrior.waypoints", "must be finite [m]");
  for (std::size_t k = 1; k < waypoints.size(); ++k) {
    const double length =
        std::hypot(waypoints[k][0] - waypoints[k - 1][0], waypoints[k][1] - waypoints[k - 1][1]);
    if (!(length > 0.0))
      throw ParameterError("LinePrior.waypoints",
                           "waypoint " + std::to_string(k) + " repeats waypoint " + std::to_string(k - 1));
    if (!std::isfinite(length))
      throw ParameterError("LinePrior.waypoints", "the segment from waypoint " + std::to_string(k - 1) +
                                                      " is longer than a double holds");
  }
  const auto check_sd = [](double sd, const char* field) {
    if (!(sd > 0.0) || !(sd <= GaussianPrior::kMaxSigma))
      throw ParameterError(field, "must be a standard deviation in (0, 1e7] [m]");
  };
  check_sd(cross_track_sd, "LinePrior.cross_track_sd");
  if (along_track_sd) check_sd(*along_track_sd, "LinePrior.along_track_sd");
}

namespace {
using Point = std::array<double, 2>;

using detail::orientation;
using detail::segments_meet;
using detail::within;
}  // namespace

std::string SelfCrossing::describe(std::size_t n) const {
  const auto edge = [n](std::size_t k) {
    return "edge " + std::to_string(k) + " (vertices " + std::to_string(k) + " to " +
           std::to_string((k + 1) % n) + ")";
  };
  if (first_edge == second_edge)
    return "vertex " + std::to_string((first_edge + 1) % n) + " repeats vertex " + std::to_string(first_edge);
  if ((first_edge + 1) % n == second_edge) return edge(second_edge) + " folds back along " + edge(first_edge);
  return edge(first_edge) + " meets " + edge(second_edge);
}

// A sweep over the edges sorted by their west end: only pairs whose boxes overlap are tested,
// O(n log n) for a coastline.
std::optional<SelfCrossing> first_self_crossing(const std::vector<Point>& v) {
  const std::size_t n = v.size();
  // A repeated vertex or a fold first: it makes its neighbours meet too, and is the defect to name.
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = v[i];
    const Point& b = v[(i + 1) % n];
    if (a == b) return SelfCrossing{i, i};
    // The next edge shares b: it may go on straight or turn, but not fold back over this one.
    const Point& c = v[(i + 2) % n];
    if (n > 2 && orientation(a, b, c) == 0 &&
        (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]) > 0.0)
      return SelfCrossing{i, (i + 1) % n};
  }
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  const auto west = [&](std::size_t k) { return std::min(v[k][0], v[(k + 1) % n][0]); };
  const auto east = [&](std::size_t k) { return std::max(v[k][0], v[(k + 1) % n][0]); };
  std::sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return west(p) < west(q); });
  std::optional<SelfCrossing> crossing;  // the lowest pair of edges that meet
  for (std::size_t oi = 0; oi < n; ++oi) {
    const std::size_t i = order[oi];
    const double i_east = east(i);
    const double i_south = std::min(v[i][1], v[(i + 1) % n][1]),
                 i_north = std::max(v[i][1], v[(i + 1) % n][1]);
    for (std::size_t oj = oi + 1; oj < n && west(order[oj]) <= i_east; ++oj) {
      const std::size_t j = order[oj];
      if (std::min(v[j][1], v[(j + 1) % n][1]) > i_north || std::max(v[j][1], v[(j + 1) % n][1]) < i_south)
        continue;
      const std::size_t lo = std::min(i, j), hi = std::max(i, j);
      if (hi == lo + 1 || (lo == 0 && hi == n - 1)) continue;  // neighbours share a vertex
      if (segments_meet(v[lo], v[(lo + 1) % n], v[hi], v[(hi + 1) % n]) &&
          (!crossing || std::pair(lo, hi) < std::pair(crossing->first_edge, crossing->second_edge)))
        crossing = SelfCrossing{lo, hi};
    }
  }
  return crossing;
}

double polygon_area(const std::vector<std::array<double, 2>>& polygon) {
  double a = 0.0;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& p = polygon[k];
    const auto& q = polygon[(k + 1) % n];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a;
}

double polygon_rectangle_overlap(const std::vector<std::array<double, 2>>& polygon, double x0, double y0,
                                 double x1, double y1) {
  const auto in = clipped_to_rectangle(polygon, x0, y0, x1, y1);
  if (in.size() < 3) return 0.0;
  return std::abs(polygon_area(in));
}

Belief make_prior_belief(const Grid& grid, const Prior& prior) {
  grid.validate();
  std::visit([](const auto& p) { p.validate(); }, prior);
  std::vector<double> mass(grid.cell_count(), 0.0);
  add_prior(grid, prior, 1.0, mass);
  double inside = 0.0;
  for (double m : mass) inside += m;
  if (!(inside > 1e-12))
    throw ParameterError("Prior", "puts no probability mass on the grid (mass on grid " +
                                      std::to_string(inside) + "); move the grid or the prior");
  if (inside > 1.0) {  // quadrature rounding: never create mass
    for (double& m : mass) m /= inside;
    inside = 1.0;
  }
  return Belief(grid, std::move(mass), std::max(0.0, 1.0 - inside));
}

std::array<double, 2> prior_mean(const Prior& prior) {
  return std::visit(
      [](const auto& p) -> std::array<double, 2> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, GaussianPrior>) {
          return p.mean;
        } else if constexpr (std::is_same_v<P, GaussianMixturePrior>) {
          double total = 0.0;
          std::array<double, 2> mean{0.0, 0.0};
          for (const auto& c : p.components) {
            total += c.weight;
            mean[0] += c.weight * c.gaussian.mean[0];
            mean[1] += c.weight * c.gaussian.mean[1];
          }
          return {mean[0] / total, mean[1] / total};
        } else if constexpr (std::is_same_v<P, RectanglePrior>) {
          return {0.5 * (p.min[0] + p.max[0]), 0.5 * (p.min[1] + p.max[1])};
        } else if constexpr (std::is_same_v<P, LinePrior>) {
          const auto& w = p.waypoints;
          double total = 0.0;
          std::array<double, 2> mean{0.0, 0.0};
          for (std::size_t k = 0; k + 1 < w.size(); ++k) {
            const double length = std::hypot(w[k + 1][0] - w[k][0], w[k + 1][1] - w[k][1]);
            total += length;
            mean[0] += length * 0.5 * (w[k][0] + w[k + 1][0]);
            mean[1] += length * 0.5 * (w[k][1] + w[k + 1][1]);
          }
          return {mean[0] / total, mean[1] / total};
        } else {
          const auto& v = p.vertices;
          const double area = polygon_area(v);
          std::array<double, 2> centroid{0.0, 0.0};
          for (std::size_t k = 0; k < v.size(); ++k) {
            const auto& a = v[k];
            const auto& b = v[(k + 1) % v.size()];
            const double cross = a[0] * b[1] - b[0] * a[1];
            centroid[0] += (a[0] + b[0]) * cross;
            centroid[1] += (a[1] + b[1]) * cross;
          }
          return {centroid[0] / (6.0 * area), centroid[1] / (6.0 * area)};
        }
      },
      prior);
}

}  // namespace castaway
