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
