#include "castaway/core/motion.hpp"

#include <algorithm>
#include <atomic>
#include <stdexcept>

namespace castaway {
namespace {

std::uint64_t next_identity() {
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

}  // namespace

void Transition::apply(Belief& belief, Convolver& convolver, double scale) const {
  belief.shift_frame(frame_shift[0], frame_shift[1]);
  if (kernel && !varying) {
    convolver.apply(belief, *kernel, method, scale);
    return;
  }
  if (varying) varying->apply(belief);
  if (scale != 1.0) belief.scale(scale);
}

void Transition::apply(const Belief& from, Belief& to, Convolver& convolver, double scale) const {
  if (!kernel || varying) {
    to = from;
    apply(to, convolver, scale);
    return;
  }
  to.take_frame_of(from);
  to.shift_frame(frame_shift[0], frame_shift[1]);
  convolver.apply(from, to, *kernel, method, scale);
}

std::optional<Transition> MotionModel::transition_over(const Grid& /*grid*/, double /*t*/, double /*dt*/,
                                                       int steps) const {
  if (steps < 1) throw std::invalid_argument("MotionModel::transition_over: steps must be >= 1");
  return std::nullopt;
}

void MotionModel::start_target(SimulatedTarget& /*target*/, std::mt19937_64& /*rng*/) const {}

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
  if (!model.is_uniform()) {
    const auto same = [&](const KeptVarying& k) {
      return k.model == model.identity() && k.t == t && k.dt == dt && k.grid.x_min == grid.x_min &&
             k.grid.y_min == grid.y_min && k.grid.cell_size == grid.cell_size && k.grid.nx == grid.nx &&
             k.grid.ny == grid.ny;
    };
    auto found = std::find_if(varying_.begin(), varying_.end(), same);
    if (found == varying_.end()) {
      if (varying_.size() == kKeptVarying) varying_.erase(varying_.begin());
      varying_.push_back(KeptVarying{model.identity(), t, dt, grid, model.transition(grid, t, dt)});
      return varying_.back().step;
    }
    // The most recently used last, so that the oldest goes first.
    std::rotate(found, found + 1, varying_.end());
    return varying_.back().step;
  }
  if (kept_model_ == model.identity() && kept_dt_ == dt && kept_cell_size_ == grid.cell_size) return kept_;
  kept_ = model.transition(grid, t, dt);
  kept_model_ = model.identity();
  kept_dt_ = dt;
  kept_cell_size_ = grid.cell_size;
  return kept_;
}

void MotionWorkspace::predict(const MotionModel& model, Belief& belief, double t, double dt, double scale) {
  const Transition& step = transition(model, belief.grid(), t, dt);
  if (step.is_identity()) {
    if (scale != 1.0) belief.scale(scale);
    return;
  }
  step.apply(belief, convolver(), scale);
}

Convolver& MotionWorkspace::convolver() {
  if (!convolver_) convolver_ = std::make_unique<Convolver>();
  return *convolver_;
}

}  // namespace castaway
