"""The name of one sequence (a scenario at one seed) in exported datasets and result files.

A toolkit names a sequence by its folder (OTB, GOT-10k, VOT) and a tracker's result file by the
sequence (``NAME.txt``). A bench sequence is a scenario at one seed, so its name holds both:
``quick/001`` at seed 1 is ``quick-001-s1``. Characters other than letters, digits, ``.``,
``_`` and ``-`` become ``-``, so that the name is one folder on every file system.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from handsim.errors import HandsimError

_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def sequence_id(name: str, seed: int) -> str:
    """``name`` (a scenario's) at ``seed`` as one folder or file name: ``quick-001-s1``."""
    stem = _UNSAFE.sub("-", name).strip("-.") or "sequence"
    return f"{stem}-s{int(seed)}"


def sequence_ids(pairs: Iterable[tuple[str, int]]) -> list[str]:
    """:func:`sequence_id` of each (name, seed), refusing two that would share a name."""
    out: dict[str, tuple[str, int]] = {}
    for name, seed in pairs:
        key = sequence_id(name, seed)
        if key in out and out[key] != (name, seed):
            raise HandsimError(f"scenarios {out[key][0]!r} and {name!r} (seed {seed}) would both "
                               f"be sequence {key!r}; rename one")
        out[key] = (name, seed)
    return list(out)
