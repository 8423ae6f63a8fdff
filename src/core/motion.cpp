#include "castaway/core/motion.hpp"

#include <atomic>

namespace castaway {
namespace {

std::uint64_t next_identity() {
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

}  // namespace

void Transition::apply(Belief& belief, Convolver& convolver) const {
  belief.shift_frame(frame_shift[0], frame_shift[1]);
  if (kernel) convolver.apply(belief, *kernel, method);
}

MotionModel::MotionModel() : identity_(next_identity()) {}

MotionModel::MotionModel(const MotionModel& /*other*/) : identity_(next_identity()) {}

void MotionModel::predict(Belief& belief, double t, double dt) const {
  const Transition step = transition(belief.grid(), t, dt);
  if (step.is_identity()) return;
  Convolver convolver;
  step.apply(belief, convolver);
}

MotionWorkspace::MotionWorkspace() = default;
MotionWorkspace::~MotionWorkspace() = default;
MotionWorkspace::MotionWorkspace(MotionWorkspace&&) noexcept = default;
MotionWorkspace& MotionWorkspace::operator=(MotionWorkspace&&) noexcept = default;

const Transition& MotionWorkspace::transition(const MotionModel& model, const Grid& grid, double t,
                                              double dt) {
  if (kept_model_ == model.identity() && model.is_uniform() && kept_dt_ == dt &&
      kept_cell_size_ == grid.cell_size)
    return kept_;
  kept_ = model.transition(grid, t, dt);
  kept_model_ = model.identity();
  kept_dt_ = dt;
  kept_cell_size_ = grid.cell_size;
  return kept_;
}

void MotionWorkspace::predict(const MotionModel& model, Belief& belief, double t, double dt) {
  const Transition& step = transition(model, belief.grid(), t, dt);
  if (step.is_identity()) return;
  step.apply(belief, convolver());
}

Convolver& MotionWorkspace::convolver() {
  if (!convolver_) convolver_ = std::make_unique<Convolver>();
  return *convolver_;
}

}  // namespace castaway
