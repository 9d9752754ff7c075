#!/usr/bin/env python3
"""Checks `hiirs serve` in a real browser (headless Chromium via chromedriver).

Usage: scripts/check-explorer.py [--hiirs target/release/hiirs] [--screenshot PNG] [--front FILE]

Writes a small front with `hiirs pareto --out` (unless --front is given), starts
`hiirs serve --port 0 --front FILE` on loopback, and drives the page through the W3C
WebDriver HTTP API (the client of scripts/check-report.py, standard library only). Fails
(exit 1, one message per problem) unless
* the page loads and draws the indices, six plots and the front;
* switching the HIIRS model to equivalent-linear changes J1, names the model and its
  iterations over the indices and draws the struts' roll impedance; switching back restores
  J1; the choice is greyed for the TS;
* dragging the bore slider (D_c) changes J1 and the bounce acceleration PSD;
* a bad value typed into the bore field shows the config's message next to it and leaves
  J1 as it was;
* clicking a front point loads its design into the panel (R, D_c, q_m) and redraws;
* Morris, NSGA-II and the passive limit run in the background and draw their charts;
* the browser logs no SEVERE entry (except the 4xx answer to the bad value, which the page
  shows as the message).
It saves a full-page screenshot and prints the slider → redraw latency measured in the
browser (input event to the next frame after the redraw). Exit 2 for bad usage or when
Chromium/chromedriver cannot be started. The server and the browser are stopped at the end.
"""

import argparse
import base64
import importlib.util
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
_spec = importlib.util.spec_from_file_location("check_report", HERE / "check-report.py")
check_report = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check_report)
Driver, WebDriverError, free_port = check_report.Driver, check_report.WebDriverError, check_report.free_port
CHROMIUM, CHROMEDRIVER = check_report.CHROMIUM, check_report.CHROMEDRIVER
ELEMENT = "element-6066-11e4-a52e-4f735466cecf"

STATE_SCRIPT = """
const cell = document.querySelector('#indices tr[data-index="ride_comfort"] td.value');
const bounce = document.querySelector('#plot-bounce path.series[data-series="current"]');
const field = (k) => document.querySelector(`.field[data-key="${k}"]`);
const text = (k) => field(k) ? field(k).querySelector('input[type=text]').value : null;
const bore = field('hiirs.cylinder_bore');
const err = bore ? bore.querySelector('.error') : {hidden: true};
return {
  drawn: Number(document.body.dataset.drawn || 0),
  j1: cell ? cell.textContent : null,
  bounce: bounce ? bounce.getAttribute('d') : null,
  plots: document.querySelectorAll('#plots .plot svg').length,
  points: document.querySelectorAll('#front-plot circle.point').length,
  bars: document.querySelectorAll('#morris-plot rect.bar').length,
  passive: document.querySelectorAll('#front-plot path.passive-limit').length,
  pinned: (document.querySelector('#indices thead') || {textContent: ''}).textContent.includes('pinned'),
  pinnedLines: document.querySelectorAll('#plot-bounce path.series[data-series="pinned"]').length,
  frontStatus: document.getElementById('front-status').textContent,
  boreError: err.hidden ? '' : err.textContent,
  model: (document.querySelector('#current-model') || {textContent: ''}).textContent,
  modelDisabled: document.getElementById('model').disabled,
  rollLines: document.querySelectorAll('#plot-impedance path.series[data-series="current r"]').length,
  cornering: document.querySelectorAll('#cornering-plots .plot svg path.series[data-series="current"]').length,
  corneringText: (document.getElementById('cornering-figures') || {textContent: ''}).textContent,
  R: text('hiirs.external_resistance'), Dc: text('hiirs.cylinder_bore'), qm: text('hiirs.motor_displacement'),
  latencies: window.explorer ? window.explorer.latencies.slice() : [],
  height: Math.max(document.documentElement.scrollHeight, document.body.scrollHeight),
  width: Math.max(document.documentElement.scrollWidth, document.body.scrollWidth),
};
"""


class Page:
    def __init__(self, driver):
        self.d = driver

    def state(self):
        return self.d.script(STATE_SCRIPT)

    def wait(self, what, predicate, timeout=20):
        deadline = time.time() + timeout
        while True:
            s = self.state()
            if predicate(s):
                return s
            if time.time() > deadline:
                raise WebDriverError(f"timed out waiting for {what} (state {short(s)})")
            time.sleep(0.05)

    def find(self, css):
        v = self.d.call("POST", self.d.s("/element"), {"using": "css selector", "value": css})
        if not isinstance(v, dict) or ELEMENT not in v:
            raise WebDriverError(f"no element {css}: {v}")
        return v[ELEMENT]

    def click(self, css):
        self.d.call("POST", self.d.s(f"/element/{self.find(css)}/click"), {})

    def type(self, css, text):
        el = self.find(css)
        self.d.call("POST", self.d.s(f"/element/{el}/clear"), {})
        self.d.call("POST", self.d.s(f"/element/{el}/value"), {"text": text})

    def drag(self, css, dx):
        el = self.find(css)
        actions = [
            {"type": "pointerMove", "duration": 0, "origin": {ELEMENT: el}, "x": 0, "y": 0},
            {"type": "pointerDown", "button": 0},
            {"type": "pointerMove", "duration": 150, "origin": "pointer", "x": dx, "y": 0},
            {"type": "pointerUp", "button": 0},
        ]
        body = {"actions": [{"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"}, "actions": actions}]}
        self.d.call("POST", self.d.s("/actions"), body)
        self.d.call("DELETE", self.d.s("/actions"))

    def keys(self, css, keys):
        el = self.find(css)
        self.d.call("POST", self.d.s(f"/element/{el}/value"), {"text": keys})

    def logs(self):
        return self.d.call("POST", self.d.s("/se/log"), {"type": "browser"}) or []


def short(s):
    return {k: (v[:40] + "…" if isinstance(v, str) and len(v) > 40 else v) for k, v in s.items() if k != "latencies"}


def start_server(hiirs, front):
    proc = subprocess.Popen(
        [hiirs, "serve", "--port", "0", "--front", front],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    line = proc.stdout.readline()
    if " at http" not in line:
        proc.kill()
        raise RuntimeError(f"hiirs serve did not start: {line}{proc.stderr.read()}")
    return proc, line.strip().split(" at ", 1)[1]


def run_checks(page, url, problems):
    d = page.d
    d.call("POST", d.s("/url"), {"url": url})
    s0 = page.wait("the first drawing", lambda s: s["drawn"] >= 1 and s["plots"] >= 5 and s["points"] > 0)

    # The cornering panel draws the step steer and the sine steer with their figures.
    if s0["cornering"] != 2 or "roll gradient" not in s0["corneringText"]:
        problems.append(f"the cornering panel is not drawn ({s0['cornering']} curves, {s0['corneringText']!r})")

    # 0. The HIIRS model: equivalent-linear changes J1 and says so; linear restores it.
    check_model_toggle(page, s0, problems)
    s0 = page.state()

    # 1. Drag the bore slider: J1 and the bounce PSD change.
    page.drag('.field[data-key="hiirs.cylinder_bore"] input[type=range]', 25)
    s1 = page.wait("a redraw after the bore slider", lambda s: s["drawn"] > s0["drawn"] and s["Dc"] != s0["Dc"])
    time.sleep(0.3)
    s1 = page.state()
    if s1["j1"] == s0["j1"]:
        problems.append(f"J1 did not change when D_c moved {s0['Dc']} → {s1['Dc']} ({s1['j1']})")
    if s1["bounce"] == s0["bounce"]:
        problems.append("the bounce acceleration PSD did not change when D_c moved")

    # Pin this design: the comparison column and the dashed curves appear.
    before = page.state()["drawn"]
    page.click("#pin")
    pinned = page.wait("the pinned design", lambda s: s["drawn"] > before)
    if not (pinned["pinned"] and pinned["pinnedLines"] == 1):
        problems.append("pinning did not add the pinned column and curve")

    # More slider steps (keyboard) for the latency figure.
    for _ in range(15):
        before = page.state()["drawn"]
        page.keys('.field[data-key="hiirs.cylinder_bore"] input[type=range]', "\ue012")  # ArrowLeft
        page.wait("a redraw after a slider step", lambda s: s["drawn"] > before)
    time.sleep(0.3)

    # A burst of slider moves: only the last is drawn (no stale answer drawn last).
    burst = d.script("""
      const row = document.querySelector('.field[data-key="hiirs.cylinder_bore"]');
      const slider = row.querySelector('input[type=range]');
      let v = 0;
      for (let k = 0; k < 25; k++) {
        v = 200 + 20 * k;
        slider.value = v;
        slider.dispatchEvent(new Event('input'));
      }
      return row.querySelector('input[type=text]').value;
    """)
    settled = page.wait("the burst to settle", lambda s: d.script("return window.explorer.drawn === window.explorer.seq"))
    drawn_bore = d.script("return String(window.explorer.values['hiirs.cylinder_bore'])")
    if settled["Dc"] != burst or float(drawn_bore) != float(burst):
        problems.append(f"after a burst of moves the panel shows D_c {settled['Dc']}, drawn {drawn_bore}, last move {burst}")

    # 2. A bad value: the message next to its field, nothing else changes.
    good = page.state()
    entries_before = page.logs()
    page.type('.field[data-key="hiirs.cylinder_bore"] input[type=text]', "-0.01\ue007")  # Enter
    bad = page.wait("the bore field's message", lambda s: s["boreError"] != "")
    if "cylinder_bore" not in bad["boreError"]:
        problems.append(f"the message does not name the key: {bad['boreError']!r}")
    time.sleep(0.3)
    after = page.state()
    if after["j1"] != good["j1"] or after["bounce"] != good["bounce"]:
        problems.append("a bad value changed the indices or the plots")
    entries_after = page.logs()

    # 3. Click a front point: its design in the panel.
    n = page.state()["points"]
    before = page.state()
    page.click(f'#front-plot circle.point[data-i="{n // 2}"]')
    loaded = page.wait("the clicked front design", lambda s: s["drawn"] > before["drawn"] and s["R"] != before["R"])
    design = d.script(f"return window.explorer.front[{n // 2}].design")
    for key, got in (("hiirs.external_resistance", loaded["R"]), ("hiirs.cylinder_bore", loaded["Dc"]), ("hiirs.motor_displacement", loaded["qm"])):
        if abs(float(got) - design[key]) > 1e-5 * abs(design[key]):  # the field shows 6 digits
            problems.append(f"{key}: panel shows {got}, the front point has {design[key]}")
    if loaded["boreError"]:
        problems.append(f"the bore message stayed after a front design was loaded: {loaded['boreError']}")

    # 4. Background jobs: Morris bars, an NSGA-II front.
    page.click("#run-morris")
    page.wait("the Morris bars", lambda s: s["bars"] > 0, timeout=60)
    page.type("#population", "20")
    page.type("#generations", "8")
    page.click("#run-front")
    page.wait("the NSGA-II front", lambda s: "hypervolume" in s["frontStatus"], timeout=120)
    page.click("#run-passive")
    page.wait("the passive limit on the front", lambda s: s["passive"] == 1, timeout=120)
    final = page.state()
    return final, entries_before + entries_after + page.logs()


def check_model_toggle(page, s0, problems):
    page.click('#model input[value="equivalent"]')
    eq = page.wait("the equivalent-linear HIIRS", lambda s: s["drawn"] > s0["drawn"] and "equivalent" in s["model"])
    if eq["j1"] == s0["j1"]:
        problems.append(f"J1 did not change with the equivalent-linear model ({eq['j1']})")
    if "iterations" not in eq["model"] or eq["rollLines"] != 1:
        problems.append(f"the equivalent-linear result does not name its iterations or draw the roll impedance: {eq['model']!r}")
    page.click('#model input[value="linear"]')
    back = page.wait("the linear HIIRS again", lambda s: s["drawn"] > eq["drawn"] and "equivalent" not in s["model"])
    if back["j1"] != s0["j1"] or back["rollLines"] != 0:
        problems.append(f"back on the linear model J1 is {back['j1']}, was {s0['j1']}")
    page.d.script("const s = document.getElementById('suspension'); s.value = 'ts'; s.dispatchEvent(new Event('change'));")
    ts = page.wait("the TS design", lambda s: s["drawn"] > back["drawn"])
    if not ts["modelDisabled"]:
        problems.append("the HIIRS model stays enabled for the TS")
    page.d.script("const s = document.getElementById('suspension'); s.value = 'hiirs'; s.dispatchEvent(new Event('change'));")
    page.wait("the HIIRS design again", lambda s: s["drawn"] > ts["drawn"] and not s["modelDisabled"])


def screenshot_full(page, path):
    d = page.d
    height = int(page.state()["height"])
    for _ in range(3):
        d.call("POST", d.s("/window/rect"), {"width": 1400, "height": height})
        inner = d.script("return window.innerHeight")
        missing = int(page.state()["height"]) - int(inner)
        if missing <= 0:
            break
        height += missing
    png = base64.b64decode(d.call("GET", d.s("/screenshot"), timeout=120))
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_bytes(png)
    return len(png)


def check(hiirs, screenshot, front):
    for exe in (CHROMIUM, CHROMEDRIVER, hiirs):
        if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
            print(f"check-explorer: {exe} not found (cargo build --release; apt-get install chromium chromium-driver)", file=sys.stderr)
            return 2
    work = tempfile.mkdtemp(prefix="check-explorer-")
    problems = []
    server = driver_proc = None
    driver = None
    try:
        if front is None:
            subprocess.run([hiirs, "pareto", "--quiet", "--population", "24", "--generations", "10", "--out", os.path.join(work, "front")],
                           check=True, stdout=subprocess.DEVNULL)
            front = os.path.join(work, "front", "front.json")
        server, url = start_server(hiirs, front)
        port = free_port()
        log = open(os.path.join(work, "chromedriver.log"), "w+")
        driver_proc = subprocess.Popen([CHROMEDRIVER, f"--port={port}"], stdout=log, stderr=subprocess.STDOUT)
        driver = Driver(port)
        try:
            driver.wait_ready()
            driver.start(os.path.join(work, "profile"))
        except WebDriverError as e:
            print(f"check-explorer: cannot start the browser: {e}", file=sys.stderr)
            return 2
        driver.call("POST", driver.s("/window/rect"), {"width": 1400, "height": 1000})
        page = Page(driver)
        try:
            final, entries = run_checks(page, url, problems)
            size = screenshot_full(page, screenshot)
            for e in entries:
                message = e.get("message", "")
                expected_4xx = "/api/evaluate" in message and "status of 422" in message
                if e.get("level") == "SEVERE" and not expected_4xx:
                    problems.append(f"browser log: {message.strip()}")
            lat = final["latencies"]
            if lat:
                print(f"check-explorer: slider → redraw latency over {len(lat)} changes: "
                      f"median {statistics.median(lat):.1f} ms, max {max(lat):.1f} ms")
            print(f"check-explorer: {url}: {final['plots']} plots, {final['points']} front points, "
                  f"{final['bars']} Morris bars, page {final['width']}×{final['height']} px, "
                  f"screenshot {screenshot} ({size} bytes)")
        except WebDriverError as e:
            problems.append(f"webdriver: {e}")
    finally:
        if driver:
            driver.quit()
        for proc in (driver_proc, server):
            if proc:
                proc.terminate()
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
        shutil.rmtree(work, ignore_errors=True)
    for p in problems:
        print(f"check-explorer: FAIL: {p}", file=sys.stderr)
    if problems:
        return 1
    print("check-explorer: OK")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hiirs", default="target/release/hiirs")
    parser.add_argument("--screenshot", default="target/explorer-screenshot.png")
    parser.add_argument("--front", help="front.json to load (default: a small one written here)")
    args = parser.parse_args()
    sys.exit(check(args.hiirs, args.screenshot, args.front))


if __name__ == "__main__":
    main()
