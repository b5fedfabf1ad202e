"""Tests for widgets.deformation_views: the vertex buffers hold the core's deformed solids for
the slider values (degrees on the sliders, radians in the core), the order menu changes the
result, the keyed twist's frames are the Track sampled and twisted by the core, a bad value
keeps what is shown with a message naming the parameter, and no slider value raises.

Headless; the chapter's browser test plays the views in a real browser.
"""

import itertools

import numpy as np
import pytest

from sandbox.deformation import arm_mesh, bar_mesh, bend, cylinder_mesh, taper, twist
from sandbox.keyframing import Track
from widgets.base.flipbook import PARKED
from widgets.deformation_views import (
    DEFORMERS,
    KEY_TIMES,
    ORDERS,
    SOLIDS,
    GlobalDeformLab,
    KeyedTwistView,
    order_label,
    solid,
    taper_profile,
)


def buffer(mesh):
    return np.asarray(mesh.geometry.attributes["position"].array)


def deformed_by_hand(p, k_taper, twist_rate, bend_rate, axis, order):
    """The three core deformers applied one after another, written out (no compose)."""
    steps = {
        "taper": lambda q: taper(q, lambda c: 1.0 + k_taper * c, axis=axis),
        "twist": lambda q: twist(q, twist_rate, axis=axis),
        "bend": lambda q: bend(q, bend_rate, axis=axis),
    }
    for name in order:
        p = steps[name](p)
    return p


@pytest.fixture
def lab():
    return GlobalDeformLab()


def set_sliders(lab, k_taper, twist_deg, bend_deg):
    lab.taper_slider.value = k_taper
    lab.twist_slider.value = twist_deg
    lab.bend_slider.value = bend_deg


def test_the_solids_are_the_cores():
    bar = bar_mesh((0.4, 1.6, 0.4), (4, 16, 4))
    np.testing.assert_array_equal(solid("bar").vertices, bar.vertices)
    np.testing.assert_array_equal(solid("cylinder").faces, cylinder_mesh(0.22, 1.6, 28, 16).faces)
    np.testing.assert_array_equal(solid("arm").vertices, arm_mesh().vertices)
    assert set(SOLIDS) == {"bar", "cylinder", "arm"}
    # every solid stands on the floor, 1.6 tall along y, so the slider ranges suit each
    for name in SOLIDS:
        low, high = solid(name).vertices.min(axis=0), solid(name).vertices.max(axis=0)
        assert low[1] == 0.0 and high[1] == pytest.approx(1.6, rel=1e-15)
    assert len(ORDERS) == 6 and set(map(frozenset, ORDERS)) == {frozenset(DEFORMERS)}
    assert taper_profile(0.5)(np.array([0.0, 2.0])).tolist() == [1.0, 2.0]


def test_buffer_holds_the_core_deformation_for_the_sliders_in_degrees(lab):
    set_sliders(lab, -0.25, 90.0, 40.0)
    rest = lab.solids["bar"].vertices
    expected = deformed_by_hand(rest, -0.25, np.pi / 2, np.deg2rad(40.0), "y", DEFORMERS)
    assert buffer(lab.meshes["bar"]).dtype == np.float32
    np.testing.assert_allclose(buffer(lab.meshes["bar"]), expected, atol=1e-6)  # float32 buffer
    np.testing.assert_allclose(lab.state["vertices"], expected, atol=1e-12)
    assert lab.state["twist"] == pytest.approx(np.pi / 2)


def test_zero_sliders_show_the_rest_shape_and_the_ghost_always_does(lab):
    set_sliders(lab, 0.0, 0.0, 0.0)
    rest = lab.solids["bar"].vertices
    np.testing.assert_allclose(buffer(lab.meshes["bar"]), rest, atol=1e-7)
    set_sliders(lab, 0.5, -120.0, 60.0)
    assert np.abs(buffer(lab.meshes["bar"]) - rest).max() > 0.3  # it visibly deforms
    np.testing.assert_allclose(buffer(lab.ghosts["bar"]), rest, atol=1e-7)
    assert lab.ghosts["bar"].material.wireframe and lab.ghosts["bar"].material.opacity < 0.5


def test_a_bend_alone_puts_the_axis_on_a_circle(lab):
    # rate k in rad per unit: the base centre (0, 0, 0) stays, the top centre (0, h, 0) lands
    # on the circle of radius 1/k about (y, z) = (0, 1/k) at angle k h
    set_sliders(lab, 0.0, 0.0, 45.0)
    k, h = np.deg2rad(45.0), 1.6
    rest = lab.solids["cylinder"].vertices
    lab.mesh_menu.value = "cylinder"
    top_centre = buffer(lab.meshes["cylinder"])[-1]
    np.testing.assert_allclose(rest[-1], [0.0, h, 0.0])
    np.testing.assert_allclose(top_centre, [0.0, np.sin(k * h) / k, (1 - np.cos(k * h)) / k],
                               atol=1e-6)


def test_the_order_menu_changes_the_shape_and_the_readout_measures_it(lab):
    set_sliders(lab, -0.3, 120.0, 50.0)
    first = buffer(lab.meshes["bar"]).copy()
    lab.order_menu.value = ("bend", "twist", "taper")
    second = buffer(lab.meshes["bar"])
    rest = lab.solids["bar"].vertices
    args = (-0.3, np.deg2rad(120.0), np.deg2rad(50.0), "y")
    np.testing.assert_allclose(second, deformed_by_hand(rest, *args, ("bend", "twist", "taper")),
                               atol=1e-6)
    gap = np.linalg.norm(deformed_by_hand(rest, *args, DEFORMERS)
                         - deformed_by_hand(rest, *args, ("bend", "twist", "taper")), axis=1).max()
    moved = np.linalg.norm(second - first, axis=1).max()
    assert gap > 0.1 and moved == pytest.approx(gap, abs=1e-5)
    assert lab.state["gap"] == pytest.approx(gap, rel=1e-12)
    assert f"{gap:.3f}" in lab.readout.value and "bend, twist, taper" in lab.readout.value


def test_the_mesh_and_axis_menus_reach_the_core_and_the_buffers_stay_in_place(lab):
    attribute = lab.meshes["cylinder"].geometry.attributes["position"]
    set_sliders(lab, 0.2, 60.0, 30.0)
    lab.mesh_menu.value = "cylinder"
    lab.axis_menu.value = "x"
    rest = lab.solids["cylinder"].vertices
    expected = deformed_by_hand(rest, 0.2, np.deg2rad(60.0), np.deg2rad(30.0), "x", DEFORMERS)
    np.testing.assert_allclose(buffer(lab.meshes["cylinder"]), expected, atol=1e-6)
    assert lab.meshes["cylinder"].geometry.attributes["position"] is attribute  # in place
    assert lab.meshes["cylinder"].visible and lab.ghosts["cylinder"].visible
    assert not lab.meshes["bar"].visible and not lab.ghosts["bar"].visible


def test_the_arm_is_deformed_and_recomputed_when_chosen(lab):
    lab.mesh_menu.value = "arm"
    rest = lab.solids["arm"].vertices
    np.testing.assert_array_equal(rest, arm_mesh().vertices)
    expected = deformed_by_hand(rest, -0.3, np.deg2rad(60.0), np.deg2rad(35.0), "y", DEFORMERS)
    np.testing.assert_allclose(buffer(lab.meshes["arm"]), expected, atol=1e-6)
    assert lab.meshes["arm"].visible and lab.ghosts["arm"].visible
    assert not any(lab.meshes[name].visible for name in ("bar", "cylinder"))
    np.testing.assert_allclose(buffer(lab.ghosts["arm"]), rest, atol=1e-7)
    # a twist alone turns the forearm about its length: heights and radii kept, the hand
    # (the top ring, at y = 1.6) turned by 90 degrees per unit times 1.6
    set_sliders(lab, 0.0, 90.0, 0.0)
    drawn = lab.state["vertices"]
    np.testing.assert_allclose(drawn[:, 1], rest[:, 1], atol=0)
    np.testing.assert_allclose(np.hypot(drawn[:, 0], drawn[:, 2]),
                               np.hypot(rest[:, 0], rest[:, 2]), rtol=1e-13, atol=1e-15)
    top = np.flatnonzero(np.isclose(rest[:, 1], 1.6))[0]
    turned = np.arctan2(drawn[top, 0], drawn[top, 2]) - np.arctan2(rest[top, 0], rest[top, 2])
    assert np.mod(turned, 2 * np.pi) == pytest.approx(np.mod(np.pi / 2 * 1.6, 2 * np.pi))
    # the largest bend curls it more than a quarter turn
    set_sliders(lab, 0.0, 0.0, lab.bend_slider.max)
    k = np.deg2rad(lab.bend_slider.max)
    hand = buffer(lab.meshes["arm"])[-1]
    np.testing.assert_allclose(hand, [0.0, np.sin(1.6 * k) / k, (1 - np.cos(1.6 * k)) / k],
                               atol=1e-6)
    assert 1.6 * k > np.pi / 2 and lab.message.level != "error"


@pytest.mark.parametrize("slider_name, parameter", [("twist_slider", "`angle`"),
                                                    ("bend_slider", "`rate`"),
                                                    ("taper_slider", "`scale(c)`")])
def test_a_bad_value_keeps_the_shape_and_names_the_parameter(lab, slider_name, parameter):
    shown, drawn = lab.state, buffer(lab.meshes["bar"]).copy()
    getattr(lab, slider_name).value = float("nan")
    assert lab.message.level == "error" and parameter in lab.message.text
    assert lab.state is shown
    np.testing.assert_array_equal(buffer(lab.meshes["bar"]), drawn)
    getattr(lab, slider_name).value = 0.1
    assert lab.message.text == "" and lab.state is not shown


def test_extreme_slider_values_never_raise():
    lab = GlobalDeformLab()
    for name, axis, order in itertools.product(SOLIDS, ("x", "y", "z"), ORDERS[:2]):
        lab.mesh_menu.value, lab.axis_menu.value, lab.order_menu.value = name, axis, order
        for s in (lab.taper_slider, lab.twist_slider, lab.bend_slider):
            for value in (s.min, s.max):
                s.value = value
                assert lab.message.level != "error", lab.message.text
                assert np.isfinite(buffer(lab.meshes[name])).all()
            s.value = s.max


@pytest.mark.parametrize("options, name", [
    ({"mesh": "cube"}, "`mesh`"), ({"axis": "w"}, "`axis`"),
    ({"order": ("twist", "twist", "bend")}, "`order`"),
    ({"twist": 500.0}, "twist"), ({"taper": 2.0}, "`taper`"),
])
def test_bad_constructor_arguments_are_refused(options, name):
    with pytest.raises(ValueError, match=name):
        GlobalDeformLab(**options)


def test_css_classes_and_layout(lab):
    assert "anima-global-deform" in lab._dom_classes
    for widget, css in ((lab.mesh_menu, "anima-deform-mesh"), (lab.axis_menu, "anima-deform-axis"),
                        (lab.order_menu, "anima-deform-order"),
                        (lab.taper_slider, "anima-deform-taper"),
                        (lab.twist_slider, "anima-deform-twist"),
                        (lab.bend_slider, "anima-deform-bend"),
                        (lab.readout, "anima-deform-readout")):
        assert css in widget._dom_classes
    assert lab.children[0] is lab.viewer.widget
    assert lab.children[-2:] == (lab.message.widget, lab.readout)
    assert lab.order_menu.label == order_label(DEFORMERS)


# -- the keyed twist -------------------------------------------------------------------------

@pytest.fixture(scope="module")
def view():
    return KeyedTwistView()


def expected_frames(rest, angles_deg, interpolation):
    track = Track([0.0, *KEY_TIMES], np.deg2rad([0.0, *angles_deg]), interpolation=interpolation)
    t = np.arange(61) / 20.0
    theta = track(t)
    return t, theta, [twist(rest, a / rest[:, 1].max(), axis="y") for a in theta]


def test_frames_are_the_track_sampled_and_twisted_by_the_core(view):
    state = view.state
    rest = view.solids["bar"].vertices
    t, theta, frames = expected_frames(rest, (120.0, -120.0, 0.0), "catmull-rom")
    np.testing.assert_allclose(state["t"], t, atol=1e-12)
    np.testing.assert_allclose(state["angle"], theta, atol=1e-12)
    assert len(view.flipbook.frames) == 61 and view.flipbook.shown == 61
    for k in (0, 7, 20, 33, 60):
        np.testing.assert_allclose(buffer(view.flipbook.frames[k]), frames[k], atol=1e-6)
    # at t = 1 s the key: the top slice has turned by 120 degrees about y (z towards x)
    top = np.isclose(rest[:, 1], 1.6)
    c, s = np.cos(2 * np.pi / 3), np.sin(2 * np.pi / 3)
    x, z = rest[top, 0], rest[top, 2]
    np.testing.assert_allclose(buffer(view.flipbook.frames[20])[top],
                               np.stack([c * x + s * z, rest[top, 1], -s * x + c * z], axis=1),
                               atol=1e-6)
    np.testing.assert_allclose(buffer(view.flipbook.frames[0]), rest, atol=1e-7)


def test_the_player_steps_through_the_flipbook(view):
    player = view.player
    assert player.interpolation == "step"
    assert player.duration == pytest.approx(3.05)
    assert len(player.tracks) == 61
    first = player.tracks[0]
    assert first.name == "twist-frame-0.position"
    np.testing.assert_allclose(np.asarray(first.values).reshape(-1, 3)[-1], PARKED)
    assert view.children[0] is player.widget
    for css in ("anima-play", "anima-pause", "anima-scrubber"):
        assert any(css in w._dom_classes for w in player.controls.children)


def test_the_key_sliders_and_interpolation_reach_the_track():
    view = KeyedTwistView(angles=(90.0, 90.0, 0.0))
    view.interpolation_menu.value = "linear"
    assert view.state["track"].interpolation == "linear"
    # half way to the first key, linearly: 45 degrees at the top
    np.testing.assert_allclose(view.state["angle"][10], np.pi / 4, atol=1e-12)
    view.key_sliders[2].value = -360.0
    np.testing.assert_allclose(view.state["angle"][-1], -2 * np.pi, atol=1e-12)
    np.testing.assert_allclose(view.state["track"].keys.values, np.deg2rad([0, 90, 90, -360]))


def test_the_mesh_menu_swaps_the_frames_and_the_ghost():
    view = KeyedTwistView()
    view.mesh_menu.value = "cylinder"
    rest = view.solids["cylinder"].vertices
    _, _, frames = expected_frames(rest, (120.0, -120.0, 0.0), "catmull-rom")
    np.testing.assert_allclose(buffer(view.flipbook.frames[30]), frames[30], atol=1e-6)
    assert view.ghosts["cylinder"].visible and not view.ghosts["bar"].visible


def test_the_keyed_twist_plays_on_the_arm():
    view = KeyedTwistView(mesh="arm")
    rest = view.solids["arm"].vertices
    _, theta, frames = expected_frames(rest, (120.0, -120.0, 0.0), "catmull-rom")
    for k in (0, 20, 45):
        np.testing.assert_allclose(buffer(view.flipbook.frames[k]), frames[k], atol=1e-6)
    assert view.ghosts["arm"].visible and not view.ghosts["bar"].visible
    # at the first key the hand has turned 120 degrees, the foot not at all
    np.testing.assert_allclose(theta[20], np.deg2rad(120.0), atol=1e-12)
    foot = np.isclose(rest[:, 1], 0.0)
    np.testing.assert_allclose(buffer(view.flipbook.frames[20])[foot], rest[foot], atol=1e-7)


def test_a_bad_key_keeps_the_clip_and_names_the_parameter():
    view = KeyedTwistView()
    shown, drawn = view.state, buffer(view.flipbook.frames[15]).copy()
    view.key_sliders[1].value = float("nan")
    assert view.message.level == "error" and "`values`" in view.message.text
    assert view.state is shown
    np.testing.assert_array_equal(buffer(view.flipbook.frames[15]), drawn)
    view.key_sliders[1].value = 45.0
    assert view.message.text == "" and view.state is not shown


def test_extreme_keys_never_raise():
    view = KeyedTwistView()
    for interpolation in ("step", "linear", "catmull-rom", "tcb"):
        view.interpolation_menu.value = interpolation
        for sign in (1.0, -1.0):
            for s in view.key_sliders:
                s.value = sign * s.max
            assert view.message.level != "error", view.message.text
            assert np.isfinite(buffer(view.flipbook.frames[45])).all()
    with pytest.raises(ValueError, match="`angles`"):
        KeyedTwistView(angles=(1.0, 2.0))
    with pytest.raises(ValueError, match="`interpolation`"):
        KeyedTwistView(interpolation="cubic")
