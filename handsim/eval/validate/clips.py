"""The real clips ``handtrack validate`` takes: every clip with a truth file in a folder and its
subfolders (:func:`handsim.eval.fidelity.sources.real_clips` in each), named by its path in the
folder without the suffix (``two_hands/sign_crossing``), so clips of one name in two subfolders
stay apart.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from handsim.errors import HandsimError
from handsim.eval.fidelity.sources import real_clips


@dataclass(frozen=True)
class ClipSource:
    """A clip on disk: ``name`` (its path in the searched folder, no suffix, with ``/``), the
    ``source`` (a video file or a frame folder) and its ``truth`` file."""

    name: str
    source: str
    truth: Path


def find_clips(folder: Path) -> list[ClipSource]:
    """Every clip with a truth file in ``folder`` and its subfolders, in path order; a frame
    folder that is a clip is not searched further. One line when there is none."""
    folder = Path(folder)
    if not folder.is_dir():
        raise HandsimError(f"--real {folder} is not a folder; give the folder of real clips "
                           "(videos with NAME.truth.csv beside them, frame folders with "
                           "truth.csv inside)")
    found: list[ClipSource] = []
    for here, subs, _ in os.walk(folder):
        taken = set()
        for source, truth in real_clips(Path(here)):
            path = Path(source)
            rel = path.relative_to(folder)
            name = (rel if path.is_dir() else rel.with_suffix("")).as_posix()
            found.append(ClipSource(name, source, truth))
            taken.add(path.name)
        subs[:] = sorted(s for s in subs if s not in taken and not s.startswith("."))
    if not found:
        raise HandsimError(f"--real {folder} holds no clip with a truth file (a video with "
                           "NAME.truth.csv beside it, or a frame folder with truth.csv inside)")
    names: dict[str, str] = {}
    for c in found:
        if c.name in names:
            raise HandsimError(f"{names[c.name]} and {c.source} are both clip {c.name!r}; "
                               "rename one (a video and a frame folder of one name)")
        names[c.name] = c.source
    return sorted(found, key=lambda c: c.name)


def file_stem(name: str) -> str:
    """A clip's or tracker's name as a file name: an import path's ``:`` made ``.``."""
    return name.replace(":", ".")
