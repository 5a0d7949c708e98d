"""What ``handtrack validate`` keeps in its ``--out`` folder, and when it may write there.

Each clip's result is saved as it finishes (``clips/NAME.json``, atomically), with the identity
of the run that made it (the clips folder, the trackers and their parameters, the plate frames),
so ``--resume`` keeps the clips already done by this very run and ``--force`` starts over. A
folder that holds a validate run's results is never written over without one of the two.
"""

from __future__ import annotations

import json
import math
import shutil
from collections.abc import Mapping, Sequence
from pathlib import Path

from handsim.errors import HandsimError
from handsim.eval.formats import strict_json
from handsim.eval.formats.outputs import atomic

SCHEMA_VERSION = 1
VALIDATE_JSON, REPORT_HTML, OVERVIEW_PNG = "validate.json", "report.html", "validate.png"
#: The subfolders of ``--out``: per-clip results, the twins (TOML and plates), the strips.
CLIPS, TWINS, STRIPS, PLOTS = "clips", "twins", "strips", "plots"
#: What a saved pair must hold, and the type of each value (None allowed where listed).
PAIR_KEYS = {"clip": str, "tracker": str, "frames": int, "real_tracked": int,
             "twin_tracked": int, "real_lost_at": int, "twin_lost_at": int,
             "real_on_hand": float, "twin_on_hand": float}
OPTIONAL = {"real_lost_at", "twin_lost_at", "real_on_hand", "twin_on_hand"}


def identity(real: Path, name: str, trackers: Sequence[str], params: Mapping[str, dict],
             plate_frames: tuple[int, int] | None) -> dict:
    """What makes a saved clip result this run's: the clip, trackers, parameters, plate."""
    return {"real": str(Path(real).resolve()), "clip": name, "trackers": list(trackers),
            "params": {t: dict(params.get(t, {})) for t in trackers},
            "plate_frames": None if plate_frames is None else list(plate_frames)}


def clip_path(out: Path, name: str) -> Path:
    return out / CLIPS / f"{name}.json"


def _fail(path: Path, why: str) -> HandsimError:
    return HandsimError(f"{path} is not a usable validate result ({why}); use --force to replace "
                        "it, or another --out")


def check_pairs(path: Path, pairs: object) -> list[dict]:
    """``pairs`` as saved, each checked for its keys and types."""
    if not isinstance(pairs, list):
        raise _fail(path, "'pairs' missing or not a list")
    for i, p in enumerate(pairs):
        if not isinstance(p, Mapping):
            raise _fail(path, f"pairs[{i}] is not an object")
        for key, kind in PAIR_KEYS.items():
            v = p.get(key)
            ok = isinstance(v, kind) or (kind is float and isinstance(v, int)) or (
                v is None and key in OPTIONAL)
            if not ok or isinstance(v, bool) or (isinstance(v, float) and not math.isfinite(v)):
                raise _fail(path, f"pairs[{i}].{key} is {v!r}, not a {kind.__name__}")
    return [dict(p) for p in pairs]


def read_json(path: Path) -> dict:
    try:
        data = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        raise _fail(path, "not JSON") from None
    if not isinstance(data, dict):
        raise _fail(path, f"a JSON {type(data).__name__}, not an object")
    return data


def read_clip_result(path: Path, ident: Mapping) -> dict | None:
    """The saved result of one clip if this run made it; None if there is none; one line if
    it is another run's or broken."""
    if not path.exists():
        return None
    data = read_json(path)
    if data.get("schema_version") != SCHEMA_VERSION:
        raise _fail(path, f"schema_version {data.get('schema_version')!r}, this handtrack "
                          f"writes {SCHEMA_VERSION}")
    if data.get("identity") != ident:
        old = data.get("identity") if isinstance(data.get("identity"), dict) else {}
        what = next((k for k in ident if old.get(k) != ident[k]), "identity")
        raise HandsimError(f"{path} holds another run ({what} {old.get(what)!r}, not "
                           f"{ident[what]!r}); use --force to replace it, or another --out")
    data["pairs"] = check_pairs(path, data.get("pairs"))
    errors = data.get("replay_errors_hw")
    if not isinstance(errors, list) or not all(isinstance(v, int | float) for v in errors):
        raise _fail(path, "'replay_errors_hw' missing or not a list of numbers")
    return data


def write_json(path: Path, data: Mapping) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic(path) as tmp:
        tmp.write_text(strict_json.dumps(data, indent=1))


def holds_results(out: Path) -> bool:
    """``out`` holds a validate run's results (its summary or any clip's)."""
    return (out / VALIDATE_JSON).exists() or any((out / CLIPS).rglob("*.json"))


def prepare(out: Path, resume: bool, force: bool) -> None:
    """Make ``out`` ready: refuse one that holds results unless resuming or forced; with
    ``force`` remove the old run's files (those this command writes, nothing else)."""
    if resume and force:
        raise HandsimError("--resume keeps the saved clips and --force replaces them; give one")
    if holds_results(out) and not (resume or force):
        raise HandsimError(f"--out {out} holds the results of a validate run; use --resume to "
                           "keep them, --force to replace them, or another --out")
    if force:
        for sub in (CLIPS, TWINS, STRIPS, PLOTS):
            if (out / sub).is_dir():
                shutil.rmtree(out / sub)
        for name in (VALIDATE_JSON, REPORT_HTML, OVERVIEW_PNG):
            (out / name).unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)


def read_baseline(path: Path) -> dict:
    """A saved ``validate.json`` to compare with, its pairs checked."""
    if not path.is_file():
        raise HandsimError(f"--baseline {path} does not exist (or is not a file); give a "
                           f"{VALIDATE_JSON} that handtrack validate wrote")
    data = read_json(path)
    if data.get("schema_version") != SCHEMA_VERSION:
        raise _fail(path, f"schema_version {data.get('schema_version')!r}, this handtrack "
                          f"writes {SCHEMA_VERSION}")
    data["pairs"] = check_pairs(path, data.get("pairs"))
    return data
