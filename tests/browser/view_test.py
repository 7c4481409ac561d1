#!/usr/bin/env python3
"""The browser test of `poiplan view` (docs/view.md, "The browser test").

    view_test.py POIPLAN WORK_DIR [--screenshots DIR] [--keep]

Makes small runs (two plans of the default forest with different scene seeds, a short
flight, a two-configuration bench), writes their view.html with --view and with
`poiplan view DIR`, opens each page from file:// in headless Chromium and checks:
  - the page sets window.poiplanReady, with no script error and no console error;
  - the counts of drawn objects equal the run's files: POIs (report.json), trajectory samples
    (trajectory.csv rows), flight steps (flight.csv rows), replan attempts and failed ones
    (summary.json's replan_log), trials (trials.csv rows), one chart per scene and metric;
  - a click on a trajectory sample shows that sample, the flight's time slider moves the
    vehicle, a click on a table column sorts the trials by it;
  - a screenshot is not blank (pixel variance) and the two plans' screenshots differ.
Exit 77 (ctest SKIP) with one line when Chromium, chromedriver, Selenium or three.js is missing.
--screenshots DIR also runs a plan through the windows of the `hall` scene and writes the
pictures of docs/view.md into DIR.
"""
import argparse
import base64
import csv
import json
import os
import shutil
import struct
import subprocess
import sys
import time
import zlib

SKIP = 77
THREE_JS = os.environ.get("POIPLAN_THREE_JS_DIR", "/usr/share/javascript/three")


def skip(reason):
    print("SKIP: " + reason)
    sys.exit(SKIP)


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def find(names):
    for n in names:
        p = shutil.which(n)
        if p:
            return p
    return None


def png_pixels(png):
    """(width, height, rows of RGB(A) bytes) of an 8-bit non-interlaced PNG (Chromium's)."""
    if png[:8] != b"\x89PNG\r\n\x1a\n":
        fail("the screenshot is not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(png):
        length, kind = struct.unpack(">I4s", png[pos:pos + 8])
        body = png[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                fail("unexpected PNG format (depth %d, colour type %d)" % (depth, colour))
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, stride = zlib.decompress(idat), width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = prev[i], prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, channels, rows


def grey_levels(png, step=4):
    """Grey values of every step-th pixel of every step-th row."""
    w, h, ch, rows = png_pixels(png)
    out = []
    for y in range(0, h, step):
        r = rows[y]
        for x in range(0, w, step):
            i = x * ch
            out.append((r[i] * 299 + r[i + 1] * 587 + r[i + 2] * 114) // 1000)
    return out


def variance(values):
    m = sum(values) / len(values)
    return sum((v - m) ** 2 for v in values) / len(values)


def run(cmd, what):
    t = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        fail("%s: exit %d\n%s" % (what, p.returncode, p.stdout))
    return time.time() - t


def csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class Browser:
    def __init__(self, size):
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
        options = webdriver.ChromeOptions()
        options.binary_location = find(["chromium", "chromium-browser"])
        # A container has no sandbox and no GPU: WebGL through SwiftShader, on the CPU.
        for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                  "--enable-unsafe-swiftshader", "--window-size=%d,%d" % size,
                  "--hide-scrollbars", "--disable-dev-shm-usage"]:
            options.add_argument(a)
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        self.driver = webdriver.Chrome(service=Service(find(["chromedriver"])), options=options)

    def open(self, page):
        d = self.driver
        t = time.time()
        d.get("file://" + os.path.abspath(page))
        deadline = time.time() + 60  # a hang guard only
        while True:
            ready = d.execute_script("return window.poiplanReady || null")
            if ready:
                break
            if time.time() > deadline:
                fail("%s: no window.poiplanReady after 60 s; errors: %s" %
                     (page, d.execute_script("return window.poiplanErrors")))
            time.sleep(0.05)
        seconds = time.time() - t
        errors = d.execute_script("return window.poiplanErrors")
        console = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
        if errors or console:
            fail("%s: script errors %s, console errors %s" % (page, errors, console))
        return ready, seconds

    def screenshot(self, path=None):
        png = self.driver.get_screenshot_as_png()
        if path:
            with open(path, "wb") as f:
                f.write(png)
        return png


def expect(what, got, want):
    if got != want:
        fail("%s: the page drew %r, the run's files say %r" % (what, got, want))


def check_not_blank(name, png):
    v = variance(grey_levels(png))
    if v < 100.0:
        fail("%s: the screenshot is blank (grey-level variance %.1f)" % (name, v))
    return v


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("poiplan")
    ap.add_argument("work")
    ap.add_argument("--screenshots")
    ap.add_argument("--configs", default=os.path.join(os.path.dirname(__file__), "..", "..", "configs"))
    args = ap.parse_args()

    if not find(["chromium", "chromium-browser"]):
        skip("chromium not found (Debian: apt-get install chromium chromium-driver python3-selenium)")
    if not find(["chromedriver"]):
        skip("chromedriver not found (Debian: apt-get install chromium-driver)")
    try:
        import selenium  # noqa: F401
    except ImportError:
        skip("Python's selenium not found for %s (Debian: apt-get install python3-selenium)" % sys.executable)
    if not os.path.exists(os.path.join(THREE_JS, "three.min.js")):
        skip("three.js not found in %s (Debian: apt-get install libjs-three)" % THREE_JS)

    exe, work, configs = args.poiplan, args.work, os.path.abspath(args.configs)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    t0 = time.time()
    default = os.path.join(configs, "default.yaml")
    # Planning budgets off: the runs (and `poiplan view`'s re-runs) must not depend on speed.
    untimed = ["--set", "planner.time_budget_ms=0", "--set", "searcher.params.time_budget_ms=0"]
    # A 20 x 20 m corner of the default forest keeps the test short (the 40 x 40 m page is
    # measured in docs/view.md).
    corner = ["--set", "scene.size=[20,20,5]", "--set", "query.start=[-8,-1,1.5]",
             "--set", "query.goal=[8,1,1.5]"] + untimed
    plan_a, plan_b = os.path.join(work, "plan_a"), os.path.join(work, "plan_b")
    run([exe, "plan", default, "--out", plan_a, "--view"] + corner, "plan A")
    # B: another forest; written by `poiplan view DIR`, which plans again from config.yaml.
    run([exe, "plan", default, "--out", plan_b, "--set", "scene.seed=8"] + corner, "plan B")
    run([exe, "view", plan_b], "poiplan view plan B")
    fly = os.path.join(work, "fly")
    run([exe, "fly", os.path.join(configs, "fly", "pillars_depth.yaml"), "--out", fly, "--view"], "fly")
    bench = os.path.join(work, "bench")
    run([exe, "bench", default, default + "@optimizer.params.d_opt=1.5", "--set", "scene.size=[12,12,4]",
         "--set", "query.random_pairs=3", "--set", "query.distance=6", "--set", "query.min_clearance=0.5",
         "-q", "--name", "view_test", "--out", bench, "--view"] + untimed, "bench")
    t_runs = time.time() - t0

    shots = args.screenshots
    if shots:
        os.makedirs(shots, exist_ok=True)
        hall = os.path.join(work, "hall")
        # Two walls with windows across a 24 x 16 m hall (the `hall` generator, docs/scenes.md).
        run([exe, "plan", default, "--out", hall, "--view", "--set", "scene.generator=hall",
             "--set", "scene.density=low", "--set", "scene.size=[24,16,5]",
             "--set", "query.start=[-10,0,1.5]", "--set", "query.goal=[10,0,1.5]"] + untimed,
            "plan through the hall's windows")

    b = Browser((800, 500))
    try:
        d = b.driver
        # Plans.
        shots_png = {}
        for name, folder in (("plan A", plan_a), ("plan B", plan_b)):
            ready, seconds = b.open(os.path.join(folder, "view.html"))
            report = json.load(open(os.path.join(folder, "report.json")))
            expect(name + " POIs", ready["pois"], report["pois"])
            expect(name + " POIs in and beyond the band", ready["pois_band"] + ready["pois_beyond"], report["pois"])
            expect(name + " trajectory samples", ready["samples"], len(csv_rows(os.path.join(folder, "trajectory.csv"))))
            if ready["points"] < 1 or ready["points"] > 300000 or ready["voxels"] < 1 or ready["search"] < 2:
                fail("%s: points %d, voxels %d, search path %d" % (name, ready["points"], ready["voxels"], ready["search"]))
            if ready["points"] > report["scene"]["points"]:
                fail("%s: %d points drawn of a scene of %d" % (name, ready["points"], report["scene"]["points"]))
            png = b.screenshot()
            v = check_not_blank(name, png)
            shots_png[name] = png
            print("%s: ready in %.2f s, %s, grey variance %.0f, page %.1f MB" %
                  (name, seconds, json.dumps(ready, sort_keys=True), v,
                   os.path.getsize(os.path.join(folder, "view.html")) / 1e6))
        a, bb = grey_levels(shots_png["plan A"]), grey_levels(shots_png["plan B"])
        differing = sum(1 for x, y in zip(a, bb) if abs(x - y) > 8) / len(a)
        if differing < 0.01:
            fail("the screenshots of two different plans differ in only %.2f%% of the pixels" % (100 * differing))
        print("plans A and B: %.1f%% of the pixels differ" % (100 * differing))

        # A click on a sample (the last page open: plan B) shows that sample.
        from selenium.webdriver.common.action_chains import ActionChains
        samples = csv_rows(os.path.join(plan_b, "trajectory.csv"))
        i = len(samples) // 2
        x, y = d.execute_script("return window.poiplanSampleOnScreen(%d)" % i)
        body = d.find_element("tag name", "body")
        ActionChains(d).move_to_element_with_offset(body, 0, 0).perform()
        size = d.execute_script("return [document.body.clientWidth, document.body.clientHeight]")
        ActionChains(d).move_to_element_with_offset(body, int(round(x - size[0] / 2)),
                                                    int(round(y - size[1] / 2))).click().perform()
        picked = d.execute_script("return window.poiplanPicked || null")
        if not picked:
            fail("a click on sample %d at (%.0f, %.0f) picked nothing" % (i, x, y))
        row = samples[picked["index"]]
        if abs(picked["t"] - float(row["t"])) > 1e-6 or abs(picked["index"] - i) > 20:
            fail("a click on sample %d showed sample %d (t %.3f)" % (i, picked["index"], picked["t"]))
        speed = sum(float(row[k]) ** 2 for k in ("vx", "vy", "vz")) ** 0.5
        if abs(picked["speed"] - speed) > 1e-3:
            fail("sample %d: the page says speed %.4f, trajectory.csv %.4f" % (picked["index"], picked["speed"], speed))
        print("click on sample %d showed sample %d: t %.2f s, speed %.2f m/s, clearance %.2f m" %
              (i, picked["index"], picked["t"], picked["speed"], picked["clearance"]))

        # The flight.
        ready, seconds = b.open(os.path.join(fly, "view.html"))
        summary = json.load(open(os.path.join(fly, "summary.json")))
        steps = csv_rows(os.path.join(fly, "flight.csv"))
        expect("flight steps", ready["samples"], len(steps))
        expect("replan attempts", ready["replans"], len(summary["replan_log"]))
        expect("failed replans", ready["replans_failed"], sum(1 for r in summary["replan_log"] if not r["success"]))
        if ready["voxels"] < 1:
            fail("the flight page drew no voxel of the final map")
        v = check_not_blank("flight", b.screenshot())
        k = len(steps) - 1
        d.execute_script("var s = document.querySelector('#timebar input'); s.value = %d;"
                         "s.dispatchEvent(new Event('input'));" % k)
        step = d.execute_script("return window.poiplanStep")
        if step["index"] != k or abs(step["x"] - float(steps[k]["x"])) > 1e-4:
            fail("the time slider at step %d put the vehicle at step %d (x %.3f, flight.csv %s)" %
                 (k, step["index"], step["x"], steps[k]["x"]))
        print("flight: ready in %.2f s, %s, grey variance %.0f" % (seconds, json.dumps(ready, sort_keys=True), v))

        # The bench.
        ready, seconds = b.open(os.path.join(bench, "view.html"))
        trials = csv_rows(os.path.join(bench, "trials.csv"))
        expect("trials", ready["trials"], len(trials))
        expect("charts (scenes x 4 metrics)", ready["charts"], 4 * ready["scenes"])
        want_points = sum(1 for r in trials for m in ("min_clearance", "mean_clearance", "planning_ms", "loops")
                          if r[m] != "")
        expect("per-trial points", ready["points"], want_points)
        v = check_not_blank("bench", b.screenshot())
        header = d.find_elements("css selector", "#trials th")
        column = [h for h in header if h.text.startswith("planning_ms")]
        if not column:
            fail("the trials table has no planning_ms column")
        column[0].click()
        order = d.execute_script("return window.poiplanTableOrder")
        by_key = {r["config"] + "#" + r["trial"]: float(r["planning_ms"]) for r in trials}
        values = [by_key[k] for k in order]
        if values != sorted(values):
            fail("a click on planning_ms did not sort the table: %s" % values)
        print("bench: ready in %.2f s, %s, grey variance %.0f" % (seconds, json.dumps(ready, sort_keys=True), v))

        if shots:
            small = Browser((1100, 700))
            try:
                for folder, name, setup in (
                        # Under the ceiling, from the side the walls' windows face.
                        (os.path.join(work, "hall"), "view_plan_hall.png",
                         "poiplanCutAbove(4.2);"),
                        (fly, "view_flight.png", None),
                        (bench, "view_bench.png", None)):
                    small.open(os.path.join(folder, "view.html"))
                    if setup:
                        small.driver.execute_script(setup)
                    small.screenshot(os.path.join(shots, name))
                    print("wrote " + os.path.join(shots, name))
            finally:
                small.driver.quit()
    finally:
        b.driver.quit()
    print("PASS (runs %.1f s, browser %.1f s)" % (t_runs, time.time() - t0 - t_runs))


if __name__ == "__main__":
    main()
