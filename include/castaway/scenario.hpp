#pragma once
//! A search scenario: validated values read from a YAML file (format: docs/scenario.md).

#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "castaway/grid.hpp"
#include "castaway/mission.hpp"
#include "castaway/planner.hpp"
#include "castaway/prior.hpp"
#include "castaway/sensor.hpp"
#include "castaway/vehicle.hpp"

namespace castaway {

//! A scenario that cannot be used, located as precisely as the input allows.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, std::string constraint);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }  //!< 1-based; 0 when unknown
  [[nodiscard]] const std::string& key() const { return key_; }
  [[nodiscard]] const std::string& constraint() const { return constraint_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string constraint_;
};

struct SensorSpec {
  std::variant<RadarParameters, DiscParameters> model = RadarParameters{};
  double threshold = DetectionTable::kDefaultThreshold;  //!< likelihood neglected below this
};

enum class TargetMotion { stationary };

struct PlannerSpec {
  std::variant<GreedyOptions, PiecewiseConstantOptions> options = GreedyOptions{};
};

struct Scenario {
  std::string name = "paper-static-greedy";
  std::string description;
  std::string source = "<embedded paper scenario>";  //!< file the scenario came from
  std::string text;                                  //!< the YAML as read, echoed in outputs
  Grid grid;
  Prior prior = GaussianPrior{};
  SensorSpec sensor;
  TargetMotion motion = TargetMotion::stationary;
  VehicleParameters vehicle;
  Pose start{-900.0, -900.0, 0.0};
  PlannerSpec planner;
  double duration = 300.0;                            //!< [s]
  double dt = 1.0;                                    //!< scan period [s]
  std::vector<double> report_times{25, 60, 120, 180, 300};  //!< P_t printed and plotted [s]
  std::vector<double> snapshot_times{25, 60, 180, 300};      //!< belief maps drawn [s]
};

//! Parses and validates a scenario. `source` names the input in messages.
[[nodiscard]] Scenario parse_scenario(const std::string& text, const std::string& source);
[[nodiscard]] Scenario load_scenario_file(const std::string& path);
//! The paper's stationary-target scenario: greedy, 300 s (examples/paper-static-greedy.yaml).
[[nodiscard]] Scenario paper_scenario();
[[nodiscard]] const std::string& paper_scenario_text();

[[nodiscard]] std::unique_ptr<SensorModel> make_sensor(const Scenario& scenario);
[[nodiscard]] std::unique_ptr<MotionModel> make_motion(const Scenario& scenario);
[[nodiscard]] std::unique_ptr<Planner> make_planner(const Scenario& scenario);

struct PreparedScenario {
  Belief prior;
  std::shared_ptr<const MotionModel> motion;
  std::shared_ptr<const SensorModel> sensor;
  std::shared_ptr<const DetectionTable> detection;
  std::unique_ptr<Planner> planner;
};
//! Builds the prior belief, the models and the planner; throws ScenarioError (line 0) if the
//! prior puts no mass on the grid.
[[nodiscard]] PreparedScenario prepare(const Scenario& scenario);
//! Runs the scenario's mission.
[[nodiscard]] MissionResult run_scenario(const Scenario& scenario,
                                         std::function<void(const MissionProgress&)> progress = {});

}  // namespace castaway
