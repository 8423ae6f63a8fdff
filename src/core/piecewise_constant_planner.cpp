#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numeric>
#include <random>

#include "castaway/core/planner.hpp"
#include "castaway/core/termination.hpp"

namespace castaway {
namespace {

struct BudgetExhausted {};

//! The optimisation problem in normalised coordinates x ∈ [−1, 1]^n, u = x · u_max.
class PlanObjective {
 public:
  PlanObjective(const PlanningProblem& problem, const PiecewiseConstantOptions& options, int horizon,
                MotionWorkspace& workspace)
      : problem_(problem),
        options_(options),
        horizon_(horizon),
        done_(Termination::of(options.budget, problem.stop)),
        engine_(problem.belief, problem.motion,
                {{&problem.team.front().detection, problem.team.front().vehicle.speed,
                  problem.team.front().pose}},
                problem.time, problem.dt, horizon, workspace, options.planning_kernel_threshold),
        controls_(horizon) {}

  [[nodiscard]] int dimension() const {
    return (horizon_ + options_.steps_per_parameter - 1) / options_.steps_per_parameter;
  }

  //! Expands the parameters into one command per step.
  void expand(const std::vector<double>& x, std::vector<double>& u) const {
    u.resize(horizon_);
    for (int i = 0; i < horizon_; ++i)
      u[i] = std::clamp(x[i / options_.steps_per_parameter], -1.0, 1.0) *
             problem_.team.front().vehicle.max_turn_rate;
  }

  //! Utility of x; throws BudgetExhausted once the budget is spent (the best so far is kept).
  double operator()(const std::vector<double>& x) {
    if (!best_x_.empty() && exhausted()) throw BudgetExhausted{};  // the first one is always granted
    expand(x, controls_);
    ++evaluations_;
    const double j = utility(options_.objective, engine_.evaluate(controls_));
    if (j > best_value_) {
      best_value_ = j;
      best_x_ = x;
    }
    return j;
  }

  [[nodiscard]] bool exhausted() const { return done_.reached(evaluations_); }
  [[nodiscard]] double elapsed() const { return done_.elapsed(); }
  [[nodiscard]] int evaluations() const { return evaluations_; }
  [[nodiscard]] double best_value() const { return best_value_; }
  [[nodiscard]] const std::vector<double>& best_x() const { return best_x_; }

 private:
  const PlanningProblem& problem_;
  const PiecewiseConstantOptions& options_;
  int horizon_;
  Termination done_;
  RolloutEngine engine_;
  std::vector<double> controls_;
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

//! Greedy commands over the horizon, flown on a private copy of the belief: a seed that makes the
//! optimised plan at least as good as greedy whenever greedy is the better local optimum.
std::vector<double> greedy_commands(const PlanningProblem& problem, int horizon, MotionWorkspace& workspace) {
  const SearcherState& me = problem.team.front();
  GreedyPlanner greedy;
  Belief belief = problem.belief;
  Belief predicted;
  Pose pose = me.pose;
  std::vector<double> u;
  u.reserve(horizon);
  for (int i = 0; i < horizon; ++i) {
    if (problem.stop_requested()) {  // keep the seed's length; hold the last command
      u.resize(horizon, u.empty() ? 0.0 : u.back());
      break;
    }
    const SearcherState now{me.detection, me.vehicle, pose, {}};
    PlanningProblem step{belief, problem.motion, std::span(&now, 1), problem.dt, horizon - i};
    step.time = problem.time + i * problem.dt;
    if (!problem.motion.is_stationary()) {
      // One prediction, made with the planner's workspace, for greedy's choice and the next step.
      predicted = belief;
      workspace.predict(problem.motion, predicted, step.time, problem.dt);
      step.predicted = &predicted;
    }
    const double cmd = greedy.plan(step).controls.front().front();
    u.push_back(cmd);
    pose = advance(pose, cmd, me.vehicle.speed, problem.dt);
    if (!problem.motion.is_stationary()) std::swap(belief, predicted);
    me.detection.apply_no_detection(belief.grid(), belief.cell_mass(), pose.x, pose.y);
  }
  return u;
}

//! The best steady turn (an orbit of radius V/u) among evenly spaced turn rates: circling the mass
//! is often the right basin for a long horizon, as rushing to the mode (greedy) is for a short one.
std::vector<double> best_steady_turn(PlanObjective& f) {
  constexpr int kTurns = 24;
  double best = -std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  for (int k = 0; k <= kTurns; ++k) {
    std::vector<double> x(f.dimension(), -1.0 + 2.0 * k / kTurns);
    const double v = f(x);
    if (v > best) {
      best = v;
      best_x = x;
    }
  }
  return best_x;
}

//! The objective seen through fewer, longer blocks: coarse parameter c drives the fine parameters
//! [c·n/d, (c+1)·n/d). Coarse-to-fine continuation lets the global search work in a few
//! dimensions and hands its answer to the finer levels as a starting point.
class CoarseView {
 public:
  CoarseView(PlanObjective& fine, int dimension) : fine_(fine), dimension_(dimension) {}
  [[nodiscard]] int dimension() const { return dimension_; }
  [[nodiscard]] std::vector<double> refine(const std::vector<double>& y) const {
    const int n = fine_.dimension();
    std::vector<double> x(n);
    for (int p = 0; p < n; ++p) x[p] = y[static_cast<std::size_t>(p) * dimension_ / n];
    return x;
  }
  double operator()(const std::vector<double>& y) {
    const double v = fine_(refine(y));
    if (v > best_value_) {
      best_value_ = v;
      best_x_ = y;
    }
    return v;
  }
  //! Fine parameters averaged onto the coarse blocks.
  [[nodiscard]] std::vector<double> coarsen(const std::vector<double>& x) const {
    const int n = fine_.dimension();
    std::vector<double> y(dimension_, 0.0), count(dimension_, 0.0);
    for (int p = 0; p < n; ++p) {
      const std::size_t c = static_cast<std::size_t>(p) * dimension_ / n;
      y[c] += x[p];
      count[c] += 1.0;
    }
    for (int c = 0; c < dimension_; ++c) y[c] /= count[c];
    return y;
  }
  [[nodiscard]] int evaluations() const { return fine_.evaluations(); }
  [[nodiscard]] const std::vector<double>& best_x() const { return best_x_; }

 private:
  PlanObjective& fine_;
  int dimension_;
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
  opt.set_max_objective(
      [](unsigned, const double* xs, double*, void* data) {
        auto& obj = *static_cast<F*>(data);
        std::vector<double> v(xs, xs + obj.dimension());
        try {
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
  }
}

}  // namespace

PiecewiseConstantPlanner::PiecewiseConstantPlanner(PiecewiseConstantOptions options)
    : options_(options), planning_tables_(options.planning_threshold) {
  options_.validate();
}

void PiecewiseConstantPlanner::reset() {
  motion_workspace_ = MotionWorkspace{};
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
  const SearcherState& given = full_problem.only_searcher(name());
  const Belief planning_belief = options_.planning_cell_factor > 1
                                     ? full_problem.belief.coarsened(options_.planning_cell_factor)
                                     : Belief{};
  const SearcherState planned{planning_tables_.of(given.detection), given.vehicle, given.pose,
                              given.previous_plan};
  PlanningProblem problem{options_.planning_cell_factor > 1 ? planning_belief : full_problem.belief,
                          full_problem.motion,
                          std::span(&planned, 1),
                          full_problem.dt,
                          full_problem.steps_remaining,
                          full_problem.stop};
  problem.time = full_problem.time;
  const SearcherState& me = problem.team.front();
  const int horizon = std::min(options_.horizon_steps(), std::max(1, problem.steps_remaining));
  PlanObjective f(problem, options_, horizon, motion_workspace_);
  const int n = f.dimension();
  const double u_max = me.vehicle.max_turn_rate;
  std::mt19937_64 rng(options_.seed + 0x9E3779B97F4A7C15ULL * plans_made_++);

  // Seeds: the previous plan's remaining commands (receding horizon), the greedy commands, straight.
  std::vector<std::vector<double>> seeds;
  if (!me.previous_plan.empty()) {
    std::vector<double> warm = me.previous_plan;
    warm.resize(horizon, warm.back());
    seeds.push_back(block_means(warm, options_.steps_per_parameter, n, u_max));
  }
  seeds.push_back(block_means(greedy_commands(problem, horizon, motion_workspace_),
                              options_.steps_per_parameter, n, u_max));
  seeds.push_back(std::vector<double>(n, 0.0));
  const int budget = options_.budget.max_evaluations > 0 ? options_.budget.max_evaluations
                                                         : PiecewiseConstantOptions::kUnlimitedEvaluations;
  const double xtol = options_.local_tolerance / u_max;
  // Coarse-to-fine continuation: each start is refined by BOBYQA on the coarsest level (at most 4
  // blocks), then on each finer level (about twice the blocks) from the level above, down to the
  // full `parameters`. The starts: every seed, then `restarts + 1` rounds of a global search on the
  // coarsest level (the first around the incumbent, the others from random points). The budget is
  // split evenly over the starts; the best plan of all is kept.
  std::vector<int> levels{n};
  while (levels.back() > 4) levels.push_back((levels.back() + 1) / 2);
  std::reverse(levels.begin(), levels.end());
  // BOBYQA down the ladder of levels from `start` until evaluation `end`.
  auto refine = [&](std::vector<double> start, int end) {
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const int share = (end - f.evaluations()) / static_cast<int>(levels.size() - l);
      CoarseView level(f, levels[l]);
      const auto y = level.coarsen(start);
      level(y);
      nlopt_stage(level, nlopt::LN_BOBYQA, y, share, xtol, 0);
      start = level.refine(level.best_x());
    }
  };
  const int rounds = options_.global == GlobalOptimizer::none ? 0 : options_.restarts + 1;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  try {
    seeds.push_back(best_steady_turn(f));
    const int starts = static_cast<int>(seeds.size()) + rounds;
    for (const auto& s : seeds) f(s);
    // Every seed is refined on its own: the basins of the seeds differ (rushing to the mode,
    // circling it) and the coarse levels alone do not always rank them as the fine level does.
    for (std::size_t k = 0; k < seeds.size(); ++k)
      refine(seeds[k], f.evaluations() + (budget - f.evaluations()) / (starts - static_cast<int>(k)));
    for (int round = 0; round < rounds; ++round) {
      const int round_end = f.evaluations() + (budget - f.evaluations()) / (rounds - round);
      CoarseView coarse(f, levels.front());
      std::vector<double> y(levels.front());
      if (round == 0) {
        y = coarse.coarsen(f.best_x());
      } else {
        for (double& v : y) v = uniform(rng);
      }
      coarse(y);
      const int global_budget = static_cast<int>(options_.global_share * (round_end - f.evaluations()));
      if (options_.global == GlobalOptimizer::cross_entropy)
        cross_entropy(coarse, coarse.best_x(), options_, global_budget, rng);
      else
        nlopt_stage(coarse, nlopt::GN_CRS2_LM, coarse.best_x(), global_budget, xtol,
                    options_.seed + plans_made_);
      refine(coarse.refine(coarse.best_x()), round_end);
    }
  } catch (const BudgetExhausted&) {
  }

  Plan plan;
  plan.controls.resize(1);
  f.expand(f.best_x(), plan.controls.front());
  plan.utility = f.best_value();
  plan.evaluations = f.evaluations();
  plan.compute_seconds = f.elapsed();
  plan.status = f.exhausted() ? PlanStatus::budget_exhausted : PlanStatus::converged;
  return plan;
}

}  // namespace castaway
