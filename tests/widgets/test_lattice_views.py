"""Tests for widgets.lattice_views: the object's vertex buffer holds the core's free-form
deformation for the control points the sliders set, the lattice drawn is the one deformed,
picking and the menu select the same point, bad input keeps the view and names the
parameter, extreme sliders never raise; the bulge tool's frames are the core's, keyed by the
chapter 02 track, with the bump the closed form predicts.

Headless; the chapter's browser test drags a control point in a real browser.
"""

import numpy as np
import pytest

from sandbox.deformation import (
    Lattice,
    cylinder_mesh,
    enclosing_lattice,
    lattice_edges,
    travelling_bulge,
    uv_sphere,
)
from sandbox.keyframing import Track
from widgets.base.flipbook import PARKED, flipbook_duration
from widgets.lattice_views import BulgeToolView, LatticeLab

F32 = 2e-6  # float32 buffers of coordinates below about 2


def buffer(obj):
    return np.asarray(obj.geometry.attributes["position"].array, dtype=float)


def core_deform(lab, control_points):
    """The readable path: a fresh lattice with these control points deforms the rest mesh."""
    lattice = Lattice(lab.lattice.origin, lab.lattice.axes, lab.lattice.shape)
    lattice.control_points = control_points
    return lattice.deform(lab.solid.vertices)


@pytest.fixture()
def lab():
    return LatticeLab()


def test_defaults_show_the_object_at_rest_in_a_3x3x3_lattice(lab):
    assert lab.lattice.shape == (3, 3, 3)
    assert lab.selected == (1, 2, 1)  # the middle of the top layer
    assert lab.bound.inside.all()
    np.testing.assert_allclose(buffer(lab.object_mesh), lab.solid.vertices, atol=F32)
    assert lab.object_mesh.geometry.attributes["position"].array.dtype == np.float32
    assert lab.message.text == ""


def test_the_buffer_holds_the_core_deformation_of_the_moved_point(lab):
    buffer_object = lab.object_mesh.geometry.attributes["position"]
    lab.move(dx=0.1, dy=0.35, dz=-0.2)
    expected_points = lab.lattice.grid.copy()
    expected_points[1, 2, 1] += (0.1, 0.35, -0.2)
    np.testing.assert_allclose(lab.state["control_points"], expected_points, atol=1e-12)
    np.testing.assert_allclose(buffer(lab.object_mesh), core_deform(lab, expected_points),
                               atol=F32)
    assert lab.object_mesh.geometry.attributes["position"] is buffer_object  # in place
    # the object visibly deforms: its top rises towards the lifted point
    assert buffer(lab.object_mesh)[:, 1].max() > lab.solid.vertices[:, 1].max() + 0.05


def test_the_lattice_drawn_is_the_lattice_deformed(lab):
    lab.move(dy=0.3)
    lab.select((0, 0, 2))
    lab.move(dx=-0.25)
    rows = lab.state["control_points"].reshape(-1, 3)
    edges = lattice_edges((3, 3, 3))
    np.testing.assert_allclose(buffer(lab.edge_lines), rows[edges].reshape(-1, 3), atol=F32)
    for mesh, row in zip(lab.point_meshes, rows, strict=True):
        np.testing.assert_allclose(mesh.position, row, atol=1e-12)
    selected = lab.point_meshes[np.ravel_multi_index((0, 0, 2), (3, 3, 3))]
    assert selected.material is not lab.point_meshes[0].material
    assert sum(m.material is selected.material for m in lab.point_meshes) == 1


def test_selecting_another_point_keeps_the_first_and_shows_its_own_offset(lab):
    lab.move(dy=0.3)
    lab.select((2, 0, 0))
    np.testing.assert_allclose(lab.offset, 0.0)  # the new point has not moved
    lifted = lab.state["control_points"][1, 2, 1, 1]
    assert lifted == pytest.approx(lab.lattice.grid[1, 2, 1, 1] + 0.3)
    lab.select((1, 2, 1))
    np.testing.assert_allclose(lab.offset, [0.0, 0.3, 0.0], atol=1e-12)


def test_a_click_on_a_sphere_selects_its_point(lab):
    target = np.ravel_multi_index((2, 1, 0), (3, 3, 3))
    lab.picker.object = lab.point_meshes[target]
    assert lab.selected == (2, 1, 0) and lab.point_menu.value == target
    lab.picker.object = lab.object_mesh  # not a control point: nothing changes
    assert lab.selected == (2, 1, 0)
    assert lab.picker in lab.viewer.renderer.controls


def test_an_affine_lattice_moves_the_object_by_the_same_map(lab):
    """Bernstein polynomials reproduce linear functions: a lattice moved by an affine map
    moves every inside point by that map."""
    A = np.array([[1.1, 0.2, 0.0], [0.0, 0.9, 0.1], [-0.1, 0.0, 1.2]])
    b = np.array([0.3, -0.1, 0.2])
    lab.set_control_points(lab.lattice.grid @ A.T + b)
    np.testing.assert_allclose(buffer(lab.object_mesh), lab.solid.vertices @ A.T + b, atol=5e-6)
    assert lab.message.text == ""


def test_reset_puts_every_point_back(lab):
    lab.move(dx=0.4, dz=0.2)
    lab.select(5)
    lab.move(dy=-0.3)
    lab.reset_button.click()
    np.testing.assert_allclose(lab.state["control_points"], lab.lattice.grid, atol=0)
    np.testing.assert_allclose(buffer(lab.object_mesh), lab.solid.vertices, atol=F32)
    np.testing.assert_allclose(lab.offset, 0.0)


@pytest.mark.parametrize("solid, shape", [("tube", (4, 4, 4)), ("sphere", (2, 3, 4))])
def test_other_solids_and_lattices(solid, shape):
    lab = LatticeLab(solid=solid, shape=shape)
    reference = (cylinder_mesh(radius=0.3, height=1.5, segments=32, rings=30) if solid == "tube"
                 else uv_sphere(radius=0.6, center=(0.0, 0.75, 0.0), rings=24, segments=48))
    np.testing.assert_allclose(lab.solid.vertices, reference.vertices)
    expected = enclosing_lattice(reference.vertices, shape, 0.15)
    np.testing.assert_allclose(lab.lattice.origin, expected.origin)
    assert len(lab.point_meshes) == np.prod(shape) and len(lab.point_menu.options) == np.prod(shape)
    lab.select((shape[0] - 1, 1, shape[2] - 1))
    lab.move(dx=0.3, dy=0.1)
    np.testing.assert_allclose(buffer(lab.object_mesh),
                               core_deform(lab, lab.state["control_points"]), atol=F32)


def test_bad_control_points_keep_the_view_and_name_the_parameter(lab):
    lab.move(dy=0.2)
    shown, before = lab.state, buffer(lab.object_mesh)
    lab.set_control_points(np.zeros((3, 3, 2, 3)))
    assert "control_points" in lab.message.text and "shape" in lab.message.text
    assert lab.state is shown
    np.testing.assert_array_equal(buffer(lab.object_mesh), before)
    bad = lab.lattice.grid.copy()
    bad[0, 0, 0, 0] = np.nan
    lab.set_control_points(bad)
    assert "control_points" in lab.message.text
    assert lab.state is shown
    np.testing.assert_allclose(lab.offset, [0.0, 0.2, 0.0])  # the sliders still show the point
    lab.move(dy=0.25)  # the next good move clears the message
    assert lab.message.text == ""


@pytest.mark.parametrize("index", [(3, 0, 0), (0, -1, 0), 27, -1, (1, 1), 2.5])
def test_a_bad_selection_keeps_the_selection_and_names_the_index(lab, index):
    lab.select((0, 1, 2))
    lab.select(index)
    assert "index" in lab.message.text
    assert lab.selected == (0, 1, 2)


@pytest.mark.parametrize(
    "kwargs, word",
    [({"shape": (3, 1, 3)}, "shape"), ({"shape": (3, 3)}, "shape"),
     ({"shape": (7, 3, 3)}, "shape"), ({"solid": "cube"}, "solid"), ({"margin": 0.0}, "margin"),
     ({"selected": (0, 0, 5)}, "selected")],
)
def test_bad_lesson_arguments_raise(kwargs, word):
    with pytest.raises(ValueError, match=word):
        LatticeLab(**kwargs)


def test_extreme_slider_values_never_raise(lab):
    for index in [(0, 0, 0), (2, 2, 2), (1, 1, 1), (2, 0, 1)]:
        lab.select(index)
        for values in [(s.min for s in lab.offset_sliders), (s.max for s in lab.offset_sliders)]:
            for s, v in zip(lab.offset_sliders, values, strict=True):
                s.value = v
            assert lab.message.text == ""
            assert np.isfinite(buffer(lab.object_mesh)).all()
    np.testing.assert_allclose(buffer(lab.object_mesh),
                               core_deform(lab, lab.state["control_points"]), atol=5e-6)


def test_css_classes_for_the_browser(lab):
    assert "anima-lattice" in lab._dom_classes
    for widget, css in [(lab.point_menu, "anima-lattice-point"),
                        (lab.reset_button, "anima-lattice-reset"),
                        (lab.readout, "anima-lattice-readout"),
                        *zip(lab.offset_sliders, ("anima-lattice-dx", "anima-lattice-dy",
                                                  "anima-lattice-dz"), strict=True)]:
        assert css in widget._dom_classes


# -- the travelling bulge --------------------------------------------------------------------


@pytest.fixture(scope="module")
def bulge():
    return BulgeToolView()


def test_the_trip_is_keyed_by_a_track_that_eases_in_and_out(bulge):
    s = bulge.state
    assert s["times"][0] == 0.0 and s["times"][-1] == pytest.approx(3.0)
    track = Track([0.0, 3.0], [0.0, 1.8], interpolation="catmull-rom", ends="zero")
    np.testing.assert_allclose(s["positions"], track(s["times"]), atol=1e-12)
    assert s["positions"][-1] == pytest.approx(1.8) and (np.diff(s["positions"]) >= 0).all()
    steps = np.diff(s["positions"])
    assert steps[0] < 0.1 * steps.max() and steps[-1] < 0.1 * steps.max()  # eases
    assert s["duration"] == pytest.approx(flipbook_duration(s["times"]))
    assert bulge.player.duration == pytest.approx(s["duration"])


def test_every_frame_is_the_core_tool_at_its_keyed_place(bulge):
    s = bulge.state
    tool = Lattice((-0.375, -0.3, -0.375), np.diag([0.75, 0.6, 0.75]), (3, 7, 3))
    for k in (0, 17, 45, len(s["times"]) - 1):
        moved = travelling_bulge(tool, s["positions"][k], 0.8, along="t")
        expected = moved.deform(bulge.tube.vertices)
        np.testing.assert_allclose(s["vertices"][k], expected, atol=1e-12)
        np.testing.assert_allclose(buffer(bulge.flipbook.frames[k]), expected, atol=F32)
    assert bulge.flipbook.shown == len(s["times"])


def test_the_bump_has_the_closed_form_width_halfway(bulge):
    """Halfway (t = 1.5 s) the tool's middle sits on the ring at y = 0.9, widened by
    1 + amount (B_2 + B_3 + B_4)(1/2) = 1 + 0.8 * 50/64 for degree 6."""
    s = bulge.state
    k = int(np.argmin(np.abs(s["times"] - 1.5)))
    v = s["vertices"][k]
    ring = np.abs(bulge.tube.vertices[:, 1] - 0.9) < 1e-9
    radius = np.hypot(v[ring, 0], v[ring, 2])
    np.testing.assert_allclose(radius, 0.25 * (1 + 0.8 * 50 / 64), atol=1e-12)
    far = bulge.tube.vertices[:, 1] < 0.9 - 0.3  # below the tool: untouched
    np.testing.assert_array_equal(v[far], bulge.tube.vertices[far])


def test_the_tool_wireframe_rides_on_its_track(bulge):
    s = bulge.state
    rows = s["tool_points"].reshape(-1, 3)
    np.testing.assert_allclose(buffer(bulge.tool_lines),
                               rows[lattice_edges((3, 7, 3))].reshape(-1, 3), atol=F32)
    tracks = {t.name: t for t in bulge.player.tracks}
    track = tracks["bulge-tool.position"]
    np.testing.assert_allclose(np.asarray(track.values).reshape(-1, 3)[:, 1], s["positions"],
                               atol=F32)
    assert "bulge-tube-0.position" in tracks
    assert tuple(bulge.flipbook.frames[1].position) == PARKED


def test_amount_and_length_recompute_and_zero_is_the_identity():
    view = BulgeToolView()
    view.amount_slider.value = 0.0
    np.testing.assert_allclose(view.state["vertices"],
                               np.broadcast_to(view.tube.vertices, view.state["vertices"].shape),
                               atol=1e-12)
    view.amount_slider.value = -0.6  # a pinch
    view.length_slider.value = 1.2
    k = int(np.argmin(np.abs(view.state["times"] - 1.5)))
    v = view.state["vertices"][k]
    ring = np.abs(view.tube.vertices[:, 1] - 0.9) < 1e-9
    np.testing.assert_allclose(np.hypot(v[ring, 0], v[ring, 2]), 0.25 * (1 - 0.6 * 50 / 64),
                               atol=1e-12)
    assert view.message.text == ""
    for a in (view.amount_slider.min, view.amount_slider.max):
        for length in (view.length_slider.min, view.length_slider.max):
            view.amount_slider.value, view.length_slider.value = a, length
            assert view.message.text == "" and np.isfinite(view.state["vertices"]).all()


@pytest.mark.parametrize("kwargs, word", [({"amount": 2.0}, "amount"), ({"tool_length": 0.1},
                                                                       "tool_length"),
                                          ({"duration": 0.0}, "duration"), ({"fps": 100}, "fps")])
def test_bulge_bad_arguments_raise(kwargs, word):
    with pytest.raises(ValueError, match=word):
        BulgeToolView(**kwargs)


def test_bulge_css_classes(bulge):
    assert "anima-bulge" in bulge._dom_classes
    assert "anima-bulge-player" in bulge.player.widget._dom_classes
    assert "anima-bulge-amount" in bulge.amount_slider._dom_classes
    assert "anima-bulge-length" in bulge.length_slider._dom_classes
