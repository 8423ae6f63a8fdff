#include "castaway/core/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "checks.hpp"
#include "window_kernels.hpp"

namespace castaway {

double SensorModel::range_below(double threshold) const {
  double hi = 1.0;
  while (detection_probability(hi) >= threshold) {
    hi *= 2.0;
    if (hi > 1e8)
      throw ParameterError("DetectionTable.threshold", "the detection likelihood stays at or above " +
                                                           detail::format_value(threshold) +
                                                           " beyond 1e8 m; raise the threshold");
  }
  double lo = 0.0;
  for (int it = 0; it < 200 && hi - lo > 1e-9 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (detection_probability(mid) >= threshold ? lo : hi) = mid;
  }
  return hi;
}

namespace {
//! Eq. (19)–(21): P(D | r) = P_std (d_std / d)^4 exp(−2 (α d − α_std d_std)), d = √(h² + r²).
double radar_detection_probability(const RadarParameters& p, double ground_range) {
  const double d = std::hypot(p.altitude, ground_range);
  const double ratio = p.d_std / d;
  const double r2 = ratio * ratio;
  return p.p_std * r2 * r2 * std::exp(-2.0 * (p.alpha * d - p.alpha_std * p.d_std));
}
}  // namespace

void RadarParameters::validate() const {
  detail::require_in(p_std, "RadarParameters.p_std", 0.0, false, 1.0, true);
  detail::require_in(d_std, "RadarParameters.d_std", 0.0, false, kMaxDistance, true, "m");
  detail::require_in(altitude, "RadarParameters.altitude", 0.0, false, kMaxDistance, true, "m");
  detail::require_in(alpha, "RadarParameters.alpha", 0.0, true, kMaxAttenuation, true, "1/m");
  detail::require_in(alpha_std, "RadarParameters.alpha_std", 0.0, true, kMaxAttenuation, true, "1/m");
  const double p0 = radar_detection_probability(*this, 0.0);
  if (!(p0 <= 1.0))
    throw ParameterError("RadarParameters", "the radar's detection probability directly below it is " +
                                                std::to_string(p0) +
                                                ", must be <= 1 (raise altitude or lower p_std)");
}

// A sensor refuses parameters its validate() refuses: a model built in code is checked as one read
// from a file is.
RadarSensor::RadarSensor(RadarParameters parameters) : p_(parameters) { p_.validate(); }

double RadarSensor::detection_probability(double ground_range) const {
  return radar_detection_probability(p_, ground_range);
}

std::unique_ptr<SensorModel> RadarSensor::clone() const { return std::make_unique<RadarSensor>(*this); }

void DiscParameters::validate() const {
  detail::require_in(p_max, "DiscParameters.p_max", 0.0, false, 1.0, true);
  detail::require_in(radius, "DiscParameters.radius", 0.0, true, kMaxRange, true, "m");
  detail::require_in(edge_width, "DiscParameters.edge_width", 0.0, false, kMaxRange, true, "m");
}

DiscSensor::DiscSensor(DiscParameters parameters) : p_(parameters) { p_.validate(); }

double DiscSensor::detection_probability(double r) const {
  if (r <= p_.radius) return p_.p_max;
  if (r >= p_.radius + p_.edge_width) return 0.0;
  return p_.p_max * 0.5 * (1.0 + std::cos(std::numbers::pi * (r - p_.radius) / p_.edge_width));
}

double DiscSensor::range_below(double threshold) const {
  if (threshold >= p_.p_max) return p_.radius;
  return p_.radius + p_.edge_width * std::acos(2.0 * threshold / p_.p_max - 1.0) / std::numbers::pi;
}

std::unique_ptr<SensorModel> DiscSensor::clone() const { return std::make_unique<DiscSensor>(*this); }

namespace {

//! ∫_a^b P(r) 2πr dr by composite Simpson.
double sweep_integral(const SensorModel& s, double a, double b, int n = 4000) {
  if (!(b > a)) return 0.0;
  const double h = (b - a) / n;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double r = a + k * h;
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * s.detection_probability(r) * r;
  }
  return 2.0 * std::numbers::pi * sum * h / 3.0;
}

}  // namespace

DetectionTable::DetectionTable(const SensorModel& sensor, double threshold, int samples)
    : threshold_(threshold) {
  if (!(threshold > 0.0) || !(threshold < 1.0))
    throw ParameterError("DetectionTable.threshold", "must be in (0, 1)");
  detail::require_integer_in(samples, "DetectionTable.samples", 16, kMaxSamples);
  radius_ = sensor.range_below(threshold);
  // A sensor model is code of its users' (a subclass, one written in Python): what it gives is checked.
  if (!(radius_ >= 0.0) || !std::isfinite(radius_))
    throw ParameterError("DetectionTable.sensor", "the " + sensor.name() + " sensor's range_below(" +
                                                      std::to_string(threshold) + ") is " + std::to_string(radius_) +
                                                      " m; a range must be finite and >= 0");
  radius_sq_ = radius_ * radius_;
  table_.assign(2 * static_cast<std::size_t>(samples), 0.0);
  last_ = static_cast<std::size_t>(samples - 1);
  const double step = radius_sq_ / (samples - 1);
  inv_step_ = step > 0.0 ? 1.0 / step : 0.0;
  for (int k = 0; k < samples; ++k) {
    const double r = std::sqrt(k * step);
    const double p = sensor.detection_probability(r);
    if (!(p >= 0.0 && p <= 1.0))
      throw ParameterError("DetectionTable.sensor", "the " + sensor.name() + " sensor gives P(D | r) = " +
                                                        std::to_string(p) + " at r = " + std::to_string(r) +
                                                        " m; a probability must lie in [0, 1]");
    table_[2 * k] = p;
  }
  for (int k = 0; k + 1 < samples; ++k) table_[2 * k + 1] = table_[2 * k + 2] - table_[2 * k];
  sweep_area_ = sweep_integral(sensor, 0.0, radius_);
  const double far = sensor.range_below(threshold * 1e-6);
  const double tail = sweep_integral(sensor, radius_, far);
  neglected_fraction_ = (sweep_area_ + tail) > 0.0 ? tail / (sweep_area_ + tail) : 0.0;
}

DetectionTable DetectionTable::truncated(double threshold) const {
  DetectionTable t = *this;
  if (!(threshold > threshold_)) return t;
  std::size_t keep = 0;  // nodes [0, keep] stay
  for (std::size_t k = 0; k <= last_; ++k)
    if (value(k) >= threshold) keep = k;
  const double step = inv_step_ > 0.0 ? 1.0 / inv_step_ : 0.0;
  t.threshold_ = threshold;
  t.radius_sq_ = static_cast<double>(keep) * step;
  t.radius_ = std::sqrt(t.radius_sq_);
  t.table_.resize(2 * (keep + 1));
  t.table_.back() = 0.0;  // the last node's slope
  t.last_ = keep;
  // The sweep integral of the kept part, from the table (trapezoid in r², dA = π d(r²)).
  double kept = 0.0;
  for (std::size_t k = 0; k < keep; ++k) kept += 0.5 * (value(k) + value(k + 1)) * step;
  kept *= std::numbers::pi;
  const double whole = sweep_area_ / (1.0 - neglected_fraction_);
  t.sweep_area_ = kept;
  t.neglected_fraction_ = std::clamp(1.0 - kept / whole, 0.0, 1.0);
  return t;
}

namespace {

//! A window loop over the table nodes (value, slope pairs) up to index `last`.
detail::WindowJob window_job(const std::vector<double>& nodes, double inv_step, std::size_t last,
                             double radius, const Grid& grid, double x, double y) {
  detail::WindowJob job;
  job.table =
      detail::WindowTable{nodes.data(), inv_step, static_cast<double>(last), static_cast<std::int64_t>(last)};
  job.grid = &grid;
  job.x = x;
  job.y = y;
  job.radius = radius;
  return job;
}

}  // namespace

// The loops themselves are window_kernels.cpp's, on the path the CPU supports.
double DetectionTable::detected_mass(const Grid& grid, std::span<const double> mass, double x,
                                     double y) const {
  detail::WindowJob job = window_job(table_, inv_step_, last_, radius_, grid, x, y);
  job.src = mass.data();
  return detail::run_window(detail::WindowOp::detected, job);
}

double DetectionTable::apply_no_detection(const Grid& grid, std::span<double> mass, double x,
                                          double y) const {
  detail::WindowJob job = window_job(table_, inv_step_, last_, radius_, grid, x, y);
  job.dst = mass.data();
  return detail::run_window(detail::WindowOp::no_detection, job);
}

double DetectionTable::apply_detection(const Grid& grid, std::span<double> mass, double x, double y) const {
  std::vector<double> kept(mass.size(), 0.0);
  detail::WindowJob job = window_job(table_, inv_step_, last_, radius_, grid, x, y);
  job.src = mass.data();
  job.dst = kept.data();
  const double total = detail::run_window(detail::WindowOp::detection, job);
  std::copy(kept.begin(), kept.end(), mass.begin());
  return total;
}

double DetectionTable::difference_window(const Grid& grid, std::span<const double> a, std::span<double> c,
                                         double x, double y, RowVisitor row, void* context) const {
  detail::WindowJob job = window_job(table_, inv_step_, last_, radius_, grid, x, y);
  job.src = a.data();
  job.dst = c.data();
  job.row = row;
  job.context = context;
  return detail::run_window(detail::WindowOp::difference, job);
}

void DetectionTable::visit_window(const Grid& grid, double x, double y, RowVisitor row, CellVisitor cells,
                                  void* context) const {
  detail::visit_window(detail::WindowTable{table_.data(), inv_step_, static_cast<double>(last_),
                                           static_cast<std::int64_t>(last_)},
                       grid, x, y, radius_, row, cells, context);
}

}  // namespace castaway
