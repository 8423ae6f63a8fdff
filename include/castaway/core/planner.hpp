#pragma once
//! Planners: choose the turn-rate commands of the next steps, Eq. (12).

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/belief.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/objective.hpp"
#include "castaway/core/searcher.hpp"
#include "castaway/core/sensor.hpp"
#include "castaway/core/vehicle.hpp"

namespace castaway {

//! What a planner may spend on one plan. Zero means "no limit of this kind".
struct PlanningBudget {
  //! Limits of validate(): 10^9 rollouts or 10^6 s (11 days) for one plan are beyond any search's
  //! patience; every planner also bounds its own work when the budget says "no limit".
  static constexpr int kMaxEvaluations = 1'000'000'000;
  static constexpr double kMaxSeconds = 1e6;

  int max_evaluations = 0;   //!< rollouts of the objective
  double max_seconds = 0.0;  //!< wall-clock time
  void validate() const;
};

enum class PlanStatus {
  converged,         //!< the optimiser met its tolerance
  budget_exhausted,  //!< stopped by the evaluation or time budget; the best plan so far is kept
};

[[nodiscard]] std::string to_string(PlanStatus status);

struct Plan {
  //! One sequence of commands per searcher, in the team's order, one command per step [rad/s].
  std::vector<std::vector<double>> controls;
  double utility = 0.0;  //!< objective of the plan, relative to the current Q_k
  int evaluations = 0;   //!< objective rollouts spent
  double compute_seconds = 0.0;
  PlanStatus status = PlanStatus::converged;
};

//! What a planner may do with a searcher of the team.
enum class SearcherRole {
  planned,     //!< the planner chooses its commands
  known_plan,  //!< its commands are `previous_plan` (held past their end): its scans count, and it
               //!< is kept apart from; the planner returns them unchanged
  apart_only,  //!< only its position is known (its commands assumed `previous_plan`, else straight
               //!< on): it is kept apart from, its scans are not counted
};

//! What a planner knows of one searcher of the team.
struct SearcherState {
  const DetectionTable& detection;  //!< its sensor's likelihood, as the filter applies it
  const VehicleParameters& vehicle;
  Pose pose;  //!< where it is now
  //! Its commands of the previous plan not yet executed, for warm starts (may be empty); for a
  //! searcher not planned here, the commands it is assumed to fly.
  std::vector<double> previous_plan;
  double launch_time = 0.0;                                    //!< Searcher::launch_time [s]
  double endurance = std::numeric_limits<double>::infinity();  //!< Searcher::endurance [s]
  SearcherRole role = SearcherRole::planned;
  double altitude = Searcher::kDefaultAltitude;  //!< Searcher::altitude [m]: which no-fly zones apply
  //! Whether it flies the step from `time` to `time` + `dt` [s] (flies_during).
  [[nodiscard]] bool flies(double time, double dt) const {
    return flies_during(launch_time, endurance, time, dt);
  }
  //! Its assumed command at step `i` of a plan (0 = the next): previous_plan held past its end,
  //! straight on without one.
  [[nodiscard]] double assumed_command(std::size_t i) const {
    return previous_plan.empty() ? 0.0 : previous_plan[std::min(i, previous_plan.size() - 1)];
  }
};

//! Everything a planner may look at. Planners never own or modify the belief.
struct PlanningProblem {
  const Belief& belief;  //!< posterior after the latest scan
  const MotionModel& motion;
  std::span<const SearcherState> team;  //!< every searcher, in the team's order
  double dt = 1.0;                      //!< scan period [s]
  int steps_remaining = 0;              //!< scans left in the mission
  //! Set by the caller to ask for the best plan so far at once (an interrupted run); may be null.
  const std::atomic<bool>* stop = nullptr;
  //! `belief` predicted dt ahead (the motion's transition from `time`), when the caller already
  //! has it: planners then score on it instead of predicting again. May be null.
  const Belief* predicted = nullptr;
  double time = 0.0;  //!< of `belief`, from the start of the mission [s]
  //! Least distance to keep between two flying searchers at every scan [m]; 0: none.
  double separation = 0.0;
  //! The zones no searcher may enter (each where it applies at the searcher's altitude): planners
  //! choose only commands their NoFlyGuard admits where one is (the safe-orbit rule, area.hpp).
  std::span<const NoFlyZone> no_fly{};
  //! The guard of searcher `s` of the team among `no_fly` (empty without zones).
  [[nodiscard]] NoFlyGuard guard(std::size_t s) const {
    return no_fly.empty() ? NoFlyGuard{} : NoFlyGuard(no_fly, team[s].vehicle, team[s].altitude);
  }
  [[nodiscard]] bool stop_requested() const {
    return stop != nullptr && stop->load(std::memory_order_relaxed);
  }
  //! The one searcher of a team of one; throws std::invalid_argument naming `planner` otherwise.
  [[nodiscard]] const SearcherState& only_searcher(const std::string& planner) const;
};

//! A planning problem for a team of one that holds its searcher's state: for callers that ask a
//! planner by hand (the problem refers to the state, so this value neither copies nor moves).
struct SoloPlanningProblem {
  SearcherState state;
  PlanningProblem problem;
  SoloPlanningProblem(const Belief& belief, const MotionModel& motion, const DetectionTable& detection,
                      const VehicleParameters& vehicle, const Pose& pose, double dt, int steps_remaining,
                      std::vector<double> previous_plan = {})
      : state{detection, vehicle, pose, std::move(previous_plan)},
        problem{belief, motion, std::span(&state, 1), dt, steps_remaining} {}
  SoloPlanningProblem(const SoloPlanningProblem&) = delete;
  SoloPlanningProblem& operator=(const SoloPlanningProblem&) = delete;
  operator const PlanningProblem&() const { return problem; }  // NOLINT(google-explicit-constructor)
};

//! What a mission asks of its planner, for the checks made before it flies.
struct PlanningShape {
  double window_cells = 1.0;   //!< grid cells one sensor window covers
  bool moving = false;         //!< the target drifts (rollouts then also carry the removed mass)
  double max_turn_rate = 0.0;  //!< of the vehicle [rad/s]
};

//! A planner's own estimate of what it needs over a mission, in machine-independent units.
struct PlanningWork {
  double beliefs = 0.0;  //!< grid-sized beliefs it holds at once, besides the filter's
  //! Grid cells of sensor windows it scores per scan, on average (the cost of its rollouts).
  double window_cells_per_scan = 0.0;
  //! Its time budget per scan [s] (infinite when it has none): the rollouts stop there.
  double max_seconds_per_scan = std::numeric_limits<double>::infinity();
};

class Planner {
 public:
  virtual ~Planner() = default;
  [[nodiscard]] virtual Plan plan(const PlanningProblem& problem) = 0;
  //! Forgets every mission so far (caches, counters, progress along a pattern): the next plan is
  //! made as by a new planner of the same options. run_mission calls it before its first plan.
  virtual void reset() = 0;
  //! What it needs to plan a mission of this shape (no work at all by default).
  [[nodiscard]] virtual PlanningWork work(const PlanningShape& /*shape*/) const { return {}; }
  //! A new planner of the same options (as after reset()), for each searcher of a decentralised
  //! search to run its own; null when the planner cannot make one (the searchers then share it).
  [[nodiscard]] virtual std::unique_ptr<Planner> fresh() const { return nullptr; }
  //! Number of the plan's commands executed before the planner is asked again.
  [[nodiscard]] virtual int replan_period() const = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

//! The filter's tables truncated at one threshold for planning (DetectionTable::truncated), one per
//! sensor, made when a table is first asked for and kept until clear().
class PlanningTables {
 public:
  explicit PlanningTables(double threshold);
  //! The planning copy of `filter_table`.
  [[nodiscard]] const DetectionTable& of(const DetectionTable& filter_table);
  void clear();

 private:
  struct Entry {
    const DetectionTable* source;
    double window_radius, sweep_area, threshold;
    std::unique_ptr<DetectionTable> table;
  };
  double threshold_;
  std::vector<Entry> entries_;
};

//! How a team's one-step choice is made (GreedyOptions::team).
enum class TeamChoice {
  //! The joint choice: each searcher chooses in turn given the choices before it (sequential),
  //! then coordinate ascent re-chooses each searcher whose windows can overlap another's, given
  //! all the others, until no choice changes.
  joint,
  sequential,     //!< each chooses in turn given the choices before it, once
  uncoordinated,  //!< each chooses on the shared belief as if alone (a baseline)
};

[[nodiscard]] std::string to_string(TeamChoice choice);

//! One-step lookahead, Sect. 3.2: minimise q_{k+1} over the continuous turn rate by a coarse
//! scan followed by golden-section refinement around the best sample. When no candidate sees any
//! mass (less than kTransitMass of it), the searcher heads instead for the block of the belief,
//! about a sensor window wide, with the most mass per metre of flight among those it can still
//! reach: straight to the probability mass, not straight on.
struct GreedyOptions {
  //! Limits of validate(). 1001 samples space turn rates 1/500 of u_max apart, finer than any
  //! tolerance needs; a tolerance below 1e-9 rad/s turns the heading by less than a nanoradian a
  //! second, and one above 1 rad/s refines nothing.
  static constexpr int kMinCoarseSamples = 3;
  static constexpr int kMaxCoarseSamples = 1001;
  static constexpr double kMinTurnRateTolerance = 1e-9;  //!< [rad/s]
  static constexpr double kMaxTurnRateTolerance = 1.0;   //!< [rad/s]
  //! The golden section stops after this many steps whatever the tolerance: 100 steps shrink the
  //! bracket by 0.618^100 ≈ 1e-21, past the resolution of any turn rate in double (a tolerance
  //! below one ulp of u would otherwise never be met).
  static constexpr int kMaxRefinementSteps = 100;

  int coarse_samples = 9;             //!< evenly spaced turn rates in [−u_max, u_max] (odd keeps u = 0)
  double turn_rate_tolerance = 5e-3;  //!< refinement stops below this bracket width [rad/s]
  //! Candidates are scored neglecting the likelihood below this (the filter still uses its own,
  //! finer table). 0 = use the filter's table.
  double planning_threshold = 1e-4;
  PlanningBudget budget{};
  TeamChoice team = TeamChoice::joint;
  //! Share of the predicted mass below which a candidate "sees nothing" (the transit rule).
  static constexpr double kTransitMass = 1e-9;
  //! Most rounds of coordinate ascent in a joint choice (each refines a searcher's turn rate by at
  //! most half a coarse spacing).
  static constexpr int kMaxAscentRounds = 8;
  void validate() const;
};

class GreedyPlanner final : public Planner {
 public:
  explicit GreedyPlanner(GreedyOptions options = {});
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override;
  void reset() override;
  [[nodiscard]] PlanningWork work(const PlanningShape& shape) const override;
  [[nodiscard]] std::unique_ptr<Planner> fresh() const override {
    return std::make_unique<GreedyPlanner>(options_);
  }
  [[nodiscard]] int replan_period() const override { return 1; }
  [[nodiscard]] std::string name() const override;

 private:
  GreedyOptions options_;
  RolloutWorkspace workspace_;
  PlanningTables planning_tables_;
  Belief residual_;  //!< the prediction after the team's chosen scans (a team's choice)
};

enum class GlobalOptimizer {
  cross_entropy,  //!< seeded cross-entropy method (castaway's own, reproducible, thread-safe)
  crs2,           //!< NLopt's controlled random search with local mutation (GN_CRS2_LM)
  none,           //!< no global stage: BOBYQA refinement of the seeds only
};

[[nodiscard]] std::string to_string(GlobalOptimizer optimizer);

enum class LocalOptimizer {
  //! NLopt's LD_LBFGS on the rollout's adjoint gradient (rollout_gradient.hpp) where the rollout has
  //! one (a stationary target, no no-fly zones); BOBYQA elsewhere.
  gradient,
  bobyqa,  //!< NLopt's derivative-free LN_BOBYQA everywhere
};

[[nodiscard]] std::string to_string(LocalOptimizer optimizer);

//! Piecewise-constant control, Sect. 3.1: `parameters` turn rates each held `steps_per_parameter`
//! steps, maximising J_P or J_T (Eq. (11)) within the turn-rate limits (Eq. (12)).
//! The search: seeds (the previous plan's remainder, greedy's commands, straight, the best steady
//! turn) are each refined coarse-to-fine by BOBYQA (at most 4 blocks first, then doubling the
//! blocks up to `parameters`); then `restarts + 1` rounds of a global search on the coarsest
//! level (the first around the incumbent, the others from random starts) each followed by the
//! same refinement. The evaluation budget is split evenly over the starts, which run in parallel
//! (`threads`); the best plan is the best start's, the earliest on a tie. With `replan_period`
//! smaller than the horizon this is receding-horizon planning, warm-started from the previous
//! plan.
struct PiecewiseConstantOptions {
  //! Limits of validate(): the size of the optimisation (BOBYQA's model grows with the square of
  //! the parameters) and of the rollouts (a horizon of 10^6 steps is 11 days at 1 s).
  static constexpr int kMaxParameters = 200;
  static constexpr int kMaxStepsPerParameter = 100'000;
  static constexpr int kMaxHorizonSteps = 1'000'000;  //!< parameters × steps_per_parameter
  static constexpr int kMaxPopulation = 10'000;
  static constexpr int kMaxRestarts = 1000;
  static constexpr double kMinLocalTolerance = 1e-12;  //!< [rad/s]
  static constexpr double kMaxLocalTolerance = 1.0;    //!< [rad/s]
  //! The rollouts a plan spends when budget.max_evaluations is 0 ("no limit"): every stage of the
  //! search gets a share of a finite count, so a plan always ends.
  static constexpr int kUnlimitedEvaluations = 6000;

  int parameters = 12;
  int steps_per_parameter = 10;
  Objective objective = Objective::detection_probability;
  //! Steps executed before re-optimising; 0 executes the whole horizon (open loop).
  int replan_period = 0;
  GlobalOptimizer global = GlobalOptimizer::cross_entropy;
  int population = 60;            //!< candidates per cross-entropy generation
  double elite_fraction = 0.1;    //!< share of each generation that shapes the next
  double global_share = 0.5;      //!< share of each round's evaluations given to the global stage
  int restarts = 2;               //!< extra rounds of global search + refinement from random starts
  double local_tolerance = 1e-4;  //!< BOBYQA stops when a step changes u by less [rad/s]
  //! Whether a warm-started replan (receding horizon) also rolls greedy out over the horizon as a
  //! seed: false seeds it from the previous plan instead (the greedy rollout, a prediction and a
  //! greedy choice per step, costs as much as about 30 rollouts of a drifting target's plan).
  bool greedy_seed_on_replan = true;
  //! Rollouts neglect the likelihood below this (a smaller window than the filter's; the flown
  //! plan is still scored by the filter's full model). 0 = use the filter's table.
  double planning_threshold = 1e-3;
  //! Rollouts of a drifting target spread the mass their scans removed with the step kernel's
  //! weights at or above this (0 = the whole kernel, exact).
  double planning_kernel_threshold = 1e-4;
  //! Rollouts run on the belief summed into cells this many times larger (each side): cheaper by
  //! about its square, at the price of placing each coarse cell's mass at its centre. 1 = the
  //! filter's grid.
  int planning_cell_factor = 1;
  static constexpr int kMaxPlanningCellFactor = 16;
  std::uint64_t seed = 1;
  PlanningBudget budget{6000, 0.0};
  //! The refinement of every start (a rollout with its gradient counts as one evaluation).
  LocalOptimizer local = LocalOptimizer::gradient;
  //! Threads the starts are refined on, each with its own rollouts (0: one per core). Every start
  //! has its budget and random stream fixed in advance, so the plan is the same for any count. A
  //! planner made by fresh() (a decentralised search's searcher, already on a thread of its own)
  //! plans on one; the CRS2 global stage, whose generator is process-wide, always does.
  int threads = 0;
  static constexpr int kMaxThreads = 256;
  void validate() const;
  [[nodiscard]] int horizon_steps() const { return parameters * steps_per_parameter; }
};

class PiecewiseConstantPlanner final : public Planner {
 public:
  explicit PiecewiseConstantPlanner(PiecewiseConstantOptions options = {});
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override;
  void reset() override;
  [[nodiscard]] PlanningWork work(const PlanningShape& shape) const override;
  [[nodiscard]] int replan_period() const override;
  [[nodiscard]] std::unique_ptr<Planner> fresh() const override {
    PiecewiseConstantOptions one = options_;
    one.threads = 1;  // the mission runs the searchers' plans on its threads (MissionOptions.threads)
    return std::make_unique<PiecewiseConstantPlanner>(one);
  }
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] const PiecewiseConstantOptions& options() const { return options_; }

 private:
  PiecewiseConstantOptions options_;
  MotionWorkspace motion_workspace_;
  std::vector<MotionWorkspace> thread_workspaces_;  //!< of the threads beside the caller's
  PlanningTables planning_tables_;
  std::uint64_t plans_made_ = 0;
};

}  // namespace castaway
