"""Errors are exceptions of error.hpp's classes, in the same hierarchy, with the CLI's text."""
import pytest

import poiplan
from conftest import CLI_DATA, TEST_PLUGINS, cli, sets


def test_hierarchy_mirrors_error_hpp():
    assert issubclass(poiplan.Error, RuntimeError)
    for cls in (poiplan.InputError, poiplan.PlanningError):
        assert cls.__bases__ == (poiplan.Error,)
    for cls in (poiplan.ConfigError, poiplan.PluginError, poiplan.FileError):
        assert cls.__bases__ == (poiplan.InputError,)
    assert not issubclass(poiplan.PlanningError, poiplan.InputError)


def cli_error(path, overrides):
    """`poiplan check`'s one-line message (exit status 2) for the same input."""
    r = cli("--plugin-path", TEST_PLUGINS, "check", path, *sets(overrides), check=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("error: "), line
    return line[len("error: "):]


@pytest.mark.parametrize("path, overrides, cls", [
    (CLI_DATA / "good.yaml", ["map.params.d_mapp=0.3"], poiplan.ConfigError),
    (CLI_DATA / "good.yaml", ["map.params.d_map=-1"], poiplan.ConfigError),
    (CLI_DATA / "good.yaml", ["vehicel.max_vel=2"], poiplan.ConfigError),
    (CLI_DATA / "misspelled.yaml", [], poiplan.ConfigError),
    (CLI_DATA / "wrong_type.yaml", [], poiplan.ConfigError),
    (CLI_DATA / "good.yaml", ["map.plugin=test_mpa"], poiplan.PluginError),
    (CLI_DATA / "nope.yaml", [], poiplan.FileError),
    (CLI_DATA / "malformed.yaml", [], poiplan.ConfigError),  # as Configuration::load throws
])
def test_bad_configuration_raises_the_cli_message(test_plugins, path, overrides, cls):
    expected = cli_error(path, overrides)
    with pytest.raises(poiplan.InputError) as e:
        poiplan.load_config(path, overrides, registry=test_plugins)
    assert type(e.value) is cls
    assert str(e.value) == expected


def test_a_plugins_own_validation_fails_when_the_planner_is_built(test_plugins):
    # `poiplan check` builds the components too: the plugin refuses label 'b' without a count.
    expected = cli_error(CLI_DATA / "good.yaml", ["map.params.label=b"])
    config = poiplan.load_config(CLI_DATA / "good.yaml", ["map.params.label=b"], registry=test_plugins)
    with pytest.raises(poiplan.InputError) as e:
        poiplan.Planner(config)
    assert str(e.value) == expected


def test_yaml_text_names_its_source(test_plugins):
    text = (CLI_DATA / "good.yaml").read_text()
    config = poiplan.parse_config(text, ["map.params.d_map=0.25"], registry=test_plugins)
    assert config.to_dict()["map"]["params"]["d_map"] == 0.25
    with pytest.raises(poiplan.ConfigError, match=r"^notebook\.yaml:7: map\.params\.d_mapp: unknown key"):
        poiplan.parse_config(text.replace("d_map:", "d_mapp:"), source_name="notebook.yaml",
                             registry=test_plugins)


def test_bad_arrays_name_the_argument(test_plugins):
    planner = poiplan.Planner(poiplan.load_config(CLI_DATA / "good.yaml", registry=test_plugins))
    with pytest.raises(poiplan.InputError, match=r"^points: expected an N x 3 array of points, got shape \(5, 2\)$"):
        planner.insert_points([[0.0, 0.0]] * 5)
    with pytest.raises(poiplan.InputError, match=r"^start: expected 3 numbers"):
        planner.plan([0, 0], [1, 0, 0])
    with pytest.raises(poiplan.InputError, match=r"^T_W_S: not a rigid transform"):
        planner.insert_frame([[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], [[1, 0, 0]])
