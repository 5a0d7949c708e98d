"""The live view of ``track --augment`` in a real browser (where Chromium is installed)."""

from __future__ import annotations

import subprocess
import sys

import cv2
import numpy as np
import pytest
from helpers import wait_for as until
from helpers import write_plate
from live_view import BROWSER, browse, filled_page, free_port, status

#: Where the page shows the stream in a 700 px wide window (inside its 640x480 box, under the
#: heading and 6 px in from each edge).
STREAM = (slice(40, 508), slice(36, 664))


@pytest.mark.slow
@pytest.mark.skipif(BROWSER is None, reason="no Chromium to load the page in")
def test_the_augmented_view_shows_the_hand_and_its_verdict_in_a_browser(tmp_path):
    plate, _ = write_plate(tmp_path, frames=300)  # 9 s at 30 fps: time to look
    scenario = tmp_path / "s.toml"
    scenario.write_text('frames = 240\nseed = 1\nperson = "mei"\n')
    port = free_port()
    run = subprocess.Popen([sys.executable, "-m", "handsim.cli", "track", "--source",
                            str(plate), "--augment", str(scenario), "--out",
                            str(tmp_path / "t.csv"), "--view", "--port", str(port)],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    view = f"http://127.0.0.1:{port}"
    try:
        assert run.stdout.readline().startswith(f"live view: {view}")
        # calibration first (the plate's first second), then frames at the clip's own pace
        until(lambda: (s := status(view)) and s["on_true_hand"] is not None,
              "the tracker started on the hand")
        dom = filled_page(view + "/", "on_true_hand", "yes")
        assert '<tr id="truth" hidden' not in dom  # the truth row is shown on --augment runs
        assert 'id="state"' in dom and 'id="tracker"' in dom
        shot = tmp_path / "view.png"
        browse(view + "/", screenshot=shot)
        frame = cv2.imread(str(shot))[STREAM]
        assert np.mean(np.abs(frame.astype(int) - 0x22).sum(axis=2) > 30) > 0.9  # a picture
        green = (frame[..., 1] > 200) & (frame[..., 0] < 80) & (frame[..., 2] < 80)
        assert np.count_nonzero(green) > 100  # the truth outline and the "ON the hand" verdict
    finally:
        run.terminate()
        run.communicate(timeout=30)
