#pragma once
//! Vector fields varying in space and time (wind, surface current) as the models see them: in the
//! local metric frame's axes, on the mission clock. File formats live outside the core
//! (castaway::geo reads CF NetCDF files).

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace castaway {

//! A point or a time outside a field's data (outside its grid, before or after its time axis, or
//! where its values are missing). The message names the field's source and variable.
class FieldCoverageError : public std::runtime_error {
 public:
  //! `source`: the field's description() ("file.nc: x_wind_10m"); `problem`: what lies outside.
  FieldCoverageError(std::string source, const std::string& problem)
      : std::runtime_error(source + ": " + problem), source_(std::move(source)) {}
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  std::string source_;
};

//! What a field gives where it has no data.
struct FieldFallback {
  //! The vector [m/s] (frame axes) given outside the field's coverage instead of throwing
  //! FieldCoverageError; unset: outside the coverage is an error.
  std::optional<std::array<double, 2>> value;
  //! Throws ParameterError naming FieldFallback.value unless it is finite.
  void validate() const;
};

//! A field evaluated over and over at the same points (the cells of a grid through the steps of a
//! prediction): what does not depend on time (the point's place in the source grid, the rotation
//! of its axes) is worked out once. Immutable; safe to call from several threads at once.
class FieldSampler {
 public:
  virtual ~FieldSampler() = default;
  //! How many points it samples.
  [[nodiscard]] virtual std::size_t size() const = 0;
  //! out[i] = the field at point i at time t [s]; `out` has size() entries. Allocation-free.
  //! Throws FieldCoverageError like VectorField::value().
  virtual void sample(double t, std::span<std::array<double, 2>> out) const = 0;
};

//! A 2-vector field [m/s] in the local metric frame's axes (x east, y north of the frame's origin)
//! at a point (x, y) [m] of that frame and time t [s] of the mission clock (seconds since its
//! epoch). Models are immutable and safe to call from several threads at once.
class VectorField {
 public:
  virtual ~VectorField() = default;
  //! The vector at (x, y, t). Outside the coverage: the fallback if one is configured, else throws
  //! FieldCoverageError naming description(). Allocation-free unless it throws.
  [[nodiscard]] virtual std::array<double, 2> value(double x, double y, double t) const = 0;
  //! True when the field has data at (x, y, t) (the fallback aside).
  [[nodiscard]] virtual bool covers(double x, double y, double t) const = 0;
  //! The times it has data for, [first, last] [s] (infinite for a field constant in time).
  [[nodiscard]] virtual std::array<double, 2> time_coverage() const = 0;
  //! What errors name: the source and the variable ("file.nc: x_wind_10m").
  [[nodiscard]] virtual std::string description() const = 0;
  //! A sampler of this field at `points` (frame coordinates [m]); it refers to this field, which
  //! must outlive it. The default one calls value(); fields from files precompute each point's
  //! interpolation weights and rotation, uniform fields evaluate once per time.
  [[nodiscard]] virtual std::unique_ptr<FieldSampler> sampler(
      std::vector<std::array<double, 2>> points) const;
};

//! One vector everywhere, always.
class ConstantField final : public VectorField {
 public:
  //! `vector` [m/s] in frame axes; throws ParameterError naming ConstantField.value unless finite.
  explicit ConstantField(std::array<double, 2> vector, std::string description = "constant field");
  [[nodiscard]] std::array<double, 2> value(double, double, double) const override { return vector_; }
  [[nodiscard]] bool covers(double, double, double) const override { return true; }
  [[nodiscard]] std::array<double, 2> time_coverage() const override;
  [[nodiscard]] std::string description() const override { return description_; }
  [[nodiscard]] std::unique_ptr<FieldSampler> sampler(
      std::vector<std::array<double, 2>> points) const override;

 private:
  std::array<double, 2> vector_;
  std::string description_;
};

//! The same vector everywhere, varying in time: linear between the given times; before the first
//! or after the last, the fallback or FieldCoverageError.
class TimeSeriesField final : public VectorField {
 public:
  //! `times` [s] strictly increasing, at least one; `vectors` [m/s] (frame axes), one per time.
  //! Throws ParameterError naming TimeSeriesField.times / .vectors, or FieldFallback.value.
  TimeSeriesField(std::vector<double> times, std::vector<std::array<double, 2>> vectors,
                  std::string description = "time series", FieldFallback fallback = {});
  [[nodiscard]] std::array<double, 2> value(double x, double y, double t) const override;
  [[nodiscard]] bool covers(double x, double y, double t) const override;
  [[nodiscard]] std::array<double, 2> time_coverage() const override;
  [[nodiscard]] std::string description() const override { return description_; }
  [[nodiscard]] std::unique_ptr<FieldSampler> sampler(
      std::vector<std::array<double, 2>> points) const override;

 private:
  std::vector<double> times_;
  std::vector<std::array<double, 2>> vectors_;
  std::string description_;
  FieldFallback fallback_;
};

//! Where `t` falls in the increasing `times`: the index i of the interval [times[i], times[i+1]]
//! and the fraction of it, or nullopt outside [times.front(), times.back()]. One time covers only
//! itself.
struct TimeBracket {
  std::size_t index = 0;
  double fraction = 0.0;
};
[[nodiscard]] std::optional<TimeBracket> bracket_time(std::span<const double> times, double t);

}  // namespace castaway
