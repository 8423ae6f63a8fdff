#pragma once
//! Target displacement over one prediction step, as a kernel on the grid's cells.

#include <array>
#include <cstdint>
#include <numbers>
#include <vector>

namespace castaway {

//! The paper's drift model, Eq. (18): the target moves in the wind direction at `leeway` times the
//! wind speed. Directions are "drift towards", counter-clockwise from east [rad]; scenario files
//! take degrees and say which convention they use.
struct WindDrift {
  //! Limits of validate().
  //! σθ beyond π: the wrapped direction is already uniform to within 1 %.
  static constexpr double kMaxDirectionSd = std::numbers::pi;
  //! Beta shapes: below 1 the speed density is infinite at calm (a) or at v_max (b), which the
  //! kernel's Gauss–Legendre quadrature cannot integrate; up to 1000 (a speed spread of 1 % of v_max)
  //! its mass and mean hold to 0.1 % (tests/test_kernel.cpp), and beyond it the speed is constant
  //! for any purpose of a search.
  static constexpr double kMinSpeedShape = 1.0;
  static constexpr double kMaxSpeedShape = 1000.0;
  //! v_max: above the strongest gust ever measured at the surface (113 m/s) [m/s].
  static constexpr double kMaxWindSpeed = 150.0;
  //! Leeway: a drifting object moves at a few per cent of the wind speed, the paper's target at the
  //! wind speed; twice the wind speed is beyond any object.
  static constexpr double kMaxLeeway = 2.0;

  double direction_mean = 0.0;   //!< mean drift direction μθ [rad]
  double direction_sd = 0.3;     //!< standard deviation σθ of the drift direction [rad]
  double speed_shape_a = 4.0;    //!< Beta shape a of the wind speed
  double speed_shape_b = 5.0;    //!< Beta shape b of the wind speed
  double max_wind_speed = 60.0;  //!< v_max: the Beta is on [0, v_max] [m/s]
  double leeway = 1.0;           //!< target speed / wind speed
  void validate() const;
  //! Analytic mean drift velocity [m/s]: leeway E[v] (E[cos θ], E[sin θ]).
  [[nodiscard]] std::array<double, 2> mean_velocity() const;
  //! Analytic covariance of the drift velocity {xx, xy, yy} [m²/s²].
  [[nodiscard]] std::array<double, 3> velocity_covariance() const;
};

//! Mass moved from a cell to the cells around it in one step: weight(di, dj) is the share of a
//! cell's mass that moves to the cell offset by (di, dj). The models build it from the
//! displacement density integrated against the overlap of the two cells (a tent function of the
//! displacement in cell units on each axis), so a displacement smaller than a cell moves the
//! matching fraction of mass instead of vanishing, then tilt it to the displacement's exact mean
//! and covariance (docs/model.md, "The spread stays honest").
class DisplacementKernel {
 public:
  //! Most cells a kernel may have (a 2048 × 2048 box, 32 MB of weights, and about ten times that
  //! while it is built): a target that crosses a thousand cells in one step needs larger cells or
  //! shorter steps, not a larger kernel.
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 22;

  DisplacementKernel() = default;
  //! weights: (2 ry + 1) rows of (2 rx + 1), offset dj = row − ry, di = column − rx. Throws
  //! std::invalid_argument unless the sizes match, the box has at most kMaxCells cells and the
  //! weights are finite, non-negative and not all zero (a kernel that moves no mass).
  DisplacementKernel(int rx, int ry, std::vector<double> weights, double truncated_mass = 0.0);

  [[nodiscard]] int radius_x() const { return rx_; }
  [[nodiscard]] int radius_y() const { return ry_; }
  [[nodiscard]] int width() const { return 2 * rx_ + 1; }
  [[nodiscard]] int height() const { return 2 * ry_ + 1; }
  [[nodiscard]] double weight(int di, int dj) const {
    return w_[static_cast<std::size_t>(dj + ry_) * width() + (di + rx_)];
  }
  [[nodiscard]] const std::vector<double>& weights() const { return w_; }
  //! Mass dropped where the kernel was truncated (below the truncation threshold), before
  //! renormalisation: the kernel itself sums to one.
  [[nodiscard]] double truncated_mass() const { return truncated_; }
  //! Mean displacement in cells {di, dj}.
  [[nodiscard]] std::array<double, 2> mean() const;
  //! Covariance of the displacement in cells² {xx, xy, yy}.
  [[nodiscard]] std::array<double, 3> covariance() const;
  //! If the kernel is an outer product wx(di) · wy(dj) (to 1e-12 of its largest weight), the two
  //! factors; otherwise empty vectors.
  [[nodiscard]] const std::vector<double>& factor_x() const { return fx_; }
  [[nodiscard]] const std::vector<double>& factor_y() const { return fy_; }
  [[nodiscard]] bool separable() const { return !fx_.empty(); }
  //! A cheaper copy: weights below `threshold` dropped, the rest renormalised and cropped.
  [[nodiscard]] DisplacementKernel truncated(double threshold) const;

 private:
  void find_factors();
  int rx_ = 0, ry_ = 0;
  std::vector<double> w_{1.0};
  double truncated_ = 0.0;
  std::vector<double> fx_{1.0}, fy_{1.0};
};

//! Default: kernel weights below this fraction of the total are dropped (then renormalised).
inline constexpr double kKernelTruncation = 1e-12;

//! The kernel of Eq. (18) for a step of dt [s] on cells of `cell_size` [m], by Gauss–Legendre
//! quadrature over wind speed (on [0, v_max], or on the part of it within 40 standard deviations of
//! the mean speed, where all but 1e-17 of a Beta with shapes >= 1 lies, with panels no wider than
//! 1.25 standard deviations) and Gauss–Hermite over direction, each node spread over its four
//! neighbouring cell offsets by the tent weights; the weights are then tilted (least relative
//! entropy) to the analytic mean and covariance, which the tent alone exceeds by up to a quarter
//! cell² per axis (except where non-negative weights cannot hold so narrow a spread: at least
//! frac(m)(1 − frac(m)) cells² per axis about a mean m, which it then comes within 1 % of).
//! Throws std::invalid_argument naming the target when the kernel would exceed
//! DisplacementKernel::kMaxCells.
//! `frame_velocity` [m/s] is subtracted from every displacement: the kernel relative to a frame
//! moving at that velocity (the mean drift, to have the grid follow the target).
[[nodiscard]] DisplacementKernel wind_drift_kernel(const WindDrift& drift, double dt, double cell_size,
                                                   double truncation = kKernelTruncation,
                                                   std::array<double, 2> frame_velocity = {0.0, 0.0});

//! A Gaussian displacement N(velocity dt, covariance dt) — diffusion about a constant drift. With a
//! diagonal covariance the tent integrals are exact in closed form (and the kernel separable, each
//! axis tilted to its exact variance); with a correlated one they are taken by quadrature and the
//! whole kernel tilted to the exact covariance. `velocity` [m/s], `diffusion` the covariance
//! added per second {xx, xy, yy} [m²/s]. Throws std::invalid_argument naming the target when the
//! kernel would exceed DisplacementKernel::kMaxCells.
[[nodiscard]] DisplacementKernel gaussian_displacement_kernel(std::array<double, 2> velocity,
                                                              std::array<double, 3> diffusion, double dt,
                                                              double cell_size,
                                                              double truncation = kKernelTruncation);

//! Throws ParameterError naming KernelMotion.diffusion unless `diffusion` {xx, xy, yy} is a finite
//! positive semi-definite covariance rate [m²/s].
void validate_diffusion(const std::array<double, 3>& diffusion);

//! The kernel of two steps in sequence: their convolution.
[[nodiscard]] DisplacementKernel compose(const DisplacementKernel& first, const DisplacementKernel& second);
//! `steps` steps of the same kernel (repeated squaring), for predicting over a longer interval.
//! With `truncation` > 0 each product drops its weights below it (DisplacementKernel::truncated),
//! so the kernel grows with the spread, not with the steps. Throws std::invalid_argument when a
//! product would exceed DisplacementKernel::kMaxCells.
[[nodiscard]] DisplacementKernel repeated(const DisplacementKernel& kernel, int steps,
                                          double truncation = 0.0);

//! The kernel of `steps` steps of `kernel`: repeated(kernel, steps, truncation) tilted (least
//! relative entropy, as wind_drift_kernel tilts its own) to the steps' exact `mean` {di, dj}
//! [cells] and `covariance` {xx, xy, yy} [cells²]. The tent interpolation adds its spread to every
//! step's kernel and the tilt takes it back where the weights allow (the least spread about a mean
//! m being frac(m)(1 − frac(m)) cells² per axis): about the n-step mean that bound applies once,
//! not once a step. Throws std::invalid_argument as repeated() does.
[[nodiscard]] DisplacementKernel steps_kernel(const DisplacementKernel& kernel, int steps,
                                              std::array<double, 2> mean, std::array<double, 3> covariance,
                                              double truncation = kKernelTruncation);

}  // namespace castaway
