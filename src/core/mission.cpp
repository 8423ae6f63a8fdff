#include "castaway/core/mission.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>

#include "checks.hpp"
#include "separation.hpp"
#include "team_beliefs.hpp"

namespace castaway {

void MissionOptions::validate() const {
  detail::require_in(duration, "MissionOptions.duration", 0.0, false, kMaxDuration, true, "s");
  detail::require_in(dt, "MissionOptions.dt", 0.0, false, kMaxDt, true, "s");
  // The count in double first: a ratio beyond an int's range must be refused, not wrapped around.
  const double count = std::round(duration / dt);
  if (!(count >= 1.0 && count <= kMaxScans))
    throw ParameterError("MissionOptions.duration", "must give between 1 and " + std::to_string(kMaxScans) +
                                                        " scans of dt = " + detail::format_value(dt) +
                                                        " s (got " + detail::format_value(duration) + " s, " +
                                                        detail::format_count(count) + " scans)");
  if (snapshot_times.size() > kMaxSnapshots)
    throw ParameterError("MissionOptions.snapshot_times", "must hold at most " +
                                                              std::to_string(kMaxSnapshots) + " times (got " +
                                                              std::to_string(snapshot_times.size()) + ")");
  for (double t : snapshot_times)
    if (!(t > 0.0) || !(t <= duration))
      throw ParameterError("MissionOptions.snapshot_times", "each must lie in (0, duration]");
  detail::require_integer_in(threads, "MissionOptions.threads", 0, kMaxThreads);
  filter.validate();
}

int MissionOptions::scans() const {
  validate();
  return static_cast<int>(std::round(duration / dt));
}

long long scan_at_or_before(double time, double dt) {
  const double k = std::floor(time / dt + 1e-9);
  return k < 0.0 ? -1 : k > 1e18 ? static_cast<long long>(1e18) : static_cast<long long>(k);
}

double MissionResult::cumulative_pod_at(double time) const {
  double p = 0.0;
  for (const auto& s : steps) {
    if (s.time > time + 1e-9) break;
    p = s.cumulative_pod;
  }
  return p;
}

double Track::detected_total() const {
  double sum = 0.0;
  for (double d : detected) sum += d;
  return sum;
}

double least_separation(std::span<const Pose> poses, const std::vector<bool>& flying) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < poses.size(); ++a)
    for (std::size_t b = a + 1; b < poses.size(); ++b)
      if (flying[a] && flying[b])
        least = std::min(least, std::hypot(poses[a].x - poses[b].x, poses[a].y - poses[b].y));
  return least;
}

void SearchProblem::validate() const {
  options.validate();
  if (!motion) throw ParameterError("SearchProblem.motion", "a search problem needs a motion model");
  if (prior.grid().cell_count() == 0 || prior.cell_mass().size() != prior.grid().cell_count())
    throw ParameterError("SearchProblem.prior", "a search problem needs a prior belief on a grid with cells");
  if (searchers.empty())
    throw ParameterError("SearchProblem.searchers", "a search needs at least one searcher");
  for (const auto& s : searchers) {
    s.validate();
    if (!(s.launch_time < options.duration))
      throw ParameterError("Searcher.launch_time",
                           "must be before the mission's end, " + detail::format_value(options.duration) +
                               " s (got " + detail::format_value(s.launch_time) + " s for " + s.name + ")");
  }
  for (std::size_t a = 0; a < searchers.size(); ++a)
    for (std::size_t b = a + 1; b < searchers.size(); ++b)
      if (searchers[a].name == searchers[b].name)
        throw ParameterError("Searcher.name", "must differ between the searchers of a team (got '" +
                                                  searchers[a].name + "' twice)");
  detail::require_in(separation, "SearchProblem.separation", 0.0, true, kMaxSeparation, true, "m");
  detail::require_in(prior_age, "SearchProblem.prior_age", 0.0, true, kMaxPriorAge, true, "s");
  // The window ends by the search's start.
  detail::require_in(distress_window, "SearchProblem.distress_window", 0.0, true, prior_age, true, "s");
  // The searchers flying from the start must already keep the separation: no planner can undo a
  // start that breaks it.
  std::vector<Pose> starts;
  std::vector<bool> flying;
  for (const auto& s : searchers) {
    starts.push_back(s.start);
    flying.push_back(s.flies(0.0, options.dt));
  }
  if (const double closest = least_separation(starts, flying); separation > 0.0 && closest < separation)
    throw ParameterError("SearchProblem.separation",
                         "the searchers flying from the start must be at least the separation, " +
                             detail::format_value(separation) + " m, apart (the closest pair is " +
                             detail::format_value(closest) +
                             " m apart): move a start or set separation to 0");
  for (const NoFlyZone& zone : no_fly) zone.validate();
  // No planner can leave a zone it starts in.
  for (const auto& s : searchers)
    if (const NoFlyZone* zone = zone_containing(no_fly, s.altitude, {s.start.x, s.start.y}))
      throw ParameterError("Searcher.start", "searcher '" + s.name + "' starts inside no-fly zone '" +
                                                 zone->name + "' (at x " + detail::format_value(s.start.x) +
                                                 " m, y " + detail::format_value(s.start.y) +
                                                 " m, altitude " + detail::format_value(s.altitude) + " m)");
  if (!(prior_on_land >= 0.0 && prior_on_land < 1.0))
    throw ParameterError("SearchProblem.prior_on_land",
                         "must be in [0, 1) (got " + detail::format_value(prior_on_land) + ")");
}

std::string to_string(PlanKnowledge knowledge) {
  switch (knowledge) {
    case PlanKnowledge::joint:
      return "joint";
    case PlanKnowledge::last_received:
      return "last_received";
    case PlanKnowledge::none:
      return "none";
  }
  return "unknown";
}

void Communication::validate() const {
  if (!(range > 0.0)) throw ParameterError("Communication.range", "must be > 0 m (infinite: no limit)");
  detail::require_in(loss, "Communication.loss", 0.0, true, 1.0, true);
  detail::require_integer_in(latency, "Communication.latency", 0, kMaxLatency);
}

namespace {

//! The commands of `plan` from `next` on.
std::vector<double> remainder(const std::vector<double>& plan, std::size_t next) {
  return {plan.begin() + static_cast<std::ptrdiff_t>(std::min(next, plan.size())), plan.end()};
}

//! A few threads kept for a mission, each step's work for the searchers shared out among them and
//! the caller's thread: for_each(count, f) calls f(i) for i in [0, count), index i on thread
//! i mod threads, and returns when all are done, rethrowing the first exception any call threw.
class Workers {
 public:
  explicit Workers(int threads) : threads_(static_cast<std::size_t>(std::max(1, threads))) {
    for (std::size_t w = 1; w < threads_; ++w) pool_.emplace_back([this, w] { serve(w); });
  }
  ~Workers() {
    {
      std::lock_guard lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    for (auto& t : pool_) t.join();
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  void for_each(std::size_t count, const std::function<void(std::size_t)>& f) {
    if (threads_ == 1 || count <= 1) {
      for (std::size_t i = 0; i < count; ++i) f(i);
      return;
    }
    errors_.assign(count, nullptr);
    {
      std::lock_guard lock(mutex_);
      job_ = &f;
      count_ = count;
      busy_ = pool_.size();
      ++generation_;
    }
    wake_.notify_all();
    share(0);
    {
      std::unique_lock lock(mutex_);
      done_.wait(lock, [this] { return busy_ == 0; });
      job_ = nullptr;
    }
    for (const auto& e : errors_)
      if (e) std::rethrow_exception(e);
  }

 private:
  void share(std::size_t first) {
    for (std::size_t i = first; i < count_; i += threads_) {
      try {
        (*job_)(i);
      } catch (...) {
        errors_[i] = std::current_exception();
      }
    }
  }
  void serve(std::size_t w) {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return quit_ || generation_ != seen; });
        if (quit_) return;
        seen = generation_;
      }
      share(w);
      {
        std::lock_guard lock(mutex_);
        --busy_;
      }
      done_.notify_one();
    }
  }

  std::size_t threads_;
  std::vector<std::thread> pool_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t count_ = 0, busy_ = 0;
  std::uint64_t generation_ = 0;
  bool quit_ = false;
  std::vector<std::exception_ptr> errors_;
};

//! Whether links lose nothing and delay nothing.
bool perfect_links(const Communication& c) {
  return c.loss == 0.0 && c.latency == 0 && !std::isfinite(c.range) && c.positions_known &&
         c.plans == PlanKnowledge::joint;
}

//! Checks a plan for `n` searchers: one sequence each, none empty, all of one length.
void check_plan(const Plan& p, std::size_t n, const Planner& planner) {
  if (p.controls.size() != n)
    throw std::logic_error("planner " + planner.name() + " returned " + std::to_string(p.controls.size()) +
                           " control sequences for " + std::to_string(n) + " searchers");
  for (const auto& c : p.controls) {
    if (c.size() != p.controls.front().size() || c.empty())
      throw std::logic_error("planner " + planner.name() + " returned an empty plan");
    for (const double u : c)
      if (!std::isfinite(u))
        throw std::logic_error("planner " + planner.name() + " returned a turn rate that is not finite (" +
                               std::to_string(u) + ")");
  }
}

//! A result with one track per searcher, each at its start, and the grid's first origin.
MissionResult start_result(const SearchProblem& problem, const Belief& belief, int total_steps) {
  MissionResult result;
  result.prior_on_land = problem.prior_on_land;
  result.steps.reserve(total_steps);
  for (const auto& s : problem.searchers) {
    Track& track = result.tracks.emplace_back();
    track.searcher = s.name;
    track.poses.reserve(total_steps + 1);
    track.turn_rates.reserve(total_steps);
    track.scanned.reserve(total_steps);
    track.detected.reserve(total_steps);
    track.poses.push_back(s.start);
  }
  result.grid_origins.reserve(total_steps + 1);
  result.grid_origins.push_back({belief.grid().x_min, belief.grid().y_min});
  return result;
}

//! Each searcher's detection table, in the team's order (the filter's sensors).
std::vector<std::shared_ptr<const DetectionTable>> sensors_of(const SearchProblem& problem) {
  std::vector<std::shared_ptr<const DetectionTable>> sensors;
  for (const auto& s : problem.searchers) sensors.push_back(s.detection);
  return sensors;
}

//! What a planner knows of searcher `s` of the team: where it is, the commands it holds (its own
//! plan's remainder, or those it is assumed to fly) and what the planner may do with it.
SearcherState searcher_state(const SearchProblem& problem, std::size_t s, const Pose& pose,
                             std::vector<double> commands, SearcherRole role) {
  const Searcher& searcher = problem.searchers[s];
  return SearcherState{*searcher.detection,  searcher.vehicle,   pose, std::move(commands),
                       searcher.launch_time, searcher.endurance, role, searcher.altitude};
}

//! The no-fly guard of each searcher (empty ones without zones).
std::vector<NoFlyGuard> guards_of(const SearchProblem& problem) {
  std::vector<NoFlyGuard> guards;
  for (const auto& s : problem.searchers)
    guards.push_back(problem.no_fly.empty() ? NoFlyGuard{}
                                            : NoFlyGuard(problem.no_fly, s.vehicle, s.altitude));
  return guards;
}

//! `u` [rad/s] as flown from `pose`: the no-fly rule has the last word on every command, whatever
//! the planner chose (its corrections counted in `result`).
double clear_of_zones(const NoFlyGuard& guard, const Pose& pose, double u, double dt, MissionResult& result) {
  if (guard.empty()) return u;
  const NoFlyGuard::Command c = guard.keep_clear(pose, u, dt);
  if (c.u != u) ++result.no_fly_corrections;
  if (c.trapped) ++result.no_fly_trapped;
  return c.u;
}

//! Records step k after its scans: the filter's record, each scan's share of p_k, the poses, the
//! separation, the grid's origin and, at a snapshot time, the belief.
void record_step(MissionResult& result, const StepRecord& record, std::span<const Scan> scans,
                 std::span<const double> shares, std::span<const Pose> poses, const std::vector<bool>& flying,
                 const SearchFilter& filter, std::span<const long long> snapshot_steps, int k, double dt) {
  result.steps.push_back(record);
  for (Track& track : result.tracks) track.detected.push_back(0.0);
  for (std::size_t i = 0; i < scans.size(); ++i)
    result.tracks[static_cast<std::size_t>(scans[i].searcher)].detected.back() = shares[i];
  for (std::size_t s = 0; s < poses.size(); ++s) result.tracks[s].poses.push_back(poses[s]);
  result.least_separation = std::min(result.least_separation, least_separation(poses, flying));
  result.grid_origins.push_back({filter.belief().grid().x_min, filter.belief().grid().y_min});
  if (std::find(snapshot_steps.begin(), snapshot_steps.end(), k) != snapshot_steps.end())
    result.snapshots.push_back({k * dt, k, filter.normalized_belief()});
}

//! The mission's closing figures: each layer's share of the last belief, the MTTD, the wall time.
void finish_result(MissionResult& result, const SearchFilter& filter, double dt, double wall_seconds) {
  if (const Belief& last = filter.belief(); last.layer_count() > 1 && last.grid_mass() > 0.0) {
    for (int l = 0; l < last.layer_count(); ++l) {
      const std::vector<double> m = last.layer_mass(l);
      result.final_layer_shares.push_back(std::accumulate(m.begin(), m.end(), 0.0) / last.grid_mass());
    }
  }
  result.mttd = mean_time_to_detection(result.steps, dt);
  result.wall_seconds = wall_seconds;
}

std::vector<long long> snapshot_steps_of(const MissionOptions& options) {
  std::vector<long long> steps;
  for (double t : options.snapshot_times) steps.push_back(scan_at_or_before(t, options.dt));
  return steps;
}

}  // namespace

std::vector<std::array<double, 2>> prior_age_steps(double prior_age, double dt) {
  std::vector<std::array<double, 2>> steps;
  const double whole = std::floor(prior_age / dt);
  // A remainder within rounding of a whole step is no step.
  const double rest = prior_age - whole * dt;
  for (double k = whole; k > 0.0; --k) steps.push_back({-prior_age + (whole - k) * dt, dt});
  if (rest > 1e-9 * dt) steps.push_back({-rest, rest});
  return steps;
}

namespace {

//! `belief` predicted over `steps` (in order, those of length dt first): a uniform model's whole
//! steps in one convolution with their composed kernel, an age of hours costing one FFT instead of
//! one convolution a second. The same prediction but for mass that crosses the grid's edge and
//! comes back, which this keeps and step by step would lose.
void predict_over(const SearchProblem& problem, MotionWorkspace& workspace, Belief& belief,
                  std::vector<std::array<double, 2>> steps) {
  const std::size_t whole = static_cast<std::size_t>(
      std::count_if(steps.begin(), steps.end(), [&](const auto& s) { return s[1] == problem.options.dt; }));
  if (problem.motion->is_uniform() && whole >= 2) {
    const Transition& one =
        workspace.transition(*problem.motion, belief.grid(), steps.front()[0], problem.options.dt);
    if (const DisplacementKernel* kernel = one.uniform_kernel()) {
      // Each product cropped at kKernelTruncation; a kernel beyond kMaxCells goes step by step.
      std::optional<DisplacementKernel> all;
      try {
        all = repeated(*kernel, static_cast<int>(whole), kKernelTruncation);
      } catch (const std::invalid_argument&) {
      }
      if (all) {
        const double n = static_cast<double>(whole);
        belief.shift_frame(n * one.frame_shift[0], n * one.frame_shift[1]);
        workspace.convolver().apply(belief, *all);
        steps.erase(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(whole));
      }
    }
  }
  for (const auto& [t, step] : steps) workspace.predict(*problem.motion, belief, t, step);
}

}  // namespace

Belief aged_prior(const SearchProblem& problem) {
  if (problem.motion->is_stationary()) return problem.prior;
  MotionWorkspace workspace;
  auto steps = prior_age_steps(problem.prior_age, problem.options.dt);
  const double window = problem.distress_window;
  if (!(window > 0.0) || steps.empty()) {
    Belief belief = problem.prior;
    predict_over(problem, workspace, belief, std::move(steps));
    return belief;
  }
  // The undrifted prior enters the drifting belief at a uniform rate over the window, each step's
  // share before the step's prediction; the prior's outside mass is off the grid either way.
  const Belief& prior = problem.prior;
  Belief drifting(prior.grid(), std::vector<double>(prior.grid().cell_count(), 0.0), prior.outside_mass());
  const std::vector<double> shares = problem.motion->new_object_shares();
  const double end = -problem.prior_age + window;  // on the mission clock [s]
  const double eps = 1e-9 * problem.options.dt;
  double entered = 0.0;  // share of the prior in the drifting belief
  std::vector<double> mass(prior.cell_mass().size());
  std::size_t k = 0;
  for (; k < steps.size() && steps[k][0] < end - eps; ++k) {
    const auto [t, step] = steps[k];
    // The last step within the window takes what is left: the shares sum to one exactly.
    const bool last = t + step >= end - eps;
    const double share = last ? 1.0 - entered : (std::min(t + step, end) - t) / window;
    entered += share;
    for (std::size_t c = 0; c < mass.size(); ++c) mass[c] = share * prior.cell_mass()[c];
    drifting.add_new_mass(prior.grid(), mass, shares);
    workspace.predict(*problem.motion, drifting, t, step);
  }
  steps.erase(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(k));
  predict_over(problem, workspace, drifting, std::move(steps));
  return drifting;
}

namespace {

//! A centralised search: one belief, on which the planner plans for the whole team.
MissionResult fly_centralised(const SearchProblem& problem, Planner& planner) {
  const MissionOptions& options = problem.options;
  Mission mission(problem);
  planner.reset();
  while (!mission.done()) {
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) break;
    if (mission.needs_plan(planner)) (void)mission.plan(planner);
    mission.advance();
    mission.predict();
    const StepRecord& record = mission.observe();
    if (options.progress)
      options.progress(
          {record.step, mission.total_steps(), record.cumulative_pod, mission.result().wall_seconds});
  }
  return mission.finish();
}

}  // namespace

MissionResult run_mission(const SearchProblem& problem, Planner& planner) {
  using clock = std::chrono::steady_clock;
  if (!problem.communication) return fly_centralised(problem, planner);  // Mission validates it
  problem.validate();
  // A decentralised search: each searcher runs its own filter on its own scans and those it
  // receives, and plans on that belief.
  const MissionOptions& options = problem.options;
  const auto& team = problem.searchers;
  const std::size_t n = team.size();
  const auto started = clock::now();
  const int total_steps = options.scans();
  const std::vector<std::shared_ptr<const DetectionTable>> sensors = sensors_of(problem);
  const Belief start = aged_prior(problem);
  SearchFilter filter(start, problem.motion, sensors, options.filter);
  detail::TeamBeliefs own(start, problem.motion, sensors, *problem.communication, options.filter);
  planner.reset();
  // Each searcher runs its own planner (or, for one that cannot be copied, shares this one), and
  // keeps its own last plan for the team.
  // With imperfect links the searchers' plans of the team may disagree: each also keeps apart
  // from the others as it sees them fly (each holding its last turn rate), turning as little as it
  // must from its own plan. Perfect links need no such check: every plan is the same.
  const bool check_apart = problem.separation > 0.0 && problem.communication->positions_known &&
                           !perfect_links(*problem.communication);
  double slowest_turn_rate = std::numeric_limits<double>::infinity();
  for (const auto& s : team) slowest_turn_rate = std::min(slowest_turn_rate, s.vehicle.max_turn_rate);
  const int apart_horizon = detail::separation_horizon(slowest_turn_rate, options.dt);
  std::vector<detail::Other> seen;  // the others as a searcher sees them fly
  const std::vector<NoFlyGuard> guards = guards_of(problem);
  std::vector<std::unique_ptr<Planner>> own_planners(n);
  for (auto& p : own_planners) p = planner.fresh();
  // NLopt's CRS2 draws from a process-wide generator: its plans must not run concurrently.
  const auto* piecewise = dynamic_cast<const PiecewiseConstantPlanner*>(&planner);
  const bool concurrent = !(piecewise && piecewise->options().global == GlobalOptimizer::crs2);
  const int team_threads =
      !concurrent ? 1
                  : static_cast<int>(std::min<std::size_t>(
                        n, options.threads > 0 ? static_cast<std::size_t>(options.threads)
                                               : std::max(1u, std::thread::hardware_concurrency())));
  Workers workers(team_threads);
  const auto planner_of = [&](std::size_t s) -> Planner& {
    return own_planners[s] ? *own_planners[s] : planner;
  };
  std::vector<std::vector<std::vector<double>>> team_plans(n, std::vector<std::vector<double>>(n));

  MissionResult result = start_result(problem, filter.belief(), total_steps);
  const std::vector<long long> snapshot_steps = snapshot_steps_of(options);
  std::vector<Pose> poses;
  for (const auto& s : team) poses.push_back(s.start);
  std::vector<Scan> scans;
  scans.reserve(n);
  std::vector<double> shares(n);
  std::vector<bool> flying(n);
  std::vector<std::vector<double>> plan(n);  // the commands of the current plan, per searcher
  std::vector<std::vector<double>> held(n);  // what each holds from the next step on, for messages
  std::size_t next_command = 0;
  int executed_since_plan = 0;
  const auto state_of = [&](std::size_t s, SearcherRole role, std::vector<double> commands) {
    return searcher_state(problem, s, poses[s], std::move(commands), role);
  };
  const auto account = [&](const Plan& p) {
    ++result.plans;
    result.evaluations += p.evaluations;
    result.planning_seconds += p.compute_seconds;
  };
  for (int k = 1; k <= total_steps; ++k) {
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      break;
    }
    if (next_command >= plan.front().size() || executed_since_plan >= planner.replan_period()) {
      // Each searcher plans its own commands on its own belief, knowing the others' positions
      // and, as the links allow, their plans.
      std::vector<std::vector<double>> chosen(n);
      std::vector<Plan> plans(n);
      const auto plan_one = [&](std::size_t me) {
        std::vector<SearcherState> states;
        states.reserve(n);
        if (!problem.communication->positions_known) {
          // Knowing nothing of the others: a team of one.
          states.push_back(state_of(me, SearcherRole::planned, remainder(plan[me], next_command)));
          PlanningProblem alone{own.belief(me), filter.motion(),     states,
                                options.dt,     total_steps - k + 1, options.stop};
          alone.time = filter.time();
          alone.no_fly = problem.no_fly;
          plans[me] = planner_of(me).plan(alone);
          check_plan(plans[me], 1, planner);
          chosen[me] = plans[me].controls.front();
          return;
        }
        const PlanKnowledge knowledge = problem.communication->plans;
        for (std::size_t s = 0; s < n; ++s) {
          if (s == me || knowledge == PlanKnowledge::joint) {
            // Its own commands, and in a joint plan every other's too, warm-started from its
            // own last plan for the team.
            const auto& last = knowledge == PlanKnowledge::joint ? team_plans[me][s] : plan[s];
            states.push_back(state_of(s, SearcherRole::planned, remainder(last, next_command)));
            continue;
          }
          std::vector<double> known;
          if (knowledge == PlanKnowledge::last_received) known = own.known_plan(me, s, k - 1);
          const SearcherRole role = known.empty() ? SearcherRole::apart_only : SearcherRole::known_plan;
          states.push_back(state_of(s, role, std::move(known)));
        }
        PlanningProblem planning{own.belief(me), filter.motion(),     states,
                                 options.dt,     total_steps - k + 1, options.stop};
        planning.time = filter.time();
        planning.separation = problem.separation;
        planning.no_fly = problem.no_fly;
        plans[me] = planner_of(me).plan(planning);
        check_plan(plans[me], n, planner);
        chosen[me] = plans[me].controls[me];
        team_plans[me] = plans[me].controls;
      };
      // Each searcher's plan is its own affair: in parallel where each has a planner of its own.
      if (own_planners.front()) {
        workers.for_each(n, plan_one);
      } else {
        for (std::size_t me = 0; me < n; ++me) plan_one(me);
      }
      for (const Plan& p : plans) account(p);
      plan = std::move(chosen);
      next_command = 0;
      executed_since_plan = 0;
    }
    const auto filter_started = clock::now();
    const double t0 = filter.time();
    scans.clear();
    for (std::size_t s = 0; s < n; ++s) {
      const VehicleParameters& v = team[s].vehicle;
      flying[s] = team[s].flies(t0, options.dt);
      double u = 0.0;
      if (flying[s]) {
        u = std::clamp(plan[s][std::min(next_command, plan[s].size() - 1)], -v.max_turn_rate,
                       v.max_turn_rate);
        if (check_apart) {
          seen.clear();
          for (std::size_t o = 0; o < n; ++o)
            if (o != s && team[o].flies(t0, options.dt))
              seen.push_back({result.tracks[o].poses.back(),
                              result.tracks[o].turn_rates.empty() ? 0.0 : result.tracks[o].turn_rates.back(),
                              team[o].vehicle.speed});
          u = detail::keep_apart(poses[s], u, v.speed, v.max_turn_rate, seen, problem.separation,
                                 apart_horizon, options.dt);
        }
        u = clear_of_zones(guards[s], poses[s], u, options.dt, result);
        poses[s] = advance(poses[s], u, v.speed, options.dt);
        scans.push_back(Scan{k * options.dt, static_cast<int>(s), poses[s]});
      }
      result.tracks[s].turn_rates.push_back(u);
      result.tracks[s].scanned.push_back(flying[s]);
    }
    ++next_command;
    ++executed_since_plan;
    filter.predict(options.dt);
    const StepRecord record = filter.observe(scans, std::span(shares.data(), scans.size()));
    // What each sends: the commands it holds from the next step on, or (at the end of a plan) the
    // one it just flew, assumed held.
    for (std::size_t s = 0; s < n; ++s) {
      held[s] = remainder(plan[s], next_command);
      if (held[s].empty()) held[s] = {result.tracks[s].turn_rates.back()};
    }
    own.step(
        k, options.dt, scans, poses, held, filter.belief(),
        [&](std::size_t count, const std::function<void(std::size_t)>& f) { workers.for_each(count, f); });
    result.filter_seconds += std::chrono::duration<double>(clock::now() - filter_started).count();
    record_step(result, record, scans, shares, poses, flying, filter, snapshot_steps, k, options.dt);
    if (options.progress)
      options.progress({k, total_steps, result.steps.back().cumulative_pod,
                        std::chrono::duration<double>(clock::now() - started).count()});
  }
  result.communication = own.record();
  finish_result(result, filter, options.dt, std::chrono::duration<double>(clock::now() - started).count());
  return result;
}

struct Mission::State {
  using clock = std::chrono::steady_clock;
  explicit State(SearchProblem p)
      : problem(std::move(p)),
        total_steps(problem.options.scans()),
        filter(aged_prior(problem), problem.motion, sensors_of(problem), problem.options.filter),
        guards(guards_of(problem)),
        result(start_result(problem, filter.belief(), total_steps)),
        snapshot_steps(snapshot_steps_of(problem.options)),
        flying(problem.searchers.size()),
        plan(problem.searchers.size()) {
    step_start = filter.time();
    for (const auto& s : problem.searchers) poses.push_back(s.start);
    scans.reserve(poses.size());
    shares.resize(poses.size());
  }
  [[nodiscard]] double seconds_since(clock::time_point t) const {
    return std::chrono::duration<double>(clock::now() - t).count();
  }
  //! Throws std::logic_error naming `call` unless the next step has not begun.
  void between_steps(const char* call) const {
    if (advanced || predicted)
      throw std::logic_error(std::string("Mission::") + call + ": step " +
                             std::to_string(result.steps.size() + 1) +
                             " has begun (advance or predict); observe() ends it first");
  }
  void not_done(const char* call) const {
    if (static_cast<int>(result.steps.size()) >= total_steps)
      throw std::logic_error(std::string("Mission::") + call + ": the mission's " +
                             std::to_string(total_steps) + " steps are all flown");
  }

  //! Flies step k = steps + 1 with `turn_rates`, one per searcher: each clamped to its vehicle's
  //! limit and corrected by the no-fly rule; a searcher that does not fly the step stays.
  void fly(std::span<const double> turn_rates) {
    not_done("advance");
    const std::size_t k = result.steps.size() + 1;
    if (advanced)
      throw std::logic_error("Mission::advance: step " + std::to_string(k) +
                             " already flew; observe() ends it");
    const auto& team = problem.searchers;
    if (turn_rates.size() != team.size())
      throw std::invalid_argument("Mission::advance: " + std::to_string(turn_rates.size()) +
                                  " turn rates for a team of " + std::to_string(team.size()));
    for (std::size_t s = 0; s < team.size(); ++s)
      if (!std::isfinite(turn_rates[s]))
        throw std::invalid_argument("Mission::advance: the turn rate of " + team[s].name +
                                    " is not finite (" + std::to_string(turn_rates[s]) + ")");
    const auto began = clock::now();
    const double dt = problem.options.dt;
    const double t0 = step_start;
    scans.clear();
    for (std::size_t s = 0; s < team.size(); ++s) {
      const VehicleParameters& v = team[s].vehicle;
      flying[s] = team[s].flies(t0, dt);
      double u = 0.0;
      if (flying[s]) {
        u = clear_of_zones(guards[s], poses[s], std::clamp(turn_rates[s], -v.max_turn_rate, v.max_turn_rate),
                           dt, result);
        poses[s] = castaway::advance(poses[s], u, v.speed, dt);
        scans.push_back(Scan{static_cast<double>(k) * dt, static_cast<int>(s), poses[s]});
      }
      result.tracks[s].turn_rates.push_back(u);
      result.tracks[s].scanned.push_back(flying[s]);
    }
    advanced = true;
    step_seconds += seconds_since(began);
  }

  SearchProblem problem;
  clock::time_point started = clock::now();
  int total_steps;
  SearchFilter filter;
  std::vector<NoFlyGuard> guards;
  MissionResult result;
  std::vector<long long> snapshot_steps;
  std::vector<Pose> poses;
  std::vector<Scan> scans;
  std::vector<double> shares;
  std::vector<bool> flying;
  std::vector<std::vector<double>> plan;  // the commands of the current plan, per searcher
  std::size_t next_command = 0;
  int executed_since_plan = 0;
  bool plan_requested = false;  // request_plan(): plan again before the next step
  bool advanced = false, predicted = false;
  bool finished = false;  // finish() handed the result over
  //! When the next step starts [s]: the filter's time before its prediction.
  double step_start = 0.0;
  // The time spent in this step's advance, prediction and scans so far, for filter_seconds.
  double step_seconds = 0.0;
};

Mission::Mission(SearchProblem problem) {
  problem.validate();
  if (problem.communication)
    throw std::invalid_argument(
        "Mission: a decentralised search (SearchProblem.communication set) is flown by run_mission");
  state_ = std::make_unique<State>(std::move(problem));
}
Mission::~Mission() = default;
Mission::Mission(Mission&&) noexcept = default;
Mission& Mission::operator=(Mission&&) noexcept = default;

Mission::State& Mission::live(const char* call) {
  if (!state_ || state_->finished)
    throw std::logic_error(std::string("Mission::") + call + ": the mission is finished");
  return *state_;
}
const Mission::State& Mission::live(const char* call) const {
  if (!state_ || state_->finished)
    throw std::logic_error(std::string("Mission::") + call + ": the mission is finished");
  return *state_;
}

const SearchProblem& Mission::problem() const {
  if (!state_) throw std::logic_error("Mission::problem: a mission moved from");
  return state_->problem;
}
int Mission::step() const { return static_cast<int>(live("step").result.steps.size()); }
int Mission::total_steps() const { return live("total_steps").total_steps; }
double Mission::time() const { return live("time").filter.time(); }
const SearchFilter& Mission::filter() const { return live("filter").filter; }
std::span<const Pose> Mission::poses() const { return live("poses").poses; }
const MissionResult& Mission::result() const { return live("result").result; }

bool Mission::flies(std::size_t s) const {
  const State& m = live("flies");
  return m.problem.searchers.at(s).flies(m.step_start, m.problem.options.dt);
}

bool Mission::needs_plan(const Planner& planner) const {
  const State& m = live("needs_plan");
  return m.plan_requested || m.next_command >= m.plan.front().size() ||
         m.executed_since_plan >= planner.replan_period();
}

Plan Mission::plan(Planner& planner) {
  State& m = live("plan");
  m.not_done("plan");
  m.between_steps("plan");
  const auto& team = m.problem.searchers;
  const MissionOptions& options = m.problem.options;
  std::vector<SearcherState> states;
  states.reserve(team.size());
  for (std::size_t s = 0; s < team.size(); ++s)
    states.push_back(searcher_state(m.problem, s, m.poses[s], remainder(m.plan[s], m.next_command),
                                    SearcherRole::planned));
  PlanningProblem planning{m.filter.belief(), m.filter.motion(),      states,
                           options.dt,        m.total_steps - step(), options.stop};
  planning.time = m.filter.time();
  planning.separation = m.problem.separation;
  planning.no_fly = m.problem.no_fly;
  // The filter predicts this step anyway: its prediction, made now, serves the planner too (and
  // counts as the filter's time, not the planner's).
  const auto predicting = State::clock::now();
  planning.predicted = &m.filter.prediction(options.dt);
  m.result.filter_seconds += m.seconds_since(predicting);
  Plan p = planner.plan(planning);
  check_plan(p, team.size(), planner);
  ++m.result.plans;
  m.result.evaluations += p.evaluations;
  m.result.planning_seconds += p.compute_seconds;
  m.plan = p.controls;
  m.next_command = 0;
  m.executed_since_plan = 0;
  m.plan_requested = false;
  return p;
}

void Mission::mix_in(std::span<const double> cells, double outside, double weight) {
  State& m = live("mix_in");
  m.between_steps("mix_in");
  m.filter.mix_in(cells, outside, weight);
}

double Mission::weigh(std::span<const double> likelihood, double outside_likelihood) {
  State& m = live("weigh");
  m.between_steps("weigh");
  return m.filter.weigh(likelihood, outside_likelihood);
}

void Mission::request_plan() { live("request_plan").plan_requested = true; }

void Mission::add_searcher(Searcher searcher) {
  State& m = live("add_searcher");
  m.between_steps("add_searcher");
  searcher.launch_time = std::max(searcher.launch_time, m.step_start);
  SearchProblem grown = m.problem;
  grown.searchers.push_back(searcher);
  grown.validate();
  SearchFilter filter(m.filter.belief(), grown.motion, sensors_of(grown), grown.options.filter);
  filter.resume_from(m.filter);
  // Everything that can throw is done: the team grows.
  const std::size_t k = m.result.steps.size();
  Track& track = m.result.tracks.emplace_back();
  track.searcher = searcher.name;
  track.poses.assign(k + 1, searcher.start);
  track.turn_rates.assign(k, 0.0);
  track.scanned.assign(k, false);
  track.detected.assign(k, 0.0);
  m.guards.push_back(grown.no_fly.empty() ? NoFlyGuard{}
                                          : NoFlyGuard(grown.no_fly, searcher.vehicle, searcher.altitude));
  m.poses.push_back(searcher.start);
  m.flying.push_back(false);
  m.shares.push_back(0.0);
  m.problem = std::move(grown);
  m.filter = std::move(filter);
  // The plan was the team's without it: plan again.
  m.plan.assign(m.problem.searchers.size(), {});
  m.next_command = 0;
  m.executed_since_plan = 0;
}

void Mission::end_search(std::size_t s) {
  State& m = live("end_search");
  m.between_steps("end_search");
  Searcher& searcher = m.problem.searchers.at(s);
  // It flies no step from now on: flies_during needs the step to end by launch + endurance, and a
  // searcher not yet launched (or launched now) gets the least endurance there is.
  const double flown = m.step_start - searcher.launch_time;
  searcher.endurance = std::min(searcher.endurance, std::max(flown, 1e-12 * m.problem.options.dt));
}

void Mission::advance() {
  State& m = live("advance");
  if (m.plan.front().empty())
    throw std::logic_error("Mission::advance: no plan to fly; call plan() or advance(turn_rates)");
  std::vector<double> commands;
  for (const auto& p : m.plan) commands.push_back(p[std::min(m.next_command, p.size() - 1)]);
  m.fly(commands);
  // The plan is kept, one command further on.
  ++m.next_command;
  ++m.executed_since_plan;
}

void Mission::advance(std::span<const double> turn_rates) {
  State& m = live("advance");
  m.fly(turn_rates);
  // Commands of the caller's own replace the plan: nothing of it is left to warm-start from.
  for (auto& p : m.plan) p.clear();
  m.next_command = 0;
  m.executed_since_plan = 0;
}

void Mission::predict() {
  State& m = live("predict");
  m.not_done("predict");
  if (m.predicted)
    throw std::logic_error("Mission::predict: step " + std::to_string(step() + 1) +
                           " is already predicted; observe() ends it");
  const auto started = State::clock::now();
  m.filter.predict(m.problem.options.dt);
  m.predicted = true;
  m.step_seconds += m.seconds_since(started);
}

const StepRecord& Mission::observe() {
  State& m = live("observe");
  m.not_done("observe");
  if (!m.advanced || !m.predicted)
    throw std::logic_error("Mission::observe: step " + std::to_string(step() + 1) + " needs " +
                           (m.advanced    ? "predict()"
                            : m.predicted ? "advance()"
                                          : "advance() and predict()") +
                           " first");
  const auto started = State::clock::now();
  const int k = step() + 1;
  const double dt = m.problem.options.dt;
  const StepRecord record = m.filter.observe(m.scans, std::span(m.shares.data(), m.scans.size()));
  m.result.filter_seconds += m.step_seconds + m.seconds_since(started);
  m.step_seconds = 0.0;
  record_step(m.result, record, m.scans, m.shares, m.poses, m.flying, m.filter, m.snapshot_steps, k, dt);
  m.advanced = m.predicted = false;
  m.step_start = m.filter.time();
  m.result.wall_seconds = m.seconds_since(m.started);
  return m.result.steps.back();
}

MissionResult Mission::finish() {
  State& m = live("finish");
  MissionResult result = std::move(m.result);
  result.interrupted = static_cast<int>(result.steps.size()) < m.total_steps;
  finish_result(result, m.filter, m.problem.options.dt, m.seconds_since(m.started));
  m.finished = true;
  return result;
}

std::vector<StepRecord> filter_tracks(const SearchProblem& problem, std::span<const Track> tracks) {
  problem.validate();
  const double dt = problem.options.dt;
  const int total_steps = problem.options.scans();
  const std::size_t n = problem.searchers.size();
  if (tracks.size() != n)
    throw std::invalid_argument("filter_tracks: " + std::to_string(tracks.size()) + " tracks for a team of " +
                                std::to_string(n));
  for (const Track& track : tracks)
    if (track.poses.size() != static_cast<std::size_t>(total_steps) + 1 ||
        track.scanned.size() != static_cast<std::size_t>(total_steps))
      throw std::invalid_argument("filter_tracks: the track of " + track.searcher + " has " +
                                  std::to_string(track.poses.size()) + " poses and " +
                                  std::to_string(track.scanned.size()) + " scanned flags, not " +
                                  std::to_string(total_steps + 1) + " and " + std::to_string(total_steps));
  SearchFilter filter(aged_prior(problem), problem.motion, sensors_of(problem), problem.options.filter);
  std::vector<StepRecord> steps;
  steps.reserve(total_steps);
  std::vector<Scan> scans;
  scans.reserve(n);
  for (int k = 1; k <= total_steps; ++k) {
    scans.clear();
    for (std::size_t s = 0; s < n; ++s)
      if (tracks[s].scanned[k - 1]) scans.push_back(Scan{k * dt, static_cast<int>(s), tracks[s].poses[k]});
    filter.predict(dt);
    steps.push_back(filter.observe(scans));
  }
  return steps;
}

}  // namespace castaway
