"""Type stubs of castaway's C++ module (python/src/*.cpp); tests/test_stubs.py checks
that they name what the module holds."""

from typing import Callable, Optional, Sequence

import numpy as np
import numpy.typing as npt

class ScenarioError(ValueError):
    """A scenario that cannot be used; str() is the command line's message."""

    file: str
    line: int
    key: str
    constraint: str

class Scenario:
    """A validated search scenario (docs/scenario.md)."""

    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def duration(self) -> float:
        """Search time [s]."""
    @property
    def dt(self) -> float:
        """Scan period [s]."""
    @property
    def report_times(self) -> list[float]: ...
    @property
    def snapshot_times(self) -> list[float]: ...
    @property
    def origin(self) -> Optional[tuple[float, float]]:
        """(latitude, longitude) [deg] of the local frame's origin, or None."""

class MissionResult:
    """What a mission flew and found; its arrays are read-only views of its own data."""

    @property
    def times(self) -> npt.NDArray[np.float64]:
        """Time of each scan [s]."""
    @property
    def cumulative_pod(self) -> npt.NDArray[np.float64]: ...
    @property
    def first_detection(self) -> npt.NDArray[np.float64]: ...
    @property
    def no_detection(self) -> npt.NDArray[np.float64]: ...
    @property
    def interrupted(self) -> bool: ...
    @property
    def plans(self) -> int: ...
    @property
    def evaluations(self) -> int: ...
    @property
    def wall_seconds(self) -> float: ...
    @property
    def planning_seconds(self) -> float: ...
    @property
    def searchers(self) -> list[str]: ...
    @property
    def snapshot_times(self) -> list[float]: ...
    def positions(self, searcher: int = 0) -> npt.NDArray[np.float64]:
        """(K + 1) x 3: x east [m], y north [m], heading [rad]."""
    def belief(self, index: int) -> npt.NDArray[np.float64]:
        """The normalised posterior of snapshot `index`, rows south to north."""
    def belief_grid(self, index: int) -> dict[str, float | int]:
        """x_min, y_min, cell_size [m], columns, rows of snapshot `index`'s grid."""
    def cumulative_pod_at(self, time: float) -> float: ...
    def detected(self, searcher: int = 0) -> npt.NDArray[np.float64]:
        """Its K shares of p_k."""
    @property
    def least_separation(self) -> float: ...
    @property
    def mean_time_to_detection(self) -> dict[str, float]:
        """Eq. (10): within_search, lower_bound, estimate [s], tail_hazard, undetected."""

class Stop:
    """A request to stop a mission, to set from any thread."""

    def __init__(self) -> None: ...
    def set(self) -> None: ...
    def is_set(self) -> bool: ...

def load_scenario(path: str) -> Scenario: ...
def parse_scenario(text: str, source: str = "<string>") -> Scenario: ...
def paper_scenario() -> Scenario: ...
def run(
    scenario: Scenario,
    progress: Optional[Callable[[int, int, float], None]] = None,
    stop: Optional[Stop] = None,
) -> MissionResult:
    """Flies the scenario's mission as `castaway run` does; seconds and metres."""
def summary(scenario: Scenario, result: MissionResult) -> dict: ...

# The core layer.

Array = npt.NDArray[np.float64]

class Grid:
    """Square cells over the search area, x east and y north [m]; rows south to north."""

    def __init__(
        self, x_min: float = -2000.0, y_min: float = -2000.0, cell_size: float = 25.0, columns: int = 160, rows: int = 160
    ) -> None: ...
    @staticmethod
    def centered(x: float, y: float, width: float, height: float, cell_size: float) -> Grid: ...
    x_min: float
    y_min: float
    cell_size: float
    columns: int
    rows: int
    x_max: float
    y_max: float
    cell_count: int
    def cell_of(self, x: float, y: float) -> Optional[tuple[int, int]]: ...
    def centers(self) -> tuple[Array, Array]: ...

class Pose:
    """x east [m], y north [m], heading [rad] counter-clockwise from east."""

    def __init__(self, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> None: ...
    x: float
    y: float
    heading: float

class Vehicle:
    """Constant speed [m/s], turn rate limited [rad/s], Eq. (13)–(17)."""

    def __init__(self, speed: float = 50.0, max_turn_rate: float = 1.1607) -> None: ...
    speed: float
    max_turn_rate: float

def advance(pose: Pose, turn_rate: float, speed: float, dt: float) -> Pose: ...

class Belief:
    """Probability mass per cell, and outside the grid."""

    def __init__(self, grid: Grid, mass: npt.ArrayLike, outside_mass: float = 0.0) -> None: ...
    grid: Grid
    mass: Array
    outside_mass: float
    grid_mass: float
    total_mass: float
    layer_count: int
    def mean(self) -> tuple[float, float]: ...
    def covariance(self) -> tuple[float, float, float]: ...
    def normalized(self) -> Belief: ...
    def coarsened(self, factor: int) -> Belief: ...

class GaussianPrior:
    def __init__(
        self, mean: tuple[float, float] = (0.0, 0.0), covariance: tuple[float, float, float] = (250000.0, 0.0, 250000.0)
    ) -> None: ...
    mean: tuple[float, float]
    covariance: tuple[float, float, float]

class GaussianMixturePrior:
    def __init__(self, components: list[tuple[float, GaussianPrior]]) -> None: ...

class RectanglePrior:
    def __init__(self, min: tuple[float, float], max: tuple[float, float]) -> None: ...

class PolygonPrior:
    def __init__(self, vertices: list[tuple[float, float]]) -> None: ...

Prior = GaussianPrior | GaussianMixturePrior | RectanglePrior | PolygonPrior

def prior_belief(grid: Grid, prior: Prior) -> Belief: ...

class SensorModel:
    """Subclass it: detection_probability(ground_range) -> float and name() -> str."""

    def __init__(self) -> None: ...
    def detection_probability(self, ground_range: float) -> float: ...
    def range_below(self, threshold: float) -> float: ...
    def name(self) -> str: ...

class RadarParameters:
    def __init__(
        self,
        p_std: float = 0.8,
        d_std: float = 250.0,
        altitude: float = 250.0,
        alpha: float = 0.004,
        alpha_std: float = 0.004,
    ) -> None: ...
    p_std: float
    d_std: float
    altitude: float
    alpha: float
    alpha_std: float

class RadarSensor(SensorModel):
    def __init__(self, parameters: RadarParameters = ...) -> None: ...
    parameters: RadarParameters

class DiscParameters:
    def __init__(self, p_max: float = 0.9, radius: float = 200.0, edge_width: float = 100.0) -> None: ...

class DiscSensor(SensorModel):
    def __init__(self, parameters: DiscParameters = ...) -> None: ...

class DetectionTable:
    def __init__(self, sensor: SensorModel, threshold: float = 1e-5, samples: int = 4096) -> None: ...
    window_radius: float
    threshold: float
    neglected_fraction: float
    sweep_area: float
    def detection_probability(self, ground_range: float) -> float: ...
    def detected_mass(self, belief: Belief, x: float, y: float) -> float: ...
    def truncated(self, threshold: float) -> DetectionTable: ...

class MotionModel:
    name: str
    is_stationary: bool
    def predict(self, belief: Belief, t: float, dt: float) -> Belief: ...

class StationaryTarget(MotionModel):
    def __init__(self) -> None: ...

class WindDrift:
    def __init__(
        self,
        direction_mean: float = 0.0,
        direction_sd: float = 0.3,
        speed_shape_a: float = 4.0,
        speed_shape_b: float = 5.0,
        max_wind_speed: float = 60.0,
        leeway: float = 1.0,
    ) -> None: ...
    def mean_velocity(self) -> tuple[float, float]: ...

class KernelMotion(MotionModel):
    def __init__(self, drift: WindDrift, follow_drift: bool = True) -> None: ...
    @staticmethod
    def drift_diffusion(
        velocity: tuple[float, float], diffusion: tuple[float, float, float], follow_drift: bool = True
    ) -> KernelMotion: ...
    frame_velocity: tuple[float, float]

class Scan:
    def __init__(self, time: float, searcher: int, pose: Pose) -> None: ...
    time: float
    searcher: int
    pose: Pose

class StepRecord:
    step: int
    time: float
    no_detection: float
    first_detection: float
    cumulative_pod: float
    log_no_detection: float
    outside_mass: float

class SearchFilter:
    def __init__(
        self,
        prior: Belief,
        motion: MotionModel,
        sensors: list[DetectionTable],
        prediction_drift: float = 0.25,
        max_scans_per_prediction: int = 3600,
    ) -> None: ...
    def predict(self, dt: float) -> None: ...
    def observe(self, scans: list[Scan]) -> StepRecord: ...
    def observe_detection(self, scan: Scan) -> float: ...
    belief: Belief
    time: float
    step: int
    cumulative_pod: float
    log_no_detection: float
    scans_per_prediction: int

class Searcher:
    def __init__(
        self,
        name: str,
        vehicle: Vehicle,
        detection: DetectionTable,
        start: Pose,
        launch_time: float = 0.0,
        endurance: float = ...,
        altitude: float = 300.0,
    ) -> None: ...
    name: str
    vehicle: Vehicle
    detection: DetectionTable
    start: Pose
    launch_time: float
    endurance: float
    altitude: float

# Planners.

class Plan:
    def __init__(self, controls: list[list[float]], utility: float = 0.0) -> None: ...
    controls: list[list[float]]
    utility: float
    evaluations: int
    compute_seconds: float
    status: str

class PlanningProblem:
    """Valid during the plan() call it is given to."""

    belief: Belief
    predicted: Optional[Belief]
    time: float
    dt: float
    steps_remaining: int
    separation: float
    team_size: int
    stop_requested: bool
    def pose(self, searcher: int = 0) -> Pose: ...
    def vehicle(self, searcher: int = 0) -> Vehicle: ...
    def previous_plan(self, searcher: int = 0) -> list[float]: ...
    def detection(self, searcher: int = 0) -> DetectionTable: ...
    def flies(self, searcher: int, time: float) -> bool: ...
    def rollout(self, controls: Sequence[float] | Sequence[Sequence[float]]) -> tuple[float, float]: ...

class Planner:
    """Subclass it: plan(problem) -> Plan | turn rates per searcher."""

    def __init__(self) -> None: ...
    def reset(self) -> None: ...
    def replan_period(self) -> int: ...
    def name(self) -> str: ...

class GreedyPlanner(Planner):
    def __init__(
        self,
        coarse_samples: int = 9,
        turn_rate_tolerance: float = 5e-3,
        planning_threshold: float = 1e-4,
        team: str = "joint",
        max_evaluations: int = 0,
        max_seconds: float = 0.0,
    ) -> None: ...

class PiecewiseConstantPlanner(Planner):
    def __init__(
        self,
        parameters: int = 12,
        steps_per_parameter: int = 10,
        objective: str = "detection_probability",
        replan_period: int = 0,
        max_evaluations: int = 6000,
        restarts: int = 2,
        seed: int = 1,
        global_optimizer: str = "cross_entropy",
        local_optimizer: str = "gradient",
        threads: int = 0,
    ) -> None: ...

class PatternPlanner(Planner):
    def __init__(
        self,
        pattern: str,
        datum: tuple[float, float] = (0.0, 0.0),
        orientation: float = 0.0,
        track_spacing: float = 0.0,
        sector_radius: float = 0.0,
        half_extent: tuple[float, float] = (1000.0, 1000.0),
        follow_drift: bool = True,
    ) -> None: ...

class RandomWalkPlanner(Planner):
    def __init__(self, seed: int = 1, hold: int = 10) -> None: ...

# Problems, missions, evaluation, outputs.

class SearchProblem:
    def __init__(
        self,
        prior: Belief,
        motion: MotionModel,
        searchers: list[Searcher],
        duration: float = 300.0,
        dt: float = 1.0,
        snapshot_times: list[float] = ...,
        separation: float = 150.0,
        prior_age: float = 0.0,
        threads: int = 0,
        land: Optional[Area] = None,
        no_fly: list[NoFlyZone] = ...,
        communication: Optional[Communication] = None,
    ) -> None: ...
    prior: Belief
    prior_on_land: float
    no_fly: list[NoFlyZone]
    motion: MotionModel
    searchers: list[Searcher]
    duration: float
    dt: float
    snapshot_times: list[float]
    scans: int
    separation: float
    prior_age: float
    decentralised: bool

def run_mission(
    problem: SearchProblem,
    planner: Planner,
    progress: Optional[Callable[[int, int, float], None]] = None,
    stop: Optional[Stop] = None,
) -> MissionResult: ...

class PreparedScenario:
    problem: SearchProblem
    planner: Planner

def prepare(scenario: Scenario) -> PreparedScenario: ...

class Mission:
    """A centralised search flown one step at a time: advance, predict, observe."""

    def __init__(self, problem: SearchProblem) -> None: ...
    step: int
    total_steps: int
    done: bool
    time: float
    poses: list[Pose]
    belief: Belief
    cumulative_pod: float
    def flies(self, searcher: int) -> bool: ...
    def needs_plan(self, planner: Planner) -> bool: ...
    def plan(self, planner: Planner) -> Plan: ...
    def advance(self, turn_rates: Optional[Sequence[float]] = None) -> None: ...
    def predict(self) -> None: ...
    def observe(self) -> StepRecord: ...
    def result(self) -> MissionResult: ...
    def finish(self) -> MissionResult: ...

class Evaluation:
    trials: int
    detected: int
    time: Array
    predicted: Array
    empirical: Array
    lower: Array
    upper: Array
    detection_time: Array
    restricted_mttd_empirical: float
    restricted_mttd_predicted: float
    restricted_mttd_standard_error: float
    seconds: float
    def scan_at(self, time: float) -> int: ...
    def largest_z(self) -> float: ...

def evaluate(
    problem: SearchProblem,
    result: MissionResult,
    trials: int = 10000,
    seed: int = 1,
    threads: int = 0,
    confidence: float = 0.95,
) -> Evaluation: ...

class ComparisonRow:
    scenario: str
    planner: str
    times: list[float]
    predicted: list[float]
    empirical: list[float]
    lower: list[float]
    upper: list[float]
    restricted_mttd_empirical: float
    restricted_mttd_standard_error: float
    compute_per_simulated_second: float
    mission: MissionResult

def planner_names() -> list[str]: ...
def with_named_planner(scenario: Scenario, planner: str) -> Scenario: ...
def randomized_scenarios(base: Scenario, count: int, seed: int = 1) -> list[Scenario]: ...
def compare_planners(
    scenarios: list[Scenario], planners: list[str], trials: int = 2000, seed: int = 1, threads: int = 0
) -> list[ComparisonRow]: ...
def comparison_markdown(rows: list[ComparisonRow]) -> str: ...
def comparison_csv(rows: list[ComparisonRow]) -> str: ...

class OutputRefused(OSError):
    """An output folder castaway may not write."""

def write_outputs(scenario: Scenario, result: MissionResult, folder: str, replace: bool = False) -> list[str]: ...
def search_geojson(scenario: Scenario, result: MissionResult) -> str: ...

# Fields, leeway and the local frame.

class LocalFrame:
    def __init__(self, latitude: float, longitude: float) -> None: ...
    def to_local(self, latitude: float, longitude: float) -> tuple[float, float]: ...
    def to_geographic(self, x: float, y: float) -> tuple[float, float]: ...

class VectorField:
    """A 2-vector field [m/s] in frame axes over the frame [m] and the mission clock [s]."""

    def value(self, x: float, y: float, t: float) -> list[float]: ...
    def covers(self, x: float, y: float, t: float) -> bool: ...
    time_coverage: list[float]
    description: str

class ConstantField(VectorField):
    def __init__(self, vector: tuple[float, float], description: str = "constant field") -> None: ...

class TimeSeriesField(VectorField):
    def __init__(
        self,
        times: list[float],
        vectors: list[tuple[float, float]],
        description: str = "time series",
        fallback: Optional[tuple[float, float]] = None,
    ) -> None: ...

def read_netcdf_field(
    path: str, quantity: str, frame: LocalFrame, clock_zero: str, fallback: Optional[tuple[float, float]] = None
) -> VectorField: ...
def leeway_classes() -> list[tuple[str, str]]: ...

class LeewayDrift(MotionModel):
    def __init__(
        self,
        object_class: str,
        wind: VectorField,
        current: Optional[VectorField] = None,
        jibing_rate: float = ...,
        drift_start: float = 0.0,
        prediction_interval: float = 300.0,
        land: Optional[Area] = None,
    ) -> None: ...

class Route:
    searcher: str
    waypoints: Array
    tolerance: float
    deviation: float
    timed_deviation: float

def route(problem: SearchProblem, result: MissionResult, searcher: int = 0, tolerance: float = 25.0) -> Route: ...
def route_pod(problem: SearchProblem, result: MissionResult, routes: list[Route]) -> tuple[float, float]: ...
def qgc_plan(route: Route, aircraft: Searcher, frame: LocalFrame) -> str: ...
def waypoint_list(route: Route, aircraft: Searcher, frame: LocalFrame) -> str: ...
def search_kml(scenario: Scenario, result: MissionResult) -> str: ...

class Area:
    def __init__(self, polygons: list[list[list[tuple[float, float]]]]) -> None: ...
    def contains(self, x: float, y: float) -> bool: ...
    def distance(self, x: float, y: float) -> float: ...
    bounds: tuple[float, float, float, float]

class NoFlyZone:
    def __init__(self, name: str, area: Area, floor: float = ..., ceiling: float = ...) -> None: ...
    name: str
    floor: float
    ceiling: float

class Communication:
    def __init__(
        self,
        range: float = ...,
        loss: float = 0.0,
        latency: int = 0,
        seed: int = 1,
        plans: str = "joint",
        positions_known: bool = True,
    ) -> None: ...
    range: float
    loss: float
    latency: int
    positions_known: bool
    plans: str
