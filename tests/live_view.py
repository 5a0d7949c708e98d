"""Running ``handtrack track`` live from a test: a free port, waiting for a condition, the
status it serves, and headless Chromium to look at its page."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import threading
import time
import urllib.request
from collections.abc import Callable
from pathlib import Path

BROWSER = next((b for b in ("chromium", "chromium-browser", "google-chrome")
                if shutil.which(b)), None)
#: [s] between two checks of a condition; the bound on the whole wait is generous instead.
POLL_S = 0.05
#: [s] how long a condition may take on a busy 2-core machine before the test fails.
BOUND_S = 120.0


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def until(condition: Callable[[], object], what: str, bound_s: float = BOUND_S):
    """Check ``condition`` until it is true (returning its value); fail after ``bound_s``."""
    pause = threading.Event()
    deadline = time.monotonic() + bound_s
    while True:
        value = condition()
        if value:
            return value
        assert time.monotonic() < deadline, f"still not {what} after {bound_s:g} s"
        pause.wait(POLL_S)


def status(url: str) -> dict | None:
    """The run's ``/status.json``, or None while it does not answer."""
    try:
        with urllib.request.urlopen(url + "/status.json", timeout=5) as r:
            return json.loads(r.read())
    except OSError:
        return None


#: [ms] of the page's own time Chromium lets its scripts run before the DOM or screenshot is
#: taken (virtual time: several polls of the status, however busy the machine).
SCRIPT_TIME_MS = 2000


def browse(url: str, *, dom: bool = False, screenshot: Path | None = None) -> str:
    """Load ``url`` in headless Chromium: its DOM after the scripts ran, or a screenshot."""
    what = ["--dump-dom"] if dom else [f"--screenshot={screenshot}"]
    done = subprocess.run([BROWSER, "--headless", "--no-sandbox", "--disable-gpu",
                           "--hide-scrollbars", "--window-size=700,720",
                           f"--virtual-time-budget={SCRIPT_TIME_MS}", *what, url],
                          capture_output=True, text=True, timeout=120)
    return done.stdout


def filled_page(url: str, field: str, value: str) -> str:
    """The page's DOM once its script has filled cell ``field`` with ``value``."""
    return until(lambda: (dom := browse(url, dom=True)) and f'id="{field}">{value}<' in dom
                 and dom, f"showing {field} {value}", bound_s=60)
