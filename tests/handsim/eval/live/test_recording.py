"""A recorded plate's check: one user's face, told apart from a second person."""

from __future__ import annotations

from handsim.eval.live import recording


def _with_second_face(frames, which):
    """The plate's frames with its face copied to the right in frames ``which``."""
    out = []
    for k, f in enumerate(frames):
        f = f.copy()
        if k in which:
            f[60:240, 440:620] = frames[k][60:240, 230:410]
        out.append(f)
    return out


def test_a_second_person_warns_and_one_stray_find_does_not(plate_video):
    frames = plate_video[1][:25]
    crowd = recording.check(_with_second_face(frames, range(25)))
    assert crowd.with_faces >= 1 and any("two faces" in w for w in crowd.warnings())
    once = recording.check(_with_second_face(frames, {0}))  # as a door read as a face
    assert once.with_faces == 0 and not any("two faces" in w for w in once.warnings())
