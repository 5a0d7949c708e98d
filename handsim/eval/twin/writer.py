"""A twin's scenario as a TOML file: rounded to what the measurements resolve, written by
``tomli_w``, the per-frame arrays one frame a line so a 300-frame twin stays a short, readable
file, checked to load back to the very same mapping, and renamed into place when complete.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from handsim.eval.formats import outputs

#: Decimals kept per key: the wrist path to 0.1 px, the palm direction to 0.1 deg, the curls
#: to 0.01 (a landmark's own scatter is about a pixel, a degree, a few hundredths of a curl).
DECIMALS = {"path": 1, "roll_deg": 1, "curl": 2, "face_box": 1, "hand_length_px": 1,
            "shoulder": 1}
#: Any other float keeps this many significant digits.
SIGNIFICANT = 6
#: The motion's per-frame arrays: written one frame a line.
PER_FRAME = ("path", "roll_deg", "curl")


def rounded(value: Any, key: str = "") -> Any:
    """``value`` (nested tables and lists) with floats rounded: DECIMALS of their key, else
    SIGNIFICANT digits; tuples become lists, as TOML reads them back."""
    if isinstance(value, Mapping):
        return {k: rounded(v, k) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [rounded(v, key) for v in value]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float):
        if key in DECIMALS:
            return round(float(value), DECIMALS[key]) + 0.0  # + 0.0: no "-0.0"
        return float(f"{value:.{SIGNIFICANT}g}")
    return value


def _inline(value: Any) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_inline(v) for v in value) + "]"
    return repr(value)


#: The tables holding per-frame arrays, written last in this order: the target's motion and
#: the other hand's.
MOVING_TABLES = ("motion", "other_motion")


def to_toml(scenario: Mapping[str, Any]) -> str:
    """The TOML text of a (rounded) scenario mapping whose ``motion`` (and ``other_motion``)
    tables come last; raises ValueError if the text would not load back to ``scenario``."""
    moving = [k for k in MOVING_TABLES if k in scenario]
    if not moving or list(scenario)[-len(moving):] != moving:
        raise ValueError("the scenario's motion table must come last (then other_motion)")
    lines = [tomli_w.dumps({k: v for k, v in scenario.items() if k not in moving}).rstrip("\n")]
    for name in moving:
        table = dict(scenario[name])
        per_frame = {k: table.pop(k) for k in PER_FRAME if k in table}
        lines += ["", tomli_w.dumps({name: table}).strip("\n")]  # ends inside the table
        for key, values in per_frame.items():
            lines += [f"{key} = [", *(f"    {_inline(v)}," for v in values), "]"]
    text = "\n".join(lines).lstrip("\n") + "\n"
    if tomllib.loads(text) != scenario:
        raise ValueError("the twin's TOML does not load back to its scenario")
    return text


def relative_plate(scenario: Mapping[str, Any], folder: Path) -> dict[str, Any]:
    """``scenario`` with ``scene.plate`` relative to ``folder`` (where the TOML goes), so the
    twin and its plate move together."""
    scene = scenario.get("scene", {})
    if "plate" not in scene:
        return dict(scenario)
    plate = os.path.relpath(Path(scene["plate"]).resolve(), Path(folder).resolve())
    return {**scenario, "scene": {**scene, "plate": Path(plate).as_posix()}}


def write_twin(twin, path: Path, inputs: Mapping[str, Path | None] | None = None) -> Path:
    """Write ``twin``'s scenario (a :class:`~handsim.eval.twin.make.Twin`) to ``path``
    atomically, refusing when ``path`` is one of ``inputs`` (option name: path) or its plate."""
    path = outputs.output_file("--out", path, (".toml",))
    plate = twin.scenario.get("scene", {}).get("plate")
    outputs.check_distinct({**(inputs or {}), "the plate": plate and Path(plate)},
                           {"--out": path})
    text = to_toml(rounded(relative_plate(twin.scenario, path.parent)))
    with outputs.atomic(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path
