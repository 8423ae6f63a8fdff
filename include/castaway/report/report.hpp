#pragma once
//! Mission outputs: JSON summary, CSV trajectory, PNG figures, comparison tables.

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/report/output.hpp"
#include "castaway/scenario/compare.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {

//! The version of this castaway (CMake's project(VERSION)).
[[nodiscard]] std::string_view version();

[[nodiscard]] nlohmann::json summary_json(const Scenario& scenario, const MissionResult& result);
[[nodiscard]] std::string trajectory_csv(const MissionResult& result);
//! A short human-readable summary: P at the report times, MTTD, timings.
[[nodiscard]] std::string brief_report(const Scenario& scenario, const MissionResult& result);
//! JSON as text, one item a line; text that is not UTF-8 is written with U+FFFD in its place.
[[nodiscard]] std::string json_text(const nlohmann::json& json);

//! A time [s] as a label: "25" for a whole number of seconds, else the shortest decimal ("2.5").
[[nodiscard]] std::string time_label(double seconds);
//! The name of the image of the scan at `time` [s] (scan_at_or_before): "<stem>_t0025s.png", whole
//! seconds padded to four digits ("belief_t0600s.png", "overlay_t5400s.png").
[[nodiscard]] std::string scan_image_name(std::string_view stem, double time, double dt);

// PNG images, as bytes.
//! What a map shows besides the belief: the coast's land (filled grey), the no-fly zones (outlined
//! red over a light red fill) and, given the local frame, a graticule of parallels and meridians
//! labelled in degrees and minutes (graticule_lines()). Refers to them: they must outlive the call.
struct MapAreas {
  const Area* land = nullptr;
  std::span<const NoFlyZone> no_fly{};
  const geo::LocalFrame* frame = nullptr;
  //! Whether to outline the smallest regions holding 50, 90 and 95 % of the probability (the
  //! regions of search.geojson: red, pink dashed and cyan dotted).
  bool regions = false;
};
//! Belief heat map with the path flown up to the snapshot (like the paper's Fig. 4a–d), over the
//! `areas` given.
[[nodiscard]] std::string belief_figure(const BeliefSnapshot& snapshot, const MissionResult& result,
                                        const std::string& title, const MapAreas& areas = {});
//! 1 − q_k and p_k against time (Fig. 4e), and P_k against time (Fig. 4f), in one figure.
[[nodiscard]] std::string detection_curves_figure(const MissionResult& result, const std::string& title);
//! P_k of several named runs on one axis (like the paper's Fig. 5c and Fig. 8). No run may be null.
[[nodiscard]] std::string pod_comparison_figure(
    const std::vector<std::pair<std::string, const MissionResult*>>& runs, const std::string& title);
//! Empirical detection by time, with its confidence band, against the filter's P_k.
[[nodiscard]] std::string evaluation_figure(const Evaluation& evaluation, const std::string& title);

//! The evaluation as JSON: per-step times, predicted and empirical P with the band, restricted MTTD.
[[nodiscard]] nlohmann::json evaluation_json(const Scenario& scenario, const Evaluation& evaluation,
                                             const TrialOptions& options);

//! The evaluation as `castaway evaluate` prints it: the trials, predicted against empirical P at
//! the report times with the band, the restricted MTTD and the largest deviation, the name made
//! printable(). `processes`: how many shared the trials.
[[nodiscard]] std::string evaluation_report(const Scenario& scenario, const Evaluation& evaluation,
                                            int processes);
//! Stages evaluation.json and evaluation.png in `folder`, under `prefix` ("" or "<name>/").
void write_evaluation_outputs(OutputFolder& folder, const std::string& prefix, const Scenario& scenario,
                              const Evaluation& evaluation, const TrialOptions& options);

//! The comparison as a Markdown table and as CSV (RFC 4180). Names are escaped: a `|`, `\`, `*`,
//! backquote or bracket in Markdown, a comma, quote or line break in CSV.
[[nodiscard]] std::string comparison_markdown(const std::vector<ComparisonRow>& rows);
[[nodiscard]] std::string comparison_csv(const std::vector<ComparisonRow>& rows);

//! The files write_mission_outputs() writes for `scenario`: summary.json, trajectory.csv,
//! detection.png, a belief map per snapshot time (belief_t<time>s.png), and the geographic files
//! (geographic_output_files(), geo_outputs.hpp).
[[nodiscard]] std::vector<std::string> mission_output_files(const Scenario& scenario);

//! Stages summary.json, trajectory.csv and the figures in `folder`, under `prefix` ("" or
//! "<name>/"); they take their place when the folder is committed. Returns what the geographic
//! outputs add to the brief report (GeographicOutputs::report): empty, or lines ending in '\n'.
std::string write_mission_outputs(OutputFolder& folder, const std::string& prefix, const Scenario& scenario,
                                  const MissionResult& result);

}  // namespace castaway
