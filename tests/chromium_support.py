"""Headless Debian chromium for the browser tests: find it, install it when missing, drive it over CDP.

``ensure_chromium()`` returns the path of ``/usr/bin/chromium``; when it is absent and we are root it runs
``apt-get update && apt-get install -y chromium`` once (Debian's package; nothing is downloaded by a
browser tool), else it returns ``None`` with the reason in ``REASON``.
"""

from __future__ import annotations

import fcntl
import os
import shutil
import subprocess
from pathlib import Path

CHROMIUM = Path("/usr/bin/chromium")
REASON = ""


def ensure_chromium(timeout: float = 900.0) -> Path | None:
    """Path of Debian's chromium, installed with apt-get when missing and root; ``None`` (see ``REASON``)."""
    global REASON
    if CHROMIUM.exists():
        return CHROMIUM
    if os.environ.get("GRASPOPT_NO_APT"):
        REASON = "chromium missing and GRASPOPT_NO_APT is set"
        return None
    if not hasattr(os, "geteuid") or os.geteuid() != 0 or shutil.which("apt-get") is None:
        REASON = "chromium missing (/usr/bin/chromium) and not root with apt-get: apt-get install chromium"
        return None
    # The suite runs on two xdist workers: one installs while the other waits on the lock, then finds the binary.
    with open("/tmp/graspopt-chromium-apt.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if CHROMIUM.exists():
            return CHROMIUM
        return _apt_install(timeout)


def _apt_install(timeout: float) -> Path | None:
    global REASON
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for cmd in (["apt-get", "update"], ["apt-get", "install", "-y", "--no-install-recommends", "chromium"]):
        try:
            r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)
        except (OSError, subprocess.TimeoutExpired) as e:
            REASON = f"{' '.join(cmd)} failed: {e}"
            return None
        if r.returncode != 0:
            REASON = f"{' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()[-300:]}"
            return None
    if not CHROMIUM.exists():
        REASON = "apt-get installed chromium but /usr/bin/chromium is absent"
        return None
    return CHROMIUM


if __name__ == "__main__":  # python tests/chromium_support.py: install ahead of the test run
    p = ensure_chromium()
    print(p or REASON)


FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--mute-audio",
)


class Page:
    """One headless chromium with a DevTools websocket to its first tab (``websocket-client``)."""

    def __init__(self, exe: Path, user_data_dir: Path, width: int = 1200, height: int = 800) -> None:
        import json
        import time

        import websocket

        self._json = json
        self.proc = subprocess.Popen(
            [
                str(exe),
                *FLAGS,
                f"--user-data-dir={user_data_dir}",
                f"--window-size={width},{height}",
                "--remote-debugging-port=0",
                "about:blank",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        port_file = Path(user_data_dir) / "DevToolsActivePort"
        t0 = time.monotonic()
        while not port_file.exists() or len(port_file.read_text().split()) < 2:
            if self.proc.poll() is not None or time.monotonic() - t0 > 20:
                self.close()
                raise RuntimeError("chromium did not open its DevTools port")
            time.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        import urllib.request

        targets = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10).read())
        ws = next(t["webSocketDebuggerUrl"] for t in targets if t.get("type") == "page")
        self.ws = websocket.create_connection(ws, timeout=20, suppress_origin=True)
        self.n = 0
        self.events: list[dict] = []
        for m in ("Page.enable", "Runtime.enable", "Log.enable"):
            self.call(m)

    def call(self, method: str, **params):
        self.n += 1
        mid = self.n
        self.ws.send(self._json.dumps({"id": mid, "method": method, "params": params}))
        while True:
            msg = self._json.loads(self.ws.recv())
            if msg.get("id") == mid:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def pump(self, seconds: float) -> None:
        """Collect events for ``seconds`` (the page keeps rendering meanwhile)."""
        import time

        end = time.monotonic() + seconds
        self.ws.settimeout(0.1)
        try:
            while time.monotonic() < end:
                try:
                    self.events.append(self._json.loads(self.ws.recv()))
                except Exception:  # websocket timeout: nothing arrived
                    pass
        finally:
            self.ws.settimeout(20)

    def open(self, url: str, settle: float = 0.3, ready: str | None = None, timeout: float = 60.0) -> None:
        """Navigate to ``url``, wait for its load event, then until the JS expression ``ready`` is true."""
        self.events.clear()
        self.call("Page.navigate", url=url)
        import time

        t0 = time.monotonic()
        while not any(e.get("method") == "Page.loadEventFired" for e in self.events):
            if time.monotonic() - t0 > timeout:
                raise RuntimeError(f"{url}: no load event in {timeout} s")
            self.pump(0.1)
        while ready and not self.evaluate(ready):
            if time.monotonic() - t0 > timeout:
                raise RuntimeError(f"{url}: {ready} not true in {timeout} s")
            self.pump(0.1)
        self.pump(settle)

    def errors(self) -> list[str]:
        """Console errors and uncaught exceptions since the last :meth:`open`."""
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append(f"exception: {d.get('text')} {d.get('exception', {}).get('description', '')}")
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.error: " + " ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append(f"log: {p['entry'].get('text')} ({p['entry'].get('url', '')})")
        return out

    def evaluate(self, expr: str):
        r = self.call("Runtime.evaluate", expression=expr, returnByValue=True, awaitPromise=True)
        return r.get("result", {}).get("value")

    def screenshot(self, path: Path) -> Path:
        import base64

        data = self.call("Page.captureScreenshot", format="png")["data"]
        Path(path).write_bytes(base64.b64decode(data))
        return Path(path)

    def close(self) -> None:
        try:
            if getattr(self, "ws", None) is not None:
                self.ws.close()
        finally:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def colour_pixels(png: Path, rgb: int, tol_hue: float = 14.0, min_sat: float = 0.35) -> int:
    """Pixels of ``png`` whose hue is within ``tol_hue`` degrees of colour ``rgb`` (shading changes only value)."""
    import colorsys

    import numpy as np
    from PIL import Image

    im = np.asarray(Image.open(png).convert("RGB"), dtype=float) / 255.0
    r, g, b = ((rgb >> 16) & 255) / 255, ((rgb >> 8) & 255) / 255, (rgb & 255) / 255
    h0 = colorsys.rgb_to_hsv(r, g, b)[0] * 360
    mx, mn = im.max(axis=2), im.min(axis=2)
    sat = np.where(mx > 0, (mx - mn) / np.maximum(mx, 1e-9), 0)
    d = np.maximum(mx - mn, 1e-9)
    R, G, B = im[..., 0], im[..., 1], im[..., 2]
    h = np.where(mx == R, ((G - B) / d) % 6, np.where(mx == G, (B - R) / d + 2, (R - G) / d + 4)) * 60
    dh = np.abs((h - h0 + 180) % 360 - 180)
    return int(np.sum((dh < tol_hue) & (sat > min_sat) & (mx > 0.15)))


def blank(png: Path) -> bool:
    """A screenshot of one flat colour (or nearly: fewer than 1 % of the pixels differ from the mode)."""
    import numpy as np
    from PIL import Image

    im = np.asarray(Image.open(png).convert("RGB")).reshape(-1, 3)
    _, counts = np.unique(im, axis=0, return_counts=True)
    return counts.max() > 0.99 * len(im)
