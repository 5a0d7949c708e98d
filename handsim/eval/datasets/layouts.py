"""The dataset layouts an exported suite takes, as pure writers: one sequence's truth in, the
names and texts of its files out.

Each layout has one folder per sequence (named by
:func:`~handsim.eval.formats.sequence_ids.sequence_id`), its frames numbered from 1, and one
hand box ``x,y,w,h`` [px] a line, line *i* for frame *i*:

- ``otb``: ``SEQ/img/0001.jpg ...`` and ``SEQ/groundtruth_rect.txt``; a frame without the hand
  is ``0,0,0,0``. OTB has no list of its sequences.
- ``got10k``, the ``val`` subset (the one whose truth is given): ``val/list.txt``,
  ``val/SEQ/00000001.jpg ...``, ``groundtruth.txt`` (``0,0,0,0`` where the hand is absent),
  ``absence.label`` (1 there), ``cover.label`` (GOT-10k's visible-ratio levels, 0-8),
  ``cut_by_image.label`` (1 where the image border cuts the hand) and ``meta_info.ini``.
- ``vot``: ``list.txt``, ``SEQ/sequence`` (the channel pattern, fps, name),
  ``SEQ/color/00000001.jpg ...`` and ``SEQ/groundtruth.txt``; a frame without the hand is the
  line ``0``: vot-toolkit's special region 0 (``vot.region.Special(0)``, which it also reads
  from ``nan,nan,nan,nan``), as its long-term datasets mark the target's absence and as its
  long-term analysis counts a frame without the target.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

#: GOT-10k's cover levels: the upper edges of levels 1-7 as visible fractions (level 1 is
#: (0, 15 %), 2 is [15 %, 30 %) ... 7 is [90 %, 100 %)); 0 is absent and 8 fully visible.
COVER_EDGES = (0.15, 0.30, 0.45, 0.60, 0.75, 0.90)
COVER_FULL = 8  # GOT-10k's level of a target seen whole
OTB_ABSENT = "0,0,0,0"  # OTB's and GOT-10k's box of a frame without the target
GOT10K_DECIMALS = 4  # GOT-10k writes its boxes with four decimals
GOT10K_ABSENT = ",".join([f"{0:.{GOT10K_DECIMALS}f}"] * 4)  # its 0,0,0,0
VOT_ABSENT = "0"  # vot-toolkit's special region 0: no target region in this frame
IMAGES = ("jpg", "png")


@dataclass(frozen=True)
class SequenceTruth:
    """What the files of one exported sequence say, frame by frame.

    ``boxes`` (N, 4) int: the hand's box x, y, w, h [px] (any value where it is not seen);
    ``visible`` (N,): the hand's visible fraction, 0 (absent) to 1; ``size``: the frames'
    width and height [px]; ``fps``: frames a second; ``about``: what else ``meta_info.ini``
    records (scenario, seed, the simulator's frame of frame 1), one line each.
    """

    name: str
    boxes: np.ndarray
    visible: np.ndarray
    size: tuple[int, int]
    fps: float
    about: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if np.shape(self.boxes) != (len(self.visible), 4):
            raise ValueError(f"boxes must be ({len(self.visible)}, 4), got "
                             f"{np.shape(self.boxes)}")


def absent(visible: np.ndarray) -> np.ndarray:
    """(N,) bool: frames where no pixel of the hand is seen."""
    return np.asarray(visible, float) <= 0


def cover_levels(visible: np.ndarray) -> np.ndarray:
    """(N,) int: GOT-10k's cover level of each visible fraction (0 absent, 8 whole)."""
    v = np.asarray(visible, float)
    levels = 1 + np.searchsorted(np.array(COVER_EDGES), v, side="right")
    return np.where(v <= 0, 0, np.where(v >= 1, COVER_FULL, levels)).astype(int)


def cut_by_image(boxes: np.ndarray, visible: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """(N,) bool: the hand partly seen with its box on the image border (the frame cuts it)."""
    b = np.asarray(boxes, np.int64).reshape(-1, 4)
    v = np.asarray(visible, float)
    w, h = size
    edge = (b[:, 0] <= 0) | (b[:, 1] <= 0) | (b[:, 0] + b[:, 2] >= w) | (b[:, 1] + b[:, 3] >= h)
    return (v > 0) & (v < 1) & edge


def box_lines(boxes: np.ndarray, visible: np.ndarray, absent_line: str,
              decimals: int = 0) -> str:
    """One ``x,y,w,h`` line a frame (``decimals`` places), ``absent_line`` where unseen."""
    out = []
    for box, gone in zip(np.asarray(boxes).reshape(-1, 4), absent(visible), strict=True):
        out.append(absent_line if gone else ",".join(f"{float(v):.{decimals}f}" for v in box))
    return lines(out)


def lines(values: Iterable) -> str:
    """One value a line, each line ended."""
    return "".join(f"{v}\n" for v in values)


def _ini_value(value) -> str:
    # got10k reads ``key: value`` lines split at ": ", so a value is one line without it.
    return " ".join(str(value).split()).replace(": ", ":")


def otb_files(t: SequenceTruth, image: str) -> dict[str, str]:
    """OTB's annotation of ``t``: ``groundtruth_rect.txt``."""
    return {"groundtruth_rect.txt": box_lines(t.boxes, t.visible, OTB_ABSENT)}


def got10k_files(t: SequenceTruth, image: str) -> dict[str, str]:
    """GOT-10k's annotation of ``t``: the boxes, its three per-frame labels and
    ``meta_info.ini``."""
    meta = {"object_class": "hand", "anno_fps": f"{round(t.fps)}Hz",
            "resolution": f"({t.size[0]}, {t.size[1]})", **t.about}
    return {
        "groundtruth.txt": box_lines(t.boxes, t.visible, GOT10K_ABSENT, GOT10K_DECIMALS),
        "absence.label": lines(absent(t.visible).astype(int)),
        "cover.label": lines(cover_levels(t.visible)),
        "cut_by_image.label": lines(cut_by_image(t.boxes, t.visible, t.size).astype(int)),
        "meta_info.ini": lines(["[METAINFO]",
                                *(f"{_ini_value(k)}: {_ini_value(v)}" for k, v in meta.items())]),
    }


def vot_files(t: SequenceTruth, image: str) -> dict[str, str]:
    """VOT's annotation of ``t``: ``groundtruth.txt`` and the ``sequence`` properties."""
    props = {"channel.default": "color", "channels.color": f"color/%08d.{image}",
             "format": "default", "fps": round(t.fps), "name": t.name}
    return {"groundtruth.txt": box_lines(t.boxes, t.visible, VOT_ABSENT),
            "sequence": lines(f"{k}={v}" for k, v in props.items())}


@dataclass(frozen=True)
class Layout:
    """Where a dataset layout puts things, and its annotation writer."""

    name: str  # as --format takes it
    title: str  # as messages say it
    sequences: str  # the folder, under the root, of the sequence folders ("" for the root)
    frame: str  # a frame's path in its sequence folder: .format(number from 1, image suffix)
    truth: str  # the annotation file every finished sequence holds
    images: tuple[str, ...]  # the image formats its toolkits read
    annotate: Callable[[SequenceTruth, str], dict[str, str]]
    listing: str | None  # the list of the set's sequences, under the root (None: no list)

    def frame_name(self, number: int, image: str) -> str:
        """Frame ``number`` (from 1) in its sequence folder."""
        return self.frame.format(number, image)

    def frames_folder(self) -> str:
        """The folder of the frames inside a sequence folder ("" for the sequence folder)."""
        return self.frame.rpartition("/")[0]


LAYOUTS = {
    "otb": Layout("otb", "OTB", "", "img/{:04d}.{}", "groundtruth_rect.txt", IMAGES,
                  otb_files, None),
    # got10k's GOT10k loader lists *.jpg only: PNG frames would be an empty sequence to it.
    "got10k": Layout("got10k", "GOT-10k", "val", "{:08d}.{}", "groundtruth.txt", ("jpg",),
                     got10k_files, "val/list.txt"),
    "vot": Layout("vot", "VOT", "", "color/{:08d}.{}", "groundtruth.txt", IMAGES, vot_files,
                  "list.txt"),
}
