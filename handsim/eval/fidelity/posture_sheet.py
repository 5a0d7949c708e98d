"""Every posture of the rig side by side: the hand as the simulator draws it, for a reader.

Each posture is held (no posture change) in a slow clip of the given scenario and its frame
where the hand is still and whole is cropped around the hand, labelled and placed in a row.
"""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np

from handsim.world.scenario import POSTURES, Scenario

TILE_PX = 220  # [px] side of each posture's tile
SETTLE_FRAMES = 20  # the hand starts still: the rig settles on the posture in 0.2-0.4 s
MARGIN = 0.25  # around the hand's box, as a share of its larger side


def posture_tiles(scenario: Scenario, seed: int) -> list[tuple[str, np.ndarray]]:
    """(posture, RGB tile) of every posture, the hand cropped from a still frame."""
    from handsim.env import HandTrackingEnv

    tiles = []
    for name in POSTURES:
        motion = dataclasses.replace(scenario.motion, posture=name, posture_change=False,
                                     speed="slow")
        env = HandTrackingEnv(dataclasses.replace(scenario, motion=motion,
                                                  frames=SETTLE_FRAMES + 1))
        obs, info = env.reset(seed=seed)
        for _ in range(SETTLE_FRAMES):
            obs, _, _, _, info = env.step(np.asarray(info["hand_centroid"], np.float32))
        tiles.append((name, _crop(obs, info["hand_bbox"])))
    return tiles


def _crop(frame: np.ndarray, box) -> np.ndarray:
    x, y, w, h = (int(v) for v in box)
    side = int(max(w, h) * (1 + 2 * MARGIN))
    cx, cy = x + w // 2, y + h // 2
    pad = np.pad(frame, ((side, side), (side, side), (0, 0)), mode="edge")
    crop = pad[cy + side - side // 2: cy + side + side // 2,
               cx + side - side // 2: cx + side + side // 2]
    return cv2.resize(crop, (TILE_PX, TILE_PX), interpolation=cv2.INTER_AREA)


def sheet(tiles: list[tuple[str, np.ndarray]]) -> np.ndarray:
    """One labelled row of tiles (RGB)."""
    out = []
    for name, tile in tiles:
        t = tile.copy()
        cv2.putText(t, name, (8, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.65, (255, 255, 0), 2,
                    cv2.LINE_AA)
        out.append(t)
    return np.hstack(out)
