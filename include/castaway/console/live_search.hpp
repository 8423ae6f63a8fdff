#pragma once
//! A search run live, with its coordinator in the loop (castaway serve): the scenario's mission
//! flown step by step (Mission), the operator's inputs applied at the step boundaries they were
//! given for, in the order they were taken, and every input kept in a log on disk from which the
//! search replays to the same state. The HTTP service (apps/castaway/serve.cpp) wraps it; this
//! class has no threads and no network: it is what the service's tests replay.

#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "castaway/core/mission.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/scenario/operator_input.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {

//! Where an aircraft of a live search stands.
enum class SearcherStatus { waiting, searching, ended, home, removed };
[[nodiscard]] std::string to_string(SearcherStatus status);

//! An input the search took: its number, the step boundary it applies at, and what it is.
struct AcceptedInput {
  long long id = 0;
  //! It applies after this many scans, before the next: the first boundary at or after its time.
  int apply_at_step = 0;
  std::string json;  //!< the input as it was sent
  OperatorInput input;
  //! After it was applied: what it did ("removed 0.32 of the belief"), or why it could not be
  //! ("not applied: ...": the search had changed, as a vehicle already removed).
  std::optional<std::string> outcome;
};

//! The log of a live search: JSON lines, a header first (the scenario's name and text), then one
//! record per accepted input (`{"id", "apply_at_step", "input": the JSON sent}`) and clock records
//! ({"clock": k}: k scans flown). Inputs are flushed and synced to disk as they are taken.
class InputLog {
 public:
  //! What a log holds.
  struct Contents {
    std::string scenario_name;
    std::string scenario_text;
    std::vector<AcceptedInput> inputs;  //!< in the order taken (their JSON, id and step; not parsed)
    int clock = 0;                      //!< the most scans logged as flown
  };
  //! Reads the log at `path`. Throws std::runtime_error naming the file and line for a log that
  //! cannot be read or is not one (a last line cut short by a crash is ignored).
  [[nodiscard]] static Contents read(const std::filesystem::path& path);
  //! Starts a new log at `path` (which must not exist) with its header, or, with `append`, continues
  //! one. Throws std::runtime_error when it cannot be written.
  InputLog(const std::filesystem::path& path, const Scenario& scenario, bool append);
  void input(const AcceptedInput& input);  //!< appended, flushed and synced
  void clock(int step);                    //!< appended and flushed
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  void write_line(const std::string& line, bool sync);
  std::filesystem::path path_;
  int fd_ = -1;
  std::shared_ptr<void> closer_;
};

struct LiveOptions {
  //! The most belief maps kept for looking back (one every total_steps / kept_beliefs steps).
  int kept_beliefs = 200;
  //! Whether fly_step() makes the maps it keeps itself; false: its caller does, with keep_due(),
  //! belief_frame() and keep() (a service that builds views outside its lock).
  bool keep_inline = true;
  //! The most inputs taken and not yet applied.
  std::size_t max_pending = 100;
};

class LiveSearch {
 public:
  //! Prepares `scenario` (throws ScenarioError as prepare() does). A decentralised team is refused
  //! (std::invalid_argument): the console plans centrally. With `log`, every input taken and the
  //! clock are written to it.
  explicit LiveSearch(Scenario scenario, LiveOptions options = {}, std::unique_ptr<InputLog> log = nullptr);
  //! The search of `scenario` replayed from a log's contents: its inputs taken again with their
  //! ids and steps, and flown to the log's clock; the log then continues in `log`. Throws
  //! ScenarioError when the log is of another scenario.
  static LiveSearch replay(Scenario scenario, const InputLog::Contents& contents, LiveOptions options = {},
                           std::unique_ptr<InputLog> log = nullptr);
  ~LiveSearch();
  LiveSearch(LiveSearch&&) noexcept;
  LiveSearch& operator=(LiveSearch&&) noexcept;

  //! From now on, every input taken and the clock are written to `log`.
  void log_to(std::unique_ptr<InputLog> log) { log_ = std::move(log); }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const Mission& mission() const { return *mission_; }
  [[nodiscard]] int step() const { return mission_->step(); }
  [[nodiscard]] bool done() const { return mission_->done(); }
  [[nodiscard]] double time() const { return step() * scenario_.dt; }

  //! Reads `json` as an operator input (parse_operator_input), checks it against the search now
  //! (its time not passed, a position on the grid, a name of the team, a new name), gives it the
  //! next number and step boundary, logs it and queues it. Throws ScenarioError (source
  //! "request") naming the field and the constraint, and std::length_error when max_pending
  //! inputs wait already; nothing changes then.
  const AcceptedInput& accept(std::string_view json);
  //! Flies one step: the inputs due at this boundary first, in order; a plan when needed; advance,
  //! predict, observe. Returns the inputs applied (nothing when the mission is over).
  std::vector<const AcceptedInput*> fly_step();
  //! Applies the inputs due now without flying (for a mission whose last step is flown).
  std::vector<const AcceptedInput*> apply_due();

  [[nodiscard]] SearcherStatus status(std::size_t searcher) const;
  //! The current plan: the step boundary it was made at and the steps it commands (0 before the
  //! first; held past its end).
  [[nodiscard]] int plan_step() const { return plan_step_; }
  [[nodiscard]] int plan_steps() const {
    return plan_.controls.empty() ? 0 : static_cast<int>(plan_.controls.front().size());
  }
  [[nodiscard]] const std::deque<AcceptedInput>& inputs() const { return inputs_; }
  [[nodiscard]] std::size_t pending() const;
  //! The belief now, normalised.
  [[nodiscard]] Belief belief() const { return mission_->filter().normalized_belief(); }
  //! Where each searcher's current plan takes it from now [m], one point a step (the start first);
  //! a searcher sent home heads straight for its start.
  [[nodiscard]] std::vector<std::vector<std::array<double, 2>>> planned_paths() const;

  //! The belief after a step, normalised: what a map view is made of.
  struct BeliefFrame {
    int step = 0;
    double time = 0.0;
    Belief belief;
  };
  [[nodiscard]] BeliefFrame belief_frame() const { return {step(), time(), belief()}; }
  //! Whether the map now is one to keep and is not kept yet (without keep_inline).
  [[nodiscard]] bool keep_due() const {
    return kept_.empty() || (kept_.rbegin()->first != step() && (step() % keep_every_ == 0 || done()));
  }
  //! Keeps `view` (belief_view of the frame of `step`) for looking back.
  void keep(int step, std::shared_ptr<const nlohmann::json> view) { kept_[step] = std::move(view); }
  //! A frame's map as the console reads it; `exact`: cells as base64 float64 (for comparisons)
  //! instead of uint16.
  [[nodiscard]] static nlohmann::json belief_view(const BeliefFrame& frame, bool exact = false);
  //! The kept map at or before `step` (null when none is, or the step is now or later).
  [[nodiscard]] std::shared_ptr<const nlohmann::json> kept_view(int step) const;

  // Views for the console (docs/console-api.md).
  [[nodiscard]] nlohmann::json scenario_view() const;
  [[nodiscard]] nlohmann::json state_view() const;
  //! The map now, or the kept map at or before `step`; `exact`: cells as base64 float64 (for
  //! comparisons) instead of uint16.
  [[nodiscard]] nlohmann::json belief_view(std::optional<int> step = {}, bool exact = false) const;
  [[nodiscard]] nlohmann::json history_view() const;
  [[nodiscard]] static nlohmann::json input_record(const AcceptedInput& input);

  //! Downloads: a searcher's route (flown and planned) as a QGroundControl plan and a waypoint list;
  //! the search so far as GeoJSON, KML and a CF NetCDF map. Throw std::invalid_argument for an
  //! unknown searcher or a scenario without positions on the Earth.
  [[nodiscard]] std::string route_plan(const std::string& searcher) const;
  [[nodiscard]] std::string route_waypoints(const std::string& searcher) const;
  [[nodiscard]] std::string search_geojson() const;
  [[nodiscard]] std::string search_kml() const;
  [[nodiscard]] std::string belief_netcdf() const;

 private:
  struct Kept;
  void keep_belief();
  std::string apply(const OperatorInput& input);
  void check(const OperatorInput& input) const;
  std::vector<const AcceptedInput*> apply_due_inputs();
  [[nodiscard]] std::size_t searcher_index(const std::string& name) const;
  [[nodiscard]] const geo::LocalFrame& frame() const;

  Scenario scenario_;
  LiveOptions options_;
  PreparedScenario prepared_;
  std::unique_ptr<Mission> mission_;
  std::unique_ptr<InputLog> log_;
  std::optional<geo::LocalFrame> frame_;
  std::deque<AcceptedInput> inputs_;  // every input taken, in order
  std::size_t next_due_ = 0;          // inputs_[next_due_...] are not yet applied
  long long next_id_ = 1;
  std::vector<bool> removed_, home_;
  Plan plan_;
  int plan_step_ = 0;
  int keep_every_ = 1;
  std::map<int, std::shared_ptr<const nlohmann::json>> kept_;  // step → its belief view
};

}  // namespace castaway
