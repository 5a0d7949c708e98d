"""``handtrack bench`` and ``handtrack sweep``: trackers scored on a suite, gated in CI."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from handsim.cli import args as a
from handsim.errors import HandsimError
from handsim.eval.formats import outputs, strict_json
from handsim.world.factors import FACTORS


def _suite_frames(suite) -> int:
    from handsim.eval.bench.runner import load_suite

    return sum(s.frames for s in load_suite(suite)[1])


def _run_folder(ns: argparse.Namespace, extra_inputs: dict | None = None) -> Path:
    """``--out`` of bench and sweep, checked: a writable folder, not inside the suite folder."""
    if ns.resume and ns.force:
        raise HandsimError("--resume keeps the saved runs and --force replaces them; give one")
    out = outputs.output_folder("--out", ns.out)
    suite = Path(ns.suite)
    outputs.check_distinct({"--suite": suite if suite.exists() else None, **(extra_inputs or {})},
                           {"--out": out})
    return out


def _run_kwargs(ns: argparse.Namespace) -> dict:
    from handsim.eval.bench import executors

    executors.check(ns.executor, ns.address)
    return {"seeds": ns.seeds, "criterion": ns.criterion, "executor": ns.executor,
            "address": ns.address, "time_limit": ns.time_limit, "vot": not ns.no_vot}


def _running(bar):
    """Where the running jobs are, as the progress bar's postfix (a slow tracker's signs of
    life between finished sequences)."""
    return lambda text: bar.set_postfix_str(text, refresh=False)


def _say_failures(results: dict) -> None:
    """One line per user's tracker whose runs failed (the rest of the bench went on)."""
    failed: dict[str, list[str]] = {}
    for r in results["runs"]:
        if r.get("failed"):
            failed.setdefault(r["tracker"], []).append(r["failed"])
    for name, why in failed.items():
        runs = sum(r["tracker"] == name for r in results["runs"])
        print(f"handtrack: {name} failed on {len(why)} of its {runs} runs (counted as 0 frames):"
              f" {why[0]}", file=sys.stderr)


def result_folders(folders: list[str]) -> dict[str, Path]:
    """``--results`` folders by the tracker each names (the folder's name), checked."""
    out: dict[str, Path] = {}
    for text in folders:  # each is checked, with its files, by the bench
        folder = Path(text)
        name = folder.resolve().name
        if name in out:
            raise HandsimError(f"--results {out[name]} and {folder} are both named {name!r}; "
                               "the folder's name names the tracker, so rename one")
        out[name] = folder
    return out


def bench(ns: argparse.Namespace) -> int:
    import tracker
    from handsim.eval.bench import gate, report, results, standard, tables
    from handsim.eval.bench.runner import bench

    replays = result_folders(ns.results or [])
    given = ns.trackers if ns.trackers is not None else "" if replays else ",".join(tracker.BENCH)
    trackers = a.tracker_list(given)
    params = a.tracker_params(ns.params, trackers)
    run_kwargs = _run_kwargs(ns)
    baseline_path = Path(ns.baseline) if ns.baseline else None
    out = _run_folder(ns, {"--baseline": baseline_path, "--plate": ns.plate and Path(ns.plate),
                           **{f"--results {f}": f for f in replays.values()}})
    if ns.junit:
        out.mkdir(parents=True, exist_ok=True)  # the report may go inside it (--junit out/r.xml)
    junit = ns.junit and outputs.output_file("--junit", ns.junit, (".xml",))
    outputs.check_distinct({"--baseline": baseline_path},
                           {"--out results": out / results.RESULTS, "--junit": junit})
    baseline = results.read(baseline_path) if baseline_path else None
    start = time.perf_counter()
    suite, label = a.suite_over_plate(ns)
    with a.progress(_suite_frames(suite) * ns.seeds, f"bench {label}") as bar:
        res = bench(suite, trackers, ns.jobs, out, ns.resume, params, progress=bar.update,
                    force=ns.force, name=label, status=_running(bar), replays=replays,
                    **run_kwargs)
    elapsed = time.perf_counter() - start
    for name, plot in ((results.TABLE2_PNG, tables.plot_table2),
                       (results.PRECISION_PNG, tables.plot_precision),
                       (results.SUCCESS_PNG, standard.plot_success)):
        with outputs.atomic(out / name) as tmp:
            plot(res, tmp)
    page = report.write(out / results.REPORT_HTML, report.bench_page(res, out))
    print(tables.table2(res))
    print("\n" + standard.table(res))
    print(f"\n{len(res['runs'])} runs on {len(res['sequences'])} sequences in {elapsed:.1f} s; "
          f"wrote {out / results.RESULTS}, {out / results.TABLE2_PNG}, "
          f"{out / results.PRECISION_PNG}, {out / results.SUCCESS_PNG}, {page}, the result "
          f"files in {out / results.BOXES}" + (f", {junit}" if junit else ""))
    _say_failures(res)
    comparison = gate.compare(res, baseline, ns.tolerance) if baseline else None
    if junit:
        with outputs.atomic(junit) as tmp:
            gate.junit(res, comparison).write(tmp, encoding="utf-8", xml_declaration=True)
    if comparison is None:
        return 0
    print("\n" + gate.report(comparison, baseline_path))
    return a.EXIT_REGRESSION if comparison.regressions else 0


def sweep(ns: argparse.Namespace) -> int:
    from handsim.eval.bench import tables
    from handsim.eval.bench.runner import bench
    from handsim.eval.scoring.sequence import check_trackers

    values = [a.value(v.strip()) for v in ns.values.split(",") if v.strip()]
    if not values:
        raise HandsimError("VALUES must be a comma-separated list, such as 5,10,15,20,25")
    if len(set(map(str, values))) != len(values):
        raise HandsimError(f"VALUES {ns.values!r} repeats a value; give each value once")
    base = a.tracker_params(ns.params, [ns.tracker], single=True).get(ns.tracker, {})
    runs = [{ns.tracker: {**base, ns.param: v}} for v in values]
    for p in runs:
        check_trackers([ns.tracker], p)
    run_kwargs = _run_kwargs(ns)
    out = _run_folder(ns)
    by_value = []
    with a.progress(_suite_frames(ns.suite) * len(values) * ns.seeds,
                    f"sweep {ns.param}") as bar:
        for v, p in zip(values, runs, strict=True):
            sub = out / f"sweep_{ns.tracker.replace(':', '.')}_{ns.param}_{v}"
            by_value.append(bench(ns.suite, [ns.tracker], ns.jobs, sub, ns.resume, p,
                                  progress=bar.update, force=ns.force, status=_running(bar),
                                  **run_kwargs))
    table, fig3 = tables.figure3(ns.tracker, ns.param, values, by_value)
    with outputs.atomic(out / "figure3.json") as tmp:
        tmp.write_text(strict_json.dumps({"tracker": ns.tracker, "param": ns.param,
                                   "suite": ns.suite, **fig3}, indent=1))
    with outputs.atomic(out / "figure3.png") as tmp:
        tables.plot_figure3(ns.param, fig3, tmp)
    print(table)
    print(f"\nwrote {out / 'figure3.png'}, {out / 'figure3.json'}")
    return 0


def stress(ns: argparse.Namespace) -> int:
    from handsim.eval.bench import report, results
    from handsim.eval.bench import stress as st
    from handsim.eval.bench.runner import bench
    from handsim.world.scenario import load_scenario

    trackers = a.tracker_list(ns.trackers)
    params = a.tracker_params(ns.params, trackers)
    axes = [st.parse_factor(f) for f in ns.factor]
    base = load_scenario(ns.base)
    points = st.grid(base, axes)
    ns.suite = ns.base
    out = _run_folder(ns)
    frames = sum(s.frames for _, s in points) * ns.seeds
    with a.progress(frames, f"stress {base.name}") as bar:
        res = bench([s for _, s in points], trackers, ns.jobs, out, ns.resume, params,
                    progress=bar.update, force=ns.force, name=f"stress:{base.name}",
                    status=_running(bar), **_run_kwargs(ns))
    table = st.curves(res, points)
    breaks = st.breaking_points(axes, table, trackers)
    doc = {"base": base.name, "factors": [{"name": n, "values": v} for n, v in axes],
           "trackers": trackers, "criterion": ns.criterion, "seeds": ns.seeds,
           "break_share": st.BREAK_SHARE, "points": table, "breaking_points": breaks}
    with outputs.atomic(out / "stress.json") as tmp:
        tmp.write_text(strict_json.dumps(doc, indent=1))
    title = (f"{base.name}, {ns.seeds} seed{'s' if ns.seeds > 1 else ''} a point, "
             f"{ns.criterion} criterion, 95 % bands")
    with outputs.atomic(out / "stress.png") as tmp:
        st.plot(axes, table, trackers, title, tmp)
    text = st.summary(axes, breaks, trackers)
    page = report.write(out / results.REPORT_HTML,
                        report.stress_page(res, doc, text, out, "stress.png"))
    print(text)
    _say_failures(res)
    print(f"\nwrote {out / 'stress.json'}, {out / 'stress.png'}, {out / 'results.json'}, "
          f"{page}")
    return 0


def add_parsers(sub) -> None:
    import tracker

    b = sub.add_parser("bench", help="score trackers on a suite (the paper's Table 2)")
    b.add_argument("--trackers", default=None,
                   help="comma-separated tracker names or import paths (mypkg.mymod:MyTracker);"
                   f" default: {','.join(tracker.BENCH)}, or none with --results")
    b.add_argument("--results", action="append", default=None, metavar="DIR",
                   help="also score the result files in DIR (one per sequence, SEQ.txt, as OTB "
                   "and GOT-10k toolkits write them; the folder's name names the tracker); "
                   "may be given more than once")
    a.run_options(b)
    b.add_argument("--baseline", default=None,
                   help="a saved results.json to compare with; exit 1 on a regression")
    b.add_argument("--tolerance", type=a.non_negative, default=0,
                   help="tracked frames a total or a type may drop without failing (default 0)")
    b.add_argument("--junit", default=None, help="also write a JUnit XML report (.xml)")
    a.plate_options(b)
    b.set_defaults(func=bench)
    w = sub.add_parser("sweep", help="one tracker parameter over values (the paper's Figure 3)")
    w.add_argument("tracker", help="a tracker name or import path, such as htfoa")
    w.add_argument("param", help="a parameter of that tracker, such as n_nby")
    w.add_argument("values", help="comma-separated values, such as 5,10,15,20,25")
    a.run_options(w)
    w.set_defaults(func=sweep)
    st = sub.add_parser("stress", help="tracked share against a factor (robustness curves)")
    st.add_argument("--trackers", default=",".join(tracker.BENCH),
                    help="comma-separated tracker names or import paths")
    st.add_argument("--base", default="quick/001", help="the scenario to vary (default "
                    "quick/001)")
    st.add_argument("--factor", action="append", required=True,
                    help="NAME=LOW:HIGH:COUNT or NAME=V1,V2,...; twice for a 2-D grid (factors:"
                    f" {', '.join(FACTORS)})")
    a.run_options(st)
    st.set_defaults(func=stress, out="stress")
    for action in st._actions:  # stress writes to ./stress by default, not ./results
        if action.dest == "out":
            action.default, action.help = "stress", "output folder (default: ./stress)"
        if action.dest == "suite":
            action.help = argparse.SUPPRESS
