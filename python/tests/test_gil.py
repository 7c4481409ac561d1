"""The GIL is released while C++ plans: another Python thread runs during plan().

Speed-independent: the test searcher (test_line, fault=wait) returns only when its deadline
expires, and the only deadline is the Cancel that this thread sets once it has seen the plan
running (planner.busy). Were the GIL held, this thread could not run until plan() returned,
which it would do only after the 60 s safety budget, with busy already False: the test fails.
"""
import threading

import poiplan
from conftest import CLI_DATA


def test_another_thread_runs_while_a_plan_waits(test_plugins):
    config = poiplan.load_config(CLI_DATA / "good.yaml",
                                 ["searcher.params.fault=wait", "planner.time_budget_ms=60000"],
                                 registry=test_plugins)
    planner = poiplan.Planner(config)
    planner.reset([-6, -6, 0], [6, 6, 3])
    cancel = poiplan.Cancel()
    out = {}
    worker = threading.Thread(target=lambda: out.update(plan=planner.plan(
        [-5, 0, 1.5], [5, 0, 1.5], cancel=cancel)))
    worker.start()
    seen_busy = False
    while worker.is_alive() and not seen_busy:
        seen_busy = planner.busy
        worker.join(0.001)
    cancel.cancel()
    worker.join()
    assert seen_busy, "plan() returned before this thread could run: the GIL was held"
    assert out["plan"].status == "search_failed"
    assert "test_line waited for the deadline" in out["plan"].report["search"]["message"]
    assert not planner.busy


def test_a_busy_planner_refuses_a_second_call(test_plugins):
    config = poiplan.load_config(CLI_DATA / "good.yaml",
                                 ["searcher.params.fault=wait", "planner.time_budget_ms=60000"],
                                 registry=test_plugins)
    planner = poiplan.Planner(config)
    planner.reset([-6, -6, 0], [6, 6, 3])
    cancel = poiplan.Cancel()
    worker = threading.Thread(target=planner.plan, args=([-5, 0, 1.5], [5, 0, 1.5]),
                              kwargs={"cancel": cancel})
    worker.start()
    while worker.is_alive() and not planner.busy:
        worker.join(0.001)
    try:
        planner.insert_points([[1.0, 1.0, 1.0]])
    except poiplan.InputError as e:
        refused = str(e)
    else:
        refused = ""
    cancel.cancel()
    worker.join()
    assert refused == "this Planner is busy in another thread; make one Planner per thread"
