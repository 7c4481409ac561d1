"""bench(): the per-trial table equals `poiplan bench`'s trials.csv; shards merge to the whole."""
import csv
import math
import sys

import pytest

import poiplan
from conftest import CLI_DATA, TEST_PLUGINS, cli, sets

CONFIGS = [str(CLI_DATA / "good.yaml"), str(CLI_DATA / "good.yaml") + "@optimizer.params.d_opt=1.5"]
SMALL = ["scene.size=[8,8,3]", "scene.density=low", "map.params.resolution=0.2",
         "query.random_pairs=3", "query.distance=4", "query.min_clearance=0.4",
         "planner.time_budget_ms=0"]


def untimed(row):
    """A row without its times (*_ms vary from run to run)."""
    return {k: v for k, v in row.items() if not k.endswith("_ms")}


def same(a, b):
    if isinstance(a, float) and math.isnan(a):
        return isinstance(b, float) and math.isnan(b)
    if isinstance(a, float):
        return b == pytest.approx(a, rel=1e-9, abs=1e-12)
    return a == b


@pytest.fixture(scope="module")
def whole(test_plugins):
    return poiplan.bench(CONFIGS, trials=3, overrides=SMALL, registry=test_plugins)


def test_rows_equal_the_cli_trials_csv(whole, tmp_path):
    cli("--plugin-path", TEST_PLUGINS, "bench", *CONFIGS, *sets(SMALL), "--trials", "3", "--quiet",
        "--out", tmp_path / "cli")
    with open(tmp_path / "cli" / "trials.csv") as f:
        reference = list(csv.DictReader(f))
    rows = whole.rows
    assert len(rows) == len(reference) == 6
    assert whole.configs == ["good", "good@d_opt=1.5"]
    for mine, ref in zip(rows, reference):
        assert set(ref) <= set(mine)
        for key, text in ref.items():
            if key.endswith("_ms"):
                continue
            value = mine[key]
            if isinstance(value, float):
                expected = float(text) if text else math.nan
                assert same(expected, value) or value == pytest.approx(expected, rel=1e-9), key
            else:
                assert str(value) == text, key
    assert whole.trials_csv().splitlines()[0] == (tmp_path / "cli" / "trials.csv").read_text().splitlines()[0]


def test_shards_merge_to_the_whole(whole, test_plugins, tmp_path):
    parts = [poiplan.bench(CONFIGS, trials=3, overrides=SMALL, shard=f"{k}/2",
                           out=tmp_path / f"s{k}", registry=test_plugins) for k in (1, 2)]
    assert not parts[0].covers_all_trials()
    merged = poiplan.merge_bench([poiplan.read_bench(str(tmp_path / "s2")), parts[0]])
    assert merged.covers_all_trials()
    a, b = [untimed(r) for r in merged.rows], [untimed(r) for r in whole.rows]
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.keys() == y.keys() and all(same(x[k], y[k]) for k in x), (x, y)


def test_table_is_a_dataframe_with_pandas_else_the_rows(whole, monkeypatch):
    try:
        import pandas
    except ImportError:
        pandas = None
    if pandas is not None:
        df = whole.table()
        assert list(df.columns) == whole.columns and len(df) == 6
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` raises ImportError
    assert whole.table() == whole.rows


def test_bad_bench_arguments_raise_input_errors(test_plugins):
    with pytest.raises(poiplan.InputError, match=r"--shard '3/2': expected k/n with 1 <= k <= n"):
        poiplan.bench(CONFIGS, shard="3/2", registry=test_plugins)
    with pytest.raises(poiplan.ConfigError, match=r"map\.params\.d_mapp: unknown key for map plugin 'test_map'"):
        poiplan.bench(CONFIGS, overrides=["map.params.d_mapp=1"], registry=test_plugins)
