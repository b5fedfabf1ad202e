"""Tests for widgets.skinning_views: the buffers hold the core's skins, the sliders reach the
core in degrees, the bulge and falloff controls do what they say, and no slider value raises.

Headless; tests/browser/test_chapter_07.py bends the skin in a real browser.
"""

import numpy as np
import pytest

from sandbox.kinematics import (
    bone_distances,
    corrective_bulge,
    distance_weights,
    forward_kinematics_vectorized,
    linear_blend_skin,
    nearest_joint,
    rigid_skin,
    tube_arm,
)
from widgets.skinning_views import (
    JOINT_COLOURS,
    SkinningLab,
    arm_pose,
    skin_thickness,
    thickness_figure,
    weight_colours,
    weights_figure,
)


@pytest.fixture(scope="module")
def lab():
    return SkinningLab()


def buffer(mesh):
    return np.asarray(mesh.geometry.attributes["position"].array)


def core_skins(arm, elbow_deg, twist_deg, falloff=0.06):
    pose = arm.skeleton.make_pose({"elbow": np.deg2rad(elbow_deg),
                                   "wrist": [np.deg2rad(twist_deg), 0.0, 0.0]})
    P = forward_kinematics_vectorized(arm.skeleton, pose)
    D = bone_distances(arm.skeleton, arm.rest_vertices)
    w, j = distance_weights(D, falloff)
    return (rigid_skin(arm.rest_vertices, nearest_joint(D), arm.rest_transforms, P),
            linear_blend_skin(arm.rest_vertices, w, j, arm.rest_transforms, P), P)


def test_buffers_hold_the_core_skins_for_the_slider_angles_in_degrees(lab):
    lab.bulge_toggle.value = False
    lab.twist_slider.value = 30.0
    lab.elbow_slider.value = 110.0
    rigid, smooth, _ = core_skins(lab.arm, 110.0, 30.0)
    assert buffer(lab.rigid_mesh).dtype == np.float32
    np.testing.assert_allclose(buffer(lab.rigid_mesh), rigid, atol=1e-6)   # float32 buffers
    np.testing.assert_allclose(buffer(lab.smooth_mesh), smooth, atol=1e-6)
    lab.twist_slider.value = 0.0


def test_the_elbow_slider_bends_the_forearm_up(lab):
    lab.elbow_slider.value = 0.0
    straight = buffer(lab.smooth_mesh).copy()
    np.testing.assert_allclose(straight, lab.arm.rest_vertices, atol=1e-6)  # rest pose: no change
    lab.elbow_slider.value = 90.0
    bent = buffer(lab.smooth_mesh)
    hand = lab.arm.axial > 0.6
    assert bent[hand, 1].min() > 0.2 and np.abs(bent[hand, 0] - 0.3).max() < 0.06


def test_bulge_toggle_applies_the_core_corrective(lab):
    lab.elbow_slider.value = 120.0
    lab.bulge_toggle.value = True
    _, smooth, P = core_skins(lab.arm, 120.0, 0.0)
    e = lab.arm.skeleton.index("elbow")
    fixed = corrective_bulge(smooth, lab.arm.rest_vertices, lab.arm.rest_transforms[e, :3, 3],
                             P[e, :3, 3], radius=0.11)
    np.testing.assert_allclose(buffer(lab.smooth_mesh), fixed, atol=1e-6)
    assert "with the bulge" in lab.readout.value
    pose = arm_pose(lab.arm, 120.0)
    assert skin_thickness(lab.arm, fixed, pose) > 0.9 > 0.6 > skin_thickness(lab.arm, smooth, pose)
    lab.bulge_toggle.value = False
    assert "collapsing elbow" in lab.readout.value


def test_twist_makes_the_candy_wrapper(lab):
    lab.elbow_slider.value = 0.0
    lab.twist_slider.value = 180.0
    assert "candy wrapper" in lab.readout.value
    assert skin_thickness(lab.arm, buffer(lab.smooth_mesh), arm_pose(lab.arm, 0, 180), "wrist") < 0.05
    lab.twist_slider.value = 0.0
    assert "candy wrapper" not in lab.readout.value


def test_weights_are_vertex_colours_and_falloff_zero_is_rigid(lab):
    colours = np.asarray(lab.smooth_mesh.geometry.attributes["color"].array)
    np.testing.assert_allclose(colours, weight_colours(lab.weights, lab.indices, lab.arm.skeleton.names),
                               atol=1e-6)
    upper = lab.arm.axial < 0.15
    blue = np.array([int(JOINT_COLOURS["shoulder"][i:i + 2], 16) for i in (1, 3, 5)]) / 255
    np.testing.assert_allclose(colours[upper], np.tile(blue, (upper.sum(), 1)), atol=1e-6)
    lab.falloff_slider.value = 0.0
    lab.elbow_slider.value = 100.0
    single = lab.weights[:, 0] == 1.0  # off the rings on a joint, where two bones tie 50/50
    assert single.mean() > 0.9
    np.testing.assert_allclose(buffer(lab.smooth_mesh)[single], buffer(lab.rigid_mesh)[single],
                               atol=1e-6)
    lab.falloff_slider.value = 0.06


def test_extreme_slider_values_never_raise(lab):
    for s in (lab.elbow_slider, lab.twist_slider, lab.falloff_slider):
        for value in (s.min, s.max, s.min):
            s.value = value
            assert np.isfinite(buffer(lab.smooth_mesh)).all()
    lab.bulge_toggle.value = True
    lab.elbow_slider.value = lab.elbow_slider.max
    assert lab.message.level != "error"
    lab.bulge_toggle.value = False


def test_bones_follow_the_core_fk(lab):
    lab.elbow_slider.value = 45.0
    P = forward_kinematics_vectorized(lab.arm.skeleton, arm_pose(lab.arm, 45.0))[:, :3, 3]
    seg = np.asarray(lab.bones["smooth"].geometry.attributes["position"].array)
    np.testing.assert_allclose(seg, P[lab.arm.skeleton.bones.ravel()], atol=1e-6)


def test_only_a_new_blend_zone_recomputes_the_weights(lab, monkeypatch):
    import widgets.skinning_views as views
    calls = []
    monkeypatch.setattr(views, "distance_weights",
                        lambda D, falloff: (calls.append(falloff), distance_weights(D, falloff))[1])
    lab.twist_slider.value = 0.0
    weights = lab.weights
    lab.elbow_slider.value = 60.0
    lab.bulge_toggle.value = True
    lab.bulge_toggle.value = False
    assert calls == [] and lab.weights is weights
    lab.set_falloff(0.1)
    assert calls == [0.1] and lab.falloff_slider.value == 0.1
    w, j = distance_weights(lab.distances, 0.1)
    np.testing.assert_array_equal(lab.weights, w)
    np.testing.assert_array_equal(lab.indices, j)
    colours = np.asarray(lab.smooth_mesh.geometry.attributes["color"].array)
    np.testing.assert_allclose(colours, weight_colours(w, j, lab.arm.skeleton.names), atol=1e-6)
    _, smooth, _ = core_skins(lab.arm, 60.0, 0.0, falloff=0.1)
    np.testing.assert_allclose(buffer(lab.smooth_mesh), smooth, atol=1e-6)
    with pytest.raises(ValueError, match="`falloff`"):
        lab.set_falloff(0.5)  # beyond the slider
    lab.set_falloff(0.06)


def test_a_core_error_becomes_a_message_and_the_last_skin_stays(lab, monkeypatch):
    import widgets.skinning_views as views

    lab.twist_slider.value = 0.0
    lab.elbow_slider.value = 30.0
    shown, drawn = lab.state, buffer(lab.smooth_mesh).copy()

    def broken(*args, **kwargs):
        raise ValueError("`weights` must sum to 1 per vertex; got 0.5 at vertex 3")

    monkeypatch.setattr(views, "linear_blend_skin", broken)
    lab.elbow_slider.value = 80.0
    assert lab.message.level == "error" and "`weights`" in lab.message.text
    assert lab.state is shown
    np.testing.assert_array_equal(buffer(lab.smooth_mesh), drawn)
    monkeypatch.undo()
    lab.elbow_slider.value = 81.0
    assert lab.message.text == "" and lab.state["pose"] is not shown["pose"]
    np.testing.assert_allclose(buffer(lab.smooth_mesh), core_skins(lab.arm, 81.0, 0.0)[1],
                               atol=1e-6)


def test_the_lab_layout_is_the_base_one(lab):
    assert lab.children[0] is lab.viewer.widget
    assert lab.children[-2:] == (lab.legend, lab.readout)
    assert lab.children[-3] is lab.message.widget
    placed = [w for row in lab.children[1:-3] for w in row.children]
    assert placed == [lab.elbow_slider, lab.twist_slider, lab.falloff_slider, lab.bulge_toggle]
    assert "anima-skinning" in lab._dom_classes


def test_bad_options_are_refused():
    with pytest.raises(ValueError):
        SkinningLab(elbow=400.0)
    with pytest.raises(ValueError):
        SkinningLab(falloff=-1.0)


def test_figures_build():
    arm = tube_arm(sides=8, spacing=0.03)
    for fig in (weights_figure(arm), thickness_figure(arm)):
        assert fig.axes and fig._repr_png_()[:4] == b"\x89PNG"
