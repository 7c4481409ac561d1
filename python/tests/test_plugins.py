"""Plugin listing and description equal `poiplan plugins` and `poiplan plugins --describe`."""
import re

import pytest

import poiplan
from conftest import cli


def test_plugins_text_is_the_cli_output(bundled):
    assert bundled.plugins_text() == cli("plugins").stdout


def test_plugin_list_is_the_cli_table(bundled):
    rows = [line.split() for line in cli("plugins").stdout.splitlines()
            if re.match(r"^(map|searcher|optimizer) ", line)]
    listed = poiplan.plugins()
    assert [[p["kind"], p["name"], p["version"], p["library"]] for p in listed] == rows
    names = {p["name"] for p in listed}
    assert {"heuristic_map", "esdf_map", "point_map", "hybrid_astar", "astar", "nlopt_lbfgs"} <= names


@pytest.mark.parametrize("name", ["hybrid_astar", "heuristic_map", "nlopt_lbfgs"])
def test_describe_is_the_cli_table(bundled, name):
    text = cli("plugins", "--describe", name).stdout
    assert bundled.describe_text(name) == text
    d = poiplan.describe(name)
    assert d["name"] == name and text.startswith(f"{name} ({d['kind']} plugin, version {d['version']})")
    table = text.split("PARAMETER", 1)[1].split("\n\nset one with")[0].splitlines()[1:]
    assert [line.split()[0] for line in table] == [p["name"] for p in d["params"]]
    for p, line in zip(d["params"], table):
        assert line.split()[1] == p["type"]


def test_describe_unknown_has_the_cli_message(bundled):
    r = cli("plugins", "--describe", "hybrid_astr", check=False)
    assert r.returncode == 2
    with pytest.raises(poiplan.PluginError) as e:
        poiplan.describe("hybrid_astr")
    assert "error: " + str(e.value) == r.stderr.strip()
    assert "did you mean 'hybrid_astar'" in str(e.value)
