#include "castaway/core/predict.hpp"

#include <cmath>
#include <stdexcept>

#include "castaway/core/parameter_error.hpp"

namespace castaway {

KernelMotion::KernelMotion(WindDrift drift, ConvolutionMethod method, bool follow_drift)
    : kind_(Kind::wind_drift), drift_(drift), method_(method), follow_(follow_drift) {
  drift_.validate();
  if (follow_) frame_velocity_ = drift_.mean_velocity();
}

KernelMotion::KernelMotion(std::array<double, 2> velocity, std::array<double, 3> diffusion,
                           ConvolutionMethod method, bool follow_drift)
    : kind_(Kind::gaussian),
      velocity_(velocity),
      diffusion_(diffusion),
      method_(method),
      follow_(follow_drift) {
  if (!std::isfinite(velocity[0]) || !std::isfinite(velocity[1]))
    throw ParameterError("KernelMotion.velocity", "must be finite [m/s]");
  validate_diffusion(diffusion);
  if (follow_) frame_velocity_ = velocity_;
}

DisplacementKernel KernelMotion::kernel(double dt, double cell_size) const {
  return kind_ == Kind::wind_drift
             ? wind_drift_kernel(drift_, dt, cell_size, kKernelTruncation, frame_velocity_)
             : gaussian_displacement_kernel(
                   {velocity_[0] - frame_velocity_[0], velocity_[1] - frame_velocity_[1]}, diffusion_, dt,
                   cell_size);
}

Transition KernelMotion::transition(const Grid& grid, double /*t*/, double dt) const {
  Transition step;
  step.kernel = std::make_shared<const DisplacementKernel>(kernel(dt, grid.cell_size));
  step.frame_shift = {frame_velocity_[0] * dt, frame_velocity_[1] * dt};
  step.method = method_;
  return step;
}

std::string KernelMotion::name() const {
  return kind_ == Kind::wind_drift ? "wind_drift" : "drift_diffusion";
}

std::unique_ptr<MotionModel> KernelMotion::clone() const {
  return kind_ == Kind::wind_drift ? std::make_unique<KernelMotion>(drift_, method_, follow_)
                                   : std::make_unique<KernelMotion>(velocity_, diffusion_, method_, follow_);
}

}  // namespace castaway
