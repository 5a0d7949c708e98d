"""Property tests: any scenario file either loads or fails with one clean ScenarioError."""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from handsim.errors import ScenarioError
from handsim.world.scenario import POSTURES, Scenario, load_scenario

KEYS = {
    "": ["frames", "seed", "person", "sleeves", "name", "bogus"],
    "motion": ["kind", "speed", "posture_change", "posture", "posture_interval_s", "pause_s"],
    "lighting": ["gain", "gain_end", "change_span", "drift", "flicker", "temperature_k",
                 "azimuth_deg", "shading"],
    "camera": ["hfov_deg", "noise_sigma", "exposure", "jpeg_quality", "fps"],
    "scene": ["background", "second_person", "skin_object", "clutter", "distance_m"],
    "person": ["sex", "skin_rgb", "hand_length_m", "glasses", "hair_style"],
}
scalars = st.one_of(st.integers(-10**12, 10**12), st.floats(allow_nan=True, allow_infinity=True),
                    st.booleans(), st.sampled_from(["wei", "quick", "slow", "long", "short",
                                                    "office", "none", *POSTURES]),
                    st.text(max_size=8))
values = st.one_of(scalars, st.lists(scalars, max_size=4))


def _toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) \
            else repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + "".join(c if c.isalnum() or c in " _-" else "" for c in v) + '"'
    return "[" + ", ".join(_toml(x) for x in v) + "]"


@st.composite
def documents(draw) -> str:
    lines = []
    for table, keys in KEYS.items():
        chosen = draw(st.dictionaries(st.sampled_from(keys), values, max_size=len(keys)))
        if table:
            if not chosen and draw(st.booleans()):
                continue
            lines.append(f"[{table}]")
        lines += [f"{k} = {_toml(v)}" for k, v in chosen.items()]
    return "\n".join(lines) + "\n"


def _load(path, text: bytes):
    path.write_bytes(text)
    try:
        return load_scenario(path)
    except ScenarioError as exc:
        msg = str(exc)
        assert msg and "\n" not in msg and "Traceback" not in msg
        return None


FUZZ = settings(max_examples=150, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


@FUZZ
@given(doc=documents())
def test_random_scenario_tables_load_or_fail_cleanly(tmp_path, doc):
    s = _load(tmp_path / "s.toml", doc.encode())
    if s is not None:
        assert isinstance(s, Scenario) and 2 <= s.frames and s.type in {
            f"{a}{b}{c}" for a in "01" for b in "01" for c in "01"}


@FUZZ
@given(data=st.binary(max_size=300))
def test_random_bytes_load_or_fail_cleanly(tmp_path, data):
    _load(tmp_path / "s.toml", data)


@FUZZ
@given(frames=st.integers(2, 5000), seed=st.integers(0, 2**31 - 1),
       low=st.floats(0.2, 30), high=st.floats(0.2, 30), gain=st.floats(0.1, 2.0))
def test_valid_values_load_and_reversed_ranges_are_refused(tmp_path, frames, seed, low, high,
                                                           gain):
    doc = (f'frames = {frames}\nseed = {seed}\nperson = "wei"\n[motion]\n'
           f"posture_interval_s = [{low!r}, {high!r}]\n[lighting]\ngain = {gain!r}\n")
    s = _load(tmp_path / "s.toml", doc.encode())
    if low <= high:
        assert s is not None and s.frames == frames and s.motion.posture_interval_s == (low, high)
    else:
        assert s is None
