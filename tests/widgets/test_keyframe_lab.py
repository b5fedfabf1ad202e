"""Keyframe lab headless: an edit sends the path, the key marks and the paused ball's position
computed by the core, and the playback clip follows the new track."""

import numpy as np
import pytest

from sandbox.keyframing import Track
from widgets.keyframe_lab import PATH_SAMPLES, KeyframeLab, keyframe_lab

TIMES = [0.0, 1.0, 2.0, 3.0]
KEYS = [[0.0, 0.0, 0.0], [1.0, 2.0, 0.0], [2.0, 0.5, 1.0], [3.0, 1.5, 0.0]]


@pytest.fixture()
def lab():
    return keyframe_lab(TIMES, KEYS, fps=30.0)


def test_an_edit_updates_path_keys_ball_and_clip(lab):
    lab.player.time_slider.value = 1.5
    lab.editor._select(2)
    lab.editor.tension.value = 1.0
    track = lab.editor.track
    expected = Track(TIMES, KEYS, tension=[0, 0, 1.0, 0])
    path = lab.path.geometry.attributes["position"].array
    np.testing.assert_allclose(path, expected(np.linspace(0, 3, PATH_SAMPLES)), atol=1e-6)
    np.testing.assert_allclose(lab.ball.position, expected(1.5), atol=1e-12)
    (clip_track,) = lab.player.tracks  # without an event loop the clip is rebuilt at once
    t, p = track.sample(30.0)
    np.testing.assert_allclose(clip_track.values, p, atol=1e-6)
    np.testing.assert_allclose(clip_track.times, t - t[0], atol=1e-6)


def test_adding_a_key_resizes_the_marks(lab):
    lab.editor.add_key(1.5, 3.0)
    marks = lab.key_points.geometry.attributes["position"].array
    assert marks.shape == (5, 3)
    assert marks[2, lab.editor.component.value] == pytest.approx(3.0)


def test_rejects_a_track_that_is_not_3d():
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        KeyframeLab(Track([0.0, 1.0], [0.0, 1.0]))


def test_the_state_is_the_shown_track_and_a_refused_edit_keeps_it(lab):
    assert lab.state["track"] is lab.editor.track
    assert lab.state["ball"] == (0.0, 0.0, 0.0) == tuple(lab.ball.position)  # paused at t = 0
    assert lab.children[0].children[0] is lab.editor and "anima-keyframe-lab" in lab._dom_classes
    lab.editor.move_key(1, value=-1.0)
    assert lab.state["track"] is lab.editor.track
    np.testing.assert_allclose(lab.state["keys"][1], [1.0, -1.0, 0.0])
    np.testing.assert_array_equal(lab.key_points.geometry.attributes["position"].array,
                                  lab.state["keys"])
    assert lab.state["ball"] == tuple(lab.editor.track(0.0))  # paused at t = 0
    lab.editor.delete_key(0)
    lab.editor.delete_key(0)
    assert len(lab.state["track"].keys.times) == 2 and lab.state["keys"].shape == (2, 3)
    assert lab.key_points.geometry.attributes["position"].array.shape == (2, 3)
    state = lab.state
    lab.editor.delete_key(0)  # a track keeps two keys: the editor refuses, nothing is sent
    assert "at least 2 keys" in lab.editor.message.text
    assert lab.state is state and lab.message.text == ""


def test_a_playing_ball_is_left_to_the_clip(lab):
    lab.player.playing = True  # as the browser would have it; play() needs a drawn view
    before = tuple(lab.ball.position)
    lab.editor.move_key(2, value=3.0)
    assert lab.state["ball"] is None and tuple(lab.ball.position) == before
    np.testing.assert_allclose(lab.path.geometry.attributes["position"].array,
                               lab.editor.track(np.linspace(0, 3, PATH_SAMPLES)), atol=1e-6)
