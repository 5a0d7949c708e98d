"""A twin's light, colour, noise, blur and room, measured from a clip's frames: each measure on
synthetic frames of known noise, blur, cast and brightness; the inversions through the
simulator's response; and (slow) the stored calibration against the simulator itself, and a
simulated clip's keys measured back."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from handsim.eval.twin import photometry as ph
from handsim.eval.twin import picture as pic
from handsim.eval.twin import refine, shutter
from handsim.eval.twin import response as rs
from handsim.eval.twin.clip import RealClip
from handsim.world.chromaticity import chromaticity
from handsim.world.lighting import smoothstep

SKIN = (200, 140, 110)  # on the skin locus (r 0.44, g 0.31)


def _texture(h: int = 120, w: int = 160, sigma: float = 1.5) -> np.ndarray:
    """A grey texture with features of about ``sigma`` px, mean 128 [DN], float32."""
    noise = np.random.default_rng(5).normal(0, 1, (h, w)).astype(np.float32)
    t = cv2.GaussianBlur(noise, (0, 0), sigma)
    return (128 + 40 * t / t.std()).astype(np.float32)


def _clip(frames, boxes, fps: float = 30.0) -> RealClip:
    """A RealClip of ``frames`` with the hand in ``boxes`` (x, y, w, h; None: not seen)."""
    box = np.array([np.full(4, np.nan) if b is None else np.asarray(b, float) for b in boxes])
    centre = box[:, :2] + box[:, 2:] / 2
    visible = np.array([0.0 if b is None else 1.0 for b in boxes])
    return RealClip("synthetic", "synthetic", fps, tuple(frames), centre, box, visible, None)


def _room_frame(level: float = 140.0, noise: float = 0.0, cast=(1.0, 1.0, 1.0), seed: int = 0
                ) -> np.ndarray:
    """A flat neutral room at ``level`` [DN], tinted per channel by ``cast``, with noise of
    std ``noise`` [DN] drawn from ``seed``."""
    f = np.full((480, 640, 3), level, np.float64) * np.asarray(cast)
    f = f + np.random.default_rng(seed).normal(0, noise, f.shape) if noise else f
    return np.clip(np.round(f), 0, 255).astype(np.uint8)


def _with_hand(frame: np.ndarray, box) -> np.ndarray:
    x, y, w, h = (int(v) for v in box)
    out = frame.copy()
    out[y:y + h, x:x + w] = SKIN
    return out


# -- measures on synthetic frames -------------------------------------------------------------
@pytest.mark.parametrize("sigma", [0.8, 1.5, 2.5])
def test_noise_mid_reads_the_temporal_noise_of_a_still_flat_grey(sigma):
    rng = np.random.default_rng(1)
    greys = [np.round(rng.normal(128.0, sigma, (480, 640))).astype(np.uint8) for _ in range(6)]
    rounded = np.sqrt(sigma**2 + 1 / 12)  # whole DN add a uniform rounding error
    assert pic.noise_mid(greys) == pytest.approx(rounded, rel=0.08)


def test_noise_mid_is_none_without_mid_grey_blocks():
    assert pic.noise_mid([cv2.cvtColor(_room_frame(30.0, 1.0), cv2.COLOR_RGB2GRAY)] * 3) is None


def test_smear_width_grows_with_a_box_blur_along_the_motion_only():
    t = _texture(sigma=2.0)
    along = [pic.smear_width(cv2.blur(t, (k, 1)), np.array([1.0, 0.0])) for k in (1, 5, 9, 13)]
    assert np.all(np.diff(along) > 0.3), along
    across = pic.smear_width(cv2.blur(t, (9, 1)), np.array([0.0, 1.0]))
    assert across < along[0] + 0.2 < along[2]


def test_blockiness_sees_a_jpeg_grid_and_none_without_compression():
    frame = cv2.cvtColor(np.clip(_texture(240, 320, 3.0), 0, 255).astype(np.uint8),
                         cv2.COLOR_GRAY2RGB)
    coarse = cv2.imdecode(cv2.imencode(".jpg", frame, [cv2.IMWRITE_JPEG_QUALITY, 20])[1], 1)
    fine = cv2.imdecode(cv2.imencode(".jpg", frame, [cv2.IMWRITE_JPEG_QUALITY, 75])[1], 1)
    plain, q20, q75 = (pic.blockiness(cv2.cvtColor(f, cv2.COLOR_BGR2GRAY))
                       for f in (frame, coarse, fine))
    assert plain < 1.02 and 1.05 < q75 < q20


def test_scene_colour_reads_the_room_away_from_hand_and_person():
    room = _room_frame(120.0, cast=(1.2, 1.0, 0.8))
    hand = (300, 100, 80, 100)
    frame = _with_hand(room, hand)
    face = np.array([100.0, 60.0, 60.0, 70.0])
    frame[30:480, 40:220] = 255  # the person under the face (and hair above it): left out
    grey, rgb = pic.scene_colour(frame, hand, face)
    assert grey == pytest.approx(cv2.cvtColor(room[:1, :1], cv2.COLOR_RGB2GRAY)[0, 0], abs=0.6)
    assert rgb == pytest.approx([144, 120, 96], abs=0.6)


def test_scene_colour_tells_no_light_colour_from_a_coloured_backdrop_alone():
    teal = np.full((480, 640, 3), (60, 170, 140), np.uint8)
    grey, rgb = pic.scene_colour(teal, None)
    assert grey > 100 and np.isnan(rgb).all()


def test_hand_rgb_reads_the_skin_not_the_background_between_the_fingers():
    frame = _room_frame(60.0)
    x, y = 200, 100
    frame[y:y + 120, x:x + 120] = SKIN
    frame[y:y + 120, x + 50:x + 56] = (60, 60, 60)  # a gap between two fingers
    assert pic.hand_rgb(frame, (x, y, 120, 120)) == pytest.approx(SKIN, abs=0.5)


def test_brightness_ratios_follow_the_light_not_an_arm_crossing():
    base = _room_frame(140.0)
    greys = []
    light = [1.0] * 14 + [0.8] * 6
    for k, level in enumerate(light):
        f = np.clip(base * level, 0, 255).astype(np.uint8)
        f[:, 30 * k:30 * k + 120] = 40  # an arm sweeping over a fifth of the frame
        greys.append(cv2.cvtColor(f, cv2.COLOR_RGB2GRAY))
    ratios = pic.brightness_ratios(greys, [None] * len(light))
    assert ratios / ratios[0] == pytest.approx(light, abs=0.01)


def test_ramp_fit_finds_the_lights_change_and_its_span():
    t = np.linspace(0, 1, 101)
    series = 1.0 - 0.4 * smoothstep((t - 0.3) / 0.3)
    start, end, span, fitted = pic.ramp_fit(series)
    assert (start, end) == pytest.approx((1.0, 0.6), abs=1e-6)
    assert span == pytest.approx((0.3, 0.6))
    assert fitted == pytest.approx(series, abs=1e-6)


def test_corner_density_counts_corners_outside_the_boxes_only():
    grey = np.full((240, 320), 100, np.uint8)
    board = (np.indices((80, 80)).sum(0) // 10 % 2 * 150).astype(np.uint8)
    grey[20:100, 20:100] = board
    assert pic.corner_density(grey, [(20, 20, 80, 80)]) == 0.0
    assert pic.corner_density(grey, [(200, 100, 50, 50)]) > 0.2


# -- inversions ---------------------------------------------------------------------------------
def test_invert_takes_the_top_of_a_flat_run_and_holds_the_ends():
    xs, ys = (0.0, 0.2, 0.4, 0.7, 1.0), (0.0, 0.0, 0.0, 0.5, 0.8)
    assert rs.invert(0.0, xs, ys) == 0.4
    assert rs.invert(0.65, xs, ys) == pytest.approx(0.85)
    assert rs.invert(2.0, xs, ys) == 1.0


@pytest.mark.parametrize("kelvin", [3000.0, 4800.0, 6000.0])
def test_temperature_for_inverts_the_simulators_cast(kelvin):
    temps, casts = zip(*rs.CAST_TABLE, strict=True)
    r, g, b = rs.DRAWN_ROOM.rgb
    picture = np.array([r, g, b * np.exp(np.interp(kelvin, temps, casts))])
    assert ph.temperature_for(picture) == pytest.approx(kelvin, abs=1.0)


def test_noise_rows_run_from_the_coarsest_compression_to_none():
    assert rs.noise_row(0) == pytest.approx(rs.NOISE_TABLE[0])
    assert rs.noise_row(75) == pytest.approx(rs.NOISE_TABLE[75])
    between = 0.2 * np.asarray(rs.NOISE_TABLE[90]) + 0.8 * np.asarray(rs.NOISE_TABLE[0])
    assert rs.noise_row(98) == pytest.approx(between)


def test_exposure_for_recovers_the_shutter_from_widths_against_speeds():
    speeds = np.r_[np.full(6, 0.5), np.linspace(2, 16, 20)]
    widths = 1.9 + rs.SMEAR_PER_PX * 0.6 * np.where(speeds < 2, 0, speeds)
    assert shutter.exposure_for(widths, speeds) == pytest.approx(0.6, abs=1e-6)
    assert shutter.exposure_for(widths[:9], speeds[:9]) is None  # 3 moving frames


# -- photometry of a whole clip ---------------------------------------------------------------
def _moving_hand_clip(levels, noise=1.0, cast=(1.0, 1.0, 1.0), fps=30.0):
    frames, boxes = [], []
    for k, level in enumerate(levels):
        box = (100 + 6 * k, 200, 90, 110)
        frames.append(_with_hand(_room_frame(level, noise, cast, seed=k), box))
        boxes.append(box)
    return _clip(frames, boxes, fps)


def test_photometry_gives_scenario_keys_within_their_bounds():
    tables, notes = ph.photometry(_moving_hand_clip([130.0] * 24), face_box=None)
    assert tables["camera"]["auto_exposure"] is False
    gains, shape = zip(*rs.GAIN_SHAPE, strict=True)
    made = rs.invert(130 / rs.DRAWN_ROOM.grey, gains, shape)
    assert tables["lighting"]["gain"] == pytest.approx(made, rel=0.02)
    assert "gain_end" not in tables["lighting"]
    assert 0 <= tables["camera"]["noise_sigma"] <= 20
    r, g = chromaticity(np.asarray(tables["person"]["skin_rgb"]))
    assert 0.36 <= r <= 0.56 and 0.27 <= g <= 0.37
    assert any("no face" in n for n in notes)


def test_photometry_finds_a_change_of_the_light_and_leaves_out_blank_frames():
    levels = [150.0] * 12 + [90.0] * 12
    clip = _moving_hand_clip(levels)
    clip = _clip([*clip.frames, np.zeros((480, 640, 3), np.uint8)], [*clip.box, None])
    tables, notes = ph.photometry(clip, face_box=(400, 60, 80, 90))
    light = tables["lighting"]
    assert light["gain_end"] < 0.7 * light["gain"]
    assert light["change_span"][0] < 0.5 < light["change_span"][1]
    assert any("1 blank frames" in n for n in notes)


def test_photometry_clamps_out_of_range_values_with_a_note():
    tables, notes = ph.photometry(_moving_hand_clip([252.0] * 12, fps=240.0), (0, 0, 9, 9))
    assert tables["camera"]["fps"] == 120.0
    assert any(n.startswith("camera.fps: measured 240") for n in notes)
    assert tables["lighting"]["gain"] == 2.0
    assert any("brighter" in n for n in notes)


def test_photometry_reads_a_warm_light_from_a_warm_room():
    warm = tuple(rs.white_gains(3200.0)[0] / rs.white_gains(5500.0)[0])
    cold, _ = ph.photometry(_moving_hand_clip([130.0] * 12, cast=(0.95, 1.0, 1.05)), (0, 0, 9, 9))
    hot, _ = ph.photometry(_moving_hand_clip([130.0] * 12, cast=warm), (0, 0, 9, 9))
    assert hot["lighting"]["temperature_k"] < 4000 < 6000 < cold["lighting"]["temperature_k"]


def test_a_hand_too_small_to_smear_gives_no_shutter_but_a_note():
    levels = [130.0] * 12
    frames = [_with_hand(_room_frame(v, 1.0, seed=k), (100 + 6 * k, 200, 50, 60))
              for k, v in enumerate(levels)]
    clip = _clip(frames, [(100 + 6 * k, 200, 50, 60) for k in range(12)])
    tables, notes = ph.photometry(clip, (0, 0, 9, 9))
    assert "exposure" not in tables["camera"]
    assert any("too small" in n for n in notes)


def test_the_twin_keeps_its_geometry_over_the_measures_and_takes_their_skin():
    twin = {"frames": 3, "person": {"skin_rgb": [1, 2, 3], "sex": "male"},
            "scene": {"face": False}, "camera": {"fps": 25.0}}
    tables = {"person": {"skin_rgb": [200, 150, 120]}, "scene": {"clutter": 3, "face": True},
              "camera": {"fps": 30.0, "noise_sigma": 1.0}, "lighting": {"gain": 0.5}}
    merged = refine.under(twin, tables)
    assert merged["person"] == {"skin_rgb": [200, 150, 120], "sex": "male"}
    assert merged["scene"] == {"clutter": 3, "face": False}
    assert merged["camera"] == {"fps": 25.0, "noise_sigma": 1.0}
    assert merged["lighting"] == {"gain": 0.5} and twin["camera"] == {"fps": 25.0}


def test_a_hand_brighter_than_the_light_allows_raises_the_light():
    lighting, notes = {"gain": 0.5, "gain_end": 0.4}, []
    skin = refine.within_reach(np.array([306.0, 204.0, 153.0]), lighting, notes)
    assert skin == pytest.approx([255, 170, 127.5])
    assert lighting == pytest.approx({"gain": 0.6, "gain_end": 0.48})
    assert len(notes) == 1 and "by 1.20" in notes[0]
    assert refine.within_reach(np.array([200.0, 150.0, 120.0]), lighting, notes)[0] == 200.0


def test_slope_is_the_smears_growth_with_speed():
    speeds = np.array([0.5, 1.0, 3.0, 6.0, 9.0, np.nan])
    assert refine.slope(1.5 + 0.12 * speeds, speeds) == pytest.approx(0.12)
    assert np.isnan(refine.slope(np.ones(3), np.full(3, 4.0)))


def test_summary_reads_the_room_the_hand_and_the_noise():
    boxes = [(100 + 6 * k, 200, 90, 110) for k in range(8)]
    frames = [_with_hand(_room_frame(120.0, 1.0, seed=k), b) for k, b in enumerate(boxes)]
    got = pic.summary([*frames, np.zeros_like(frames[0])], [*boxes, None])
    assert got["level"] == pytest.approx(120.0, abs=0.2)
    assert got["rgb"] == pytest.approx([120.0] * 3, abs=0.2)
    assert got["hand"] == pytest.approx(SKIN, abs=0.5)
    assert got["noise"] == pytest.approx(np.sqrt(0.299**2 + 0.587**2 + 0.114**2), rel=0.25)
    assert got["block"] < 1.1


def _wave(n: int) -> list[list[float]]:
    """A wrist waving across the room at 0-13 px a frame."""
    t = np.arange(n)
    return np.stack([320 + 120 * np.sin(2 * np.pi * t / 90) + 40 * np.sin(2 * np.pi * t / 37),
                     330 + 50 * np.sin(2 * np.pi * t / 70 + 2)], 1).tolist()


@pytest.mark.slow
def test_photometry_reads_back_the_keys_a_simulated_clip_was_made_with():
    geometry = {"frames": 120, "seed": 3, "person": "wei", "scene": {"hand_length_px": 240.0},
                "motion": {"kind": "replay", "path": _wave(120)}}
    made = {"lighting": {"gain": 0.6, "temperature_k": 3500.0, "drift": 0.0},
            "camera": {"auto_exposure": False, "noise_sigma": 1.5, "exposure": 0.7}}
    frames, box, centre, seen = rs.rendered({**geometry, **made})
    clip = RealClip("simulated", "simulated", 30.0, tuple(frames), centre, box, seen, None)
    tables, notes = ph.photometry(clip, twin=geometry)
    assert tables["lighting"]["gain"] == pytest.approx(0.6, rel=0.08)
    assert tables["lighting"]["temperature_k"] == pytest.approx(3500.0, abs=350)
    assert tables["camera"]["noise_sigma"] == pytest.approx(1.5, rel=0.15)
    assert tables["camera"]["exposure"] == pytest.approx(0.7, abs=0.15)
    assert tables["camera"]["jpeg_quality"] == 0


# -- the calibration, measured again on the simulator (slow) -----------------------------------
# ``pytest tests/handsim/eval/twin/test_photometry.py -m slow -s -k calibration`` prints each
# table as measured now, the form handsim/eval/twin/response.py stores it in.
CAST = (("wei", 0), ("mei", 1), ("jun", 2), ("lin", 3))  # (person, seed) of each render
SIDE, FRONT = (120.0, 450.0), (250.0, 330.0)  # the wrist held low at the side; before the body


def _render(frames, person, seed, path=None, lighting=None, camera=None, scene=None, curl=None):
    """(frames, keypoint boxes, centroids, visible) of a replay under the given tables, with
    automatic exposure off, no drift and (unless given) no noise."""
    path = [list(FRONT)] * frames if path is None else [[float(x), float(y)] for x, y in path]
    motion = {"kind": "replay", "path": path}
    if curl is not None:
        motion["curl"] = [[curl] * 5] * frames
    return rs.rendered({"frames": frames, "seed": seed, "person": person, "motion": motion,
                        "lighting": {"drift": 0.0, **(lighting or {})},
                        "camera": {"auto_exposure": False, "noise_sigma": 0.0, **(camera or {})},
                        "scene": scene or {}})


def _room(person, seed, lighting=None, scene=None):
    """The drawn room's (grey, near-grey rgb) with the hand at the side, the person left out."""
    from tracker.face import FaceCascade

    frames, box, _, _ = _render(2, person, seed, [SIDE] * 2, lighting, scene=scene)
    face = FaceCascade().find(_render(2, person, seed, [SIDE] * 2, scene=scene)[0][-1])
    return frames[-1], box[-1], face, pic.scene_colour(frames[-1], box[-1], face)


def _gain_shape():
    grey = {g: np.median([_room(p, s, {"gain": g})[3][0] for p, s in CAST])
            for g, _ in rs.GAIN_SHAPE}
    return tuple((g, round(float(v / grey[1.0]), 4)) for g, v in grey.items()), grey[1.0]


def _hand_transfer():
    from handsim.world.scenario import load_people

    people = load_people()
    ratios = []
    for p, s in CAST:
        for curl in (0.0, 0.5, 1.0):
            frames, box, _, _ = _render(2, p, s, lighting={"temperature_k": 5500.0}, curl=curl)
            ratios.append(pic.hand_rgb(frames[-1], box[-1]) / np.asarray(people[p].skin_rgb))
    return tuple(np.round(np.median(ratios, axis=0), 3).tolist())


def _noise_table():
    table = {}
    for q in rs.NOISE_TABLE:
        row = []
        for sigma in rs.NOISE_SIGMAS:
            mids = [pic.noise_mid([pic.grey(f) for f in _render(
                12, p, s, camera={"noise_sigma": sigma, "jpeg_quality": q})[0]])
                for p, s in CAST[:3]]
            found = [m for m in mids if m is not None]  # none: no still block that noisy
            row.append(round(float(np.median(found)), 3) if found else float("nan"))
        table[q] = tuple(row)
    return table


def _block_table():
    return tuple((q, round(float(np.median([pic.blockiness(pic.grey(_render(
        2, p, s, camera={"jpeg_quality": q})[0][-1])) for p, s in CAST])), 3))
        for q, _ in rs.BLOCK_TABLE)


def _smear():
    """(still width, widening per px of smear) of hands 120 and 200 px long waving at 0-16
    px a frame, at exposures 0-1."""
    t = np.arange(40)
    period = 2 * np.pi * 150 / 25.0
    path = np.stack([320 + 150 * np.sin(2 * np.pi * t / period),
                     330 + 40 * np.sin(np.pi * t / period)], 1)
    still, moving = [], []
    for e in (0.0, 0.25, 0.5, 0.75, 1.0):
        for (p, s), length in zip(CAST, (120, 200, 120, 200), strict=True):
            frames, box, centre, seen = _render(40, p, s, path, camera={
                "exposure": e, "noise_sigma": 0.38}, scene={"hand_length_px": length})
            _, widths, speeds = shutter.smears([pic.grey(f) for f in frames], box, centre, seen)
            fast = speeds >= shutter.BLUR_SPEEDS[0]
            still += widths[fast].tolist() if e == 0 else []
            moving += list(zip(widths[fast], e * speeds[fast], strict=True)) if e else []
    base = float(np.median(still))
    w, smear = np.array(moving).T
    return round(base, 3), round(float(np.sum((w - base) * smear) / np.sum(smear**2)), 4)


def _slope_shape():
    """How fast the smear widens with speed at each exposure, over its rate at exposure 1: a
    hand 240 px long waving (:func:`_wave`)."""
    rates = {}
    for e, _ in rs.SLOPE_SHAPE:
        frames, box, centre, seen = _render(120, "wei", 3, _wave(120), camera={
            "exposure": e, "noise_sigma": 0.38}, scene={"hand_length_px": 240.0})
        _, widths, speeds = shutter.smears([pic.grey(f) for f in frames], box, centre, seen)
        rates[e] = refine.slope(widths, speeds)
    return tuple((e, round((r - rates[0.0]) / (rates[1.0] - rates[0.0]), 3))
                 for e, r in rates.items())


def _cast_table():
    casts = {t: np.median([np.log(rgb[2] / rgb[0]) for p, s in CAST
                           for rgb in [_room(p, s, {"temperature_k": t})[3][1]]])
             for t, _ in rs.CAST_TABLE}
    return tuple((t, round(float(c - casts[5500.0]), 3)) for t, c in casts.items())


def _azimuth_table():
    from handsim.io.plate import light_azimuth

    rows = []
    for az, _ in rs.AZIMUTH_TABLE:
        reads = []
        for p, s in CAST:
            frame, _, face, _ = _room(p, s, {"azimuth_deg": az})
            if face is not None:
                reads.append(light_azimuth(frame, face))
        rows.append((az, round(float(np.median(reads)), 1)))
    return tuple(rows)


def _clutter_table():
    rows = []
    for c, _ in rs.CLUTTER_TABLE:
        dens = []
        for p, s in CAST:
            frame, box, face, _ = _room(p, s, scene={"clutter": c})
            dens.append(pic.corner_density(pic.grey(frame), [box, face]))
        rows.append((c, round(float(np.median(dens)), 3)))
    return tuple(rows)


def _close(measured, stored, rel=0.03, abs_=0.02):
    a, b = np.asarray(measured, float), np.asarray(stored, float)
    return a.shape == b.shape and np.allclose(a, b, rtol=rel, atol=abs_)


@pytest.mark.slow
@pytest.mark.parametrize("table", ["gain", "room", "cast", "hand", "noise", "block", "smear",
                                   "slope", "azimuth", "clutter"])
def test_calibration_is_the_simulators(table):
    """The stored responses are what the simulator answers now (a change to its light, sensor,
    blur or room that moves them asks for them to be measured again)."""
    if table in ("gain", "room"):
        shape, grey = _gain_shape()
        rgb = np.median([_room(p, s, {"temperature_k": 5500.0})[3][1] for p, s in CAST], 0)
        print(f"\nGAIN_SHAPE = {shape}\nDRAWN_ROOM = Room({grey:.1f}, "
              f"{tuple(np.round(rgb, 1).tolist())})")
        ok = _close(shape, rs.GAIN_SHAPE) if table == "gain" else _close(
            [grey, *rgb], [rs.DRAWN_ROOM.grey, *rs.DRAWN_ROOM.rgb], abs_=1.0)
    else:
        measure, stored = {
            "hand": (_hand_transfer, rs.HAND_TRANSFER), "noise": (_noise_table, rs.NOISE_TABLE),
            "block": (_block_table, rs.BLOCK_TABLE),
            "smear": (_smear, (rs.SMEAR_BASE_PX, rs.SMEAR_PER_PX)),
            "slope": (_slope_shape, rs.SLOPE_SHAPE), "cast": (_cast_table, rs.CAST_TABLE),
            "azimuth": (_azimuth_table, rs.AZIMUTH_TABLE),
            "clutter": (_clutter_table, rs.CLUTTER_TABLE)}[table]
        got = measure()
        print(f"\n{table}: {got}")
        ok = (all(_close(np.nan_to_num(got[q], nan=stored[q][-1]), stored[q], abs_=0.05)
                  for q in stored) if table == "noise"
              else _close(got, stored, abs_=1.0 if table == "azimuth" else 0.02))
    assert ok
