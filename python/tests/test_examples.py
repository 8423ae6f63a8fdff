"""The numbered examples' Python twins (examples/api/0N_*.py): each runs, passes its own checks,
and prints the key numbers of its C++ twin to the bit."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import SOURCE

EXAMPLES = SOURCE / "examples" / "api"
TWINS = sorted(p.stem for p in EXAMPLES.glob("0*.py"))


def key_numbers(output):
    numbers = {}
    for line in output.splitlines():
        name, sep, value = line.partition(" = ")
        if sep and name.replace("_", "").isalnum():
            numbers[name] = float(value)
    return numbers


def test_every_cpp_example_has_a_python_twin():
    assert TWINS == sorted(p.stem for p in EXAMPLES.glob("0*.cpp"))
    assert len(TWINS) == 5


@pytest.mark.parametrize("name", TWINS)
def test_the_python_twin_gives_the_cpp_examples_numbers(name, tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(EXAMPLES), os.environ.get("PYTHONPATH", "")]))
    python = subprocess.run([sys.executable, str(EXAMPLES / f"{name}.py"), str(tmp_path / "py")], env=env,
                            capture_output=True, text=True, timeout=600)
    assert python.returncode == 0, python.stdout + python.stderr
    assert "CHECK FAILED" not in python.stdout
    twin = os.environ.get("CASTAWAY_CPP_EXAMPLES")
    if not twin:
        pytest.skip("CASTAWAY_CPP_EXAMPLES is not set (ctest sets it)")
    cpp = subprocess.run([str(pathlib.Path(twin) / name), str(tmp_path / "cpp")], capture_output=True, text=True,
                         timeout=600)
    assert cpp.returncode == 0, cpp.stdout + cpp.stderr
    mine, theirs = key_numbers(python.stdout), key_numbers(cpp.stdout)
    shared = sorted(set(mine) & set(theirs))
    assert len(shared) >= 4, (sorted(mine), sorted(theirs))
    assert len(shared) == len(mine), f"numbers the C++ twin does not print: {sorted(set(mine) - set(theirs))}"
    for key in shared:
        assert mine[key] == theirs[key], key
