"""Tests for widgets.mocap_views: the clips view plays the core's forward kinematics of every
clip (scaled and placed side by side, never reshaped), sampled at its rate; a clip in
centimetres is scaled to a figure's height; bad input names the parameter."""

import numpy as np
import pytest

from sandbox.kinematics import humanoid
from sandbox.mocap import MotionClip
from widgets.mocap_views import ClipsView


@pytest.fixture(scope="module")
def clip():
    skeleton = humanoid()
    rng = np.random.default_rng(2)
    poses = skeleton.clamp(rng.normal(0.0, 0.2, (90, skeleton.n_dof)))
    roots = skeleton.offsets[0] + np.c_[np.zeros(90), np.zeros(90), np.linspace(0.0, 1.0, 90)]
    return MotionClip.from_poses(skeleton, poses, 1 / 60, roots)


def test_each_clip_is_its_own_forward_kinematics_moved_not_reshaped(clip):
    view = ClipsView({"walk": clip, "half rate": clip.frames(0, None, 2)}, fps=30)
    s = view.state
    np.testing.assert_allclose(s["times"], np.arange(45) / 30, atol=1e-12)
    for P, source, step in zip(s["positions"], (clip, clip.frames(0, None, 2)), (2, 1),
                               strict=True):
        truth = source.world_positions()[::step][:45]
        shift = P - truth  # one translation for every joint and frame
        np.testing.assert_allclose(shift, np.broadcast_to(shift[0, 0], shift.shape), atol=1e-12)
        assert P[..., 1].min() >= -1e-12  # never under the floor
    for placed in view._placed:  # the lowest joint over the whole clip touches the floor
        assert placed[..., 1].min() == pytest.approx(0.0, abs=1e-12)
    # side by side along x, apart by the spacing
    gap = s["positions"][1][0, 0, 0] - s["positions"][0][0, 0, 0]
    assert gap == pytest.approx(view._spacing)
    tracks = {t.name for t in view.player.tracks}
    assert "clip0-l_knee.position" in tracks and "clip1-bone-l_knee.quaternion" in tracks
    assert "22 joints, 90 frames at 60 fps" in view.readout.value


def test_a_clip_in_centimetres_is_scaled_to_a_figure(clip):
    in_cm = MotionClip(clip.names, clip.parents, clip.offsets * 100, clip.root_positions * 100,
                       clip.rotations, clip.frame_time)
    view = ClipsView(in_cm)
    tall = np.ptp(view.state["positions"][0][0][:, 1])
    assert tall == pytest.approx(1.7, rel=1e-9)
    same = ClipsView(in_cm, scale=0.01)
    np.testing.assert_allclose(np.ptp(same.state["positions"][0][0][:, 1]),
                               np.ptp(clip.world_positions()[0][:, 1]), atol=1e-12)


@pytest.mark.parametrize("kwargs, word", [
    ({"clips": "walk"}, "clips"), ({"clips": []}, "clips"), ({"fps": 1.0}, "fps"),
    ({"scale": 0.0}, "scale"), ({"spacing": -1.0}, "spacing"),
])
def test_bad_arguments_name_the_parameter(clip, kwargs, word):
    args = {"clips": clip, **kwargs}
    with pytest.raises(ValueError, match=word):
        ClipsView(**args)


def test_css_classes(clip):
    view = ClipsView(clip, css_class="anima-clips-walk")
    assert "anima-clips" in view._dom_classes and "anima-clips-walk" in view._dom_classes
    assert "anima-clips-readout" in view.readout._dom_classes


def test_a_rig_whose_names_hold_track_syntax_is_drawn_under_safe_names(clip):
    rig = MotionClip([f"rig:{name}" for name in clip.names], clip.parents, clip.offsets,
                     clip.root_positions, clip.rotations, clip.frame_time)
    view = ClipsView(rig)
    names = {t.name for t in view.player.tracks}
    assert "clip0-rig_l_knee.position" in names
    np.testing.assert_allclose(view.state["positions"][0], ClipsView(clip).state["positions"][0],
                               atol=1e-12)
