#pragma once
//! A search scenario: validated values read from a YAML file (format: docs/scenario.md).

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/field.hpp"
#include "castaway/core/grid.hpp"
#include "castaway/core/kernel.hpp"
#include "castaway/core/leeway.hpp"
#include "castaway/core/leeway_drift.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/sensor.hpp"
#include "castaway/core/vehicle.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/utc_time.hpp"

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

//! The parameters of one sensor model, of any type P that names its model (P::Model, built from
//! P) and validates itself (P::validate()): a new sensor model needs no change here.
class SensorParameters {
 public:
  template <class P>
  requires requires(const P& p) {
    typename P::Model;
    p.validate();
  }
  SensorParameters(P parameters)  // NOLINT(google-explicit-constructor): as a variant converts
      : held_(std::make_unique<Held<P>>(std::move(parameters))) {}
  SensorParameters(const SensorParameters& other) : held_(other.held_ ? other.held_->copy() : nullptr) {}
  SensorParameters& operator=(const SensorParameters& other) {
    if (this != &other) held_ = other.held_ ? other.held_->copy() : nullptr;
    return *this;
  }
  SensorParameters(SensorParameters&&) noexcept = default;
  SensorParameters& operator=(SensorParameters&&) noexcept = default;
  ~SensorParameters() = default;

  //! The parameters, when they are of type P; nullptr otherwise.
  template <class P>
  [[nodiscard]] P* get_if() {
    auto* held = dynamic_cast<Held<P>*>(held_.get());
    return held ? &held->value : nullptr;
  }
  template <class P>
  [[nodiscard]] const P* get_if() const {
    const auto* held = dynamic_cast<const Held<P>*>(held_.get());
    return held ? &held->value : nullptr;
  }
  //! The parameters as P; throws std::invalid_argument when they are of another type.
  template <class P>
  [[nodiscard]] P& get() {
    if (P* p = get_if<P>()) return *p;
    throw std::invalid_argument("sensor: the parameters are of another sensor model");
  }
  template <class P>
  [[nodiscard]] const P& get() const {
    if (const P* p = get_if<P>()) return *p;
    throw std::invalid_argument("sensor: the parameters are of another sensor model");
  }
  //! The model these parameters describe; throws std::invalid_argument as its validate() does.
  [[nodiscard]] std::unique_ptr<SensorModel> make() const {
    if (!held_) throw std::invalid_argument("sensor: no parameters (a moved-from value)");
    return held_->make();
  }

 private:
  struct Base {
    virtual ~Base() = default;
    [[nodiscard]] virtual std::unique_ptr<Base> copy() const = 0;
    [[nodiscard]] virtual std::unique_ptr<SensorModel> make() const = 0;
  };
  template <class P>
  struct Held final : Base {
    explicit Held(P p) : value(std::move(p)) {}
    [[nodiscard]] std::unique_ptr<Base> copy() const override { return std::make_unique<Held>(value); }
    [[nodiscard]] std::unique_ptr<SensorModel> make() const override {
      return std::make_unique<typename P::Model>(value);
    }
    P value;
  };
  std::unique_ptr<Base> held_;
};

struct SensorSpec {
  SensorParameters model = RadarParameters{};
  double threshold = DetectionTable::kDefaultThreshold;  //!< likelihood neglected below this
};

//! The paper's stationary target.
struct StationaryTargetSpec {};

//! A constant drift with Gaussian diffusion: the displacement over dt is N(velocity dt, diffusion dt).
struct DriftDiffusionSpec {
  //! Limits of validate(): no drifting object moves at 100 m/s; a diffusion of 10^6 m²/s spreads
  //! it by a kilometre every second.
  static constexpr double kMaxSpeed = 100.0;       //!< of each velocity component and the speed [m/s]
  static constexpr double kMaxDiffusion = 1e6;     //!< of each diffusion entry [m²/s]
  std::array<double, 2> velocity{0.0, 0.0};        //!< drift {east, north} [m/s]
  std::array<double, 3> diffusion{0.0, 0.0, 0.0};  //!< covariance added per second {xx, xy, yy} [m²/s]
  //! Throws std::invalid_argument naming the field: finite velocity, positive semi-definite diffusion.
  void validate() const;
};

//! A wind or a surface current of a leeway target (target.wind, target.current): the field the
//! models sample and how outputs describe it.
struct FieldSpec {
  //! Limit of the keys' vectors (constant, series, fallback): each component and the speed [m/s]
  //! (the strongest gust measured at the surface is 113 m/s).
  static constexpr double kMaxSpeed = 150.0;
  //! The field in the local frame's axes (x east, y north) on the mission clock [m/s]. A file's is
  //! read when the scenario is, and its coverage of the search checked then.
  std::shared_ptr<const VectorField> field;
  //! Where it comes from, for outputs: "file arome.nc: x_wind_10m, y_wind_10m", "constant 0.2 m/s
  //! towards 45°", "series of 3 values from 2016-01-14T00:00:00Z to 2016-01-14T02:00:00Z".
  std::string summary;
  std::string file;  //!< the file as resolved (relative to the scenario file's folder); empty for none
  //! The value given outside the field's coverage [m/s] (frame axes); empty: outside is an error.
  std::optional<std::array<double, 2>> fallback;
};

//! A drifting object by its leeway class, through wind and current fields that vary over the area
//! and the hours (LeewayDrift; its drift starts at the prior's time, −Scenario::prior_age).
struct LeewaySpec {
  LeewayParameters leeway;  //!< the object class and its jibing rate [1/s]
  //! How often the belief is moved (LeewayDriftParameters::prediction_interval) [s].
  double prediction_interval = LeewayDriftParameters{}.prediction_interval;
  FieldSpec wind;                    //!< the 10 m wind: required
  std::optional<FieldSpec> current;  //!< the surface current; empty: none
};

//! How the target moves between scans, and how the prediction convolves the belief.
struct MotionSpec {
  std::variant<StationaryTargetSpec, WindDrift, DriftDiffusionSpec, LeewaySpec> model =
      StationaryTargetSpec{};
  //! Ignored for a stationary target and for leeway (which has no kernel).
  ConvolutionMethod convolution = ConvolutionMethod::automatic;
  //! The grid moves with the mean drift, so a long drift needs no larger grid (KernelMotion).
  bool follow_drift = true;
  [[nodiscard]] bool is_stationary() const { return std::holds_alternative<StationaryTargetSpec>(model); }
};

//! Which way a compass bearing points for a drifting target.
enum class BearingConvention {
  drift_towards,  //!< oceanographic: where the target drifts to
  wind_from,      //!< meteorological: where the wind blows from (the target drifts the other way)
};

//! A compass bearing [deg, clockwise from north] as the drift direction of WindDrift: "drift towards",
//! counter-clockwise from east [rad], in [−π, π]. The math angle is 90° − B for a drift towards B,
//! and 90° − (B + 180°) for a wind from B: wind from 225° (south-west) is drift towards 45°, π/4.
[[nodiscard]] double drift_direction_from_bearing(double bearing_deg, BearingConvention convention);

//! The random-walk baseline (RandomWalkPlanner).
struct RandomWalkSpec {
  std::uint64_t seed = 1;
  int hold = 10;  //!< steps each random turn rate is held, >= 1
};

//! A pattern's datum, orientation and half_extent are resolved when the scenario is read (the
//! defaults follow the prior and the target's drift, docs/scenario.md); a track_spacing of 0 is the
//! sweep width, resolved by the planner at run time.
struct PlannerSpec {
  std::variant<GreedyOptions, PiecewiseConstantOptions, PatternOptions, RandomWalkSpec> options =
      GreedyOptions{};
};

//! One aircraft of the team (the `vehicles:` list): its airframe, start, sensor and hours.
struct VehicleSpec {
  std::string name = "vehicle";  //!< a label in outputs, unique in the team
  VehicleParameters vehicle;
  Pose start{-900.0, -900.0, 0.0};
  std::optional<SensorSpec> sensor;  //!< its own sensor; empty: the scenario's `sensor`
  double launch_time = 0.0;          //!< [s] from the start of the mission
  double endurance = std::numeric_limits<double>::infinity();  //!< [s] from its launch
  //! Its altitude [m], for the no-fly zones' bands; empty: altitude_of()'s default.
  std::optional<double> altitude;
};

//! How the team plans (team.planning).
enum class TeamPlanning {
  centralised,    //!< one shared belief, the planner plans for the whole team
  decentralised,  //!< each vehicle its own belief and plan, with what the links (`comms`) bring
  independent,    //!< each vehicle its own belief from its own scans only: no communication at all
};

[[nodiscard]] std::string to_string(TeamPlanning planning);

//! The team's section (`team:`) and its links (`comms:`).
struct TeamSpec {
  double separation = SearchProblem::kDefaultSeparation;  //!< [m]; 0 disables
  TeamPlanning planning = TeamPlanning::centralised;
  Communication comms;  //!< for decentralised planning
};

//! The coast (`coast:`): land read from a GeoJSON file.
struct CoastSpec {
  std::string file;                  //!< as the scenario wrote it (relative to the scenario file's folder)
  std::shared_ptr<const Area> land;  //!< its polygons in the local frame
};

//! The files a geographic search writes beside its summary (`outputs:`, docs/outputs.md): each is
//! written when its flag is set and the scenario has positions on the Earth (Scenario::origin);
//! without them none is written (and a file asking for one is refused).
struct OutputSpec {
  //! Limits of validate().
  static constexpr double kMinRouteTolerance = 0.01;     //!< [m] (RouteOptions::kMinTolerance)
  static constexpr double kMaxRouteTolerance = 10000.0;  //!< [m]
  static constexpr double kMaxMapFrames = 1000;          //!< NetCDF frames, with the report times
  bool geojson = true;  //!< search.geojson: paths, routes, datum, 50/90/95 % regions (RFC 7946)
  bool kml = true;      //!< search.kml: the same for Google Earth, with the map as ground overlays
  bool netcdf = true;   //!< probability.nc: the map over time (CF-1.8)
  bool routes = true;   //!< route_<vehicle>.plan and .waypoints: each aircraft's route for its autopilot
  //! The most a thinned route may stray from the planned path [m] (RouteOptions::tolerance).
  double route_tolerance = 25.0;
  //! The NetCDF map's frames: every map_interval [s] of the mission, besides the report and
  //! snapshot times; 0: at those times only.
  double map_interval = 600.0;
  //! Throws std::invalid_argument naming OutputSpec.route_tolerance (in [kMinRouteTolerance,
  //! kMaxRouteTolerance]) or OutputSpec.map_interval (0 or positive and finite).
  void validate() const;
  [[nodiscard]] bool any() const { return geojson || kml || netcdf || routes; }
};

struct Scenario {
  std::string name = "paper-static-greedy";
  std::string description;
  std::string source = "<scenario built in code>";  //!< file the scenario came from
  std::string text;                                 //!< the YAML as read, echoed in outputs
  Grid grid;
  Prior prior = GaussianPrior{};
  SensorSpec sensor;
  MotionSpec motion;
  //! The one vehicle of the `vehicle:` key, flying the scenario's sensor, when `vehicles` is empty.
  VehicleParameters vehicle;
  Pose start{-900.0, -900.0, 0.0};
  //! The team of the `vehicles:` key; empty: the one `vehicle`.
  std::vector<VehicleSpec> vehicles;
  TeamSpec team;
  PlannerSpec planner;
  double duration = 300.0;                                  //!< [s]
  double dt = 1.0;                                          //!< scan period [s]
  std::vector<double> report_times{25, 60, 120, 180, 300};  //!< P_t printed and plotted [s]
  std::vector<double> snapshot_times{25, 60, 180, 300};     //!< belief maps drawn [s]
  //! mission.prediction_drift [cells] and mission.max_scans_per_prediction: the prediction blocks.
  FilterOptions filter;
  //! The origin of the local metric frame (x east, y north [m]) that geographic positions were
  //! converted into: geography.origin, else the prior's geographic mean or datum position; empty
  //! when the file gives no geographic position and no origin.
  std::optional<geo::GeoPoint> origin;
  //! mission.start_time: the instant of the mission clock's zero (the start of the first scan's
  //! period); empty when not given.
  std::optional<geo::UtcTime> start_time;
  //! prior.time: the instant the prior describes (the datum's time); empty when not given.
  std::optional<geo::UtcTime> prior_time;
  //! start_time − prior_time [s] (SearchProblem::prior_age): the prior is predicted over it before
  //! the first scan; 0 without times.
  double prior_age = 0.0;
  //! prior.distress_until − prior.time [s] (SearchProblem::distress_window): the object began to
  //! drift at a time uniform between the two; 0 without prior.distress_until.
  double distress_window = 0.0;
  //! vehicle.altitude [m]: the one vehicle's altitude; empty: altitude_of()'s default.
  std::optional<double> altitude;
  //! `coast`: the land, whose prior mass is removed (SearchProblem::land); empty: no coast.
  std::optional<CoastSpec> coast;
  //! `no_fly_zones`: areas the vehicles must not enter (SearchProblem::no_fly).
  std::vector<NoFlyZone> no_fly;
  //! `outputs`: the geographic files written beside the summary.
  OutputSpec outputs;
  //! Whether positions on the Earth are known, so that the geographic outputs can be written.
  [[nodiscard]] bool geographic() const { return origin.has_value(); }
};

//! The times at which the geographic outputs need the belief [s]: the report and snapshot times and,
//! for the NetCDF map, every outputs.map_interval, one a scan, sorted; empty when the scenario writes
//! no geographic output.
[[nodiscard]] std::vector<double> output_times(const Scenario& scenario);

//! Parses and validates a scenario. `source` names the input in messages, and its folder is where
//! the paths of `file:` keys are relative to (the current directory for a bare name).
[[nodiscard]] Scenario parse_scenario(const std::string& text, const std::string& source);
[[nodiscard]] Scenario load_scenario_file(const std::string& path);
//! The paper's stationary-target scenario: greedy, 300 s (examples/paper-static-greedy.yaml).
[[nodiscard]] Scenario paper_scenario();
[[nodiscard]] const std::string& paper_scenario_text();

//! The team as it flies: `vehicles`, or the one `vehicle` (named "vehicle") when it is empty.
[[nodiscard]] std::vector<VehicleSpec> team_of(const Scenario& scenario);
//! The sensor a vehicle of the team flies: its own, or the scenario's.
[[nodiscard]] const SensorSpec& sensor_of(const Scenario& scenario, const VehicleSpec& vehicle);
//! The altitude a vehicle of the team flies at [m] (Searcher::altitude): its own, else its radar's
//! (RadarParameters::altitude), else Searcher::kDefaultAltitude.
[[nodiscard]] double altitude_of(const Scenario& scenario, const VehicleSpec& vehicle);

[[nodiscard]] std::unique_ptr<SensorModel> make_sensor(const Scenario& scenario);
//! StationaryTarget, KernelMotion for a drifting target, or LeewayDrift for a leeway target
//! (drifting from the prior's time, −prior_age); throws std::invalid_argument (naming the field of
//! `target`) for invalid motion parameters set in code.
[[nodiscard]] std::unique_ptr<MotionModel> make_motion(const Scenario& scenario);
[[nodiscard]] std::unique_ptr<Planner> make_planner(const Scenario& scenario);

//! A scenario ready to fly: the search problem (prior, motion, the team and the mission's
//! timing, without progress or stop), the sensor models and the planner.
struct PreparedScenario {
  SearchProblem problem;
  std::shared_ptr<const SensorModel> sensor;                //!< of the first vehicle
  std::vector<std::shared_ptr<const SensorModel>> sensors;  //!< of each vehicle
  std::unique_ptr<Planner> planner;
  std::optional<geo::GeoPoint> origin;     //!< Scenario::origin: the local frame's origin
  std::optional<geo::UtcTime> start_time;  //!< Scenario::start_time: the mission clock's zero
  [[nodiscard]] const Belief& prior() const { return problem.prior; }
  [[nodiscard]] const MotionModel& motion() const { return *problem.motion; }
  [[nodiscard]] const DetectionTable& detection() const { return *problem.searchers.front().detection; }
};
//! Builds the prior belief (less its mass on the coast's land: SearchProblem::prior_on_land), the
//! models, the team and the planner; throws ScenarioError (line 0) for what parsing would refuse: a
//! value outside its model's range, a start outside the grid or inside a no-fly zone, report or
//! snapshot times outside the mission or two on one scan, a prior with no mass on the grid or all
//! of it on land, a pattern whose legs cross a no-fly zone.
[[nodiscard]] PreparedScenario prepare(const Scenario& scenario);
//! Names of the planners `with_named_planner` knows.
[[nodiscard]] const std::vector<std::string>& planner_names();
//! The scenario with its planner replaced by a named one with default settings, laid by the
//! default placement rules (patterns at the prior's mean, along the drift, over 2 σ; docs/scenario.md):
//! greedy; receding_horizon (3 turn rates of 10 s, replanned every 10 s, 300 evaluations a plan);
//! piecewise_constant (up to 12 blocks of 10 s over the whole search, open loop); expanding_square;
//! sector; parallel_track; lawnmower; random_walk. Throws std::invalid_argument for another name.
[[nodiscard]] Scenario with_named_planner(const Scenario& scenario, const std::string& name);

//! The scenario's mission timing: duration, dt and snapshot times (no progress, no stop).
[[nodiscard]] MissionOptions mission_options(const Scenario& scenario);

//! Runs the scenario's mission; `stop`, when raised, ends it early (MissionOptions::stop).
[[nodiscard]] MissionResult run_scenario(const Scenario& scenario,
                                         std::function<void(const MissionProgress&)> progress = {},
                                         const std::atomic<bool>* stop = nullptr);

}  // namespace castaway
