#!/usr/bin/env python3
"""Flies every seed of every configuration and prints the loop's figures (issue 22's targets).

  scripts/fly_sweep.py [--seeds N] [--first S] [--set K=V]... [--oracle] CONFIG...

For each configuration and seed s it runs `poiplan fly CONFIG --set scene.seed=s --set
fly.seed=s` (plus the --set overrides) and reads summary.json. With --oracle it also plans the
same leg once with the scene known (`poiplan plan`, the same configuration) and reports the
ratio of the flight's minimum clearance to the plan's. Prints one table row per configuration;
--json FILE writes every run's figures.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("configs", nargs="+")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first", type=int, default=1)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--oracle", action="store_true")
    ap.add_argument("--poiplan", default=os.path.join(ROOT, "build", "bin", "poiplan"))
    ap.add_argument("--json")
    a = ap.parse_args()
    sets = sum((["--set", s] for s in a.set), [])
    rows, everything = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for config in a.configs:
            runs = []
            for seed in range(a.first, a.first + a.seeds):
                out = os.path.join(tmp, "fly")
                seed_sets = ["--set", f"scene.seed={seed}", "--set", f"fly.seed={seed}"]
                code, err = run([a.poiplan, "fly", config, "--out", out] + seed_sets + sets)
                if code == 2:
                    sys.exit(f"{config} seed {seed}: {err.strip()}")
                s = json.load(open(os.path.join(out, "summary.json")))
                # s.get: a summary.json written before issue 22 lacks some of these.
                r = {"config": config, "seed": seed, **{k: s.get(k, float("nan")) for k in (
                    "success", "status", "min_clearance", "collisions", "ground_strikes",
                    "samples_outside_workspace", "max_speed", "max_acc", "max_yaw_rate",
                    "replans", "failed_replans", "search_fallbacks", "min_altitude",
                    "flight_time", "path_length")}}
                r["attempts"] = len(s["replan_log"])
                r["plan_cpu_median"] = s["planning_cpu_ms"]["median"]
                r["vmax"] = s["config"]["vehicle"]["max_vel"]
                r["amax"] = s["config"]["vehicle"]["max_acc"]
                if a.oracle:
                    pout = os.path.join(tmp, "plan")
                    start = ",".join(f"{x:.6f}" for x in s["start"])
                    goal = ",".join(f"{x:.6f}" for x in s["goal"])
                    code, err = run([a.poiplan, "plan", config, "--out", pout, "--start", start,
                                     "--goal", goal] + seed_sets + sets)
                    rep = os.path.join(pout, "report.json")
                    if code == 0 and os.path.exists(rep):
                        r["oracle_clearance"] = json.load(open(rep))["metrics"]["min_clearance"]
                        r["clearance_ratio"] = r["min_clearance"] / r["oracle_clearance"]
                runs.append(r)
            everything += runs
            n = len(runs)
            attempts = sum(r["attempts"] for r in runs)
            ratios = [r["clearance_ratio"] for r in runs if "clearance_ratio" in r]
            rows.append({
                "config": os.path.basename(config),
                "reached": f"{sum(r['status'] == 'reached_goal' for r in runs)}/{n}",
                "collisions": sum(r["collisions"] for r in runs),
                "ground": sum(r["ground_strikes"] for r in runs),
                "outside_ws": sum(r["samples_outside_workspace"] for r in runs),
                "peak_v/lim": max(r["max_speed"] / r["vmax"] for r in runs),
                "peak_a/lim": max(r["max_acc"] / r["amax"] for r in runs),
                "peak_yaw_rate": max(r["max_yaw_rate"] for r in runs),
                "failed %": 100.0 * sum(r["failed_replans"] for r in runs) / max(1, attempts),
                "fallback %": 100.0 * sum(r["search_fallbacks"] for r in runs) / max(1, attempts),
                "min_clear_med": statistics.median(r["min_clearance"] for r in runs),
                "ratio_med": statistics.median(ratios) if ratios else float("nan"),
                "ratio_min": min(ratios) if ratios else float("nan"),
                "plan_cpu_med": statistics.median(r["plan_cpu_median"] for r in runs),
            })
    keys = list(rows[0].keys())
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for row in rows:
        print("| " + " | ".join(f"{v:.3g}" if isinstance(v, float) else str(v)
                                for v in row.values()) + " |")
    if a.json:
        json.dump(everything, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
