"""``report.html``: one self-contained page of a run's results, to open when a bench fails.

The page shows where each tracker lost the hand (a grid of sequences x trackers linking to each
loss's strip and looping clip, drawn by :mod:`~handsim.eval.bench.failure_strips`), Table 2 as
the bench prints it, per-tracker precision, the crossings of the hands (where the suite's hands
cross), the failed runs with their one-line reason, and the bench's plots. It needs nothing
else: no network, images inline as ``data:`` URIs, no timestamps (two reports of the same
results are the same bytes, ``ms_per_frame`` aside), and at most MAX_BYTES: past that, strips
are left out, the page says how many and where they are.
Sections are pure functions of a results dict (every string from it escaped) and a folder, so
other commands build their own pages from the same parts.
"""

from __future__ import annotations

import html
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

from handsim.eval.bench import failure_strips as fs
from handsim.eval.bench import results as res
from handsim.eval.bench import standard, tables
from handsim.eval.bench.report_losses import MAX_BYTES, anchor, file_uri, losses
from handsim.eval.formats.outputs import atomic

e = html.escape

STYLE = """
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;margin:0 auto;padding:16px 20px;
max-width:1240px;color:#1d232a;background:#f6f7f9}
h1{font-size:22px;margin:0 0 4px}h2{font-size:18px;margin:28px 0 8px;border-bottom:1px solid #ccd}
h3{font-size:15px;margin:18px 0 6px}p.lead{margin:0 0 10px;color:#445}
table{border-collapse:collapse;margin:6px 0 10px;background:#fff;font-size:13px;display:block;
overflow-x:auto;max-width:max-content}
th,td{border:1px solid #d5d9e0;padding:3px 7px;text-align:right;white-space:nowrap}
th:first-child,td:first-child{text-align:left}th{background:#eceff3}
tr.paper td{color:#667;background:#f8f8fb;font-style:italic}td.outside{color:#b00;font-weight:600}
td.kept{background:#e3f4e3;color:#185c18}td.lost{background:#fde3e1}td.lost a{color:#a0140c}
td.failed{background:#3b3f46;color:#fff}
td small{color:#555;display:block;font-size:11px;white-space:normal;overflow-wrap:anywhere}
td.why{text-align:left;white-space:normal}
img.plot{max-width:100%;background:#fff;border:1px solid #d5d9e0;margin:4px 0}
figure.loss{margin:10px 0 16px;padding:8px;background:#fff;border:1px solid #d5d9e0;border-left:5px
solid #d33}figure.loss figcaption{font-weight:600;margin-bottom:6px}
.pics{display:flex;gap:12px;align-items:flex-start;margin-top:6px}img.strip{max-width:100%}
nav a{margin-right:14px}
.detail{font-size:13px;color:#334}code{background:#eceff3;padding:0 3px;border-radius:3px}
.legend span{display:inline-block;width:12px;height:12px;vertical-align:-1px;margin:0 4px 0 10px}
.note{background:#fff7d6;border:1px solid #e6d48a;padding:6px 10px}
"""
#: Marks the page once its images have loaded, and how many decoded (read by a browser test).
SCRIPT = ("window.addEventListener('load',function(){var a=document.images,n=0;for(var i=0;"
          "i<a.length;i++){if(a[i].complete&&a[i].naturalWidth>0)n++;}"
          "document.documentElement.setAttribute('data-images',n+'/'+a.length);});")


def _inline(text: str) -> str:
    """Escaped text with Markdown's `code` spans as <code>."""
    return re.sub(r"`([^`]*)`", r"<code>\1</code>", e(text))


def markdown(text: str) -> str:
    """The Markdown the bench prints (paragraphs and pipe tables) as HTML; a "(paper)" row is
    marked, and a cell ending in " *" (the paper outside our interval) flagged."""
    out, rows = [], []

    def flush():
        if rows:
            head, body = rows[0], [r for r in rows[1:] if not set("".join(r)) <= set("-:")]
            out.append("<table><tr>" + "".join(f"<th>{_inline(c)}</th>" for c in head) + "</tr>"
                       + "".join(_md_row(r) for r in body) + "</table>")
            rows.clear()

    for line in text.splitlines():
        if line.startswith("|"):
            rows.append([c.strip() for c in line.strip().strip("|").split("|")])
            continue
        flush()
        if line.strip():
            out.append(f"<p>{_inline(line)}</p>")
    flush()
    return "\n".join(out)


def _md_row(cells: Sequence[str]) -> str:
    cls = ' class="paper"' if cells[0].endswith("(paper)") else ""
    tds = "".join(f'<td class="outside">{_inline(c)}</td>' if c.endswith(" *") else
                  f"<td>{_inline(c)}</td>" for c in cells)
    return f"<tr{cls}>{tds}</tr>"


def overview(results: Mapping) -> str:
    """Sequences x trackers: kept to the end, lost (at which frame, why; a link to its strip)
    or failed."""
    trackers = results["trackers"]
    cells: dict[tuple, dict] = {}
    for r in results["runs"]:
        cells.setdefault((r["sequence"], r.get("seed")), {})[r["tracker"]] = r
    rows = []
    for (seq, seed), got in cells.items():
        tds = []
        for t in trackers:
            r = got.get(t)
            if r is None:
                tds.append("<td>-</td>")
            elif r.get("failed"):
                tds.append(f'<td class="failed">failed at {r["lost_at"]}</td>')
            elif fs.lost(r):
                tds.append(f'<td class="lost"><a href="#{e(anchor(r))}">lost at {r["lost_at"]}'
                           f'</a> <small>{e(str(r.get("lost_cause")))}</small></td>')
            else:
                tds.append(f'<td class="kept">kept, {r["tracked_frames"]}</td>')
        rows.append(f"<tr><td>{e(seq)}</td><td>{e(str(seed))}</td>{''.join(tds)}</tr>")
    head = "".join(f"<th>{e(t)}</th>" for t in trackers)
    return ("<h2 id='where'>Where the hand was lost</h2><p>Each run's first loss (frame, and "
            "what was happening then); a link opens its strip. <i>kept, N</i>: tracked all N "
            f"judged frames.</p><table><tr><th>sequence</th><th>seed</th>{head}</tr>{''.join(rows)}"
            "</table>")


def precision(results: Mapping) -> str:
    """Per tracker: precision at 20 px and centre error over all its judged frames
    (:func:`~handsim.eval.bench.tables.pooled_precision`, as the precision plot is), share of
    judged frames on the hand, losses, failures. Frames without an answer and failed runs are
    misses in each."""
    rows = []
    for t in results["trackers"]:
        mine = [r for r in results["runs"] if r["tracker"] == t]
        if not mine:
            continue
        _, p20, err = tables.pooled_precision(mine)
        judged = sum(r["judged_frames"] for r in mine)
        on = sum(r["on_hand_fraction"] * r["judged_frames"] for r in mine if not r.get("failed"))
        rows.append(f"<tr><td>{e(t)}</td><td>{p20:.3f}</td><td>"
                    + ("-" if err is None else f"{err:.1f}") + f"</td><td>"
                    f"{100 * on / judged if judged else 0:.1f} %</td><td>{len(mine)}</td><td>"
                    f"{sum(fs.lost(r) for r in mine)}</td><td>"
                    f"{sum(bool(r.get('failed')) for r in mine)}</td></tr>")
    return ("<h2 id='precision'>Precision per tracker</h2><table><tr><th>tracker</th>"
            "<th>precision at 20 px</th><th>mean centre error [px]</th><th>frames on the hand"
            f"</th><th>runs</th><th>lost the hand</th><th>failed</th></tr>{''.join(rows)}</table>")


def standard_metrics(results: Mapping) -> str:
    """The success, precision and VOT figures per tracker (:mod:`~handsim.eval.bench.standard`)."""
    return (f"<h2 id='standard'>Standard metrics</h2>{markdown(standard.table(results))}"
            "<p>Each run's result files (its boxes, times and VOT run, in OTB's and VOT's "
            f"layouts) are in <code>{res.BOXES}/</code> beside the results.</p>")


def failed(results: Mapping) -> str:
    """The failed runs (a user's tracker that could not be made or raised), one line each."""
    bad = [r for r in results["runs"] if r.get("failed")]
    if not bad:
        return "<h2 id='failed'>Failed runs</h2><p>None: every tracker ran on every sequence.</p>"
    rows = "".join(f"<tr><td>{e(r['tracker'])}</td><td>{e(r['sequence'])}</td><td>"
                   f"{e(str(r.get('seed')))}</td><td>{r['lost_at']}</td><td class=\"why\">"
                   f"{e(r['failed'])}</td></tr>" for r in bad)
    return (f"<h2 id='failed'>Failed runs</h2><p>{len(bad)} runs failed and count as 0 "
            "tracked frames.</p><table><tr><th>tracker</th><th>sequence</th><th>seed</th>"
            f"<th>at frame</th><th>why</th></tr>{rows}</table>")


def crossings(results: Mapping) -> list[str]:
    """The crossings section (:func:`~handsim.eval.bench.tables.crossing_table`) as a list of
    one, or none where the suite's hands never cross."""
    table = tables.crossing_table(results)
    return [f"<h2 id='crossings'>Crossings of the hands</h2>{markdown(table)}"] if table else []


def plots(folder: Path, names: Sequence[str]) -> str:
    """The PNG plots the command wrote beside its results, inline."""
    out = []
    for name in names:
        uri = file_uri(folder / name)
        if uri:
            out.append(f'<img class="plot" src="{uri}" alt="{e(name)}">')
    return "\n".join(out)


def summary(results: Mapping) -> str:
    runs = results["runs"]
    seeds = max((len(s.get("seeds", [None])) for s in results["sequences"]), default=1)
    return (f"{len(results['trackers'])} trackers ({', '.join(results['trackers'])}) on "
            f"{len(results['sequences'])} sequences x {seeds} seed{'s' if seeds > 1 else ''}, "
            f"{results.get('criterion')} criterion: {sum(fs.lost(r) for r in runs)} of "
            f"{len(runs)} runs lost the hand, {sum(bool(r.get('failed')) for r in runs)} "
            "failed.")


NAV = ('<nav><a href="#where">where the hand was lost</a><a href="#losses">losses</a>'
       '<a href="#precision">precision</a><a href="#standard">standard metrics</a>'
       '<a href="#failed">failed runs</a></nav>')


def page(title: str, lead: str, sections: Sequence[str]) -> str:
    """The whole document: inline style and script, nothing fetched."""
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{e(title)}'
            f'</title><meta name="viewport" content="width=device-width,initial-scale=1">'
            f"<style>{STYLE}</style><script>{SCRIPT}</script></head><body><h1>{e(title)}</h1>"
            f'<p class="lead">{e(lead)}</p>{NAV}\n' + "\n".join(sections) + "\n</body></html>\n")


def _with_losses(title: str, lead: str, before: Sequence[str], after: Sequence[str],
                 results: Mapping, folder: Path) -> str:
    """A page with the losses placed between ``before`` and ``after``, within MAX_BYTES."""
    rest = len(page(title, lead, [*before, *after]).encode())
    return page(title, lead, [*before, losses(results, folder, MAX_BYTES - rest), *after])


def bench_page(results: Mapping, folder: Path) -> str:
    """The report of ``handtrack bench``: its results and the pictures beside them."""
    before = [overview(results)]
    after = [f"<h2>Table 2</h2>{markdown(tables.table2(results, crossings=False))}",
             plots(folder, [res.TABLE2_PNG]), precision(results),
             plots(folder, [res.PRECISION_PNG]), standard_metrics(results),
             plots(folder, [res.SUCCESS_PNG]), *crossings(results), failed(results)]
    return _with_losses(f"handtrack bench: {results['suite']}", summary(results), before,
                        after, results, folder)


def stress_page(results: Mapping, doc: Mapping, text: str, folder: Path, png: str) -> str:
    """The report of ``handtrack stress``: curve table, breaking points (``text``), plot."""
    names = [f["name"] for f in doc["factors"]]
    trackers = doc["trackers"]
    rows = "".join("<tr>" + "".join(f"<td>{p['factors'][n]:g}</td>" for n in names)
                   + "".join("<td>-</td>" if p["share"].get(t) is None else
                             f"<td>{100 * p['share'][t][0]:.1f} % [{100 * p['share'][t][1]:.1f}"
                             f", {100 * p['share'][t][2]:.1f}]</td>" for t in trackers)
                   + "</tr>" for p in doc["points"])
    table = ("<h2>Tracked share per grid point</h2><p>Share of frames tracked until the first "
             "loss, with its 95 % interval over seeds.</p><table><tr>"
             + "".join(f"<th>{e(n)}</th>" for n in names)
             + "".join(f"<th>{e(t)}</th>" for t in trackers) + f"</tr>{rows}</table>")
    before = [f"<h2>Breaking points</h2><pre>{e(text)}</pre>", plots(folder, [png]), table,
              overview(results)]
    return _with_losses(f"handtrack stress: {doc['base']}", summary(results), before,
                        [precision(results), *crossings(results), failed(results)], results,
                        folder)


def write(path: Path, text: str) -> Path:
    """Write the page atomically (an interrupted write leaves the previous one whole)."""
    with atomic(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path
