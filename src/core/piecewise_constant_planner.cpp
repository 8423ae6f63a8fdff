#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <nlopt.hpp>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "castaway/core/planner.hpp"
#include "castaway/core/rollout_gradient.hpp"
#include "castaway/core/termination.hpp"

namespace castaway {
namespace {

struct BudgetExhausted {};

//! The optimisation problem in normalised coordinates x ∈ [−1, 1]^n, u = x · u_max: the planned
//! searchers' parameters one after another (n = planned × blocks). The searchers whose plans are
//! known fly them in the rollouts; every flying searcher is kept apart from the others, a plan
//! that brings two closer than the separation losing its shortfall (in separations, summed over
//! the scans) from its utility. One per thread: the rollouts and their scratch are its own, the
//! problem is only read. Each start of the search begins() with its own evaluation budget.
class PlanObjective {
 public:
  //! With `prepared` (an objective of the same problem, options and horizon), the rollouts share
  //! its predictions instead of making their own.
  PlanObjective(const PlanningProblem& problem, const PiecewiseConstantOptions& options, int horizon,
                MotionWorkspace& workspace, const Termination& done, const PlanObjective* prepared = nullptr)
      : problem_(problem),
        options_(options),
        horizon_(horizon),
        blocks_((horizon + options.steps_per_parameter - 1) / options.steps_per_parameter),
        done_(done),
        planned_(planned_of(problem)),
        engine_(prepared != nullptr
                    ? RolloutEngine(prepared->engine_, workspace)
                    : RolloutEngine(problem.belief, problem.motion, rollout_team(problem), problem.time,
                                    problem.dt, horizon, workspace, options.planning_kernel_threshold)),
        controls_(problem.team.size(), std::vector<double>(horizon)) {
    for (std::size_t s = 0; s < problem.team.size(); ++s) {
      const SearcherState& st = problem.team[s];
      if (st.role == SearcherRole::planned) continue;
      for (int i = 0; i < horizon_; ++i) controls_[s][i] = st.assumed_command(static_cast<std::size_t>(i));
    }
    for (std::size_t s = 0; s < problem.team.size(); ++s)
      if (problem.team[s].role != SearcherRole::apart_only) rolled_.push_back(s);
    views_.resize(rolled_.size());
    separate_ = problem.separation > 0.0 && problem.team.size() > 1;
    if (!problem.no_fly.empty())
      for (std::size_t s : planned_) guards_.emplace_back(s, problem.guard(s));
    // The adjoint covers the stationary target's rollout; the penalties have none here.
    if (options.local == LocalOptimizer::gradient && problem.motion.is_stationary() && guards_.empty() &&
        !separate_) {
      gradient_.emplace(problem.belief, rollout_team(problem), problem.time, problem.dt);
      for (std::size_t q = 0; q < planned_.size(); ++q)
        planned_rolled_.push_back(static_cast<std::size_t>(
            std::find(rolled_.begin(), rolled_.end(), planned_[q]) - rolled_.begin()));
    }
  }

  [[nodiscard]] int dimension() const { return blocks_ * static_cast<int>(planned_.size()); }
  [[nodiscard]] int blocks() const { return blocks_; }
  [[nodiscard]] std::size_t planned_count() const { return planned_.size(); }
  [[nodiscard]] const std::vector<std::size_t>& planned() const { return planned_; }
  [[nodiscard]] bool has_gradient() const { return gradient_.has_value(); }

  //! A new start with `max_evaluations` of its own (its first evaluation is always granted).
  void begin(int max_evaluations) {
    limit_ = max_evaluations;
    evaluations_ = 0;
    best_value_ = -std::numeric_limits<double>::infinity();
    best_x_.clear();
  }

  //! Expands the parameters into one command per step for the planned searcher `q` (its index
  //! among the planned).
  void expand(const std::vector<double>& x, std::size_t q, std::vector<double>& u) const {
    u.resize(horizon_);
    const double u_max = problem_.team[planned_[q]].vehicle.max_turn_rate;
    const std::size_t base = q * static_cast<std::size_t>(blocks_);
    for (int i = 0; i < horizon_; ++i)
      u[i] =
          std::clamp(x[base + static_cast<std::size_t>(i / options_.steps_per_parameter)], -1.0, 1.0) * u_max;
  }

  //! Utility of x; throws BudgetExhausted once the budget is spent (the best so far is kept).
  double operator()(const std::vector<double>& x) {
    if (!best_x_.empty() && exhausted()) throw BudgetExhausted{};  // the first one is always granted
    for (std::size_t q = 0; q < planned_.size(); ++q) expand(x, q, controls_[planned_[q]]);
    for (std::size_t v = 0; v < rolled_.size(); ++v) views_[v] = controls_[rolled_[v]];
    ++evaluations_;
    double j = utility(options_.objective, engine_.evaluate(views_));
    if (separate_) j -= separation_penalty();
    // In the objective's units: J_P lies in [0, 1], J_T in [−horizon, 0] seconds.
    if (!guards_.empty())
      j -= no_fly_penalty() *
           (options_.objective == Objective::detection_probability ? 1.0 : horizon_ * problem_.dt);
    keep(x, j);
    return j;
  }

  //! Utility of x and its gradient ∂J/∂x (has_gradient() only): one evaluation of the budget.
  //! The clamp of expand() is the identity inside the bounds the optimisers keep to.
  double operator()(const std::vector<double>& x, std::span<double> gradient) {
    if (!best_x_.empty() && exhausted()) throw BudgetExhausted{};
    for (std::size_t q = 0; q < planned_.size(); ++q) expand(x, q, controls_[planned_[q]]);
    for (std::size_t v = 0; v < rolled_.size(); ++v) views_[v] = controls_[rolled_[v]];
    ++evaluations_;
    const double j = utility(options_.objective, gradient_->evaluate(views_, options_.objective));
    step_gradient_.resize(horizon_);
    std::fill(gradient.begin(), gradient.end(), 0.0);
    for (std::size_t q = 0; q < planned_.size(); ++q) {
      gradient_->turn_rate_gradient(planned_rolled_[q], controls_[planned_[q]], step_gradient_);
      const double u_max = problem_.team[planned_[q]].vehicle.max_turn_rate;
      const std::size_t base = q * static_cast<std::size_t>(blocks_);
      for (int i = 0; i < horizon_; ++i)
        gradient[base + static_cast<std::size_t>(i / options_.steps_per_parameter)] +=
            step_gradient_[i] * u_max;
    }
    keep(x, j);
    return j;
  }

  [[nodiscard]] bool exhausted() const { return evaluations_ >= limit_ || done_.reached(evaluations_); }
  [[nodiscard]] double elapsed() const { return done_.elapsed(); }
  [[nodiscard]] int evaluations() const { return evaluations_; }
  [[nodiscard]] double best_value() const { return best_value_; }
  [[nodiscard]] const std::vector<double>& best_x() const { return best_x_; }

 private:
  void keep(const std::vector<double>& x, double j) {
    if (j > best_value_) {
      best_value_ = j;
      best_x_ = x;
    }
  }
  static std::vector<std::size_t> planned_of(const PlanningProblem& problem) {
    std::vector<std::size_t> planned;
    for (std::size_t s = 0; s < problem.team.size(); ++s)
      if (problem.team[s].role == SearcherRole::planned) planned.push_back(s);
    if (planned.empty()) throw std::invalid_argument("piecewise_constant: no searcher of the team to plan");
    return planned;
  }
  static std::vector<RolloutSearcher> rollout_team(const PlanningProblem& problem) {
    std::vector<RolloutSearcher> team;
    for (const auto& s : problem.team)
      if (s.role != SearcherRole::apart_only)
        team.push_back({&s.detection, s.vehicle.speed, s.pose, s.launch_time, s.endurance});
    return team;
  }
  //! Σ over the scans and pairs of flying searchers of (separation − distance)⁺ / separation.
  double separation_penalty() {
    const auto& team = problem_.team;
    poses_.clear();
    for (const auto& s : team) poses_.push_back(s.pose);
    double penalty = 0.0;
    for (int i = 0; i < horizon_; ++i) {
      const double t = problem_.time + i * problem_.dt;
      flying_.assign(team.size(), false);
      for (std::size_t s = 0; s < team.size(); ++s) {
        if (!team[s].flies(t, problem_.dt)) continue;
        flying_[s] = true;
        poses_[s] = advance(poses_[s], controls_[s][i], team[s].vehicle.speed, problem_.dt);
      }
      for (std::size_t a = 0; a < team.size(); ++a)
        for (std::size_t b = a + 1; b < team.size(); ++b)
          if (flying_[a] && flying_[b])
            penalty += std::max(
                0.0, problem_.separation - std::hypot(poses_[a].x - poses_[b].x, poses_[a].y - poses_[b].y));
    }
    return penalty / problem_.separation;
  }

  //! Σ over the planned searchers' steps of NoFlyGuard::violation (each at least 1 where the step
  //! or the pose it ends at breaks the safe-orbit rule): a plan that breaks it anywhere scores below
  //! every plan that keeps it.
  double no_fly_penalty() const {
    double penalty = 0.0;
    for (const auto& [s, guard] : guards_) {
      const SearcherState& st = problem_.team[s];
      Pose pose = st.pose;
      for (int i = 0; i < horizon_; ++i) {
        if (!st.flies(problem_.time + i * problem_.dt, problem_.dt)) continue;
        penalty += guard.violation(pose, controls_[s][i], problem_.dt);
        pose = advance(pose, controls_[s][i], st.vehicle.speed, problem_.dt);
      }
    }
    return penalty;
  }

  const PlanningProblem& problem_;
  const PiecewiseConstantOptions& options_;
  int horizon_;
  int blocks_;
  const Termination& done_;  // the plan's clock and stop request, shared by the threads
  std::vector<std::size_t> planned_;
  std::vector<std::size_t> rolled_;  // the searchers the rollouts fly (planned and known)
  RolloutEngine engine_;
  std::vector<std::vector<double>> controls_;  // per searcher of the team
  std::vector<std::span<const double>> views_;
  std::vector<Pose> poses_;
  std::vector<bool> flying_;
  bool separate_ = false;
  std::vector<std::pair<std::size_t, NoFlyGuard>> guards_;  // of the planned searchers, with zones
  std::optional<StaticRolloutGradient> gradient_;
  std::vector<std::size_t> planned_rolled_;  // each planned searcher's index among the rolled
  std::vector<double> step_gradient_;
  int limit_ = 0;
  int evaluations_ = 0;
  double best_value_ = -std::numeric_limits<double>::infinity();
  std::vector<double> best_x_;
};

//! Parameters from per-step commands: the mean command over each block.
std::vector<double> block_means(const std::vector<double>& u, int steps_per_parameter, int dimension,
                                double u_max) {
  std::vector<double> x(dimension, 0.0);
  for (int p = 0; p < dimension; ++p) {
    const int begin = p * steps_per_parameter;
    const int end = std::min<int>(static_cast<int>(u.size()), begin + steps_per_parameter);
    if (begin >= end) break;
    x[p] = std::clamp(std::accumulate(u.begin() + begin, u.begin() + end, 0.0) / (end - begin) / u_max, -1.0,
                      1.0);
  }
  return x;
}

//! Greedy commands over the horizon for every searcher of the team (the known plans held, the
//! others greedy as the planner is), flown on a private copy of the belief: a seed that makes the
//! optimised plan at least as good as greedy whenever greedy is the better local optimum.
std::vector<std::vector<double>> greedy_commands(const PlanningProblem& problem, int horizon,
                                                 MotionWorkspace& workspace) {
  const auto& team = problem.team;
  const std::size_t n = team.size();
  GreedyPlanner greedy;
  Belief belief = problem.belief;
  Belief predicted;
  std::vector<SearcherState> now(team.begin(), team.end());
  std::vector<std::vector<double>> u(n);
  for (auto& c : u) c.reserve(horizon);
  for (int i = 0; i < horizon; ++i) {
    if (problem.stop_requested()) {  // keep the seed's length; hold the last command
      for (auto& c : u) c.resize(horizon, c.empty() ? 0.0 : c.back());
      break;
    }
    for (std::size_t s = 0; s < n; ++s)
      if (team[s].role != SearcherRole::planned) now[s].previous_plan = {team[s].assumed_command(i)};
    PlanningProblem step{belief, problem.motion, now, problem.dt, horizon - i};
    step.time = problem.time + i * problem.dt;
    step.separation = problem.separation;
    step.no_fly = problem.no_fly;
    if (!problem.motion.is_stationary()) {
      // One prediction, made with the planner's workspace, for greedy's choice and the next step.
      predicted = belief;
      workspace.predict(problem.motion, predicted, step.time, problem.dt);
      step.predicted = &predicted;
    }
    const Plan p = greedy.plan(step);
    if (!problem.motion.is_stationary()) std::swap(belief, predicted);
    for (std::size_t s = 0; s < n; ++s) {
      const double cmd = p.controls[s].front();
      u[s].push_back(cmd);
      if (!team[s].flies(step.time, problem.dt)) continue;
      now[s].pose = advance(now[s].pose, cmd, team[s].vehicle.speed, problem.dt);
      if (team[s].role != SearcherRole::apart_only)
        team[s].detection.apply_no_detection(belief.grid(), belief.cell_mass(), now[s].pose.x, now[s].pose.y);
    }
  }
  return u;
}

//! The belief's centre of mass and its RMS distance from it [m]: where an orbit goes, and how wide.
//! The radius from the central second moments (the trace of the covariance), which keep their
//! digits far from the grid's origin where E[r²] − |mean|² would cancel.
struct MassSpread {
  double x = 0.0, y = 0.0, radius = 0.0;
};
//! Radius 0 (no orbit) without mass on the grid.
MassSpread mass_spread(const Belief& belief) {
  const auto [x, y] = belief.grid_mean();
  const std::array<double, 3> c = belief.grid_covariance();  // c_xx, c_xy, c_yy [m²]
  return {x, y, std::sqrt(std::max(0.0, c[0] + c[2]))};
}

//! Commands that fly `searcher` across the centre of mass `c` and then orbit it at `radius` in
//! `direction` (+1 counter-clockwise, −1 clockwise): steering at the centre until the closest
//! approach is passed, then a vector field onto the circle (the desired heading the tangent,
//! tilted towards the circle by atan(2 (r − R) / R)), each command within ±u_max. Crossing the
//! mass first and then circling it at about its spread is the shape of the best long plans of a
//! concentrated prior, and neither greedy (which stays on the mode) nor a steady turn from the
//! start finds that basin.
std::vector<double> orbit_commands(const SearcherState& searcher, const MassSpread& c, double radius,
                                   double direction, int horizon, double dt) {
  std::vector<double> u(static_cast<std::size_t>(horizon));
  const double u_max = searcher.vehicle.max_turn_rate, speed = searcher.vehicle.speed;
  const double gain = 0.5;  // [1/s]: a heading error of 1 rad is corrected at 0.5 rad/s
  const auto wrap = [](double a) { return std::remainder(a, 2.0 * std::numbers::pi); };
  Pose pose = searcher.pose;
  bool crossed = false;
  double closest = std::hypot(pose.x - c.x, pose.y - c.y);
  for (int n = 0; n < horizon; ++n) {
    const double dx = pose.x - c.x, dy = pose.y - c.y, r = std::hypot(dx, dy);
    if (!crossed && r > closest + 1e-9) crossed = true;
    closest = std::min(closest, r);
    double cmd;
    if (!crossed) {
      cmd = gain * wrap(std::atan2(-dy, -dx) - pose.heading);
    } else {
      const double desired =
          std::atan2(dy, dx) + direction * (0.5 * std::numbers::pi + std::atan(2.0 * (r - radius) / radius));
      cmd = direction * speed / radius + gain * wrap(desired - pose.heading);
    }
    u[static_cast<std::size_t>(n)] = std::clamp(cmd, -u_max, u_max);
    pose = advance(pose, u[static_cast<std::size_t>(n)], speed, dt);
  }
  return u;
}

//! The steady turns (orbits of radius V/u) the seed stage tries, evenly spaced from full left to
//! full right, every block the same; the best of them seeds a start: circling the mass is often the
//! right basin for a long horizon, as rushing to the mode (greedy) is for a short one.
std::vector<std::vector<double>> steady_turns(int dimension) {
  constexpr int kTurns = 24;
  std::vector<std::vector<double>> turns;
  for (int k = 0; k <= kTurns; ++k) turns.emplace_back(dimension, -1.0 + 2.0 * k / kTurns);
  return turns;
}

//! The objective seen through fewer, longer blocks: for each planned searcher, coarse parameter c
//! drives its fine parameters [c·m/d, (c+1)·m/d) (m fine, d coarse blocks a searcher).
//! Coarse-to-fine continuation lets the global search work in a few dimensions and hands its
//! answer to the finer levels as a starting point.
class CoarseView {
 public:
  CoarseView(PlanObjective& fine, int blocks)
      : fine_(fine), blocks_(blocks), searchers_(static_cast<int>(fine.planned_count())) {}
  [[nodiscard]] int dimension() const { return blocks_ * searchers_; }
  [[nodiscard]] std::vector<double> refine(const std::vector<double>& y) const {
    const int m = fine_.blocks();
    std::vector<double> x(static_cast<std::size_t>(m) * searchers_);
    for (int q = 0; q < searchers_; ++q)
      for (int p = 0; p < m; ++p)
        x[static_cast<std::size_t>(q * m + p)] =
            y[static_cast<std::size_t>(q * blocks_) + static_cast<std::size_t>(p) * blocks_ / m];
    return x;
  }
  double operator()(const std::vector<double>& y) {
    const double v = fine_(refine(y));
    keep(y, v);
    return v;
  }
  [[nodiscard]] bool has_gradient() const { return fine_.has_gradient(); }
  //! With ∂J/∂y: the sum of ∂J/∂x over the fine parameters each coarse one drives.
  double operator()(const std::vector<double>& y, std::span<double> gradient) {
    fine_gradient_.resize(static_cast<std::size_t>(fine_.dimension()));
    const double v = fine_(refine(y), fine_gradient_);
    const int m = fine_.blocks();
    std::fill(gradient.begin(), gradient.end(), 0.0);
    for (int q = 0; q < searchers_; ++q)
      for (int p = 0; p < m; ++p)
        gradient[static_cast<std::size_t>(q * blocks_) + static_cast<std::size_t>(p) * blocks_ / m] +=
            fine_gradient_[static_cast<std::size_t>(q * m + p)];
    keep(y, v);
    return v;
  }
  //! Fine parameters averaged onto the coarse blocks.
  [[nodiscard]] std::vector<double> coarsen(const std::vector<double>& x) const {
    const int m = fine_.blocks();
    std::vector<double> y(static_cast<std::size_t>(dimension()), 0.0), count(y.size(), 0.0);
    for (int q = 0; q < searchers_; ++q)
      for (int p = 0; p < m; ++p) {
        const std::size_t c =
            static_cast<std::size_t>(q * blocks_) + static_cast<std::size_t>(p) * blocks_ / m;
        y[c] += x[static_cast<std::size_t>(q * m + p)];
        count[c] += 1.0;
      }
    for (std::size_t c = 0; c < y.size(); ++c) y[c] /= count[c];
    return y;
  }
  [[nodiscard]] int evaluations() const { return fine_.evaluations(); }
  [[nodiscard]] const std::vector<double>& best_x() const { return best_x_; }

 private:
  void keep(const std::vector<double>& y, double v) {
    if (v > best_value_) {
      best_value_ = v;
      best_x_ = y;
    }
  }
  PlanObjective& fine_;
  int blocks_;
  int searchers_;
  std::vector<double> fine_gradient_;
  double best_value_ = -std::numeric_limits<double>::infinity();
  std::vector<double> best_x_;
};

template <class F>
void cross_entropy(F& f, std::vector<double> mean, const PiecewiseConstantOptions& o, int max_evaluations,
                   std::mt19937_64& rng) {
  const int n = static_cast<int>(mean.size());
  const int pop = o.population;
  const int elite = std::max(2, static_cast<int>(std::ceil(o.elite_fraction * pop)));
  constexpr double smoothing = 0.7;
  std::vector<double> sigma(n, 0.6);
  std::vector<std::vector<double>> samples(pop, std::vector<double>(n));
  std::vector<double> values(pop);
  std::vector<int> order(pop);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int start = f.evaluations();
  while (f.evaluations() - start + pop <= max_evaluations) {
    for (int s = 0; s < pop; ++s) {
      for (int d = 0; d < n; ++d) samples[s][d] = std::clamp(mean[d] + sigma[d] * normal(rng), -1.0, 1.0);
      if (s == 0) samples[s] = f.best_x();  // elitism: the incumbent competes in every generation
      values[s] = f(samples[s]);
    }
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + elite, order.end(),
                      [&](int a, int b) { return values[a] > values[b]; });
    double widest = 0.0;
    for (int d = 0; d < n; ++d) {
      double m = 0.0, v = 0.0;
      for (int e = 0; e < elite; ++e) m += samples[order[e]][d];
      m /= elite;
      for (int e = 0; e < elite; ++e) v += (samples[order[e]][d] - m) * (samples[order[e]][d] - m);
      v = std::sqrt(v / elite);
      mean[d] = smoothing * m + (1.0 - smoothing) * mean[d];
      sigma[d] = smoothing * v + (1.0 - smoothing) * sigma[d];
      widest = std::max(widest, sigma[d]);
    }
    if (widest < 1e-3) break;
  }
}

template <class F>
void nlopt_stage(F& f, nlopt::algorithm algorithm, std::vector<double> x, int max_evaluations, double xtol,
                 std::uint64_t seed) {
  if (max_evaluations <= 0) return;
  const auto n = static_cast<unsigned>(x.size());
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, -1.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(max_evaluations);
  opt.set_xtol_abs(xtol);
  if (algorithm == nlopt::LN_BOBYQA) opt.set_initial_step(0.1);
  if (algorithm == nlopt::GN_CRS2_LM) nlopt::srand(seed);  // NLopt's generator is process-wide
  if (algorithm == nlopt::LD_LBFGS) opt.set_ftol_rel(1e-10);
  opt.set_max_objective(
      [](unsigned, const double* xs, double* grad, void* data) {
        auto& obj = *static_cast<F*>(data);
        std::vector<double> v(xs, xs + obj.dimension());
        try {
          if (grad != nullptr) return obj(v, std::span<double>(grad, v.size()));
          return obj(v);
        } catch (const BudgetExhausted&) {
          throw nlopt::forced_stop();
        }
      },
      &f);
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
  } catch (const std::runtime_error& e) {
    // NLopt's generic failure (L-BFGS's line search giving up on the planning table's window edges,
    // where the utility steps): the stage ends, its best point is kept. Anything else is an error.
    if (std::string_view(e.what()) != "nlopt failure") throw;
  }
}

}  // namespace

PiecewiseConstantPlanner::PiecewiseConstantPlanner(PiecewiseConstantOptions options)
    : options_(options), planning_tables_(options.planning_threshold) {
  options_.validate();
}

void PiecewiseConstantPlanner::reset() {
  motion_workspace_ = MotionWorkspace{};
  thread_workspaces_.clear();
  planning_tables_.clear();
  plans_made_ = 0;
}

PlanningWork PiecewiseConstantPlanner::work(const PlanningShape& shape) const {
  // Each plan spends its evaluations on rollouts over the horizon, a window per step on the
  // planning grid (cells planning_cell_factor² times larger); a drifting target's rollout also
  // spreads the mass it removed (about three times the work), and keeps the horizon's shared
  // predictions.
  const double evaluations = options_.budget.max_evaluations > 0
                                 ? options_.budget.max_evaluations
                                 : PiecewiseConstantOptions::kUnlimitedEvaluations;
  const double f = options_.planning_cell_factor;
  const double per_plan = evaluations * options_.horizon_steps() *
                          std::max(1.0, shape.window_cells / (f * f)) * (shape.moving ? 3.0 : 1.0);
  const double period = replan_period();
  PlanningWork w;
  if (shape.moving) w.beliefs = options_.horizon_steps();
  w.window_cells_per_scan = per_plan / period;
  if (options_.budget.max_seconds > 0.0) w.max_seconds_per_scan = options_.budget.max_seconds / period;
  return w;
}

int PiecewiseConstantPlanner::replan_period() const {
  return options_.replan_period > 0 ? options_.replan_period : options_.horizon_steps();
}

std::string PiecewiseConstantPlanner::name() const {
  return "piecewise_constant(" + std::to_string(options_.parameters) + "x" +
         std::to_string(options_.steps_per_parameter) +
         (options_.replan_period > 0 ? ", replan every " + std::to_string(options_.replan_period)
                                     : std::string()) +
         ")";
}

Plan PiecewiseConstantPlanner::plan(const PlanningProblem& full_problem) {
  const Belief planning_belief = options_.planning_cell_factor > 1
                                     ? full_problem.belief.coarsened(options_.planning_cell_factor)
                                     : Belief{};
  // The team as the rollouts see it: each sensor's planning table.
  std::vector<SearcherState> team;
  team.reserve(full_problem.team.size());
  for (const auto& given : full_problem.team)
    team.push_back({planning_tables_.of(given.detection), given.vehicle, given.pose, given.previous_plan,
                    given.launch_time, given.endurance, given.role, given.altitude});
  PlanningProblem problem{options_.planning_cell_factor > 1 ? planning_belief : full_problem.belief,
                          full_problem.motion,
                          team,
                          full_problem.dt,
                          full_problem.steps_remaining,
                          full_problem.stop};
  problem.time = full_problem.time;
  problem.separation = full_problem.separation;
  problem.no_fly = full_problem.no_fly;
  const int horizon = std::min(options_.horizon_steps(), std::max(1, problem.steps_remaining));
  // The plan's clock and the caller's stop request, read by every thread; the evaluation budget
  // is shared out below.
  const Termination done =
      Termination::on_request(problem.stop) || Termination::after_seconds(options_.budget.max_seconds);
  PlanObjective f(problem, options_, horizon, motion_workspace_, done);
  const int n = f.dimension();
  const int m = f.blocks();  // parameters of one searcher
  const auto& planned = f.planned();
  double u_max = 0.0;  // the largest of the planned searchers': the tolerance holds for each
  for (std::size_t s : planned) u_max = std::max(u_max, team[s].vehicle.max_turn_rate);
  const std::uint64_t plan_index = plans_made_++;

  // Per-step commands of every planned searcher → parameters, searcher after searcher.
  const auto parameters_of = [&](const std::vector<std::vector<double>>& commands) {
    std::vector<double> x;
    x.reserve(n);
    for (std::size_t s : planned) {
      const auto block =
          block_means(commands[s], options_.steps_per_parameter, m, team[s].vehicle.max_turn_rate);
      x.insert(x.end(), block.begin(), block.end());
    }
    return x;
  };
  // Seeds: the previous plan's remaining commands (receding horizon), the greedy commands (unless
  // warm-started and told not to), straight.
  std::vector<std::vector<double>> seeds;
  if (std::ranges::any_of(planned, [&](std::size_t s) { return !team[s].previous_plan.empty(); })) {
    std::vector<std::vector<double>> warm(team.size());
    for (std::size_t s : planned) {
      warm[s] = team[s].previous_plan;
      warm[s].resize(horizon, warm[s].empty() ? 0.0 : warm[s].back());
    }
    seeds.push_back(parameters_of(warm));
  }
  if (seeds.empty() || options_.greedy_seed_on_replan)
    seeds.push_back(parameters_of(greedy_commands(problem, horizon, motion_workspace_)));
  seeds.push_back(std::vector<double>(n, 0.0));
  // The orbit starts only where L-BFGS refines them: two more starts would take BOBYQA's budget
  // from the others (and lowered the paper's BOBYQA-planned results).
  if (f.has_gradient()) {
    const MassSpread spread = mass_spread(problem.belief);
    if (spread.radius > 0.0)
      for (double direction : {1.0, -1.0}) {
        std::vector<std::vector<double>> orbit(team.size());
        for (std::size_t s : planned)
          orbit[s] = orbit_commands(team[s], spread, spread.radius, direction, horizon, problem.dt);
        seeds.push_back(parameters_of(orbit));
      }
  }
  const int budget = options_.budget.max_evaluations > 0 ? options_.budget.max_evaluations
                                                         : PiecewiseConstantOptions::kUnlimitedEvaluations;
  const double xtol = options_.local_tolerance / u_max;
  // Coarse-to-fine continuation: each start is refined (LocalOptimizer) on the coarsest level (at
  // most 4 blocks), then on each finer level (about twice the blocks) from the level above, down to
  // the full `parameters`. The starts: every seed, then `restarts + 1` rounds of a global search on
  // the coarsest level (the first around the best seed, the others from random points). What the
  // seeds leave of the budget is split evenly over the starts in advance, each start draws from a
  // random stream of its own (seed, plan, start), and the best plan of all is kept (the earliest
  // start's on a tie): the starts are independent, and the plan is the same on any thread count.
  std::vector<int> levels{m};
  while (levels.back() > 4) levels.push_back((levels.back() + 1) / 2);
  std::reverse(levels.begin(), levels.end());
  const bool crs2 = options_.global == GlobalOptimizer::crs2;
  // Down the ladder of levels from `start` until g's budget for this start is spent.
  const auto refine = [&](PlanObjective& g, std::vector<double> start, int end) {
    // With the gradient, L-BFGS on the full parameters from the start: the coarse levels cost more
    // rollouts than they save, and their optima lead it to worse basins of the paper's problem.
    const std::size_t first = g.has_gradient() ? levels.size() - 1 : 0;
    for (std::size_t l = first; l < levels.size(); ++l) {
      const int share = (end - g.evaluations()) / static_cast<int>(levels.size() - l);
      CoarseView level(g, levels[l]);
      const auto y = level.coarsen(start);
      level(y);
      nlopt_stage(level, g.has_gradient() ? nlopt::LD_LBFGS : nlopt::LN_BOBYQA, y, share, xtol, 0);
      start = level.refine(level.best_x());
    }
  };
  const int rounds = options_.global == GlobalOptimizer::none ? 0 : options_.restarts + 1;
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int wanted = options_.threads > 0 ? options_.threads : hardware;
  // Tasks 0 … count − 1 on up to `threads` threads: f, and one objective more per extra thread
  // (made when first needed, sharing f's predictions). Which thread runs a task changes nothing in
  // it: each task's result depends on its index alone.
  std::vector<std::unique_ptr<PlanObjective>> helpers;
  const auto in_parallel = [&](int count, int threads, const std::function<void(PlanObjective&, int)>& task) {
    threads = std::min(threads, count);
    if (threads <= 1) {
      for (int i = 0; i < count; ++i) task(f, i);
      return;
    }
    if (thread_workspaces_.size() < static_cast<std::size_t>(threads - 1))
      thread_workspaces_.resize(static_cast<std::size_t>(threads - 1));
    while (helpers.size() < static_cast<std::size_t>(threads - 1))
      helpers.push_back(std::make_unique<PlanObjective>(problem, options_, horizon,
                                                        thread_workspaces_[helpers.size()], done, &f));
    std::atomic<int> next{0};
    const auto serve = [&](PlanObjective& g) {
      for (int i = next++; i < count; i = next++) task(g, i);
    };
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
    std::vector<std::thread> pool;
    for (int w = 1; w < threads; ++w)
      pool.emplace_back([&, w] {
        try {
          serve(*helpers[static_cast<std::size_t>(w - 1)]);
        } catch (...) {
          errors[static_cast<std::size_t>(w)] = std::current_exception();
          next = count;  // the others stop after their task
        }
      });
    try {
      serve(f);
    } catch (...) {
      errors[0] = std::current_exception();
      next = count;
    }
    for (auto& t : pool) t.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  };

  // The seed stage: the steady turns and the seeds, evaluated on every thread, then counted in the
  // order one thread would have made them (the steady turns, the seeds, the best steady turn
  // again): the same budget, the same best plan on ties.
  const std::vector<std::vector<double>> turns = steady_turns(n);
  const int seed_points = static_cast<int>(turns.size() + seeds.size());
  std::vector<double> values(static_cast<std::size_t>(seed_points));
  std::vector<char> evaluated(static_cast<std::size_t>(seed_points), 0);
  const auto point = [&](int i) -> const std::vector<double>& {
    const auto t = static_cast<std::size_t>(i);
    return t < turns.size() ? turns[t] : seeds[t - turns.size()];
  };
  // The starts: every seed (the best steady turn last), then the rounds of the global search. The
  // seed stage makes seed_points + 1 evaluations (the best steady turn's again) unless the budget
  // or the clock ends it, and then no start runs; the budget left is shared out evenly.
  const int seed_starts = static_cast<int>(seeds.size()) + 1;
  const int steady_start = seed_starts - 1, first_round = seed_starts;
  const int starts = budget > seed_points + 1 ? seed_starts + rounds : 0;
  const int per_start = starts > 0 ? (budget - seed_points - 1) / starts : 0;
  struct Outcome {
    double value = -std::numeric_limits<double>::infinity();
    std::vector<double> x;
    int evaluations = 0;
    bool exhausted = false;  // its share (or the plan's time) ran out before it converged
  };
  std::vector<Outcome> outcomes(per_start > 0 ? starts : 0);
  // What the seed stage counted (count_points below): its evaluations, its best point (the first
  // round's start, until the starts' outcomes are weighed after the last of them), the best steady
  // turn (a seed), and whether the budget or the clock ended it.
  int seed_evaluations = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  std::vector<double> best_x, steady_seed;
  bool stopped = false;  // out of time, or asked to stop, in the seed stage: the later starts do not run
  // Start `k` on objective g: seed k refined, or global round k − seed_starts then refined.
  const auto run_start = [&](PlanObjective& g, int k) {
    if (done.reached(0)) {  // stopped or out of time before this start began
      outcomes[static_cast<std::size_t>(k)].exhausted = true;
      return;
    }
    g.begin(per_start);
    try {
      if (k < seed_starts) {
        refine(g, k == steady_start ? steady_seed : seeds[k], per_start);
      } else {
        const int round = k - seed_starts;
        std::seed_seq stream{options_.seed, plan_index, static_cast<std::uint64_t>(k)};
        std::mt19937_64 rng(stream);
        std::uniform_real_distribution<double> uniform(-1.0, 1.0);
        CoarseView coarse(g, levels.front());
        std::vector<double> y(static_cast<std::size_t>(coarse.dimension()));
        if (round == 0) {
          y = coarse.coarsen(best_x);
        } else {
          for (double& v : y) v = uniform(rng);
        }
        coarse(y);
        const int global_budget = static_cast<int>(options_.global_share * (per_start - g.evaluations()));
        if (options_.global == GlobalOptimizer::cross_entropy)
          cross_entropy(coarse, coarse.best_x(), options_, global_budget, rng);
        else
          nlopt_stage(coarse, nlopt::GN_CRS2_LM, coarse.best_x(), global_budget, xtol,
                      options_.seed + plan_index + 1 + static_cast<std::uint64_t>(round));
        refine(g, coarse.refine(coarse.best_x()), per_start);
      }
    } catch (const BudgetExhausted&) {
    }
    outcomes[k] = {g.best_value(), g.best_x(), g.evaluations(), g.exhausted()};
  };
  // The plan's tasks, taken in this order by its threads: the random rounds of the global search
  // (the longest, independent of the seed stage), the seed stage's points, then the first round and
  // the seeds' refinements. The last point made counts them all (as f would, from the first); the
  // first round and the steady turn's refinement wait for that, the others need nothing of it.
  // CRS2's rounds share NLopt's generator: with it the starts run one at a time, after the points.
  const int points = std::min(seed_points, std::max(1, budget));  // no more than one thread would make
  struct Task {
    bool start;  // a start (outcomes[index]) or a point of the seed stage
    int index;
  };
  std::vector<Task> tasks, after;
  const int start_count = static_cast<int>(outcomes.size());
  std::vector<Task>& starts_list = crs2 ? after : tasks;
  for (int k = start_count - 1; k > first_round; --k) starts_list.push_back({true, k});
  for (int i = 0; i < points; ++i) tasks.push_back({false, i});
  if (start_count > first_round) starts_list.push_back({true, first_round});
  for (int k = std::min(steady_start, start_count - 1); k >= 0; --k) starts_list.push_back({true, k});
  // The points, in the order one thread makes them (the steady turns, the seeds, the best steady
  // turn again), against the budget: what f would count.
  const auto count_points = [&] {
    const auto out = [&] { return seed_evaluations >= budget || done.reached(seed_evaluations); };
    const auto count = [&](int i, const std::vector<double>& x) {
      if (evaluated[static_cast<std::size_t>(i)] == 0 || (!best_x.empty() && out())) return false;
      ++seed_evaluations;
      if (values[static_cast<std::size_t>(i)] > best_value) {
        best_value = values[static_cast<std::size_t>(i)];
        best_x = x;
      }
      return true;
    };
    const auto all = [&] {
      int steady = 0;
      for (int k = 0; k < static_cast<int>(turns.size()); ++k) {
        if (!count(k, turns[static_cast<std::size_t>(k)])) return false;
        if (values[static_cast<std::size_t>(k)] > values[static_cast<std::size_t>(steady)]) steady = k;
      }
      for (int j = 0; j < static_cast<int>(seeds.size()); ++j)
        if (!count(static_cast<int>(turns.size()) + j, seeds[static_cast<std::size_t>(j)])) return false;
      steady_seed = turns[static_cast<std::size_t>(steady)];
      return count(steady, steady_seed);
    };
    stopped = !all() || out();
  };
  std::atomic<int> points_left{points};
  // 0 while the points are being made, then kCounted, or kFailed when one of them threw.
  constexpr int kCounted = 1, kFailed = 2;
  std::atomic<int> seed_stage{0};
  in_parallel(static_cast<int>(tasks.size()), wanted, [&](PlanObjective& g, int t) {
    const Task task = tasks[static_cast<std::size_t>(t)];
    if (task.start) {
      if (task.index == first_round || task.index == steady_start) {
        seed_stage.wait(0, std::memory_order_acquire);  // the last points are being made
        if (seed_stage.load(std::memory_order_acquire) == kFailed || stopped) return;
      }
      run_start(g, task.index);
      return;
    }
    const int i = task.index;
    if (i == 0 || !done.reached(0)) {  // stopped or out of time: not made (the first always is)
      try {
        g.begin(std::numeric_limits<int>::max());
        values[static_cast<std::size_t>(i)] = g(point(i));
      } catch (...) {
        seed_stage.store(kFailed, std::memory_order_release);
        seed_stage.notify_all();
        throw;
      }
      evaluated[static_cast<std::size_t>(i)] = 1;
    }
    if (--points_left == 0) {
      count_points();
      seed_stage.store(kCounted, std::memory_order_release);
      seed_stage.notify_all();
    }
  });
  if (!stopped)
    for (const Task& task : after) run_start(f, task.index);
  int evaluations = seed_evaluations;
  bool exhausted = outcomes.empty() || stopped;
  for (const Outcome& o : outcomes) {
    evaluations += o.evaluations;
    exhausted = exhausted || o.exhausted;
    if (o.value > best_value) {
      best_value = o.value;
      best_x = o.x;
    }
  }

  Plan plan;
  plan.controls.resize(team.size());
  for (std::size_t s = 0; s < team.size(); ++s)
    if (team[s].role != SearcherRole::planned)
      for (int i = 0; i < horizon; ++i)
        plan.controls[s].push_back(team[s].assumed_command(static_cast<std::size_t>(i)));
  for (std::size_t q = 0; q < planned.size(); ++q) f.expand(best_x, q, plan.controls[planned[q]]);
  plan.utility = best_value;
  plan.evaluations = evaluations;
  plan.compute_seconds = done.elapsed();
  plan.status = exhausted ? PlanStatus::budget_exhausted : PlanStatus::converged;
  return plan;
}

}  // namespace castaway
