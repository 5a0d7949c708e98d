"""The simulator's factors as numbers: set in a scenario's ``[factors]`` table, swept by
``handtrack stress``, drawn by :func:`sample_scenario`.

Each factor writes one or two keys of the scenario's tables (the table below says which), so a
scenario with factors applied is an ordinary scenario and validates like one. ``sample`` is the
range :func:`sample_scenario` draws from: what a seated webcam user plausibly shows.

| factor | unit | range | writes |
|---|---|---|---|
| speed_mps | m/s | 0.05-4 | ``motion.speed_mps``: the peak speed of every move |
| light | gain | 0.1-2 | ``lighting.gain``: exposure (1 = nominal office light) |
| light_change | relative | -0.9-1 | ``lighting.gain_end`` = gain x (1 + change) |
| light_change_s | s | 0-60 | ``lighting.change_span``: the change's duration, mid-clip |
| temperature_k | K | 2000-10000 | ``lighting.temperature_k``: the light's colour |
| fill | share | 0-0.8 | ``lighting.fill``: a second light's share, colouring skin's shade |
| fill_temperature_k | K | 2000-10000 | ``lighting.fill_temperature_k``: that light's colour |
| fill_tint | 1 - green | -0.5-0.8 | ``lighting.fill_tint``: its tint (positive: purple) |
| noise | DN | 0-20 | ``camera.noise_sigma``: sensor noise at mid grey, gain 1 |
| face_crossing | share | 0-1 | ``motion.face_crossing``: 0 never over the face, 1 through it |
| clutter | objects | 0-20 | ``scene.clutter`` (rounded) |
| skin_tone | 0-1 | 0-1 | ``person.skin_rgb``: light (0) to dark (1) along the skin locus |
| sleeve_length | share | 0-1 | ``sleeve_length``: 0 short (mid upper arm), 1 long (to the wrist) |
| hand_forward_m | m | 0-0.6 | ``scene.hand_forward_m``: the hand before the face |
| lens_distortion | k1 | -0.14-0.4 | ``camera.distortion``: radial; negative: barrel |
| bystander_speed_mps | m/s | 0-2 | ``scene.second_person_speed_mps``: they walk |
| other_hand_gap_hw | hand widths | 0-4 | ``other_motion.gap_hw``: how close the other hand comes |
| other_hand_in_view | share | 0-1 | ``other_motion.in_view`` (0: no other hand) |

Either of the last two brings the other hand in, moving (``scene.other_hand = "moving"``).

The other hand's factors draw from their own stream in :func:`sample_scenario`, so the one-hand
factors of a random scenario are the same with or without them.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from handsim.errors import ScenarioError

#: Skin tone end points, sRGB: both, and every mix of them, lie on the skin locus (r 0.40-0.47,
#: g 0.30-0.32; :mod:`handsim.world.chromaticity`).
SKIN_LIGHT_RGB, SKIN_DARK_RGB = (236, 188, 160), (96, 62, 46)
#: Bounds of ``lighting.gain`` that a light change is kept within.
GAIN_RANGE = (0.1, 2.0)
DEFAULT_FPS = 30.0


def _table(data: dict, name: str) -> dict:
    table = data.setdefault(name, {})
    if not isinstance(table, dict):
        raise ScenarioError(f"'{name}' must be a table")
    return table


def _light_change(data: dict, v: float) -> None:
    lighting = _table(data, "lighting")
    gain = float(lighting.get("gain", 1.0))
    lighting["gain_end"] = float(np.clip(gain * (1 + v), *GAIN_RANGE))


def _light_change_s(data: dict, v: float) -> None:
    fps = float(_table(data, "camera").get("fps", DEFAULT_FPS))
    half = v * fps / max(float(data.get("frames", 2)), 1.0) / 2
    _table(data, "lighting")["change_span"] = [max(0.0, 0.5 - half), min(1.0, 0.5 + half)]


def _skin_tone(data: dict, v: float) -> None:
    person = data.get("person")
    if not isinstance(person, dict):
        raise ScenarioError("factor 'skin_tone' needs the person as a table")
    light, dark = np.array(SKIN_LIGHT_RGB, float), np.array(SKIN_DARK_RGB, float)
    person["skin_rgb"] = [int(round(c)) for c in light + (dark - light) * v]


def _other_in_view(data: dict, v: float) -> None:
    scene = _table(data, "scene")
    if scene.get("other_hand", "off") == "still":
        raise ScenarioError("factor 'other_hand_in_view' needs a moving other hand; "
                            "scene.other_hand is \"still\"")
    if v == 0:  # no other hand: its motion goes too
        scene["other_hand"] = "off"
        data.pop("other_motion", None)
        return
    if scene.get("other_hand", "off") == "off":
        scene["other_hand"] = "moving"
    _table(data, "other_motion")["in_view"] = float(v)


def _other_gap(data: dict, v: float) -> None:
    scene = _table(data, "scene")
    if scene.get("other_hand", "off") == "still":
        raise ScenarioError("factor 'other_hand_gap_hw' needs a moving other hand; "
                            "scene.other_hand is \"still\"")
    scene["other_hand"] = "moving"
    _table(data, "other_motion")["gap_hw"] = float(v)


def _key(table: str | None, key: str, cast: Callable = float) -> Callable[[dict, float], None]:
    def apply(data: dict, v: float) -> None:
        (data if table is None else _table(data, table))[key] = cast(v)
    return apply


@dataclass(frozen=True)
class Factor:
    name: str
    lo: float
    hi: float
    sample: tuple[float, float]
    apply: Callable[[dict, float], None]


FACTORS = {f.name: f for f in (
    Factor("speed_mps", 0.05, 4.0, (0.1, 2.0), _key("motion", "speed_mps")),
    Factor("light", 0.1, 2.0, (0.5, 1.5), _key("lighting", "gain")),
    Factor("light_change", -0.9, 1.0, (-0.4, 0.4), _light_change),
    Factor("light_change_s", 0.0, 60.0, (0.3, 4.0), _light_change_s),
    Factor("temperature_k", 2000.0, 10000.0, (3000.0, 6500.0), _key("lighting", "temperature_k")),
    Factor("fill", 0.0, 0.8, (0.2, 0.5), _key("lighting", "fill")),
    Factor("fill_temperature_k", 2000.0, 10000.0, (2500.0, 5000.0),
           _key("lighting", "fill_temperature_k")),
    Factor("fill_tint", -0.5, 0.8, (-0.1, 0.3), _key("lighting", "fill_tint")),
    Factor("noise", 0.0, 20.0, (1.0, 4.0), _key("camera", "noise_sigma")),
    Factor("face_crossing", 0.0, 1.0, (0.0, 1.0), _key("motion", "face_crossing")),
    Factor("clutter", 0.0, 20.0, (0.0, 12.0), _key("scene", "clutter", lambda v: int(round(v)))),
    Factor("skin_tone", 0.0, 1.0, (0.0, 1.0), _skin_tone),
    Factor("sleeve_length", 0.0, 1.0, (0.0, 1.0), _key(None, "sleeve_length")),
    Factor("hand_forward_m", 0.0, 0.6, (0.05, 0.4), _key("scene", "hand_forward_m")),
    Factor("lens_distortion", -0.14, 0.4, (-0.14, 0.0), _key("camera", "distortion")),
    Factor("bystander_speed_mps", 0.0, 2.0, (0.0, 1.2),
           _key("scene", "second_person_speed_mps")),
    Factor("other_hand_gap_hw", 0.0, 4.0, (0.0, 1.5), _other_gap),
    Factor("other_hand_in_view", 0.0, 1.0, (0.3, 1.0), _other_in_view),
)}
#: Applied in this order: light_change reads the gain that light sets; a share in view of 0
#: takes away the other hand the gap brings.
ORDER = tuple(FACTORS)
#: The other hand's factors, drawn apart from the rest (:func:`sample_factors`).
OTHER_HAND_FACTORS = ("other_hand_gap_hw", "other_hand_in_view")
#: Factors that shape the path, which a replayed motion (``motion.kind = "replay"``) gives.
PATH_FACTORS = ("speed_mps", "face_crossing")


def check(name: str, value: Any, where: str) -> float:
    """``value`` as a number inside factor ``name``'s range, or a one-line ScenarioError."""
    if name not in FACTORS:
        raise ScenarioError(f"{where}: unknown factor {name!r}; factors: {', '.join(FACTORS)}")
    f = FACTORS[name]
    ok = isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)
    if not ok or not f.lo <= float(value) <= f.hi:
        raise ScenarioError(f"{where}: factor '{name}' must be a number in [{f.lo:g}, "
                            f"{f.hi:g}], got {value!r}")
    return float(value)


def apply_factors(data: dict, factors: Mapping[str, Any], where: str) -> dict:
    """The scenario mapping ``data`` with ``factors`` written into its tables (in place)."""
    if not isinstance(factors, Mapping):
        raise ScenarioError(f"{where}: 'factors' must be a table of factor = number")
    values = {k: check(k, v, where) for k, v in factors.items()}
    motion = data.get("motion")
    replayed = isinstance(motion, dict) and motion.get("kind") == "replay"
    other = data.get("other_motion")
    other_replayed = isinstance(other, dict) and other.get("kind") == "replay"
    refused = (PATH_FACTORS if replayed else ()) + (OTHER_HAND_FACTORS if other_replayed else ())
    for name in refused:
        if name in values:
            raise ScenarioError(f"{where}: factor '{name}' cannot apply to a replayed motion "
                                "(its path is given frame by frame); vary another factor")
    for name in ORDER:
        if name in values:
            try:
                FACTORS[name].apply(data, values[name])
            except ScenarioError as exc:
                raise ScenarioError(f"{where}: {exc}") from None
    return data


def sample_factors(rng: np.random.Generator, fixed: Mapping[str, Any] | None = None,
                   where: str = "factors", names: tuple[str, ...] | None = None
                   ) -> dict[str, float]:
    """Factors ``names`` (default: all but the other hand's, in ORDER) drawn from their
    ``sample`` ranges, except those ``fixed``."""
    names = tuple(n for n in ORDER if n not in OTHER_HAND_FACTORS) if names is None else names
    fixed = {k: check(k, v, where) for k, v in (fixed or {}).items()}
    out = {}
    for name in names:
        drawn = float(rng.uniform(*FACTORS[name].sample))
        out[name] = fixed.get(name, drawn)  # drawn either way: fixing one keeps the others
    return out


def digest(data: Mapping) -> str:
    """A short stable name for a scenario mapping (the same mapping, the same name)."""
    text = json.dumps(data, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:10]
