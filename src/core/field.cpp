#include "castaway/core/field.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "castaway/core/parameter_error.hpp"
#include "checks.hpp"

namespace castaway {

namespace field_detail {

//! The default sampler: value() at each point.
class PointwiseSampler final : public FieldSampler {
 public:
  PointwiseSampler(const VectorField& field, std::vector<std::array<double, 2>> points)
      : field_(field), points_(std::move(points)) {}
  [[nodiscard]] std::size_t size() const override { return points_.size(); }
  void sample(double t, std::span<std::array<double, 2>> out) const override {
    for (std::size_t i = 0; i < points_.size(); ++i) out[i] = field_.value(points_[i][0], points_[i][1], t);
  }

 private:
  const VectorField& field_;
  std::vector<std::array<double, 2>> points_;
};

//! A field that does not vary in space: one value per time for all points.
class UniformSampler final : public FieldSampler {
 public:
  UniformSampler(const VectorField& field, std::size_t size) : field_(field), size_(size) {}
  [[nodiscard]] std::size_t size() const override { return size_; }
  void sample(double t, std::span<std::array<double, 2>> out) const override {
    if (size_ == 0) return;
    const auto v = field_.value(0.0, 0.0, t);
    std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(size_), v);
  }

 private:
  const VectorField& field_;
  std::size_t size_;
};

void require_finite_vector(const std::array<double, 2>& v, const std::string& field) {
  if (std::isfinite(v[0]) && std::isfinite(v[1])) return;
  throw ParameterError(field, "must be finite [m/s] (got (" + detail::format_value(v[0]) + ", " +
                                  detail::format_value(v[1]) + "))");
}

}  // namespace field_detail

void FieldFallback::validate() const {
  if (value) field_detail::require_finite_vector(*value, "FieldFallback.value");
}

std::unique_ptr<FieldSampler> VectorField::sampler(std::vector<std::array<double, 2>> points) const {
  return std::make_unique<field_detail::PointwiseSampler>(*this, std::move(points));
}

std::optional<TimeBracket> bracket_time(std::span<const double> times, double t) {
  if (times.empty() || !(t >= times.front() && t <= times.back())) return std::nullopt;
  if (times.size() == 1) return TimeBracket{0, 0.0};
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  std::size_t i = static_cast<std::size_t>(upper - times.begin());
  i = std::clamp<std::size_t>(i, 1, times.size() - 1) - 1;
  return TimeBracket{i, (t - times[i]) / (times[i + 1] - times[i])};
}

ConstantField::ConstantField(std::array<double, 2> vector, std::string description)
    : vector_(vector), description_(std::move(description)) {
  field_detail::require_finite_vector(vector_, "ConstantField.value");
}

std::array<double, 2> ConstantField::time_coverage() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {-inf, inf};
}

std::unique_ptr<FieldSampler> ConstantField::sampler(std::vector<std::array<double, 2>> points) const {
  return std::make_unique<field_detail::UniformSampler>(*this, points.size());
}

TimeSeriesField::TimeSeriesField(std::vector<double> times, std::vector<std::array<double, 2>> vectors,
                                 std::string description, FieldFallback fallback)
    : times_(std::move(times)),
      vectors_(std::move(vectors)),
      description_(std::move(description)),
      fallback_(fallback) {
  if (times_.empty()) throw ParameterError("TimeSeriesField.times", "must have at least one time");
  if (vectors_.size() != times_.size()) {
    throw ParameterError("TimeSeriesField.vectors", "must have one vector per time (" +
                                                        std::to_string(times_.size()) + " times, " +
                                                        std::to_string(vectors_.size()) + " vectors)");
  }
  for (std::size_t i = 0; i < times_.size(); ++i) {
    if (!std::isfinite(times_[i]) || (i > 0 && !(times_[i] > times_[i - 1]))) {
      throw ParameterError("TimeSeriesField.times", "must be finite and strictly increasing [s] (time " +
                                                        std::to_string(i) + " is " +
                                                        detail::format_value(times_[i]) + ")");
    }
    field_detail::require_finite_vector(vectors_[i], "TimeSeriesField.vectors");
  }
  fallback_.validate();
}

std::array<double, 2> TimeSeriesField::value(double, double, double t) const {
  const auto at = bracket_time(times_, t);
  if (!at) {
    if (fallback_.value) return *fallback_.value;
    throw FieldCoverageError(description_, "time " + detail::format_value(t) + " s is outside the series [" +
                                               detail::format_value(times_.front()) + ", " +
                                               detail::format_value(times_.back()) + "] s");
  }
  if (times_.size() == 1) return vectors_[0];
  const auto& a = vectors_[at->index];
  const auto& b = vectors_[at->index + 1];
  const double f = at->fraction;
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])};
}

bool TimeSeriesField::covers(double, double, double t) const { return bracket_time(times_, t).has_value(); }

std::array<double, 2> TimeSeriesField::time_coverage() const { return {times_.front(), times_.back()}; }

std::unique_ptr<FieldSampler> TimeSeriesField::sampler(std::vector<std::array<double, 2>> points) const {
  return std::make_unique<field_detail::UniformSampler>(*this, points.size());
}

}  // namespace castaway
