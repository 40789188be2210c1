"""End-to-end: the explorer page in headless Chromium (Debian's ``chromium`` package).

Driven through the DevTools protocol over ``--remote-debugging-pipe`` (JSON messages
separated by NUL on file descriptors 3 and 4), so no test dependency is needed.
The test loads the page from file:// (no server), collects console errors and
uncaught exceptions, moves the tether-length slider with real mouse input events
(Input.dispatchMouseEvent on the slider rail) and checks the plotted data changed.
Skipped when chromium is absent.
"""

from __future__ import annotations

import json
import os
import select
import shutil
import subprocess
import sys
import time

import pytest

CHROMIUM = next((p for p in (shutil.which("chromium"), "/usr/bin/chromium", shutil.which("chromium-browser"),
                             shutil.which("google-chrome")) if p and os.path.exists(p)), None)

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (apt-get install chromium)")


class DevTools:
    """Minimal Chrome DevTools protocol client over --remote-debugging-pipe."""

    def __init__(self, profile_dir: str):
        to_chrome_r, self._w = os.pipe()
        self._r, from_chrome_w = os.pipe()

        def child_fds():
            os.dup2(to_chrome_r, 3)
            os.dup2(from_chrome_w, 4)

        cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--disable-extensions", "--window-size=1200,800", f"--user-data-dir={profile_dir}",
               "--remote-debugging-pipe", "about:blank"]
        self.proc = subprocess.Popen(cmd, preexec_fn=child_fds, close_fds=False,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buf = b""
        self._id = 0
        self.events: list[dict] = []

    def _read_message(self, timeout: float) -> dict | None:
        end = time.monotonic() + timeout
        while b"\0" not in self._buf:
            left = end - time.monotonic()
            if left <= 0:
                return None
            ready, _, _ = select.select([self._r], [], [], left)
            if ready:
                chunk = os.read(self._r, 1 << 20)
                if not chunk:
                    raise RuntimeError("chromium closed the DevTools pipe")
                self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method: str, params: dict | None = None, session: str | None = None, timeout: float = 30) -> dict:
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            m = self._read_message(end - time.monotonic())
            if m is None:
                break
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)
        raise TimeoutError(method)

    def wait_event(self, method: str, timeout: float = 30) -> dict:
        for k, m in enumerate(self.events):
            if m.get("method") == method:
                return self.events.pop(k)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            m = self._read_message(end - time.monotonic())
            if m is None:
                break
            if m.get("method") == method:
                return m
            self.events.append(m)
        raise TimeoutError(method)

    def drain(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            m = self._read_message(end - time.monotonic())
            if m is not None:
                self.events.append(m)

    def close(self) -> None:
        try:
            self.send("Browser.close", timeout=5)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        os.close(self._r)
        os.close(self._w)


VISIBLE = """JSON.stringify(document.getElementById('explorer').data
  .filter(function (t) { return t.visible === true; })
  .map(function (t) { return {name: t.name, L: t.meta.length_km, y: t.y}; }))"""


def _eval(dt: DevTools, sid: str, expr: str):
    r = dt.send("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True}, sid)
    if "exceptionDetails" in r:
        raise RuntimeError(r["exceptionDetails"])
    return r["result"].get("value")


def _errors(events: list[dict]) -> list[str]:
    out = []
    for m in events:
        meth, p = m.get("method"), m.get("params", {})
        if meth == "Runtime.exceptionThrown":
            out.append(json.dumps(p.get("exceptionDetails", {}))[:300])
        elif meth == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            out.append(" ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
        elif meth == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            out.append(p["entry"].get("text", ""))
    return out


def test_explorer_renders_and_slider_changes_plot(tmp_path):
    out = tmp_path / "explorer.html"
    r = subprocess.run([sys.executable, "-m", "tetherdyn", "explore", "--out", str(out), "--length-max-km", "100",
                        "--length-step-km", "10"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    head = out.read_text(encoding="utf-8").split("<body>")[0]
    assert "src=\"http" not in head  # plotly.js embedded, nothing fetched

    dt = DevTools(str(tmp_path / "profile"))
    try:
        tid = dt.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        sid = dt.send("Target.attachToTarget", {"targetId": tid, "flatten": True})["sessionId"]
        for dom in ("Runtime", "Log", "Page"):
            dt.send(f"{dom}.enable", session=sid)
        dt.send("Page.navigate", {"url": out.as_uri()}, sid)
        dt.wait_event("Page.loadEventFired", timeout=60)
        for _ in range(200):
            if _eval(dt, sid, "!!document.querySelector('.slider-rail-touch-rect')"):
                break
            time.sleep(0.05)
        before = json.loads(_eval(dt, sid, VISIBLE))
        labels = _eval(dt, sid, "JSON.stringify([document.getElementById('explorer')._fullLayout.xaxis.title.text,"
                                "document.getElementById('explorer')._fullLayout.yaxis.title.text])")
        box = _eval(dt, sid, "JSON.stringify(document.querySelector('.slider-rail-rect').getBoundingClientRect())")
        box = json.loads(box)
        x, y = box["x"] + 0.5 * box["width"], box["y"] + 0.5 * box["height"]
        for typ in ("mouseMoved", "mousePressed", "mouseReleased"):
            dt.send("Input.dispatchMouseEvent", {"type": typ, "x": x, "y": y, "button": "left",
                                                 "clickCount": 0 if typ == "mouseMoved" else 1}, sid)
        after = before
        for _ in range(100):
            after = json.loads(_eval(dt, sid, VISIBLE))
            if after != before:
                break
            time.sleep(0.05)
        active = _eval(dt, sid, "document.getElementById('explorer')._fullLayout.sliders[0].active")
        title = _eval(dt, sid, "document.getElementById('explorer')._fullLayout.title.text")
        dt.drain(0.3)
        errors = _errors(dt.events)
    finally:
        dt.close()

    assert errors == [], errors
    xl, yl = json.loads(labels)
    assert "inclination" in xl and "eccentricity" in yl
    assert before and {t["L"] for t in before} == {0.0}
    assert active > 0  # the click moved the slider
    after_L = {t["L"] for t in after}
    assert len(after_L) == 1 and after_L != {0.0}
    assert [t["y"] for t in before] != [t["y"] for t in after]  # the plotted data changed
    assert f"L = {next(iter(after_L)):g} km" in title
