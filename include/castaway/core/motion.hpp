#pragma once
//! Target motion models: the prediction stage of the filter, Eq. (1), as one transition per step.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "castaway/core/belief.hpp"
#include "castaway/core/convolution.hpp"
#include "castaway/core/kernel.hpp"

namespace castaway {

//! A motion whose operator varies over the grid, or that moves the layers of a layered belief
//! differently (LeewayDrift): a linear map of the cell masses (and the layers' shares) that
//! conserves mass, what leaves the grid joining the outside mass. Immutable once built.
class CellTransition {
 public:
  virtual ~CellTransition() = default;
  //! Replaces `belief` by its image (the grid's origin already moved by Transition::frame_shift).
  virtual void apply(Belief& belief) const = 0;
};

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
  //! A motion that is not one kernel everywhere; applied instead of `kernel` (which is then null).
  std::shared_ptr<const CellTransition> varying;

  //! True when the step changes nothing (a stationary target).
  [[nodiscard]] bool is_identity() const {
    return !kernel && !varying && frame_shift[0] == 0.0 && frame_shift[1] == 0.0;
  }
  //! The one kernel of every cell, when there is one: rollouts and trials then use its fast path.
  [[nodiscard]] const DisplacementKernel* uniform_kernel() const { return varying ? nullptr : kernel.get(); }
  //! Replaces `belief` by its prediction over the step, with the caller's convolution scratch, every
  //! mass (the outside too) times `scale` > 0 in the same pass (a filter normalising its belief).
  void apply(Belief& belief, Convolver& convolver, double scale = 1.0) const;
  //! `to` made the prediction of `from` over the step: a copy of `from` applied, without the copy
  //! when the step is one kernel.
  void apply(const Belief& from, Belief& to, Convolver& convolver, double scale = 1.0) const;
};

//! One target of the Monte Carlo truth: where it is and what its model drew for it once, for its
//! life (a leeway object's branch and errors), moved in continuous space by MotionModel::move_target.
struct SimulatedTarget {
  std::array<double, 2> position{0.0, 0.0};  //!< [m], frame axes
  int layer = 0;                             //!< the state of a layered model (Belief::layer_count)
  std::array<double, 2> traits{0.0, 0.0};    //!< the model's persistent draws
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
  //! Draws what a target keeps for its life (its layer and traits) where it starts, at `position`.
  //! Models without such draws leave it as it is.
  virtual void start_target(SimulatedTarget& target, std::mt19937_64& rng) const;
  //! A layered model's shares of an object that has not moved yet, one per layer (Belief layers,
  //! summing to one): how the prediction reads a belief without layers, and how mass that starts to
  //! drift late (SearchProblem::distress_window) joins a layered belief. Empty: one layer.
  [[nodiscard]] virtual std::vector<double> new_object_shares() const { return {}; }
  //! Moves one target over the step from t to t + dt [s], drawn from the model's continuous
  //! displacement, not from its grid operator: the Monte Carlo truth of evaluate_mission, which
  //! then checks the discretisation instead of sharing it.
  virtual void move_target(SimulatedTarget& target, double t, double dt, std::mt19937_64& rng) const = 0;
  //! The transition of `steps` steps of dt from t at once, for a uniform model that has it exactly:
  //! the frame's move of the steps and the n-step displacement kernel (its mean and covariance those
  //! of the steps' sum; the tent interpolation's spread entered once, not once a step). Empty for a
  //! model without one (the default): callers then predict step by step. Throws
  //! std::invalid_argument unless steps >= 1.
  [[nodiscard]] virtual std::optional<Transition> transition_over(const Grid& grid, double t, double dt,
                                                                  int steps) const;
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

  //! Most transitions of a model that is not uniform kept at once (rollouts of many candidates go
  //! through the same steps over and over).
  static constexpr std::size_t kKeptVarying = 16;
  //! model.transition(grid, t, dt), or one kept from an earlier call when it is the same (a uniform
  //! model: the same dt and cell size; any other: the same t, dt and grid).
  [[nodiscard]] const Transition& transition(const MotionModel& model, const Grid& grid, double t, double dt);
  //! Replaces `belief` by its prediction over the step from t to t + dt, every mass times `scale`.
  void predict(const MotionModel& model, Belief& belief, double t, double dt, double scale = 1.0);
  [[nodiscard]] Convolver& convolver();

 private:
  std::unique_ptr<Convolver> convolver_;
  Transition kept_;
  std::uint64_t kept_model_ = 0;  // 0: nothing kept (identities start at 1)
  double kept_dt_ = 0.0;
  double kept_cell_size_ = 0.0;
  struct KeptVarying {
    std::uint64_t model = 0;
    double t = 0.0, dt = 0.0;
    Grid grid;
    Transition step;
  };
  std::vector<KeptVarying> varying_;  // the most recently used last
};

//! A target that does not move (the paper's stationary case).
class StationaryTarget final : public MotionModel {
 public:
  [[nodiscard]] Transition transition(const Grid& /*grid*/, double /*t*/, double /*dt*/) const override {
    return {};
  }
  [[nodiscard]] bool is_stationary() const override { return true; }
  [[nodiscard]] std::string name() const override { return "static"; }
  void move_target(SimulatedTarget& /*target*/, double /*t*/, double /*dt*/,
                   std::mt19937_64& /*rng*/) const override {}
  [[nodiscard]] std::unique_ptr<MotionModel> clone() const override {
    return std::make_unique<StationaryTarget>();
  }
};

}  // namespace castaway
