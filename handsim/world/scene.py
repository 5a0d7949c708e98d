"""The scene's state over time: where the user sits, the arm rig, the paths, the head's sway.

:class:`Scene` owns the pymunk rig and the per-clip plans drawn from the episode's ``rng``;
:meth:`Scene.advance` moves everything one frame. It knows nothing of pixels except through
the one :class:`~handsim.world.camera.Camera`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from handsim.world import replay, trajectory
from handsim.world.body import RIGHT_ARM_PIVOT_M, RIGHT_SHOULDER_M
from handsim.world.camera import Camera, undistort
from handsim.world.exposure import auto_exposure, white_balance
from handsim.world.hand_dimensions import FOREARM, UPPER_ARM
from handsim.world.lighting import LightingTimeline
from handsim.world.plate_track import HAND_PER_FACE_BOX, PlateTrack, plate_index, seated_shoulder
from handsim.world.posture import POSTURES, curl_vector
from handsim.world.rig import FINGER_HZ, HandPose, Rig
from handsim.world.scenario import REPLAY, Scenario

#: Physics sub-steps per frame (240 Hz at 30 fps keeps the finger springs stable).
SUBSTEPS = 8
#: The hand's centre lies this fraction of the hand length from the wrist crease.
HAND_CENTRE_FROM_WRIST = 0.45
#: Where the user's face sits in the image at rest: fraction of width (jittered) and height.
FACE_X_FRACTION, FACE_X_JITTER_PX = 0.52, 30.0
FACE_Y_FRACTION, FACE_Y_JITTER_PX = 0.30, 12.0
#: The face finder's box (:mod:`handsim.io.face_finder`) on a drawn head: its height over the
#: drawn face's height, and its centre's drop below the face centre in face heights (median of
#: 20 drawn heads, 7 scenarios x 3 seeds: 0.82 +/- 0.06 and 0.05 +/- 0.03).
FINDER_BOX_PER_FACE, FINDER_BOX_DROP = 0.82, 0.05
#: The wrist target stays inside this fraction of the arm's reach.
REACH_FRACTION = 0.97
MIN_REACH_FACTOR = 1.15  # and at least this much beyond the folded arm's |forearm - upper arm|


@dataclass(frozen=True)
class Layout:
    """Where things are: the face in the image, and the scales of the two depth planes."""

    face_px: tuple[float, float]  # face centre at rest [px]
    body_depth_m: float
    hand_depth_m: float
    body_scale: float  # [px/m] at the face
    hand_scale: float  # [px/m] at the hand
    face_hand_m: np.ndarray  # face centre expressed in the hand plane [m]
    shoulder_hand_m: np.ndarray  # right shoulder in the hand plane [m] (where the sleeve starts)
    pivot_hand_m: np.ndarray  # the arm chain's pivot in the hand plane [m]


def make_layout(scenario: Scenario, camera: Camera, rng: np.random.Generator,
                plate: PlateTrack | None = None) -> Layout:
    """Where the face sits and how big things are: drawn at rest with some jitter, or, over a
    plate, where the plate's face is, with the depths that make the hand as long as the face's
    box is high (:data:`~handsim.world.plate_track.HAND_PER_FACE_BOX`). Places given in the
    picture (a plate's face, ``scene.face_box``, ``scene.shoulder``) are where the lens
    (``camera.distortion``) shows them: the layout holds the pinhole's."""
    sc = scenario.scene
    k1 = scenario.camera.distortion
    d_body = sc.distance_m
    d_hand = d_body - sc.hand_forward_m
    face = (camera.width * FACE_X_FRACTION + rng.uniform(-1, 1) * FACE_X_JITTER_PX,
            camera.height * FACE_Y_FRACTION + rng.uniform(-1, 1) * FACE_Y_JITTER_PX)
    hand_px = sc.hand_length_px
    if plate is not None:
        hand_px = hand_px or HAND_PER_FACE_BOX * plate.face_height_px
        face = tuple(np.median(plate.centres(scenario.frames, scenario.camera.fps), axis=0))
    elif sc.face_box is not None:  # the drawn head where a finder would find this box
        x, y, w, h = sc.face_box
        face_h = h / FINDER_BOX_PER_FACE
        face = (x + w / 2, y + h / 2 - FINDER_BOX_DROP * face_h)
        d_body = camera.focal_px * scenario.person.face_height_m / face_h
        d_hand = d_body - sc.hand_forward_m
    if k1 and (plate is not None or sc.face_box is not None):
        face = tuple(undistort(np.array(face, float), k1, camera.width, camera.height))
    if hand_px is not None:
        d_hand = camera.focal_px * scenario.person.hand_length_m / hand_px
        if plate is not None or sc.face_box is None:
            d_body = d_hand + sc.hand_forward_m
    s_body = camera.scale(d_body)
    shoulder_px = np.array(face) + np.array(RIGHT_SHOULDER_M) * s_body
    pivot_px = np.array(face) + np.array(RIGHT_ARM_PIVOT_M) * s_body
    if plate is not None or sc.shoulder is not None:
        given = sc.shoulder
        if k1 and given is not None:
            given = undistort(np.array(given, float), k1, camera.width, camera.height)
        shoulder_px, pivot_px = _plate_arm(given, face, s_body, camera.height)
    return Layout(face, d_body, d_hand, s_body, camera.scale(d_hand),
                  camera.unproject(np.array(face), d_hand),
                  camera.unproject(shoulder_px, d_hand), camera.unproject(pivot_px, d_hand))


def _plate_arm(given, face, s_body: float, height: int) -> tuple[np.ndarray, np.ndarray]:
    """(shoulder, pivot) [px] of the arm over a plate: from a ``given`` shoulder, the pivot the
    body model's distance below it; else both below the face, at or under the bottom edge."""
    if given is not None:
        shoulder = np.array(given, float)
        return shoulder, shoulder + np.subtract(RIGHT_ARM_PIVOT_M, RIGHT_SHOULDER_M) * s_body
    return (seated_shoulder(face, RIGHT_SHOULDER_M, s_body, height),
            seated_shoulder(face, RIGHT_ARM_PIVOT_M, s_body, height))


class Scene:
    """One clip's world: call :meth:`advance` once per frame after the first."""

    def __init__(self, scenario: Scenario, rng: np.random.Generator,
                 plate: PlateTrack | None = None) -> None:
        self.scenario = scenario
        self.plate = plate
        self.camera = Camera(hfov_deg=scenario.camera.hfov_deg)
        self.fps = scenario.camera.fps
        self.layout = make_layout(scenario, self.camera, rng, plate)
        n = (scenario.frames + 1) * SUBSTEPS
        dt = 1.0 / (self.fps * SUBSTEPS)
        L = scenario.person.hand_length_m
        motion = scenario.motion
        near = MIN_REACH_FACTOR * abs(FOREARM - UPPER_ARM) * L
        far = REACH_FRACTION * (UPPER_ARM + FOREARM) * L
        if motion.kind == REPLAY:
            wrist, self.roll = replay.wrist_and_roll(motion, n, SUBSTEPS, dt, rng)
            k1 = scenario.camera.distortion  # the path is where the lens shows the wrist
            if k1:
                wrist = undistort(wrist, k1, self.camera.width, self.camera.height)
            wrist = self.camera.unproject(wrist, self.layout.hand_depth_m)
            if scenario.scene.shoulder is None:  # seat the arm where it reaches the path
                self.layout = _moved_arm(self.layout, replay.reaching_pivot(
                    wrist, self.layout.pivot_hand_m, near, far, self.roll,
                    (UPPER_ARM * L, FOREARM * L)))
        else:
            centre = self._face_path(n) + trajectory.hand_path(motion, n, dt, rng)
            self.roll = trajectory.hand_roll(n, dt, rng)
            wrist = centre - HAND_CENTRE_FROM_WRIST * L * np.stack([np.cos(self.roll),
                                                                    np.sin(self.roll)], 1)
        self.wrist_targets = _within_reach(wrist, self.layout.pivot_hand_m, near, far)
        self.postures = (replay.posture_names(motion.curl) if motion.curl is not None else
                         trajectory.posture_schedule(motion, scenario.frames, self.fps, rng))
        self.sway = trajectory.head_sway(scenario.frames, self.fps, rng)
        self.lighting = LightingTimeline(scenario.lighting, scenario.frames, self.fps, rng)
        self.exposure, self.analog_gain, brightness = auto_exposure(
            self.lighting.gain, self.fps, scenario.camera)
        self._picture = brightness[:, None] * white_balance(self.lighting.temperature_k,
                                                            self.fps, scenario.camera)
        self.rig = Rig(L, self.layout.pivot_hand_m, self.wrist_targets[0], float(self.roll[0]),
                       self.fps, SUBSTEPS, FINGER_HZ if motion.curl is None else replay.CURL_HZ)
        self.rig.set_posture_now(self._posture_targets(0))
        self.frame = 0
        self.posture = self.postures[0][1]
        self._next_posture = 1
        self.pose: HandPose = self.rig.pose()

    @property
    def last_frame(self) -> int:
        return self.scenario.frames - 1

    def advance(self) -> None:
        """Move the world on by one frame."""
        self.frame += 1
        if self.scenario.motion.curl is not None:
            self.posture = self.postures[self.frame][1]
            self.rig.set_posture(self._posture_targets(self.frame))
        elif (self._next_posture < len(self.postures)
                and self.postures[self._next_posture][0] <= self.frame):
            self.posture = self.postures[self._next_posture][1]
            self.rig.set_posture(POSTURES[self.posture].vector())
            self._next_posture += 1
        sl = slice(self.frame * SUBSTEPS, (self.frame + 1) * SUBSTEPS)
        self.rig.step(self.wrist_targets[sl], self.roll[sl])
        self.pose = self.rig.pose()

    def _posture_targets(self, frame: int) -> np.ndarray:
        """The rig's joint targets at ``frame``: a replay's fitted curls, or the posture's."""
        curl = self.scenario.motion.curl
        if curl is not None:
            return curl_vector(curl[min(frame, len(curl) - 1)])
        return POSTURES[self.postures[0][1]].vector()

    def _face_path(self, n: int) -> np.ndarray:
        """The face centre in the hand plane [m] at each of ``n`` sub-steps: at rest, or where
        the plate's face is (so the motions follow a real face that moves)."""
        if self.plate is None:
            return self.layout.face_hand_m
        frames = n // SUBSTEPS + 1
        px = self.plate.centres(frames, self.fps)
        k1 = self.scenario.camera.distortion
        if k1:  # the plate's faces are where the lens shows them
            px = undistort(px, k1, self.camera.width, self.camera.height)
        t = np.arange(n) / SUBSTEPS
        track = np.stack([np.interp(t, np.arange(frames), px[:, c]) for c in range(2)], 1)
        return self.camera.unproject(track, self.layout.hand_depth_m)

    def plate_frame(self) -> int:
        """The plate frame shown now (0 without a plate)."""
        if self.plate is None:
            return 0
        return plate_index(self.frame, self.fps, self.plate.fps, self.plate.count)

    def picture_gains(self) -> np.ndarray:
        """(3,) RGB multipliers that take this frame from neutral light to the picture: the
        room's light as the camera's exposure, gain and white balance make it."""
        return self._picture[min(self.frame, self.last_frame)]

    def camera_state(self) -> tuple[float, float]:
        """(exposure [share of the frame time], analogue gain) of the camera in this frame."""
        k = min(self.frame, self.last_frame)
        return float(self.exposure[k]), float(self.analog_gain[k])

    def head_offset_px(self) -> tuple[int, int]:
        """Integer head displacement from rest [px] in this frame (0 over a plate: its own)."""
        if self.plate is not None:
            return 0, 0
        dx, dy = self.sway[min(self.frame, len(self.sway) - 1)] * self.layout.body_scale
        return int(round(dx)), int(round(-dy))

    def light_direction(self) -> np.ndarray:
        """Unit vector in image coordinates (y down) pointing toward the key light."""
        az = math.radians(self.scenario.lighting.azimuth_deg if self.plate is None
                          else self.plate.light_deg)
        return np.array([math.cos(az), -math.sin(az)])


def _moved_arm(layout: Layout, pivot: np.ndarray) -> Layout:
    """``layout`` with the arm's pivot at ``pivot`` [m] and its shoulder moved with it."""
    return dataclasses.replace(layout, pivot_hand_m=pivot,
                               shoulder_hand_m=layout.shoulder_hand_m + pivot - layout.pivot_hand_m)


def _within_reach(points: np.ndarray, pivot: np.ndarray, near: float, far: float) -> np.ndarray:
    """Points moved radially into the annulus near <= |p - pivot| <= far a two-link arm reaches."""
    d = points - pivot
    r = np.maximum(np.hypot(d[:, 0], d[:, 1])[:, None], 1e-9)
    return pivot + d * (np.clip(r, near, far) / r)
