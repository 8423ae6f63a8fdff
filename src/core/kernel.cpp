#include "castaway/core/kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "checks.hpp"
#include "quadrature.hpp"

namespace castaway {
namespace {

//! log Γ(x) for x > 0. std::lgamma writes the sign of Γ to the global signgam, a data race when
//! two threads build kernels at once; glibc's lgamma_r returns it instead.
double log_gamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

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
  //! `field`: what to name when the quadrature put no (or no finite) mass on the kernel.
  [[nodiscard]] DisplacementKernel finish(double truncation, const std::string& field) const {
    double total = 0.0;
    for (const auto& [key, w] : cells_) total += w;
    if (!(total > 0.0) || !std::isfinite(total))
      throw ParameterError(
          field, "the displacement kernel has no mass (total weight " + detail::format_value(total) + ")");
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

//! Refuses, before anything is allocated, a kernel whose node displacements span [u0, u1] × [v0, v1]
//! cells: the tent weights reach floor(u) and floor(u) + 1, and the kernel is the box symmetric
//! about zero around them. Computed in double, so that no size overflows an int.
void check_kernel_box(double u0, double u1, double v0, double v1, double dt, double cell_size) {
  const double rx = std::max(std::abs(std::floor(u0)), std::abs(std::floor(u1) + 1.0));
  const double ry = std::max(std::abs(std::floor(v0)), std::abs(std::floor(v1) + 1.0));
  const double cells = (2.0 * rx + 1.0) * (2.0 * ry + 1.0);
  if (!(cells <= static_cast<double>(DisplacementKernel::kMaxCells)))
    throw ParameterError("KernelMotion", "the displacement kernel of one " + detail::format_value(dt) +
                                             " s step on " + detail::format_value(cell_size) +
                                             " m cells would have " + detail::format_count(cells) +
                                             " cells, more than " +
                                             std::to_string(DisplacementKernel::kMaxCells) +
                                             ": the target crosses too many cells in a step (use larger "
                                             "cells or a shorter MissionOptions.dt)");
}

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

//! The reference weights tilted to the nearest (least relative entropy) weights whose features
//! have the given means: w_n ∝ r_n exp(λ·(f_n − target)), λ by Newton's method on the convex dual
//! log Σ r_n exp(λ·(f_n − target)). The tilt keeps the support and never makes a weight negative.
//! False when it does not converge: the target lies outside (or on the edge of) what non-negative
//! weights on that support can have.
//! `feature(k)` gives weight k's features (computed, not stored: a kernel may have millions of cells).
template <std::size_t F, class Features>
bool tilt_to_moments(const std::vector<double>& reference, const Features& feature,
                     const std::array<double, F>& target, std::array<double, F>& lambda,
                     std::vector<double>& out) {
  const std::size_t n = reference.size();
  std::vector<double> exponent(n);
  // Converged when every feature's mean is within rounding of its target: relative to the
  // features' spread over the support.
  std::array<double, F> tolerance{};
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t a = 0; a < F; ++a)
      tolerance[a] = std::max(tolerance[a], std::abs(feature(k)[a] - target[a]));
  for (double& t : tolerance) t = 1e-10 * (1.0 + t);
  // log Σ r exp(λ·g) with g = f − target, and the tilted weights normalised into `out`.
  auto evaluate = [&](const std::array<double, F>& l) {
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
      if (reference[k] <= 0.0) continue;
      const std::array<double, F> f = feature(k);
      double s = 0.0;
      for (std::size_t a = 0; a < F; ++a) s += l[a] * (f[a] - target[a]);
      exponent[k] = s;
      top = std::max(top, s);
    }
    double z = 0.0;
    out.assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      if (reference[k] <= 0.0) continue;
      out[k] = reference[k] * std::exp(exponent[k] - top);
      z += out[k];
    }
    for (double& w : out) w /= z;
    return top + std::log(z);
  };
  double dual = evaluate(lambda);
  for (int iteration = 0; iteration < 100; ++iteration) {
    // The gradient (the tilted means of g), then the Hessian (their covariance) in a second,
    // centred pass: one pass loses the small differences of large second moments.
    std::array<double, F> gradient{};
    for (std::size_t k = 0; k < n; ++k)
      if (out[k] != 0.0) {
        const std::array<double, F> f = feature(k);
        for (std::size_t a = 0; a < F; ++a) gradient[a] += out[k] * (f[a] - target[a]);
      }
    std::array<std::array<double, F>, F> hessian{};
    for (std::size_t k = 0; k < n; ++k) {
      if (out[k] == 0.0) continue;
      std::array<double, F> g = feature(k);
      for (std::size_t a = 0; a < F; ++a) g[a] -= target[a] + gradient[a];
      for (std::size_t a = 0; a < F; ++a)
        for (std::size_t b = 0; b < F; ++b) hessian[a][b] += out[k] * g[a] * g[b];
    }
    bool converged = true;
    for (std::size_t a = 0; a < F; ++a)
      if (!(std::abs(gradient[a]) <= tolerance[a])) converged = false;
    if (converged) return true;
    // Newton's step: H Δ = −∇ with H the covariance of g under the tilted weights (plus a ridge for
    // directions the support does not span), by Gaussian elimination with partial pivoting.
    double largest = 0.0;
    for (std::size_t a = 0; a < F; ++a) largest = std::max(largest, hessian[a][a]);
    if (!(largest > 0.0) || !std::isfinite(largest)) return false;
    std::array<double, F> step;
    for (std::size_t a = 0; a < F; ++a) {
      hessian[a][a] += 1e-14 * largest;
      step[a] = -gradient[a];
    }
    for (std::size_t c = 0; c < F; ++c) {
      std::size_t pivot = c;
      for (std::size_t r = c + 1; r < F; ++r)
        if (std::abs(hessian[r][c]) > std::abs(hessian[pivot][c])) pivot = r;
      std::swap(hessian[c], hessian[pivot]);
      std::swap(step[c], step[pivot]);
      for (std::size_t r = c + 1; r < F; ++r) {
        const double factor = hessian[r][c] / hessian[c][c];
        for (std::size_t b = c; b < F; ++b) hessian[r][b] -= factor * hessian[c][b];
        step[r] -= factor * step[c];
      }
    }
    for (std::size_t c = F; c-- > 0;) {
      for (std::size_t b = c + 1; b < F; ++b) step[c] -= hessian[c][b] * step[b];
      step[c] /= hessian[c][c];
    }
    // Backtracking until the dual decreases enough (Armijo).
    double slope = 0.0;
    for (std::size_t a = 0; a < F; ++a) slope += gradient[a] * step[a];
    if (!(slope < 0.0)) return false;
    double t = 1.0;
    std::array<double, F> trial;
    for (;;) {
      for (std::size_t a = 0; a < F; ++a) trial[a] = lambda[a] + t * step[a];
      const double value = evaluate(trial);
      if (value <= dual + 1e-4 * t * slope) {
        // No progress left in double precision: converged if nearly there.
        const bool stalled = dual - value <= 1e-15 * (1.0 + std::abs(dual));
        dual = value;
        lambda = trial;
        if (stalled) {
          for (std::size_t a = 0; a < F; ++a)
            if (!(std::abs(gradient[a]) <= 1e2 * tolerance[a])) return false;
          return true;
        }
        break;
      }
      t *= 0.5;
      if (t < 1e-12) {  // no further progress in double precision: converged if nearly there
        evaluate(lambda);
        for (std::size_t a = 0; a < F; ++a)
          if (!(std::abs(gradient[a]) <= 1e2 * tolerance[a])) return false;
        return true;
      }
    }
  }
  return false;
}

//! tilt_to_moments towards `wanted`, or where that is out of reach, to the moments nearest it on
//! the way from the reference's own (`reference_moments`, where the tilt is zero): bisection on the
//! blend of the two, warm-started from the last success.
template <std::size_t F, class Features>
std::vector<double> tilt_to_nearest_moments(const std::vector<double>& reference, const Features& feature,
                                            const std::array<double, F>& wanted,
                                            const std::array<double, F>& reference_moments) {
  auto blend = [&](double t) {
    std::array<double, F> target;
    for (std::size_t a = 0; a < F; ++a) target[a] = (1.0 - t) * wanted[a] + t * reference_moments[a];
    return target;
  };
  std::array<double, F> lambda{};
  std::vector<double> weights;
  if (tilt_to_moments<F>(reference, feature, blend(0.0), lambda, weights)) return weights;
  double reachable = 1.0, unreachable = 0.0;
  std::array<double, F> best{};
  std::vector<double> best_weights = reference;
  for (int halving = 0; halving < 20; ++halving) {
    const double t = 0.5 * (reachable + unreachable);
    std::array<double, F> trial = best;
    if (tilt_to_moments<F>(reference, feature, blend(t), trial, weights)) {
      reachable = t;
      best = trial;
      best_weights = weights;
    } else {
      unreachable = t;
    }
  }
  return best_weights;
}

//! A variance below frac(m)(1 − frac(m)) [cells²] needs all the mass on the two cells about the
//! mean m, where the tilt diverges: aim just inside that bound.
double reachable_variance(double mean, double variance) {
  const double f = mean - std::floor(mean);
  return std::max(variance, 1.01 * f * (1.0 - f));
}

//! `kernel` with its mean and covariance replaced by the displacement's, `mean` {di, dj} [cells]
//! and `covariance` {xx, xy, yy} [cells²], by the least tilt of its weights (tilt_to_moments). The
//! tent weights keep the mean but add up to a quarter cell² of variance per axis (the spread of
//! each displacement over its neighbouring cells), which every step would add to the belief's
//! spread; the tilt takes it back. Where no non-negative weights on the kernel's cells have the
//! displacement's covariance (a spread narrower than the sub-cell part of the mean move allows:
//! at least frac(m)(1 − frac(m)) cells² per axis), it comes as close as it can.
DisplacementKernel match_moments(const DisplacementKernel& kernel, std::array<double, 2> mean,
                                 std::array<double, 3> covariance) {
  const int width = kernel.width();
  auto feature = [&](std::size_t k) {
    const double x = static_cast<int>(k % width) - kernel.radius_x() - mean[0];
    const double y = static_cast<int>(k / width) - kernel.radius_y() - mean[1];
    return std::array<double, 5>{x, y, x * x, x * y, y * y};
  };
  std::array<double, 5> own{};  // the kernel's own feature means
  for (std::size_t k = 0; k < kernel.weights().size(); ++k) {
    const auto f = feature(k);
    for (std::size_t a = 0; a < 5; ++a) own[a] += kernel.weights()[k] * f[a];
  }
  // A larger variance on the diagonal keeps the covariance positive semi-definite.
  const std::array<double, 5> wanted{0.0, 0.0, reachable_variance(mean[0], covariance[0]), covariance[1],
                                     reachable_variance(mean[1], covariance[2])};
  return DisplacementKernel(kernel.radius_x(), kernel.radius_y(),
                            tilt_to_nearest_moments<5>(kernel.weights(), feature, wanted, own),
                            kernel.truncated_mass());
}

//! One axis of a separable kernel: offsets → weights with the mean `mean` and variance `variance`
//! [cells, cells²], as match_moments does in two dimensions.
std::map<int, double> match_moments_1d(const std::map<int, double>& weights, double mean, double variance) {
  std::vector<double> reference;
  std::vector<double> offsets;  // i − mean
  std::array<double, 2> own{};
  for (const auto& [i, w] : weights) {
    reference.push_back(w);
    offsets.push_back(i - mean);
    own[0] += w * offsets.back();
    own[1] += w * offsets.back() * offsets.back();
  }
  auto feature = [&](std::size_t k) { return std::array<double, 2>{offsets[k], offsets[k] * offsets[k]}; };
  const std::vector<double> tilted =
      tilt_to_nearest_moments<2>(reference, feature, {0.0, reachable_variance(mean, variance)}, own);
  std::map<int, double> matched;
  std::size_t k = 0;
  for (const auto& [i, w] : weights) matched[i] = tilted[k++];
  return matched;
}

}  // namespace

void WindDrift::validate() const {
  if (!std::isfinite(direction_mean))
    throw ParameterError("WindDrift.direction_mean",
                         "must be a finite number (got " + detail::format_value(direction_mean) + ")");
  detail::require_in(direction_sd, "WindDrift.direction_sd", 0.0, true, kMaxDirectionSd, true, "rad");
  detail::require_in(speed_shape_a, "WindDrift.speed_shape_a", kMinSpeedShape, true, kMaxSpeedShape, true);
  detail::require_in(speed_shape_b, "WindDrift.speed_shape_b", kMinSpeedShape, true, kMaxSpeedShape, true);
  detail::require_in(max_wind_speed, "WindDrift.max_wind_speed", 0.0, false, kMaxWindSpeed, true, "m/s");
  detail::require_in(leeway, "WindDrift.leeway", 0.0, false, kMaxLeeway, true);
}

void validate_diffusion(const std::array<double, 3>& diffusion) {
  const auto [dxx, dxy, dyy] = diffusion;
  if (!std::isfinite(dxx) || !std::isfinite(dxy) || !std::isfinite(dyy))
    throw ParameterError("KernelMotion.diffusion", "must be finite [m²/s]");
  // Both products can overflow to infinity, their difference to NaN: then compare square roots.
  const double det = dxx * dyy - dxy * dxy;
  const bool definite = std::isnan(det) ? std::abs(dxy) <= std::sqrt(dxx) * std::sqrt(dyy) : det >= 0.0;
  if (!(dxx >= 0.0) || !(dyy >= 0.0) || !definite)
    throw ParameterError("KernelMotion.diffusion", "must be a positive semi-definite covariance rate [m²/s]");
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
  // Sizes in 64 bits: 2 rx + 1 must not overflow before it is compared.
  const std::int64_t cells = (2 * std::int64_t{rx} + 1) * (2 * std::int64_t{ry} + 1);
  if (rx < 0 || ry < 0 || cells > kMaxCells)
    throw ParameterError("DisplacementKernel",
                         "radii must be >= 0 and the box at most " + std::to_string(kMaxCells) + " cells");
  if (w_.size() != static_cast<std::size_t>(cells))
    throw ParameterError("DisplacementKernel", "weights must hold (2 ry + 1) × (2 rx + 1) values");
  double total = 0.0;
  for (const double w : w_) {
    if (!(w >= 0.0) || !std::isfinite(w))
      throw ParameterError("DisplacementKernel", "weights must be finite and >= 0");
    total += w;
  }
  if (!(total > 0.0) || !std::isfinite(total))
    throw ParameterError("DisplacementKernel",
                         "the weights move no mass (total " + detail::format_value(total) + ")");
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
  if (!(dt > 0.0) || !std::isfinite(dt) || !(cell_size > 0.0) || !std::isfinite(cell_size))
    throw std::invalid_argument("wind_drift_kernel: dt and cell_size must be finite numbers > 0");
  if (!(truncation >= 0.0 && truncation < 1.0))
    throw std::invalid_argument("wind_drift_kernel: truncation must be in [0, 1)");
  if (!std::isfinite(frame_velocity[0]) || !std::isfinite(frame_velocity[1]))
    throw std::invalid_argument("wind_drift_kernel: frame_velocity must be finite");
  const double reach = d.leeway * d.max_wind_speed * dt / cell_size;  // longest displacement [cells]
  const double a = d.speed_shape_a, b = d.speed_shape_b;
  // The speed quadrature covers the Beta's mass: within 40 standard deviations of its mean lies all
  // but about e^-40 of a log-concave density (shapes >= 1), and panels no wider than 1.25 standard
  // deviations resolve its peak (a nearly constant speed, shapes near 1000). A broad Beta (the
  // paper's, a raft's) keeps the whole of [0, 1] and the panels its reach alone asks for.
  const double speed_mean = a / (a + b);
  const double speed_sd = std::sqrt(a * b / ((a + b) * (a + b) * (a + b + 1.0)));
  const double s0 = std::max(0.0, speed_mean - 40.0 * speed_sd);
  const double s1 = std::min(1.0, speed_mean + 40.0 * speed_sd);
  // Panel counts in double, clamped before the conversion: a huge reach must not overflow an int.
  const double by_reach = std::clamp(std::ceil(2.0 * reach * (s1 - s0)) + 8.0, 8.0, 400.0);
  const double by_spread = std::ceil((s1 - s0) / (1.25 * speed_sd));
  const int speed_panels = static_cast<int>(std::max(by_reach, std::min(by_spread, 400.0)));
  const double arc = reach * 16.0 * d.direction_sd;
  const int direction_panels =
      d.direction_sd == 0.0 ? 0 : static_cast<int>(std::clamp(std::ceil(2.0 * arc) + 8.0, 8.0, 400.0));
  const double log_norm = log_gamma(a + b) - log_gamma(a) - log_gamma(b);
  struct Direction {
    double cos, sin, weight;
  };
  std::vector<Direction> directions;
  auto add_direction = [&](double theta, double w) {
    directions.push_back({std::cos(theta), std::sin(theta), w});
  };
  if (direction_panels == 0) {
    add_direction(d.direction_mean, 1.0);
  } else {
    for (const auto& [x, w] : composite_gauss_rule(-8.0, 8.0, direction_panels))
      add_direction(d.direction_mean + d.direction_sd * x, w * normal_pdf(x));
  }
  const double fu = frame_velocity[0] * dt / cell_size, fv = frame_velocity[1] * dt / cell_size;
  // Every node lies at r (cos θ, sin θ) − (fu, fv) with 0 <= r <= reach: the box they span.
  double c0 = 0.0, c1 = 0.0, n0 = 0.0, n1 = 0.0;
  for (const auto& dir : directions) {
    c0 = std::min(c0, dir.cos);
    c1 = std::max(c1, dir.cos);
    n0 = std::min(n0, dir.sin);
    n1 = std::max(n1, dir.sin);
  }
  check_kernel_box(reach * c0 - fu, reach * c1 - fu, reach * n0 - fv, reach * n1 - fv, dt, cell_size);
  TentDeposit deposit;
  for (const auto& [s, ws] : composite_gauss_rule(s0, s1, speed_panels)) {
    const double density = std::exp(log_norm + (a - 1.0) * std::log(s) + (b - 1.0) * std::log1p(-s));
    const double r = reach * s;
    for (const auto& dir : directions)
      deposit.add(r * dir.cos - fu, r * dir.sin - fv, ws * density * dir.weight);
  }
  const auto m = d.mean_velocity();
  const auto c = d.velocity_covariance();
  const double cells2 = dt * dt / (cell_size * cell_size);
  return match_moments(deposit.finish(truncation, "WindDrift.speed_shape_a"),
                       {m[0] * dt / cell_size - fu, m[1] * dt / cell_size - fv},
                       {c[0] * cells2, c[1] * cells2, c[2] * cells2});
}

DisplacementKernel gaussian_displacement_kernel(std::array<double, 2> velocity,
                                                std::array<double, 3> diffusion, double dt, double cell_size,
                                                double truncation) {
  if (!(dt > 0.0) || !std::isfinite(dt) || !(cell_size > 0.0) || !std::isfinite(cell_size))
    throw std::invalid_argument("gaussian_displacement_kernel: dt and cell_size must be finite numbers > 0");
  if (!(truncation >= 0.0 && truncation < 1.0))
    throw std::invalid_argument("gaussian_displacement_kernel: truncation must be in [0, 1)");
  if (!std::isfinite(velocity[0]) || !std::isfinite(velocity[1]))
    throw ParameterError("KernelMotion.velocity", "must be finite [m/s]");
  validate_diffusion(diffusion);
  const auto [dxx, dxy, dyy] = diffusion;
  const double mx = velocity[0] * dt / cell_size, my = velocity[1] * dt / cell_size;
  const double sxx = dxx * dt / (cell_size * cell_size), sxy = dxy * dt / (cell_size * cell_size),
               syy = dyy * dt / (cell_size * cell_size);
  TentDeposit deposit;
  if (sxy == 0.0) {  // separable and exact: truncate each axis, so the product stays rank one
    // tent_weights_1d reaches 9 standard deviations and a cell beyond.
    const double ex = 9.0 * std::sqrt(sxx) + 1.0, ey = 9.0 * std::sqrt(syy) + 1.0;
    check_kernel_box(mx - ex, mx + ex, my - ey, my + ey, dt, cell_size);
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
      if (!(kept > 0.0) || !std::isfinite(kept))
        throw ParameterError("KernelMotion.diffusion", "the displacement kernel has no mass (total weight " +
                                                           detail::format_value(kept) + ")");
      for (auto& [i, v] : w) v /= kept;
      return std::make_pair(match_moments_1d(w, mu, var), dropped / (kept + dropped));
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
  // The nodes reach 8 standard deviations along each principal axis.
  const double ex = 8.0 * (std::abs(c) * s1 + std::abs(s) * s2),
               ey = 8.0 * (std::abs(s) * s1 + std::abs(c) * s2);
  check_kernel_box(mx - ex, mx + ex, my - ey, my + ey, dt, cell_size);
  const int panels = static_cast<int>(std::clamp(std::ceil(16.0 * s1) + 4.0, 4.0, 400.0));
  const auto rule = composite_gauss_rule(-8.0, 8.0, panels);
  for (const auto& [z1, w1] : rule)
    for (const auto& [z2, w2] : rule) {
      const double u = mx + c * s1 * z1 - s * s2 * z2;
      const double v = my + s * s1 * z1 + c * s2 * z2;
      deposit.add(u, v, w1 * normal_pdf(z1) * w2 * normal_pdf(z2));
    }
  return match_moments(deposit.finish(truncation, "KernelMotion.diffusion"), {mx, my}, {sxx, sxy, syy});
}

DisplacementKernel compose(const DisplacementKernel& p, const DisplacementKernel& q) {
  // The sizes are checked before the result is allocated (repeated squaring doubles them).
  const std::int64_t rx64 = std::int64_t{p.radius_x()} + q.radius_x(),
                     ry64 = std::int64_t{p.radius_y()} + q.radius_y();
  if ((2 * rx64 + 1) * (2 * ry64 + 1) > DisplacementKernel::kMaxCells)
    throw std::invalid_argument("compose: the kernel of the combined steps would have more than " +
                                std::to_string(DisplacementKernel::kMaxCells) + " cells");
  const int rx = static_cast<int>(rx64), ry = static_cast<int>(ry64);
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

DisplacementKernel repeated(const DisplacementKernel& kernel, int steps, double truncation) {
  if (steps < 1) throw std::invalid_argument("repeated: steps must be >= 1");
  if (!(truncation >= 0.0 && truncation < 1.0))
    throw std::invalid_argument("repeated: truncation must be in [0, 1)");
  const auto product = [&](const DisplacementKernel& p, const DisplacementKernel& q) {
    return truncation > 0.0 ? compose(p, q).truncated(truncation) : compose(p, q);
  };
  DisplacementKernel result, base = kernel;
  bool first = true;
  for (int n = steps; n > 0; n >>= 1) {
    if (n & 1) {
      result = first ? base : product(result, base);
      first = false;
    }
    if (n > 1) base = product(base, base);
  }
  return result;
}

DisplacementKernel steps_kernel(const DisplacementKernel& kernel, int steps, std::array<double, 2> mean,
                                std::array<double, 3> covariance, double truncation) {
  DisplacementKernel all = repeated(kernel, steps, truncation);
  if (steps == 1) return all;
  return match_moments(all, mean, covariance);
}

}  // namespace castaway
