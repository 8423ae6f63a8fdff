"""The type stubs name what the module holds; results as xarray Datasets with units."""
import ast
import pathlib

import numpy as np
import pytest

import castaway
from castaway import _castaway

from conftest import EXAMPLES

STUBS = pathlib.Path(castaway.__file__).with_name("_castaway.pyi")


def stubbed():
    tree = ast.parse(STUBS.read_text())
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {
        n.name: {m.name for m in n.body if isinstance(m, ast.FunctionDef)}
        | {m.target.id for m in n.body if isinstance(m, ast.AnnAssign)}
        for n in tree.body
        if isinstance(n, ast.ClassDef)
    }
    return functions, classes


def test_every_function_of_the_module_has_a_stub_and_every_stub_a_function():
    functions, classes = stubbed()
    public = {n for n in dir(_castaway) if not n.startswith("_")}
    assert functions | set(classes) == public


@pytest.mark.parametrize("name", ["Scenario", "MissionResult"])
def test_every_member_of_a_class_has_a_stub(name):
    _, classes = stubbed()
    members = {n for n in dir(getattr(_castaway, name)) if not n.startswith("_")}
    assert classes[name] == members


def test_the_stubs_ship_beside_the_module():
    assert STUBS.exists()
    assert STUBS.with_name("py.typed").exists()


def test_a_result_becomes_a_dataset_with_coordinates_and_units(paper, paper_result):
    ds = castaway.to_dataset(paper_result, paper)
    np.testing.assert_array_equal(ds.cumulative_pod.values, paper_result.cumulative_pod)
    assert ds.time.attrs["units"] == "s"
    assert ds.x.attrs["units"] == "m" and ds.heading.attrs["units"] == "rad"
    assert ds.cumulative_pod.sel(time=120.0).item() == paper_result.cumulative_pod_at(120.0)
    assert ds.x.sel(searcher=paper_result.searchers[0], track_time=0.0).item() == -900.0
    assert ds.belief.dims == ("snapshot_time", "row", "column")
    assert ds.belief.sizes == {"snapshot_time": 4, "row": 160, "column": 160}
    assert ds.cell_x.isel(snapshot_time=0, column=0).item() == -2000.0 + 12.5
    assert ds.attrs["scenario"] == "paper-static-greedy"


def test_a_drifting_grid_moves_between_snapshots_in_the_dataset():
    scenario = castaway.load_scenario(str(EXAMPLES / "paper-drift-greedy.yaml"))
    result = castaway.run(scenario)
    ds = castaway.to_dataset(result)
    east = ds.cell_x.isel(column=0).values
    assert np.all(np.diff(east) > 0.0)  # the grid follows the mean drift east
    np.testing.assert_allclose(ds.cell_y.isel(row=0).values, ds.cell_y.isel(row=0).values[0])
    grid = result.belief_grid(len(result.snapshot_times) - 1)
    assert east[-1] == grid["x_min"] + 0.5 * grid["cell_size"]
