"""Reading ``handtrack validate``: the table per clip and tracker, the totals, and ``report.html``.

The page is self-contained like the bench's (:mod:`handsim.eval.bench.report`: its style, images
inline as ``data:`` URIs, no timestamps) and holds the totals, the plots, and per clip its strip
(real frames over the twin's) with what the twin could not measure, then each losing pair's strip
(real at the real loss beside the twin there). Past MAX_BYTES, pictures become links to their
files.
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from pathlib import Path

from handsim.eval.bench.report import SCRIPT, STYLE, markdown
from handsim.eval.bench.report_losses import MAX_BYTES, file_uri
from handsim.eval.validate import metrics

e = html.escape


def _n(v: int | None) -> str:
    return "-" if v is None else str(v)


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{100 * v:.1f} %"


def verdict(p: Mapping) -> str:
    """What a pair's two runs say together: reproduced (both lost within the window), missed
    (the twin kept the hand), elsewhere (the twin lost it farther away), spurious (only the twin
    lost it), kept (neither)."""
    real, twin = p["real_lost_at"], p["twin_lost_at"]
    if real is None:
        return "kept" if twin is None else "spurious"
    if twin is None:
        return "missed"
    return "reproduced" if metrics.agree(real, twin, p["frames"]) else "elsewhere"


def table(doc: Mapping) -> str:
    """Markdown: frames until the first loss and the share on the hand per clip and tracker,
    real / twin, and where each lost the hand."""
    lines = ["Frames until the first loss, real / twin, on the frames the real truth judges; "
             "on target: inside that frame's keypoint box. A twin's loss reproduces the real one "
             f"within max({metrics.WINDOW_MIN_FRAMES} frames, "
             f"{100 * metrics.WINDOW_SHARE:.0f} % of the clip).", "",
             "| clip | tracker | real | twin | real on hand | twin on hand | real lost at | "
             "twin lost at | verdict |", "|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for p in doc["pairs"]:
        lines.append(f"| {p['clip']} | {p['tracker']} | {p['real_tracked']} | "
                     f"{p['twin_tracked']} | {_pct(p['real_on_hand'])} | "
                     f"{_pct(p['twin_on_hand'])} | {_n(p['real_lost_at'])} | "
                     f"{_n(p['twin_lost_at'])} | {verdict(p)} |")
    return "\n".join(lines)


def totals(doc: Mapping) -> str:
    """Markdown: each tracker's totals, real and twin, then the figures in one line."""
    return totals_table(doc) + "\n\n" + figures(doc)


def totals_table(doc: Mapping) -> str:
    """Markdown: each tracker's totals, real and twin, as shares of the judged frames too."""
    real, twin = doc["totals"]["real"], doc["totals"]["twin"]
    judged = sum(c["judged_frames"] for c in doc["clips"])
    lines = [f"| tracker | real total | twin total | of {judged} judged frames |",
             "|---|---:|---:|---|"]
    for t in real:
        lines.append(f"| {t} | {real[t]} | {twin[t]} | {_pct(real[t] / judged if judged else None)}"
                     f" / {_pct(twin[t] / judged if judged else None)} |")
    return "\n".join(lines)


def figures(doc: Mapping) -> str:
    """The totals in one line: reproduced, spurious, tau-b, replay error."""
    tie = doc["tie_frames"]
    tau = "-" if doc["tau"] is None else f"{doc['tau']:.2f}"
    err = "-" if doc["replay_error_hw"] is None else f"{doc['replay_error_hw']:.3f}"
    return (f"reproduced {_pct(doc['reproduced'])} ({doc['reproduced_losses']} of "
            f"{doc['real_losses']} real losses), spurious {_pct(doc['spurious'])} "
            f"({doc['spurious_losses']} of {doc['twin_losses']} twin losses), tau-b {tau} "
            f"(totals within {0 if tie is None else tie:.0f} frames tied), replay error "
            f"{err} hand widths (median over the judged frames)")


class _Budget:
    """Pictures inline while the page stays under MAX_BYTES, then links to their files."""

    def __init__(self, out: Path, limit: int = MAX_BYTES) -> None:
        self.out, self.left = out, limit

    def img(self, rel: str, alt: str, cls: str = "strip") -> str:
        """The picture at ``rel`` in the run's folder, inline or as a link (beside the page)."""
        uri = file_uri(self.out / rel)
        if uri is None:
            return ""
        if len(uri) > self.left:
            return f'<p><a href="{e(rel)}">{e(alt)}</a> (left out of the page)</p>'
        self.left -= len(uri)
        return f'<img class="{cls}" src="{uri}" alt="{e(alt)}">'


def page(doc: Mapping, out: Path, plots: Mapping[str, str], limit: int = MAX_BYTES) -> str:
    """The whole ``report.html`` of a run in ``out``: totals, ``plots`` (name: path in
    ``out``), per clip its strips; pictures inline up to ``limit`` bytes, then linked."""
    budget = _Budget(out, limit)
    sections = [f"<h2>Totals</h2>{markdown(totals_table(doc))}",
                *(budget.img(p, name, "plot") for name, p in plots.items()),
                f"<h2>Per clip and tracker</h2>{markdown(table(doc))}"]
    pairs: dict[str, list] = {}
    for p in doc["pairs"]:
        pairs.setdefault(p["clip"], []).append(p)
    for c in doc["clips"]:
        err = c.get("replay_error_hw")
        notes = "".join(f"<li>{e(n)}</li>" for n in c.get("notes", []))
        parts = [f"<h3>{e(c['clip'])}</h3><p class='detail'>{c['frames']} frames, "
                 f"{c['judged_frames']} judged from frame {c['start']}; replay error "
                 + ("-" if err is None else f"{err:.3f}") + " hand widths; twin "
                 f"<code>{e(str(c['twin']))}</code></p>",
                 f"<ul class='note'>{notes}</ul>" if notes else "",
                 budget.img(c["strips"]["clip"], f"{c['clip']}: real over twin")]
        for p in pairs.get(c["clip"], []):
            strip = c["strips"].get(p["tracker"])
            if strip:
                parts.append(f"<figure class='loss'><figcaption>{e(p['tracker'])}: "
                             f"{e(verdict(p))} (real lost at {_n(p['real_lost_at'])}, twin at "
                             f"{_n(p['twin_lost_at'])})</figcaption>"
                             + budget.img(strip, f"{c['clip']} {p['tracker']}")
                             + "</figure>")
        sections.append("".join(parts))
    title = f"handtrack validate: {doc['real']}"
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{e(title)}'
            f'</title><meta name="viewport" content="width=device-width,initial-scale=1">'
            f"<style>{STYLE}</style><script>{SCRIPT}</script></head><body><h1>{e(title)}</h1>"
            f'<p class="lead">{e(figures(doc))}</p>\n' + "\n".join(sections)
            + "\n</body></html>\n")
