"""Fixtures of the Python module's tests: the references they compare against (the `poiplan`
command, the test plugins, the repository's configurations), from the environment that
python/CMakeLists.txt's ctest entry sets."""
import os
import pathlib
import subprocess

import pytest

import poiplan

EXE = os.environ.get("POIPLAN_EXE", "")
TEST_PLUGINS = os.environ.get("POIPLAN_TEST_PLUGIN_DIR", "")
SOURCE = pathlib.Path(os.environ.get("POIPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CLI_DATA = SOURCE / "tests" / "cli"

# Small and untimed: node, iteration and loop counts end the work, never the clock
# (docs/testing.md), so the C++ and Python runs take the same steps.
UNTIMED = ["planner.time_budget_ms=0", "searcher.params.time_budget_ms=0"]
SMALL_FOREST = ["scene.size=[20,12,4]", "query.start=[-8,0,1.5]", "query.goal=[8,0,1.5]"] + UNTIMED


def cli(*args, check=True):
    """Runs `poiplan ARGS...`; returns the CompletedProcess (text)."""
    assert EXE, "POIPLAN_EXE is not set: run these tests through ctest (python.pytest)"
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"poiplan {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
    return r


def sets(overrides):
    out = []
    for o in overrides:
        out += ["--set", o]
    return out


@pytest.fixture(scope="session")
def bundled():
    """The bundled plugins, found as `poiplan` finds them (next to libpoiplan)."""
    return poiplan.default_registry()


@pytest.fixture(scope="session")
def test_plugins():
    """The framework's test plugins first (test_map, test_line, test_pass), as --plugin-path."""
    assert TEST_PLUGINS, "POIPLAN_TEST_PLUGIN_DIR is not set: run through ctest"
    return poiplan.Registry([TEST_PLUGINS])
