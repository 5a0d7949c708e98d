"""Scenarios: what one simulated webcam clip contains, as frozen dataclasses loaded from TOML.

A scenario file (``scenarios/<suite>/<name>.toml``) names a person from ``scenarios/people.toml``,
the sleeves, the motion, and optionally the lighting, camera and scene tables. Everything random
(the exact trajectory, posture times, texture, noise) is drawn from the environment's seeded
``np_random``, so one file and one seed give one clip, bit for bit. The paper's video type
(Table 1) is derived, not stated: speed bit, posture-change bit, sleeve bit.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from handsim.errors import ScenarioError
from handsim.world.chromaticity import SKIN_LOCUS_G, SKIN_LOCUS_R, chromaticity, in_skin_locus
from handsim.world.config import bounded, build, check_fields, one_of
from handsim.world.factors import apply_factors
from handsim.world.settings import (
    REPLAY,
    CameraConfig,
    Lighting,
    OtherMotion,
    SceneConfig,
    check_replay,
    replay_curl,
    replay_path,
    replay_roll,
)

#: Peak hand speed of each movement [m/s]. Slow: a hand drifting past the face in 1-3 s, the
#: paper's slow videos; quick: a sweeping wave or a fast point, as fast in hand widths a frame
#: as the fastest hands of real webcam clips (``handtrack fidelity``; docs/tuning.md).
SPEED_BANDS_MPS = {"slow": (0.10, 0.30), "quick": (0.50, 1.20)}
#: A continuous peak speed (``motion.speed_mps``) counts as Table 1's "quick" above this [m/s]:
#: midway between the bands, whose gap (0.3-0.5) no shipped scenario uses.
QUICK_ABOVE_MPS = 0.4
#: Moves of a continuous-speed scenario peak within this relative spread of ``speed_mps``.
SPEED_SPREAD = 0.1

POSTURES = ("open", "spread", "relaxed", "fist", "point", "pinch", "thumb_up")
MOTIONS = ("across_face", "around_face", "free")
SUITES = ("quick", "table1", "extra", "two_hands")
#: The largest seed (numpy's legacy seed range, which every seed here keeps to).
MAX_SEED = 2**31 - 1
PEOPLE_FILE = "people.toml"

RGB = tuple[int, int, int]


@dataclass(frozen=True)
class Person:
    """A simulated user: body sizes [m] and colours (sRGB under neutral light, before shading)."""

    name: str
    sex: str = field(default="female", metadata=one_of("female", "male"))
    skin_rgb: RGB = field(default=(200, 150, 125), metadata=bounded(0, 255))
    lip_rgb: RGB = field(default=(170, 95, 95), metadata=bounded(0, 255))
    hair_rgb: RGB = field(default=(35, 28, 25), metadata=bounded(0, 255))
    hair_style: str = field(default="short", metadata=one_of("short", "long", "bun"))
    eye_rgb: RGB = field(default=(60, 40, 30), metadata=bounded(0, 255))
    shirt_rgb: RGB = field(default=(60, 80, 120), metadata=bounded(0, 255))
    glasses: bool = False
    hand_length_m: float = field(default=0.185, metadata=bounded(0.14, 0.23))
    face_height_m: float = field(default=0.22, metadata=bounded(0.17, 0.27))

    def __post_init__(self) -> None:
        check_fields(self)
        if not in_skin_locus(np.asarray(self.skin_rgb)):
            r, g = chromaticity(np.asarray(self.skin_rgb))
            raise ScenarioError(
                f"person {self.name!r}: skin_rgb {list(self.skin_rgb)} is not a skin colour: its "
                f"chromaticity r={r:.3f}, g={g:.3f} lies outside the skin locus "
                f"(r {SKIN_LOCUS_R[0]}-{SKIN_LOCUS_R[1]}, g {SKIN_LOCUS_G[0]}-{SKIN_LOCUS_G[1]})"
            )


@dataclass(frozen=True)
class Motion:
    """How the hand moves: path shape, speed band, posture changes."""

    kind: str = field(default="across_face", metadata=one_of(*MOTIONS, REPLAY))
    speed: str = field(default="slow", metadata=one_of(*SPEED_BANDS_MPS))
    posture_change: bool = False
    posture: str = field(default="open", metadata=one_of(*POSTURES))  # held / first posture
    posture_interval_s: tuple[float, float] = field(default=(1.0, 3.0),
                                                    metadata=bounded(0.2, 30, ordered=True))
    pause_s: tuple[float, float] | None = field(default=None,
                                               metadata=bounded(0.0, 10, ordered=True))  # holds
    #: Peak speed [m/s] of every move (+/- SPEED_SPREAD), in place of the ``speed`` band.
    speed_mps: float | None = field(default=None, metadata=bounded(0.05, 4.0))
    #: How far the path goes over the face: 0 never, 1 the kind's own (across_face: straight
    #: through to the other side). See :func:`handsim.world.trajectory.waypoints`.
    face_crossing: float | None = field(default=None, metadata=bounded(0.0, 1.0))
    #: ``kind = "replay"``: the wrist [x, y] in the image [px, 640x480] at every frame; the arm
    #: follows it. Optional with it: the palm's direction (wrist to middle knuckle) [deg,
    #: counter-clockwise from the image's +x; 90 up] and each finger's curl (thumb, index,
    #: middle, ring, little; 0 straight, 1 curled into a fist) at every frame.
    path: tuple[tuple[float, float], ...] | None = replay_path()
    roll_deg: tuple[float, ...] | None = replay_roll()
    curl: tuple[tuple[float, float, float, float, float], ...] | None = replay_curl()

    def __post_init__(self) -> None:
        check_fields(self)
        check_replay(self, "motion")

    @property
    def speed_class(self) -> str:
        """``slow`` or ``quick``: the band, or where ``speed_mps`` lies (QUICK_ABOVE_MPS)."""
        if self.speed_mps is None:
            return self.speed
        return "quick" if self.speed_mps > QUICK_ABOVE_MPS else "slow"

    @property
    def speed_range_mps(self) -> tuple[float, float]:
        if self.speed_mps is None:
            return SPEED_BANDS_MPS[self.speed]
        return self.speed_mps * (1 - SPEED_SPREAD), self.speed_mps * (1 + SPEED_SPREAD)


@dataclass(frozen=True)
class Scenario:
    """One clip: its length, default seed, person, sleeves and the tables above."""

    name: str
    frames: int = field(metadata=bounded(2, 1_000_000))
    person: Person
    seed: int = field(default=0, metadata=bounded(0, MAX_SEED))
    sleeves: str = field(default="long", metadata=one_of("long", "short"))
    #: Where the sleeve ends, in place of ``sleeves``: 0 at mid upper arm (short), 1 at the
    #: wrist (long), between along the arm; Table 1 counts below 0.5 as short.
    sleeve_length: float | None = field(default=None, metadata=bounded(0.0, 1.0))
    motion: Motion = Motion()
    lighting: Lighting = Lighting()
    camera: CameraConfig = CameraConfig()
    scene: SceneConfig = SceneConfig()
    #: The other hand's motion (``scene.other_hand = "moving"``); unset: its defaults.
    other_motion: OtherMotion | None = None

    def __post_init__(self) -> None:
        check_fields(self)
        if self.other_motion is not None and self.scene.other_hand != "moving":
            raise ScenarioError(f"{self.name}: an [other_motion] table needs scene.other_hand = "
                                f"\"moving\", got {self.scene.other_hand!r}")
        for key, motion in (("motion", self.motion), ("other_motion", self.other_motion)):
            path = None if motion is None else motion.path
            if path is not None and len(path) < self.frames:
                raise ScenarioError(f"{self.name}: '{key}.path' has {len(path)} points, fewer "
                                    f"than the {self.frames} frames")
        bg = self.scene.background
        if bg not in ("office", "plain") and not bg.startswith("photo:"):
            raise ScenarioError(f"{self.name}: 'scene.background' must be 'office', 'plain' or "
                                f"'photo:<name>', got {bg!r}")

    @property
    def type(self) -> str:
        """The paper's Table 1 type id: speed (quick=1), posture change (1), sleeves (short=1)."""
        return "".join(
            str(int(b))
            for b in (
                self.motion.speed_class == "quick",
                self.motion.posture_change,
                self.sleeve_fraction < 0.5,
            )
        )

    @property
    def sleeve_fraction(self) -> float:
        """Where the sleeve ends: ``sleeve_length``, or 0 (short) / 1 (long)."""
        if self.sleeve_length is not None:
            return self.sleeve_length
        return 0.0 if self.sleeves == "short" else 1.0

    def with_frames(self, frames: int) -> Scenario:
        return replace(self, frames=frames)


def _scenario_root() -> Path:
    """The shipped ``scenarios/`` folder (package data ``handsim.scenarios``, or the checkout)."""
    spec = importlib.util.find_spec("handsim.scenarios")
    for location in spec.submodule_search_locations if spec else ():
        if Path(location, PEOPLE_FILE).is_file():
            return Path(location)
    return Path(__file__).resolve().parents[2] / "scenarios"


def _text(path: Path) -> str:
    try:
        return path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise ScenarioError(f"scenario file {str(path)!r} is not a text file (TOML must be "
                            "UTF-8)") from None
    except OSError as exc:
        raise ScenarioError(f"cannot read scenario file {str(path)!r}: {exc.strerror}") from None


def _read_toml(text: str, where: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{where}: not valid TOML ({exc})") from None


def _people_tables() -> dict[str, dict[str, Any]]:
    return _read_toml((_scenario_root() / PEOPLE_FILE).read_text(), PEOPLE_FILE)


def load_people() -> dict[str, Person]:
    """The simulated people of ``scenarios/people.toml``, by name."""
    return {name: build(Person, {"name": name, **table}, PEOPLE_FILE)
            for name, table in _people_tables().items()}


def scenario_names(suite: str | None = None) -> list[str]:
    """Names of the shipped scenarios (``suite/name``), optionally of one suite, sorted."""
    root = _scenario_root()
    names = []
    for s in SUITES if suite is None else (suite,):
        folder = root / s
        if folder.is_dir():
            names += [f"{s}/{p.name[:-5]}" for p in folder.iterdir() if p.name.endswith(".toml")]
    return sorted(names)


def parse_scenario(data: dict[str, Any], where: str, name: str) -> Scenario:
    """Validate a TOML mapping into a :class:`Scenario`; ``where`` names the source in errors.

    A ``[factors]`` table (:mod:`handsim.world.factors`) is written into the other tables first.
    """
    data = dict(data)
    data.setdefault("name", name)
    person = data.pop("person", None)
    if isinstance(person, str):
        people = _people_tables()
        if person not in people:
            raise ScenarioError(
                f"{where}: 'person' must be one of {', '.join(sorted(people))}; got {person!r}"
            )
        person = {"name": person, **people[person]}
    elif isinstance(person, dict):
        person = {"name": "inline", **person}
    else:
        raise ScenarioError(f"{where}: 'person' must be a name from {PEOPLE_FILE} or a table")
    factors = data.pop("factors", None)
    if factors is not None:
        data = apply_factors({**{k: dict(v) if isinstance(v, dict) else v
                                 for k, v in data.items()}, "person": person}, factors, where)
        person = data.pop("person")
    resolved = build(Person, person, where, "person.")
    return build(Scenario, data, where, person=resolved)


def scenario_to_dict(s: Scenario) -> dict[str, Any]:
    """``s`` as a plain mapping that :func:`parse_scenario` (or a TOML file) loads back to ``s``:
    tables for the nested parts, the person inline, unset (None) values left out."""
    def plain(obj: Any) -> Any:
        if dataclasses.is_dataclass(obj):
            return {f.name: plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                    if getattr(obj, f.name) is not None}
        if isinstance(obj, tuple | list):
            return [plain(v) for v in obj]
        return obj

    return plain(s)


def load_scenario(spec: str | Path | Scenario) -> Scenario:
    """A scenario from a shipped name (``quick/001``), a path to a TOML file, or as given."""
    if isinstance(spec, Scenario):
        return spec
    path = Path(spec)
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise ScenarioError(f"scenario file {str(path)!r} does not exist")
        return _plate_beside(parse_scenario(_read_toml(_text(path), str(path)), str(path),
                                            path.stem), path.parent)
    resource = _scenario_root() / f"{spec}.toml"
    if not resource.is_file():
        raise ScenarioError(
            f"unknown scenario {str(spec)!r}: give a shipped name such as quick/001, "
            "table1/011-3 or extra/low_light (`handtrack list`), or a path to a .toml file"
        )
    return parse_scenario(_read_toml(resource.read_text(), f"{spec}.toml"), f"{spec}.toml",
                          str(spec))


def _plate_beside(s: Scenario, folder: Path) -> Scenario:
    """``s`` with a relative ``scene.plate`` taken relative to its file's ``folder``."""
    if s.scene.plate is None or Path(s.scene.plate).is_absolute():
        return s
    return replace(s, scene=replace(s.scene, plate=str((folder / s.scene.plate).resolve())))
