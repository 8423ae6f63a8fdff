#pragma once
//! Target motion models: the prediction stage of the filter, Eq. (1).

#include <array>
#include <memory>
#include <string>

#include "castaway/core/belief.hpp"
#include "castaway/core/kernel.hpp"

namespace castaway {

class MotionModel {
 public:
  virtual ~MotionModel() = default;
  //! Replaces the belief by its prediction over dt [s] (Chapman–Kolmogorov, Eq. (1)).
  virtual void predict(Belief& belief, double dt) const = 0;
  //! True when predict() leaves every belief unchanged: planners then skip prediction.
  [[nodiscard]] virtual bool is_stationary() const { return false; }
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::unique_ptr<MotionModel> clone() const = 0;
  //! For models that predict by convolution: the kernel of one step of dt on cells of
  //! cell_size, applied after moving the frame by frame_velocity() · dt. Planners use it to roll
  //! out only what a candidate path changes. nullptr for other models.
  [[nodiscard]] virtual const DisplacementKernel* step_kernel(double /*dt*/, double /*cell_size*/) const {
    return nullptr;
  }
  //! Velocity of the belief's frame [m/s] (zero unless the grid follows the mean drift).
  [[nodiscard]] virtual std::array<double, 2> frame_velocity() const { return {0.0, 0.0}; }
};

//! A target that does not move (the paper's stationary case).
class StationaryTarget final : public MotionModel {
 public:
  void predict(Belief& /*belief*/, double /*dt*/) const override {}
  [[nodiscard]] bool is_stationary() const override { return true; }
  [[nodiscard]] std::string name() const override { return "static"; }
  [[nodiscard]] std::unique_ptr<MotionModel> clone() const override {
    return std::make_unique<StationaryTarget>();
  }
};

}  // namespace castaway
