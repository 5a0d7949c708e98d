"""``handtrack twin``: a scenario that replays a real clip (its hand's path, size and posture, its
face, light and noise) in the simulator (:mod:`handsim.eval.twin`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from handsim.cli import args as a
from handsim.errors import HandsimError
from handsim.eval.formats import outputs

#: The plate folder written beside the twin NAME.toml.
PLATE_SUFFIX = ".plate"


def twin(ns: argparse.Namespace) -> int:
    from handsim.eval.formats.landmarks_csv import find_landmarks
    from handsim.eval.twin.clip import read_clip
    from handsim.eval.twin.make import make_twin
    from handsim.eval.twin.writer import write_twin

    out = outputs.output_file("--out", ns.out, (".toml",))
    video, truth = Path(ns.video), Path(ns.truth)
    for option, path in (("--video", video), ("--truth", truth)):
        if not path.exists():
            raise HandsimError(f"{option} {path} does not exist")
    landmarks = Path(ns.landmarks) if ns.landmarks else find_landmarks(ns.video, truth)
    if landmarks is not None and not landmarks.is_file():
        raise HandsimError(f"--landmarks {landmarks} is not a file; give the clip's landmark CSV "
                           "(frame,detected,...,x0,y0,...,x20,y20)")
    plate = out.with_name(out.stem + PLATE_SUFFIX) if ns.plate_frames else None
    inputs = {"--video": video, "--truth": truth, "--landmarks": landmarks}
    outputs.check_distinct(inputs, {"--out": out, "the plate folder": plate})
    if plate is not None:
        outputs.empty_folder("the plate folder", plate)
    clip = read_clip(ns.video, truth, landmarks)
    result = make_twin(clip, ns.plate_frames, plate)
    for note in result.notes:
        print(note)
    write_twin(result, out, inputs)
    print(f"wrote {out}" + (f" and its plate {plate}" if plate is not None else ""))
    return 0


def add_parsers(sub) -> None:
    t = sub.add_parser("twin", help="a scenario that replays a real clip (its twin), from the "
                       "clip, its truth and its hand landmarks")
    t.add_argument("--video", type=a.opencv_video, required=True,
                   help="the real clip: a video file or a folder of images")
    t.add_argument("--truth", required=True,
                   help="its truth (.csv: frame,cx,cy,x,y,w,h,visible; or OTB's boxes)")
    t.add_argument("--landmarks", default=None,
                   help="its hand landmarks (MediaPipe's 21 points a frame: NAME.landmarks.csv, "
                   "NAME.hands.csv or a folder's landmarks.csv; default: the one beside it)")
    t.add_argument("--plate-frames", type=a.frame_range, default=None, metavar="A:B",
                   help="the clip's frames A to B (0-based, both included), which show no hand, "
                   "as the twin's plate (written beside it as NAME.plate/)")
    t.add_argument("--out", required=True, help="the twin scenario to write (.toml)")
    t.set_defaults(func=twin)
