#pragma once
//! Target motion models: the prediction stage of the filter, Eq. (1), as one transition per step.

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "castaway/core/belief.hpp"
#include "castaway/core/convolution.hpp"
#include "castaway/core/kernel.hpp"

namespace castaway {

//! The target's motion over one step, from t to t + dt, on a grid: a linear operator on the cell
//! masses that conserves mass (what leaves the grid joins the outside mass). The filter, the
//! planners' rollouts and the Monte Carlo truth all read this one value, so they agree by
//! construction. Today it is one uniform kernel after a move of the grid's origin; a model whose
//! motion varies over the grid adds its own kind here, and the uniform kernel stays the fast path.
struct Transition {
  //! How far the grid's origin moves over the step [m] (non-zero when the grid follows the mean
  //! drift): the cell masses keep their cells, the cells move.
  std::array<double, 2> frame_shift{0.0, 0.0};
  //! The displacement of the mass relative to the moved grid, the same for every cell; null when
  //! the mass stays in its cells.
  std::shared_ptr<const DisplacementKernel> kernel;
  ConvolutionMethod method = ConvolutionMethod::automatic;  //!< how `kernel` is applied

  //! True when the step changes nothing (a stationary target).
  [[nodiscard]] bool is_identity() const { return !kernel && frame_shift[0] == 0.0 && frame_shift[1] == 0.0; }
  //! The one kernel of every cell, when there is one: rollouts and trials then use its fast path.
  [[nodiscard]] const DisplacementKernel* uniform_kernel() const { return kernel.get(); }
  //! Replaces `belief` by its prediction over the step, with the caller's convolution scratch.
  void apply(Belief& belief, Convolver& convolver) const;
};

class MotionModel {
 public:
  MotionModel();
  MotionModel(const MotionModel&);
  MotionModel& operator=(const MotionModel&) = delete;
  virtual ~MotionModel() = default;

  //! The transition of one step from t to t + dt [s] on `grid` (its cell size and origin).
  //! Immutable models: safe to call from several threads at once.
  [[nodiscard]] virtual Transition transition(const Grid& grid, double t, double dt) const = 0;
  //! True when every transition is the identity: planners then skip prediction.
  [[nodiscard]] virtual bool is_stationary() const { return false; }
  //! True when transition() depends only on dt and the cell size, not on t nor on where the grid
  //! lies: callers may then compute it once and reuse it (MotionWorkspace does).
  [[nodiscard]] virtual bool is_uniform() const { return true; }
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::unique_ptr<MotionModel> clone() const = 0;
  //! One target's position [m] after the step from t to t + dt, drawn from the model's continuous
  //! displacement, not from its grid kernel: the Monte Carlo truth of evaluate_mission, which then
  //! checks the discretisation instead of sharing it.
  [[nodiscard]] virtual std::array<double, 2> sample_step(std::array<double, 2> position, double t, double dt,
                                                          std::mt19937_64& rng) const = 0;
  //! The belief predicted over one step from t: transition(...).apply() with scratch of its own.
  //! For one-off use; a loop holds a MotionWorkspace.
  void predict(Belief& belief, double t, double dt) const;
  //! Unique to this object (a copy gets its own): what MotionWorkspace keys its reuse on.
  [[nodiscard]] std::uint64_t identity() const { return identity_; }

 private:
  std::uint64_t identity_;
};

//! What one caller (a filter, a planner, a set of trials) needs to apply transitions: the
//! convolution scratch and FFTW plans, and the last transition of a uniform model, reused while the
//! model, the step and the cell size stay the same. One workspace is for one thread at a time.
class MotionWorkspace {
 public:
  MotionWorkspace();
  ~MotionWorkspace();
  MotionWorkspace(MotionWorkspace&&) noexcept;
  MotionWorkspace& operator=(MotionWorkspace&&) noexcept;

  //! model.transition(grid, t, dt), or the one kept from the last call when it is the same.
  [[nodiscard]] const Transition& transition(const MotionModel& model, const Grid& grid, double t, double dt);
  //! Replaces `belief` by its prediction over the step from t to t + dt.
  void predict(const MotionModel& model, Belief& belief, double t, double dt);
  [[nodiscard]] Convolver& convolver();

 private:
  std::unique_ptr<Convolver> convolver_;
  Transition kept_;
  std::uint64_t kept_model_ = 0;  // 0: nothing kept (identities start at 1)
  double kept_dt_ = 0.0;
  double kept_cell_size_ = 0.0;
};

//! A target that does not move (the paper's stationary case).
class StationaryTarget final : public MotionModel {
 public:
  [[nodiscard]] Transition transition(const Grid& /*grid*/, double /*t*/, double /*dt*/) const override {
    return {};
  }
  [[nodiscard]] bool is_stationary() const override { return true; }
  [[nodiscard]] std::string name() const override { return "static"; }
  [[nodiscard]] std::array<double, 2> sample_step(std::array<double, 2> position, double /*t*/, double /*dt*/,
                                                  std::mt19937_64& /*rng*/) const override {
    return position;
  }
  [[nodiscard]] std::unique_ptr<MotionModel> clone() const override {
    return std::make_unique<StationaryTarget>();
  }
};

}  // namespace castaway
