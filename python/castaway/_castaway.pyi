"""Type stubs of castaway's C++ module (python/castaway_module.cpp); tests/test_stubs.py checks
that they name what the module holds."""

from typing import Callable, Optional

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
