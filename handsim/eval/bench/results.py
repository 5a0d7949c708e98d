"""The bench's ``results.json``: what makes two runs the same run, and checks of a saved one.

A run is identified by its suite, trackers, tracker parameters, sequences (name, type, frames,
seeds) and scoring criterion. A folder that holds another run's results is never written over
without ``--force``; ``--resume`` continues only the same run, and only from a file that passes
:func:`validate` (schema, keys, and values a real run can have).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

from handsim.errors import HandsimError
from handsim.eval.scoring.score import CROSSING_KEYS

SCHEMA_VERSION = 4
RESULTS = "results.json"
#: The pictures and the report drawn from a run's results, beside them.
TABLE2_PNG, PRECISION_PNG, REPORT_HTML = "table2.png", "precision.png", "report.html"
SUCCESS_PNG = "success.png"
PICTURES = (TABLE2_PNG, PRECISION_PNG, SUCCESS_PNG, REPORT_HTML)
#: The folder of every run's result files (one folder per tracker; OTB's and VOT's layouts).
BOXES = "boxes"
#: What a run record must hold, and the type of each value.
RUN_KEYS = {"sequence": str, "type": str, "tracker": str, "frames": int, "start": int,
            "tracked_frames": int, "judged_frames": int, "on_hand_fraction": float,
            "precision_20px": float, "ms_per_frame": float, "success_auc": float,
            "mean_iou": float, "success_frames": int}


def identity(suite: str, trackers: Sequence[str], params: Mapping[str, dict],
             sequences: Sequence[Mapping], criterion: str, vot: bool = True) -> dict:
    """What makes two bench runs the same run (their results may be merged or resumed); a
    run without VOT's protocol (``vot`` False) says so."""
    return {"suite": suite, "trackers": list(trackers),
            "params": {t: dict(params.get(t, {})) for t in trackers},
            "sequences": [dict(s) for s in sequences], "criterion": criterion,
            **({} if vot else {"vot": False})}


def describe_difference(old: Mapping, new: Mapping) -> str:
    for key in ("suite", "trackers", "criterion", "params", "vot"):
        if old.get(key) != new.get(key):
            return f"{key} {old.get(key)!r}, not {new.get(key)!r}"
    return "other sequences or seeds"


def _fail(path: Path, why: str) -> HandsimError:
    return HandsimError(f"{path} is not a usable {RESULTS} ({why}); use --force to replace it, "
                        "or another --out")


def read(path: Path) -> dict:
    """The saved results document, or a one-line error saying why it cannot be used."""
    if not path.is_file():
        raise HandsimError(f"{path} does not exist (or is not a file); give a results.json "
                           "that handtrack bench wrote")
    try:
        data = json.loads(path.read_bytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise _fail(path, "not JSON") from None
    if not isinstance(data, dict):
        raise _fail(path, f"a JSON {type(data).__name__}, not an object")
    if data.get("schema_version") != SCHEMA_VERSION:
        raise _fail(path, f"schema_version {data.get('schema_version')!r}, this handtrack "
                          f"writes {SCHEMA_VERSION}")
    for key, kind in (("run", dict), ("runs", list)):
        if not isinstance(data.get(key), kind):
            raise _fail(path, f"'{key}' missing or not a {kind.__name__}")
    return data


def validate(path: Path, data: Mapping) -> list[dict]:
    """The run records of ``data``, each checked against its run's sequences and trackers."""
    run = data["run"]
    frames = {s.get("name"): s.get("frames") for s in run.get("sequences", [])
              if isinstance(s, Mapping)}
    seeds = {s.get("name"): set(s.get("seeds", [])) for s in run.get("sequences", [])
             if isinstance(s, Mapping)}
    trackers = set(run.get("trackers", []))
    seen = set()
    out = []
    for i, r in enumerate(data["runs"]):
        where = f"runs[{i}]"
        if not isinstance(r, Mapping):
            raise _fail(path, f"{where} is not an object")
        for key, kind in RUN_KEYS.items():
            v = r.get(key)
            ok = isinstance(v, kind) or (kind is float and isinstance(v, int))
            if not ok or isinstance(v, bool) or (kind is float and not math.isfinite(v)):
                raise _fail(path, f"{where}.{key} is {v!r}, not a {kind.__name__}")
        name, n, seed = r["sequence"], r["frames"], r.get("seed")
        if name not in frames or r["tracker"] not in trackers or seed not in seeds[name]:
            raise _fail(path, f"{where} is of {name!r} seed {seed!r} / {r['tracker']!r}, not in "
                              "this run")
        if (name, seed, r["tracker"]) in seen:
            raise _fail(path, f"{where} repeats {name} seed {seed} / {r['tracker']}")
        seen.add((name, seed, r["tracker"]))
        start, tracked, judged = r["start"], r["tracked_frames"], r["judged_frames"]
        failed = r.get("failed")
        if failed is not None and not isinstance(failed, str):
            raise _fail(path, f"{where}.failed is {failed!r}, not a string")
        least = 0 if failed else 1  # a failed run counts as zero
        plausible = (n == frames[name] and 0 <= start < n
                     and least <= tracked <= judged <= n - start
                     and 0 <= r["on_hand_fraction"] <= 1 and 0 <= r["precision_20px"] <= 1
                     and 0 <= r["success_auc"] <= 1 and 0 <= r["mean_iou"] <= 1
                     and r["ms_per_frame"] >= 0)
        if not plausible:
            raise _fail(path, f"{where} ({name} / {r['tracker']}) has impossible values: "
                              f"frames {n}, start {start}, tracked {tracked}, judged {judged}")
        why = _crossings_wrong(r)
        if why:
            raise _fail(path, f"{where} ({name} / {r['tracker']}) {why}")
        out.append(dict(r))
    return out


def _crossings_wrong(r: Mapping) -> str | None:
    """Why a run's crossing counts (:data:`CROSSING_KEYS`: all or none, whole numbers with held
    <= met <= crossings) cannot be a real run's, or None."""
    got = [r.get(k) for k in CROSSING_KEYS]
    if all(v is None for v in got):
        return None
    if not all(isinstance(v, int) and not isinstance(v, bool) for v in got):
        return f"has crossing counts {got}, not three whole numbers"
    crossings, met, held = got
    if not 0 <= held <= met <= crossings:
        return f"has impossible crossing counts: {crossings} crossings, {met} met, {held} held"
    return None


def previous_runs(path: Path, run: Mapping, resume: bool, force: bool) -> list[dict]:
    """The runs to keep from an earlier ``results.json`` at ``path`` (none unless resuming).

    Refuses, in one line, a file of another run (unless ``force``) and, when resuming, one that
    does not validate.
    """
    if force or not path.exists():
        return []
    data = read(path)
    if data["run"] != run:
        raise HandsimError(f"{path} holds another run ({describe_difference(data['run'], run)});"
                           " use --force to replace it, or another --out")
    return validate(path, data) if resume else []
