"""castaway: Bayesian search planning for a lost target.

The library's layers as Python objects. Units: seconds, metres, radians (headings counter-clockwise
from east), probabilities.

- scenarios: :func:`load_scenario` (a YAML file, docs/scenario.md), :func:`parse_scenario` (YAML
  text), :func:`scenario_from_dict` (a dict of the same keys), :func:`paper_scenario`;
- the core, built from objects: :class:`Grid`, :class:`Belief` and the priors
  (:class:`GaussianPrior`, ..., :func:`prior_belief`), :class:`Vehicle` and :func:`advance`,
  sensors (:class:`RadarSensor`, :class:`DiscSensor`, or a :class:`SensorModel` subclass written
  in Python) tabulated as a :class:`DetectionTable`, motion models (:class:`StationaryTarget`,
  :class:`KernelMotion` with a :class:`WindDrift`, :class:`LeewayDrift` through wind and current
  fields: :class:`ConstantField`, :class:`TimeSeriesField`, :func:`read_netcdf_field` in a
  :class:`LocalFrame`), the filter (:class:`SearchFilter`) and
  :class:`Searcher`;
- planners: :class:`GreedyPlanner`, :class:`PiecewiseConstantPlanner`, :class:`PatternPlanner`,
  :class:`RandomWalkPlanner`, or a :class:`Planner` subclass written in Python;
- missions: :func:`run` (a scenario, as ``castaway run`` flies it), :func:`run_mission` (a
  :class:`SearchProblem` with any planner), :class:`Mission` (one step at a time), each giving a
  :class:`MissionResult` whose arrays view the C++ data;
- evaluation and comparison: :func:`evaluate`, :func:`compare_planners`;
- the files the team loads: :func:`write_outputs`, or each on its own: :func:`search_geojson`,
  :func:`search_kml`, :func:`route` with :func:`qgc_plan` and :func:`waypoint_list`, :func:`route_pod`;
- helpers: :mod:`castaway.plot` (matplotlib) and :func:`to_dataset` (xarray).

>>> import castaway
>>> result = castaway.run(castaway.paper_scenario())
>>> round(float(result.cumulative_pod[-1]), 3)
0.925
"""
import json as _json

from ._castaway import (  # noqa: F401
    Area,
    Belief,
    ComparisonRow,
    Communication,
    ConstantField,
    DetectionTable,
    DiscParameters,
    DiscSensor,
    Evaluation,
    GaussianMixturePrior,
    GaussianPrior,
    GreedyPlanner,
    Grid,
    KernelMotion,
    LeewayDrift,
    LocalFrame,
    Mission,
    MissionResult,
    MotionModel,
    NoFlyZone,
    OutputRefused,
    PatternPlanner,
    PiecewiseConstantPlanner,
    Plan,
    Planner,
    PlanningProblem,
    PolygonPrior,
    Pose,
    PreparedScenario,
    RadarParameters,
    RadarSensor,
    RandomWalkPlanner,
    RectanglePrior,
    Route,
    Scan,
    Scenario,
    ScenarioError,
    SearchFilter,
    SearchProblem,
    Searcher,
    SensorModel,
    StationaryTarget,
    StepRecord,
    Stop,
    TimeSeriesField,
    Vehicle,
    VectorField,
    WindDrift,
    advance,
    compare_planners,
    comparison_csv,
    comparison_markdown,
    evaluate,
    leeway_classes,
    load_scenario,
    paper_scenario,
    parse_scenario,
    planner_names,
    prepare,
    prior_belief,
    qgc_plan,
    randomized_scenarios,
    read_netcdf_field,
    route,
    route_pod,
    run,
    run_mission,
    search_geojson,
    search_kml,
    summary,
    with_named_planner,
    waypoint_list,
    write_outputs,
)
from . import plot  # noqa: F401  (matplotlib is imported when a picture is drawn)
from .datasets import to_dataset  # noqa: F401


def scenario_from_dict(scenario, source="<dict>"):
    """A scenario from a dict with the keys of a scenario file (docs/scenario.md), validated as
    :func:`load_scenario` validates a file. The dict is written as indented JSON (which is YAML), so
    that a :class:`ScenarioError`'s ``line`` points into ``Scenario.text``; ``source`` labels it in
    messages, and relative ``file:`` paths are taken from the current directory."""
    if not isinstance(scenario, dict):
        raise TypeError(f"scenario_from_dict: a dict is needed, not {type(scenario).__name__}")
    try:
        text = _json.dumps(scenario, indent=2, allow_nan=False)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{source}: the scenario cannot be written as YAML: {error}") from None
    return parse_scenario(text, source)


__all__ = sorted(
    name for name in dir() if not name.startswith("_") and name not in {"datasets", "json"}
)
