#include "castaway/core/mission.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "checks.hpp"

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

void SearchProblem::validate() const {
  options.validate();
  if (!motion) throw ParameterError("SearchProblem.motion", "a search problem needs a motion model");
  if (prior.grid().cell_count() == 0 || prior.cell_mass().size() != prior.grid().cell_count())
    throw ParameterError("SearchProblem.prior", "a search problem needs a prior belief on a grid with cells");
  if (searchers.empty())
    throw ParameterError("SearchProblem.searchers", "a search needs at least one searcher");
  for (const auto& s : searchers) s.validate();
}

MissionResult run_mission(const SearchProblem& problem, Planner& planner) {
  using clock = std::chrono::steady_clock;
  problem.validate();
  const MissionOptions& options = problem.options;
  const auto& team = problem.searchers;
  const std::size_t n = team.size();
  const auto started = clock::now();
  const int total_steps = options.scans();
  std::vector<std::shared_ptr<const DetectionTable>> sensors;
  for (const auto& s : team) sensors.push_back(s.detection);
  SearchFilter filter(problem.prior, problem.motion, std::move(sensors));
  planner.reset();

  MissionResult result;
  result.steps.reserve(total_steps);
  for (const auto& s : team) {
    Track& track = result.tracks.emplace_back();
    track.searcher = s.name;
    track.poses.reserve(total_steps + 1);
    track.turn_rates.reserve(total_steps);
    track.poses.push_back(s.start);
  }
  result.grid_origins.reserve(total_steps + 1);
  const auto origin = [&] {
    return std::array<double, 2>{filter.belief().grid().x_min, filter.belief().grid().y_min};
  };
  result.grid_origins.push_back(origin());

  std::vector<long long> snapshot_steps;
  for (double t : options.snapshot_times) snapshot_steps.push_back(scan_at_or_before(t, options.dt));

  std::vector<Pose> poses;
  for (const auto& s : team) poses.push_back(s.start);
  std::vector<Scan> scans(n);
  std::vector<std::vector<double>> plan(n);  // the commands of the current plan, per searcher
  std::size_t next_command = 0;
  int executed_since_plan = 0;
  for (int k = 1; k <= total_steps; ++k) {
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      break;
    }
    if (next_command >= plan.front().size() || executed_since_plan >= planner.replan_period()) {
      std::vector<SearcherState> states;
      states.reserve(n);
      for (std::size_t s = 0; s < n; ++s)
        states.push_back({filter.detection(static_cast<int>(s)), team[s].vehicle, poses[s],
                          std::vector<double>(plan[s].begin() + static_cast<std::ptrdiff_t>(
                                                                    std::min(next_command, plan[s].size())),
                                              plan[s].end())});
      PlanningProblem planning{filter.belief(), filter.motion(),     states,
                               options.dt,      total_steps - k + 1, options.stop};
      planning.time = filter.time();
      // The filter predicts this step anyway: its prediction, made now, serves the planner too.
      planning.predicted = &filter.prediction(options.dt);
      Plan p = planner.plan(planning);
      if (p.controls.size() != n)
        throw std::logic_error("planner " + planner.name() + " returned " +
                               std::to_string(p.controls.size()) + " control sequences for " +
                               std::to_string(n) + " searchers");
      for (const auto& c : p.controls)
        if (c.size() != p.controls.front().size() || c.empty())
          throw std::logic_error("planner " + planner.name() + " returned an empty plan");
      ++result.plans;
      result.evaluations += p.evaluations;
      result.planning_seconds += p.compute_seconds;
      plan = std::move(p.controls);
      next_command = 0;
      executed_since_plan = 0;
    }
    const auto filter_started = clock::now();
    for (std::size_t s = 0; s < n; ++s) {
      const VehicleParameters& v = team[s].vehicle;
      const double u = std::clamp(plan[s][next_command], -v.max_turn_rate, v.max_turn_rate);
      poses[s] = advance(poses[s], u, v.speed, options.dt);
      scans[s] = Scan{k * options.dt, static_cast<int>(s), poses[s]};
      result.tracks[s].turn_rates.push_back(u);
    }
    ++next_command;
    ++executed_since_plan;
    filter.predict(options.dt);
    result.steps.push_back(filter.observe(scans));
    result.filter_seconds += std::chrono::duration<double>(clock::now() - filter_started).count();
    for (std::size_t s = 0; s < n; ++s) result.tracks[s].poses.push_back(poses[s]);
    result.grid_origins.push_back(origin());
    if (std::find(snapshot_steps.begin(), snapshot_steps.end(), k) != snapshot_steps.end())
      result.snapshots.push_back({k * options.dt, k, filter.belief()});
    if (options.progress)
      options.progress({k, total_steps, result.steps.back().cumulative_pod,
                        std::chrono::duration<double>(clock::now() - started).count()});
  }
  result.mttd = mean_time_to_detection(result.steps, options.dt);
  result.wall_seconds = std::chrono::duration<double>(clock::now() - started).count();
  return result;
}

}  // namespace castaway
