"""A real clip's light, colour, noise, blur and room as scenario keys: what makes a twin's
picture look like the clip's (:func:`photometry`).

Each statistic is measured on the clip's fitted frames as ``handtrack fidelity`` measures it
(:mod:`~handsim.eval.twin.picture`) and inverted through the simulator's own response to the
key that makes it, measured on the simulator (:mod:`~handsim.eval.twin.response`):

- brightness: the room's mean grey away from hand and person -> ``lighting.gain``; its change
  over the clip (the median ratio to a reference frame, robust to the arm) -> ``gain_end`` and
  ``change_span``, its wander -> ``drift``. The twin's camera runs with its automatic exposure
  off, so the picture is as bright as measured and its noise and blur are what was measured:
  what the real camera's exposure, analogue gain and shutter left in the picture;
- the light's colour: the room's near-grey surfaces' blue-red balance ->
  ``lighting.temperature_k``, through the simulator's partial white balance
  (:func:`handsim.world.exposure.white_balance`); the skin: the hand's skin pixels under that
  light -> ``person.skin_rgb`` (a hand brighter than the room's light makes raises the light);
- noise: the meter's ``noise_mid`` -> ``camera.noise_sigma`` at the measured compression;
  compression: the 8x8 grid's edges -> ``camera.jpeg_quality``; the shutter: the hand's smear
  against its speed -> ``camera.exposure`` (:mod:`~handsim.eval.twin.shutter`);
- the key light: the face's left-right shading (:func:`handsim.io.plate.light_azimuth`) ->
  ``lighting.azimuth_deg``; the room: corners away from hand and face -> ``scene.clutter``.

Values outside a key's bounds are clamped, with a note.
"""

from __future__ import annotations

import numpy as np

from handsim.eval.twin import picture as pic
from handsim.eval.twin import response as rs
from handsim.eval.twin import shutter
from handsim.eval.twin.fit import onto_skin_locus
from handsim.eval.twin.refine import refine, within_reach
from handsim.io.plate import light_azimuth
from handsim.world.chromaticity import chromaticity
from handsim.world.settings import CameraConfig, Lighting
from tracker.face import FaceCascade

#: The brightness over the clip is smoothed by a running median of this many frames; a ramp
#: that changes it by LIGHT_CHANGE_MIN of its level or more is kept (``gain_end``).
RATIO_SMOOTH, LIGHT_CHANGE_MIN = 5, 0.1
#: Faces searched on this many frames spread over the clip (0.1-0.3 s a search); one covered
#: by more than FACE_UNDER_HAND of its area by the hand's box is not used. The light's
#: direction and the room's corners are read on ROOM_FRAMES frames.
FACE_SEARCHES, FACE_UNDER_HAND, ROOM_FRAMES = 4, 0.1, 8
#: A green-magenta cast beyond this [log ratio] is more than a colour temperature: noted. The
#: light's colour is read where at least NEUTRAL_FRAMES of the frames show near-grey surfaces.
TINT_NOTE, NEUTRAL_FRAMES = 0.05, 0.5


def temperature_for(rgb: np.ndarray, room: rs.Room = rs.DRAWN_ROOM) -> float:
    """The light's temperature [K] under which the drawn ``room`` shows the blue-red balance of
    the mean colour ``rgb`` (through the simulator's CAST_TABLE)."""
    temps, casts = zip(*rs.CAST_TABLE, strict=True)
    cast = float(np.log(rgb[2] / rgb[0]) - np.log(room.rgb[2] / room.rgb[0]))
    return rs.invert(cast, temps, casts)


def photometry(clip, face_box=None, twin: dict | None = None) -> tuple[dict, list[str]]:
    """The scenario tables that make a twin's picture look like ``clip``'s (a
    :class:`~handsim.eval.twin.clip.RealClip`): ``lighting``, ``camera``, ``scene`` and
    ``person`` (its ``skin_rgb``), and notes on what could not be measured or matched.
    ``face_box`` (x, y, w, h) [px]: the clip's face, where the caller found it; else it is
    searched for here. ``twin``: the twin's scenario mapping without the photometry (its
    geometry), to measure against its own drawn room (:func:`~.response.drawn_room`) and then
    correct by one round on the twin itself (:func:`~.refine.refine`: two renders of it),
    rather than through the calibration's mean room and response alone."""
    notes: list[str] = []
    keep = [k for k, f in enumerate(clip.frames) if not pic.blank(f)]
    if len(keep) < len(clip.frames):
        notes.append(f"{len(clip.frames) - len(keep)} blank frames left out of the light's "
                     "measures")
    if len(keep) < 2:
        return {}, [*notes, "fewer than two frames show the room: nothing measured"]
    frames = [clip.frames[k] for k in keep]
    boxes = [clip.box[k] if clip.visible[k] > 0 and np.all(np.isfinite(clip.box[k])) else None
             for k in keep]
    greys = [pic.grey(f) for f in frames]
    room = rs.DRAWN_ROOM if twin is None else rs.drawn_room(twin)
    face = _face(frames, boxes) if face_box is None else np.asarray(face_box, np.float64)
    scene = [pic.scene_colour(f, b, face) for f, b in zip(frames, boxes, strict=True)]
    lighting, gains = _level(np.array([s[0] for s in scene]), greys, boxes, face, room, notes)
    tables = {"lighting": lighting, "camera": _camera(clip, greys, notes)}
    rgbs = np.stack([s[1] for s in scene])
    seen = np.isfinite(rgbs).all(1)
    if seen.mean() >= NEUTRAL_FRAMES:
        lighting["temperature_k"] = _colour(np.median(rgbs[seen], axis=0), room, notes)
    else:
        lighting["temperature_k"] = Lighting().temperature_k
        notes.append("too few near-grey surfaces in the scene to tell the light's colour: the "
                     f"default {Lighting().temperature_k:.0f} K kept")
    skin = _skin(frames, boxes, gains, lighting, notes)
    if skin is not None:
        tables["person"] = {"skin_rgb": skin}
    tables["scene"] = _room(frames, greys, boxes, lighting, face, notes)
    if twin is not None:
        return refine(clip, tables, twin, face, notes), notes
    by_frame = dict(zip(keep, greys, strict=True))
    found = shutter.exposure(clip, [by_frame.get(k) for k in range(len(clip.frames))], notes)
    if found is not None:
        tables["camera"]["exposure"] = rs.bounded(CameraConfig, "exposure", found, notes)
    return tables, notes


def _level(levels: np.ndarray, greys, boxes, face, room: rs.Room, notes: list[str]
           ) -> tuple[dict, np.ndarray]:
    """``lighting`` gain (gain_end, change_span) and drift, and the light gain of each frame."""
    from scipy.ndimage import median_filter

    ratios = pic.brightness_ratios(greys, boxes, face)
    if not np.isfinite(ratios).any():
        notes.append("the room is all clipped or black: its change over the clip not measured")
        ratios = np.ones(len(greys))
    ratios = median_filter(np.where(np.isfinite(ratios), ratios, np.nanmedian(ratios)),
                           RATIO_SMOOTH, mode="nearest")
    r0, r1, span, fitted = pic.ramp_fit(ratios)
    changes = abs(r1 / r0 - 1) >= LIGHT_CHANGE_MIN
    if not changes:
        fitted = np.full(len(ratios), float(np.median(ratios)))
    scale = float(np.nanmedian(levels)) / float(np.median(fitted))
    gains, shape = zip(*rs.GAIN_SHAPE, strict=True)
    top = room.grey * shape[-1]
    if scale * fitted.max() > top:
        notes.append(f"the scene is brighter ({scale * fitted.max():.0f} DN) than the drawn room "
                     f"can be made ({top:.0f} DN at gain {gains[-1]})")
    per_frame = np.array([rs.invert(scale * r / room.grey, gains, shape) for r in fitted])
    out = {"gain": rs.bounded(Lighting, "gain", per_frame[0], notes)}
    if changes:
        out["gain_end"] = rs.bounded(Lighting, "gain_end", per_frame[-1], notes)
        out["change_span"] = list(span)
    out["drift"] = rs.bounded(Lighting, "drift", float(np.max(np.abs(ratios / fitted - 1))), notes)
    return out, per_frame


def _colour(rgb: np.ndarray, room: rs.Room, notes: list[str]) -> float:
    """``lighting.temperature_k`` from the scene's mean colour, with a note on any
    green-magenta cast a temperature cannot make."""
    t = rs.bounded(Lighting, "temperature_k", temperature_for(rgb, room), notes)
    if t in (rs.CAST_TABLE[0][0], rs.CAST_TABLE[-1][0]):
        notes.append(f"the light is at least as {'warm' if t < 5500 else 'blue'} as the "
                     f"{t:.0f} K the drawn room can show")
    made = rs.white_gains(t)[0] * np.asarray(room.rgb)
    tint = float(np.log(rgb[1] / np.sqrt(rgb[0] * rgb[2]))
                 - np.log(made[1] / np.sqrt(made[0] * made[2])))
    if abs(tint) > TINT_NOTE:
        notes.append(f"the scene is {'greener' if tint > 0 else 'more magenta'} than a light of "
                     f"{t:.0f} K makes the drawn room (log ratio {tint:+.2f}): not modelled")
    return t


def _skin(frames, boxes, gains, lighting: dict, notes: list[str]) -> list[int] | None:
    """``person.skin_rgb``: the hand's colour over the light that lit it and the simulator's
    own hand transfer, on the skin locus; None where the truth never sees the hand. A hand
    brighter than the scene's light can make (a channel over 255) raises the light, the
    ``lighting`` gains with it: the hand's picture before the room's."""
    seen = [pic.hand_rgb(f, b) / g for f, b, g in zip(frames, boxes, gains, strict=True)
            if b is not None]
    hand = np.nanmedian(np.stack(seen), axis=0) if seen else np.full(3, np.nan)
    if not np.all(np.isfinite(hand)):
        notes.append("the truth never sees the hand: the skin colour not measured")
        return None
    skin = within_reach(hand / (rs.white_gains(lighting["temperature_k"])[0]
                                * rs.HAND_TRANSFER), lighting, notes)
    on = np.array(onto_skin_locus(skin), np.float64)
    if np.abs(chromaticity(on) - chromaticity(skin)).max() > 0.01 or on.sum() < 0.97 * skin.sum():
        notes.append(f"the hand's colour under that light, {np.round(skin).astype(int).tolist()},"
                     f" is not a skin colour the simulator draws: {on.astype(int).tolist()} used")
    return [int(v) for v in on]


def _camera(clip, greys, notes: list[str]) -> dict:
    """``camera``: automatic exposure off, the clip's frame rate, compression and noise."""
    out = {"auto_exposure": False, "fps": rs.bounded(CameraConfig, "fps", float(clip.fps), notes)}
    grid = float(np.median([pic.blockiness(g) for g in greys[::pic.BLOCK_EVERY]]))
    quality, grids = zip(*rs.BLOCK_TABLE, strict=True)
    out["jpeg_quality"] = 0 if grid < grids[-1] else int(round(rs.invert(grid, quality[::-1],
                                                                       grids[::-1])))
    mid = pic.noise_mid(greys)
    if mid is None:
        notes.append("no still, flat mid-grey blocks: the noise not measured")
    else:
        row = rs.noise_row(out["jpeg_quality"])
        if mid > max(row):
            notes.append(f"noise_mid {mid:.2f} DN is more than the simulator's noise reads "
                         f"({max(row):.2f} DN at noise_sigma {rs.NOISE_SIGMAS[-1]})")
        out["noise_sigma"] = rs.bounded(CameraConfig, "noise_sigma",
                                      rs.invert(mid, rs.NOISE_SIGMAS, row), notes)
    return out


def _room(frames, greys, boxes, lighting: dict, face, notes: list[str]) -> dict:
    """``scene.clutter`` from the corners away from hand and face, and ``lighting.azimuth_deg``
    from the ``face``'s shading (None: no face), on ROOM_FRAMES frames spread over the clip."""
    readings, density = [], []
    for k in pic.spread(len(frames), ROOM_FRAMES):
        density.append(pic.corner_density(greys[k], [boxes[k], face]))
        if face is not None and pic.covered(face, boxes[k]) <= FACE_UNDER_HAND:
            readings.append(light_azimuth(frames[k], face))
    if readings:
        azimuths, read = zip(*rs.AZIMUTH_TABLE, strict=True)
        lighting["azimuth_deg"] = rs.bounded(Lighting, "azimuth_deg",
                                           rs.invert(float(np.median(readings)), azimuths, read),
                                           notes)
    else:
        notes.append("no face found clear of the hand: the key light's direction not measured")
    clutter, corners = zip(*rs.CLUTTER_TABLE, strict=True)
    d = float(np.median(density))
    if d > corners[-1]:
        notes.append(f"the room has {d:.2f} corners per 1000 px away from hand and face; the "
                     f"drawn room has at most {corners[-1]:.2f}")
    return {"clutter": int(round(rs.invert(d, clutter, corners)))}


def _face(frames, boxes) -> np.ndarray | None:
    """The median of the faces found on FACE_SEARCHES frames spread over the clip, each clear
    of the hand's box; None where none is."""
    cascade = FaceCascade()
    found = [cascade.find(frames[k]) for k in pic.spread(len(frames), FACE_SEARCHES)]
    clear = [f for f, k in zip(found, pic.spread(len(frames), FACE_SEARCHES), strict=True)
             if f is not None and pic.covered(f, boxes[k]) <= FACE_UNDER_HAND]
    return np.median(clear, axis=0) if clear else None
