#pragma once
//! Sensor detection likelihood models and their tabulated, windowed evaluation on a grid.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "castaway/core/grid.hpp"

namespace castaway {

//! The code paths of DetectionTable's window loops (detected_mass, apply_no_detection,
//! apply_detection, apply_no_detection_difference, for_each_cell_in_window): portable C++ and, on
//! x86-64, AVX2 and AVX-512. Every path gives the same bits on any CPU; the best one the CPU
//! supports is chosen at the first window loop, or the one the environment variable
//! CASTAWAY_WINDOW_PATH names (generic, avx2, avx512) where the CPU supports it.
enum class WindowPath { generic, avx2, avx512 };
[[nodiscard]] std::string to_string(WindowPath path);
//! The path the window loops take now.
[[nodiscard]] WindowPath window_path();
[[nodiscard]] bool window_path_supported(WindowPath path);
//! The paths this CPU can run, generic first.
[[nodiscard]] std::vector<WindowPath> supported_window_paths();
//! Makes every window loop from now on take `path` (for tests and benchmarks; the loops of other
//! threads follow it from their next window). False, and nothing changed, where the CPU cannot.
bool set_window_path(WindowPath path);
//! Back to the path chosen at start.
void reset_window_path();

//! A sensor whose detection likelihood depends only on the ground range to the target.
class SensorModel {
 public:
  virtual ~SensorModel() = default;
  //! P(D | r): probability of detecting a target at ground range r [m] in one scan.
  [[nodiscard]] virtual double detection_probability(double ground_range) const = 0;
  //! No-detection likelihood P(D̄ | r) = 1 − P(D | r). See Eq. (4).
  [[nodiscard]] double no_detection_likelihood(double ground_range) const {
    return 1.0 - detection_probability(ground_range);
  }
  //! Smallest range beyond which P(D | r) stays below `threshold`, found by bisection on a
  //! decreasing tail [m].
  [[nodiscard]] virtual double range_below(double threshold) const;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::unique_ptr<SensorModel> clone() const = 0;
};

class RadarSensor;
class DiscSensor;

//! The paper's downward-looking millimetre-wave radar, Eq. (19)–(21):
//! P(D | r) = P_std (d_std / d)^4 exp(−2 (α d − α_std d_std)), d = √(h² + r²).
//! Each sensor's parameters name their model (Model), so that code holding parameters of any
//! sensor (the scenario layer's SensorParameters) builds it without a list of every sensor.
struct RadarParameters {
  using Model = RadarSensor;
  //! Limits of validate(). 100 km of reference distance or altitude is beyond any airborne radar's
  //! range; an attenuation of 1/m already hides a target a few metres away.
  static constexpr double kMaxDistance = 1e5;     //!< of d_std and altitude [m]
  static constexpr double kMaxAttenuation = 1.0;  //!< of alpha and alpha_std [1/m]

  double p_std = 0.8;              //!< detection probability at the reference distance
  double d_std = 250.0;            //!< reference slant distance [m]
  double altitude = 250.0;         //!< sensor height above the sea, h [m]
  double alpha = 1.0 / 250.0;      //!< transmission attenuation α [1/m]
  double alpha_std = 1.0 / 250.0;  //!< attenuation at the reference conditions α_std [1/m]
  void validate() const;
};

class RadarSensor final : public SensorModel {
 public:
  //! Throws std::invalid_argument when `parameters` fail RadarParameters::validate().
  explicit RadarSensor(RadarParameters parameters = {});
  [[nodiscard]] double detection_probability(double ground_range) const override;
  [[nodiscard]] std::string name() const override { return "radar"; }
  [[nodiscard]] std::unique_ptr<SensorModel> clone() const override;
  [[nodiscard]] const RadarParameters& parameters() const { return p_; }

 private:
  RadarParameters p_;
};

//! A simple alternative: constant probability inside a radius, falling to zero over an edge of
//! given width with a raised-cosine taper (continuous with a continuous derivative).
struct DiscParameters {
  using Model = DiscSensor;
  //! Limit of validate() on radius and edge_width [m]: 1000 km, beyond any sensor's horizon.
  static constexpr double kMaxRange = 1e6;

  double p_max = 0.9;         //!< detection probability inside the radius
  double radius = 200.0;      //!< range of full detection probability [m]
  double edge_width = 100.0;  //!< width of the smooth fall to zero [m]
  void validate() const;
};

class DiscSensor final : public SensorModel {
 public:
  //! Throws std::invalid_argument when `parameters` fail DiscParameters::validate().
  explicit DiscSensor(DiscParameters parameters = {});
  [[nodiscard]] double detection_probability(double ground_range) const override;
  [[nodiscard]] double range_below(double threshold) const override;
  [[nodiscard]] std::string name() const override { return "disc"; }
  [[nodiscard]] std::unique_ptr<SensorModel> clone() const override;
  [[nodiscard]] const DiscParameters& parameters() const { return p_; }

 private:
  DiscParameters p_;
};

//! Detection likelihood tabulated against squared ground range, evaluated on the grid cells
//! whose centres lie within `window_radius()` of the sensor. Beyond that radius the likelihood
//! is below `threshold` and is taken as zero; `neglected_fraction()` states how much of the
//! sensor's sweep integral ∫ P(D | r) dA that discards.
class DetectionTable {
 public:
  //! Default threshold below which the likelihood is neglected.
  static constexpr double kDefaultThreshold = 1e-5;
  static constexpr int kDefaultSamples = 4096;
  //! Most table nodes (16 MB): more resolve nothing a 4096-node table does not.
  static constexpr int kMaxSamples = 1 << 20;

  //! Throws std::invalid_argument unless threshold is in (0, 1) and samples in [16, kMaxSamples],
  //! and ParameterError naming DetectionTable.sensor when the sensor's range_below(threshold) is not
  //! finite and >= 0 or a tabulated P(D | r) lies outside [0, 1].
  DetectionTable(const SensorModel& sensor, double threshold = kDefaultThreshold,
                 int samples = kDefaultSamples);

  //! A cheaper copy for planning: the same likelihood, neglected below a larger `threshold` (the
  //! window shrinks to the last node at or above it). Returns a copy of this table if `threshold`
  //! is not larger than threshold().
  [[nodiscard]] DetectionTable truncated(double threshold) const;

  [[nodiscard]] double window_radius() const { return radius_; }
  [[nodiscard]] double threshold() const { return threshold_; }
  [[nodiscard]] double neglected_fraction() const { return neglected_fraction_; }
  //! Sweep integral ∫ P(D | r) dA over the window [m²]: the effective detection area per scan.
  [[nodiscard]] double sweep_area() const { return sweep_area_; }

  //! Tabulated P(D | r) for r² = squared_range [m²]; zero outside the window.
  [[nodiscard]] double detection_probability_sq(double squared_range) const {
    return squared_range < radius_sq_ ? in_window(squared_range) : 0.0;
  }

  //! d/d(r²) of detection_probability_sq: the slope of the interpolated segment holding r² (zero
  //! outside the window), exact for the tabulated function between nodes [1/m²].
  [[nodiscard]] double detection_slope_sq(double squared_range) const {
    if (!(squared_range < radius_sq_)) return 0.0;
    const std::size_t k = std::min(static_cast<std::size_t>(squared_range * inv_step_), last_);
    return slope(k) * inv_step_;
  }

  //! detection_slope_sq of `count` squared ranges at once (the same bits), into `slope`.
  void detection_slopes_sq(const double* squared_range, int count, double* slope) const {
    // The table's fields in registers: `slope` could alias them.
    const double radius_sq = radius_sq_, inv_step = inv_step_;
    const std::size_t last = last_;
    const double* const nodes = table_.data();
    for (int q = 0; q < count; ++q) {
      // Branch-free (the loop vectorises): the node of r² clamped into the window, then 0 outside.
      const double r2 = squared_range[q];
      const double inside = r2 < radius_sq ? r2 : 0.0;
      const auto k = std::min(static_cast<std::int64_t>(inside * inv_step), static_cast<std::int64_t>(last));
      const double s = nodes[2 * k + 1] * inv_step;
      slope[q] = r2 < radius_sq ? s : 0.0;
    }
  }

  //! Σ_cells mass · P(D | cell) for a sensor at (x, y): the probability mass that one scan
  //! would detect (Eq. (5): 1 − q_k for a normalised belief).
  [[nodiscard]] double detected_mass(const Grid& grid, std::span<const double> mass, double x,
                                     double y) const;
  //! Multiplies every cell's mass by P(D̄ | cell) (the unnormalised no-detection update of
  //! Eq. (2)) and returns the mass removed, Σ mass · P(D | cell).
  double apply_no_detection(const Grid& grid, std::span<double> mass, double x, double y) const;
  //! Multiplies every cell's mass by P(D | cell) (the unnormalised detection update); cells
  //! outside the window become zero. Returns the remaining mass.
  double apply_detection(const Grid& grid, std::span<double> mass, double x, double y) const;
  //! The scan of a rollout that carries only the mass its scans remove: for every window cell
  //! d = P(D | cell)·(a[cell] − c[cell]) and c[cell] += d; returns Σ d. Calls row(j, i0, i1) for
  //! each window row j (columns i0 … i1) before its cells.
  template <class Row>
  double apply_no_detection_difference(const Grid& grid, std::span<const double> a, std::span<double> c,
                                       double x, double y, Row&& row) const;
  //! Calls f(cell index, P(D | cell)) for every cell whose centre lies within the window of a
  //! sensor at (x, y), row by row. The likelihoods are the bits the other window loops use.
  template <class F>
  void for_each_cell_in_window(const Grid& grid, double x, double y, F&& f) const;
  //! As above, and first calls row(j, i0, i1) for each window row j, whose cells are the
  //! columns i0 … i1.
  template <class Row, class F>
  void for_each_cell_in_window(const Grid& grid, double x, double y, Row&& row, F&& f) const;
  //! As above, a run of consecutive cells at a time: row(j, i0, i1) for each window row, then
  //! run(first, count, likelihood) for each run of it, cells first … first + count − 1 with
  //! likelihood[0 … count − 1] (the same cells, order and bits): for loops that vectorise.
  template <class Row, class Run>
  void for_each_run_in_window(const Grid& grid, double x, double y, Row&& row, Run&& run) const;

 private:
  //! Linear interpolation in the table, for r² ≤ window_radius()² (a rounding overshoot of the
  //! last node reads its zero slope).
  [[nodiscard]] double in_window(double squared_range) const {
    const double t = squared_range * inv_step_;
    const std::size_t k = std::min(static_cast<std::size_t>(t), last_);
    return value(k) + (t - static_cast<double>(k)) * slope(k);
  }
  [[nodiscard]] double value(std::size_t k) const { return table_[2 * k]; }
  [[nodiscard]] double slope(std::size_t k) const { return table_[2 * k + 1]; }

  using RowVisitor = void (*)(void* context, int j, int i0, int i1);
  using CellVisitor = void (*)(void* context, std::size_t first, int count, const double* likelihood);
  //! The window's rows (row, if set) and their cells' likelihoods, a run of cells at a time.
  void visit_window(const Grid& grid, double x, double y, RowVisitor row, CellVisitor cells,
                    void* context) const;
  double difference_window(const Grid& grid, std::span<const double> a, std::span<double> c, double x,
                           double y, RowVisitor row, void* context) const;
  double threshold_;
  double radius_;
  double radius_sq_;
  double inv_step_;
  double neglected_fraction_ = 0.0;
  double sweep_area_ = 0.0;
  std::size_t last_ = 0;
  //! Node k's P(D | r) at 2k, the difference to the next node at 2k + 1 (0 at the last): one
  //! 16-byte load a cell in the vectorised loops.
  std::vector<double> table_;
};

template <class Row>
double DetectionTable::apply_no_detection_difference(const Grid& g, std::span<const double> a,
                                                     std::span<double> c, double x, double y,
                                                     Row&& row) const {
  using R = std::remove_reference_t<Row>;
  return difference_window(
      g, a, c, x, y, [](void* context, int j, int i0, int i1) { (*static_cast<R*>(context))(j, i0, i1); },
      const_cast<void*>(static_cast<const void*>(&row)));
}

template <class F>
void DetectionTable::for_each_cell_in_window(const Grid& g, double x, double y, F&& f) const {
  using Fn = std::remove_reference_t<F>;
  visit_window(
      g, x, y, nullptr,
      [](void* context, std::size_t first, int count, const double* p) {
        Fn& fn = *static_cast<Fn*>(context);
        for (int q = 0; q < count; ++q) fn(first + static_cast<std::size_t>(q), p[q]);
      },
      const_cast<void*>(static_cast<const void*>(&f)));
}

template <class Row, class F>
void DetectionTable::for_each_cell_in_window(const Grid& g, double x, double y, Row&& row_start,
                                             F&& f) const {
  struct Visitor {
    std::remove_reference_t<Row>& row;
    std::remove_reference_t<F>& f;
  } visitor{row_start, f};
  visit_window(
      g, x, y, [](void* context, int j, int i0, int i1) { static_cast<Visitor*>(context)->row(j, i0, i1); },
      [](void* context, std::size_t first, int count, const double* p) {
        auto& fn = static_cast<Visitor*>(context)->f;
        for (int q = 0; q < count; ++q) fn(first + static_cast<std::size_t>(q), p[q]);
      },
      &visitor);
}

template <class Row, class Run>
void DetectionTable::for_each_run_in_window(const Grid& g, double x, double y, Row&& row_start,
                                            Run&& run) const {
  struct Visitor {
    std::remove_reference_t<Row>& row;
    std::remove_reference_t<Run>& run;
  } visitor{row_start, run};
  visit_window(
      g, x, y, [](void* context, int j, int i0, int i1) { static_cast<Visitor*>(context)->row(j, i0, i1); },
      [](void* context, std::size_t first, int count, const double* p) {
        static_cast<Visitor*>(context)->run(first, count, p);
      },
      &visitor);
}

}  // namespace castaway
