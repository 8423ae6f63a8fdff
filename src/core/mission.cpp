#include "castaway/core/mission.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "checks.hpp"

namespace castaway {

void MissionOptions::validate() const {
  detail::require_in(duration, "mission.duration", 0.0, false, kMaxDuration, true, "s");
  detail::require_in(dt, "mission.dt", 0.0, false, kMaxDt, true, "s");
  // The count in double first: a ratio beyond an int's range must be refused, not wrapped around.
  const double count = std::round(duration / dt);
  if (!(count >= 1.0 && count <= kMaxScans))
    throw std::invalid_argument("mission.duration: must give between 1 and " + std::to_string(kMaxScans) +
                                " scans of dt = " + detail::format_value(dt) + " s (got " +
                                detail::format_value(duration) + " s, " + detail::format_count(count) +
                                " scans)");
  if (snapshot_times.size() > kMaxSnapshots)
    throw std::invalid_argument("mission.snapshot_times: must hold at most " + std::to_string(kMaxSnapshots) +
                                " times (got " + std::to_string(snapshot_times.size()) + ")");
  for (double t : snapshot_times)
    if (!(t > 0.0) || !(t <= duration))
      throw std::invalid_argument("mission.snapshot_times: each must lie in (0, duration]");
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

MissionResult run_mission(const Belief& prior, std::shared_ptr<const MotionModel> motion,
                          std::shared_ptr<const DetectionTable> detection, const VehicleParameters& vehicle,
                          const Pose& start, Planner& planner, const MissionOptions& options) {
  using clock = std::chrono::steady_clock;
  options.validate();
  vehicle.validate();
  const auto started = clock::now();
  const int total_steps = options.scans();
  SearchFilter filter(prior, std::move(motion), std::move(detection));

  MissionResult result;
  result.steps.reserve(total_steps);
  result.poses.reserve(total_steps + 1);
  result.turn_rates.reserve(total_steps);
  result.poses.push_back(start);
  result.grid_origins.reserve(total_steps + 1);
  const auto origin = [&] { return std::array<double, 2>{filter.belief().grid().x_min, filter.belief().grid().y_min}; };
  result.grid_origins.push_back(origin());

  std::vector<long long> snapshot_steps;
  for (double t : options.snapshot_times) snapshot_steps.push_back(scan_at_or_before(t, options.dt));

  Pose pose = start;
  std::vector<double> plan;
  std::size_t next_command = 0;
  int executed_since_plan = 0;
  for (int k = 1; k <= total_steps; ++k) {
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      break;
    }
    if (next_command >= plan.size() || executed_since_plan >= planner.replan_period()) {
      std::vector<double> remaining(
          plan.begin() + static_cast<std::ptrdiff_t>(std::min(next_command, plan.size())), plan.end());
      PlanningProblem problem{filter.belief(), filter.motion(),     filter.detection(),   vehicle,     pose,
                              options.dt,      total_steps - k + 1, std::move(remaining), options.stop};
      problem.time = filter.time();
      // The filter predicts this step anyway: its prediction, made now, serves the planner too.
      problem.predicted = &filter.prediction(options.dt);
      Plan p = planner.plan(problem);
      if (p.turn_rates.empty())
        throw std::logic_error("planner " + planner.name() + " returned an empty plan");
      ++result.plans;
      result.evaluations += p.evaluations;
      result.planning_seconds += p.compute_seconds;
      plan = std::move(p.turn_rates);
      next_command = 0;
      executed_since_plan = 0;
    }
    const double u = std::clamp(plan[next_command++], -vehicle.max_turn_rate, vehicle.max_turn_rate);
    ++executed_since_plan;
    const auto filter_started = clock::now();
    pose = advance(pose, u, vehicle.speed, options.dt);
    filter.predict(options.dt);
    result.steps.push_back(filter.observe_no_detection(pose.x, pose.y, k * options.dt));
    result.filter_seconds += std::chrono::duration<double>(clock::now() - filter_started).count();
    result.poses.push_back(pose);
    result.grid_origins.push_back(origin());
    result.turn_rates.push_back(u);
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
