"""Error bars and curves: seeds, bootstrap intervals, both criteria, stress, Ray = pool."""

from __future__ import annotations

import json

import numpy as np
import pytest

from handsim.cli import main
from handsim.eval.bench import stress
from handsim.eval.bench.runner import bench
from handsim.eval.scoring import stats


@pytest.fixture
def suite(tiny_suite):
    return tiny_suite("ab", frames=15)


def _runs(tracked):
    """Runs of one tracker on sequences s0, s1, ... with seeds 0, 1, ..."""
    return [{"sequence": f"s{i}", "seed": k, "tracker": "t", "tracked_frames": v}
            for i, row in enumerate(tracked) for k, v in enumerate(row)]


def test_bootstrap_interval_holds_the_share_and_widens_with_disagreement():
    seqs = [{"name": f"s{i}", "type": "000", "frames": 100, "seeds": [0, 1, 2]} for i in range(6)]
    same = stats.shares(_runs([[50, 50, 50]] * 6), seqs, "t")["000"]
    assert same == [0.5, 0.5, 0.5]
    split = stats.shares(_runs([[100, 0, 100], [0, 0, 100], [100, 100, 0]] * 2), seqs, "t")
    share, lo, hi = split["000"]
    assert lo < share < hi and hi - lo > 0.2
    assert split == stats.shares(_runs([[100, 0, 100], [0, 0, 100], [100, 100, 0]] * 2), seqs,
                                 "t")  # a fixed resampling RNG: the same intervals every time
    assert split["total"] == split["000"]


def test_seeds_run_every_scenario_that_many_times(suite, tmp_path):
    res = bench(str(suite), ["camshift"], jobs=1, out=tmp_path / "r", seeds=3)
    seeds = sorted((r["sequence"], r["seed"]) for r in res["runs"])
    assert seeds == [("a", 3), ("a", 4), ("a", 5), ("b", 4), ("b", 5), ("b", 6)]
    assert [s["seeds"] for s in res["sequences"]] == [[3, 4, 5], [4, 5, 6]]
    means = {s: np.mean([r["tracked_frames"] for r in res["runs"] if r["sequence"] == s])
             for s in "ab"}
    assert res["by_type"]["camshift"]["001"] == pytest.approx(means["a"], abs=0.05)
    iv = res["intervals"]["camshift"]["total"]
    assert iv[1] <= iv[0] <= iv[2]
    resumed = bench(str(suite), ["camshift"], jobs=1, out=tmp_path / "r", seeds=3, resume=True)
    assert resumed["runs"] == res["runs"]  # nothing ran again


def test_both_criteria_are_stored_and_hull_is_never_stricter(suite, tmp_path, capsys):
    assert main(["bench", "--suite", str(suite), "--trackers", "htfoa,camshift", "--jobs", "1",
                 "--out", str(tmp_path / "h")]) == 0
    out = capsys.readouterr().out
    assert "(hull criterion)" in out and "95 % bootstrap interval" in out
    res = json.loads((tmp_path / "h" / "results.json").read_text())
    for r in res["runs"]:
        hull, mask = r["criteria"]["hull"], r["criteria"]["mask"]
        assert hull["tracked_frames"] >= mask["tracked_frames"]
        assert r["tracked_frames"] == hull["tracked_frames"]
    assert main(["bench", "--suite", str(suite), "--trackers", "htfoa,camshift", "--jobs", "1",
                 "--out", str(tmp_path / "m"), "--criterion", "mask"]) == 0
    res_m = json.loads((tmp_path / "m" / "results.json").read_text())
    assert [r["tracked_frames"] for r in res_m["runs"]] == [
        r["criteria"]["mask"]["tracked_frames"] for r in res["runs"]]


def test_breaking_point_is_interpolated():
    assert stress.breaking_point([0, 1, 2], [1.0, 0.8, 0.2]) == pytest.approx(1.5)
    assert stress.breaking_point([0, 1], [0.3, 0.1]) == 0
    assert stress.breaking_point([0, 1], [0.9, 0.7]) is None


def test_stress_writes_curves_and_breaking_points(tmp_path, capsys):
    base = tmp_path / "base.toml"
    base.write_text('frames = 12\nseed = 3\nperson = "wei"\n')
    assert main(["stress", "--trackers", "camshift", "--base", str(base), "--factor",
                 "speed_mps=0.2:2.0:3", "--factor", "noise=1,6", "--seeds", "2", "--jobs", "1",
                 "--out", str(tmp_path / "st")]) == 0
    out = capsys.readouterr().out
    assert "falls below 50%" in out and "noise=1:" in out
    doc = json.loads((tmp_path / "st" / "stress.json").read_text())
    assert len(doc["points"]) == 6 and doc["factors"][0]["values"] == [0.2, 1.1, 2.0]
    assert set(doc["breaking_points"]["camshift"]) == {"1", "6"}
    assert (tmp_path / "st" / "stress.png").stat().st_size > 10_000
    assert main(["stress", "--trackers", "camshift", "--base", str(base), "--factor",
                 "speed_mps=0.2:9:3", "--out", str(tmp_path / "bad")]) == 2


@pytest.mark.slow
def test_a_local_ray_gives_the_pool_results(suite, tmp_path):
    pytest.importorskip("ray")
    pool = bench(str(suite), ["htfoa", "camshift"], jobs=2, out=tmp_path / "pool", seeds=2)
    ray = bench(str(suite), ["htfoa", "camshift"], jobs=2, out=tmp_path / "ray", seeds=2,
                executor="ray")

    def scores(res):
        return [{k: v for k, v in r.items() if k != "ms_per_frame"} for r in res["runs"]]

    assert scores(pool) == scores(ray) and pool["intervals"] == ray["intervals"]
