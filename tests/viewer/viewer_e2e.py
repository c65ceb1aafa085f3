#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""End-to-end test of the replay viewer in headless Chromium, driven over WebDriver (chromedriver).

Records a short S1 exploration with `gvdtg explore --replay`, serves it with `gvdtg view`, checks
the HTTP server (content types, 404, 405), then in the browser: the canvas shows the map, the side
panel lists each layer with its count, stepping moves the pose marker, toggling a layer changes the
picture, hovering the chosen target shows its cost terms, seeking in any order rebuilds the same
map and layers as replaying in order, and layers of names the viewer does not know get a checkbox,
a panel row and a drawing of their own. Saves a screenshot. Exit 0 pass, 1 fail, 77 skip (no Chromium / chromedriver on this machine).
Python standard library only.
"""
import argparse
import base64
import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

SKIP = 77


def fail(msg):
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)
    print("ok: " + msg, flush=True)


def http(method, url, body=None, timeout=60):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, method=method, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, dict(r.headers), r.read()
    except urllib.error.HTTPError as e:
        return e.code, dict(e.headers), e.read()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriver:
    def __init__(self, base, chromium):
        self.base = base
        caps = {"capabilities": {"alwaysMatch": {"browserName": "chrome", "goog:chromeOptions": {
            "binary": chromium,
            "args": ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                     "--disable-dev-shm-usage", "--window-size=1280,800", "--force-device-scale-factor=1"]}}}}
        status, _, body = http("POST", base + "/session", caps)
        if status != 200:
            fail("WebDriver new session: HTTP %d %s" % (status, body[:500]))
        self.sid = json.loads(body)["value"]["sessionId"]
        self.url = "%s/session/%s" % (base, self.sid)

    def cmd(self, method, path, body=None):
        status, _, data = http(method, self.url + path, body)
        value = json.loads(data)["value"] if data else None
        if status != 200:
            fail("WebDriver %s %s: HTTP %d %s" % (method, path, status, json.dumps(value)[:800]))
        return value

    def js(self, script, *args):
        return self.cmd("POST", "/execute/sync", {"script": script, "args": list(args)})

    def element(self, css):
        v = self.cmd("POST", "/element", {"using": "css selector", "value": css})
        return next(iter(v.values()))

    def wait(self, script, what, timeout=30.0):
        t0 = time.time()
        while time.time() - t0 < timeout:
            v = self.js(script)
            if v:
                return v
            time.sleep(0.1)
        fail("timed out waiting for " + what)

    def keys(self, key, times=1):
        actions = []
        for _ in range(times):
            actions += [{"type": "keyDown", "value": key}, {"type": "keyUp", "value": key}]
        self.cmd("POST", "/actions", {"actions": [{"type": "key", "id": "kb", "actions": actions}]})

    def hover(self, element, dx, dy):
        self.cmd("POST", "/actions", {"actions": [{"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
                                                   "actions": [{"type": "pointerMove", "duration": 0, "x": int(dx), "y": int(dy),
                                                                "origin": {"element-6066-11e4-a52e-4f735466cecf": element}}]}]})

    def quit(self):
        http("DELETE", self.url)


# The canvas as numbers: how many pixels differ from the background, and a sample for comparisons.
CANVAS_STATS = """
const c = document.getElementById('map'), g = c.getContext('2d');
const d = g.getImageData(0, 0, c.width, c.height).data;
let notBg = 0, free = 0, boundary = 0;
for (let i = 0; i < d.length; i += 4) {
  if (!(d[i] === 0x1e && d[i + 1] === 0x21 && d[i + 2] === 0x27)) notBg++;
  if (d[i] === 238 && d[i + 1] === 238 && d[i + 2] === 232) free++;
  if (d[i] === 200 && d[i + 1] === 0 && d[i + 2] === 200) boundary++;
}
return {w: c.width, h: c.height, notBg, free, boundary};
"""
SNAPSHOT = "window.__snap = document.getElementById('map').getContext('2d').getImageData(0, 0, 1280, 800).data; return true;"
DIFF = """
const c = document.getElementById('map');
const d = c.getContext('2d').getImageData(0, 0, 1280, 800).data, s = window.__snap;
let n = 0;
for (let i = 0; i < Math.min(d.length, s.length); i += 4) if (d[i] !== s[i] || d[i + 1] !== s[i + 1] || d[i + 2] !== s[i + 2]) n++;
return n;
"""
NEXT_FRAME = "const done = arguments[arguments.length - 1]; requestAnimationFrame(() => requestAnimationFrame(() => done(window.gvdtgViewer.draws)));"
# The side panel's layer rows {name: count} and the model's layer sizes at the shown cycle.
LAYER_ROWS = """
const rows = {};
for (const tr of document.querySelectorAll('#cycle tr.layer-count')) rows[tr.cells[0].textContent] = Number(tr.cells[1].textContent);
const m = window.gvdtgViewer.state(), sizes = {};
for (const n of m.circleNames) sizes[n] = m.circleLayer(n).size;
for (const n of m.polylineNames) sizes[n] = m.polylineLayer(n).size;
sizes.frontiers = window.gvdtgViewer.current().frontiers.length / 2;
return {rows, sizes};
"""
SEEK_CONSISTENT = """
// Seek through the slider in a scrambled order; after each, compare the shown map and layers with
// a fresh model that applied every cycle in order.
const v = window.gvdtgViewer, s = document.getElementById('slider'), n = v.cycles();
const text = arguments[0];
const order = [];
for (let k = 0; k < 12; ++k) order.push((k * 37 + 11) % n);
order.push(n - 1, 0, Math.floor(n / 2));
const seq = parseReplay(text);
// Same layer names with the same sizes (a layer absent from one is empty there).
const sameLayers = (a, b, names, get) => names.every((name) => get(a, name).size === get(b, name).size);
let bad = [];
for (const k of order) {
  s.value = String(k);
  s.dispatchEvent(new Event('input'));
  if (v.cycle() !== k) { bad.push('slider ' + k + ' gave cycle ' + v.cycle()); continue; }
  seq.seek(0);
  for (let i = 1; i <= k; ++i) seq.applyCycle(seq.cycles[i], null);
  seq.cur = k;
  const shown = v.state();
  let diff = 0;
  for (let i = 0; i < seq.map.length; ++i) if (seq.map[i] !== shown.map[i]) diff++;
  const circles = sameLayers(seq, shown, seq.circleNames, (m, n) => m.circleLayer(n));
  const polylines = sameLayers(seq, shown, seq.polylineNames, (m, n) => m.polylineLayer(n));
  if (diff || !circles || !polylines) bad.push('cycle ' + k + ': ' + diff + ' cells differ, layers ' + (circles && polylines ? 'agree' : 'differ'));
}
return bad;
"""


def unknown_layers(wd, text):
    """A replay with layers of names the viewer has no style for: each gets a checkbox, a panel
    row and the default drawing; hovering one of its dots names the layer."""
    lines = [json.loads(line) for line in text.splitlines() if line.strip()]
    x, y = lines[1]["pose"][0], lines[1]["pose"][1]
    lines[1].setdefault("circles", {})["rooms"] = {"add": [[1, x + 0.6, y, 0.4], [2, x - 0.6, y, 0.0]], "del": []}
    lines[1].setdefault("polylines", {})["walls"] = {"add": [[0, x - 1.0, y - 0.8, x + 1.0, y - 0.8]], "del": []}
    lines[1]["dropped"] = [{"x": x + 2.0, "y": y, "id": 5, "total": 0, "terms": {}, "note": "no route: behind a slit"},
                           {"x": x + 2.5, "y": y, "id": 6, "total": 0, "terms": {}, "note": "no route: behind a slit"},
                           {"x": x - 2.0, "y": y, "id": 7, "total": 0, "terms": {}, "note": "visited: stood here"}]
    wd.js("window.gvdtgViewer.load(arguments[0], 'rooms.jsonl'); return 0;", "\n".join(json.dumps(l) for l in lines) + "\n")
    wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
    labels = wd.js("return [...document.querySelectorAll('#layers label.named-layer')].map((l) => l.textContent.trim());")
    check(labels == ["rooms", "walls"], "layers of unknown names get a checkbox each: %s" % labels)
    rows = wd.js(LAYER_ROWS)["rows"]
    check(rows.get("rooms") == 2 and rows.get("walls") == 1 and "gvd_nodes" in rows, "the panel lists them with their counts: %s" % rows)
    dropped = wd.js("const d = document.querySelector('#target .dropped'); return d ? d.textContent : '';")
    check(dropped == "dropped 3: no route 2 · visited 1", "the panel counts the dropped candidates by reason: %r" % dropped)
    for name in ("rooms", "walls"):
        wd.js(SNAPSHOT)
        box = "const b = [...document.querySelectorAll('#layers label.named-layer')].find((l) => l.textContent.trim() === arguments[0]).firstChild;" \
              "b.checked = arguments[1]; b.dispatchEvent(new Event('change')); return 0;"
        wd.js(box, name, False)
        wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
        diff = wd.js(DIFF)
        wd.js(box, name, True)
        check(diff > 20, "hiding the unknown layer '%s' changed the picture (%d pixels)" % (name, diff))
    for other in ("frontiers", "target", "gvd", "topo"):
        wd.js("const b = document.getElementById('layer-' + arguments[0]); b.checked = false; b.dispatchEvent(new Event('change')); return 0;", other)
    dot = wd.js("return window.gvdtgViewer.toScreen(arguments[0], arguments[1]);", x - 0.6, y)
    canvas_el = wd.element("#map")
    size = wd.js("const r = document.getElementById('map').getBoundingClientRect(); return [r.width, r.height];")
    wd.hover(canvas_el, dot[0] - size[0] / 2, dot[1] - size[1] / 2)
    wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
    tip = wd.js("const t = document.getElementById('tooltip'); return t.hidden ? '' : t.textContent;")
    check(tip.startswith("rooms 2"), "hovering a dot of the unknown layer names it: %r" % tip)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gvdtg", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--screenshot", required=True)
    a = ap.parse_args()

    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    run_dir = os.path.join(a.work, "run")
    # An exploration boundary just inside S1's outer walls: the run is that of the whole map, and
    # the viewer outlines the polygon.
    config = os.path.join(a.work, "boundary.yaml")
    with open(config, "w") as f:
        f.write("boundary:\n  polygon: [[0.3, 0.3], [19.7, 0.3], [19.7, 19.7], [0.3, 19.7]]\n")
    r = subprocess.run([a.gvdtg, "explore", "--map", os.path.join(a.source_dir, "maps", "S1.yaml"), "--time-limit", "60",
                        "--config", config, "--replay", "--quiet", "--out", run_dir], capture_output=True, text=True,
                       timeout=120)
    check(r.returncode == 0, "gvdtg explore --replay ran (%s)" % (r.stdout.strip() or r.stderr.strip()))
    replay_path = os.path.join(run_dir, "replay.jsonl")
    replay = open(replay_path, "rb").read()
    check(len(replay) > 0, "replay.jsonl written (%d bytes)" % len(replay))

    procs = []
    try:
        view = subprocess.Popen([a.gvdtg, "view", run_dir, "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        procs.append(view)
        line = view.stdout.readline()
        check("http://127.0.0.1:" in line, "gvdtg view printed the URL: " + line.strip())
        url = line[line.index("http://"):].split()[0]
        root = url.split("?")[0].rstrip("/")

        status, headers, body = http("GET", root + "/")
        check(status == 200 and headers.get("Content-Type", "").startswith("text/html") and b"<canvas" in body, "GET / is the viewer page")
        status, headers, _ = http("GET", root + "/viewer.js")
        check(status == 200 and headers.get("Content-Type", "").startswith("text/javascript"), "GET /viewer.js is JavaScript")
        status, headers, body = http("GET", root + "/replay.jsonl")
        check(status == 200 and headers.get("Content-Type") == "application/x-ndjson" and body == replay,
              "GET /replay.jsonl serves the replay byte for byte")
        status, _, _ = http("GET", root + "/../CMakeLists.txt")
        check(status == 404, "a path outside the served files is 404")
        status, _, _ = http("POST", root + "/replay.jsonl", {})
        check(status == 405, "POST is 405")

        chromium = shutil.which("chromium") or ("/usr/bin/chromium" if os.path.exists("/usr/bin/chromium") else None)
        driver = shutil.which("chromedriver") or (
            "/usr/lib/chromium/chromedriver" if os.path.exists("/usr/lib/chromium/chromedriver") else None)
        if not chromium or not driver:
            print("SKIP: Chromium or chromedriver not installed (Debian: apt-get install chromium chromium-driver; "
                  "scripts/install-deps.sh does it); the browser part of the viewer test did not run", flush=True)
            return SKIP

        port = free_port()
        cd = subprocess.Popen([driver, "--port=%d" % port], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        procs.append(cd)
        base = "http://127.0.0.1:%d" % port
        t0 = time.time()
        while True:
            try:
                status, _, body = http("GET", base + "/status", timeout=2)
                if status == 200 and json.loads(body)["value"].get("ready"):
                    break
            except (urllib.error.URLError, ConnectionError, OSError):
                pass
            if time.time() - t0 > 20:
                fail("chromedriver did not become ready")
            time.sleep(0.1)

        wd = WebDriver(base, chromium)
        try:
            wd.cmd("POST", "/url", {"url": url})
            wd.wait("return window.gvdtgViewer && (window.gvdtgViewer.loaded || window.gvdtgViewer.error);", "the replay to load")
            err = wd.js("return window.gvdtgViewer.error;")
            check(err is None, "the page loaded the replay without error (%s)" % err)
            n = wd.js("return window.gvdtgViewer.cycles();")
            check(n >= 10, "the page holds %d planning cycles" % n)
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            st = wd.js(CANVAS_STATS)
            check(st["w"] == 1280 - 330 or st["w"] > 500, "map canvas is %dx%d" % (st["w"], st["h"]))
            check(st["notBg"] > 0.2 * st["w"] * st["h"], "the canvas drew the map: %d of %d pixels are not background" % (st["notBg"], st["w"] * st["h"]))
            check(st["boundary"] > 500, "the exploration boundary is outlined (%d magenta pixels)" % st["boundary"])
            # The translucent GVD disks tint the free cells under them (how much depends on the
            # run), so free cells are counted with that layer hidden.
            toggle = "const b = document.getElementById('layer-gvd'); b.checked = %s; b.dispatchEvent(new Event('change'));"
            wd.js(toggle % "false")
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            free = wd.js(CANVAS_STATS)["free"]
            check(free > 1000, "free cells are drawn (%d pixels with the GVD disks hidden)" % free)
            wd.js(toggle % "true")
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            # The planner's region outlines have their own checkbox.
            regions = "const b = document.getElementById('layer-regions'); b.checked = %s; b.dispatchEvent(new Event('change')); return !b.parentElement.hidden;"
            wd.js(SNAPSHOT)
            shown = wd.js(regions % "false")
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            diff = wd.js(DIFF)
            wd.js(regions % "true")
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            check(shown and diff > 20, "the regions checkbox is shown and hides the outlines (%d pixels)" % diff)

            m0 = wd.js("return window.gvdtgViewer.marker();")
            wd.js(SNAPSHOT)
            wd.keys("\ue014", 5)  # ArrowRight
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            c = wd.js("return window.gvdtgViewer.cycle();")
            check(c == 5, "five right-arrow presses step to cycle 5 (at %s)" % c)
            wd.keys("\ue012")  # ArrowLeft
            c = wd.js("return window.gvdtgViewer.cycle();")
            check(c == 4, "left arrow steps back one cycle (at %s)" % c)
            wd.js("const s = document.getElementById('slider'); s.value = String(Math.floor(arguments[0] / 2)); s.dispatchEvent(new Event('input')); return 0;", n)
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            m1 = wd.js("return window.gvdtgViewer.marker();")
            moved = ((m1["x"] - m0["x"]) ** 2 + (m1["y"] - m0["y"]) ** 2) ** 0.5
            check(wd.js("return window.gvdtgViewer.cycle();") == n // 2, "the slider moved to cycle %d" % (n // 2))
            check(moved > 10, "the pose marker moved %.1f px between cycle 0 and cycle %d" % (moved, n // 2))
            diff = wd.js(DIFF)
            check(diff > 200, "the picture changed after stepping (%d pixels)" % diff)

            wd.js(SNAPSHOT)
            before = wd.js("return document.getElementById('layer-gvd').checked;")
            el = wd.element("#layer-gvd")
            wd.cmd("POST", "/element/%s/click" % el, {})
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            after = wd.js("return document.getElementById('layer-gvd').checked;")
            diff = wd.js(DIFF)
            check(before and not after, "clicking 'GVD disks' unchecked it")
            check(diff > 200, "hiding the GVD disks changed the picture (%d pixels)" % diff)
            wd.cmd("POST", "/element/%s/click" % el, {})

            target = wd.js("""const v = window.gvdtgViewer, c = v.current();
                              return c.chosen ? v.toScreen(c.chosen.x, c.chosen.y).concat([c.chosen.total]) : null;""")
            if target is None:
                fail("cycle %d has no chosen target to hover" % (n // 2))
            canvas_el = wd.element("#map")
            size = wd.js("const r = document.getElementById('map').getBoundingClientRect(); return [r.width, r.height];")
            wd.hover(canvas_el, target[0] - size[0] / 2, target[1] - size[1] / 2)
            wd.cmd("POST", "/execute/async", {"script": NEXT_FRAME, "args": []})
            tip = wd.js("const t = document.getElementById('tooltip'); return t.hidden ? '' : t.textContent;")
            check("chosen target" in tip and ("C = %.3f" % target[2]) in tip, "hovering the chosen target shows its cost terms: %r" % tip)

            png = base64.b64decode(wd.cmd("GET", "/screenshot"))
            with open(a.screenshot, "wb") as f:
                f.write(png)
            check(png[:8] == b"\x89PNG\r\n\x1a\n", "screenshot saved to " + a.screenshot)

            bad = wd.js(SEEK_CONSISTENT, replay.decode())
            check(bad == [], "seeking in any order shows the same map and layers as replaying in order %s" % bad)
            layers = wd.js(LAYER_ROWS)
            check(all(k in layers["rows"] for k in ("gvd_nodes", "topo_nodes", "edges")) and layers["rows"] == layers["sizes"],
                  "the panel lists each layer with its count: %s" % layers["rows"])
            unknown_layers(wd, replay.decode())

        finally:
            wd.quit()
    finally:
        for p in procs:
            p.terminate()
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
    print("PASS", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
