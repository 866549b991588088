"""Headless Chromium driven over the DevTools protocol: screenshots of a page, for the viewer's tests.

Debian's ``chromium`` (installed by ``make test-deps``) renders WebGL with SwiftShader on the CPU.
"""

from __future__ import annotations

import base64
import io
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import numpy as np
from PIL import Image
from websockets.sync.client import connect


class Chromium:
    """One headless browser tab of ``width`` x ``height`` CSS pixels at device scale 1."""

    def __init__(self, width: int = 800, height: int = 600):
        binary = shutil.which("chromium") or shutil.which("chromium-browser")
        assert binary, "Debian's chromium is not installed (make test-deps installs it)"
        self._profile = tempfile.TemporaryDirectory(prefix="zpm-chromium-")
        self._process = subprocess.Popen(
            [binary, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
             "--hide-scrollbars", "--no-first-run", f"--window-size={width},{height}", "--remote-debugging-port=0",
             f"--user-data-dir={self._profile.name}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        active = Path(self._profile.name) / "DevToolsActivePort"
        deadline = time.monotonic() + 60.0
        while not (active.exists() and len(active.read_text().split()) >= 2):
            assert time.monotonic() < deadline and self._process.poll() is None, "chromium did not start"
            time.sleep(0.1)
        port = int(active.read_text().split()[0])
        request = urllib.request.Request(f"http://127.0.0.1:{port}/json/new?about:blank", method="PUT")
        with urllib.request.urlopen(request) as reply:
            page = json.load(reply)
        self._socket = connect(page["webSocketDebuggerUrl"], max_size=None)
        self._id = 0
        self._events: list[dict] = []
        self._call("Page.enable")
        self._call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1,
                   mobile=False)

    def _call(self, method: str, **params) -> dict:
        self._id += 1
        self._socket.send(json.dumps({"id": self._id, "method": method, "params": params}))
        while True:
            message = json.loads(self._socket.recv(timeout=60.0))
            if message.get("id") == self._id:
                assert "error" not in message, message["error"]
                return message["result"]
            self._events.append(message)

    def open(self, url: str) -> None:
        """Load ``url`` and wait for its load event."""
        self._events.clear()
        self._call("Page.navigate", url=url)
        while not any(e.get("method") == "Page.loadEventFired" for e in self._events):
            self._events.append(json.loads(self._socket.recv(timeout=60.0)))

    def screenshot(self) -> np.ndarray:
        """The tab as an (height, width, 3) uint8 array."""
        data = base64.b64decode(self._call("Page.captureScreenshot", format="png")["data"])
        return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))

    def close(self) -> None:
        self._socket.close()
        # The browser's helpers (renderer, GPU, crash handler) outlive it for a
        # moment and still write into the profile: end its whole process group,
        # and remove the profile once they have let go of it.
        self._signal_group(signal.SIGTERM)
        self._process.wait(timeout=30)
        deadline = time.monotonic() + 10.0
        while True:
            try:
                self._profile.cleanup()
                return
            except OSError:
                if time.monotonic() > deadline:
                    raise
                self._signal_group(signal.SIGKILL)
                time.sleep(0.1)

    def _signal_group(self, number: int) -> None:
        try:
            os.killpg(self._process.pid, number)
        except ProcessLookupError:  # every process of the group has exited
            pass

    def __enter__(self) -> "Chromium":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
