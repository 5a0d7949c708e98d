"""The live view of ``track --augment`` in a real browser (where Chromium is installed)."""

from __future__ import annotations

import shutil
import socket
import subprocess
import sys
import time

import cv2
import numpy as np
import pytest

from tests.conftest import write_plate

BROWSER = next((b for b in ("chromium", "chromium-browser", "google-chrome")
                if shutil.which(b)), None)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.skipif(BROWSER is None, reason="no Chromium to load the page in")
def test_the_augmented_view_shows_the_hand_and_its_verdict_in_a_browser(tmp_path):
    plate, _ = write_plate(tmp_path, frames=150)
    scenario = tmp_path / "s.toml"
    scenario.write_text('frames = 120\nseed = 1\nperson = "mei"\n')
    port = _free_port()
    run = subprocess.Popen([sys.executable, "-m", "handsim.cli", "track", "--source",
                            str(plate), "--augment", str(scenario), "--out",
                            str(tmp_path / "t.csv"), "--view", "--port", str(port)],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert run.stdout.readline().startswith(f"live view: http://127.0.0.1:{port}")
        shot = tmp_path / "view.png"
        for _ in range(8):  # calibration first, then frames at the clip's own pace: on a busy
            time.sleep(1.5)  # machine the first frame can take several seconds to arrive
            subprocess.run([BROWSER, "--headless", "--no-sandbox", "--disable-gpu",
                            "--hide-scrollbars", "--window-size=700,600", "--timeout=3000",
                            f"--screenshot={shot}", f"http://127.0.0.1:{port}/"],
                           capture_output=True, timeout=60)
            img = cv2.imread(str(shot))
            assert img is not None
            frame = img[60:540, 30:670]  # the stream, under the page's heading
            if np.mean(np.abs(frame.astype(int) - 0x22).sum(axis=2) > 30) > 0.9:
                break
        assert np.mean(np.abs(frame.astype(int) - 0x22).sum(axis=2) > 30) > 0.9
        green = (frame[..., 1] > 200) & (frame[..., 0] < 80) & (frame[..., 2] < 80)
        assert np.count_nonzero(green) > 100  # the truth outline and the "ON the hand" verdict
    finally:
        run.terminate()
        run.communicate(timeout=30)
