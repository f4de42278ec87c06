"""Headless Chromium driven over the DevTools protocol on a pipe (no network, no extra package).

Chromium is started with ``--remote-debugging-pipe``: it reads JSON commands on file
descriptor 3 and writes replies on 4, each message ending with a NUL byte. WebGL is rendered
in software (SwiftShader), so this works on a machine without a GPU or display.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

from afsmc_pin.exceptions import AfsmcError

#: Executable names tried, in order, when none is given.
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
#: Flags for a headless, offline, software-rendered browser with a throw-away profile.
CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-gl=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--remote-debugging-pipe",
)


class BrowserError(AfsmcError):
    """Chromium is missing, could not start, or did not answer in time."""


def find_chromium() -> str | None:
    """Path of a Chromium (or Chrome) executable on PATH, or None."""
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path is not None:
            return path
    return None


class HeadlessChromium:
    """One headless Chromium process with one page.

    Parameters
    ----------
    executable : the browser; found on PATH (:data:`CHROMIUM_NAMES`) if None.
    window : page size [px], (width, height).
    timeout : longest wait for any reply [s].
    """

    def __init__(
        self,
        executable: str | None = None,
        window: tuple[int, int] = (1200, 900),
        timeout: float = 60.0,
    ) -> None:
        executable = executable or find_chromium()
        if executable is None:
            raise BrowserError(
                f"no Chromium found on PATH (looked for {', '.join(CHROMIUM_NAMES)}); on "
                "Debian/Ubuntu: apt-get install chromium"
            )
        self.timeout = float(timeout)
        self._profile = tempfile.TemporaryDirectory(prefix="afsmc_chromium_")
        self._stderr = tempfile.TemporaryFile()
        to_browser_read, self._to_browser = os.pipe()
        self._from_browser, from_browser_write = os.pipe()
        width, height = window
        args = [
            executable,
            *CHROMIUM_FLAGS,
            f"--user-data-dir={self._profile.name}",
            f"--window-size={width},{height}",
            "about:blank",
        ]

        def attach_pipes() -> None:  # runs in the child: fds 3 and 4 become the DevTools pipe
            read_end = fcntl.fcntl(to_browser_read, fcntl.F_DUPFD, 10)
            write_end = fcntl.fcntl(from_browser_write, fcntl.F_DUPFD, 10)
            os.dup2(read_end, 3)
            os.dup2(write_end, 4)

        try:
            self._process = subprocess.Popen(
                args,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=self._stderr,
                pass_fds=(3, 4),
                preexec_fn=attach_pipes,
                start_new_session=True,
            )
        except OSError as error:
            raise BrowserError(f"cannot start '{executable}': {error}") from None
        finally:
            os.close(to_browser_read)
            os.close(from_browser_write)
        self._buffer = b""
        self._next_id = 0
        self._session = ""
        self._closed = False
        try:
            target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
            attached = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})
            self._session = attached["sessionId"]
            self.call("Page.enable")
            self.call(
                "Emulation.setDeviceMetricsOverride",
                {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
            )
        except BrowserError:
            self.close()
            raise

    def __enter__(self) -> HeadlessChromium:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _failure(self, what: str) -> BrowserError:
        self._stderr.seek(0)
        lines = self._stderr.read().decode("utf-8", "replace").strip().splitlines()
        detail = f" (chromium says: {lines[-1]})" if lines else ""
        return BrowserError(f"{what}{detail}")

    def _read_message(self, deadline: float) -> dict[str, Any]:
        while b"\0" not in self._buffer:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise self._failure(f"chromium did not answer within {self.timeout:g} s")
            ready, _, _ = select.select([self._from_browser], [], [], remaining)
            if not ready:
                continue
            chunk = os.read(self._from_browser, 1 << 20)
            if not chunk:
                raise self._failure("chromium exited")
            self._buffer += chunk
        raw, self._buffer = self._buffer.split(b"\0", 1)
        return dict(json.loads(raw))

    def call(self, method: str, params: dict[str, Any] | None = None) -> dict[str, Any]:
        """Send one DevTools command (to the page once attached) and return its result."""
        self._next_id += 1
        message: dict[str, Any] = {"id": self._next_id, "method": method, "params": params or {}}
        if self._session and not method.startswith(("Target.", "Browser.")):
            message["sessionId"] = self._session
        try:
            os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        except OSError:
            raise self._failure("chromium exited") from None
        deadline = time.monotonic() + self.timeout
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise BrowserError(f"chromium: {method} failed: {reply['error']}")
                return dict(reply["result"])

    def open(self, url: str) -> None:
        """Load ``url`` (``file://...`` or ``http://127.0.0.1:...``) in the page."""
        self.call("Page.navigate", {"url": url})

    def evaluate(self, expression: str) -> Any:
        """Value of a JavaScript expression in the page (promises are awaited)."""
        result = self.call(
            "Runtime.evaluate",
            {"expression": expression, "returnByValue": True, "awaitPromise": True},
        )
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            text = details.get("exception", {}).get("description", details.get("text"))
            raise BrowserError(f"javascript error: {text}")
        return result["result"].get("value")

    def wait_for(self, expression: str, timeout: float, poll: float = 0.1) -> Any:
        """Poll ``expression`` until it is truthy; return its value."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.evaluate(expression)
            if value:
                return value
            if time.monotonic() > deadline:
                raise BrowserError(f"page condition not met within {timeout:g} s: {expression}")
            time.sleep(poll)

    def screenshot(self, path: str | Path) -> Path:
        """Write the page as a PNG file (lossless; encoded for speed, not size)."""
        data = self.call("Page.captureScreenshot", {"format": "png", "optimizeForSpeed": True})[
            "data"
        ]
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(base64.b64decode(data))
        return path

    def close(self) -> None:
        """Stop the browser and remove its profile."""
        if self._closed:
            return
        self._closed = True
        if self._process.poll() is None:
            try:
                self.call("Browser.close")
                self._process.wait(timeout=10)
            except (BrowserError, subprocess.TimeoutExpired):
                self._process.kill()
                self._process.wait()
        for fd in (self._to_browser, self._from_browser):
            try:
                os.close(fd)
            except OSError:
                pass
        self._stderr.close()
        self._profile.cleanup()
