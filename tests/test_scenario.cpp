// Scenario files: every bad input is reported at its file, line and key; the examples and the
// embedded paper scenario parse to the documented values.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "castaway/scenario/scenario.hpp"
#include "castaway/scenario/scenario_keys.hpp"

namespace castaway {
namespace {

// ---------------------------------------------------------------------------------------------
// Bad inputs, one case each

struct BadInput {
  const char* name;
  const char* yaml;
  int line;         //!< expected ScenarioError::line(), 0 = unknown
  const char* key;  //!< expected ScenarioError::key()
};

void PrintTo(const BadInput& input, std::ostream* os) { *os << input.name; }

class ScenarioBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(ScenarioBadInput, IsReportedAtItsLineAndKey) {
  const BadInput& input = GetParam();
  try {
    (void)parse_scenario(input.yaml, "bad.yaml");
    FAIL() << "no ScenarioError for:\n" << input.yaml;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), input.line) << what;
    EXPECT_EQ(e.key(), input.key) << what;
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_FALSE(e.constraint().empty());
    const std::string location =
        input.line > 0 ? "bad.yaml:" + std::to_string(input.line) + ": " : "bad.yaml: ";
    EXPECT_EQ(what.rfind(location, 0), 0u) << what;
    if (*input.key != '\0') {
      EXPECT_NE(what.find(std::string(input.key) + ": "), std::string::npos) << what;
    }
  }
}

const BadInput kBadInputs[] = {
    // Unknown keys, at every level.
    {"UnknownTopLevelKey", "name: x\ncolour: red\n", 2, "colour"},
    {"UnknownNestedKey", "sensor:\n  type: radar\n  altitud: 250\n", 3, "sensor.altitud"},
    {"UnknownKeyForPriorType", "prior:\n  type: rectangle\n  sigma: 5\n", 3, "prior.sigma"},
    {"UnknownKeyForDiscSensor", "sensor:\n  type: disc\n  altitude: 250\n", 3, "sensor.altitude"},
    {"UnknownStartKey", "vehicle:\n  start: {x: 0, y: 0, heading: 0}\n", 2, "vehicle.start.heading"},
    {"UnknownMixtureComponentKey",
     "prior:\n  type: mixture\n  components:\n    - {weight: 1, sigma: 100, spread: 2}\n", 4,
     "prior.components[0].spread"},
    {"PiecewiseKeyForGreedyPlanner", "planner:\n  type: greedy\n  parameters: 12\n", 3, "planner.parameters"},
    {"DuplicateKey", "sensor:\n  altitude: 250\n  altitude: 300\n", 3, "sensor.altitude"},
    // Wrong types.
    {"StringForNumber", "sensor:\n  altitude: abc\n", 2, "sensor.altitude"},
    {"QuotedNumber", "vehicle:\n  speed: \"50\"\n", 2, "vehicle.speed"},
    {"MappingForNumber", "vehicle:\n  speed: {value: 50}\n", 2, "vehicle.speed"},
    {"EmptyValueForNumber", "sensor:\n  altitude:\n", 2, "sensor.altitude"},
    {"ScalarWhereListExpected", "mission:\n  report_times: 30\n", 2, "mission.report_times"},
    {"MappingWhereListExpected", "prior:\n  mean: {x: 0, y: 0}\n", 2, "prior.mean"},
    {"PointOfThreeNumbers", "prior:\n  mean: [0, 0, 0]\n", 2, "prior.mean"},
    {"ListWhereMappingExpected", "grid: [1, 2]\n", 1, "grid"},
    {"ListForName", "name: [a, b]\n", 1, "name"},
    {"NonIntegerColumns", "grid:\n  columns: 160.5\n", 2, "grid.columns"},
    {"ExponentForRows", "grid:\n  rows: 1e2\n", 2, "grid.rows"},
    {"IntegerTooLarge", "grid:\n  columns: 99999999999\n", 2, "grid.columns"},
    // NaN and infinity, anywhere a number goes.
    {"NaN", "sensor:\n  alpha: .nan\n", 2, "sensor.alpha"},
    {"PlainNan", "vehicle:\n  speed: nan\n", 2, "vehicle.speed"},
    {"InfinityInList", "mission:\n  report_times: [30, .inf]\n", 2, "mission.report_times[1]"},
    {"InfinityInPoint", "prior:\n  mean: [-.inf, 0]\n", 2, "prior.mean[0]"},
    {"OverflowingNumber", "grid:\n  x_min: 1e999\n", 2, "grid.x_min"},
    // Out of range.
    {"NegativeCellSize", "grid:\n  cell_size: -25\n", 2, "grid.cell_size"},
    {"ZeroCellSize", "grid:\n  cell_size: 0\n", 2, "grid.cell_size"},
    {"ZeroColumns", "grid:\n  columns: 0\n", 2, "grid.columns"},
    {"TooManyCells", "grid:\n  columns: 100000\n  rows: 100000\n", 1, "grid"},
    {"ZeroTurnRate", "vehicle:\n  max_turn_rate: 0\n", 2, "vehicle.max_turn_rate"},
    {"NegativeTurnRate", "vehicle:\n  max_turn_rate: -1.1607\n", 2, "vehicle.max_turn_rate"},
    {"ZeroSpeed", "vehicle:\n  speed: 0\n", 2, "vehicle.speed"},
    {"SpeedAboveAirframeLimit", "vehicle:\n  speed: 50\n  max_speed: 40\n", 2, "vehicle.speed"},
    {"SpeedBelowAirframeLimit", "vehicle:\n  min_speed: 60\n", 1, "vehicle.speed"},
    {"PStdAboveOne", "sensor:\n  p_std: 1.5\n", 2, "sensor.p_std"},
    {"ThresholdTooLarge", "sensor:\n  threshold: 0.1\n", 2, "sensor.threshold"},
    {"ZeroRadarAltitude", "sensor:\n  altitude: 0\n", 2, "sensor.altitude"},
    {"RadarTooLowForItsReference", "sensor:\n  altitude: 10\n", 1, "sensor"},
    {"NegativeSeed", "planner:\n  type: piecewise_constant\n  seed: -1\n", 3, "planner.seed"},
    {"EliteFractionOne", "planner:\n  type: piecewise_constant\n  elite_fraction: 1\n", 3,
     "planner.elite_fraction"},
    {"ReplanBeyondHorizon",
     "planner:\n  type: piecewise_constant\n  parameters: 2\n  steps_per_parameter: 5\n  replan_period: 11\n",
     5, "planner.replan_period"},
    {"PlanningThresholdOne", "planner:\n  type: piecewise_constant\n  planning_threshold: 1\n", 3,
     "planner.planning_threshold"},
    {"NegativeRestarts", "planner:\n  type: piecewise_constant\n  restarts: -1\n", 3, "planner.restarts"},
    {"PlanningCellFactorZero", "planner:\n  type: piecewise_constant\n  planning_cell_factor: 0\n", 3,
     "planner.planning_cell_factor"},
    {"PlanningCellFactorTooLarge", "planner:\n  type: piecewise_constant\n  planning_cell_factor: 17\n", 3,
     "planner.planning_cell_factor"},
    {"PlanningCellFactorFraction", "planner:\n  type: piecewise_constant\n  planning_cell_factor: 1.5\n", 3,
     "planner.planning_cell_factor"},
    {"PlanningCellFactorForGreedy", "planner:\n  planning_cell_factor: 2\n", 2,
     "planner.planning_cell_factor"},
    {"CoarseSamplesTwo", "planner:\n  coarse_samples: 2\n", 2, "planner.coarse_samples"},
    {"UnknownPlannerType", "planner:\n  type: exhaustive\n", 2, "planner.type"},
    {"UnknownPatternName", "planner:\n  type: pattern\n  pattern: spiral\n", 3, "planner.pattern"},
    {"NegativeTrackSpacing", "planner:\n  type: pattern\n  track_spacing: -1\n", 3, "planner.track_spacing"},
    {"NegativeSectorRadius", "planner:\n  type: pattern\n  sector_radius: -5\n", 3, "planner.sector_radius"},
    {"HalfExtentWithAZero", "planner:\n  type: pattern\n  half_extent: [1000, 0]\n", 3,
     "planner.half_extent[1]"},
    {"HalfExtentOfOneNumber", "planner:\n  type: pattern\n  half_extent: [1000]\n", 3, "planner.half_extent"},
    {"UnknownKeyUnderPattern", "planner:\n  type: pattern\n  coarse_samples: 9\n", 3,
     "planner.coarse_samples"},
    {"OrientationNotANumber", "planner:\n  type: pattern\n  orientation_deg: north\n", 3,
     "planner.orientation_deg"},
    {"HoldZero", "planner:\n  type: random_walk\n  hold: 0\n", 3, "planner.hold"},
    {"NegativeRandomWalkSeed", "planner:\n  type: random_walk\n  seed: -2\n", 3, "planner.seed"},
    {"PatternKeyForRandomWalk", "planner:\n  type: random_walk\n  pattern: sector\n", 3, "planner.pattern"},
    {"UnknownObjective", "planner:\n  type: piecewise_constant\n  objective: fastest\n", 3,
     "planner.objective"},
    {"ReportTimeBeyondDuration", "mission:\n  duration: 120\n  report_times: [30, 60, 150]\n", 3,
     "mission.report_times[2]"},
    {"SnapshotTimeZero", "mission:\n  snapshot_times: [0, 60]\n", 2, "mission.snapshot_times[0]"},
    {"DtBeyondDuration", "mission:\n  duration: 10\n  dt: 20\n", 3, "mission.dt"},
    {"NegativeDuration", "mission:\n  duration: -300\n", 2, "mission.duration"},
    // Target motion.
    {"UnknownMotionType", "target:\n  motion: drifting\n", 2, "target.motion"},
    {"DriftKeyForStaticTarget", "target:\n  leeway: 0.03\n", 2, "target.leeway"},
    {"ConvolutionForStaticTarget", "target:\n  motion: static\n  convolution: fft\n", 3,
     "target.convolution"},
    {"BothDirectionKeys", "target:\n  motion: wind_drift\n  wind_from_deg: 225\n  drift_towards_deg: 45\n", 4,
     "target.drift_towards_deg"},
    {"BothDirectionKeysTowardsFirst",
     "target:\n  motion: wind_drift\n  drift_towards_deg: 45\n  wind_from_deg: 225\n", 4,
     "target.wind_from_deg"},
    {"NeitherDirectionKey", "target:\n  motion: wind_drift\n  leeway: 0.03\n", 1, "target"},
    {"NegativeLeeway", "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  leeway: -0.03\n", 4,
     "target.leeway"},
    {"ZeroLeeway", "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  leeway: 0\n", 4,
     "target.leeway"},
    {"NegativeDirectionSd", "target:\n  motion: wind_drift\n  wind_from_deg: 270\n  direction_sd_deg: -5\n",
     4, "target.direction_sd_deg"},
    {"DirectionSdAbove180", "target:\n  motion: wind_drift\n  wind_from_deg: 270\n  direction_sd_deg: 200\n",
     4, "target.direction_sd_deg"},
    {"ZeroSpeedShape", "target:\n  motion: wind_drift\n  wind_from_deg: 270\n  speed_shape_b: 0\n", 4,
     "target.speed_shape_b"},
    {"ZeroMaxWindSpeed", "target:\n  motion: wind_drift\n  wind_from_deg: 270\n  max_wind_speed: 0\n", 4,
     "target.max_wind_speed"},
    {"NonNumericBearing", "target:\n  motion: wind_drift\n  wind_from_deg: SW\n", 3, "target.wind_from_deg"},
    {"InfiniteBearing", "target:\n  motion: wind_drift\n  drift_towards_deg: .inf\n", 3,
     "target.drift_towards_deg"},
    {"UnknownKeyForWindDrift", "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  drift_speed: 0.5\n",
     4, "target.drift_speed"},
    {"UnknownKeyForDriftDiffusion",
     "target:\n  motion: drift_diffusion\n  velocity: [0, 0]\n  diffusion: 1\n  leeway: 1\n", 5,
     "target.leeway"},
    {"FollowDriftYes", "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  follow_drift: yes\n", 4,
     "target.follow_drift"},
    {"FollowDriftQuoted",
     "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  follow_drift: \"true\"\n", 4,
     "target.follow_drift"},
    {"FollowDriftForStaticTarget", "target:\n  follow_drift: true\n", 2, "target.follow_drift"},
    {"UnknownConvolution", "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  convolution: gpu\n", 4,
     "target.convolution"},
    {"VelocityAndDriftSpeed",
     "target:\n  motion: drift_diffusion\n  velocity: [0.5, 0]\n  drift_speed: 0.5\n  diffusion: 1\n", 4,
     "target.drift_speed"},
    {"VelocityAndDriftDirection",
     "target:\n  motion: drift_diffusion\n  drift_towards_deg: 90\n  velocity: [0.5, 0]\n  diffusion: 1\n", 4,
     "target.velocity"},
    {"DriftSpeedWithoutDirection", "target:\n  motion: drift_diffusion\n  drift_speed: 0.5\n  diffusion: 1\n",
     3, "target.drift_speed"},
    {"DriftDirectionWithoutSpeed",
     "target:\n  motion: drift_diffusion\n  drift_towards_deg: 90\n  diffusion: 1\n", 3,
     "target.drift_towards_deg"},
    {"NegativeDriftSpeed",
     "target:\n  motion: drift_diffusion\n  drift_towards_deg: 90\n  drift_speed: -1\n  diffusion: 1\n", 4,
     "target.drift_speed"},
    {"NoDrift", "target:\n  motion: drift_diffusion\n  diffusion: 1\n", 1, "target"},
    {"NoDiffusion", "target:\n  motion: drift_diffusion\n  velocity: [0, 0]\n", 1, "target"},
    {"DiffusionAndCovariance",
     "target:\n  motion: drift_diffusion\n  velocity: [0, 0]\n  diffusion_covariance: [[1, 0], [0, 1]]\n"
     "  diffusion: 1\n",
     5, "target.diffusion"},
    {"NegativeDiffusion", "target:\n  motion: drift_diffusion\n  velocity: [0, 0]\n  diffusion: -1\n", 4,
     "target.diffusion"},
    {"NonPsdDiffusionCovariance",
     "target:\n  motion: drift_diffusion\n  velocity: [0, 0]\n  diffusion_covariance: [[1, 2], [2, 1]]\n", 4,
     "target.diffusion_covariance"},
    {"NegativeDiagonalDiffusionCovariance",
     "target:\n  motion: drift_diffusion\n  velocity: [0, 0]\n  diffusion_covariance: [[-1, 0], [0, 1]]\n", 4,
     "target.diffusion_covariance"},
    {"AsymmetricDiffusionCovariance",
     "target:\n  motion: drift_diffusion\n  velocity: [0, 0]\n  diffusion_covariance: [[1, 0.5], [0, 1]]\n",
     4, "target.diffusion_covariance"},
    {"SeparableForWindDrift",
     "target:\n  motion: wind_drift\n  drift_towards_deg: 45\n  convolution: separable\n", 4,
     "target.convolution"},
    {"SeparableForCorrelatedDiffusion",
     "target:\n  motion: drift_diffusion\n  velocity: [0, 0]\n  diffusion_covariance: [[2, 0.5], [0.5, 1]]\n"
     "  convolution: separable\n",
     5, "target.convolution"},
    // The start pose and the grid.
    {"StartOutsideGrid", "vehicle:\n  start: {x: 2500, y: 0, heading_deg: 0}\n", 2, "vehicle.start"},
    {"StartOnEastEdge", "vehicle:\n  start:\n    x: 2000\n    y: 0\n", 2, "vehicle.start"},
    {"DefaultStartOutsideMovedGrid", "grid:\n  x_min: 0\n  y_min: 0\n", 1, "vehicle.start"},
    {"MixedGridForms", "grid:\n  x_min: -2000\n  cell_size: 25\n  center: [0, 0]\n", 4, "grid.center"},
    {"MixedGridFormsCentredFirst", "grid:\n  width: 4000\n  rows: 160\n", 3, "grid.rows"},
    // Priors.
    {"UnknownPriorType", "prior:\n  type: cauchy\n", 2, "prior.type"},
    {"SigmaAndCovariance", "prior:\n  sigma: 500\n  covariance: [[250000, 0], [0, 250000]]\n", 3,
     "prior.covariance"},
    {"NegativeSigma", "prior:\n  sigma: -500\n", 2, "prior.sigma"},
    {"NonPositiveDefiniteCovariance", "prior:\n  covariance: [[1, 2], [2, 1]]\n", 2, "prior.covariance"},
    {"AsymmetricCovariance", "prior:\n  covariance: [[1, 0.5], [0, 1]]\n", 2, "prior.covariance"},
    {"CovarianceRowTooShort", "prior:\n  covariance: [[1, 0], [0]]\n", 2, "prior.covariance[1]"},
    {"PolygonWithTwoVertices", "prior:\n  type: polygon\n  vertices: [[0, 0], [100, 0]]\n", 3,
     "prior.vertices"},
    {"PolygonWithZeroArea", "prior:\n  type: polygon\n  vertices: [[0, 0], [100, 0], [200, 0]]\n", 3,
     "prior.vertices"},
    {"PolygonWithoutVertices", "prior:\n  type: polygon\n", 1, "prior"},
    {"MixtureWithZeroWeight",
     "prior:\n  type: mixture\n  components:\n    - {weight: 0, mean: [0, 0], sigma: 100}\n", 4,
     "prior.components[0].weight"},
    {"MixtureWithoutComponents", "prior:\n  type: mixture\n  components: []\n", 3, "prior.components"},
    {"RectangleInverted", "prior:\n  type: rectangle\n  min: [0, 0]\n  max: [0, 10]\n", 4, "prior.max"},
    {"PriorWithNoMassOnGrid", "name: far\nprior:\n  mean: [100000, 0]\n  sigma: 10\n", 2, "prior"},
    // The file as a whole.
    {"EmptyFile", "", 0, ""},
    {"CommentOnlyFile", "# nothing here\n", 0, ""},
    {"TopLevelList", "- name\n- grid\n", 1, ""},
    {"TopLevelScalar", "just words\n", 1, ""},
    {"YamlSyntaxError", "name: x\nsensor:\n  altitude: 250: 3\n", 3, ""},
    {"UnclosedFlowSequence", "mission:\n  report_times: [30, 60\n  dt: 1\n", 3, ""},
    {"TwoDocuments", "name: a\n---\nname: b\n", 3, ""},
    {"DirectiveThenTwoDocuments", "%YAML 1.2\n---\nname: a\n---\nname: b\n", 5, ""},
    // Tags castaway does not honour, and tags that contradict the value.
    {"BinaryTag", "name: !!binary aGVsbG8=\n", 1, "name"},
    {"CustomTagOnASection", "name: x\nsensor: !radar {type: radar}\n", 2, "sensor"},
    {"CustomTagInAList", "mission:\n  report_times: [60, !when 120]\n", 2, "mission.report_times[1]"},
    {"IntTagOnAFraction", "sensor:\n  altitude: !!int 2.5\n", 2, "sensor.altitude"},
    {"FloatTagOnAnInteger", "grid:\n  columns: !!float 160\n", 2, "grid.columns"},
    // Names and descriptions: labels, not paths or terminal commands.
    {"EmptyName", "name: \"\"\n", 1, "name"},
    {"NameWithEscapeCodes", "name: \"\\e[2Jgone\"\n", 1, "name"},
    {"NameWithNul", "name: \"a\\0b\"\n", 1, "name"},
    {"NameWithLineBreak", "name: \"a\\nb\"\n", 1, "name"},
    {"NameWithDirectionOverride", "name: \"a\\u202Eb\"\n", 1, "name"},
    {"DescriptionWithEscape", "description: \"ok\\nbut \\e[31m\"\n", 1, "description"},
    {"NotUtf8", "name: ok\n# caf\xe9\n", 2, ""},
    {"OverlongUtf8", "name: \xc0\xafx\n", 1, ""},
    {"Utf8Surrogate", "name: \xed\xa0\x80\n", 1, ""},
    // Times on the scans: one result a scan, and none before the first.
    {"ReportTimesOnOneScan", "mission:\n  report_times: [10.2, 10.7]\n", 2, "mission.report_times[1]"},
    {"SnapshotBeforeTheFirstScan", "mission:\n  dt: 2\n  snapshot_times: [1, 300]\n", 3,
     "mission.snapshot_times[0]"},
    // Ranges that keep the work and the numbers finite.
    {"DurationOverflowingTheScanCount", "mission:\n  duration: 4294967306\n", 2, "mission.duration"},
    {"HugeWind", "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  max_wind_speed: 1e15\n", 4,
     "target.max_wind_speed"},
    {"HugeLeeway", "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  leeway: 1e10\n", 4,
     "target.leeway"},
    {"TinyTurnRateTolerance", "planner:\n  turn_rate_tolerance: 1e-17\n", 2, "planner.turn_rate_tolerance"},
    {"HugeTurnRate", "vehicle:\n  max_turn_rate: 1e15\n", 2, "vehicle.max_turn_rate"},
    {"HugeDisc", "sensor:\n  type: disc\n  radius: 6e10\n", 3, "sensor.radius"},
    {"TinyTrackSpacing", "planner:\n  type: pattern\n  track_spacing: 1e-6\n  pattern: parallel_track\n", 3,
     "planner.track_spacing"},
    {"DriftingHorizonBeyondMemory",
     "grid: {center: [0, 0], width: 4000, height: 4000, cell_size: 4}\ntarget:\n  motion: wind_drift\n"
     "  drift_towards_deg: 90\n  max_wind_speed: 1\nplanner:\n  type: piecewise_constant\n  parameters: 100\n"
     "  steps_per_parameter: 3\n",
     6, "planner.parameters"},
    {"HugeHold", "planner:\n  type: random_walk\n  hold: 2147483647\n", 3, "planner.hold"},
    {"BowTiePolygon", "prior:\n  type: polygon\n  vertices: [[0, 0], [100, 100], [100, 0], [0, 100]]\n", 3,
     "prior.vertices"},
    {"PolygonRepeatingAVertex",
     "prior:\n  type: polygon\n  vertices: [[0, 0], [100, 0], [100, 0], [0, 100]]\n", 3, "prior.vertices"},
    {"PolygonFoldingBack", "prior:\n  type: polygon\n  vertices: [[0, 0], [100, 0], [50, 0], [0, 100]]\n", 3,
     "prior.vertices"},
    // Positions on the Earth and the clock.
    {"OriginLatitude91", "geography:\n  origin: {latitude: 91, longitude: 4}\n", 2,
     "geography.origin.latitude"},
    {"OriginWithoutLongitude", "geography:\n  origin:\n    latitude: 61\n", 2, "geography.origin"},
    {"PriorMeanLatitude91",
     "geography:\n  origin: {latitude: 61, longitude: 4}\nprior:\n  mean: {latitude: 91, longitude: 4}\n", 4,
     "prior.mean.latitude"},
    {"PriorMeanLatitudeNotANumber", "prior:\n  mean: {latitude: north, longitude: 4}\n", 2,
     "prior.mean.latitude"},
    {"StartLatitude91",
     "prior:\n  mean: {latitude: 61, longitude: 4}\nvehicle:\n  start: {latitude: 91, longitude: 4}\n", 4,
     "vehicle.start.latitude"},
    {"UnknownKeyInAGeographicPosition", "prior:\n  mean: {latitude: 61, lon: 4}\n", 2, "prior.mean.lon"},
    {"GeographicVertexWithoutAnyOrigin",
     "prior:\n  type: polygon\n  vertices:\n    - {latitude: 61, longitude: 4}\n    - [100, 0]\n    - [0, "
     "100]\n",
     4, "prior.vertices[0]"},
    {"GeographicStartWithoutAnyOrigin", "vehicle:\n  start: {latitude: 61, longitude: 4, heading_deg: 0}\n",
     2, "vehicle.start.latitude"},
    {"GeographicGridCentreWithoutAnyOrigin", "grid:\n  center: {latitude: 61, longitude: 4}\n", 2,
     "grid.center"},
    {"StartInMetresAndDegrees",
     "geography:\n  origin: {latitude: 61, longitude: 4}\nvehicle:\n  start:\n    latitude: 61\n    "
     "longitude: 4\n"
     "    x: 0\n",
     7, "vehicle.start.x"},
    {"StartWithoutLongitude",
     "geography:\n  origin: {latitude: 61, longitude: 4}\nvehicle:\n  start: {latitude: 61}\n", 4,
     "vehicle.start"},
    {"GeographicPositionOutsideTheFrame",
     "geography:\n  origin: {latitude: 0, longitude: 0}\nprior:\n  mean: {latitude: 0, longitude: 179}\n", 4,
     "prior.mean"},
    {"StartTimeWithoutZone", "mission:\n  start_time: 2016-01-14T00:30:00\n", 2, "mission.start_time"},
    {"StartTimeNotADate", "mission:\n  start_time: 1800\n", 2, "mission.start_time"},
    {"PriorTimeWithoutZone",
     "prior:\n  time: 2016-01-14T00:00:00\nmission:\n  start_time: 2016-01-14T00:30:00Z\n", 2, "prior.time"},
    {"PriorTimeAfterTheStart",
     "prior:\n  time: 2016-01-14T00:30:01Z\nmission:\n  start_time: 2016-01-14T00:30:00Z\n", 2, "prior.time"},
    {"PriorTimeMoreThanAWeekBeforeTheStart",
     "prior:\n  time: 2016-01-01T00:00:00Z\nmission:\n  start_time: 2016-01-14T00:30:00Z\n", 2, "prior.time"},
    {"PriorTimeWithoutAStartTime", "prior:\n  time: 2016-01-14T00:00:00Z\n", 2, "prior.time"},
    {"DistressUntilWithoutPriorTime",
     "prior:\n  distress_until: 2016-01-14T00:10:00Z\nmission:\n  start_time: 2016-01-14T00:30:00Z\n", 2,
     "prior.distress_until"},
    {"DistressUntilBeforePriorTime",
     "prior:\n  time: 2016-01-14T00:00:00Z\n  distress_until: 2016-01-13T23:59:59Z\nmission:\n  start_time: "
     "2016-01-14T00:30:00Z\n",
     3, "prior.distress_until"},
    {"DistressUntilAfterTheStart",
     "prior:\n  time: 2016-01-14T00:00:00Z\n  distress_until: 2016-01-14T00:30:01Z\nmission:\n  start_time: "
     "2016-01-14T00:30:00Z\n",
     3, "prior.distress_until"},
    {"DistressUntilWithoutZone",
     "prior:\n  time: 2016-01-14T00:00:00Z\n  distress_until: 2016-01-14T00:10:00\nmission:\n  start_time: "
     "2016-01-14T00:30:00Z\n",
     3, "prior.distress_until"},
    {"IsoLaunchTimeWithoutAStartTime",
     "vehicles:\n  - name: a\n    start: {x: -900, y: -900}\n    launch_time: 2016-01-14T00:40:00Z\n", 4,
     "vehicles[0].launch_time"},
    {"IsoLaunchTimeBeforeTheStart",
     "vehicles:\n  - name: a\n    launch_time: 2016-01-14T00:20:00Z\nmission:\n  start_time: "
     "2016-01-14T00:30:00Z\n",
     3, "vehicles[0].launch_time"},
    {"IsoLaunchTimeWithoutZone",
     "vehicles:\n  - name: a\n    launch_time: 2016-01-14T00:40\nmission:\n  start_time: "
     "2016-01-14T00:30:00Z\n",
     3, "vehicles[0].launch_time"},
    {"DatumPointWithoutError", "prior:\n  type: datum_point\n  position: [0, 0]\n", 1, "prior"},
    {"DatumPointWithoutPosition", "prior:\n  type: datum_point\n  error: 100\n", 1, "prior"},
    {"DatumPointWithBothErrors",
     "prior:\n  type: datum_point\n  position: [0, 0]\n  error: 100\n  error_nm: 1\n", 5, "prior.error_nm"},
    {"DatumPointNegativeError", "prior:\n  type: datum_point\n  position: [0, 0]\n  error_nm: -1\n", 4,
     "prior.error_nm"},
    {"DatumPointSigma", "prior:\n  type: datum_point\n  position: [0, 0]\n  sigma: 100\n", 4, "prior.sigma"},
    {"DatumLineWithOneWaypoint", "prior:\n  type: datum_line\n  waypoints: [[0, 0]]\n  error: 100\n", 3,
     "prior.waypoints"},
    {"DatumLineWithRepeatedWaypoints",
     "prior:\n  type: datum_line\n  waypoints: [[0, 0], [500, 0], [500, 0]]\n  error: 100\n", 3,
     "prior.waypoints[2]"},
    {"DatumLineWithoutError", "prior:\n  type: datum_line\n  waypoints: [[0, 0], [500, 0]]\n", 1, "prior"},
    {"DatumLineWithoutWaypoints", "prior:\n  type: datum_line\n  error_nm: 1\n", 1, "prior"},
    {"DatumLineWithBothErrors",
     "prior:\n  type: datum_line\n  waypoints: [[0, 0], [500, 0]]\n  error_nm: 1\n  error: 100\n", 5,
     "prior.error"},
    {"DatumLineZeroError", "prior:\n  type: datum_line\n  waypoints: [[0, 0], [500, 0]]\n  error: 0\n", 4,
     "prior.error"},
    {"DatumLineWaypointNotAPosition",
     "prior:\n  type: datum_line\n  waypoints: [[0, 0], {north: 1}]\n  error: 100\n", 3,
     "prior.waypoints[1]"},
    {"DatumLinePosition", "prior:\n  type: datum_line\n  waypoints: [[0, 0], [500, 0]]\n  position: [0, 0]\n",
     4, "prior.position"},
    {"GeographicWaypointWithoutAnyOrigin",
     "prior:\n  type: datum_line\n  waypoints:\n    - {latitude: 61, longitude: 4}\n    - {latitude: 61.1, "
     "longitude: 4}\n  error: 100\n",
     4, "prior.waypoints[0]"},
    // The coast and no-fly zones (the GeoJSON files themselves: CoastAndNoFly below).
    {"CoastWithoutFile", "coast: {}\n", 1, "coast"},
    {"CoastUnknownKey", "coast:\n  polygons: []\n", 2, "coast.polygons"},
    {"CoastGeoJsonWithoutOrigin", "coast:\n  file: land.geojson\n", 2, "coast.file"},
    {"CoastGeoJsonMissing",
     "geography: {origin: {latitude: 61, longitude: 4}}\ncoast:\n  file: /nonexistent/land.geojson\n", 3,
     "coast.file"},
    {"NoFlyZonesNotAList", "no_fly_zones: {name: a}\n", 1, "no_fly_zones"},
    {"NoFlyZoneWithoutFootprint", "no_fly_zones:\n  - name: a\n", 2, "no_fly_zones[0]"},
    {"NoFlyZoneVerticesAndFile",
     "no_fly_zones:\n  - vertices: [[0, 0], [1, 0], [0, 1]]\n    file: zone.geojson\n", 3,
     "no_fly_zones[0].file"},
    {"NoFlyZoneTwoVertices", "no_fly_zones:\n  - vertices: [[0, 0], [1, 0]]\n", 2,
     "no_fly_zones[0].vertices"},
    {"NoFlyZoneBowTie", "no_fly_zones:\n  - vertices: [[0, 0], [100, 100], [100, 0], [0, 100]]\n", 2,
     "no_fly_zones[0].vertices"},
    {"NoFlyZoneCeilingBelowFloor",
     "no_fly_zones:\n  - vertices: [[0, 0], [100, 0], [0, 100]]\n    floor: 500\n    ceiling: 100\n", 4,
     "no_fly_zones[0].ceiling"},
    {"NoFlyZoneNamedTwice",
     "no_fly_zones:\n  - {name: a, vertices: [[0, 0], [100, 0], [0, 100]]}\n  - {name: a, vertices: [[0, 0], "
     "[100, 0], [0, 100]]}\n",
     3, "no_fly_zones[1].name"},
    {"StartInsideANoFlyZone",
     "vehicle:\n  start: {x: -900, y: -900}\nno_fly_zones:\n  - vertices: [[-1000, -1000], [-800, -1000], "
     "[-800, "
     "-800], [-1000, -800]]\n",
     2, "vehicle.start"},
    {"TeamStartInsideANoFlyZone",
     "vehicles:\n  - name: a\n  - name: b\n    start: {x: 900, y: 900}\nno_fly_zones:\n  - vertices: [[800, "
     "800], [1000, 800], [1000, 1000], [800, 1000]]\n",
     4, "vehicles[1].start"},
    {"PatternAcrossANoFlyZone",
     "planner: {type: pattern, pattern: lawnmower}\nno_fly_zones:\n  - vertices: [[-300, -300], [300, -300], "
     "[300, 300], [-300, 300]]\n",
     1, "planner"},
    {"VehicleAltitudeNegative", "vehicle:\n  altitude: -5\n", 2, "vehicle.altitude"},
    // Leeway targets: the object class, the fields' forms, their vectors and their times.
    {"LeewayUnknownObjectClass",
     "target:\n  motion: leeway\n  object_class: LIFE-RAFT-DB11\n  wind:\n    constant: {east: 5, north: "
     "0}\n",
     3, "target.object_class"},
    {"LeewayWithoutObjectClass", "target:\n  motion: leeway\n  wind:\n    constant: {east: 5, north: 0}\n", 1,
     "target"},
    {"LeewayWithoutWind", "target:\n  motion: leeway\n  object_class: PIW-1\n", 1, "target"},
    {"LeewayConvolution",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  convolution: fft\n  wind:\n    constant: {east: 5, "
     "north: 0}\n",
     4, "target.convolution"},
    {"LeewayJibingAboveOnceAMinute",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  jibing_per_hour: 61\n  wind:\n    constant: {east: "
     "5, "
     "north: 0}\n",
     4, "target.jibing_per_hour"},
    {"LeewayPredictionIntervalBelowASecond",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  prediction_interval: 0.5\n  wind:\n    constant: "
     "{east: "
     "5, north: 0}\n",
     4, "target.prediction_interval"},
    {"LeewayWindWithoutValues", "target:\n  motion: leeway\n  object_class: PIW-1\n  wind: {}\n", 4,
     "target.wind"},
    {"LeewayWindWithTwoSources",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  wind:\n    constant: {east: 5, north: 0}\n    "
     "file: "
     "w.nc\n",
     6, "target.wind.file"},
    {"LeewayFallbackOfAConstant",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  wind:\n    constant: {east: 5, north: 0}\n    "
     "fallback: {east: 1, north: 0}\n",
     6, "target.wind.fallback"},
    {"LeewayUnknownFieldKey",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  wind:\n    constant: {east: 5, north: 0, up: 1}\n",
     5, "target.wind.constant.up"},
    {"LeewayComponentsAndSpeed",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  wind:\n    constant:\n      east: 5\n      speed: "
     "3\n",
     7, "target.wind.constant.speed"},
    {"LeewayEastWithoutNorth",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  wind:\n    constant: {east: 5}\n", 5,
     "target.wind.constant"},
    {"LeewaySpeedWithoutBearing",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  wind:\n    constant: {speed: 5}\n", 5,
     "target.wind.constant.speed"},
    {"LeewayFromAndTowards",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  wind:\n    constant:\n      speed: 5\n      "
     "from_deg: "
     "0\n      towards_deg: 180\n",
     8, "target.wind.constant.towards_deg"},
    {"LeewaySpeedAboveTheLimit",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  current:\n    constant: {speed: 151, towards_deg: "
     "0}\n  "
     "wind:\n    constant: {east: 5, north: 0}\n",
     5, "target.current.constant.speed"},
    {"LeewaySeriesWithoutStartTime",
     "target:\n  motion: leeway\n  object_class: PIW-1\n  wind:\n    series:\n      - {time: "
     "2016-01-14T00:00:00Z, east: 5, north: 0}\n",
     6, "target.wind.series[0].time"},
    {"LeewaySeriesTimesNotIncreasing",
     "mission:\n  start_time: 2016-01-14T00:00:00Z\ntarget:\n  motion: leeway\n  object_class: PIW-1\n  "
     "wind:\n    "
     "series:\n      - {time: 2016-01-14T01:00:00Z, east: 5, north: 0}\n      - {time: 2016-01-14T01:00:00Z, "
     "east: 6, "
     "north: 0}\n",
     9, "target.wind.series[1].time"},
    {"LeewaySeriesItemWithoutTime",
     "mission:\n  start_time: 2016-01-14T00:00:00Z\ntarget:\n  motion: leeway\n  object_class: PIW-1\n  "
     "wind:\n    "
     "series:\n      - {east: 5, north: 0}\n",
     8, "target.wind.series[0]"},
    {"LeewaySeriesNotCoveringTheSearch",
     "mission:\n  start_time: 2016-01-14T00:00:00Z\n  duration: 600\ntarget:\n  motion: leeway\n  "
     "object_class: "
     "PIW-1\n  wind:\n    series:\n      - {time: 2016-01-14T00:00:00Z, east: 5, north: 0}\n      - {time: "
     "2016-01-14T00:05:00Z, east: 6, north: 0}\n",
     8, "target.wind.series"},
    {"LeewayFileWithoutAnOrigin",
     "mission:\n  start_time: 2016-01-14T00:00:00Z\ntarget:\n  motion: leeway\n  object_class: PIW-1\n  "
     "wind:\n    "
     "file: w.nc\n",
     7, "target.wind.file"},
    {"LeewayFileWithoutAStartTime",
     "geography:\n  origin: {latitude: 61, longitude: 4}\ntarget:\n  motion: leeway\n  object_class: PIW-1\n "
     " "
     "wind:\n    file: w.nc\n",
     7, "target.wind.file"},
    {"LeewayFileNamedByAnEmptyString",
     "geography:\n  origin: {latitude: 61, longitude: 4}\nmission:\n  start_time: "
     "2016-01-14T00:00:00Z\ntarget:\n  "
     "motion: leeway\n  object_class: PIW-1\n  wind:\n    file: \"\"\n",
     9, "target.wind.file"},
    {"LeewayFileMissing",
     "geography:\n  origin: {latitude: 61, longitude: 4}\nmission:\n  start_time: "
     "2016-01-14T00:00:00Z\ntarget:\n  "
     "motion: leeway\n  object_class: PIW-1\n  wind:\n    file: no-such-castaway-forecast.nc\n",
     9, "target.wind.file"},
    {"OriginLatitudeBeyondNinety", "geography:\n  origin: {latitude: 90.5, longitude: 4}\n", 2,
     "geography.origin.latitude"},
    {"DatumLatitudeBeyondMinusNinety",
     "prior:\n  type: datum_point\n  position: {latitude: -91, longitude: 4}\n  error: 100\n", 3,
     "prior.position.latitude"},
};

INSTANTIATE_TEST_SUITE_P(Scenario, ScenarioBadInput, ::testing::ValuesIn(kBadInputs),
                         [](const ::testing::TestParamInfo<BadInput>& param) {
                           return std::string(param.param.name);
                         });

// ---------------------------------------------------------------------------------------------
// Messages

TEST(ScenarioError, BuildsWhatFromItsParts) {
  const ScenarioError e("paper.yaml", 12, "sensor.altitude", "must be a number >= 0 (got \"abc\")");
  EXPECT_STREQ(e.what(), "paper.yaml:12: sensor.altitude: must be a number >= 0 (got \"abc\")");
  EXPECT_EQ(e.file(), "paper.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.key(), "sensor.altitude");
  EXPECT_EQ(e.constraint(), "must be a number >= 0 (got \"abc\")");
  EXPECT_STREQ(ScenarioError("x.yaml", 0, "", "cannot read file").what(), "x.yaml: cannot read file");
  EXPECT_STREQ(ScenarioError("x.yaml", 3, "", "YAML syntax error").what(), "x.yaml:3: YAML syntax error");
}

TEST(ScenarioParse, MessageNamesFileLineKeyAndConstraint) {
  try {
    (void)parse_scenario("name: x\nsensor:\n  altitude: abc\n", "paper.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "paper.yaml:3: sensor.altitude: must be a number in (0, 100000] (got \"abc\")");
  }
}

TEST(ScenarioParse, UnknownKeyListsTheAllowedKeys) {
  try {
    (void)parse_scenario("grid:\n  colums: 10\n", "g.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(e.constraint().find("x_min, y_min, cell_size, columns, rows, center, width, height"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScenarioParse, NonFiniteNumbersAreCalledNonFinite) {
  try {
    (void)parse_scenario("sensor:\n  alpha: .nan\n", "n.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(e.constraint().find("finite"), std::string::npos) << e.what();
  }
}

TEST(ScenarioPrepare, PriorWithNoMassOnTheGridIsAScenarioError) {
  Scenario scenario = paper_scenario();
  scenario.prior = GaussianPrior{{100000.0, 0.0}, {100.0, 0.0, 100.0}};
  try {
    (void)prepare(scenario);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "prior");
    EXPECT_EQ(e.file(), "<embedded paper scenario>");
    EXPECT_NE(std::string(e.what()).find("<embedded paper scenario>"), std::string::npos);
  }
}

TEST(ScenarioPrepare, AScenarioBuiltInCodeIsRefusedForWhatAFileWouldBe) {
  // Each of these flew when set in code, though a file saying the same is refused.
  const auto refused = [](const std::function<void(Scenario&)>& change, const std::string& key) {
    Scenario s = paper_scenario();
    change(s);
    try {
      (void)prepare(s);
      ADD_FAILURE() << "prepare() accepted a scenario with a bad " << key;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.key().rfind(key, 0), 0u) << e.what();
    }
    EXPECT_THROW((void)run_scenario(s), ScenarioError) << key;
  };
  // A radar whose detection probability directly below it exceeds 1.
  refused([](Scenario& s) { s.sensor.model.get<RadarParameters>().altitude = 200.0; }, "sensor");
  refused([](Scenario& s) { s.sensor.model.get<RadarParameters>().p_std = 1.5; }, "sensor.p_std");
  refused([](Scenario& s) { s.sensor.model.get<RadarParameters>().altitude = -1.0; }, "sensor.altitude");
  refused([](Scenario& s) { s.sensor.model = DiscParameters{0.9, -5.0, 100.0}; }, "sensor.radius");
  refused([](Scenario& s) { s.start.x = 1e6; }, "vehicle.start");
  refused([](Scenario& s) { s.vehicle.speed = -50.0; }, "vehicle.speed");
  refused([](Scenario& s) { s.report_times = {60.2, 60.7}; }, "mission.report_times");
  refused([](Scenario& s) { s.snapshot_times = {400.0}; }, "mission.snapshot_times");
  refused([](Scenario& s) { s.duration = 1e308; }, "mission.duration");
}

TEST(ScenarioPrepare, ErrorsOfAScenarioBuiltInCodeNameKeysOfTheFileFormat) {
  // The models name their own fields (ParameterError); the scenario layer reports each at the key
  // of the file format that sets it, or at its section when no key does.
  const auto key_of = [](const std::function<void(Scenario&)>& change) {
    Scenario s = paper_scenario();
    change(s);
    try {
      (void)prepare(s);
    } catch (const ScenarioError& e) {
      EXPECT_NE(find_scenario_key(e.key()), nullptr) << e.what();
      return e.key() + ": " + e.constraint();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(key_of([](Scenario& s) {
              WindDrift drift;
              drift.direction_sd = 5.0;  // radians in code
              s.motion.model = drift;
            }),
            "target.direction_sd_deg: WindDrift.direction_sd must be in [0, 3.14159] rad (got 5)");
  EXPECT_EQ(key_of([](Scenario& s) {
              WindDrift drift;
              drift.direction_mean = std::numeric_limits<double>::infinity();
              s.motion.model = drift;
            }).rfind("target.wind_from_deg: WindDrift.direction_mean must be a finite number", 0),
            0u);
  EXPECT_EQ(key_of([](Scenario& s) {
              PatternOptions pattern;
              pattern.datum = {1e9, 0.0};
              s.planner.options = pattern;
            }),
            "planner.datum: must be in [-1e+07, 1e+07] m (got 1e+09)");
  EXPECT_EQ(key_of([](Scenario& s) {
              PiecewiseConstantOptions o;
              o.planning_kernel_threshold = 0.5;  // no key of the file sets it
              s.planner.options = o;
            }),
            "planner: PiecewiseConstantOptions.planning_kernel_threshold: must be in [0, 0.1) (got 0.5)");
  EXPECT_EQ(key_of([](Scenario& s) { s.vehicle.max_turn_rate = 0.0; }),
            "vehicle.max_turn_rate: must be in (0, 6.28319] rad/s (got 0)");
  EXPECT_EQ(key_of([](Scenario& s) { s.grid.cell_size = 0.0; }),
            "grid.cell_size: must be in [0.01, 100000] m (got 0)");
}

TEST(ScenarioPrepare, ADefaultScenarioSaysItWasBuiltInCode) {
  EXPECT_EQ(Scenario{}.source, "<scenario built in code>");
  EXPECT_EQ(paper_scenario().source, "<embedded paper scenario>");
}

TEST(ScenarioPrepare, InvalidValuesSetInCodeAreScenarioErrors) {
  Scenario scenario = paper_scenario();
  scenario.grid.nx = 0;
  try {
    (void)prepare(scenario);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key().rfind("grid", 0), 0u) << e.what();
  }
}

TEST(ScenarioLoad, MissingFileCannotBeRead) {
  const std::string path = "/nonexistent/castaway/missing.yaml";
  try {
    (void)load_scenario_file(path);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "");
    EXPECT_EQ(e.constraint(), "cannot read file");
    EXPECT_EQ(std::string(e.what()), path + ": cannot read file");
  }
}

TEST(ScenarioLoad, DirectoryCannotBeRead) {
  const std::string path = std::filesystem::temp_directory_path().string();
  EXPECT_THROW((void)load_scenario_file(path), ScenarioError);
}

TEST(ScenarioLoad, ErrorsNameTheFileAsGiven) {
  const auto path = std::filesystem::temp_directory_path() / "castaway_test_scenario_bad.yaml";
  {
    std::ofstream out(path);
    out << "name: x\nvehicle:\n  speed: -1\n";
  }
  try {
    (void)load_scenario_file(path.string());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "vehicle.speed");
  }
  std::filesystem::remove(path);
}

// ---------------------------------------------------------------------------------------------
// Good inputs

TEST(ScenarioParse, EmbeddedScenarioHasThePaperDefaults) {
  const Scenario s = paper_scenario();
  const Scenario defaults;
  EXPECT_EQ(s.name, "paper-static-greedy");
  EXPECT_EQ(s.source, "<embedded paper scenario>");
  EXPECT_EQ(s.text, paper_scenario_text());
  EXPECT_FALSE(s.description.empty());

  EXPECT_EQ(s.grid.nx, 160);
  EXPECT_EQ(s.grid.ny, 160);
  EXPECT_EQ(s.grid.cell_size, 25.0);
  EXPECT_EQ(s.grid.x_min, -2000.0);
  EXPECT_EQ(s.grid.y_min, -2000.0);
  EXPECT_EQ(s.grid.x_min, defaults.grid.x_min);
  EXPECT_EQ(s.grid.nx, defaults.grid.nx);

  const auto* prior = std::get_if<GaussianPrior>(&s.prior);
  ASSERT_NE(prior, nullptr);
  EXPECT_EQ(prior->mean, (std::array<double, 2>{0.0, 0.0}));
  EXPECT_EQ(prior->covariance, GaussianPrior{}.covariance);

  const auto* radar = s.sensor.model.get_if<RadarParameters>();
  ASSERT_NE(radar, nullptr);
  const RadarParameters paper_radar;
  EXPECT_EQ(radar->p_std, paper_radar.p_std);
  EXPECT_EQ(radar->d_std, paper_radar.d_std);
  EXPECT_EQ(radar->altitude, paper_radar.altitude);
  EXPECT_EQ(radar->alpha, paper_radar.alpha);
  EXPECT_EQ(radar->alpha_std, paper_radar.alpha_std);
  EXPECT_EQ(s.sensor.threshold, DetectionTable::kDefaultThreshold);

  EXPECT_TRUE(s.motion.is_stationary());
  EXPECT_EQ(s.motion.convolution, ConvolutionMethod::automatic);
  EXPECT_TRUE(s.motion.follow_drift);
  EXPECT_EQ(s.vehicle.speed, 50.0);
  EXPECT_EQ(s.vehicle.max_turn_rate, 1.1607);
  EXPECT_EQ(s.start.x, -900.0);
  EXPECT_EQ(s.start.y, -900.0);
  EXPECT_EQ(s.start.heading, 0.0);

  const auto* greedy = std::get_if<GreedyOptions>(&s.planner.options);
  ASSERT_NE(greedy, nullptr);
  const GreedyOptions default_greedy;
  EXPECT_EQ(greedy->coarse_samples, default_greedy.coarse_samples);
  EXPECT_EQ(greedy->turn_rate_tolerance, default_greedy.turn_rate_tolerance);
  EXPECT_EQ(greedy->planning_threshold, default_greedy.planning_threshold);
  EXPECT_EQ(greedy->budget.max_evaluations, default_greedy.budget.max_evaluations);
  EXPECT_EQ(greedy->budget.max_seconds, default_greedy.budget.max_seconds);

  EXPECT_EQ(s.duration, 300.0);
  EXPECT_EQ(s.dt, 1.0);
  EXPECT_EQ(s.report_times, defaults.report_times);
  EXPECT_EQ(s.snapshot_times, defaults.snapshot_times);
}

TEST(ScenarioParse, MinimalFileTakesTheDefaults) {
  const Scenario s = parse_scenario("name: minimal\n", "minimal.yaml");
  const Scenario paper = paper_scenario();
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.source, "minimal.yaml");
  EXPECT_EQ(s.text, "name: minimal\n");
  EXPECT_EQ(s.grid.nx, paper.grid.nx);
  EXPECT_EQ(s.start.x, paper.start.x);
  EXPECT_EQ(s.duration, paper.duration);
  EXPECT_EQ(s.report_times, paper.report_times);
  EXPECT_TRUE(std::holds_alternative<GreedyOptions>(s.planner.options));
}

TEST(ScenarioParse, AYamlDirectiveBeforeTheDocumentIsRead) {
  const Scenario s = parse_scenario("%YAML 1.2\n---\nname: directive\n", "d.yaml");
  EXPECT_EQ(s.name, "directive");
}

TEST(ScenarioParse, CoreSchemaTagsAreHonoured) {
  const Scenario s = parse_scenario("name: !!str 250\nsensor:\n  altitude: !!float 300\n", "t.yaml");
  EXPECT_EQ(s.name, "250");
  EXPECT_EQ(s.sensor.model.get<RadarParameters>().altitude, 300.0);
  EXPECT_THROW((void)parse_scenario("sensor:\n  altitude: !!str 300\n", "t.yaml"), ScenarioError);
}

TEST(ScenarioParse, ABowTieIsRefusedAsNotSimpleNotForItsArea) {
  try {
    (void)parse_scenario("prior:\n  type: polygon\n  vertices: [[0, 0], [100, 100], [100, 0], [0, 100]]\n",
                         "b.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.constraint(),
              "must be a simple polygon: edge 0 (vertices 0 to 1) meets edge 2 (vertices 2 to 3)");
  }
}

TEST(ScenarioParse, LabelsMayHoldAnyPrintableText) {
  const Scenario s = parse_scenario(
      "name: \"Île d'Yeu / 2 rafts, \\\"A|B\\\"\"\ndescription: \"two\\nlines\\tand a tab\"\n", "l.yaml");
  EXPECT_EQ(s.name, "Île d'Yeu / 2 rafts, \"A|B\"");
  EXPECT_EQ(s.description, "two\nlines\tand a tab");
}

TEST(ScenarioParse, AHugeHeadingIsWrappedNotLost) {
  const Scenario s = parse_scenario("vehicle:\n  start: {x: 0, y: 0, heading_deg: 1e308}\n", "h.yaml");
  EXPECT_TRUE(std::isfinite(s.start.heading));
  EXPECT_LE(std::abs(s.start.heading), std::numbers::pi);
}

TEST(ScenarioParse, DefaultTimesFollowTheScans) {
  // With 60 s scans, the default 25 s falls before the first scan and 60 s is the first.
  const Scenario s = parse_scenario("mission:\n  dt: 60\n", "t.yaml");
  EXPECT_EQ(s.report_times, (std::vector<double>{60, 120, 180, 300}));
  EXPECT_EQ(s.snapshot_times, (std::vector<double>{60, 180, 300}));
}

TEST(ScenarioLoad, ATextLargerThanAMebibyteIsRefusedUnread) {
  EXPECT_THROW((void)parse_scenario(std::string((1 << 20) + 1, '#'), "big.yaml"), ScenarioError);
  try {
    (void)load_scenario_file("/dev/zero");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(e.constraint().find("larger than 1 MiB"), std::string::npos) << e.what();
  }
}

TEST(ScenarioParse, HeadingDegreesBecomeRadians) {
  const Scenario s = parse_scenario("vehicle:\n  start: {x: 0, y: 0, heading_deg: 90}\n", "h.yaml");
  EXPECT_DOUBLE_EQ(s.start.heading, std::numbers::pi / 2.0);
  const Scenario t = parse_scenario("vehicle:\n  start: {x: 0, y: 0, heading_deg: -180}\n", "h.yaml");
  EXPECT_DOUBLE_EQ(t.start.heading, -std::numbers::pi);
}

TEST(ScenarioParse, CentredGridUsesGridCentered) {
  const Scenario s = parse_scenario(
      "grid:\n  center: [100, -50]\n  width: 1000\n  height: 500\n  cell_size: 50\n"
      "vehicle:\n  start: {x: 0, y: 0, heading_deg: 0}\n",
      "c.yaml");
  const Grid expected = Grid::centered(100.0, -50.0, 1000.0, 500.0, 50.0);
  EXPECT_EQ(s.grid.nx, expected.nx);
  EXPECT_EQ(s.grid.ny, expected.ny);
  EXPECT_EQ(s.grid.x_min, expected.x_min);
  EXPECT_EQ(s.grid.y_min, expected.y_min);
  EXPECT_EQ(s.grid.cell_size, 50.0);
  EXPECT_EQ(s.grid.nx, 20);
  EXPECT_EQ(s.grid.ny, 10);
}

TEST(ScenarioParse, CentredFormDefaultsToThePaperExtent) {
  const Scenario s = parse_scenario("grid:\n  center: [0, 0]\n", "c.yaml");
  EXPECT_EQ(s.grid.nx, 160);
  EXPECT_EQ(s.grid.ny, 160);
  EXPECT_DOUBLE_EQ(s.grid.x_min, -2000.0);
  EXPECT_DOUBLE_EQ(s.grid.y_min, -2000.0);
}

TEST(ScenarioParse, CovarianceSigmaAndOtherPriors) {
  const Scenario c =
      parse_scenario("prior:\n  mean: [10, 20]\n  covariance: [[40000, 1000], [1000, 90000]]\n", "p.yaml");
  const auto& g = std::get<GaussianPrior>(c.prior);
  EXPECT_EQ(g.mean, (std::array<double, 2>{10.0, 20.0}));
  EXPECT_EQ(g.covariance, (std::array<double, 3>{40000.0, 1000.0, 90000.0}));

  const Scenario m = parse_scenario(
      "prior:\n  type: mixture\n  components:\n    - {weight: 0.7, mean: [0, 0], sigma: 300}\n"
      "    - {weight: 0.3, mean: [500, 0], covariance: [[10000, 0], [0, 40000]]}\n",
      "m.yaml");
  const auto& mixture = std::get<GaussianMixturePrior>(m.prior);
  ASSERT_EQ(mixture.components.size(), 2u);
  EXPECT_EQ(mixture.components[0].weight, 0.7);
  EXPECT_EQ(mixture.components[0].gaussian.covariance, (std::array<double, 3>{90000.0, 0.0, 90000.0}));
  EXPECT_EQ(mixture.components[1].gaussian.mean, (std::array<double, 2>{500.0, 0.0}));

  const Scenario r =
      parse_scenario("prior:\n  type: rectangle\n  min: [-300, -200]\n  max: [300, 400]\n", "r.yaml");
  const auto& rectangle = std::get<RectanglePrior>(r.prior);
  EXPECT_EQ(rectangle.min, (std::array<double, 2>{-300.0, -200.0}));
  EXPECT_EQ(rectangle.max, (std::array<double, 2>{300.0, 400.0}));

  const Scenario p =
      parse_scenario("prior:\n  type: polygon\n  vertices: [[0, 0], [500, 0], [0, 500]]\n", "p.yaml");
  EXPECT_EQ(std::get<PolygonPrior>(p.prior).vertices.size(), 3u);
}

TEST(ScenarioParse, DiscSensorAndPiecewisePlanner) {
  const Scenario s = parse_scenario(
      "sensor:\n  type: disc\n  p_max: 0.7\n  radius: 150\n  edge_width: 50\n  threshold: 1.0e-4\n"
      "planner:\n  type: piecewise_constant\n  parameters: 3\n  steps_per_parameter: 10\n"
      "  objective: mean_time_to_detection\n  replan_period: 10\n  global: crs2\n  population: 20\n"
      "  elite_fraction: 0.2\n  global_share: 0.5\n  restarts: 4\n  local_tolerance: 1.0e-3\n  "
      "planning_threshold: 0\n  planning_cell_factor: 3\n  seed: 18446744073709551615\n"
      "  max_evaluations: 500\n  max_seconds: 2.5\n",
      "d.yaml");
  const auto& disc = s.sensor.model.get<DiscParameters>();
  EXPECT_EQ(disc.p_max, 0.7);
  EXPECT_EQ(disc.radius, 150.0);
  EXPECT_EQ(disc.edge_width, 50.0);
  EXPECT_EQ(s.sensor.threshold, 1e-4);
  const auto& o = std::get<PiecewiseConstantOptions>(s.planner.options);
  EXPECT_EQ(o.parameters, 3);
  EXPECT_EQ(o.steps_per_parameter, 10);
  EXPECT_EQ(o.objective, Objective::mean_time_to_detection);
  EXPECT_EQ(o.replan_period, 10);
  EXPECT_EQ(o.global, GlobalOptimizer::crs2);
  EXPECT_EQ(o.population, 20);
  EXPECT_EQ(o.elite_fraction, 0.2);
  EXPECT_EQ(o.global_share, 0.5);
  EXPECT_EQ(o.restarts, 4);
  EXPECT_EQ(o.planning_threshold, 0.0);
  EXPECT_EQ(o.planning_cell_factor, 3);
  EXPECT_EQ(o.local_tolerance, 1e-3);
  EXPECT_EQ(o.seed, 18446744073709551615ull);
  EXPECT_EQ(o.budget.max_evaluations, 500);
  EXPECT_EQ(o.budget.max_seconds, 2.5);

  EXPECT_NE(dynamic_cast<DiscSensor*>(make_sensor(s).get()), nullptr);
  EXPECT_NE(dynamic_cast<PiecewiseConstantPlanner*>(make_planner(s).get()), nullptr);
}

TEST(ScenarioParse, PatternKeys) {
  const Scenario s = parse_scenario(
      "prior:\n  mean: [100, -200]\n  sigma: 400\n"
      "planner:\n  type: pattern\n  pattern: parallel_track\n  datum: [10, 20]\n"
      "  orientation_deg: 0\n  track_spacing: 150\n  sector_radius: 600\n"
      "  half_extent: [800, 300]\n  follow_drift: false\n",
      "t.yaml");
  const auto& o = std::get<PatternOptions>(s.planner.options);
  EXPECT_EQ(o.pattern, Pattern::parallel_track);
  EXPECT_EQ(o.datum, (std::array<double, 2>{10.0, 20.0}));
  EXPECT_DOUBLE_EQ(o.orientation, std::numbers::pi / 2);  // bearing 0, north
  EXPECT_EQ(o.track_spacing, 150.0);
  EXPECT_EQ(o.sector_radius, 600.0);
  EXPECT_EQ(o.half_extent, (std::array<double, 2>{800.0, 300.0}));
  EXPECT_FALSE(o.follow_drift);
}

TEST(ScenarioParse, OrientationIsACompassBearing) {
  const auto orientation = [](const std::string& bearing) {
    const Scenario s =
        parse_scenario("planner:\n  type: pattern\n  orientation_deg: " + bearing + "\n", "t.yaml");
    return std::get<PatternOptions>(s.planner.options).orientation;
  };
  EXPECT_DOUBLE_EQ(orientation("90"), 0.0);                          // east
  EXPECT_DOUBLE_EQ(orientation("180"), -std::numbers::pi / 2);       // south
  EXPECT_DOUBLE_EQ(orientation("45"), std::numbers::pi / 4);         // north-east
  EXPECT_DOUBLE_EQ(std::abs(orientation("270")), std::numbers::pi);  // west
}

TEST(ScenarioParse, PatternDefaultsFollowThePriorAndTheDrift) {
  {  // Gaussian prior, static target: datum at the mean, east, 2 sigma along and across.
    const Scenario s = parse_scenario(
        "prior:\n  mean: [100, -200]\n  covariance: [[90000, 0], [0, 40000]]\n"
        "planner:\n  type: pattern\n  pattern: parallel_track\n",
        "t.yaml");
    const auto& o = std::get<PatternOptions>(s.planner.options);
    EXPECT_EQ(o.datum, (std::array<double, 2>{100.0, -200.0}));
    EXPECT_EQ(o.orientation, 0.0);
    EXPECT_EQ(o.track_spacing, 0.0);  // the sweep width, resolved at run time
    EXPECT_EQ(o.sector_radius, 0.0);  // 3 track spacings
    EXPECT_NEAR(o.half_extent[0], 600.0, 1e-9);
    EXPECT_NEAR(o.half_extent[1], 400.0, 1e-9);
    EXPECT_TRUE(o.follow_drift);
  }
  {  // Drift towards the north: parallel tracks along it, so along is y; the lawnmower stays east.
    const std::string drift =
        "prior:\n  covariance: [[90000, 0], [0, 40000]]\n"
        "target:\n  motion: drift_diffusion\n  drift_towards_deg: 0\n  drift_speed: 1\n  diffusion: 0\n";
    const Scenario parallel =
        parse_scenario(drift + "planner:\n  type: pattern\n  pattern: parallel_track\n", "t.yaml");
    const auto& p = std::get<PatternOptions>(parallel.planner.options);
    EXPECT_DOUBLE_EQ(p.orientation, std::numbers::pi / 2);
    EXPECT_NEAR(p.half_extent[0], 400.0, 1e-9);
    EXPECT_NEAR(p.half_extent[1], 600.0, 1e-9);
    const Scenario lawnmower =
        parse_scenario(drift + "planner:\n  type: pattern\n  pattern: lawnmower\n", "t.yaml");
    const auto& l = std::get<PatternOptions>(lawnmower.planner.options);
    EXPECT_EQ(l.orientation, 0.0);
    EXPECT_NEAR(l.half_extent[0], 600.0, 1e-9);
    EXPECT_NEAR(l.half_extent[1], 400.0, 1e-9);
  }
  {  // Wind from the west: the expanding square's first leg goes east.
    const Scenario s = parse_scenario(
        "target:\n  motion: wind_drift\n  wind_from_deg: 0\n"
        "planner:\n  type: pattern\n",
        "t.yaml");
    EXPECT_DOUBLE_EQ(std::get<PatternOptions>(s.planner.options).orientation, -std::numbers::pi / 2);
  }
  {  // Other priors: a mixture's weighted mean, a rectangle's centre, a polygon's centroid.
    const auto datum = [](const std::string& prior) {
      const Scenario s = parse_scenario(prior + "planner:\n  type: pattern\n", "t.yaml");
      return std::get<PatternOptions>(s.planner.options).datum;
    };
    const auto m = datum(
        "prior:\n  type: mixture\n  components:\n    - {weight: 3, mean: [100, 0], sigma: 100}\n"
        "    - {weight: 1, mean: [-300, 400], sigma: 100}\n");
    EXPECT_DOUBLE_EQ(m[0], 0.0);
    EXPECT_DOUBLE_EQ(m[1], 100.0);
    EXPECT_EQ(datum("prior:\n  type: rectangle\n  min: [-100, 0]\n  max: [300, 200]\n"),
              (std::array<double, 2>{100.0, 100.0}));
    const auto c = datum("prior:\n  type: polygon\n  vertices: [[0, 0], [600, 0], [0, 300]]\n");
    EXPECT_NEAR(c[0], 200.0, 1e-9);
    EXPECT_NEAR(c[1], 100.0, 1e-9);
    // The rectangle's area from the grid's mass: 2 sd of a uniform 400 m wide is 400/sqrt(3).
    const Scenario r = parse_scenario(
        "prior:\n  type: rectangle\n  min: [-100, 0]\n  max: [300, 200]\n"
        "planner:\n  type: pattern\n  pattern: lawnmower\n",
        "t.yaml");
    const auto& o = std::get<PatternOptions>(r.planner.options);
    EXPECT_NEAR(o.half_extent[0], 400.0 / std::sqrt(3.0), 1.0);
    EXPECT_NEAR(o.half_extent[1], 200.0 / std::sqrt(3.0), 1.0);
  }
}

TEST(ScenarioParse, RandomWalkKeys) {
  const Scenario defaults = parse_scenario("planner:\n  type: random_walk\n", "t.yaml");
  const auto& d = std::get<RandomWalkSpec>(defaults.planner.options);
  EXPECT_EQ(d.seed, 1u);
  EXPECT_EQ(d.hold, 10);
  const Scenario s = parse_scenario("planner:\n  type: random_walk\n  seed: 7\n  hold: 3\n", "t.yaml");
  const auto& o = std::get<RandomWalkSpec>(s.planner.options);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.hold, 3);
  const auto planner = make_planner(s);
  EXPECT_EQ(planner->name(), "random_walk");
  EXPECT_EQ(planner->replan_period(), 3);
}

TEST(ScenarioParse, UnsetPiecewiseOptionsKeepTheirDefaults) {
  const Scenario s = parse_scenario("planner:\n  type: piecewise_constant\n", "d.yaml");
  const auto& o = std::get<PiecewiseConstantOptions>(s.planner.options);
  const PiecewiseConstantOptions defaults;
  EXPECT_EQ(o.parameters, defaults.parameters);
  EXPECT_EQ(o.budget.max_evaluations, defaults.budget.max_evaluations);
  EXPECT_EQ(o.seed, defaults.seed);
}

TEST(ScenarioParse, DefaultTimesFollowAShorterDuration) {
  const Scenario s = parse_scenario("mission:\n  duration: 100\n", "t.yaml");
  EXPECT_EQ(s.report_times, (std::vector<double>{25, 60, 100}));
  EXPECT_EQ(s.snapshot_times, (std::vector<double>{25, 60, 100}));
}

TEST(ScenarioParse, TimesAreSortedWithoutDuplicates) {
  const Scenario s = parse_scenario("mission:\n  report_times: [60, 30, 60, 300]\n", "t.yaml");
  EXPECT_EQ(s.report_times, (std::vector<double>{30, 60, 300}));
}

TEST(ScenarioParse, NumbersInYamlSpellings) {
  const Scenario s = parse_scenario(
      "sensor:\n  alpha: 4e-3\n  alpha_std: .004\n  d_std: +250.\n  threshold: !!float 1e-5\n", "n.yaml");
  const auto& radar = s.sensor.model.get<RadarParameters>();
  EXPECT_EQ(radar.alpha, 0.004);
  EXPECT_EQ(radar.alpha_std, 0.004);
  EXPECT_EQ(radar.d_std, 250.0);
  EXPECT_EQ(s.sensor.threshold, 1e-5);
}

TEST(ScenarioParse, CompassBearingsBecomeDriftTowardsRadians) {
  using enum BearingConvention;
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(90, drift_towards), 0.0);  // east
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(0, drift_towards), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(45, drift_towards), std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(180, drift_towards), -std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(-90, drift_towards), std::numbers::pi);  // west
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(270, wind_from), 0.0);  // a west wind blows east
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(225, wind_from), std::numbers::pi / 4);  // SW wind, NE drift
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(0, wind_from), -std::numbers::pi / 2);   // north wind
  EXPECT_DOUBLE_EQ(drift_direction_from_bearing(450, drift_towards), 0.0);               // wrapped
}

TEST(ScenarioParse, WindDriftKeysAndDirections) {
  const auto drift_of = [](const std::string& keys) {
    const Scenario s = parse_scenario("target:\n  motion: wind_drift\n" + keys, "w.yaml");
    EXPECT_FALSE(s.motion.is_stationary());
    return std::get<WindDrift>(s.motion.model);
  };
  EXPECT_DOUBLE_EQ(drift_of("  drift_towards_deg: 90\n").direction_mean, 0.0);
  EXPECT_DOUBLE_EQ(drift_of("  wind_from_deg: 270\n").direction_mean, 0.0);
  EXPECT_DOUBLE_EQ(drift_of("  wind_from_deg: 225\n").direction_mean, std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(drift_of("  drift_towards_deg: 45\n").direction_mean, std::numbers::pi / 4);

  // Defaults: the paper's a, b, v_max and leeway; 15° for the lost σθ.
  const WindDrift defaults = drift_of("  wind_from_deg: 270\n");
  EXPECT_DOUBLE_EQ(defaults.direction_sd, 15.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(defaults.speed_shape_a, 4.0);
  EXPECT_EQ(defaults.speed_shape_b, 5.0);
  EXPECT_EQ(defaults.max_wind_speed, 60.0);
  EXPECT_EQ(defaults.leeway, 1.0);
  EXPECT_TRUE(
      parse_scenario("target:\n  motion: wind_drift\n  wind_from_deg: 270\n", "w.yaml").motion.follow_drift);

  const Scenario s = parse_scenario(
      "target:\n  motion: wind_drift\n  wind_from_deg: 180\n  direction_sd_deg: 30\n  speed_shape_a: 2\n"
      "  speed_shape_b: 3.5\n  max_wind_speed: 25\n  leeway: 0.035\n  convolution: fft\n",
      "w.yaml");
  const auto& d = std::get<WindDrift>(s.motion.model);
  EXPECT_DOUBLE_EQ(d.direction_mean, std::numbers::pi / 2);  // a south wind blows north
  EXPECT_DOUBLE_EQ(d.direction_sd, std::numbers::pi / 6);
  EXPECT_EQ(d.speed_shape_a, 2.0);
  EXPECT_EQ(d.speed_shape_b, 3.5);
  EXPECT_EQ(d.max_wind_speed, 25.0);
  EXPECT_EQ(d.leeway, 0.035);
  EXPECT_EQ(s.motion.convolution, ConvolutionMethod::fft);
  EXPECT_FALSE(
      parse_scenario("target:\n  motion: wind_drift\n  wind_from_deg: 270\n  follow_drift: False\n", "w.yaml")
          .motion.follow_drift);
  EXPECT_EQ(drift_of("  wind_from_deg: 270\n  direction_sd_deg: 0\n").direction_sd, 0.0);
}

TEST(ScenarioParse, DriftDiffusionKeys) {
  const Scenario polar = parse_scenario(
      "target:\n  motion: drift_diffusion\n  drift_towards_deg: 45\n  drift_speed: 0.5\n  diffusion: 2.0\n",
      "d.yaml");
  const auto& p = std::get<DriftDiffusionSpec>(polar.motion.model);
  EXPECT_NEAR(p.velocity[0], 0.5 / std::numbers::sqrt2, 1e-15);
  EXPECT_NEAR(p.velocity[1], 0.5 / std::numbers::sqrt2, 1e-15);
  EXPECT_EQ(p.diffusion, (std::array<double, 3>{2.0, 0.0, 2.0}));
  EXPECT_EQ(polar.motion.convolution, ConvolutionMethod::automatic);

  const Scenario cartesian = parse_scenario(
      "target:\n  motion: drift_diffusion\n  velocity: [0.3, -0.2]\n"
      "  diffusion_covariance: [[2.0, 0.5], [0.5, 1.0]]\n  convolution: direct\n",
      "d.yaml");
  const auto& c = std::get<DriftDiffusionSpec>(cartesian.motion.model);
  EXPECT_EQ(c.velocity, (std::array<double, 2>{0.3, -0.2}));
  EXPECT_EQ(c.diffusion, (std::array<double, 3>{2.0, 0.5, 1.0}));
  EXPECT_EQ(cartesian.motion.convolution, ConvolutionMethod::direct);
  EXPECT_TRUE(cartesian.motion.follow_drift);
  EXPECT_FALSE(parse_scenario("target:\n  motion: drift_diffusion\n  velocity: [1, 0]\n  diffusion: 1\n"
                              "  follow_drift: false\n",
                              "d.yaml")
                   .motion.follow_drift);

  // No drift, and a singular (but positive semi-definite) diffusion, are allowed.
  const Scenario still = parse_scenario(
      "target:\n  motion: drift_diffusion\n  drift_towards_deg: 0\n  drift_speed: 0\n"
      "  diffusion_covariance: [[1, 1], [1, 1]]\n",
      "d.yaml");
  const auto& z = std::get<DriftDiffusionSpec>(still.motion.model);
  EXPECT_EQ(z.velocity[0], 0.0);
  EXPECT_EQ(z.velocity[1], 0.0);
  EXPECT_EQ(z.diffusion, (std::array<double, 3>{1.0, 1.0, 1.0}));

  // separable is accepted where the kernel factors: a diagonal diffusion.
  const Scenario separable = parse_scenario(
      "target:\n  motion: drift_diffusion\n  velocity: [1, 0]\n  diffusion: 4\n  convolution: separable\n",
      "d.yaml");
  EXPECT_EQ(separable.motion.convolution, ConvolutionMethod::separable);
}

TEST(ScenarioMake, MotionModelMatchesTheTarget) {
  EXPECT_TRUE(make_motion(paper_scenario())->is_stationary());
  const Scenario wind = parse_scenario("target:\n  motion: wind_drift\n  drift_towards_deg: 90\n", "w.yaml");
  const auto wind_motion = make_motion(wind);
  ASSERT_NE(dynamic_cast<const KernelMotion*>(wind_motion.get()), nullptr);
  EXPECT_FALSE(wind_motion->is_stationary());
  EXPECT_EQ(wind_motion->name(), "wind_drift");
  const Scenario gauss =
      parse_scenario("target:\n  motion: drift_diffusion\n  velocity: [1, 0]\n  diffusion: 1\n", "d.yaml");
  const auto gauss_motion = make_motion(gauss);
  ASSERT_NE(dynamic_cast<const KernelMotion*>(gauss_motion.get()), nullptr);
  EXPECT_EQ(gauss_motion->name(), "drift_diffusion");
}

TEST(ScenarioPrepare, InvalidMotionSetInCodeIsAScenarioError) {
  Scenario scenario = paper_scenario();
  WindDrift drift;
  drift.leeway = -1.0;
  scenario.motion.model = drift;
  try {
    (void)prepare(scenario);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "target.leeway") << e.what();
  }
  scenario.motion.model = DriftDiffusionSpec{{0.0, 0.0}, {1.0, 2.0, 1.0}};
  try {
    (void)prepare(scenario);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "target.diffusion") << e.what();
  }
  scenario.motion.model = WindDrift{};
  scenario.motion.convolution = ConvolutionMethod::separable;
  try {
    (void)prepare(scenario);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "target.convolution") << e.what();
  }
}

TEST(ScenarioPrepare, DriftMovesTheBeliefTheStatedWay) {
  // Drift towards compass 90° is east: the belief's mean moves along +x at the model's mean velocity,
  // with a fixed grid or one that follows the drift.
  for (const bool follow : {false, true}) {
    SCOPED_TRACE(follow ? "follow_drift: true" : "follow_drift: false");
    const Scenario s = parse_scenario(
        std::string("grid: {x_min: -2000, y_min: -2000, cell_size: 25, columns: 240, rows: 160}\n"
                    "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n  direction_sd_deg: 10\n"
                    "  follow_drift: ") +
            (follow ? "true" : "false") + "\n",
        "w.yaml");
    EXPECT_EQ(s.motion.follow_drift, follow);
    const PreparedScenario prepared = prepare(s);
    Belief belief = prepared.prior();
    const auto before = belief.grid_mean();
    for (int k = 0; k < 10; ++k) prepared.motion().predict(belief, k * 1.0, 1.0);
    const auto after = belief.grid_mean();
    const auto v = std::get<WindDrift>(s.motion.model).mean_velocity();
    EXPECT_GT(v[0], 20.0);
    EXPECT_NEAR(after[0] - before[0], 10.0 * v[0], 1.0);
    EXPECT_NEAR(after[1] - before[1], 0.0, 1.0);
    EXPECT_NEAR(belief.total_mass(), 1.0, 1e-9);
    EXPECT_NEAR(belief.grid().x_min, s.grid.x_min + (follow ? 10.0 * v[0] : 0.0), 1e-9);
  }
}

TEST(ScenarioMake, ModelsAndPlannerMatchTheScenario) {
  const Scenario s = paper_scenario();
  const auto sensor = make_sensor(s);
  const auto* radar = dynamic_cast<const RadarSensor*>(sensor.get());
  ASSERT_NE(radar, nullptr);
  EXPECT_EQ(radar->parameters().altitude, 250.0);
  EXPECT_TRUE(make_motion(s)->is_stationary());
  EXPECT_NE(dynamic_cast<GreedyPlanner*>(make_planner(s).get()), nullptr);
}

TEST(ScenarioPrepare, PaperGridHoldsTheStatedShareOfThePrior) {
  const PreparedScenario prepared = prepare(paper_scenario());
  ASSERT_NE(prepared.problem.motion, nullptr);
  ASSERT_NE(prepared.sensor, nullptr);
  ASSERT_EQ(prepared.problem.searchers.size(), 1u);
  ASSERT_NE(prepared.problem.searchers.front().detection, nullptr);
  ASSERT_NE(prepared.planner, nullptr);
  EXPECT_EQ(prepared.prior().grid().nx, 160);
  EXPECT_EQ(prepared.detection().threshold(), DetectionTable::kDefaultThreshold);
  // erf(2000 / (500 √2))² = 0.999873: docs/scenario.md states 99.987 %.
  const double on_grid = std::pow(std::erf(2000.0 / (500.0 * std::numbers::sqrt2)), 2);
  EXPECT_NEAR(on_grid, 0.999873, 1e-6);
  EXPECT_NEAR(prepared.prior().grid_mass(), on_grid, 1e-6);
  EXPECT_NEAR(prepared.prior().total_mass(), 1.0, 1e-9);
}

TEST(ScenarioRun, ShortMissionRunsEveryStep) {
  const Scenario s = parse_scenario("mission:\n  duration: 5\n", "short.yaml");
  int calls = 0;
  const MissionResult result = run_scenario(s, [&](const MissionProgress&) { ++calls; });
  EXPECT_EQ(result.steps.size(), 5u);
  EXPECT_EQ(result.track().poses.size(), 6u);
  EXPECT_EQ(calls, 5);
}

TEST(ScenarioRun, ShortDriftingMissionRunsEveryStep) {
  const Scenario s = parse_scenario(
      "target:\n  motion: wind_drift\n  drift_towards_deg: 90\nmission:\n  duration: 5\n", "drift.yaml");
  const MissionResult result = run_scenario(s);
  ASSERT_EQ(result.steps.size(), 5u);
  EXPECT_EQ(result.track().poses.size(), 6u);
  for (std::size_t k = 1; k < result.steps.size(); ++k) {
    EXPECT_GE(result.cumulative_pod_at(static_cast<double>(k + 1)),
              result.cumulative_pod_at(static_cast<double>(k)));
  }
}

// ---------------------------------------------------------------------------------------------
// The files under examples/

#ifdef CASTAWAY_SOURCE_DIR
const std::filesystem::path kExamples = std::filesystem::path(CASTAWAY_SOURCE_DIR) / "examples";

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ScenarioExamples, EmbeddedTextIsThePaperExampleFile) {
  EXPECT_EQ(paper_scenario_text(), read_file(kExamples / "paper-static-greedy.yaml"));
}

TEST(ScenarioExamples, EveryExampleParses) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ++count;
    const Scenario s = load_scenario_file(entry.path().string());
    EXPECT_EQ(s.source, entry.path().string());
    EXPECT_EQ(s.text, read_file(entry.path()));
    EXPECT_FALSE(s.name.empty());
  }
  EXPECT_GE(count, 5);
}

TEST(ScenarioExamples, TheRaftOffTheCoastKeepsOutOfTheNoFlyZoneAndReportsThePriorOnLand) {
  const Scenario s = load_scenario_file((kExamples / "raft-coast-nofly.yaml").string());
  ASSERT_TRUE(s.coast);
  ASSERT_EQ(s.no_fly.size(), 1u);
  const MissionResult r = run_scenario(s);
  EXPECT_NEAR(r.prior_on_land, 0.0965, 5e-4);  // docs/scenario.md
  EXPECT_NEAR(r.cumulative_pod_at(1200.0), 0.758, 5e-3);
  EXPECT_EQ(r.no_fly_trapped, 0);
  for (std::size_t k = 0; k < r.track().poses.size(); ++k) {
    const Pose& p = r.track().poses[k];
    ASSERT_FALSE(s.no_fly.front().area.contains({p.x, p.y})) << k;
    if (k > 0) {
      const Pose& q = r.track().poses[k - 1];
      ASSERT_FALSE(s.no_fly.front().area.crosses({q.x, q.y}, {p.x, p.y})) << k;
    }
  }
}

TEST(ScenarioExamples, PaperComparisonAt120Seconds) {
  const Scenario piecewise = load_scenario_file((kExamples / "paper-static-120s-piecewise.yaml").string());
  const Scenario greedy = load_scenario_file((kExamples / "paper-static-120s-greedy.yaml").string());
  const Scenario paper = paper_scenario();
  for (const Scenario* s : {&piecewise, &greedy}) {
    EXPECT_EQ(s->duration, 120.0);
    EXPECT_EQ(s->report_times, (std::vector<double>{30, 60, 90, 120}));
    EXPECT_EQ(s->snapshot_times, (std::vector<double>{60, 120}));
    EXPECT_EQ(s->start.x, paper.start.x);
    EXPECT_EQ(s->start.y, paper.start.y);
    EXPECT_EQ(s->start.heading, paper.start.heading);
    EXPECT_EQ(std::get<GaussianPrior>(s->prior).covariance, std::get<GaussianPrior>(paper.prior).covariance);
    EXPECT_EQ(s->sensor.model.get<RadarParameters>().altitude, 250.0);
  }
  EXPECT_TRUE(std::holds_alternative<GreedyOptions>(greedy.planner.options));
  const auto& o = std::get<PiecewiseConstantOptions>(piecewise.planner.options);
  EXPECT_EQ(o.parameters, 12);
  EXPECT_EQ(o.steps_per_parameter, 10);
  EXPECT_EQ(o.horizon_steps(), 120);
  EXPECT_EQ(o.objective, Objective::detection_probability);
  EXPECT_EQ(o.replan_period, 0);
  EXPECT_EQ(o.global, GlobalOptimizer::cross_entropy);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_GT(o.budget.max_evaluations, 0);  // a bounded search, whatever its size
}

TEST(ScenarioExamples, PatternAndRandomWalkBaselines) {
  const Scenario paper = paper_scenario();
  const std::pair<const char*, Pattern> patterns[] = {
      {"paper-static-pattern-expanding-square.yaml", Pattern::expanding_square},
      {"paper-static-pattern-parallel-track.yaml", Pattern::parallel_track},
      {"paper-static-pattern-sector.yaml", Pattern::sector},
      {"paper-static-pattern-lawnmower.yaml", Pattern::lawnmower},
  };
  for (const auto& [file, pattern] : patterns) {
    SCOPED_TRACE(file);
    const Scenario s = load_scenario_file((kExamples / file).string());
    const auto& o = std::get<PatternOptions>(s.planner.options);
    EXPECT_EQ(o.pattern, pattern);
    EXPECT_EQ(o.datum, (std::array<double, 2>{0.0, 0.0}));  // the prior's mean
    EXPECT_EQ(o.orientation, 0.0);                          // east: a static target
    EXPECT_EQ(o.track_spacing, 0.0);                        // the sweep width
    EXPECT_NEAR(o.half_extent[0], 1000.0, 1e-9);            // 2 sigma of 500 m
    EXPECT_NEAR(o.half_extent[1], 1000.0, 1e-9);
    EXPECT_EQ(s.duration, 300.0);
    EXPECT_EQ(s.start.x, paper.start.x);
    EXPECT_EQ(s.start.y, paper.start.y);
    EXPECT_EQ(make_planner(s)->name(), to_string(pattern));
  }
  const Scenario walk = load_scenario_file((kExamples / "paper-static-random-walk.yaml").string());
  const auto& w = std::get<RandomWalkSpec>(walk.planner.options);
  EXPECT_EQ(w.seed, 1u);
  EXPECT_EQ(w.hold, 10);
  EXPECT_EQ(walk.duration, 300.0);
}

TEST(ScenarioExamples, PaperDriftingTarget) {
  const Scenario greedy = load_scenario_file((kExamples / "paper-drift-greedy.yaml").string());
  const Scenario receding = load_scenario_file((kExamples / "paper-drift-receding.yaml").string());
  const Scenario paper = paper_scenario();
  for (const Scenario* s : {&greedy, &receding}) {
    SCOPED_TRACE(s->name);
    const auto& drift = std::get<WindDrift>(s->motion.model);
    EXPECT_DOUBLE_EQ(drift.direction_mean, 0.0);  // drift_towards_deg 90: east
    EXPECT_DOUBLE_EQ(drift.direction_sd, 10.0 * std::numbers::pi / 180.0);
    EXPECT_EQ(drift.speed_shape_a, 4.0);
    EXPECT_EQ(drift.speed_shape_b, 5.0);
    EXPECT_EQ(drift.max_wind_speed, 60.0);
    EXPECT_EQ(drift.leeway, 1.0);
    EXPECT_EQ(s->motion.convolution, ConvolutionMethod::automatic);
    EXPECT_EQ(s->duration, 300.0);
    EXPECT_EQ(s->dt, 1.0);
    EXPECT_EQ(s->report_times, (std::vector<double>{60, 120, 180, 300}));
    EXPECT_EQ(s->snapshot_times, (std::vector<double>{60, 120, 180, 300}));
    EXPECT_EQ(s->start.x, paper.start.x);
    EXPECT_EQ(s->start.y, paper.start.y);
    EXPECT_EQ(s->start.heading, paper.start.heading);
    EXPECT_EQ(s->vehicle.speed, paper.vehicle.speed);
    EXPECT_EQ(s->vehicle.max_turn_rate, paper.vehicle.max_turn_rate);
    const auto& prior = std::get<GaussianPrior>(s->prior);
    EXPECT_EQ(prior.mean, (std::array<double, 2>{0.0, 0.0}));
    EXPECT_EQ(prior.covariance, std::get<GaussianPrior>(paper.prior).covariance);
    const auto& radar = s->sensor.model.get<RadarParameters>();
    const auto& paper_radar = paper.sensor.model.get<RadarParameters>();
    EXPECT_EQ(radar.altitude, paper_radar.altitude);
    EXPECT_EQ(radar.p_std, paper_radar.p_std);
    EXPECT_EQ(radar.d_std, paper_radar.d_std);
    EXPECT_EQ(radar.alpha, paper_radar.alpha);
    EXPECT_EQ(s->sensor.threshold, paper.sensor.threshold);
    // The static case's grid, moving with the mean drift.
    EXPECT_TRUE(s->motion.follow_drift);
    EXPECT_EQ(s->grid.cell_size, paper.grid.cell_size);
    EXPECT_EQ(s->grid.x_min, paper.grid.x_min);
    EXPECT_EQ(s->grid.y_min, paper.grid.y_min);
    EXPECT_EQ(s->grid.nx, paper.grid.nx);
    EXPECT_EQ(s->grid.ny, paper.grid.ny);
  }
  EXPECT_TRUE(std::holds_alternative<GreedyOptions>(greedy.planner.options));
  const auto& o = std::get<PiecewiseConstantOptions>(receding.planner.options);
  EXPECT_EQ(o.parameters, 3);
  EXPECT_EQ(o.steps_per_parameter, 10);
  EXPECT_EQ(o.horizon_steps(), 30);
  EXPECT_EQ(o.replan_period, 10);
  EXPECT_EQ(o.budget.max_evaluations, 150);
  EXPECT_EQ(o.local_tolerance, 0.03);
  EXPECT_EQ(o.restarts, 1);
  EXPECT_FALSE(o.greedy_seed_on_replan);  // replans start from the previous plan
  EXPECT_TRUE(PiecewiseConstantOptions{}.greedy_seed_on_replan);
  EXPECT_EQ(o.planning_cell_factor, 2);  // rollouts on 50 m cells
  EXPECT_EQ(o.seed, 1u);
}
// ---------------------------------------------------------------------------------------------
// Positions on the Earth and the clock

//! `value` as YAML that reads back as the same double.
std::string exact(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

TEST(ScenarioGeography, GeographicAndMetricFormsGiveTheSameProblem) {
  const geo::LocalFrame frame(geo::GeoPoint{61.0, 4.0});
  const auto m = frame.to_local({61.012, 4.031});
  const auto a = frame.to_local({60.985, 3.97});
  const auto b = frame.to_local({61.02, 3.99});
  const std::string tail = "sensor: {type: radar}\nplanner: {type: greedy}\nmission: {duration: 10}\n";
  const std::string geographic =
      "geography:\n  origin: {latitude: 61.0, longitude: 4.0}\n"
      "grid: {center: {latitude: 61.0, longitude: 4.0}, width: 8000, height: 8000, cell_size: 50}\n"
      "prior: {type: gaussian, mean: {latitude: 61.012, longitude: 4.031}, sigma: 700}\n"
      "vehicles:\n"
      "  - {name: a, start: {latitude: 60.985, longitude: 3.97, heading_deg: 30}}\n"
      "  - {name: b, start: {latitude: 61.02, longitude: 3.99, heading_deg: 0}}\n" +
      tail;
  const std::string metric =
      "grid: {center: [0, 0], width: 8000, height: 8000, cell_size: 50}\n"
      "prior: {type: gaussian, mean: [" +
      exact(m[0]) + ", " + exact(m[1]) +
      "], sigma: 700}\n"
      "vehicles:\n"
      "  - {name: a, start: {x: " +
      exact(a[0]) + ", y: " + exact(a[1]) +
      ", heading_deg: 30}}\n"
      "  - {name: b, start: {x: " +
      exact(b[0]) + ", y: " + exact(b[1]) + ", heading_deg: 0}}\n" + tail;
  // Metres east and north of the origin: 0.031° of longitude at 61° N is 1.67 km.
  EXPECT_NEAR(m[0], 1676.0, 5.0);
  const Scenario g = parse_scenario(geographic, "geo.yaml");
  const Scenario x = parse_scenario(metric, "metric.yaml");
  ASSERT_TRUE(g.origin.has_value());
  EXPECT_EQ(g.origin->latitude, 61.0);
  EXPECT_EQ(g.origin->longitude, 4.0);
  EXPECT_FALSE(x.origin.has_value());
  const PreparedScenario pg = prepare(g);
  const PreparedScenario px = prepare(x);
  ASSERT_TRUE(pg.origin.has_value());
  EXPECT_EQ(pg.origin->latitude, 61.0);
  ASSERT_EQ(pg.prior().cell_mass().size(), px.prior().cell_mass().size());
  double largest = 0.0;
  for (std::size_t k = 0; k < px.prior().cell_mass().size(); ++k)
    largest = std::max(largest, std::abs(pg.prior().cell_mass()[k] - px.prior().cell_mass()[k]));
  EXPECT_LT(largest, 1e-9);
  EXPECT_NEAR(pg.prior().outside_mass(), px.prior().outside_mass(), 1e-9);
  ASSERT_EQ(g.vehicles.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(g.vehicles[k].start.x, x.vehicles[k].start.x, 1e-6);
    EXPECT_NEAR(g.vehicles[k].start.y, x.vehicles[k].start.y, 1e-6);
    EXPECT_EQ(g.vehicles[k].start.heading, x.vehicles[k].start.heading);
    EXPECT_NEAR(pg.problem.searchers[k].start.x, px.problem.searchers[k].start.x, 1e-6);
    EXPECT_NEAR(pg.problem.searchers[k].start.y, px.problem.searchers[k].start.y, 1e-6);
  }
  EXPECT_EQ(pg.problem.prior_age, 0.0);
}

TEST(ScenarioGeography, OtherPositionsTakeTheGeographicFormToo) {
  const geo::LocalFrame frame(geo::GeoPoint{61.0, 4.0});
  const std::string head = "geography: {origin: {latitude: 61.0, longitude: 4.0}}\n";
  // Polygon vertices (mixed with metric ones), mixture means, a pattern's datum.
  const Scenario polygon = parse_scenario(head +
                                              "prior:\n  type: polygon\n  vertices:\n"
                                              "    - {latitude: 60.99, longitude: 3.99}\n"
                                              "    - {latitude: 60.99, longitude: 4.01}\n"
                                              "    - [0, 1000]\n",
                                          "p.yaml");
  const auto& vertices = std::get<PolygonPrior>(polygon.prior).vertices;
  ASSERT_EQ(vertices.size(), 3u);
  const auto v0 = frame.to_local({60.99, 3.99});
  EXPECT_NEAR(vertices[0][0], v0[0], 1e-9);
  EXPECT_NEAR(vertices[0][1], v0[1], 1e-9);
  EXPECT_EQ(vertices[2][1], 1000.0);
  const Scenario mixture = parse_scenario(head +
                                              "prior:\n  type: mixture\n  components:\n    - {mean: "
                                              "{latitude: 61.01, longitude: 4.0}, sigma: 300}\n",
                                          "m.yaml");
  EXPECT_NEAR(std::get<GaussianMixturePrior>(mixture.prior).components[0].gaussian.mean[1],
              frame.to_local({61.01, 4.0})[1], 1e-9);
  const Scenario pattern = parse_scenario(
      head +
          "planner: {type: pattern, pattern: expanding_square, datum: {latitude: 61.0, longitude: 4.01}}\n",
      "d.yaml");
  EXPECT_NEAR(std::get<PatternOptions>(pattern.planner.options).datum[0], frame.to_local({61.0, 4.01})[0],
              1e-9);
}

TEST(ScenarioGeography, WithoutGeographyTheOriginIsThePriorsGeographicPosition) {
  const Scenario s = parse_scenario(
      "prior: {type: gaussian, mean: {latitude: 61.0, longitude: 4.0}, sigma: 500}\n"
      "vehicle: {start: {latitude: 60.99, longitude: 4.0, heading_deg: 0}}\n",
      "o.yaml");
  ASSERT_TRUE(s.origin.has_value());
  EXPECT_EQ(s.origin->latitude, 61.0);
  EXPECT_EQ(s.origin->longitude, 4.0);
  const auto& gaussian = std::get<GaussianPrior>(s.prior);
  EXPECT_EQ(gaussian.mean[0], 0.0);
  EXPECT_EQ(gaussian.mean[1], 0.0);
  // 0.01° of latitude at 61° N: 1114 m.
  EXPECT_NEAR(s.start.x, 0.0, 1e-6);
  EXPECT_NEAR(s.start.y, -1114.3, 0.5);
  // A datum point's position serves the same way.
  const Scenario d = parse_scenario(
      "prior: {type: datum_point, position: {latitude: 61.5, longitude: 4.5}, error: 500}\n"
      "vehicle: {start: {latitude: 61.5, longitude: 4.49, heading_deg: 0}}\n",
      "d.yaml");
  ASSERT_TRUE(d.origin.has_value());
  EXPECT_EQ(d.origin->latitude, 61.5);
  EXPECT_NEAR(d.start.x, -532.6, 0.5);
  // Metric files have no origin.
  EXPECT_FALSE(parse_scenario("prior: {mean: [10, 20]}\n", "m.yaml").origin.has_value());
}

TEST(ScenarioGeography, PriorAgeIsTheStartTimeLessThePriorTime) {
  const Scenario s = parse_scenario(
      "prior: {type: gaussian, mean: [0, 0], sigma: 500, time: 2016-01-14T00:00:00Z}\n"
      "mission: {start_time: 2016-01-14T00:30:00Z, duration: 20}\n",
      "t.yaml");
  ASSERT_TRUE(s.start_time.has_value());
  ASSERT_TRUE(s.prior_time.has_value());
  EXPECT_EQ(geo::format_utc_time(*s.start_time), "2016-01-14T00:30:00Z");
  EXPECT_EQ(s.prior_age, 1800.0);
  const PreparedScenario p = prepare(s);
  EXPECT_EQ(p.problem.prior_age, 1800.0);
  ASSERT_TRUE(p.start_time.has_value());
  EXPECT_EQ(geo::format_utc_time(*p.start_time), "2016-01-14T00:30:00Z");
  // A zone other than Z is converted; without prior.time the prior describes the start (age 0).
  const Scenario zone = parse_scenario(
      "prior: {time: '2016-01-14T01:15:00+01:00'}\nmission: {start_time: 2016-01-14T00:30:00Z}\n", "z.yaml");
  EXPECT_EQ(zone.prior_age, 900.0);
  const Scenario none = parse_scenario("mission: {start_time: 2016-01-14T00:30:00Z}\n", "n.yaml");
  EXPECT_EQ(none.prior_age, 0.0);
  EXPECT_FALSE(none.prior_time.has_value());
  EXPECT_EQ(prepare(none).problem.prior_age, 0.0);
  // Without times, as before.
  const Scenario plain = parse_scenario("mission: {duration: 20}\n", "p.yaml");
  EXPECT_FALSE(plain.start_time.has_value());
  EXPECT_EQ(prepare(plain).problem.prior_age, 0.0);
  EXPECT_EQ(prepare(plain).problem.distress_window, 0.0);
}

TEST(ScenarioGeography, TheDistressWindowRunsFromThePriorTimeToDistressUntil) {
  const Scenario s = parse_scenario(
      "prior: {type: gaussian, mean: [0, 0], sigma: 500, time: 2016-01-14T00:00:00Z,\n"
      "        distress_until: '2016-01-14T01:20:00+01:00'}\n"
      "mission: {start_time: 2016-01-14T00:30:00Z, duration: 20}\n",
      "w.yaml");
  EXPECT_EQ(s.prior_age, 1800.0);
  EXPECT_EQ(s.distress_window, 1200.0);
  EXPECT_EQ(prepare(s).problem.distress_window, 1200.0);
  // The window may end at the start; without distress_until there is none.
  const Scenario whole = parse_scenario(
      "prior: {time: 2016-01-14T00:00:00Z, distress_until: 2016-01-14T00:30:00Z}\n"
      "mission: {start_time: 2016-01-14T00:30:00Z}\n",
      "a.yaml");
  EXPECT_EQ(whole.distress_window, 1800.0);
  const Scenario none = parse_scenario(
      "prior: {time: 2016-01-14T00:00:00Z}\nmission: {start_time: 2016-01-14T00:30:00Z}\n", "n.yaml");
  EXPECT_EQ(none.distress_window, 0.0);
}

TEST(ScenarioGeography, AnIsoLaunchTimeIsSecondsAfterTheStart) {
  const Scenario s = parse_scenario(
      "vehicles:\n"
      "  - {name: a, start: {x: -900, y: -900}, launch_time: 2016-01-14T00:32:30Z}\n"
      "  - {name: b, start: {x: 900, y: 900}, launch_time: 60}\n"
      "mission: {start_time: 2016-01-14T00:30:00Z, duration: 300}\n",
      "l.yaml");
  ASSERT_EQ(s.vehicles.size(), 2u);
  EXPECT_EQ(s.vehicles[0].launch_time, 150.0);
  EXPECT_EQ(s.vehicles[1].launch_time, 60.0);
  EXPECT_EQ(prepare(s).problem.searchers[0].launch_time, 150.0);
}

TEST(ScenarioGeography, ADatumPointsErrorIsItsFiftyPercentRadius) {
  // IAMSAR's probable error E: the circle of radius E about the datum holds half the mass, so
  // σ = E / √(2 ln 2) = E / 1.1774.
  const Scenario metres =
      parse_scenario("prior: {type: datum_point, position: [100, -50], error: 1000}\n", "e.yaml");
  const auto& g = std::get<GaussianPrior>(metres.prior);
  const double sigma = 1000.0 / std::sqrt(2.0 * std::log(2.0));
  EXPECT_NEAR(g.covariance[0], sigma * sigma, 1e-6);
  EXPECT_EQ(g.covariance[1], 0.0);
  EXPECT_NEAR(g.covariance[2], sigma * sigma, 1e-6);
  EXPECT_EQ(g.mean[0], 100.0);
  EXPECT_EQ(g.mean[1], -50.0);
  EXPECT_NEAR(1.0 - std::exp(-1000.0 * 1000.0 / (2.0 * g.covariance[0])), 0.5, 1e-12);
  const Scenario nm = parse_scenario("prior: {type: datum_point, position: [0, 0], error_nm: 1}\n", "n.yaml");
  EXPECT_NEAR(std::sqrt(std::get<GaussianPrior>(nm.prior).covariance[0]), 1852.0 / 1.1774100225154747, 1e-9);
  // On a fine grid, the mass within E of the datum is one half.
  const Scenario fine = parse_scenario(
      "grid: {center: [0, 0], width: 8000, height: 8000, cell_size: 10}\n"
      "prior: {type: datum_point, position: [0, 0], error: 1000}\n",
      "f.yaml");
  const Belief prior = make_prior_belief(fine.grid, fine.prior);
  double inside = 0.0;
  for (int j = 0; j < fine.grid.ny; ++j)
    for (int i = 0; i < fine.grid.nx; ++i) {
      const double x = fine.grid.x_min + (i + 0.5) * fine.grid.cell_size;
      const double y = fine.grid.y_min + (j + 0.5) * fine.grid.cell_size;
      if (std::hypot(x, y) <= 1000.0) inside += prior.mass(i, j);
    }
  EXPECT_NEAR(inside, 0.5, 5e-3);
}

TEST(ScenarioGeography, ADatumLineIsATrackOfGeographicWaypointsWithItsCrossTrackError) {
  const geo::LocalFrame frame(geo::GeoPoint{61.0, 4.0});
  const Scenario s = parse_scenario(
      "geography: {origin: {latitude: 61.0, longitude: 4.0}}\n"
      "prior:\n  type: datum_line\n  waypoints:\n"
      "    - {latitude: 60.95, longitude: 3.9}\n"
      "    - {latitude: 61.0, longitude: 4.0}\n"
      "    - [2000, 3000]\n"
      "  error_nm: 2\n",
      "l.yaml");
  const auto& line = std::get<LinePrior>(s.prior);
  ASSERT_EQ(line.waypoints.size(), 3u);
  const auto w0 = frame.to_local({60.95, 3.9});
  EXPECT_NEAR(line.waypoints[0][0], w0[0], 1e-9);
  EXPECT_NEAR(line.waypoints[0][1], w0[1], 1e-9);
  EXPECT_NEAR(line.waypoints[1][0], 0.0, 1e-9);
  EXPECT_NEAR(line.waypoints[1][1], 0.0, 1e-9);
  EXPECT_EQ(line.waypoints[2][0], 2000.0);
  // The cross-track error is read as the datum point's: σ = E / 1.1774; isotropic.
  EXPECT_NEAR(line.cross_track_sd, 2.0 * 1852.0 / 1.1774100225154747, 1e-9);
  EXPECT_FALSE(line.along_track_sd.has_value());
  const Scenario metres =
      parse_scenario("prior: {type: datum_line, waypoints: [[0, 0], [1000, 0]], error: 500}\n", "m.yaml");
  EXPECT_NEAR(std::get<LinePrior>(metres.prior).cross_track_sd, 500.0 / std::sqrt(2.0 * std::log(2.0)), 1e-9);
  // The prior is built on the grid: mass 1 less what falls off it.
  const Belief prior = make_prior_belief(metres.grid, metres.prior);
  EXPECT_NEAR(prior.total_mass(), 1.0, 1e-12);
  EXPECT_GT(prior.outside_mass(), 0.0);
}

TEST(ScenarioGeography, TheGeographicExampleStartsHalfAnHourAfterItsDatum) {
  const Scenario s = load_scenario_file((kExamples / "raft-geo-point.yaml").string());
  ASSERT_TRUE(s.origin.has_value());
  EXPECT_EQ(s.origin->latitude, 61.0);
  EXPECT_EQ(s.origin->longitude, 4.0);
  ASSERT_TRUE(s.start_time.has_value());
  EXPECT_EQ(geo::format_utc_time(*s.start_time), "2016-01-14T00:30:00Z");
  EXPECT_EQ(s.prior_age, 1800.0);
  EXPECT_NEAR(std::sqrt(std::get<GaussianPrior>(s.prior).covariance[0]), 1852.0 / 1.1774100225154747, 1e-9);
  EXPECT_EQ(s.duration, 1800.0);
  EXPECT_TRUE(s.grid.contains(s.start.x, s.start.y));
  // Its line twin: a three-waypoint track with a 2 NM cross-track error, mostly on the grid.
  const Scenario line = load_scenario_file((kExamples / "raft-geo-line.yaml").string());
  const auto& track = std::get<LinePrior>(line.prior);
  EXPECT_EQ(track.waypoints.size(), 3u);
  EXPECT_NEAR(track.cross_track_sd, 2.0 * 1852.0 / 1.1774100225154747, 1e-9);
  EXPECT_EQ(line.prior_age, 1800.0);
  EXPECT_TRUE(line.grid.contains(line.start.x, line.start.y));
  EXPECT_GT(make_prior_belief(line.grid, line.prior).grid_mass(), 0.95);
}

#endif

}  // namespace
}  // namespace castaway

TEST(ScenarioGrid, ATooLargeGridIsRefusedWithItsMemoryEstimate) {
  try {
    (void)castaway::parse_scenario("grid:\n  columns: 100000\n  rows: 100000\n", "big.yaml");
    FAIL() << "a 1e10-cell grid was accepted";
  } catch (const castaway::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("big.yaml:1"), std::string::npos) << what;
    EXPECT_NE(what.find("80 GB"), std::string::npos) << what;  // 1e10 cells × 8 bytes
  }
}

TEST(ScenarioGarbage, BinaryBytesAreReportedNotCrashedOn) {
  std::string garbage;
  for (int k = 0; k < 512; ++k) garbage.push_back(static_cast<char>((k * 73 + 11) % 256));
  EXPECT_THROW((void)castaway::parse_scenario(garbage, "garbage.bin"), castaway::ScenarioError);
  EXPECT_THROW((void)castaway::parse_scenario(std::string("\0\0\0", 3), "nul.yaml"), castaway::ScenarioError);
}

TEST(ScenarioGarbage, FuzzFindingANulAfterACommaIsRefusedAtOnce) {
  // libFuzzer found that yaml-cpp 0.7 loops without end on ",\0"; the parser refuses control bytes.
  try {
    (void)castaway::parse_scenario(std::string(",\0", 2), "fuzz.yaml");
    FAIL() << "accepted a NUL byte";
  } catch (const castaway::ScenarioError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("0x00"), std::string::npos) << e.what();
  }
  try {
    (void)castaway::parse_scenario("name: x\ngrid:\n  cell_size: 25\x01\n", "ctl.yaml");
    FAIL() << "accepted a control byte";
  } catch (const castaway::ScenarioError& e) {
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(ScenarioGarbage, EveryFuzzRegressionInputIsAnsweredWithAnError) {
  // Inputs the fuzzer found hanging the parser (yaml-cpp 0.7's LoadAll loops on some malformed
  // streams). Each must now be refused with a ScenarioError, promptly.
  int seen = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(CASTAWAY_SOURCE_DIR) + "/tests/fuzz-regressions")) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_THROW((void)castaway::parse_scenario(text, entry.path().filename().string()),
                 castaway::ScenarioError)
        << entry.path();
    ++seen;
  }
  EXPECT_GE(seen, 3);
}

TEST(ScenarioGrid, ASearchThatCannotFitInMemoryIsRefusedWithItsEstimate) {
  // 49 million cells and a 1000-step piecewise-constant horizon on a drifting target: each shared
  // prediction is a whole belief, about 400 GB in all.
  const std::string text =
      "grid:\n  columns: 7000\n  rows: 7000\n"
      "target:\n  motion: wind_drift\n  drift_towards_deg: 90\n"
      "planner:\n  type: piecewise_constant\n  parameters: 100\n  steps_per_parameter: 10\n"
      "mission:\n  duration: 1000\n";
  try {
    (void)castaway::parse_scenario(text, "huge.yaml");
    FAIL() << "accepted a search needing hundreds of GB";
  } catch (const castaway::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.key(), "grid") << what;
    EXPECT_NE(what.find("beliefs held at once"), std::string::npos) << what;
    EXPECT_NE(what.find(" GB"), std::string::npos) << what;
  }
}

namespace castaway {
namespace {

// ---------------------------------------------------------------------------------------------
// The coast and no-fly zones, from files beside the scenario

//! A folder of its own for a test's files.
std::filesystem::path fresh_folder(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("castaway_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

const char* const kCoastScenario = R"(geography: {origin: {latitude: 61, longitude: 4}}
prior: {type: gaussian, mean: [0, 0], sigma: 500}
coast:
  file: geo/land.geojson
no_fly_zones:
  - name: range
    file: zone.geojson
    floor: 0
    ceiling: 1000
  - name: high
    vertices: [[-1500, 1000], [-1000, 1000], [-1000, 1500]]
    floor: 2000
vehicles:
  - name: low
  - name: high
    altitude: 2500
    start: {x: 900, y: -900}
mission: {duration: 30}
)";

// Land east of 4.005° E (about 270 m east of the prior's mean), and a zone north of the prior.
const char* const kLand =
    R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry":
    {"type": "MultiPolygon", "coordinates": [[[[4.005, 60.9], [4.2, 60.9], [4.2, 61.1], [4.005, 61.1],
    [4.005, 60.9]]]]}}]})";
const char* const kZone =
    R"({"type": "Polygon", "coordinates": [[[3.99, 61.01], [4.0, 61.01], [4.0, 61.015], [3.99, 61.01]]]})";

TEST(CoastAndNoFly, TheCoastAndZonesAreReadBesideTheScenarioAndThePriorOnLandIsRemoved) {
  const auto dir = fresh_folder("coast");
  std::filesystem::create_directories(dir / "geo");
  write(dir / "geo" / "land.geojson", kLand);
  write(dir / "zone.geojson", kZone);
  const Scenario s = parse_scenario(kCoastScenario, (dir / "coast.yaml").string());
  ASSERT_TRUE(s.coast);
  EXPECT_EQ(s.coast->file, "geo/land.geojson");
  ASSERT_EQ(s.coast->land->polygons().size(), 1u);
  ASSERT_EQ(s.no_fly.size(), 2u);
  EXPECT_EQ(s.no_fly[0].name, "range");
  EXPECT_EQ(s.no_fly[0].floor, 0.0);
  EXPECT_EQ(s.no_fly[0].ceiling, 1000.0);
  EXPECT_TRUE(std::isinf(s.no_fly[1].ceiling));
  // The zone from the file lies where its corners project.
  EXPECT_TRUE(s.no_fly[0].area.contains({-200.0, 1150.0}));
  // The default altitude is the radar's; a vehicle's own overrides it.
  const auto team = team_of(s);
  EXPECT_EQ(altitude_of(s, team[0]), 250.0);
  EXPECT_EQ(altitude_of(s, team[1]), 2500.0);
  const PreparedScenario p = prepare(s);
  EXPECT_EQ(p.problem.searchers[0].altitude, 250.0);
  EXPECT_EQ(p.problem.searchers[1].altitude, 2500.0);
  ASSERT_EQ(p.problem.no_fly.size(), 2u);
  // About Φ(−270 / 500) ≈ 0.29 of the prior lay east of the coast line.
  EXPECT_NEAR(p.problem.prior_on_land, 0.29, 0.03);
  const auto mask = s.coast->land->cell_mask(p.prior().grid());
  double on_land = 0.0;
  for (std::size_t c = 0; c < mask.size(); ++c)
    if (mask[c]) on_land += p.prior().cell_mass()[c];
  EXPECT_EQ(on_land, 0.0);
  EXPECT_NEAR(p.prior().total_mass(), 1.0, 1e-9);
  // Flown: neither vehicle enters a zone that applies to it, and the share removed is reported.
  const MissionResult r = run_scenario(s);
  EXPECT_EQ(r.prior_on_land, p.problem.prior_on_land);
  for (std::size_t v = 0; v < r.tracks.size(); ++v)
    for (const Pose& pose : r.tracks[v].poses)
      EXPECT_EQ(zone_containing(s.no_fly, p.problem.searchers[v].altitude, {pose.x, pose.y}), nullptr);
}

TEST(CoastAndNoFly, BadGeoJsonIsRefusedNamingTheFileAndWhereInIt) {
  const auto dir = fresh_folder("coast_bad");
  const auto refused = [&](const std::string& geojson, const std::string& says) {
    write(dir / "land.geojson", geojson);
    try {
      (void)parse_scenario("geography: {origin: {latitude: 61, longitude: 4}}\ncoast: {file: land.geojson}\n",
                           (dir / "bad.yaml").string());
      ADD_FAILURE() << "accepted: " << geojson;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.key(), "coast.file") << e.what();
      EXPECT_EQ(e.line(), 2) << e.what();
      EXPECT_EQ(e.constraint().rfind("land.geojson: ", 0), 0u) << e.what();
      EXPECT_NE(e.constraint().find(says), std::string::npos) << e.what();
    }
  };
  refused(R"({"type": "Polygon", "coordinates": [[[4, 61], [4.1, 61], [4.1, 61.1], [4, 61.1]]]})",
          "ring 0: does not close");
  refused(R"({"type": "Polygon", "coordinates": [[[4, 61], [4.1, 61], [4.1, 91], [4, 61]]]})",
          "ring 0, position 2: latitude 91 lies beyond ±90°");
  refused(R"({"type": "Polygon", "coordinates": [[[4, 61], [4.1, 61])", "not JSON");
  refused(R"({"type": "Point", "coordinates": [4, 61]})", "a Point is not an area");
  // The land holding all the prior's grid mass: refused by prepare().
  write(dir / "land.geojson",
        R"({"type": "Polygon", "coordinates": [[[3, 60], [5, 60], [5, 62], [3, 62], [3, 60]]]})");
  const Scenario drowned =
      parse_scenario("geography: {origin: {latitude: 61, longitude: 4}}\ncoast: {file: land.geojson}\n",
                     (dir / "s.yaml").string());
  try {
    (void)prepare(drowned);
    ADD_FAILURE() << "a prior all on land was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "coast.file") << e.what();
  }
}

}  // namespace
}  // namespace castaway
