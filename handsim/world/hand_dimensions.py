"""The hand's and arm's dimensions, measured: what the rig is built to.

The hand's geometry comes from ``handtrack anatomy`` (data in ``anatomy.toml``): medians over
open hands in real webcam clips and photos of many people, each source weighing the same.
Positions and lengths marked [P] are in palm lengths (wrist to middle-finger MCP), positions in
the palm frame (along the wrist->middle-MCP axis, across it toward the thumb); the others are in
hand lengths (wrist crease to middle fingertip).
"""

from __future__ import annotations

import numpy as np

#: Reference adult hand length (wrist crease to middle fingertip) [m] the ratios below refer to.
REF_HAND_M = 0.185
MIDDLE_LENGTH_P = 0.955  # middle finger, MCP to tip (measured 0.955 [0.899, 1.018])
#: Palm length as a share of hand length: the hand is the palm plus its straight middle finger.
PALM_LEN = 1.0 / (1.0 + MIDDLE_LENGTH_P)
#: MCP joints (index, middle, ring, little), measured: index (0.975, 0.262), ring (0.914,
#: -0.235), little (0.744, -0.445); the middle MCP is (1, 0) by definition.
KNUCKLES = np.array([[0.975, 0.262], [1.0, 0.0], [0.914, -0.235], [0.744, -0.445]])
#: Finger lengths MCP to tip [P], measured (index 0.877, ring 0.877, little 0.679), split into
#: phalanges by the measured middle-finger shares P1:P2:P3 = 0.461:0.297:0.242.
_FINGER_P = np.array([0.877, MIDDLE_LENGTH_P, 0.877, 0.679])
PHALANX_SHARES = np.array([0.461, 0.297, 0.242])
#: Segment lengths and widths below are in hand lengths (x PALM_LEN from palm lengths).
FINGER_LENS = np.outer(_FINGER_P, PHALANX_SHARES / PHALANX_SHARES.sum()) * PALM_LEN
#: Proximal-phalanx widths [P], measured across the images' fingers (0.224, 0.207, 0.208, 0.182).
FINGER_WIDTHS = np.array([0.224, 0.207, 0.208, 0.182]) * PALM_LEN
#: Thumb CMC (measured (0.179, 0.322) P) and its segments CMC-MCP, MCP-IP, IP-tip (measured
#: 0.400, 0.325, 0.268 P); its width from anthropometric tables (~22 mm on a 185 mm hand).
THUMB_BASE = np.array([0.179, 0.322])
THUMB_LENS = np.array([0.400, 0.325, 0.268]) * PALM_LEN
THUMB_WIDTH = 0.12
#: Thumb CMC->MCP direction at rest [deg] from the palm axis, negative toward the thumb: the
#: open posture (CMC +8 across the palm) then shows the measured 29.6 deg.
THUMB_REST_DEG = -37.6
UPPER_ARM, FOREARM = 0.86, 1.50  # projected, of a seated user whose elbow comes forward
FOREARM_WIDTHS = (0.32, 0.42)  # at the wrist, at the elbow
PALM_HALF_WIDTH = 0.45  # [P] the palm body's collision radius
#: Palm outline [P] from the wrist crease's ulnar end round the fingers' bases to its radial
#: end: the hypothenar edge, the knuckle line just above the MCPs (the fingers' webs lie on the
#: phalanges), the thumb web and the thenar bulge round the thumb's CMC.
PALM_OUTLINE = np.array([
    [0.0, -0.30], [0.18, -0.44], [0.45, -0.52], [0.66, -0.55], [0.78, -0.53], [0.86, -0.45],
    [0.95, -0.33], [1.0, -0.20], [1.05, -0.06], [1.06, 0.06], [1.04, 0.18], [1.0, 0.30],
    [0.93, 0.37], [0.80, 0.38], [0.62, 0.40], [0.44, 0.44], [0.26, 0.44], [0.10, 0.36],
    [0.0, 0.27],
])
#: The outline point at the index finger's radial corner, where the thumb's web starts.
INDEX_CORNER = 12
#: The hand's width as landmarks measure it, index MCP to little MCP [hand lengths] (the unit
#: "hand widths" of the two-hand plans and statistics).
KNUCKLE_SPAN = float(np.hypot(*(KNUCKLES[0] - KNUCKLES[3]))) * PALM_LEN
#: The hand's centre lies this fraction of the hand length from the wrist crease.
HAND_CENTRE_FROM_WRIST = 0.45
