#pragma once
//! Target displacement over one prediction step, as a kernel on the grid's cells.

#include <array>
#include <vector>

namespace castaway {

//! The paper's drift model, Eq. (18): the target moves in the wind direction at `leeway` times the
//! wind speed. Directions are "drift towards", counter-clockwise from east [rad]; scenario files
//! take degrees and say which convention they use.
struct WindDrift {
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

//! Mass moved from a cell to the cells around it in one step: weight(di, dj) is the probability
//! that a target spread uniformly over a cell ends in the cell offset by (di, dj). That is the
//! displacement density integrated against the overlap of the two cells (a tent function of the
//! displacement in cell units on each axis), so a displacement smaller than a cell moves the
//! matching fraction of mass instead of vanishing, and the kernel's mean is the true mean.
class DisplacementKernel {
 public:
  DisplacementKernel() = default;
  //! weights: (2 ry + 1) rows of (2 rx + 1), offset dj = row − ry, di = column − rx.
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
//! quadrature over wind speed (on [0, v_max]) and Gauss–Hermite over direction, each node spread
//! over its four neighbouring cell offsets by the tent weights.
//! `frame_velocity` [m/s] is subtracted from every displacement: the kernel relative to a frame
//! moving at that velocity (the mean drift, to have the grid follow the target).
[[nodiscard]] DisplacementKernel wind_drift_kernel(const WindDrift& drift, double dt, double cell_size,
                                                   double truncation = kKernelTruncation,
                                                   std::array<double, 2> frame_velocity = {0.0, 0.0});

//! A Gaussian displacement N(velocity dt, covariance dt) — diffusion about a constant drift. With a
//! diagonal covariance the tent integrals are exact in closed form (and the kernel separable);
//! with a correlated one they are taken by quadrature. `velocity` [m/s], `diffusion` the covariance
//! added per second {xx, xy, yy} [m²/s].
[[nodiscard]] DisplacementKernel gaussian_displacement_kernel(std::array<double, 2> velocity,
                                                              std::array<double, 3> diffusion, double dt,
                                                              double cell_size,
                                                              double truncation = kKernelTruncation);

//! The kernel of two steps in sequence: their convolution.
[[nodiscard]] DisplacementKernel compose(const DisplacementKernel& first, const DisplacementKernel& second);
//! `steps` steps of the same kernel (repeated squaring), for predicting over a longer interval.
[[nodiscard]] DisplacementKernel repeated(const DisplacementKernel& kernel, int steps);

}  // namespace castaway
