#include "castaway/report.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace castaway {

namespace {
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string seconds_label(double t) {
  std::ostringstream s;
  s << std::setfill('0') << std::setw(4) << std::llround(t);
  return s.str();
}
}  // namespace

nlohmann::json summary_json(const Scenario& scenario, const MissionResult& r) {
  using nlohmann::json;
  json steps = json::object();
  std::vector<double> t, q, p, P, logq, outside;
  for (const auto& s : r.steps) {
    t.push_back(s.time);
    q.push_back(s.no_detection);
    p.push_back(s.first_detection);
    P.push_back(s.cumulative_pod);
    logq.push_back(s.log_no_detection);
    outside.push_back(s.outside_mass);
  }
  steps["time_s"] = t;
  steps["q"] = q;
  steps["p"] = p;
  steps["P"] = P;
  steps["log_Q"] = logq;
  steps["outside_mass"] = outside;
  json poses = json::array();
  for (std::size_t k = 0; k < r.poses.size(); ++k)
    poses.push_back({{"time_s", static_cast<double>(k) * scenario.dt},
                     {"x_m", r.poses[k].x},
                     {"y_m", r.poses[k].y},
                     {"heading_rad", r.poses[k].heading}});
  json at = json::object();
  for (double time : scenario.report_times)
    at[std::to_string(std::llround(time))] = r.cumulative_pod_at(time);
  json out;
  out["castaway_version"] = "0.1.0";
  out["scenario"] = {{"name", scenario.name},           {"description", scenario.description},
                     {"source", scenario.source},       {"yaml", scenario.text},
                     {"duration_s", scenario.duration}, {"dt_s", scenario.dt}};
  out["result"] = {
      {"cumulative_pod_at", at},
      {"final_cumulative_pod", r.steps.empty() ? 0.0 : r.steps.back().cumulative_pod},
      {"mean_time_to_detection_s",
       {{"within_search", r.mttd.within_search},
        {"lower_bound", r.mttd.lower_bound},
        {"estimate", finite_or_null(r.mttd.estimate)},
        {"tail_hazard_per_scan", r.mttd.tail_hazard},
        {"undetected_probability", r.mttd.undetected},
        {"tail_model", "geometric: detection continues at the mean hazard of the last 30 scans"}}}};
  out["interrupted"] = r.interrupted;
  out["completed_steps"] = r.steps.size();
  out["timing_s"] = {{"wall", r.wall_seconds},
                     {"planning", r.planning_seconds},
                     {"filter", r.filter_seconds},
                     {"plans", r.plans},
                     {"objective_evaluations", r.evaluations}};
  out["steps"] = steps;
  out["poses"] = poses;
  out["turn_rates_rad_s"] = r.turn_rates;
  return out;
}

std::string trajectory_csv(const MissionResult& r) {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "step,time_s,x_m,y_m,heading_rad,turn_rate_rad_s,q,p,P\n";
  for (std::size_t k = 0; k < r.poses.size(); ++k) {
    const auto& pose = r.poses[k];
    const double time = k == 0 ? 0.0 : r.steps[k - 1].time;
    s << k << ',' << time << ',' << pose.x << ',' << pose.y << ',' << pose.heading << ',';
    if (k == 0) {
      s << ",1,0,0\n";
    } else {
      const auto& st = r.steps[k - 1];
      s << r.turn_rates[k - 1] << ',' << st.no_detection << ',' << st.first_detection << ','
        << st.cumulative_pod << '\n';
    }
  }
  return s.str();
}

std::string brief_report(const Scenario& scenario, const MissionResult& r) {
  std::ostringstream s;
  s << std::fixed;
  s << "scenario   " << scenario.name << " (" << scenario.source << ")\n";
  if (r.interrupted)
    s << "INTERRUPTED after " << r.steps.size() << " of " << std::llround(scenario.duration / scenario.dt)
      << " scans: a partial result\n";
  s << "search     " << std::setprecision(0) << scenario.duration << " s, " << r.steps.size() << " scans\n";
  s << std::setprecision(3);
  for (double t : scenario.report_times)
    s << "P(" << std::setprecision(0) << t << " s)"
      << std::string(t < 10    ? 5
                     : t < 100 ? 4
                               : 3,
                     ' ')
      << std::setprecision(3) << r.cumulative_pod_at(t) << '\n';
  s << std::setprecision(1);
  s << "MTTD       " << r.mttd.within_search << " s within the search; lower bound " << r.mttd.lower_bound
    << " s; estimate ";
  if (std::isfinite(r.mttd.estimate))
    s << r.mttd.estimate << " s (geometric tail)\n";
  else
    s << "unbounded (no detection hazard at the end)\n";
  s << std::setprecision(3);
  s << "wall time  " << r.wall_seconds << " s (planning " << r.planning_seconds << " s in " << r.plans
    << (r.plans == 1 ? " plan, " : " plans, ") << r.evaluations << " objective evaluations)\n";
  return s.str();
}

nlohmann::json evaluation_json(const Scenario& scenario, const Evaluation& e, const TrialOptions& options) {
  using nlohmann::json;
  json at = json::object();
  for (double time : scenario.report_times) {
    if (e.time.empty()) break;
    const std::size_t k = e.scan_at(time);
    at[std::to_string(std::llround(time))] = {{"predicted", e.predicted[k]},
                                              {"empirical", e.empirical[k]},
                                              {"lower", e.lower[k]},
                                              {"upper", e.upper[k]}};
  }
  return {{"scenario", scenario.name},
          {"trials", e.trials},
          {"seed", options.seed},
          {"confidence", options.confidence},
          {"detected", e.detected},
          {"largest_z", e.largest_z()},
          {"at", at},
          {"restricted_mean_time_to_detection_s",
           {{"definition", "E[min(T, end of search)]: an undetected trial counts the whole search"},
            {"empirical", e.restricted_mttd_empirical},
            {"standard_error", e.restricted_mttd_standard_error},
            {"predicted", e.restricted_mttd_predicted}}},
          {"time_s", e.time},
          {"predicted", e.predicted},
          {"empirical", e.empirical},
          {"lower", e.lower},
          {"upper", e.upper},
          {"seconds", e.seconds}};
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  auto tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path.string() + ": cannot open for writing");
    f << content;
    f.flush();
    if (!f) throw std::runtime_error(path.string() + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error(path.string() + ": cannot rename into place: " + ec.message());
  }
}

void check_output_directory(const std::filesystem::path& dir, bool force) {
  std::error_code ec;
  if (force || !std::filesystem::exists(dir, ec)) return;
  if (!std::filesystem::is_directory(dir, ec))
    throw OutputExists(dir.string() + ": exists and is not a directory");
  if (!std::filesystem::is_empty(dir, ec))
    throw OutputExists(dir.string() +
                       ": holds earlier results; choose another --out or pass --force to replace them");
}

void write_mission_outputs(const std::filesystem::path& dir, const Scenario& scenario,
                           const MissionResult& r) {
  namespace fs = std::filesystem;
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  fs::path staging = target;
  staging += ".partial-" + std::to_string(::getpid());
  fs::remove_all(staging);
  fs::create_directories(staging);
  try {
    write_file_atomically(staging / "summary.json", summary_json(scenario, r).dump(1) + "\n");
    write_file_atomically(staging / "trajectory.csv", trajectory_csv(r));
    for (const auto& snap : r.snapshots)
      draw_belief_figure(staging / ("belief_t" + seconds_label(snap.time) + "s.png"), snap, r, scenario.name);
    draw_detection_curves(staging / "detection.png", r, scenario.name);
    if (fs::exists(target)) fs::remove_all(target);
    if (target.has_parent_path()) fs::create_directories(target.parent_path());
    fs::rename(staging, target);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    throw;
  }
}

}  // namespace castaway
