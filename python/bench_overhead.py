#!/usr/bin/env python3
"""What the Python module adds to a plan: the wall time of Planner.plan() seen from Python
against the planner's own wall time (report timing_ms.total, SequentialPlanner::plan in C++).

  PYTHONPATH=build/python /usr/bin/python3 python/bench_overhead.py [--repeats 20] [CONFIG]

The difference is everything the binding does per call: converting start and goal, clearing the
POIs, building the SequentialPlanner, releasing and taking back the GIL, and writing the report.
A measurement for docs/performance.md, not a test: nothing here judges the machine's speed.
"""
import argparse
import os
import statistics
import sys
import time

import poiplan


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", nargs="?", default=os.path.join(here, "..", "configs", "default.yaml"))
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--set", action="append", default=[], help="override a key (repeatable)")
    args = ap.parse_args()

    config = poiplan.load_config(args.config, args.set)
    scene = poiplan.scene(config)
    query = config.to_dict()["query"]
    planner = poiplan.Planner(config)
    planner.reset(scene["bounds_min"], scene["bounds_max"])
    planner.insert_points(scene["points"])
    planner.plan(query["start"], query["goal"])  # warm-up: page faults, caches

    python_ms, cpp_ms = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        plan = planner.plan(query["start"], query["goal"])
        python_ms.append((time.perf_counter() - t0) * 1e3)
        cpp_ms.append(plan.report["timing_ms"]["total"])
        if not plan.ok:
            sys.exit(f"plan failed: {plan.message}")
    extra = [p - c for p, c in zip(python_ms, cpp_ms)]
    ratio = [e / c for e, c in zip(extra, cpp_ms)]
    print(f"{config.plugins['map']} + {config.plugins['searcher']} + {config.plugins['optimizer']}, "
          f"{scene['description']}, {args.repeats} plans")
    print(f"plan() from Python: median {statistics.median(python_ms):.2f} ms")
    print(f"C++ planner (timing_ms.total): median {statistics.median(cpp_ms):.2f} ms")
    print(f"added by the module: median {statistics.median(extra):.3f} ms = "
          f"{100 * statistics.median(ratio):.2f} % (max {100 * max(ratio):.2f} %)")


if __name__ == "__main__":
    main()
