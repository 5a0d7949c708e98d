"""A scenario's optional tables: the light, the camera and the scene around the user.

Frozen dataclasses validated as :mod:`handsim.world.config` builds them; every field states its
unit and allowed range. :class:`~handsim.world.scenario.Scenario` holds one of each.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from handsim.errors import ScenarioError
from handsim.world.config import bounded, check_fields, one_of
from handsim.world.posture import POSTURES

#: A replayed palm direction's bounds [deg]: two turns either way.
ROLL_LIMIT_DEG = 720.0
#: ``motion.kind`` and ``other_motion.kind`` of a path given frame by frame (a twin of a real
#: clip), never drawn at random.
REPLAY = "replay"


def replay_path():
    """The ``path`` field of a motion table: the wrist [x, y] [px, 640x480] at every frame."""
    return field(default=None, metadata=bounded(-10**4, 10**4))


def replay_roll():
    """The ``roll_deg`` field: the palm's direction at every frame [deg]."""
    return field(default=None, metadata=bounded(-ROLL_LIMIT_DEG, ROLL_LIMIT_DEG))


def replay_curl():
    """The ``curl`` field: each finger's curl at every frame (0 straight, 1 a fist)."""
    return field(default=None, metadata=bounded(0.0, 1.0))


#: ``scene.other_hand``: the other hand left out, held still in view, or moving.
OTHER_HAND_MODES = ("off", "still", "moving")
#: ``other_motion.kind``: what the other hand does while raised (see :class:`OtherMotion`), or
#: "replay": its path given frame by frame.
OTHER_KINDS = ("cross", "meet", "face", "mixed", REPLAY)


@dataclass(frozen=True)
class Lighting:
    """Illumination over the clip. Gains are relative exposure; temperatures in kelvin."""

    gain: float = field(default=1.0, metadata=bounded(0.1, 2.0))
    gain_end: float | None = field(default=None, metadata=bounded(0.1, 2.0))
    change_span: tuple[float, float] = field(default=(0.3, 0.7),
                                            metadata=bounded(0.0, 1.0, ordered=True))
    drift: float = field(default=0.03, metadata=bounded(0.0, 0.3))  # slow auto-exposure wander
    # Mains beat, relative. Off by default: webcams' anti-flicker exposure holds real rooms
    # still (``handtrack fidelity``'s light_change; docs/tuning.md).
    flicker: float = field(default=0.0, metadata=bounded(0.0, 0.2))
    temperature_k: float = field(default=4800.0, metadata=bounded(2000, 10000))
    temperature_end_k: float | None = field(default=None, metadata=bounded(2000, 10000))
    azimuth_deg: float = field(default=120.0, metadata=bounded(-360, 360))  # 90: from above
    shading: float = field(default=0.35, metadata=bounded(0.0, 1.0))  # key-light contrast
    #: A fill light of another colour than the room's (its bounce light, a second lamp, a
    #: screen): its share of a lit surface's light, its colour temperature [K] and green-magenta
    #: tint (green times 1 - tint). It colours the shade of rounded surfaces, so skin changes
    #: colour with its shading (:func:`handsim.world.lighting.key_over_room`). By default a warm
    #: lamp's: real webcam skin is more saturated in its shade, saturation falling as
    #: brightness^-0.36 to ^-0.85 over a hand (median -0.59, six clips), which this gives
    #: (-0.54 over the quick suite; colourless shading: +0.22).
    fill: float = field(default=0.4, metadata=bounded(0.0, 0.8))
    fill_temperature_k: float = field(default=2700.0, metadata=bounded(2000, 10000))
    fill_tint: float = field(default=0.0, metadata=bounded(-0.5, 0.8))

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class CameraConfig:
    """The webcam: field of view, sensor noise, shutter and compression."""

    hfov_deg: float = field(default=60.0, metadata=bounded(40, 100))
    # Noise std at mid grey [DN] at gain 1 (darker and clipping pixels get less: see
    # handsim.render.sensor), matched to real webcam clips' flat mid-grey blocks as
    # ``handtrack fidelity`` reads them (docs/tuning.md).
    # With the sensor's chroma denoising (handsim.render.sensor.CHROMA_KEEP) 0.38 read 0.431 DN
    # against the real clips' pooled 0.351; 0.35 brings it back to the 0.395 it read before.
    noise_sigma: float = field(default=0.35, metadata=bounded(0.0, 20.0))
    exposure: float = field(default=0.5, metadata=bounded(0.0, 1.0))  # shutter / frame time
    #: Automatic exposure and white balance (:mod:`handsim.world.exposure`): the exposure
    #: above is the nominal one, lengthened to the frame time and then helped by up to
    #: ``max_gain`` of analogue gain as the light falls, with a lag of ``ae_time_s``.
    auto_exposure: bool = True
    ae_time_s: float = field(default=0.5, metadata=bounded(0.01, 10.0))
    max_gain: float = field(default=8.0, metadata=bounded(1.0, 64.0))
    jpeg_quality: int = field(default=0, metadata=bounded(0, 100))  # 0: no compression
    fps: float = field(default=30.0, metadata=bounded(5, 120))
    #: Radial lens distortion k1 over the half-diagonal (r' = r (1 + k1 r^2)): negative is a
    #: wide-angle webcam's barrel; 0 a pinhole. Below -0.14 the one-term model folds back
    #: before the frame's corners (at r = 1 / sqrt(-3 k1)), so the range stops there.
    distortion: float = field(default=0.0, metadata=bounded(-0.14, 0.4))

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class SceneConfig:
    """What surrounds the user, and where the user sits [m]."""

    background: str = "office"  # "office", "plain" (a bare wall) or "photo:<skimage name>"
    #: The wall's colour (sRGB under neutral light) in place of one of the office's paints.
    wall_rgb: tuple[int, int, int] | None = field(default=None, metadata=bounded(0, 255))
    second_person: bool = False
    #: The second person's walking speed across the room behind the user [m/s]; 0 stands still.
    second_person_speed_mps: float = field(default=0.0, metadata=bounded(0.0, 2.0))
    skin_object: str = field(default="none", metadata=one_of("none", "wood", "cardboard"))
    clutter: int = field(default=6, metadata=bounded(0, 20))
    distance_m: float = field(default=0.75, metadata=bounded(0.5, 1.2))  # camera to face
    hand_forward_m: float = field(default=0.10, metadata=bounded(0.0, 0.6))  # hand before face
    #: The hand's length in the picture [px] (wrist crease to middle fingertip, open), in place
    #: of the depth ``distance_m - hand_forward_m`` (and, over a plate, of the face-box rule).
    hand_length_px: float | None = field(default=None, metadata=bounded(20, 2000))
    #: Whether the user's head and torso are drawn (false: a room with only the arm and hand).
    face: bool = True
    hand: bool = True  # false: the scene without the arm and hand (a synthetic plate)
    #: A real clip (video or frame folder) in place of everything drawn but the arm and hand;
    #: see :mod:`handsim.io.plate`.
    plate: str | None = None
    plate_frames: tuple[int, int] | None = field(default=None,
                                                 metadata=bounded(0, 10**7, ordered=True))
    #: Where the face finder's box [x, y, w, h] and the target arm's shoulder [x, y] lie [px,
    #: in 640x480]: over a plate, in place of the faces found; in the drawn room, the user's
    #: head is drawn there at the size that makes the finder find that box.
    face_box: tuple[float, float, float, float] | None = field(default=None,
                                                               metadata=bounded(0, 10**4))
    shoulder: tuple[float, float] | None = field(default=None, metadata=bounded(-10**4, 10**4))
    plate_skin: bool = True  # the arm is the plate's person's: their skin and shirt
    plate_light_deg: float | None = field(default=None, metadata=bounded(-360, 360))
    #: The user's other hand (:mod:`handsim.world.other_hand`): not drawn ("off"), held still in
    #: view, or moving as ``[other_motion]`` says. With ``hand = false`` neither hand is drawn.
    other_hand: str = field(default="off", metadata=one_of(*OTHER_HAND_MODES))
    #: Which of the user's hands is the target the truth and the scores follow (the right one
    #: shows on the image's left); the other is the distractor.
    target: str = field(default="right", metadata=one_of("right", "left"))

    def __post_init__(self) -> None:
        check_fields(self)
        if self.face_box is not None and min(self.face_box[2:]) < 8:
            raise ScenarioError(f"'scene.face_box' is [x, y, w, h] with w and h of at least 8 "
                                f"px, got {list(self.face_box)}")


@dataclass(frozen=True)
class OtherMotion:
    """How the user's other hand moves when ``scene.other_hand = "moving"``.

    It rests below the frame (in the lap) and is raised into view for a share ``in_view`` of
    the clip. Raised, it rests before the chest and now and then: crosses over
    the target to its far side and back (``cross``); comes to the target, stays with it as it
    moves and parts (``meet``: a clasp, counting on fingers); or rises before the face beside
    the target (``face``); ``mixed`` draws one of these each time. ``gap_hw`` is how close the
    hands' centres come [hand widths] (0: one right over the other); ``front`` the chance that
    the other hand passes in front of the target rather than behind it.

    ``kind = "replay"`` (a twin of a real two-hand clip) gives its wrist, palm direction and
    curls frame by frame as ``motion.path``, ``roll_deg`` and ``curl`` give the target's; it
    is in front of the target all the clip if ``front`` is 0.5 or more, else behind it.
    """

    kind: str = field(default="mixed", metadata=one_of(*OTHER_KINDS))
    in_view: float = field(default=0.8, metadata=bounded(0.0, 1.0))
    gap_hw: float = field(default=0.3, metadata=bounded(0.0, 4.0))
    front: float = field(default=0.5, metadata=bounded(0.0, 1.0))
    posture: str = field(default="relaxed", metadata=one_of(*POSTURES))
    posture_change: bool = False
    #: Peak speed of its moves [m/s]; unset: the target's speed band.
    speed_mps: float | None = field(default=None, metadata=bounded(0.05, 4.0))
    #: Waits between its moves [s].
    pause_s: tuple[float, float] = field(default=(0.4, 1.5), metadata=bounded(0.0, 10,
                                                                               ordered=True))
    path: tuple[tuple[float, float], ...] | None = replay_path()
    roll_deg: tuple[float, ...] | None = replay_roll()
    curl: tuple[tuple[float, float, float, float, float], ...] | None = replay_curl()

    def __post_init__(self) -> None:
        check_fields(self)
        check_replay(self, "other_motion")


def check_replay(motion, table: str) -> None:
    """A motion table's replay keys (``motion`` or ``other_motion``): ``path`` goes with
    ``kind = "replay"`` and only with it; ``roll_deg`` and ``curl`` with it, one entry per
    entry of it."""
    if (motion.kind == REPLAY) != (motion.path is not None):
        raise ScenarioError(f"'{table}.path' (the wrist at every frame) goes with "
                            f"{table}.kind = \"replay\", and only with it")
    n = None if motion.path is None else len(motion.path)
    for key in ("roll_deg", "curl"):
        given = getattr(motion, key)
        if given is not None and len(given) != n:
            raise ScenarioError(f"'{table}.{key}' needs one entry per entry of {table}.path "
                                f"({n}), got {len(given)}" if n else
                                f"'{table}.{key}' goes with {table}.kind = \"replay\"")
