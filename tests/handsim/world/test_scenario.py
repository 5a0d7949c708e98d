"""Scenario files: the shipped suites match Table 1, and bad files give clear errors."""

from __future__ import annotations

import collections

import pytest

from handsim.world.scenario import load_scenario, scenario_names

TABLE1 = {"000": (7, 4959), "001": (6, 4756), "010": (4, 2862), "011": (6, 4066),
          "100": (5, 1933), "101": (4, 1692), "110": (2, 582), "111": (8, 3314)}


def test_table1_has_the_papers_sequences_and_frame_totals():
    seqs, frames = collections.Counter(), collections.Counter()
    people = set()
    for name in scenario_names("table1"):
        s = load_scenario(name)
        assert name.startswith(f"table1/{s.type}-")
        seqs[s.type] += 1
        frames[s.type] += s.frames
        people.add((s.person.name, s.person.sex))
    assert {t: (seqs[t], frames[t]) for t in TABLE1} == TABLE1
    assert sum(frames.values()) == 24164
    assert collections.Counter(sex for _, sex in people) == {"female": 2, "male": 2}


def test_quick_and_extra_suites():
    quick = [load_scenario(n) for n in scenario_names("quick")]
    assert sorted(s.type for s in quick) == sorted(TABLE1)
    assert all(250 <= s.frames <= 350 for s in quick)
    extra = {n.split("/")[1] for n in scenario_names("extra")}
    assert {"lighting_change", "low_light", "second_person", "skin_object", "dark_skin"} <= extra


def _write(tmp_path, text):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return p


BASE = 'frames = 20\nperson = "wei"\n'


@pytest.mark.parametrize("text, message", [
    (BASE + "spead = 3\n", r"bad.toml: unknown key 'spead'; allowed keys: .*frames"),
    (BASE + "[motion]\nspeed = \"fast\"\n", r"'motion.speed' must be one of slow, quick"),
    ('frames = 1\nperson = "wei"\n', r"'frames' must be in \[2, 1000000\], got 1"),
    (BASE + "[lighting]\ngain = 9\n", r"'lighting.gain' must be in \[0.1, 2.0\], got 9"),
    ('frames = 20\nperson = "nobody"\n', r"'person' must be one of .*wei"),
    ("frames = [\n", r"bad.toml: not valid TOML"),
    (BASE + "[scene]\nbackground = \"beach\"\n", r"'scene.background' must be 'office'"),
    ('frames = 20\n[person]\nskin_rgb = [40, 200, 60]\n',
     r"bad.toml: person 'inline': .* is not a skin colour.*skin locus"),
])
def test_bad_scenario_files_name_the_file_the_key_and_the_range(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        load_scenario(_write(tmp_path, text))


def test_unknown_names_and_missing_files_are_clear_errors(tmp_path):
    with pytest.raises(ValueError, match="unknown scenario 'quick/999'"):
        load_scenario("quick/999")
    with pytest.raises(ValueError, match="does not exist"):
        load_scenario(tmp_path / "missing.toml")
