#include "castaway/kernel.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "quadrature.hpp"

namespace castaway {
namespace {

using detail::composite_gauss_rule;
using detail::normal_cdf;
using detail::normal_pdf;

//! Accumulates point masses spread by tent weights onto integer offsets, then crops and normalises.
class TentDeposit {
 public:
  void add(double u, double v, double w) {  // u, v in cells
    const double fu = std::floor(u), fv = std::floor(v);
    const int i = static_cast<int>(fu), j = static_cast<int>(fv);
    const double a = u - fu, b = v - fv;
    at(i, j) += w * (1.0 - a) * (1.0 - b);
    at(i + 1, j) += w * a * (1.0 - b);
    at(i, j + 1) += w * (1.0 - a) * b;
    at(i + 1, j + 1) += w * a * b;
  }
  double& at(int i, int j) { return cells_[{j, i}]; }
  [[nodiscard]] DisplacementKernel finish(double truncation) const {
    double total = 0.0;
    for (const auto& [key, w] : cells_) total += w;
    if (!(total > 0.0)) throw std::invalid_argument("displacement kernel: no mass");
    int rx = 0, ry = 0;
    double dropped = 0.0;
    for (const auto& [key, w] : cells_) {
      if (w < truncation * total) {
        dropped += w;
        continue;
      }
      rx = std::max(rx, std::abs(key.second));
      ry = std::max(ry, std::abs(key.first));
    }
    std::vector<double> weights(static_cast<std::size_t>(2 * rx + 1) * (2 * ry + 1), 0.0);
    const double kept = total - dropped;
    for (const auto& [key, w] : cells_) {
      if (w < truncation * total) continue;
      weights[static_cast<std::size_t>(key.first + ry) * (2 * rx + 1) + (key.second + rx)] = w / kept;
    }
    return DisplacementKernel(rx, ry, std::move(weights), dropped / total);
  }

 private:
  std::map<std::pair<int, int>, double> cells_;  // (dj, di) → mass
};

//! E[tent(X − i)] for X ~ N(mu, s²), all in cells, for every integer i with non-negligible weight.
std::map<int, double> tent_weights_1d(double mu, double s) {
  std::map<int, double> w;
  if (s == 0.0) {
    const double f = std::floor(mu);
    w[static_cast<int>(f)] += 1.0 - (mu - f);
    w[static_cast<int>(f) + 1] += mu - f;
    return w;
  }
  // G(t) = E[(t − X)+]; the tent is the second difference of (t − x)+, so E[tent(X − i)] is the
  // second difference of G at i.
  auto G = [&](double t) {
    const double z = (t - mu) / s;
    return (t - mu) * normal_cdf(z) + s * normal_pdf(z);
  };
  const int lo = static_cast<int>(std::floor(mu - 9.0 * s)) - 1;
  const int hi = static_cast<int>(std::ceil(mu + 9.0 * s)) + 1;
  for (int i = lo; i <= hi; ++i) w[i] = std::max(0.0, G(i + 1.0) - 2.0 * G(i) + G(i - 1.0));
  return w;
}

}  // namespace

void WindDrift::validate() const {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(direction_mean)) throw std::invalid_argument("target.direction: must be a finite number");
  if (!(direction_sd >= 0.0) || !finite(direction_sd))
    throw std::invalid_argument("target.direction_sd: must be a finite number >= 0");
  if (!(speed_shape_a > 0.0) || !finite(speed_shape_a))
    throw std::invalid_argument("target.speed_shape_a: must be a finite number > 0");
  if (!(speed_shape_b > 0.0) || !finite(speed_shape_b))
    throw std::invalid_argument("target.speed_shape_b: must be a finite number > 0");
  if (!(max_wind_speed > 0.0) || !finite(max_wind_speed))
    throw std::invalid_argument("target.max_wind_speed: must be a finite number > 0 [m/s]");
  if (!(leeway > 0.0) || !finite(leeway))
    throw std::invalid_argument("target.leeway: must be a finite number > 0");
}

std::array<double, 2> WindDrift::mean_velocity() const {
  const double speed = leeway * max_wind_speed * speed_shape_a / (speed_shape_a + speed_shape_b);
  const double c = std::exp(-0.5 * direction_sd * direction_sd);  // E[cos(θ − μ)]
  return {speed * c * std::cos(direction_mean), speed * c * std::sin(direction_mean)};
}

std::array<double, 3> WindDrift::velocity_covariance() const {
  const double a = speed_shape_a, b = speed_shape_b;
  const double scale = leeway * max_wind_speed;
  const double ev2 = scale * scale * a * (a + 1.0) / ((a + b) * (a + b + 1.0));  // E[v²]
  const double e2 = std::exp(-2.0 * direction_sd * direction_sd);
  const double c2 = std::cos(2.0 * direction_mean), s2 = std::sin(2.0 * direction_mean);
  // E[cos²θ] = (1 + e^{−2σ²} cos 2μ)/2, E[sin²θ] = (1 − …)/2, E[cos θ sin θ] = e^{−2σ²} sin 2μ / 2.
  const auto m = mean_velocity();
  return {ev2 * 0.5 * (1.0 + e2 * c2) - m[0] * m[0], ev2 * 0.5 * e2 * s2 - m[0] * m[1],
          ev2 * 0.5 * (1.0 - e2 * c2) - m[1] * m[1]};
}

DisplacementKernel::DisplacementKernel(int rx, int ry, std::vector<double> weights, double truncated_mass)
    : rx_(rx), ry_(ry), w_(std::move(weights)), truncated_(truncated_mass) {
  if (rx < 0 || ry < 0 || w_.size() != static_cast<std::size_t>(2 * rx + 1) * (2 * ry + 1))
    throw std::invalid_argument("DisplacementKernel: weights must hold (2 ry + 1) × (2 rx + 1) values");
  find_factors();
}

void DisplacementKernel::find_factors() {
  fx_.assign(width(), 0.0);
  fy_.assign(height(), 0.0);
  double largest = 0.0;
  for (int dj = -ry_; dj <= ry_; ++dj)
    for (int di = -rx_; di <= rx_; ++di) {
      const double w = weight(di, dj);
      fx_[di + rx_] += w;
      fy_[dj + ry_] += w;
      largest = std::max(largest, w);
    }
  double total = 0.0;
  for (double v : fx_) total += v;
  for (double& v : fy_) v /= total;
  for (int dj = -ry_; dj <= ry_; ++dj)
    for (int di = -rx_; di <= rx_; ++di)
      if (std::abs(weight(di, dj) - fx_[di + rx_] * fy_[dj + ry_]) > 1e-12 * largest) {
        fx_.clear();
        fy_.clear();
        return;
      }
}

DisplacementKernel DisplacementKernel::truncated(double threshold) const {
  int rx = 0, ry = 0;
  double kept = 0.0;
  for (int dj = -ry_; dj <= ry_; ++dj)
    for (int di = -rx_; di <= rx_; ++di)
      if (weight(di, dj) >= threshold) {
        rx = std::max(rx, std::abs(di));
        ry = std::max(ry, std::abs(dj));
        kept += weight(di, dj);
      }
  if (!(kept > 0.0)) return *this;
  std::vector<double> w(static_cast<std::size_t>(2 * rx + 1) * (2 * ry + 1), 0.0);
  for (int dj = -ry; dj <= ry; ++dj)
    for (int di = -rx; di <= rx; ++di)
      if (weight(di, dj) >= threshold)
        w[static_cast<std::size_t>(dj + ry) * (2 * rx + 1) + (di + rx)] = weight(di, dj) / kept;
  return DisplacementKernel(rx, ry, std::move(w), truncated_ + (1.0 - kept));
}

std::array<double, 2> DisplacementKernel::mean() const {
  double mx = 0.0, my = 0.0;
  for (int dj = -ry_; dj <= ry_; ++dj)
    for (int di = -rx_; di <= rx_; ++di) {
      mx += di * weight(di, dj);
      my += dj * weight(di, dj);
    }
  return {mx, my};
}

std::array<double, 3> DisplacementKernel::covariance() const {
  const auto [mx, my] = mean();
  double xx = 0.0, xy = 0.0, yy = 0.0;
  for (int dj = -ry_; dj <= ry_; ++dj)
    for (int di = -rx_; di <= rx_; ++di) {
      const double w = weight(di, dj);
      xx += w * (di - mx) * (di - mx);
      xy += w * (di - mx) * (dj - my);
      yy += w * (dj - my) * (dj - my);
    }
  return {xx, xy, yy};
}

DisplacementKernel wind_drift_kernel(const WindDrift& d, double dt, double cell_size, double truncation,
                                     std::array<double, 2> frame_velocity) {
  d.validate();
  if (!(dt > 0.0) || !(cell_size > 0.0))
    throw std::invalid_argument("wind_drift_kernel: dt and cell_size must be > 0");
  const double reach = d.leeway * d.max_wind_speed * dt / cell_size;  // longest displacement [cells]
  const int speed_panels = std::clamp(static_cast<int>(std::ceil(2.0 * reach)) + 8, 8, 400);
  const double arc = reach * 16.0 * d.direction_sd;
  const int direction_panels =
      d.direction_sd == 0.0 ? 0 : std::clamp(static_cast<int>(std::ceil(2.0 * arc)) + 8, 8, 400);
  const double a = d.speed_shape_a, b = d.speed_shape_b;
  const double log_norm = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  std::vector<std::pair<double, double>> directions;
  if (direction_panels == 0) {
    directions.emplace_back(d.direction_mean, 1.0);
  } else {
    for (const auto& [x, w] : composite_gauss_rule(-8.0, 8.0, direction_panels))
      directions.emplace_back(d.direction_mean + d.direction_sd * x, w * normal_pdf(x));
  }
  const double fu = frame_velocity[0] * dt / cell_size, fv = frame_velocity[1] * dt / cell_size;
  TentDeposit deposit;
  for (const auto& [s, ws] : composite_gauss_rule(0.0, 1.0, speed_panels)) {
    const double density = std::exp(log_norm + (a - 1.0) * std::log(s) + (b - 1.0) * std::log1p(-s));
    const double r = reach * s;
    for (const auto& [theta, wt] : directions)
      deposit.add(r * std::cos(theta) - fu, r * std::sin(theta) - fv, ws * density * wt);
  }
  return deposit.finish(truncation);
}

DisplacementKernel gaussian_displacement_kernel(std::array<double, 2> velocity,
                                                std::array<double, 3> diffusion, double dt, double cell_size,
                                                double truncation) {
  if (!(dt > 0.0) || !(cell_size > 0.0))
    throw std::invalid_argument("gaussian_displacement_kernel: dt and cell_size must be > 0");
  const auto [dxx, dxy, dyy] = diffusion;
  if (!(dxx >= 0.0) || !(dyy >= 0.0) || dxx * dyy - dxy * dxy < 0.0)
    throw std::invalid_argument("target.diffusion: must be a positive semi-definite covariance rate [m²/s]");
  const double mx = velocity[0] * dt / cell_size, my = velocity[1] * dt / cell_size;
  const double sxx = dxx * dt / (cell_size * cell_size), sxy = dxy * dt / (cell_size * cell_size),
               syy = dyy * dt / (cell_size * cell_size);
  TentDeposit deposit;
  if (sxy == 0.0) {  // separable and exact: truncate each axis, so the product stays rank one
    auto axis = [&](double mu, double var) {
      auto w = tent_weights_1d(mu, std::sqrt(var));
      double kept = 0.0, dropped = 0.0;
      for (auto it = w.begin(); it != w.end();) {
        if (it->second < truncation) {
          dropped += it->second;
          it = w.erase(it);
        } else {
          kept += it->second;
          ++it;
        }
      }
      for (auto& [i, v] : w) v /= kept;
      return std::make_pair(w, dropped / (kept + dropped));
    };
    const auto [wx, lost_x] = axis(mx, sxx);
    const auto [wy, lost_y] = axis(my, syy);
    int rx = 0, ry = 0;
    for (const auto& [i, v] : wx) rx = std::max(rx, std::abs(i));
    for (const auto& [j, v] : wy) ry = std::max(ry, std::abs(j));
    std::vector<double> weights(static_cast<std::size_t>(2 * rx + 1) * (2 * ry + 1), 0.0);
    for (const auto& [j, vy] : wy)
      for (const auto& [i, vx] : wx)
        weights[static_cast<std::size_t>(j + ry) * (2 * rx + 1) + (i + rx)] = vx * vy;
    return DisplacementKernel(rx, ry, std::move(weights), lost_x + lost_y);
  }
  // Correlated: quadrature along the principal axes.
  const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  const double l1 = 0.5 * tr + disc, l2 = std::max(0.0, 0.5 * tr - disc);
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const double c = std::cos(angle), s = std::sin(angle);
  const double s1 = std::sqrt(l1), s2 = std::sqrt(l2);
  const int panels = std::clamp(static_cast<int>(std::ceil(16.0 * s1)) + 4, 4, 400);
  const auto rule = composite_gauss_rule(-8.0, 8.0, panels);
  for (const auto& [z1, w1] : rule)
    for (const auto& [z2, w2] : rule) {
      const double u = mx + c * s1 * z1 - s * s2 * z2;
      const double v = my + s * s1 * z1 + c * s2 * z2;
      deposit.add(u, v, w1 * normal_pdf(z1) * w2 * normal_pdf(z2));
    }
  return deposit.finish(truncation);
}

DisplacementKernel compose(const DisplacementKernel& p, const DisplacementKernel& q) {
  const int rx = p.radius_x() + q.radius_x(), ry = p.radius_y() + q.radius_y();
  const int w = 2 * rx + 1;
  std::vector<double> out(static_cast<std::size_t>(w) * (2 * ry + 1), 0.0);
  for (int pj = -p.radius_y(); pj <= p.radius_y(); ++pj)
    for (int pi = -p.radius_x(); pi <= p.radius_x(); ++pi) {
      const double a = p.weight(pi, pj);
      if (a == 0.0) continue;
      for (int qj = -q.radius_y(); qj <= q.radius_y(); ++qj)
        for (int qi = -q.radius_x(); qi <= q.radius_x(); ++qi)
          out[static_cast<std::size_t>(pj + qj + ry) * w + (pi + qi + rx)] += a * q.weight(qi, qj);
    }
  return DisplacementKernel(rx, ry, std::move(out), p.truncated_mass() + q.truncated_mass());
}

DisplacementKernel repeated(const DisplacementKernel& kernel, int steps) {
  if (steps < 1) throw std::invalid_argument("repeated: steps must be >= 1");
  DisplacementKernel result, base = kernel;
  bool first = true;
  for (int n = steps; n > 0; n >>= 1) {
    if (n & 1) {
      result = first ? base : compose(result, base);
      first = false;
    }
    if (n > 1) base = compose(base, base);
  }
  return result;
}

}  // namespace castaway
