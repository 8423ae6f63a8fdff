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

//! The optimisation problem in normalised coordinates x ∈ [−1, 1]^n, u = x · u_max: the planned
//! searchers' parameters one after another (n = planned × blocks). The searchers whose plans are
//! known fly them in the rollouts; every flying searcher is kept apart from the others, a plan
//! that brings two closer than the separation losing its shortfall (in separations, summed over
//! the scans) from its utility.
class PlanObjective {
 public:
  PlanObjective(const PlanningProblem& problem, const PiecewiseConstantOptions& options, int horizon,
                MotionWorkspace& workspace)
      : problem_(problem),
        options_(options),
        horizon_(horizon),
        blocks_((horizon + options.steps_per_parameter - 1) / options.steps_per_parameter),
        done_(Termination::of(options.budget, problem.stop)),
        planned_(planned_of(problem)),
        engine_(problem.belief, problem.motion, rollout_team(problem), problem.time, problem.dt, horizon,
                workspace, options.planning_kernel_threshold),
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
  }

  [[nodiscard]] int dimension() const { return blocks_ * static_cast<int>(planned_.size()); }
  [[nodiscard]] int blocks() const { return blocks_; }
  [[nodiscard]] std::size_t planned_count() const { return planned_.size(); }
  [[nodiscard]] const std::vector<std::size_t>& planned() const { return planned_; }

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
  Termination done_;
  std::vector<std::size_t> planned_;
  std::vector<std::size_t> rolled_;  // the searchers the rollouts fly (planned and known)
  RolloutEngine engine_;
  std::vector<std::vector<double>> controls_;  // per searcher of the team
  std::vector<std::span<const double>> views_;
  std::vector<Pose> poses_;
  std::vector<bool> flying_;
  bool separate_ = false;
  std::vector<std::pair<std::size_t, NoFlyGuard>> guards_;  // of the planned searchers, with zones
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
    if (v > best_value_) {
      best_value_ = v;
      best_x_ = y;
    }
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
  PlanObjective& fine_;
  int blocks_;
  int searchers_;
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
  PlanObjective f(problem, options_, horizon, motion_workspace_);
  const int n = f.dimension();
  const int m = f.blocks();  // parameters of one searcher
  const auto& planned = f.planned();
  double u_max = 0.0;  // the largest of the planned searchers': the tolerance holds for each
  for (std::size_t s : planned) u_max = std::max(u_max, team[s].vehicle.max_turn_rate);
  std::mt19937_64 rng(options_.seed + 0x9E3779B97F4A7C15ULL * plans_made_++);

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
  // Seeds: the previous plan's remaining commands (receding horizon), the greedy commands, straight.
  std::vector<std::vector<double>> seeds;
  if (std::ranges::any_of(planned, [&](std::size_t s) { return !team[s].previous_plan.empty(); })) {
    std::vector<std::vector<double>> warm(team.size());
    for (std::size_t s : planned) {
      warm[s] = team[s].previous_plan;
      warm[s].resize(horizon, warm[s].empty() ? 0.0 : warm[s].back());
    }
    seeds.push_back(parameters_of(warm));
  }
  seeds.push_back(parameters_of(greedy_commands(problem, horizon, motion_workspace_)));
  seeds.push_back(std::vector<double>(n, 0.0));
  const int budget = options_.budget.max_evaluations > 0 ? options_.budget.max_evaluations
                                                         : PiecewiseConstantOptions::kUnlimitedEvaluations;
  const double xtol = options_.local_tolerance / u_max;
  // Coarse-to-fine continuation: each start is refined by BOBYQA on the coarsest level (at most 4
  // blocks), then on each finer level (about twice the blocks) from the level above, down to the
  // full `parameters`. The starts: every seed, then `restarts + 1` rounds of a global search on the
  // coarsest level (the first around the incumbent, the others from random points). The budget is
  // split evenly over the starts; the best plan of all is kept.
  std::vector<int> levels{m};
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
      std::vector<double> y(static_cast<std::size_t>(coarse.dimension()));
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
  plan.controls.resize(team.size());
  for (std::size_t s = 0; s < team.size(); ++s)
    if (team[s].role != SearcherRole::planned)
      for (int i = 0; i < horizon; ++i)
        plan.controls[s].push_back(team[s].assumed_command(static_cast<std::size_t>(i)));
  for (std::size_t q = 0; q < planned.size(); ++q) f.expand(f.best_x(), q, plan.controls[planned[q]]);
  plan.utility = f.best_value();
  plan.evaluations = f.evaluations();
  plan.compute_seconds = f.elapsed();
  plan.status = f.exhausted() ? PlanStatus::budget_exhausted : PlanStatus::converged;
  return plan;
}

}  // namespace castaway
