"""castaway: Bayesian search planning for a lost target.

Scenarios (YAML files, docs/scenario.md), missions flown as ``castaway run`` flies them, and
their results, with NumPy arrays that view the C++ data. Units: seconds, metres, radians.

>>> import castaway
>>> result = castaway.run(castaway.paper_scenario())
>>> round(float(result.cumulative_pod[-1]), 3)
0.925
"""
from ._castaway import (  # noqa: F401
    MissionResult,
    Scenario,
    ScenarioError,
    Stop,
    load_scenario,
    paper_scenario,
    parse_scenario,
    run,
    summary,
)
from . import plot  # noqa: F401  (matplotlib is imported when a picture is drawn)
from .datasets import to_dataset  # noqa: F401

__all__ = [
    "MissionResult",
    "Scenario",
    "ScenarioError",
    "Stop",
    "load_scenario",
    "paper_scenario",
    "parse_scenario",
    "run",
    "summary",
    "to_dataset",
]
