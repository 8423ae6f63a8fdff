#pragma once
//! Prediction engines: the belief convolved with a displacement kernel, Eq. (1).

#include <memory>
#include <string>

#include "castaway/core/belief.hpp"
#include "castaway/core/convolution.hpp"
#include "castaway/core/kernel.hpp"
#include "castaway/core/motion.hpp"

namespace castaway {

//! A motion model given by one displacement kernel per step, the same over the whole grid: wind
//! drift (Eq. (18)), diffusion, or drift with diffusion. Immutable: each transition() computes its
//! kernel (callers keep it in a MotionWorkspace).
class KernelMotion final : public MotionModel {
 public:
  enum class Kind { wind_drift, gaussian };
  //! With `follow_drift` the grid moves with the mean drift velocity and the kernel only spreads
  //! the mass about it: a search that lasts while the target drifts kilometres keeps a grid sized
  //! to the uncertainty, and the mean motion is exact instead of diffusing over the cells.
  explicit KernelMotion(WindDrift drift, ConvolutionMethod method = ConvolutionMethod::automatic,
                        bool follow_drift = true);
  KernelMotion(std::array<double, 2> velocity, std::array<double, 3> diffusion,
               ConvolutionMethod method = ConvolutionMethod::automatic, bool follow_drift = true);

  [[nodiscard]] Transition transition(const Grid& grid, double t, double dt) const override;
  //! Wind drift: the one-step kernel composed `steps` times and tilted to the exact moments of the
  //! steps' sum (steps × the step's mean and covariance); drift with diffusion: the Gaussian kernel
  //! of steps × dt, exact. The frame moves steps × its step.
  [[nodiscard]] std::optional<Transition> transition_over(const Grid& grid, double t, double dt,
                                                          int steps) const override;
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] std::unique_ptr<MotionModel> clone() const override;
  //! Wind drift: a wind direction and a speed drawn for the step (Eq. (18)); drift with diffusion:
  //! a Gaussian displacement.
  void move_target(SimulatedTarget& target, double t, double dt, std::mt19937_64& rng) const override;
  //! The kernel of one step of dt on cells of cell_size, relative to the (moving) grid.
  [[nodiscard]] DisplacementKernel kernel(double dt, double cell_size) const;
  //! Velocity the grid moves with [m/s]: the mean drift when it follows it, else zero.
  [[nodiscard]] std::array<double, 2> frame_velocity() const { return frame_velocity_; }
  [[nodiscard]] bool follows_drift() const { return follow_; }

 private:
  Kind kind_;
  WindDrift drift_;
  std::array<double, 2> velocity_{0.0, 0.0};
  std::array<double, 3> diffusion_{0.0, 0.0, 0.0};
  ConvolutionMethod method_;
  bool follow_;
  std::array<double, 2> frame_velocity_{0.0, 0.0};
};

}  // namespace castaway
