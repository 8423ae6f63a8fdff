"""Shared fixtures: the paper's scenario flown once, the repository's examples, the CLI."""
import os
import pathlib

import pytest

import castaway

SOURCE = pathlib.Path(os.environ.get("CASTAWAY_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = SOURCE / "examples"


@pytest.fixture(scope="session")
def paper():
    return castaway.paper_scenario()


@pytest.fixture(scope="session")
def paper_result(paper):
    return castaway.run(paper)


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("CASTAWAY_CLI")
    if not path:
        pytest.skip("CASTAWAY_CLI is not set (ctest sets it)")
    return path
