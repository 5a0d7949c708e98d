"""One round of a twin measured as its clip was (:func:`refine`).

The twin, drawn with the keys measured from the clip, is rendered at exposures 0 and 1 and
measured with the same functions (:func:`handsim.eval.twin.picture.summary`); what still
differs from the clip corrects the keys, each in proportion (the picture is linear in them
below clipping): the room's brightness (``lighting.gain``), its colour (``temperature_k``), the
skin (``person.skin_rgb``), the compression and the noise (``camera.jpeg_quality``,
``noise_sigma``). The shutter (``camera.exposure``) is read between the two renders: how much
faster the clip's smear widens with the hand's speed than the twin's at exposure 0, over how
much faster the twin's widens from exposure 0 to 1, on the same frames, so that the hand's
posture and turn as it moves, the same in both, drop out; through the simulator's own curve of
that share against the exposure (:data:`~handsim.eval.twin.response.SLOPE_SHAPE`). What the
calibration's mean room and response cannot know (this twin's wall paint, its user's shirt and
arm, its hand's moves) is then the twin's own.
"""

from __future__ import annotations

import numpy as np

from handsim.eval.twin import picture as pic
from handsim.eval.twin import response as rs
from handsim.eval.twin import shutter
from handsim.eval.twin.fit import onto_skin_locus
from handsim.world.settings import CameraConfig, Lighting

#: The twin's smear must widen at least this much faster per px/frame of speed at exposure 1
#: than at 0 [px per px/frame] for the clip's to be read between them.
MIN_SLOPE_RISE = 0.02
#: How the note on a light raised for the hand's sake begins.
RAISED = "the hand is brighter than the scene's light makes a skin: the light raised"


def under(twin: dict, tables: dict) -> dict:
    """The ``twin``'s scenario with the measured ``tables`` under its own keys, but the
    measured skin over the twin's."""
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in twin.items()}
    for key, table in tables.items():
        mine = out.get(key)
        if not isinstance(mine, dict):
            out[key] = table if mine is None else mine
        else:
            out[key] = {**mine, **table} if key == "person" else {**table, **mine}
    return out


def slope(widths: np.ndarray, speeds: np.ndarray) -> float:
    """How fast the smear width grows with the hand's speed [px per px/frame]: the least
    squares line's slope (NaN with fewer than two speeds)."""
    ok = np.isfinite(widths) & np.isfinite(speeds)
    v, w = speeds[ok], widths[ok]
    if len(v) < 2 or np.ptp(v) == 0:
        return float("nan")
    return float(np.sum((v - v.mean()) * (w - w.mean())) / np.sum((v - v.mean()) ** 2))


def refine(clip, tables: dict, twin: dict, face, notes: list[str]) -> dict:
    """``tables`` corrected by one round on the ``twin`` scenario (its geometry), against
    ``clip`` (``face``: its face box, or None)."""
    scenario = under(twin, tables)
    real = pic.summary(list(clip.frames), _boxes(clip.box, clip.visible), face)
    renders = [rs.rendered({**scenario, "camera": {**scenario.get("camera", {}), "exposure": e}})
               for e in (0.0, 1.0)]
    frames, box, _, visible = renders[0]
    sim = pic.summary(frames, _boxes(box, visible), face)
    out = {k: dict(v) for k, v in tables.items()}
    _light_and_skin(out, real, sim, notes)
    _sensor(out["camera"], real, sim, notes)
    if real["noise"] == 0 and out["lighting"].get("drift"):
        out["lighting"]["drift"] = 0.0
        notes.append("the clip's still blocks do not change at all (its codec keeps them): the "
                     "twin's light does not wander either (drift 0)")
    camera = out["camera"]
    found = _exposure(clip, renders, notes)
    if found is not None:
        camera["exposure"] = rs.bounded(CameraConfig, "exposure", found, notes)
    return out


def _light_and_skin(out: dict, real: dict, sim: dict, notes: list[str]) -> None:
    """The light's level and colour and the skin corrected in ``out`` by what the twin's
    picture (``sim``) still lacks against the clip's (``real``)."""
    light = out["lighting"]
    level = real["level"] / sim["level"] if sim["level"] > 0 else 1.0
    for key in ("gain", "gain_end"):
        if key in light:
            light[key] = rs.bounded(Lighting, key, light[key] * level, notes)
    wb_before = rs.white_gains(light["temperature_k"])[0]
    if np.all(np.isfinite([*real["rgb"], *sim["rgb"]])):
        light["temperature_k"] = _temperature(light["temperature_k"], real["rgb"], sim["rgb"])
    if "person" in out and np.all(np.isfinite([*real["hand"], *sim["hand"]])):
        wb_change = rs.white_gains(light["temperature_k"])[0] / wb_before
        skin = np.asarray(out["person"]["skin_rgb"], np.float64) * real["hand"] / (
            np.maximum(sim["hand"], 1e-6) * level * wb_change)
        out["person"]["skin_rgb"] = list(onto_skin_locus(within_reach(skin, light, notes)))


def _sensor(camera: dict, real: dict, sim: dict, notes: list[str]) -> None:
    """Compression and noise corrected in ``camera``: the quality moved along the simulator's
    blockiness slope (BLOCK_TABLE) by the twin's excess of block edges; the noise_sigma to the
    one whose tabulated reading at the new quality is the twin's present one's times the
    clip's over the twin's (a codec that left no noise in still blocks: the first reading)."""
    q = camera.get("jpeg_quality", 0)
    if q:
        quality, grids = zip(*rs.BLOCK_TABLE, strict=True)
        rate = float(np.interp(q, quality[1:], np.diff(grids) / np.diff(quality)))
        moved = int(round(min(max(q + (real["block"] - sim["block"]) / rate, 1), 100)))
        # Above the table's last quality no grid is seen: the same picture as no compression,
        # without an encode and decode every frame (10 ms at 640x480).
        camera["jpeg_quality"] = 0 if moved > quality[-1] else moved
    if "noise_sigma" not in camera or real["noise"] is None:
        return
    now = float(np.interp(camera["noise_sigma"], rs.NOISE_SIGMAS, rs.noise_row(q)))
    wanted = now * real["noise"] / sim["noise"] if sim["noise"] else real["noise"]
    row = rs.noise_row(camera["jpeg_quality"])
    camera["noise_sigma"] = rs.bounded(CameraConfig, "noise_sigma",
                                       rs.invert(wanted, rs.NOISE_SIGMAS, row), notes)


def within_reach(skin: np.ndarray, lighting: dict, notes: list[str]) -> np.ndarray:
    """``skin`` (3,) brought within 255 by raising the light (``lighting``'s gains, in place)
    where a channel is over it: a hand brighter than the scene's light can make keeps its
    brightness, the room is drawn brighter than measured."""
    if skin.max() <= 255:
        return skin
    raise_by = float(skin.max()) / 255
    for key in ("gain", "gain_end"):
        if key in lighting:
            lighting[key] = rs.bounded(Lighting, key, lighting[key] * raise_by, notes)
    notes[:] = [n for n in notes if not n.startswith(RAISED)]  # a later round's replaces it
    notes.append(f"{RAISED} to keep it (by {raise_by:.2f} in the last round): the room is "
                 "drawn brighter than measured")
    return skin / raise_by


def _boxes(box: np.ndarray, visible: np.ndarray) -> list:
    return [b if v > 0 and np.all(np.isfinite(b)) else None for b, v in zip(box, visible,
                                                                             strict=True)]


def _temperature(kelvin: float, real_rgb: np.ndarray, sim_rgb: np.ndarray) -> float:
    """The temperature that moves the twin's blue-red balance by what it still lacks against
    the clip's, along the simulator's CAST_TABLE."""
    temps, casts = zip(*rs.CAST_TABLE, strict=True)
    now = float(np.interp(kelvin, temps, casts))
    wanted = now + float(np.log(real_rgb[2] / real_rgb[0]) - np.log(sim_rgb[2] / sim_rgb[0]))
    return rs.invert(wanted, temps, casts)


def _exposure(clip, renders, notes: list[str]) -> float | None:
    """The clip's shutter read between the twin's smears at exposures 0 and 1 (see the module
    docstring), on the frames all three measure; None, with a note, where it cannot be."""
    if shutter.too_small(clip, notes):
        return None
    greys = [pic.grey(f) for f in clip.frames]
    measured = [shutter.smears(greys, clip.box, clip.centroid, clip.visible)]
    for frames, box, centroid, visible in renders:
        measured.append(shutter.smears([pic.grey(f) for f in frames], box, centroid, visible))
    common = set.intersection(*(set(m[0].tolist()) for m in measured))
    slopes = []
    for index, widths, speeds in measured:
        sel = np.isin(index, list(common))
        slopes.append(slope(widths[sel], speeds[sel]))
    real, still, open_ = slopes
    if len(common) < shutter.BLUR_MIN_FRAMES or not open_ - still >= MIN_SLOPE_RISE:
        notes.append("the twin's hand smears too little faster at exposure 1 than at 0 over "
                     "the frames both show: the shutter not measured")
        return None
    share = (real - still) / (open_ - still)
    if not 0.0 <= share <= 1.0:
        notes.append(f"the clip's smear widens {share:.2f} times as fast as the twin's from "
                     "exposure 0 to 1: the shutter held at the nearer end")
    exposures, shares = zip(*rs.SLOPE_SHAPE, strict=True)
    return rs.invert(share, exposures, shares)
