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
from handsim.world.hand_dimensions import FOREARM, HAND_CENTRE_FROM_WRIST, UPPER_ARM
from handsim.world.hand_drive import HandDrive
from handsim.world.lighting import LightingTimeline
from handsim.world.mirror import mirror_angles, mirror_points, mirrored_layout
from handsim.world.other_hand import other_hand_drive, own_stream
from handsim.world.plate_track import HAND_PER_FACE_BOX, PlateTrack, plate_index, seated_shoulder
from handsim.world.reach import unit, within_reach
from handsim.world.rig import FINGER_HZ, HandPose, Rig
from handsim.world.scenario import REPLAY, Scenario

#: Physics sub-steps per frame (240 Hz at 30 fps keeps the finger springs stable).
SUBSTEPS = 8
#: Where the user's face sits in the image at rest: fraction of width (jittered) and height.
FACE_X_FRACTION, FACE_X_JITTER_PX = 0.52, 30.0
FACE_Y_FRACTION, FACE_Y_JITTER_PX = 0.30, 12.0
#: The face finder's box (:mod:`tracker.face`) on a drawn head: its height over the
#: drawn face's height, and its centre's drop below the face centre in face heights (median of
#: 20 drawn heads, 7 scenarios x 3 seeds: 0.82 +/- 0.06 and 0.05 +/- 0.03).
FINDER_BOX_PER_FACE, FINDER_BOX_DROP = 0.82, 0.05
#: A replayed other hand is in front of the target all the clip from this ``front`` share on.
FRONT_FROM = 0.5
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
        mirror = scenario.scene.target == "left"  # the target is the left hand
        axis = float(self.layout.face_hand_m[0])  # a left arm is a right one mirrored here
        if mirror and scenario.scene.shoulder is not None:  # given for the target's (left) arm
            self.layout = mirrored_layout(self.layout, axis)  # the rig's frame: a right arm's
        base = self.layout  # the other arm's, before a replay seats this one
        if motion.kind == REPLAY:
            wrist, roll = self._replayed(motion, n, rng, axis if mirror else None)
            self.layout = self._seated(self.layout, wrist, roll, (near, far))
        else:
            face = self._face_path(n)  # the paths go about the face, seen in the mirror
            centre = (mirror_points(face, axis) if mirror else face) + trajectory.hand_path(
                motion, n, dt, rng)
            roll = trajectory.hand_roll(n, dt, rng)
            wrist = centre - HAND_CENTRE_FROM_WRIST * L * unit(roll)
        wrist_targets = within_reach(wrist, self.layout.pivot_hand_m, near, far)
        postures = (replay.posture_names(motion.curl) if motion.curl is not None else
                    trajectory.posture_schedule(motion, scenario.frames, self.fps, rng))
        self.sway = trajectory.head_sway(scenario.frames, self.fps, rng)
        self.lighting = LightingTimeline(scenario.lighting, scenario.frames, self.fps, rng)
        self.exposure, self.analog_gain, brightness = auto_exposure(
            self.lighting.gain, self.fps, scenario.camera)
        self._picture = brightness[:, None] * white_balance(self.lighting.temperature_k,
                                                            self.fps, scenario.camera)
        rig = Rig(L, self.layout.pivot_hand_m, wrist_targets[0], float(roll[0]), self.fps,
                  SUBSTEPS, FINGER_HZ if motion.curl is None else replay.CURL_HZ)
        self.drive = HandDrive(rig, wrist_targets, roll, postures, motion.curl,
                               axis if mirror else None)
        self.arm_layout = mirrored_layout(self.layout, axis) if mirror else self.layout
        self.other = None  # the other hand's drive, and where its arm is drawn from
        if scenario.scene.other_hand != "off":
            self.other, self.other_layout, self._front = self._other_hand(
                base, (near, far), axis, not mirror, own_stream(rng))
        self.frame = 0

    @property
    def rig(self) -> Rig:
        return self.drive.rig

    @property
    def postures(self) -> list[tuple[int, str]]:
        return self.drive.postures

    @property
    def posture(self) -> str:
        return self.drive.posture

    @property
    def pose(self) -> HandPose:
        return self.drive.pose

    @property
    def other_in_front(self) -> bool:
        """Whether the other hand is drawn in front of the target in this frame."""
        return bool(self._front[min(self.frame, self.last_frame) * SUBSTEPS + SUBSTEPS - 1])

    @property
    def last_frame(self) -> int:
        return self.scenario.frames - 1

    def advance(self) -> None:
        """Move the world on by one frame."""
        self.frame += 1
        self.drive.advance(SUBSTEPS)
        if self.other is not None:
            self.other.advance(SUBSTEPS)

    def _other_hand(self, base: Layout, reach: tuple[float, float], axis: float, mirrored: bool,
                    rng: np.random.Generator) -> tuple[HandDrive, Layout, np.ndarray]:
        """The other hand, planned about the target's centre (:mod:`~.other_hand`), or
        replayed."""
        L, n = self.scenario.person.hand_length_m, len(self.drive.wrist_targets)
        motion = self.scenario.other_motion
        if motion is not None and motion.kind == REPLAY:
            return self._other_replay(motion, base, reach, axis, mirrored, rng)
        wrist, roll = self.drive.wrist_targets, self.drive.roll
        if self.drive.axis is not None:
            wrist, roll = mirror_points(wrist, axis), mirror_angles(roll)
        lap_y = self.camera.unproject(np.array([0.0, self.camera.height]),
                                      self.layout.hand_depth_m)[1]
        return other_hand_drive(self.scenario, wrist + HAND_CENTRE_FROM_WRIST * L * unit(roll),
                                self._face_path(n), lap_y, base, reach, axis, mirrored,
                                self.fps, SUBSTEPS, rng)

    def _replayed(self, motion, n: int, rng: np.random.Generator, axis: float | None
                  ) -> tuple[np.ndarray, np.ndarray]:
        """A replayed path's (n, 2) wrist [m] and (n,) palm angles in the rig's frame (a right
        arm's: reflected about ``axis`` for a left hand). The path is where the lens shows the
        wrist."""
        wrist, roll = replay.wrist_and_roll(motion, n, SUBSTEPS, 1.0 / (self.fps * SUBSTEPS), rng)
        k1 = self.scenario.camera.distortion
        if k1:
            wrist = undistort(wrist, k1, self.camera.width, self.camera.height)
        wrist = self.camera.unproject(wrist, self.layout.hand_depth_m)
        if axis is not None:
            wrist, roll = mirror_points(wrist, axis), mirror_angles(roll)
        return wrist, roll

    def _seated(self, layout: Layout, wrist: np.ndarray, roll: np.ndarray,
                reach: tuple[float, float]) -> Layout:
        """``layout`` with the arm seated where it reaches a replayed path with the wrist within
        its limit (unless ``scene.shoulder`` places it)."""
        if self.scenario.scene.shoulder is not None:
            return layout
        L = self.scenario.person.hand_length_m
        return _moved_arm(layout, replay.reaching_pivot(wrist, layout.pivot_hand_m, *reach, roll,
                                                        (UPPER_ARM * L, FOREARM * L)))

    def _other_replay(self, motion, base: Layout, reach: tuple[float, float], axis: float,
                      mirrored: bool, rng: np.random.Generator
                      ) -> tuple[HandDrive, Layout, np.ndarray]:
        """The other hand replayed as the target is (``other_motion.kind = "replay"``), in
        front of the target or behind it throughout (``other_motion.front``)."""
        L, n = self.scenario.person.hand_length_m, len(self.drive.wrist_targets)
        wrist, roll = self._replayed(motion, n, rng, axis if mirrored else None)
        layout = self._seated(base, wrist, roll, reach)
        wrist = within_reach(wrist, layout.pivot_hand_m, *reach)
        postures = replay.posture_names(motion.curl) if motion.curl is not None else \
            [(0, motion.posture)]
        rig = Rig(L, layout.pivot_hand_m, wrist[0], float(roll[0]), self.fps, SUBSTEPS,
                  FINGER_HZ if motion.curl is None else replay.CURL_HZ)
        drive = HandDrive(rig, wrist, roll, postures, motion.curl, axis if mirrored else None)
        return (drive, mirrored_layout(layout, axis) if mirrored else layout,
                np.full(n, motion.front >= FRONT_FROM))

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

    def image_velocity(self, drive: HandDrive | None = None) -> np.ndarray:
        """(2,) image velocity [px/frame] of a hand (default the target) over the last frame,
        for its motion blur."""
        v = (self.drive if drive is None else drive).velocity() / self.fps
        return np.array([v[0], -v[1]]) * self.layout.hand_scale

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
