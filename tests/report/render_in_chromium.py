#!/usr/bin/env python3
"""Opens aom's report pages in headless Chromium, as a reader would, and fails
on what a reader would see as broken: a console error or uncaught exception, a
request that leaves the machine (the pages must read offline), a blank first
screen, a 3-D viewer canvas that draws nothing (pixel variance in its region
of the screenshot), or a page wider than the window.

Drives Chromium over the DevTools protocol on a pipe (--remote-debugging-pipe:
JSON messages ending in NUL on fds 3 and 4), standard library only.

usage: render_in_chromium.py [--shots DIR] [--screens N] [--window 1280x900] PAGE[:viewer[=loop]] ...
       render_in_chromium.py --broken PAGE[:viewer[=loop]] ...
  PAGE:viewer  the page must hold a viewer canvas that draws
  PAGE:viewer=loop  and offer the colouring by loop: it is chosen before the
               canvas is checked, its legend must show, and every loop holding
               5 % of the points or more must have its colour on 0.05 % of the canvas
  --broken     the checks' own test: each page must fail with the problem its
               <meta name="aom-expected-problem" content="..."> names
exit 0: every page passed (--broken: every page failed as expected); 1: not
so (reasons printed); 77: no Chromium.
"""
import argparse
import base64
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

SKIP = 77


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    def __init__(self, binary, profile):
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()
        # The child gets the pipe ends as fds 3 and 4 (copied first, in case
        # one of them is 3 or 4 already); os.pipe's own fds are not inherited.
        def child_fds():
            read_end, write_end = os.dup(to_chrome_r), os.dup(from_chrome_w)
            os.dup2(read_end, 3)
            os.dup2(write_end, 4)
        args = [binary, "--headless", "--remote-debugging-pipe", "--no-sandbox", "--no-first-run",
                "--no-default-browser-check", "--disable-gpu-sandbox", "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader", "--hide-scrollbars", "--mute-audio",
                "--disable-background-networking", "--user-data-dir=" + profile, "about:blank"]
        self.process = subprocess.Popen(args, preexec_fn=child_fds, close_fds=False,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []

    def send(self, method, params=None, session=None, timeout=30):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_chrome, json.dumps(message).encode() + b"\0")
        deadline = time.time() + timeout
        while time.time() < deadline:
            reply = self.read_message(deadline)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(method + ": " + json.dumps(reply["error"]))
                return reply.get("result", {})
            self.events.append(reply)
        raise RuntimeError(method + ": no answer within %d s" % timeout)

    def read_message(self, deadline):
        while b"\0" not in self.buffer:
            if time.time() > deadline:
                raise RuntimeError("Chromium stopped answering")
            chunk = os.read(self.from_chrome, 1 << 20)
            if not chunk:
                raise RuntimeError("Chromium closed the pipe (exit code %s)" % self.process.poll())
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def wait_for_event(self, method, session, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline:
            for event in self.events:
                if event.get("method") == method and event.get("sessionId") == session:
                    return event
            self.events.append(self.read_message(deadline))
        return None

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except Exception:
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()


def png_pixels(data):
    """(width, height, rows of bytes, bytes per pixel) of an 8-bit RGB/RGBA PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    at, idat, width, height, channels = 8, b"", 0, 0, 0
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), "PNG colour type %d depth %d" % (colour, depth)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            left = line[x - channels] if x >= channels else 0
            up, corner = previous[x], previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + left) & 255
            elif kind == 2:
                line[x] = (line[x] + up) & 255
            elif kind == 3:
                line[x] = (line[x] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[x] = (line[x] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append(line)
        previous = line
    return width, height, rows, channels


def grey_variance(png):
    """Variance of the grey levels, and the share of pixels unlike the most common one."""
    width, height, rows, channels = png_pixels(png)
    values, counts = [], {}
    for line in rows:
        for x in range(0, width * channels, channels):
            v = (line[x] * 299 + line[x + 1] * 587 + line[x + 2] * 114) // 1000
            values.append(v)
            counts[v] = counts.get(v, 0) + 1
    mean = sum(values) / len(values)
    variance = sum((v - mean) ** 2 for v in values) / len(values)
    return variance, 1 - max(counts.values()) / len(values)


MEASURE = """JSON.stringify((() => {
  const canvas = document.querySelector('#aom-viewer canvas');
  const r = canvas ? canvas.getBoundingClientRect() : null;
  const nav = performance.getEntriesByType('navigation')[0] || {};
  const bytes = (nodes, part) => [...nodes].reduce((n, e) => n + new TextEncoder().encode(part(e)).length, 0);
  const parts = {script: bytes(document.querySelectorAll('script:not([type])'), (e) => e.textContent),
                 data: bytes(document.querySelectorAll('script[type="application/json"]'), (e) => e.textContent),
                 svg: bytes(document.querySelectorAll('svg'), (e) => e.outerHTML)};
  return {scrollWidth: document.documentElement.scrollWidth, innerWidth: window.innerWidth,
          parts: parts, parsedMs: nav.domInteractive || 0, domReadyMs: nav.domContentLoadedEventEnd || 0, loadMs: nav.loadEventEnd || 0,
          title: document.title, text: document.body ? document.body.innerText.length : 0,
          canvas: r ? {x: r.x + window.scrollX, y: r.y + window.scrollY, width: r.width, height: r.height} : null};
})())"""


LOOP_LEGEND = """JSON.stringify((() => {
  const legend = document.querySelector('[data-aom-legend="loop"]');
  const source = document.getElementById('aom-viewer-data');
  const points = source ? (JSON.parse(source.textContent).points || {}) : {};
  return {shown: !!legend && !legend.hidden, palette: points.loop_palette || [],
          loops: [...document.querySelectorAll('[data-aom-loop]')].map((e) => [+e.dataset.aomLoop, +e.dataset.aomPoints])};
})())"""


def choose_colouring(browser, session, colouring):
    """Picks `colouring` in the viewer's colour menu as a reader would; a problem when it is not offered."""
    script = ("(() => { const s = document.getElementById('aom-viewer-colour');"
              " if (!s || ![...s.options].some((o) => o.value === %s)) return false;"
              " s.value = %s; s.dispatchEvent(new Event('change')); return true; })()" % ((json.dumps(colouring),) * 2))
    offered = browser.send("Runtime.evaluate", {"expression": script, "returnByValue": True}, session=session)
    if not offered["result"].get("value"):
        return ["no '%s' colouring offered in the viewer's colour menu (#aom-viewer-colour)" % colouring]
    time.sleep(0.3)
    return []


def colour_shares(png, palette, tolerance=40):
    """The share of the PNG's pixels nearest each palette colour, within `tolerance` (RGB distance;
    antialiased splat edges blend with the background and fall outside it)."""
    width, height, rows, channels = png_pixels(png)
    near, cache = [0] * len(palette), {}
    for line in rows:
        for x in range(0, width * channels, channels):
            pixel = (line[x], line[x + 1], line[x + 2])
            if pixel not in cache:
                distances = [sum((pixel[k] - c[k]) ** 2 for k in range(3)) for c in palette]
                best = min(range(len(palette)), key=distances.__getitem__)
                cache[pixel] = best if distances[best] <= tolerance ** 2 else None
            if cache[pixel] is not None:
                near[cache[pixel]] += 1
    return [n / float(width * height) for n in near]


def loop_colours_drawn(browser, session, clip):
    """Problems with the colouring by loop: its legend hidden, or a loop's colour missing from the
    canvas (captured at full scale: a splat of a few pixels keeps its colour inside)."""
    legend = json.loads(browser.send("Runtime.evaluate", {"expression": LOOP_LEGEND, "returnByValue": True},
                                     session=session)["result"]["value"])
    if not legend["shown"] or not legend["loops"]:
        return ["the loop legend ([data-aom-legend=loop] with a [data-aom-loop] a loop) is not shown by loop"]
    canvas_png = base64.b64decode(browser.send("Page.captureScreenshot", {"format": "png", "clip": dict(clip, scale=1),
                                                                          "captureBeyondViewport": True},
                                               session=session)["data"])
    shares = colour_shares(canvas_png, legend["palette"])
    problems, total = [], sum(points for _, points in legend["loops"])
    for loop, points in legend["loops"]:
        if loop >= len(legend["palette"]):
            problems.append("loop %d has no colour in the viewer data's loop_palette" % loop)
        elif total and points >= 0.05 * total:
            share = shares[loop]
            print("  loop %d: %d points, its colour on %.1f %% of the canvas" % (loop, points, 100 * share))
            if share < 0.0005:
                problems.append("loop %d's colour rgb%s is on %.2f %% of the viewer canvas (want 0.05 %% or more)" % (
                    loop, tuple(legend["palette"][loop]), 100 * share))
    return problems


def save_screens_below(browser, session, name, width, height, screens, shots):
    """The screens after the first, for a reader of the screenshots (not checked)."""
    for k in range(1, screens + 1):
        clip = {"x": 0, "y": k * height, "width": width, "height": height, "scale": 1}
        data = browser.send("Page.captureScreenshot", {"format": "png", "clip": clip, "captureBeyondViewport": True},
                            session=session)["data"]
        with open(os.path.join(shots, "%s_screen%d.png" % (name, k + 1)), "wb") as f:
            f.write(base64.b64decode(data))


def check_page(browser, page, want_viewer, width, height, shots, screens=0, colouring=None):
    problems = []
    target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
    for domain in ("Runtime", "Log", "Page", "Network"):
        browser.send(domain + ".enable", session=session)
    browser.send("Emulation.setDeviceMetricsOverride",
                 {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False}, session=session)
    url = "file://" + os.path.abspath(page)
    started = time.time()
    browser.send("Page.navigate", {"url": url}, session=session)
    if browser.wait_for_event("Page.loadEventFired", session, 30) is None:
        problems.append("the page did not finish loading within 30 s")
    loaded_s = time.time() - started
    time.sleep(0.8)  # let the viewer draw its first frame
    if colouring:
        problems += choose_colouring(browser, session, colouring)
    measured = json.loads(browser.send("Runtime.evaluate", {"expression": MEASURE, "returnByValue": True},
                                       session=session)["result"]["value"])
    for event in browser.events:
        if event.get("sessionId") != session:
            continue
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.exceptionThrown":
            details = params.get("exceptionDetails", {})
            problems.append("uncaught exception: " + details.get("exception", {}).get("description", details.get("text", "")))
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            problems.append("console.%s: %s" % (params["type"], " ".join(str(a.get("value", a.get("description", "")))
                                                                        for a in params.get("args", []))))
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            problems.append("console error: " + params["entry"].get("text", ""))
        elif method == "Network.requestWillBeSent":
            request_url = params.get("request", {}).get("url", "")
            if not request_url.startswith(("file:", "data:", "blob:", "about:")):
                problems.append("the page fetches " + request_url + " (it must read offline)")
    if measured["scrollWidth"] > measured["innerWidth"]:
        problems.append("the page is %d px wide, wider than the %d px window" % (measured["scrollWidth"], measured["innerWidth"]))
    # The checks read a quarter-size capture: decoding PNG in Python costs about a second per megapixel.
    view = {"x": 0, "y": 0, "width": width, "height": height, "scale": 0.25}
    small = base64.b64decode(browser.send("Page.captureScreenshot", {"format": "png", "clip": view},
                                          session=session)["data"])
    variance, varied = grey_variance(small)
    if variance < 5 or varied < 0.002:  # a heading and a line of text differ in about 0.4 % of the pixels
        problems.append("the first screen is blank (grey variance %.1f, %.1f %% of pixels differ)" % (variance, 100 * varied))
    name = os.path.splitext(os.path.basename(page))[0]
    if shots:
        shot = browser.send("Page.captureScreenshot", {"format": "png"}, session=session)["data"]
        with open(os.path.join(shots, name + ".png"), "wb") as f:
            f.write(base64.b64decode(shot))
    canvas_note = ""
    if want_viewer:
        c = measured["canvas"]
        if not c or c["width"] < 50 or c["height"] < 50:
            problems.append("no viewer canvas (#aom-viewer canvas) of at least 50 x 50 px")
        else:
            clip = {"x": c["x"] + 2, "y": c["y"] + 2, "width": c["width"] - 4, "height": c["height"] - 4, "scale": 0.5}
            canvas_png = base64.b64decode(browser.send("Page.captureScreenshot", {"format": "png", "clip": clip,
                                                                                  "captureBeyondViewport": True},
                                                       session=session)["data"])
            canvas_variance, canvas_varied = grey_variance(canvas_png)
            canvas_note = ", viewer canvas %dx%d: grey variance %.1f, %.1f %% of pixels differ from the background" % (
                c["width"], c["height"], canvas_variance, 100 * canvas_varied)
            if canvas_variance < 20 or canvas_varied < 0.02:
                problems.append("the viewer canvas draws nothing" + canvas_note)
            if shots:
                with open(os.path.join(shots, name + "_viewer.png"), "wb") as f:
                    f.write(canvas_png)
            if colouring == "loop" and not any(p.startswith("no 'loop'") for p in problems):
                problems += loop_colours_drawn(browser, session, clip)
    if shots and screens:
        save_screens_below(browser, session, name, width, height, screens, shots)
    parts = measured["parts"]
    print("%s: %s, %d bytes (inline script %d, viewer data %d, SVG %d as the browser serialises it), parsed at %.0f ms, DOMContentLoaded handlers (the viewer's first frame) done at %.0f ms, "
          "loaded at %.0f ms (navigation timing; %.2f s seen over the pipe), "
          "%d px wide in a %d px window, first screen grey variance %.1f%s" % (
        page, "ok" if not problems else "FAILED", os.path.getsize(page), parts["script"], parts["data"], parts["svg"],
        measured["parsedMs"], measured["domReadyMs"],
        measured["loadMs"],
        loaded_s, measured["scrollWidth"],
        measured["innerWidth"], variance, canvas_note))
    browser.send("Target.closeTarget", {"targetId": target})
    return problems


def expected_problem(page):
    text = open(page, encoding="utf-8").read()
    marker = '<meta name="aom-expected-problem" content="'
    at = text.find(marker)
    if at < 0:
        raise SystemExit(page + ': no <meta name="aom-expected-problem" content="..."> naming the problem it must show')
    return text[at + len(marker):text.find('"', at + len(marker))]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pages", nargs="+", help="PAGE or PAGE:viewer")
    parser.add_argument("--shots", help="folder for the screenshots")
    parser.add_argument("--window", default="1280x900")
    parser.add_argument("--screens", type=int, default=0, help="also save this many screens below the first")
    parser.add_argument("--broken", action="store_true", help="each page must fail with its expected problem")
    args = parser.parse_args()
    binary = find_chromium()
    if not binary:
        print("SKIPPED: no Chromium (chromium, chromium-browser or google-chrome on PATH); install the Debian "
              "package chromium (scripts/install-deps.sh does) to run this test")
        return SKIP
    width, height = (int(v) for v in args.window.split("x"))
    if args.shots:
        os.makedirs(args.shots, exist_ok=True)
    failed = False
    with tempfile.TemporaryDirectory(prefix="aom_chromium_") as profile:
        browser = Browser(binary, profile)
        try:
            for spec in args.pages:
                page, _, viewer = spec.rpartition(":viewer")
                if not page or viewer not in ("", "=loop"):
                    page, viewer = spec, None
                colouring = viewer[1:] if viewer else None
                if not os.path.isfile(page):
                    print("%s: FAILED: no such page" % page)
                    failed = True
                    continue
                problems = check_page(browser, page, viewer is not None, width, height, args.shots,
                                      args.screens, colouring)
                for problem in problems:
                    print("  " + problem)
                if args.broken:
                    expected = expected_problem(page)
                    if not any(expected in problem for problem in problems):
                        print("  NOT CAUGHT: expected a problem containing '%s'" % expected)
                        failed = True
                elif problems:
                    failed = True
        finally:
            browser.close()
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
