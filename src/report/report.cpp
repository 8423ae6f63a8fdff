#include "castaway/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "castaway/core/leeway_drift.hpp"
#include "castaway/report/geo_outputs.hpp"

namespace castaway {

std::string scan_image_name(std::string_view stem, double time, double dt) {
  // The image of a requested time is that of its scan, the last at or before it.
  const double scan_time = static_cast<double>(scan_at_or_before(time, dt)) * dt;
  std::string label = time_label(scan_time);
  if (label.find_first_not_of("0123456789") == std::string::npos && label.size() < 4)
    label.insert(0, 4 - label.size(), '0');
  return std::string(stem) + "_t" + label + "s.png";
}

namespace {

//! The first searcher's track, or an empty one for a result without tracks.
const Track& first_track(const MissionResult& r) {
  static const Track none;
  return r.tracks.empty() ? none : r.tracks.front();
}
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

//! belief_t0025s.png.
std::string snapshot_file(double time, double dt) { return scan_image_name("belief", time, dt); }

//! A Markdown table cell: the characters that would end the cell or start markup, escaped.
std::string markdown_cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n' || c == '\r') {
      out += ' ';
      continue;
    }
    if (c == '|' || c == '\\' || c == '`' || c == '*' || c == '[' || c == ']' || c == '<' || c == '>')
      out += '\\';
    out += c;
  }
  return out;
}

//! An RFC 4180 field: quoted, with quotes doubled, when it holds a comma, quote or line break.
std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string_view version() { return CASTAWAY_VERSION; }

std::string time_label(double seconds) {
  if (seconds == std::trunc(seconds) && std::abs(seconds) < 1e15)
    return std::to_string(std::llround(seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", seconds);
  return text;
}

std::string json_text(const nlohmann::json& json) {
  return json.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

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
  // Each vehicle's track; the first one's is also the summary's own poses and turn rates (as for
  // a team of one).
  const auto poses_of = [&](const Track& track) {
    json poses = json::array();
    for (std::size_t k = 0; k < track.poses.size(); ++k)
      poses.push_back({{"time_s", static_cast<double>(k) * scenario.dt},
                       {"x_m", track.poses[k].x},
                       {"y_m", track.poses[k].y},
                       {"heading_rad", track.poses[k].heading}});
    return poses;
  };
  const Track& track = first_track(r);
  const json poses = poses_of(track);
  const double final_pod = r.steps.empty() ? 0.0 : r.steps.back().cumulative_pod;
  json vehicles = json::array();
  json shares = json::array();
  for (const Track& flown : r.tracks) {
    const std::vector<int> scanned(flown.scanned.begin(), flown.scanned.end());
    vehicles.push_back({{"name", flown.searcher},
                        {"poses", poses_of(flown)},
                        {"turn_rates_rad_s", flown.turn_rates},
                        {"scanned", scanned},
                        {"detected", flown.detected}});
    shares.push_back(
        {{"name", flown.searcher},
         {"detected", flown.detected_total()},
         {"share_of_team", final_pod > 0.0 ? json(flown.detected_total() / final_pod) : json(nullptr)}});
  }
  // P by a time the mission did not reach (it was interrupted) is not known: null.
  json at = json::object();
  for (double time : scenario.report_times)
    at[time_label(time)] = r.reached(time) ? json(r.cumulative_pod_at(time)) : json(nullptr);
  json out;
  out["castaway_version"] = version();
  out["scenario"] = {{"name", scenario.name},           {"description", scenario.description},
                     {"source", scenario.source},       {"yaml", scenario.text},
                     {"duration_s", scenario.duration}, {"dt_s", scenario.dt}};
  // Only for a scenario placed on the Earth or the clock, so that other summaries stay as they were.
  if (scenario.origin || scenario.start_time) {
    json geography = json::object();
    if (scenario.origin)
      geography["origin"] = {{"latitude", scenario.origin->latitude},
                             {"longitude", scenario.origin->longitude}};
    if (scenario.start_time) geography["start_time"] = geo::format_utc_time(*scenario.start_time);
    if (scenario.prior_time) geography["prior_time"] = geo::format_utc_time(*scenario.prior_time);
    if (scenario.start_time) geography["prior_age_s"] = scenario.prior_age;
    if (scenario.distress_window > 0.0) geography["distress_window_s"] = scenario.distress_window;
    out["geography"] = geography;
  }
  // Only for a leeway target, so that other summaries stay as they were.
  if (const auto* leeway = std::get_if<LeewaySpec>(&scenario.motion.model)) {
    out["target"] = {{"motion", "leeway"},
                     {"object_class", leeway->leeway.object_class},
                     {"object_description", leeway->leeway.leeway_class().description},
                     {"jibing_per_hour", leeway->leeway.jibing_rate * 3600.0},
                     {"prediction_interval_s", leeway->prediction_interval},
                     {"wind", leeway->wind.summary},
                     {"current", leeway->current ? json(leeway->current->summary) : json(nullptr)}};
  }
  out["result"] = {
      {"cumulative_pod_at", at},
      {"final_cumulative_pod", r.steps.empty() ? 0.0 : r.steps.back().cumulative_pod},
      {"mean_time_to_detection_s",
       {{"within_search", r.mttd.within_search},
        {"lower_bound", r.mttd.lower_bound},
        {"estimate", finite_or_null(r.mttd.estimate)},
        {"tail_hazard_per_scan", r.mttd.tail_hazard},
        {"undetected_probability", r.mttd.undetected},
        {"tail_model", "geometric: detection continues at the mean hazard of the last 30 scans"}}},
      {"vehicles", shares},
      {"least_separation_m", finite_or_null(r.least_separation)}};
  // Only for a scenario with a coast or no-fly zones, so that other summaries stay as they were.
  if (scenario.coast) {
    const Area* land = scenario.coast->land.get();
    out["coast"] = {{"file", scenario.coast->file},
                    {"polygons", land ? land->polygons().size() : 0},
                    {"vertices", land ? land->vertex_count() : 0}};
    out["result"]["prior_on_land"] = r.prior_on_land;
  }
  // A leeway target: how the undetected probability divides between the branches and the coast.
  if (r.final_layer_shares.size() == LeewayDrift::kLayers)
    out["result"]["final_layers"] = {{"right_branch", r.final_layer_shares[LeewayDrift::kRight]},
                                     {"left_branch", r.final_layer_shares[LeewayDrift::kLeft]},
                                     {"stranded", r.final_layer_shares[LeewayDrift::kStranded]}};
  if (!scenario.no_fly.empty()) {
    json zones = json::array();
    for (const NoFlyZone& z : scenario.no_fly)
      zones.push_back({{"name", z.name},
                       {"polygons", z.area.polygons().size()},
                       {"floor_m", finite_or_null(z.floor)},
                       {"ceiling_m", finite_or_null(z.ceiling)}});
    out["no_fly_zones"] = zones;
    out["result"]["no_fly"] = {{"commands_corrected", r.no_fly_corrections},
                               {"steps_trapped", r.no_fly_trapped}};
  }
  if (r.communication) {
    const CommunicationRecord& c = *r.communication;
    json divergence = json::array();
    for (std::size_t s = 0; s < r.tracks.size() && s < c.max_divergence.size(); ++s)
      divergence.push_back(
          {{"name", r.tracks[s].searcher}, {"max", c.max_divergence[s]}, {"final", c.final_divergence[s]}});
    out["result"]["communication"] = {{"messages_sent", c.sent},
                                      {"delivered", c.delivered},
                                      {"lost_out_of_range", c.out_of_range},
                                      {"lost_at_random", c.dropped},
                                      {"belief_divergence", divergence}};
  }
  out["interrupted"] = r.interrupted;
  out["completed_steps"] = r.steps.size();
  out["timing_s"] = {{"wall", r.wall_seconds},
                     {"planning", r.planning_seconds},
                     {"filter", r.filter_seconds},
                     {"plans", r.plans},
                     {"objective_evaluations", r.evaluations}};
  out["steps"] = steps;
  out["poses"] = poses;
  out["turn_rates_rad_s"] = track.turn_rates;
  out["vehicles"] = vehicles;
  return out;
}

std::string trajectory_csv(const MissionResult& r) {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "step,time_s,vehicle,x_m,y_m,heading_rad,turn_rate_rad_s,scanned,detected,q,p,P\n";
  const std::size_t poses = first_track(r).poses.size();
  for (std::size_t k = 0; k < poses; ++k) {
    const double time = k == 0 ? 0.0 : r.steps[k - 1].time;
    for (const Track& track : r.tracks) {
      if (k >= track.poses.size()) continue;
      const auto& pose = track.poses[k];
      s << k << ',' << time << ',' << csv_field(track.searcher) << ',' << pose.x << ',' << pose.y << ','
        << pose.heading << ',';
      if (k == 0) {
        s << ",,,1,0,0\n";
      } else {
        const auto& st = r.steps[k - 1];
        // A result built by hand may lack the flags and shares: it scanned, its share unknown.
        s << track.turn_rates[k - 1] << ',' << (k - 1 < track.scanned.size() && !track.scanned[k - 1] ? 0 : 1)
          << ',';
        if (k - 1 < track.detected.size()) s << track.detected[k - 1];
        s << ',' << st.no_detection << ',' << st.first_detection << ',' << st.cumulative_pod << '\n';
      }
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
  if (const auto* leeway = std::get_if<LeewaySpec>(&scenario.motion.model)) {
    s << "target     leeway, " << leeway->leeway.object_class << " ("
      << leeway->leeway.leeway_class().description << "), jibing " << std::setprecision(3)
      << std::defaultfloat << leeway->leeway.jibing_rate * 3600.0 << " per hour\n";
    s << "wind       " << leeway->wind.summary << "\n";
    s << "current    " << (leeway->current ? leeway->current->summary : "none") << "\n" << std::fixed;
  }
  s << "search     " << std::setprecision(0) << scenario.duration << " s, " << r.steps.size() << " scans\n";
  s << std::setprecision(3);
  for (double t : scenario.report_times) {
    const std::string label = "P(" + time_label(t) + " s)";
    s << label << std::string(label.size() < 11 ? 11 - label.size() : 1, ' ');
    if (r.reached(t))
      s << std::setprecision(3) << r.cumulative_pod_at(t) << '\n';
    else
      s << "not reached (interrupted)\n";
  }
  s << std::setprecision(1);
  s << "MTTD       " << r.mttd.within_search << " s within the search; lower bound " << r.mttd.lower_bound
    << " s; estimate ";
  if (std::isfinite(r.mttd.estimate))
    s << r.mttd.estimate << " s (geometric tail)\n";
  else
    s << "unbounded (no detection hazard at the end)\n";
  s << std::setprecision(3);
  if (r.tracks.size() > 1) {
    // Each vehicle's share of the team's P, and how close two came.
    s << "vehicles  ";
    for (const Track& t : r.tracks) s << ' ' << t.searcher << ' ' << t.detected_total();
    s << "  (each one's share of P)\n";
    s << std::setprecision(0) << "closest    " << r.least_separation << " m between two vehicles\n"
      << std::setprecision(3);
  }
  if (scenario.coast)
    s << "coast      " << std::setprecision(4) << r.prior_on_land
      << " of the prior lay on land and was removed (" << printable(scenario.coast->file) << ")\n"
      << std::setprecision(3);
  if (r.final_layer_shares.size() == LeewayDrift::kLayers)
    s << "branches   at the end, of the undetected probability: right "
      << r.final_layer_shares[LeewayDrift::kRight] << ", left " << r.final_layer_shares[LeewayDrift::kLeft]
      << ", stranded on the coast " << r.final_layer_shares[LeewayDrift::kStranded] << "\n";
  if (!scenario.no_fly.empty())
    s << "no-fly     " << scenario.no_fly.size() << (scenario.no_fly.size() == 1 ? " zone; " : " zones; ")
      << r.no_fly_corrections << " commands corrected by the safe-orbit rule, " << r.no_fly_trapped
      << " steps with no safe command\n";
  if (r.communication) {
    const CommunicationRecord& c = *r.communication;
    double worst = 0.0;
    for (double d : c.max_divergence) worst = std::max(worst, d);
    s << "links      " << c.delivered << " of " << c.sent << " messages delivered (" << c.out_of_range
      << " out of range, " << c.dropped << " lost); beliefs at most " << std::setprecision(4) << worst
      << " (total variation) from the team's\n"
      << std::setprecision(3);
  }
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
    at[time_label(time)] = {{"predicted", e.predicted[k]},
                            {"empirical", e.empirical[k]},
                            {"lower", e.lower[k]},
                            {"upper", e.upper[k]}};
  }
  std::vector<std::string> vehicles;
  for (const auto& v : team_of(scenario)) vehicles.push_back(v.name);
  return {{"scenario", scenario.name},
          {"vehicles", vehicles},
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

namespace {
//! "radar-1 0.512; heli 0.450": each vehicle's share of the team's P at the end of the mission.
std::string team_shares(const MissionResult& m) {
  std::string text;
  char share[32];
  for (const Track& t : m.tracks) {
    std::snprintf(share, sizeof share, " %.3f", t.detected_total());
    text += (text.empty() ? "" : "; ") + t.searcher + share;
  }
  return text;
}
//! The closest approach of two vehicles [m], or "-" for a team of one.
std::string closest(const MissionResult& m) {
  if (!std::isfinite(m.least_separation)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", m.least_separation);
  return text;
}
}  // namespace

std::string comparison_markdown(const std::vector<ComparisonRow>& rows) {
  std::ostringstream md;
  md << "| scenario | planner | P at report times: predicted / empirical [95 % band] | MTTD within the "
        "search [s] | compute per simulated second [s] | vehicles: share of P | closest [m] |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : rows) {
    md << "| " << markdown_cell(r.scenario) << " | " << markdown_cell(r.planner) << " | ";
    for (std::size_t k = 0; k < r.times.size(); ++k) {
      char cell[160];
      std::snprintf(cell, sizeof cell, "%sP(%s) %.3f / %.3f [%.3f, %.3f]", k ? "; " : "",
                    time_label(r.times[k]).c_str(), r.predicted[k], r.empirical[k], r.lower[k], r.upper[k]);
      md << cell;
    }
    char tail[120];
    std::snprintf(tail, sizeof tail, " | %.1f ± %.1f | %.2e | ", r.restricted_mttd_empirical,
                  r.restricted_mttd_standard_error, r.compute_per_simulated_second);
    md << tail << markdown_cell(team_shares(r.mission)) << " | " << closest(r.mission) << " |\n";
  }
  return md.str();
}

std::string comparison_csv(const std::vector<ComparisonRow>& rows) {
  std::ostringstream csv;
  csv << "scenario,planner,time_s,predicted,empirical,lower,upper,restricted_mttd_s,restricted_mttd_se_s,"
         "compute_per_simulated_second,vehicles,vehicle_shares,least_separation_m\n";
  for (const auto& r : rows)
    for (std::size_t k = 0; k < r.times.size(); ++k)
      csv << csv_field(r.scenario) << ',' << csv_field(r.planner) << ',' << r.times[k] << ','
          << r.predicted[k] << ',' << r.empirical[k] << ',' << r.lower[k] << ',' << r.upper[k] << ','
          << r.restricted_mttd_empirical << ',' << r.restricted_mttd_standard_error << ','
          << r.compute_per_simulated_second << ',' << r.mission.tracks.size() << ','
          << csv_field(team_shares(r.mission)) << ','
          << (std::isfinite(r.mission.least_separation) ? closest(r.mission) : "") << '\n';
  return csv.str();
}

std::vector<std::string> mission_output_files(const Scenario& scenario) {
  std::vector<std::string> files{"summary.json", "trajectory.csv", "detection.png"};
  for (double t : scenario.snapshot_times) files.push_back(snapshot_file(t, scenario.dt));
  for (auto& f : geographic_output_files(scenario)) files.push_back(std::move(f));
  return files;
}

std::string write_mission_outputs(OutputFolder& folder, const std::string& prefix, const Scenario& scenario,
                                  const MissionResult& r) {
  const GeographicOutputs geographic = write_geographic_outputs(folder, prefix, scenario, r);
  nlohmann::json summary = summary_json(scenario, r);
  if (!geographic.summary.is_null()) summary["geographic_outputs"] = geographic.summary;
  folder.write(prefix + "summary.json", json_text(summary));
  folder.write(prefix + "trajectory.csv", trajectory_csv(r));
  MapAreas areas{scenario.coast ? scenario.coast->land.get() : nullptr, scenario.no_fly};
  std::optional<geo::LocalFrame> frame;  // a graticule on the maps of a search on the Earth
  if (scenario.origin) frame.emplace(*scenario.origin);
  areas.frame = frame ? &*frame : nullptr;
  areas.regions = frame.has_value();  // the regions the map files hold, on the maps of a search on the Earth
  // The belief maps of the snapshot times (the mission keeps the geographic outputs' times too).
  for (const double t : scenario.snapshot_times)
    if (const BeliefSnapshot* snap = snapshot_at(r, t, scenario.dt))
      folder.write(prefix + snapshot_file(snap->time, scenario.dt),
                   belief_figure(*snap, r, scenario.name, areas));
  folder.write(prefix + "detection.png", detection_curves_figure(r, scenario.name));
  return geographic.report;
}

std::string evaluation_report(const Scenario& scenario, const Evaluation& e, int processes) {
  std::string out;
  char line[512];
  const auto add = [&](int n) {
    out.append(line, static_cast<std::size_t>(std::clamp(n, 0, int{sizeof line} - 1)));
  };
  out += printable(scenario.name);
  add(std::snprintf(line, sizeof line, ": %d trials in %.2f s on %d process%s, %d detected\n", e.trials,
                    e.seconds, processes, processes == 1 ? "" : "es", e.detected));
  if (const auto team = team_of(scenario); team.size() > 1) {
    std::string names;
    for (const auto& v : team) names += (names.empty() ? "" : ", ") + printable(v.name);
    out += "  a team of " + std::to_string(team.size()) + " (" + names +
           "): a trial detects at the first scan any vehicle's sensor detects in, each drawn from its own\n";
  }
  add(std::snprintf(line, sizeof line, "  %8s  %9s  %9s  %s\n", "time [s]", "predicted", "empirical",
                    "95 % band"));
  for (double t : scenario.report_times) {
    if (e.time.empty()) break;
    const std::size_t k = e.scan_at(t);
    add(std::snprintf(line, sizeof line, "  %8s  %9.3f  %9.3f  [%.3f, %.3f]\n", time_label(e.time[k]).c_str(),
                      e.predicted[k], e.empirical[k], e.lower[k], e.upper[k]));
  }
  add(std::snprintf(line, sizeof line,
                    "  mean time to detection within the search (undetected count the whole search): "
                    "predicted %.1f s, trials %.1f ± %.1f s\n",
                    e.restricted_mttd_predicted, e.restricted_mttd_empirical,
                    e.restricted_mttd_standard_error));
  add(std::snprintf(line, sizeof line, "  largest |empirical - predicted| = %.2f standard errors\n",
                    e.largest_z()));
  return out;
}

void write_evaluation_outputs(OutputFolder& folder, const std::string& prefix, const Scenario& scenario,
                              const Evaluation& e, const TrialOptions& options) {
  folder.write(prefix + "evaluation.json", json_text(evaluation_json(scenario, e, options)));
  folder.write(prefix + "evaluation.png", evaluation_figure(e, scenario.name));
}

}  // namespace castaway
