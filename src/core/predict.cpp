#include "castaway/core/predict.hpp"

#include <algorithm>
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

std::optional<Transition> KernelMotion::transition_over(const Grid& grid, double t, double dt,
                                                        int steps) const {
  if (steps < 1) throw std::invalid_argument("KernelMotion::transition_over: steps must be >= 1");
  if (steps == 1) return transition(grid, t, dt);
  const double n = static_cast<double>(steps);
  const double c = grid.cell_size;
  Transition over;
  over.frame_shift = {frame_velocity_[0] * n * dt, frame_velocity_[1] * n * dt};
  over.method = method_;
  if (kind_ == Kind::wind_drift) {
    // The steps' winds are independent draws (Eq. (18) draws one a step): the sum's mean and
    // covariance are n times the step's, relative to the frame.
    const auto m = drift_.mean_velocity();
    const auto v = drift_.velocity_covariance();
    const double cells2 = n * dt * dt / (c * c);
    over.kernel = std::make_shared<const DisplacementKernel>(
        steps_kernel(kernel(dt, c), steps,
                     {n * (m[0] - frame_velocity_[0]) * dt / c, n * (m[1] - frame_velocity_[1]) * dt / c},
                     {v[0] * cells2, v[1] * cells2, v[2] * cells2}, kKernelTruncation));
  } else {
    over.kernel = std::make_shared<const DisplacementKernel>(kernel(n * dt, c));
  }
  return over;
}

void KernelMotion::move_target(SimulatedTarget& target, double /*t*/, double dt, std::mt19937_64& rng) const {
  auto& position = target.position;
  if (kind_ == Kind::wind_drift) {
    // Beta(a, b) as X / (X + Y) with X ~ Gamma(a), Y ~ Gamma(b).
    const double x = std::gamma_distribution<double>(drift_.speed_shape_a, 1.0)(rng);
    const double y = std::gamma_distribution<double>(drift_.speed_shape_b, 1.0)(rng);
    const double theta =
        drift_.direction_mean + drift_.direction_sd * std::normal_distribution<double>()(rng);
    const double r = drift_.leeway * drift_.max_wind_speed * x / (x + y) * dt;
    position = {position[0] + r * std::cos(theta), position[1] + r * std::sin(theta)};
    return;
  }
  // N(v dt, D dt) through the Cholesky factor of D dt.
  const auto [dxx, dxy, dyy] = diffusion_;
  const double l11 = std::sqrt(dxx * dt);
  const double l21 = l11 > 0.0 ? dxy * dt / l11 : 0.0;
  const double l22 = std::sqrt(std::max(0.0, dyy * dt - l21 * l21));
  std::normal_distribution<double> normal;
  const double z1 = normal(rng), z2 = normal(rng);
  position = {position[0] + velocity_[0] * dt + l11 * z1,
              position[1] + velocity_[1] * dt + l21 * z1 + l22 * z2};
}

std::string KernelMotion::name() const {
  return kind_ == Kind::wind_drift ? "wind_drift" : "drift_diffusion";
}

std::unique_ptr<MotionModel> KernelMotion::clone() const {
  return kind_ == Kind::wind_drift ? std::make_unique<KernelMotion>(drift_, method_, follow_)
                                   : std::make_unique<KernelMotion>(velocity_, diffusion_, method_, follow_);
}

}  // namespace castaway
