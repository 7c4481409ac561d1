"""Planning from NumPy: against `poiplan plan`'s files, the B-spline's own formula and the cloud."""
import csv
import json

import numpy as np
import pytest

import poiplan
from conftest import SMALL_FOREST, SOURCE, cli, sets

DEFAULT = SOURCE / "configs" / "default.yaml"


@pytest.fixture(scope="module")
def forest(bundled):
    config = poiplan.load_config(DEFAULT, SMALL_FOREST, registry=bundled)
    return config, poiplan.scene(config)


@pytest.fixture(scope="module")
def planned(forest):
    config, scene = forest
    planner = poiplan.Planner(config)
    planner.reset(scene["bounds_min"], scene["bounds_max"])
    planner.insert_points(scene["points"])
    plan = planner.plan([-8, 0, 1.5], [8, 0, 1.5])
    return planner, plan


@pytest.fixture(scope="module")
def cli_plan(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_plan")
    cli("plan", DEFAULT, *sets(SMALL_FOREST), "--out", out)
    with open(out / "trajectory.csv") as f:
        rows = np.array([[float(x) for x in r] for r in list(csv.reader(f))[1:]])
    return rows, json.loads((out / "report.json").read_text())


def test_scene_is_the_cli_scene(forest, tmp_path):
    _, scene = forest
    cli("scene", DEFAULT, *sets(SMALL_FOREST), "--out", tmp_path / "s.ply")
    text = (tmp_path / "s.ply").read_bytes()
    n = int(text.split(b"element vertex ")[1].split(b"\n")[0])
    assert scene["points"].shape == (n, 3) and n > 1000
    assert np.all(scene["points"] >= scene["bounds_min"]) and np.all(scene["points"] <= scene["bounds_max"])


def test_trajectory_runs_from_start_to_goal_at_rest(planned):
    _, plan = planned
    assert plan.ok and plan.status == "success", plan.message
    s = plan.sample(0.01)
    assert s["p"].shape == (len(s["t"]), 3) and s["v"].shape == s["p"].shape
    np.testing.assert_allclose(s["p"][0], [-8, 0, 1.5], atol=1e-9)
    np.testing.assert_allclose(s["p"][-1], [8, 0, 1.5], atol=1e-9)
    np.testing.assert_allclose(s["v"][[0, -1]], 0.0, atol=1e-9)
    assert s["t"][0] == 0.0 and s["t"][-1] == pytest.approx(plan.duration)
    assert np.all(np.diff(s["t"]) > 0)


def test_samples_equal_the_cli_trajectory_csv(planned, cli_plan):
    # Same configuration, scene and query through `poiplan plan`: the same C++ steps, so the
    # same trajectory; trajectory.csv holds 6 decimals.
    _, plan = planned
    rows, report = cli_plan
    s = plan.sample(0.01)
    mine = np.column_stack([s["t"], s["p"], s["v"], s["a"]])
    assert mine.shape == rows.shape
    np.testing.assert_allclose(mine, rows, atol=2e-6, rtol=0)
    for key in ("status", "loops", "pois", "pois_from_search", "pois_from_optimization", "search"):
        assert plan.report[key] == report[key], key


def test_control_points_are_the_trajectorys(planned):
    # A uniform cubic B-spline starts at (q0 + 4 q1 + q2) / 6 with velocity (q2 - q0) / (2 dt).
    _, plan = planned
    q, dt = plan.control_points, plan.knot_interval
    assert q.shape[1] == 3 and len(q) >= 4 and dt > 0
    s = plan.sample(0.01)
    np.testing.assert_allclose(s["p"][0], (q[0] + 4 * q[1] + q[2]) / 6, atol=1e-9)
    np.testing.assert_allclose(s["v"][0], (q[2] - q[0]) / (2 * dt), atol=1e-9)
    assert plan.duration == pytest.approx((len(q) - 3) * dt)


def test_trajectory_keeps_clear_of_the_cloud(forest, planned):
    config, scene = forest
    _, plan = planned
    radius = config.to_dict()["vehicle"]["radius"]
    p = plan.sample(0.02)["p"]
    cloud = scene["points"]
    nearest = np.min(np.linalg.norm(p[:, None, :] - cloud[None, :, :], axis=2), axis=1)
    assert nearest.min() > radius


def test_report_is_a_dict_with_its_loops_and_timing(planned):
    planner, plan = planned
    r = plan.report
    assert r["loops"] == len(r["loop_details"]) >= 1
    assert r["pois"] == r["pois_from_search"] + r["pois_from_optimization"] == len(plan.pois)
    assert r["safety"]["collision_free"] and r["safety"]["dynamics_ok"]
    assert set(r["timing_ms"]) == {"search", "fit", "optimize", "poi", "safety", "total"}
    assert planner.map_stats()["pois"] == len(plan.pois)


def test_run_plan_reports_as_report_json(forest, cli_plan):
    config, _ = forest
    _, report = cli_plan
    plan = poiplan.run_plan(config)
    mine = plan.report
    assert set(mine) == set(report)
    for key in ("status", "loops", "pois", "query", "scene", "plugins", "config", "search"):
        assert mine[key] == report[key], key
    # The map's statistics, but for the times of its last update, which two runs never share.
    untimed = lambda m: {k: v for k, v in m.items() if not k.endswith("_ms")}
    assert set(mine["map"]) == set(report["map"])
    assert untimed(mine["map"]) == untimed(report["map"])
    assert mine["metrics"]["path_length"] == pytest.approx(report["metrics"]["path_length"], abs=1e-9)


def test_a_failed_search_is_a_status_not_an_exception(forest):
    config, scene = forest
    planner = poiplan.Planner(config)
    planner.reset(scene["bounds_min"], scene["bounds_max"])
    planner.insert_points(scene["points"])
    plan = planner.plan([-8, 0, 1.5], [30, 0, 1.5])  # the goal is outside the map
    assert not plan.ok and plan.status == "search_failed" and plan.message
    assert plan.sample() is None and plan.duration is None and len(plan.control_points) == 0


def wall_depth(width=64, height=48, depth=3.0):
    """A wall `depth` metres ahead fills the image; fx = fy = 40 px, principal point centred."""
    return np.full((height, width), depth, dtype=np.float32), (40.0, 40.0, (width - 1) / 2, (height - 1) / 2)


def test_depth_image_equals_its_points(bundled):
    # The depth frame and the same end points, back-projected here, build the same map.
    config = poiplan.load_config(DEFAULT, ["map.params.d_map=0.3"], registry=bundled)
    depth, (fx, fy, cx, cy) = wall_depth()
    T_W_S = poiplan.sensor_pose([0.0, 0.0, 1.5], 0.3)
    v, u = np.mgrid[0:depth.shape[0], 0:depth.shape[1]]
    d = depth.astype(np.float64)
    p_S = np.stack([d, -(u - cx) / fx * d, -(v - cy) / fy * d], axis=-1).reshape(-1, 3)
    p_W = p_S @ T_W_S[:3, :3].T + T_W_S[:3, 3]
    maps = []
    for insert in ("depth", "points"):
        planner = poiplan.Planner(config)
        planner.reset([-6, -6, 0], [6, 6, 4])
        for _ in range(2):  # a voxel is occupied after two hits (p_occupied)
            if insert == "depth":
                planner.insert_depth(T_W_S, depth, fx, fy, cx, cy, max_range=5.0)
            else:
                planner.insert_frame(T_W_S, p_W, max_range=5.0)
        maps.append(planner.map_stats())
    assert maps[0]["occupied_voxels"] == maps[1]["occupied_voxels"] > 100
    assert maps[0]["last_changed_voxels"] == maps[1]["last_changed_voxels"]


def test_a_plan_goes_around_a_wall_seen_in_depth(bundled):
    config = poiplan.load_config(DEFAULT, ["map.params.d_map=0.3"] + [
        "planner.time_budget_ms=0", "searcher.params.time_budget_ms=0"], registry=bundled)
    planner = poiplan.Planner(config)
    planner.reset([-2, -6, 0], [8, 6, 3])
    depth, (fx, fy, cx, cy) = wall_depth(width=40, height=24, depth=3.0)
    for _ in range(2):  # a voxel is occupied after two hits (p_occupied)
        planner.insert_depth(poiplan.sensor_pose([0, 0, 1.5], 0.0), depth, fx, fy, cx, cy)
    plan = planner.plan([0, 0, 1.5], [6, 0, 1.5])
    assert plan.ok, plan.message
    p = plan.sample(0.01)["p"]
    # The wall at x = 3 spans |y| <= 3 cx / fx and |z - 1.5| <= 3 cy / fy: the path passes it.
    crossing = p[np.argmin(np.abs(p[:, 0] - 3.0))]
    assert abs(crossing[1]) > 3.0 * cx / fx or abs(crossing[2] - 1.5) > 3.0 * cy / fy, crossing
