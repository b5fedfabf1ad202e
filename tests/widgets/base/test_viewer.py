"""Tests for widgets.base.viewer: the 3D preview's state (headless; the browser tests look at it)."""

import numpy as np
import pytest
import pythreejs as p3
from scipy.spatial.transform import Rotation

from sandbox.rotations import quat_look_at
from widgets.base.viewer import MESH_KINDS, Viewer3D, make_mesh, show_scene


def helpers_of(viewer, kind):
    return [c for c in viewer.scene.children if isinstance(c, kind)]


def test_default_scene_has_lights_grid_axes_and_a_y_up_camera():
    viewer = Viewer3D()
    assert (viewer.renderer.width, viewer.renderer.height) == (680, 400)
    assert viewer.camera.aspect == pytest.approx(680 / 400)
    assert tuple(viewer.camera.up) == (0, 1, 0)
    assert len(helpers_of(viewer, p3.AmbientLight)) == 1
    assert len(helpers_of(viewer, p3.DirectionalLight)) == 1
    (grid,) = helpers_of(viewer, p3.GridHelper)
    assert grid.position[1] < 0 and abs(grid.position[1]) < 0.01  # just under the floor
    assert len(helpers_of(viewer, p3.AxesHelper)) == 1  # three.js colours x, y, z = R, G, B
    assert viewer.controls.controlling is viewer.camera
    assert tuple(viewer.controls.target) == (0.0, 0.0, 0.0)
    assert viewer.renderer.controls == (viewer.controls,) or list(viewer.renderer.controls) == [viewer.controls]
    assert viewer.renderer.scene is viewer.scene and viewer.renderer.camera is viewer.camera
    assert viewer.renderer._view_count == 0  # views are counted (playback waits for one)
    assert viewer.widget is viewer.renderer
    assert viewer.names == ()


@pytest.mark.parametrize(
    "eye, target",
    [((2.8, 2.0, 3.6), (0.0, 0.0, 0.0)), ((2.8, 2.0, 3.6), (0.0, 0.5, 0.0)), ((0, 0, 5), (0, 0, 0)), ((-3, 1, -2), (1, 1, 1)),
     ((0, 6, 0), (0, 0, 0))],  # the last one straight from above
)
def test_camera_starts_aimed_at_the_orbit_target(eye, target):
    viewer = Viewer3D(camera_position=eye, target=target)
    # three.js cameras look down their local -z; the quaternion trait is (x, y, z, w)
    turn = Rotation.from_quat(viewer.camera.quaternion)
    forward = np.subtract(target, eye) / np.linalg.norm(np.subtract(target, eye))
    np.testing.assert_allclose(turn.apply([0.0, 0.0, -1.0]), forward, atol=1e-4)
    if abs(forward[1]) < 0.99:  # no roll: the camera's x axis stays horizontal
        assert abs(turn.apply([1.0, 0.0, 0.0])[1]) < 1e-9
        assert turn.apply([0.0, 1.0, 0.0])[1] > 0


def test_the_camera_orientation_comes_from_the_core():
    viewer = Viewer3D(camera_position=(-3, 1, -2), target=(1, 1, 1))
    q = quat_look_at((-3, 1, -2), (1, 1, 1))  # [s, x, y, z]; three.js keeps (x, y, z, w)
    np.testing.assert_allclose(viewer.camera.quaternion, np.roll(q, -1), atol=1e-12)


def test_options_size_and_hide_helpers():
    viewer = Viewer3D(480, 320, grid_size=0, axes_size=0, camera_position=(0, 5, 5), target=(0, 0, 0))
    assert (viewer.renderer.width, viewer.renderer.height) == (480, 320)
    assert not helpers_of(viewer, p3.GridHelper) and not helpers_of(viewer, p3.AxesHelper)
    assert tuple(viewer.camera.position) == (0.0, 5.0, 5.0)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"width": 0}, "`width` must be a finite positive number; got 0"),
        ({"fov": 200}, r"`fov` must lie in \[1, 179\]; got 200"),
        ({"camera_position": (0, 0, 0)}, "`camera_position` must differ from `target`"),
        ({"target": (0, np.nan, 0)}, "`target` must be finite"),
        ({"camera_position": (1, 2)}, r"`camera_position` must have shape \(\.\.\., 3\)"),
        ({"grid_size": -1}, "`grid_size` must be a finite non-negative number"),
    ],
)
def test_bad_options(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Viewer3D(**kwargs)


def test_add_get_remove_by_name():
    viewer = Viewer3D()
    ball = make_mesh("sphere", "ball")
    assert viewer.add(ball) is ball
    assert ball in viewer.scene.children
    assert viewer["ball"] is ball and viewer.get("ball") is ball
    assert "ball" in viewer and ball in viewer
    assert viewer.add(ball) is ball  # adding twice is harmless
    assert viewer.scene.children.count(ball) == 1
    crate = viewer.add(p3.Mesh(p3.BoxBufferGeometry(), p3.MeshStandardMaterial()), name="crate")
    assert crate.name == "crate" and viewer.names == ("ball", "crate")
    assert viewer.remove("ball") is ball
    assert ball not in viewer.scene.children and "ball" not in viewer
    viewer.remove(crate)
    assert viewer.names == ()


def test_add_refuses_bad_names_and_objects():
    viewer = Viewer3D()
    viewer.add(make_mesh("sphere", "ball"))
    with pytest.raises(ValueError, match="an object named 'ball' is already in the viewer"):
        viewer.add(make_mesh("box", "ball"))
    with pytest.raises(ValueError, match="must be a non-empty string; got ''"):
        viewer.add(p3.Group())
    with pytest.raises(ValueError, match=r"must not contain .* got 'arm\.upper' with '\.'"):
        viewer.add(p3.Group(), name="arm.upper")
    with pytest.raises(ValueError, match="reserved"):
        viewer.add(p3.Group(), name="viewer-grid")
    with pytest.raises(ValueError, match="must be a pythreejs Object3D; got str"):
        viewer.add("ball")
    with pytest.raises(ValueError, match="no object named 'nope' in the viewer; known: 'ball'"):
        viewer.get("nope")
    with pytest.raises(ValueError, match="is not in this viewer"):
        viewer.remove(p3.Group(name="stray"))


def test_make_mesh_kinds():
    sphere = make_mesh("sphere", "s", 0.3, position=(1, 2, 3))
    assert isinstance(sphere, p3.Mesh) and sphere.geometry.radius == 0.3
    assert tuple(sphere.position) == (1.0, 2.0, 3.0)
    box = make_mesh("box", "b", (0.5, 0.2, 0.1))
    assert (box.geometry.width, box.geometry.height, box.geometry.depth) == (0.5, 0.2, 0.1)
    cube = make_mesh("box", "c", 0.3)
    assert cube.geometry.width == cube.geometry.depth == 0.3
    arrow = make_mesh("arrow", "a", 2.0, color="#00ff00")
    assert isinstance(arrow, p3.Group) and len(arrow.children) == 2
    shaft, head = arrow.children
    assert head.position[1] > shaft.position[1] > 0  # points along +y
    assert shaft.material.color == "#00ff00"
    assert set(MESH_KINDS) == {"sphere", "box", "arrow"}


def test_make_mesh_opacity_sets_transparency():
    assert not make_mesh("sphere", "s").material.transparent
    ghost = make_mesh("sphere", "g", opacity=0.4)
    assert ghost.material.transparent and ghost.material.opacity == pytest.approx(0.4)


@pytest.mark.parametrize(
    "args, kwargs, message",
    [
        (("cone", "x"), {}, "`kind` must be one of 'sphere', 'box', 'arrow'; got 'cone'"),
        (("sphere", "x", -1), {}, "`size` must be a finite positive number; got -1"),
        (("box", "x", (1, 0, 1)), {}, r"positive edge or 3 positive sides; got \[1.0, 0.0, 1.0\]"),
        (("box", "x", (1, 1)), {}, "positive edge or 3 positive sides"),
        (("sphere", "a/b"), {}, "must not contain"),
        (("sphere", "x"), {"opacity": 1.5}, r"`opacity` must lie in \[0, 1\]; got 1.5"),
    ],
)
def test_make_mesh_errors(args, kwargs, message):
    with pytest.raises(ValueError, match=message):
        make_mesh(*args, **kwargs)


def test_show_scene_builds_a_viewer_and_displays_as_the_renderer():
    viewer = show_scene([make_mesh("sphere", "ball")], width=320, height=240)
    assert viewer.names == ("ball",) and viewer.renderer.width == 320
    bundle = viewer._repr_mimebundle_()
    assert bundle["application/vnd.jupyter.widget-view+json"]["model_id"] == viewer.renderer.model_id


def test_add_group_registers_members_and_sends_one_child():
    viewer = Viewer3D()
    before = len(viewer.scene.children)
    members = [p3.Object3D(name=f"m{i}") for i in range(300)]
    group = viewer.add_group("pool", members)
    assert len(viewer.scene.children) == before + 1 and group.children == tuple(members)
    assert viewer.get("m17") is members[17] and "pool" in viewer and members[299] in viewer
    with pytest.raises(ValueError, match=r"unique.*'m3'"):
        viewer.add_group("again", [p3.Object3D(name="m3")])
    with pytest.raises(ValueError, match=r"unique.*'x'"):
        viewer.add_group("twins", [p3.Object3D(name="x"), p3.Object3D(name="x")])
    with pytest.raises(ValueError, match="Object3D"):
        viewer.add_group("bad", [p3.Object3D(name="ok"), "not an object"])
    assert "ok" not in viewer and "twins" not in viewer  # a refused group adds nothing
    viewer.remove("pool")
    assert len(viewer.scene.children) == before and "m17" not in viewer and "pool" not in viewer
