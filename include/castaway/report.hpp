#pragma once
//! Mission outputs: JSON summary, CSV trajectory, PNG figures.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "castaway/evaluation.hpp"
#include "castaway/mission.hpp"
#include "castaway/scenario.hpp"

namespace castaway {

[[nodiscard]] nlohmann::json summary_json(const Scenario& scenario, const MissionResult& result);
[[nodiscard]] std::string trajectory_csv(const MissionResult& result);
//! A short human-readable summary: P at the report times, MTTD, timings.
[[nodiscard]] std::string brief_report(const Scenario& scenario, const MissionResult& result);

//! Writes `content` to `path` atomically: a temporary file beside it, then a rename.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

//! Belief heat map with the path flown up to the snapshot (like the paper's Fig. 4a–d).
void draw_belief_figure(const std::filesystem::path& png, const BeliefSnapshot& snapshot,
                        const MissionResult& result, const std::string& title);
//! 1 − q_k and p_k against time (Fig. 4e), and P_k against time (Fig. 4f), in one figure.
void draw_detection_curves(const std::filesystem::path& png, const MissionResult& result,
                           const std::string& title);
//! P_k of several named runs on one axis (like the paper's Fig. 5c and Fig. 8). No run may be null.
void draw_pod_comparison(const std::filesystem::path& png,
                         const std::vector<std::pair<std::string, const MissionResult*>>& runs,
                         const std::string& title);

//! Empirical detection by time, with its confidence band, against the filter's P_k.
void draw_evaluation_figure(const std::filesystem::path& png, const Evaluation& evaluation,
                            const std::string& title);
//! The evaluation as JSON: per-step times, predicted and empirical P with the band, restricted MTTD.
[[nodiscard]] nlohmann::json evaluation_json(const Scenario& scenario, const Evaluation& evaluation,
                                             const TrialOptions& options);

//! An output directory that holds files and may not be replaced (no --force).
class OutputExists : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Throws OutputExists if `dir` exists and is not empty, unless `force`.
void check_output_directory(const std::filesystem::path& dir, bool force);

//! Writes summary.json, trajectory.csv and the figures into `dir`. Everything is written into a
//! staging folder beside it first and moved into place at the end, so an existing `dir` is either
//! left as it was or replaced whole, never half-overwritten.
void write_mission_outputs(const std::filesystem::path& dir, const Scenario& scenario,
                           const MissionResult& result);

}  // namespace castaway
