"""A plate's timing and geometry: resampled, played back and forth, a steady face, a seated arm."""

import numpy as np
import pytest

from handsim.world.plate_track import PlateTrack, plate_index, seated_shoulder, smooth_faces
from handsim.world.scenario import load_scenario


def test_a_short_plate_plays_forward_then_back():
    shown = [plate_index(k, 30, 30, 4) for k in range(10)]
    assert shown == [0, 1, 2, 3, 2, 1, 0, 1, 2, 3]


def test_a_plate_is_resampled_to_the_scenario_rate():
    assert [plate_index(k, 30, 15, 100) for k in range(6)] == [0, 1, 1, 2, 2, 3]
    assert [plate_index(k, 15, 30, 100) for k in range(4)] == [0, 2, 4, 6]
    assert plate_index(5, 30, 30, 1) == 0


def test_faces_not_found_are_filled_and_a_jump_is_smoothed_away():
    boxes = np.tile([100.0, 80, 120, 120], (30, 1))
    boxes[[3, 4, 10]] = np.nan
    boxes[20] = [60, 40, 200, 200]  # the cascade firing once at another scale
    out = smooth_faces(boxes, 10)
    assert np.isfinite(out).all()
    assert np.allclose(out, [100, 80, 120, 120], atol=1e-9)


def test_no_face_at_all_stays_unknown():
    assert np.isnan(smooth_faces(np.full((5, 4), np.nan), 30)).all()


def test_the_arm_enters_from_the_bottom_edge_below_the_face():
    x, y = seated_shoulder(np.array([300.0, 150]), np.array([-0.165, 0.23]), 500, 480)
    assert y == 480 and x == pytest.approx(300 - 0.165 * 500)
    _, low = seated_shoulder(np.array([300.0, 400]), np.array([-0.165, 0.23]), 500, 480)
    assert low == pytest.approx(400 + 0.23 * 500)  # already below the frame


def test_track_centres_follow_the_plate_frames():
    faces = np.array([[0, 0, 10, 10], [10, 0, 10, 10], [20, 0, 10, 10]], float)
    t = PlateTrack(faces, 30, 90)
    assert t.centres(5, 30)[:, 0].tolist() == [5, 15, 25, 15, 5]
    assert t.face_height_px == 10


def test_a_scenario_file_names_its_plate_relative_to_itself(tmp_path):
    (tmp_path / "clips").mkdir()
    f = tmp_path / "s.toml"
    f.write_text('frames = 10\nperson = "wei"\n[scene]\nplate = "clips/me.mp4"\n'
                 'plate_frames = [2, 8]\nface_box = [100, 50, 120, 120]\n')
    s = load_scenario(f)
    assert s.scene.plate == str(tmp_path / "clips" / "me.mp4")
    assert s.scene.plate_frames == (2, 8) and s.scene.face_box == (100, 50, 120, 120)


@pytest.mark.parametrize("table, says", [
    ("plate_frames = [8, 2]", "low <= high"),
    ("plate_frames = [-1, 2]", "plate_frames"),
    ("face_box = [1, 2, 3]", "4 elements"),
    ("face_box = [10, 10, 2, 2]", "at least 8"),
    ("plate_skin = 1", "true or false"),
])
def test_bad_plate_settings_say_what_is_wrong(tmp_path, table, says):
    from handsim.errors import ScenarioError

    f = tmp_path / "s.toml"
    f.write_text(f'frames = 10\nperson = "wei"\n[scene]\nplate = "x.mp4"\n{table}\n')
    with pytest.raises(ScenarioError, match=says):
        load_scenario(f)
