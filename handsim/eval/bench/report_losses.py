"""The losses section of ``report.html``: a figure per run that lost the hand.

Each figure holds the run's strip and looping clip (:mod:`~handsim.eval.bench.failure_strips`)
inline. A big suite loses the hand hundreds of times: the figures fill a byte budget in turn,
one tracker after another (each tracker's first seed of every sequence before its next), and
the rest are listed with the files that hold their pictures, so a cap never hides a tracker.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping, Sequence
from pathlib import Path

from handsim.eval.bench import failure_strips as fs

MAX_BYTES = 25_000_000  # [bytes] a whole page: it must open quickly and attach to a CI run
#: [bytes] kept free of figures for the list of those left out, per loss and in all.
LEFT_OUT_ROW, LEFT_OUT_BASE = 400, 64_000
MIME = {".png": "image/png", ".jpg": "image/jpeg", ".webp": "image/webp"}
e = html.escape


def data_uri(data: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"


def file_uri(path: Path) -> str | None:
    """A picture on disk as a data URI, or None where it is missing."""
    return data_uri(path.read_bytes(), MIME[path.suffix]) if path.is_file() else None


def anchor(run: Mapping) -> str:
    return "loss-" + fs.stem(run["sequence"], run.get("seed"), run["tracker"])



def _priority(results: Mapping, lost: Sequence[Mapping]) -> list[Mapping]:
    """The losses in the order they earn a place: trackers in turn, each its first seed of
    every sequence before its next seed (so a cap leaves every tracker some strips)."""
    order = {s["name"]: (i, {sd: j for j, sd in enumerate(s.get("seeds", []))})
             for i, s in enumerate(results["sequences"])}
    per = {t: sorted((r for r in lost if r["tracker"] == t),
                     key=lambda r: (order[r["sequence"]][1].get(r.get("seed"), 0),
                                    order[r["sequence"]][0])) for t in results["trackers"]}
    out = []
    for k in range(max((len(v) for v in per.values()), default=0)):
        out += [v[k] for v in per.values() if k < len(v)]
    return out


def loss_figure(run: Mapping, folder: Path) -> str:
    """One loss: caption, strip and looping clip (inline), and the files holding them."""
    name = fs.stem(run["sequence"], run.get("seed"), run["tracker"])
    strip, clip = (file_uri(folder / fs.FAILURES / (name + s)) for s in (fs.STRIP, fs.CLIP))
    files = (f"<code>{fs.FAILURES}/{e(name)}{fs.STRIP}</code>, <code>{fs.FAILURES}/{e(name)}"
             f"{fs.CLIP}</code>")
    missing = "" if strip and clip else (
        "<p>Not on disk: " + files + "; <code>handtrack bench --force</code> with the same "
        "options draws them.</p>")
    return (f'<figure class="loss" id="{e(anchor(run))}"><figcaption>{e(run["tracker"])} '
            f'lost the hand in {e(run["sequence"])}, seed {e(str(run.get("seed")))}, at frame '
            f'{run["lost_at"]}: {e(str(run.get("lost_cause")))}</figcaption>'
            + (f'<img class="strip" src="{strip}" alt="strip of {e(name)}">' if strip else "")
            + '<div class="pics">'
            + (f'<img class="clip" src="{clip}" alt="clip of {e(name)}">' if clip else "")
            + f'<div class="detail">{missing}Tracked {run["tracked_frames"]} of '
            f'{run["judged_frames"]} judged frames from frame {run["start"]} (of '
            f'{run["frames"]}); on the hand in {100 * run["on_hand_fraction"]:.1f} % of them, '
            f'precision at 20 px {run["precision_20px"]:.2f}.<br>Files: {files}</div></div>'
            "</figure>")


def _swatch(rgb: tuple[int, int, int]) -> str:
    return '<span style="background:#{:02x}{:02x}{:02x}"></span>'.format(*rgb)


LEGEND = (f'<p class="legend">In every frame: {_swatch(fs.TRUTH)}the hand\'s outline (convex '
          f'hull of its visible pixels) and {_swatch(fs.TRUTH_BOX)}its box, a cross at its '
          f'centroid; {_swatch(fs.OUTPUT)}the tracker\'s box and centroid (a dot); '
          f'{_swatch(fs.LOSS)}a red border from the first loss on. The clip loops from '
          f'{fs.CLIP_BEFORE} frames before the loss to {fs.CLIP_AFTER} after, {fs.CLIP_MS} ms a '
          'frame.</p>')


def losses(results: Mapping, folder: Path, budget: int) -> str:
    """A figure per lost run, grouped by tracker, as many as ``budget`` bytes hold (the page's
    room left under MAX_BYTES); the rest listed with where their strips are."""
    lost = [r for r in results["runs"] if fs.lost(r)]
    if not lost:
        return "<h2 id='losses'>Losses</h2><p>No tracker lost the hand.</p>"
    budget -= LEFT_OUT_BASE + LEFT_OUT_ROW * len(lost)
    figures, used = {}, 0
    for r in _priority(results, lost):
        fig = loss_figure(r, folder)
        if used + len(fig.encode()) > budget:
            break
        figures[id(r)] = fig
        used += len(fig.encode())
    parts = [f"<h2 id='losses'>Losses</h2><p>{len(lost)} runs lost the hand; each strip shows "
             "frames around the first loss (offsets from it in brackets).</p>", LEGEND]
    left = [r for r in lost if id(r) not in figures]
    if left:
        parts.append(f'<p class="note">{len(figures)} of {len(lost)} losses are drawn here; '
                     f"{len(left)} are left out to keep this page under {MAX_BYTES // 10**6} MB"
                     f" and are listed at the end. Every strip and clip is in "
                     f"<code>{fs.FAILURES}/</code> beside this report.</p>")
    for t in results["trackers"]:
        shown = [figures[id(r)] for r in lost if r["tracker"] == t and id(r) in figures]
        n = sum(r["tracker"] == t for r in lost)
        if n:
            parts.append(f"<h3>{e(t)}: lost the hand in {n} runs</h3>" + "".join(shown))
    if left:
        rows = "".join(f'<tr id="{e(anchor(r))}"><td>{e(r["tracker"])}</td><td>'
                       f'{e(r["sequence"])}</td><td>{e(str(r.get("seed")))}</td><td>'
                       f'{r["lost_at"]}</td><td>{e(str(r.get("lost_cause")))}</td><td><code>'
                       f'{fs.FAILURES}/{e(fs.stem(r["sequence"], r.get("seed"), r["tracker"]))}'
                       f'{fs.CLIP}</code></td></tr>' for r in left)
        parts.append("<h3>Losses left out of this page</h3><table><tr><th>tracker</th><th>"
                     "sequence</th><th>seed</th><th>lost at</th><th>cause</th><th>clip</th>"
                     f"</tr>{rows}</table>")
    return "\n".join(parts)


