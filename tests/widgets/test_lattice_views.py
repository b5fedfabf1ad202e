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
    KeyedLattice,
    Lattice,
    cylinder_mesh,
    enclosing_lattice,
    lattice_edges,
    squash_lean_pose,
    travelling_bulge,
    uv_sphere,
)
from sandbox.keyframing import Track
from widgets.base.flipbook import PARKED, flipbook_duration
from widgets.lattice_views import BulgeToolView, KeyedLatticeView, LatticeLab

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
    press(lab, target, lab.point_meshes[target].position)
    assert lab.selected == (2, 1, 0) and lab.point_menu.value == target
    assert not lab.drag_plane.visible  # "turn the view" mode: no drag
    lab.press_picker.object = lab.object_mesh  # not a control point: nothing changes
    assert lab.selected == (2, 1, 0)
    for picker in (lab.press_picker, lab.drag_picker, lab.release_picker):
        assert picker in lab.viewer.renderer.controls


def press(lab, n, world_point):
    """What the browser's press picker reports: the sphere hit and the point hit (world)."""
    lab.press_picker.point = tuple(world_point)
    lab.press_picker.object = lab.point_meshes[n]
    lab.press_picker.point = tuple(np.asarray(world_point, dtype=float) + 1e-9)


def move_over_plane(lab, world_point):
    lab.drag_picker.object = lab.drag_plane
    lab.drag_picker.distance = 1.0
    lab.drag_picker.point = tuple(world_point)


def camera_plane(lab):
    """Two unit vectors spanning the plane facing the camera (the drag plane's)."""
    eye = np.asarray(lab.viewer.camera.position, dtype=float)
    look = np.asarray(lab.viewer.controls.target, dtype=float)
    normal = (eye - look) / np.linalg.norm(eye - look)
    right = np.cross([0.0, 1.0, 0.0], normal)
    right /= np.linalg.norm(right)
    return normal, right, np.cross(normal, right)


def test_dragging_a_point_slides_it_in_the_plane_facing_the_camera(lab):
    lab.mode.value = "drag"
    assert lab.viewer.controls.enabled is False  # the camera stays still while dragging
    n = np.ravel_multi_index((2, 2, 2), (3, 3, 3))
    centre = lab.lattice.grid[2, 2, 2] + lab._lift
    grab = 0.01 * np.array([1.0, -1.0, 0.5])  # pressed a little off the sphere's centre
    press(lab, n, centre + grab)
    assert lab.selected == (2, 2, 2) and lab.drag_plane.visible
    normal, right, up = camera_plane(lab)
    grab -= np.dot(grab, normal) * normal  # the sphere's surface seen on the plane
    np.testing.assert_allclose(lab.drag_plane.position, lab.lattice.grid[2, 2, 2], atol=1e-12)
    # the plane's local +z (its normal) faces the camera
    x, y, z, w = lab.drag_plane.quaternion
    plane_z = [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)]
    np.testing.assert_allclose(plane_z, normal, atol=1e-9)
    # the mouse moves by 0.2 right and 0.1 up in that plane (a hit of the drag picker)
    step = 0.2 * right + 0.1 * up
    move_over_plane(lab, centre + grab + step)
    np.testing.assert_allclose(lab.offset, step, atol=lab.offset_sliders[0].step)
    expected = lab.lattice.grid.copy()
    expected[2, 2, 2] += lab.offset
    np.testing.assert_allclose(buffer(lab.object_mesh), core_deform(lab, expected), atol=F32)
    np.testing.assert_allclose(lab.point_meshes[n].position, expected[2, 2, 2], atol=1e-12)
    # a stale hit, off the plane (reported before the plane reached the browser): ignored
    before = lab.offset.copy()
    move_over_plane(lab, centre + grab + step + 0.3 * normal)
    np.testing.assert_allclose(lab.offset, before)
    # the release ends the drag: later moves do nothing
    lab.release_picker.point = (0.0, 0.0, 0.0)
    assert not lab.drag_plane.visible
    move_over_plane(lab, centre + 0.4 * right)
    np.testing.assert_allclose(lab.offset, before)
    # a second release at the same place still ends the next drag
    press(lab, n, lab.point_meshes[n].position + lab._lift)
    assert lab.drag_plane.visible
    lab.release_picker.point = (0.0, 0.0, 0.0)
    assert not lab.drag_plane.visible


def test_a_drag_past_the_slider_range_is_clamped(lab):
    lab.mode.value = "drag"
    n = np.ravel_multi_index((0, 0, 0), (3, 3, 3))
    centre = lab.lattice.grid[0, 0, 0] + lab._lift
    press(lab, n, centre)
    _normal, right, _up = camera_plane(lab)
    move_over_plane(lab, centre + 100.0 * right)
    assert lab.message.text == ""
    for s, v in zip(lab.offset_sliders, lab.offset, strict=True):
        assert s.min <= v <= s.max
    assert np.isfinite(buffer(lab.object_mesh)).all()
    lab.mode.value = "orbit"  # back to turning the view: the drag ends
    assert lab.viewer.controls.enabled is True and not lab.drag_plane.visible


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
                        (lab.mode, "anima-lattice-mode"),
                        (lab.reset_button, "anima-lattice-reset"),
                        (lab.key_button, "anima-lattice-key"),
                        (lab.clear_keys_button, "anima-lattice-clear-keys"),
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


# -- the keyed lattice -----------------------------------------------------------------------


def test_the_example_keys_rest_squash_stretch_rest_and_every_frame_is_the_core_deformation():
    view = KeyedLatticeView()
    s = view.state
    grid = view.lattice.grid
    np.testing.assert_allclose(s["key_times"], [0.0, 0.4, 0.8, 1.4])
    keyed = KeyedLattice(view.lattice, s["key_times"],
                         [grid, squash_lean_pose(view.lattice, squash=0.35),
                          squash_lean_pose(view.lattice, squash=-0.28, lean=0.4), grid])
    np.testing.assert_allclose(s["control_points"], keyed.control_points_at(s["times"]),
                               atol=1e-12)
    lift = view._lift
    for k in (0, 12, 24, len(s["times"]) - 1):
        expected = core_deform(view, s["control_points"][k])
        np.testing.assert_allclose(s["vertices"][k], expected, atol=1e-12)
        np.testing.assert_allclose(buffer(view.object_book.frames[k]), expected + lift,
                                   atol=F32)
        rows = s["control_points"][k].reshape(-1, 3) + lift
        np.testing.assert_allclose(buffer(view.lattice_book.frames[k]),
                                   rows[lattice_edges(view.lattice.shape)].reshape(-1, 3),
                                   atol=F32)
    # at the squash key the object is 35 % lower; first and last frames are at rest
    at_squash = int(np.argmin(np.abs(s["times"] - 0.4)))
    height = np.ptp(view.solid.vertices[:, 1])
    assert np.ptp(s["vertices"][at_squash][:, 1]) == pytest.approx(0.65 * height, rel=1e-9)
    np.testing.assert_allclose(s["vertices"][0], view.solid.vertices, atol=1e-12)
    assert view.player.duration == pytest.approx(s["duration"])
    tracks = {t.name for t in view.player.tracks}
    assert "keyed-lattice-object-0.position" in tracks
    assert "keyed-lattice-edges-0.position" in tracks


def test_the_lab_poses_play_one_key_per_spacing_and_a_slider_goes_back_to_the_example():
    lab = LatticeLab()
    view = KeyedLatticeView(lab, key_spacing=0.5)
    view.play_lab_poses()  # no keys yet: a message, the example kept
    assert "0 keyed poses" in view.message.text and view.state["source"] == "example"
    lab.key_pose()
    lab.move(dy=0.3)
    lab.key_pose()
    lab.select((0, 0, 0))
    lab.move(dx=-0.2)
    lab.key_pose()
    assert "3 poses keyed" in lab.readout.value
    view.play_lab_poses()
    s = view.state
    assert view.message.text == "" and s["source"] == "lab"
    np.testing.assert_allclose(s["key_times"], [0.0, 0.5, 1.0])
    for t, pose in zip(s["key_times"], lab.keyed_poses, strict=True):
        k = int(np.argmin(np.abs(s["times"] - t)))
        assert s["times"][k] == pytest.approx(t)
        np.testing.assert_allclose(s["control_points"][k], pose, atol=1e-12)
        np.testing.assert_allclose(s["vertices"][k], core_deform(lab, pose), atol=1e-12)
    view.squash_slider.value = 0.5
    assert view.state["source"] == "example"
    lab.clear_keys()
    assert lab.keyed_poses == [] and "0 poses keyed" in lab.readout.value


@pytest.mark.parametrize("kwargs, word", [
    ({"lab": "lab"}, "lab"), ({"squash": 0.9}, "squash"), ({"lean": 2.0}, "lean"),
    ({"key_spacing": 0.0}, "key_spacing"), ({"shape": (3, 9, 3)}, "shape"), ({"fps": 0}, "fps"),
])
def test_keyed_lattice_bad_arguments_raise(kwargs, word):
    with pytest.raises(ValueError, match=word):
        KeyedLatticeView(**kwargs)


def test_keyed_lattice_extreme_sliders_never_raise():
    view = KeyedLatticeView()
    for squash, lean in [(0.6, 1.0), (0.6, -1.0), (0.0, 0.0), (0.0, 1.0)]:
        view.squash_slider.value, view.lean_slider.value = squash, lean
        assert view.message.text == ""
        assert np.isfinite(view.state["vertices"]).all()
    assert "anima-keyed-lattice" in view._dom_classes
    for widget, css in [(view.squash_slider, "anima-keyed-lattice-squash"),
                        (view.lean_slider, "anima-keyed-lattice-lean"),
                        (view.lab_button, "anima-keyed-lattice-lab"),
                        (view.readout, "anima-keyed-lattice-readout")]:
        assert css in widget._dom_classes
