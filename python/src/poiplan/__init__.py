"""poiplan from Python: configurations, plugins, planners, benches (docs/python.md).

The work is done by the C++ framework (the `_poiplan` extension); this file only adds
defaults: a registry made once from the usual plugin search path, and pandas tables when
pandas is installed.
"""

from ._poiplan import (  # noqa: F401  (the public names)
    BenchResult,
    Cancel,
    ConfigError,
    Configuration,
    Error,
    FileError,
    InputError,
    Plan,
    Planner,
    PlanningError,
    PluginError,
    Registry,
    __version__,
    merge_bench,
    read_bench,
    sensor_pose,
)
from . import _poiplan

_default_registry = None


def default_registry():
    """The registry of the usual search path: POIPLAN_PLUGIN_PATH, then the plugin folder next
    to libpoiplan, then the install prefix (as `poiplan` without --plugin-path). Made once."""
    global _default_registry
    if _default_registry is None:
        _default_registry = Registry()
    return _default_registry


def _registry(registry):
    return default_registry() if registry is None else registry


def _list(values):
    return [values] if isinstance(values, str) else list(values)


def plugins(registry=None):
    """Every plugin found, as `poiplan plugins` lists them: dicts with kind, name, version,
    summary, library and search_dir."""
    return _registry(registry).plugins()


def describe(name, registry=None):
    """Plugin `name` with its parameter table under 'params' (`poiplan plugins --describe`).
    Raises PluginError with a did-you-mean for an unknown name."""
    return _registry(registry).describe(name)


def load_config(path, overrides=(), registry=None):
    """Reads and validates a configuration file; `overrides` are `--set` texts
    ("map.params.d_map=0.3"). Raises FileError, ConfigError or PluginError with the CLI's
    messages."""
    return _poiplan._load_config(str(path), _list(overrides), _registry(registry))


def parse_config(text, overrides=(), source_name="<string>", registry=None):
    """The same from YAML text; `source_name` stands for the file name in messages."""
    return _poiplan._parse_config(text, source_name, _list(overrides), _registry(registry))


def scene(config):
    """The configuration's scene (its `scene` and `query` sections): dict with points (N x 3),
    bounds_min, bounds_max, resolution and description."""
    return _poiplan._scene(config)


def run_plan(config, start=None, goal=None, scene_file=""):
    """`poiplan plan` without the files: the configured (or `scene_file`'s) scene, its map, one
    plan from start to goal (default: the configured query). The report is report.json's."""
    return _poiplan._run_plan(config, start, goal, str(scene_file))


def bench(configs, trials=None, overrides=(), vary="scene", jobs=1, shard="", name="",
          timeout=0.0, pictures=0, out="", registry=None):
    """`poiplan bench CONFIGS...`: each configuration on paired scenes and queries
    (FILE@KEY=VALUE overrides a key for one configuration). Returns a BenchResult; with `out`,
    also writes the folder that `poiplan bench --merge` reads. Runs trials in forked worker
    processes (call it from a process without other busy threads)."""
    return _poiplan._bench(_list(configs), trials, _list(overrides), vary, jobs, shard, name,
                           timeout, pictures, str(out), _registry(registry))


def _table(self):
    """The per-trial table: a pandas DataFrame when pandas is installed, else `rows`."""
    try:
        import pandas
    except ImportError:
        return self.rows
    return pandas.DataFrame(self.rows, columns=self.columns)


BenchResult.table = _table
