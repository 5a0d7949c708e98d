"""Running ``handtrack track`` live from a test: a free port, the status it serves, and
headless Chromium to look at its page."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import urllib.request
from pathlib import Path

from helpers import wait_for

BROWSER = next((b for b in ("chromium", "chromium-browser", "google-chrome")
                if shutil.which(b)), None)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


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
    return wait_for(lambda: (dom := browse(url, dom=True)) and f'id="{field}">{value}<' in dom
                    and dom, f"showing {field} {value}", timeout=60)
