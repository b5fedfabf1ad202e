"""Views of free-form deformation: a lattice whose control points a student moves, and a
deformation tool that travels along a tube.

:class:`LatticeLab` puts an object (a sphere from :func:`sandbox.deformation.uv_sphere` or a
cylinder from :func:`sandbox.deformation.cylinder_mesh`) inside an L x M x N lattice
(:func:`sandbox.deformation.enclosing_lattice`), drawn as small spheres joined by line
segments (:func:`sandbox.deformation.lattice_edges`). A student selects a control point, by
clicking its sphere in the 3D view or from a menu, and moves it by dragging it in the view
(with "drag points" on: the point slides in the plane facing the camera) or with three
sliders; the object follows through :meth:`sandbox.deformation.Lattice.bind`, whose
Bernstein weights are computed once, so each move is one matrix product
(:meth:`sandbox.deformation.BoundPoints.deform`).

:class:`BulgeToolView` keys the position of :func:`sandbox.deformation.travelling_bulge` with a
chapter 02 :class:`sandbox.keyframing.Track` (an ease in and out over about 3 s), deforms a
standing tube by the tool at every frame in the core, and plays the frames in the browser as a
flipbook (:mod:`widgets.base.flipbook`); the tool's lattice rides along on a keyframe track.

Every vertex position is computed by the core; this module only converts and draws.
Conventions: y up, scene units; control points indexed [i, j, k] along the lattice's edges
S, T, U (here x, y, z), with the flat index of ``control_points.reshape(-1, 3)``.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

from typing import Any

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.checks import check_choice, check_in_range, check_int, check_positive
from sandbox.deformation import (
    KeyedLattice,
    Lattice,
    SolidMesh,
    cylinder_mesh,
    enclosing_lattice,
    lattice_edges,
    squash_lean_pose,
    travelling_bulge,
    uv_sphere,
)
from sandbox.keyframing import Track, frame_times
from sandbox.rotations import quat_look_at

from .base.controls import slider
from .base.convert import float32_array, threejs_quat_tuple, vector_tuple
from .base.flipbook import Flipbook, flipbook_duration
from .base.lab import ClipView, Lab
from .base.style import CHARCOAL_GRAY, DARK_GRAY, GRAY, RED, STEEL_BLUE
from .base.throttle import Throttle
from .base.viewer import Viewer3D

__all__ = [
    "DRAG_MODES",
    "SOLIDS",
    "BulgeToolView",
    "KeyedLatticeView",
    "LatticeLab",
    "show_bulge_tool",
    "show_keyed_lattice",
    "show_lattice",
]

#: The objects a :class:`LatticeLab` can deform.
SOLIDS = ("sphere", "tube")
_OBJECT_COLOUR = STEEL_BLUE
_POINT_COLOUR = CHARCOAL_GRAY
_SELECTED_COLOUR = RED
_EDGE_COLOUR = DARK_GRAY
_TUBE_RADIUS, _TUBE_HEIGHT = 0.25, 1.8  # the bulge tool's tube
#: What a press and drag in a :class:`LatticeLab`'s view does: turn the camera, or move the
#: pressed control point (the camera then stays still).
DRAG_MODES = (("turn the view", "orbit"), ("drag points", "drag"))
_UNPICKED = (0.0, -1.0e9, 0.0)  # a picker's point reset after each press or release
_CAMERA_OFFSET = np.array([1.2, 0.9, 2.7])  # from the lattice's centre, in lattice sizes: room
# above it for a dragged point
_DRAG_INTERVAL = 0.03  # least time between two recomputes while a point is dragged (s)
_ON_PLANE = 1e-4  # a hit this far (relative to the lattice's size) off the drag plane is stale


def _solid(solid: str | SolidMesh) -> SolidMesh:
    """The object to deform: a named solid of the chapter, or a mesh given."""
    if isinstance(solid, SolidMesh):
        return solid
    if check_choice("solid", solid, SOLIDS) == "sphere":
        return uv_sphere(radius=0.6, center=(0.0, 0.75, 0.0), rings=24, segments=48)
    return cylinder_mesh(radius=0.3, height=1.5, segments=32, rings=30)


def _dims(shape: npt.ArrayLike) -> list[int]:
    """Control points per direction, three integers 2 to 6, checked."""
    dims = [check_int(f"shape[{a}]", n, low=2, high=6)
            for a, n in enumerate(np.ravel(np.asarray(shape, dtype=object)))]
    if len(dims) != 3:
        raise ValueError(f"`shape` must hold three integers (L+1, M+1, N+1); got {shape!r}")
    return dims


def _framing(lattice: Lattice) -> tuple[float, np.ndarray, float]:
    """How a view shows a lattice: the lift that puts its lowest grid point just above the
    floor, the centre of its grid (lifted) and its largest size."""
    rows = lattice.grid.reshape(-1, 3)
    low, high = rows.min(axis=0), rows.max(axis=0)
    size = float((high - low).max())
    lift = max(0.0, -float(low[1])) + 0.02 * size
    return lift, 0.5 * (low + high) + [0.0, lift, 0.0], size


def _edge_geometry(rows: np.ndarray, edges: np.ndarray) -> p3.BufferGeometry:
    """The lattice's segments for control points ``rows`` (P, 3): two rows per edge."""
    return p3.BufferGeometry(attributes={"position": p3.BufferAttribute(
        float32_array("edges", rows[edges].reshape(-1, 3)))})


def _mesh(name: str, vertices: np.ndarray, index: p3.BufferAttribute,
          material: p3.Material) -> p3.Mesh:
    geometry = p3.BufferGeometry(
        attributes={"position": p3.BufferAttribute(float32_array("vertices", vertices))},
        index=index)
    return p3.Mesh(geometry, material, name=name)


def _index(faces: np.ndarray) -> p3.BufferAttribute:
    kind = np.uint16 if faces.max() < 65_536 else np.uint32
    return p3.BufferAttribute(np.ascontiguousarray(faces.ravel(), dtype=kind), normalized=False)


def _object_material() -> p3.MeshStandardMaterial:
    return p3.MeshStandardMaterial(color=_OBJECT_COLOUR, flatShading=True, roughness=0.55,
                                   metalness=0.05, side="DoubleSide")


class LatticeLab(Lab):
    """Move the control points of a lattice round an object; the object follows.

    A :class:`~widgets.base.lab.Lab`: a move of the dx, dy, dz sliders (throttled) sets the
    selected control point to its grid place plus (dx, dy, dz), asks the bound points for the
    deformed vertices (one matrix product) and writes them into the object's vertex buffer in
    place; the lattice's spheres and segments follow. Selecting another point (a click on its
    sphere, or the menu) sets the sliders to that point's offset; Reset puts every point back.

    Dragging: with the mode "drag points", pressing a sphere selects it and shows an invisible
    plane through it facing the camera (the camera's pose as the browser last reported it);
    moving the mouse slides the point in that plane (three pickers report the press, the moves
    over the plane and the release; the sliders take the point's new offset, clamped to their
    range, and recompute throttled). The camera does not turn in that mode.

    Parameters
    ----------
    solid : {"sphere", "tube"} or SolidMesh
        The object: a sphere or a standing cylinder, or any closed mesh.
    shape : sequence of 3 int
        Control points per direction (L+1, M+1, N+1), each 2 to 6: (3, 3, 3) by default,
        (4, 4, 4) for a finer lattice.
    margin : float
        Room between the object and the lattice, as a fraction of the object's largest size.
    selected : sequence of 3 int, optional
        The control point [i, j, k] selected first (default the middle of the top layer).
    width, height : int
        Size of the 3D view (CSS pixels).

    Attributes
    ----------
    solid : SolidMesh
        The object at rest.
    lattice : Lattice
        The frame and the undeformed grid (its control points are not changed: the shown
        ones are ``state["control_points"]``).
    bound : BoundPoints
        The object's vertices bound to the lattice (weights computed once).
    viewer : Viewer3D
    object_mesh : pythreejs.Mesh
        ``geometry.attributes["position"].array`` is the core's deformed vertices (float32).
    edge_lines : pythreejs.LineSegments
        The lattice's segments, two rows per edge of :func:`lattice_edges`.
    point_meshes : list of pythreejs.Mesh
        One sphere per control point, in flat order.
    press_picker : pythreejs.Picker
        A press on a control point's sphere selects it (and starts a drag in "drag" mode).
    drag_plane : pythreejs.Mesh
        The invisible plane a dragged point slides in; visible to the pickers only during a
        drag.
    drag_picker, release_picker : pythreejs.Picker
        Mouse moves over the drag plane, and the release that ends the drag.
    mode : ipywidgets.ToggleButtons
        :data:`DRAG_MODES`, CSS class ``anima-lattice-mode``.
    point_menu : ipywidgets.Dropdown
        CSS class ``anima-lattice-point``; values are flat indices.
    offset_sliders : tuple of ipywidgets.FloatSlider
        dx, dy, dz of the selected point from its grid place (CSS classes
        ``anima-lattice-dx``, ``-dy``, ``-dz``), bounded to about 0.6 of the lattice's largest
        edge, in 100 steps each way.
    reset_button : ipywidgets.Button
        CSS class ``anima-lattice-reset``.
    key_button, clear_keys_button : ipywidgets.Button
        Keep the shown control points as the next key, or forget the keys (CSS classes
        ``anima-lattice-key``, ``anima-lattice-clear-keys``).
    keyed_poses : list of ndarray
        The poses keyed so far, each (L+1, M+1, N+1, 3); a :class:`KeyedLatticeView` made
        with this lab plays them.
    readout : ipywidgets.HTML
        CSS class ``anima-lattice-readout``.
    message : MessageLine
    state : dict
        What is shown: ``"control_points"`` (L+1, M+1, N+1, 3), ``"vertices"`` (n, 3) and
        ``"selected"`` (a flat index).

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(self, solid: str | SolidMesh = "sphere", shape: npt.ArrayLike = (3, 3, 3),
                 margin: float = 0.15, selected: npt.ArrayLike | None = None,
                 width: int = 720, height: int = 440) -> None:
        super().__init__()
        dims = _dims(shape)
        self.solid = _solid(solid)
        margin = check_positive("margin", margin)
        self.lattice = enclosing_lattice(self.solid.vertices, dims, margin)
        self.bound = self.lattice.bind(self.solid.vertices)
        self.edges = lattice_edges(self.lattice.shape)
        self._syncing = False  # set while the sliders are moved to show a selection
        self.keyed_poses: list[np.ndarray] = []  # poses keyed with "Key this pose"
        self._pending: npt.ArrayLike | None = None  # control points given whole
        first = (dims[0] // 2, dims[1] - 1, dims[2] // 2) if selected is None else selected
        self._build_scene(width, height)
        self._build_controls(self._flat(first, "selected"))
        self._start([self.viewer.widget],
                    [[self.mode, self.point_menu, self.reset_button],
                     [self.key_button, self.clear_keys_button], *self.offset_sliders],
                    watch=list(self.offset_sliders), throttle=0.03, below=[self.readout],
                    css_class="anima-lattice")

    # -- building ------------------------------------------------------------------------------
    def _build_scene(self, width: int, height: int) -> None:
        """The viewer, the object, the lattice's segments and its control-point spheres."""
        grid = self.lattice.grid
        lift, centre, size = _framing(self.lattice)  # the whole lattice above the floor
        self.viewer = Viewer3D(width=width, height=height, target=centre,
                               camera_position=centre + size * _CAMERA_OFFSET,
                               grid_size=max(2.0, round(3 * size)), axes_size=0.3 * size)
        self.object_mesh = _mesh("lattice-object", self.solid.vertices, _index(self.solid.faces),
                                 _object_material())
        self.edge_lines = p3.LineSegments(_edge_geometry(grid.reshape(-1, 3), self.edges),
                                          p3.LineBasicMaterial(color=_EDGE_COLOUR, linewidth=1),
                                          name="lattice-edges")
        ball = p3.SphereBufferGeometry(radius=0.028 * size, widthSegments=12, heightSegments=8)
        self._point_material = p3.MeshStandardMaterial(color=_POINT_COLOUR, roughness=0.5)
        self._selected_material = p3.MeshStandardMaterial(color=_SELECTED_COLOUR,
                                                          emissive=_SELECTED_COLOUR,
                                                          emissiveIntensity=0.35, roughness=0.4)
        self.point_meshes = [
            p3.Mesh(ball, self._point_material, name=f"lattice-point-{i}-{j}-{k}",
                    position=vector_tuple("control point", grid[i, j, k]))
            for i, j, k in np.ndindex(*self.lattice.shape)]
        points = p3.Group(name="lattice-points", children=tuple(self.point_meshes))
        group = self.viewer.add_group("lattice-scene", [self.object_mesh, self.edge_lines,
                                                        points])
        group.position = (0.0, lift, 0.0)
        self._lift = np.array([0.0, lift, 0.0])
        self._size = size
        self.drag_plane = p3.Mesh(
            p3.PlaneBufferGeometry(width=60.0 * size, height=60.0 * size),
            p3.MeshBasicMaterial(transparent=True, opacity=0.0, depthWrite=False,
                                 side="DoubleSide"),
            name="lattice-drag-plane", visible=False)
        group.add(self.drag_plane)
        self.press_picker = p3.Picker(controlling=points, event="mousedown", point=_UNPICKED)
        self.drag_picker = p3.Picker(controlling=self.drag_plane, event="mousemove")
        self.release_picker = p3.Picker(controlling=self.drag_plane, event="mouseup",
                                        point=_UNPICKED)
        self.viewer.renderer.controls = [*self.viewer.renderer.controls, self.press_picker,
                                         self.drag_picker, self.release_picker]
        self._drag: dict[str, np.ndarray] | None = None  # the grab, while a point is dragged
        self._drag_update = Throttle(self.update, _DRAG_INTERVAL)
        self.press_picker.observe(self._on_press, names=["object", "point"])
        self.drag_picker.observe(self._on_drag, names="point")
        self.release_picker.observe(self._on_release, names=["object", "point", "distance"])

    def _build_controls(self, selected: int) -> None:
        """The point menu, the offset sliders, Reset and the readout."""
        options = [(f"[{i}, {j}, {k}]", n) for n, (i, j, k) in
                   enumerate(np.ndindex(*self.lattice.shape))]
        self.point_menu = ipw.Dropdown(options=options, value=selected,
                                       description="control point",
                                       style={"description_width": "initial"},
                                       layout=ipw.Layout(width="240px"))
        self.point_menu.add_class("anima-lattice-point")
        # 100 steps each way, the step rounded so that 0 lies on the browser's step grid
        step = max(round(0.006 * float(np.linalg.norm(self.lattice.axes, axis=1).max()), 3), 0.001)
        reach = 100 * step
        self.offset_sliders = tuple(
            slider(f"d{axis}", 0.0, -reach, reach, step, f"anima-lattice-d{axis}", width="330px",
                   readout_format=".3f")
            for axis in "xyz")
        self.reset_button = ipw.Button(description="Reset", icon="undo",
                                       tooltip="Put every control point back on the grid",
                                       layout=ipw.Layout(width="auto"))
        self.reset_button.add_class("anima-lattice-reset")
        self.reset_button.on_click(lambda _button: self.reset())
        self.key_button = ipw.Button(description="Key this pose", icon="key",
                                     tooltip="Keep the lattice as it is now as the next key "
                                             "(played by the keyed lattice below)",
                                     layout=ipw.Layout(width="auto"))
        self.key_button.add_class("anima-lattice-key")
        self.key_button.on_click(lambda _button: self.key_pose())
        self.clear_keys_button = ipw.Button(description="Clear keys", icon="trash",
                                            layout=ipw.Layout(width="auto"))
        self.clear_keys_button.add_class("anima-lattice-clear-keys")
        self.clear_keys_button.on_click(lambda _button: self.clear_keys())
        self.readout = ipw.HTML()
        self.readout.add_class("anima-lattice-readout")
        self.mode = ipw.ToggleButtons(options=DRAG_MODES, value="orbit",
                                      tooltips=["Press and drag to turn the camera",
                                                "Press a sphere and drag it; the camera stays"],
                                      style={"button_width": "auto"})
        self.mode.add_class("anima-lattice-mode")
        self.point_menu.observe(lambda _change: self._show_selection(), names="value")
        self.mode.observe(lambda change: self._set_mode(change["new"]), names="value")

    # -- what a student (or a notebook) does -----------------------------------------------------
    @property
    def selected(self) -> tuple[int, int, int]:
        """The selected control point [i, j, k]."""
        i, j, k = np.unravel_index(int(self.point_menu.value), self.lattice.shape)
        return int(i), int(j), int(k)

    @property
    def offset(self) -> np.ndarray:
        """The sliders' (dx, dy, dz)."""
        return np.array([s.value for s in self.offset_sliders], dtype=float)

    def select(self, index: int | npt.ArrayLike) -> None:
        """Select a control point, given [i, j, k] or its flat index; a bad index shows a
        message naming ``index`` and keeps the selection."""
        with self.message.catching(exceptions=(ValueError,)):
            self.point_menu.value = self._flat(index, "index")

    def move(self, dx: float | None = None, dy: float | None = None,
             dz: float | None = None) -> None:
        """Set the selected point's offset (the sliders clamp to their range) and deform once."""
        self._syncing = True
        try:
            for s, v in zip(self.offset_sliders, (dx, dy, dz), strict=True):
                if v is not None:
                    s.value = float(np.clip(v, s.min, s.max))
        finally:
            self._syncing = False
        self.update()

    def set_control_points(self, control_points: npt.ArrayLike) -> None:
        """Show the object deformed by a whole array of control points, shape (L+1, M+1, N+1,
        3); a wrong shape or a NaN shows the core's message and keeps what is shown."""
        self._pending = control_points
        try:
            self.update()
        finally:
            self._pending = None
        self._sync_sliders()

    def key_pose(self) -> None:
        """Keep the control points shown as the next key (see :attr:`keys`)."""
        if self.state is not None:
            self.keyed_poses.append(np.array(self.state["control_points"], dtype=float))
            self.readout.value = self._readout(self.state)

    def clear_keys(self) -> None:
        """Forget the keyed poses."""
        self.keyed_poses.clear()
        if self.state is not None:
            self.readout.value = self._readout(self.state)

    def reset(self) -> None:
        """Every control point back on the grid: the object at rest."""
        self.set_control_points(self.lattice.grid)

    def update(self) -> None:
        """Deform and show (see :meth:`compute`); waits while the sliders are being set."""
        if not self._syncing:
            super().update()

    # -- the core call and the view ------------------------------------------------------------
    def compute(self) -> dict[str, Any]:
        """The control points shown with the selected one at its grid place plus the sliders'
        offset (or the whole array given to :meth:`set_control_points`), and the object's
        vertices deformed by them: ``{"control_points", "vertices", "selected"}``."""
        flat = int(self.point_menu.value)
        if self._pending is not None:
            given = self._pending
        else:
            shown = self.lattice.grid if self.state is None else self.state["control_points"]
            given = np.array(shown, dtype=float)
            rows = given.reshape(-1, 3)
            rows[flat] = self.lattice.grid.reshape(-1, 3)[flat] + self.offset
        vertices = self.bound.deform(given)  # checks the shape and finiteness
        return {"control_points": np.array(given, dtype=float), "vertices": vertices,
                "selected": flat}

    def show(self, state: dict[str, Any]) -> None:
        """Write the vertices into the object's buffer in place, move the segments and the
        spheres that moved, mark the selected sphere and rewrite the readout."""
        self.object_mesh.geometry.attributes["position"].array = float32_array(
            "vertices", state["vertices"])
        rows = state["control_points"].reshape(-1, 3)
        self.edge_lines.geometry.attributes["position"].array = float32_array(
            "edges", rows[self.edges].reshape(-1, 3))
        before = None if self.state is None else self.state["control_points"].reshape(-1, 3)
        was = None if self.state is None else self.state["selected"]
        for n, mesh in enumerate(self.point_meshes):
            material = self._selected_material if n == state["selected"] else self._point_material
            moved = before is None or not np.array_equal(before[n], rows[n])
            if not moved and n not in (was, state["selected"]):
                continue
            with mesh.hold_sync():
                mesh.position = vector_tuple("control point", rows[n])
                mesh.material = material
        self.readout.value = self._readout(state)

    def _readout(self, state: dict[str, Any]) -> str:
        grid = self.lattice.grid.reshape(-1, 3)
        rows = state["control_points"].reshape(-1, 3)
        moved = int(np.count_nonzero(np.any(rows != grid, axis=1)))
        i, j, k = np.unravel_index(state["selected"], self.lattice.shape)
        d = rows[state["selected"]] - grid[state["selected"]]
        L, M, N = self.lattice.degrees
        keyed = len(self.keyed_poses)
        return (f"<div style='font-size:12px'>control point <b>[{i}, {j}, {k}]</b> of "
                f"{rows.shape[0]} ({L + 1} x {M + 1} x {N + 1}, degrees {L}, {M}, {N}) moved by "
                f"({d[0]:+.3f}, {d[1]:+.3f}, {d[2]:+.3f}); {moved} point"
                f"{'s' if moved != 1 else ''} off the grid; {keyed} pose"
                f"{'s' if keyed != 1 else ''} keyed. Click a sphere to select it; with "
                f"<i>drag points</i> on, drag it in the view.</div>")

    # -- selection -----------------------------------------------------------------------------
    def _flat(self, index: int | npt.ArrayLike, name: str) -> int:
        """A flat control-point index from [i, j, k] or a flat index, checked."""
        count = int(np.prod(self.lattice.shape))
        if np.ndim(index) == 0:
            return check_int(name, index, low=0, high=count - 1)
        ijk = np.ravel(np.asarray(index, dtype=object))
        if ijk.size != 3:
            raise ValueError(f"`{name}` must be [i, j, k] or a flat index; got {index!r}")
        i, j, k = (check_int(f"{name}[{a}]", v, low=0, high=self.lattice.shape[a] - 1)
                   for a, v in enumerate(ijk))
        return int(np.ravel_multi_index((i, j, k), self.lattice.shape))

    def _sync_sliders(self) -> None:
        """Show the selected point's offset on the sliders (clamped), without recomputing."""
        if self.state is None:
            return
        flat = int(self.point_menu.value)
        d = (self.state["control_points"].reshape(-1, 3)[flat]
             - self.lattice.grid.reshape(-1, 3)[flat])
        self._syncing = True
        try:
            for s, v in zip(self.offset_sliders, d, strict=True):
                s.value = float(np.clip(v, s.min, s.max))
        finally:
            self._syncing = False

    def _show_selection(self) -> None:
        self._sync_sliders()
        self.update()

    def _point_of(self, picked: object) -> int | None:
        """The flat index of the control point whose sphere is ``picked``, or None."""
        for n, mesh in enumerate(self.point_meshes):
            if mesh is picked:
                return n
        return None

    def _set_mode(self, mode: str) -> None:
        """Orbit the camera, or drag points with the camera still."""
        self.viewer.controls.enabled = mode == "orbit"
        if mode == "orbit":
            self._end_drag()

    def _on_press(self, change: dict) -> None:
        """A press on a sphere selects its point; in "drag" mode it also starts a drag."""
        picker = self.press_picker
        n = self._point_of(picker.object)
        if n is None or tuple(picker.point) == _UNPICKED:
            return
        if n != self.point_menu.value:
            self.point_menu.value = n
        if self.mode.value == "drag" and self.state is not None:
            self._start_drag(n, np.asarray(picker.point, dtype=float) - self._lift)
        picker.point = _UNPICKED  # the next press reports a change even at the same pixel

    def _start_drag(self, n: int, hit: np.ndarray) -> None:
        """Show the drag plane through point ``n``, facing the camera; remember the grab
        (where the sphere was pressed, relative to its centre)."""
        centre = self.state["control_points"].reshape(-1, 3)[n]
        eye = np.asarray(self.viewer.camera.position, dtype=float) - self._lift
        look = np.asarray(self.viewer.controls.target, dtype=float) - self._lift
        normal = (eye - look) / np.linalg.norm(eye - look)
        grab = hit - centre  # on the sphere's surface: keep the part in the plane
        self._drag = {"point": centre, "normal": normal,
                      "grab": grab - np.dot(grab, normal) * normal}
        with self.drag_plane.hold_sync():
            self.drag_plane.position = vector_tuple("drag plane", centre)
            self.drag_plane.quaternion = threejs_quat_tuple(quat_look_at(eye, look))
            self.drag_plane.visible = True

    def _on_drag(self, change: dict) -> None:
        """A mouse move over the drag plane: the dragged point follows (through the
        sliders, clamped to their range)."""
        drag, picker = self._drag, self.drag_picker
        if drag is None or picker.object is not self.drag_plane or picker.distance is None:
            return
        hit = np.asarray(picker.point, dtype=float) - self._lift
        if abs(float(np.dot(hit - drag["point"], drag["normal"]))) > _ON_PLANE * self._size:
            return  # reported before the plane reached the browser
        flat = int(self.point_menu.value)
        offset = hit - drag["grab"] - self.lattice.grid.reshape(-1, 3)[flat]
        self._syncing = True  # the three sliders move together: one recompute
        try:
            for s, v in zip(self.offset_sliders, offset, strict=True):
                s.value = float(np.clip(v, s.min, s.max))
        finally:
            self._syncing = False
        self._drag_update()

    def _on_release(self, change: dict) -> None:
        if tuple(self.release_picker.point) != _UNPICKED:
            self._end_drag()
            self.release_picker.point = _UNPICKED

    def _end_drag(self) -> None:
        self._drag = None
        self.drag_plane.visible = False


def show_lattice(**options) -> LatticeLab:
    """One call: a :class:`LatticeLab` (see its parameters)."""
    return LatticeLab(**options)


class BulgeToolView(ClipView):
    """A deformation tool travelling up a tube: a bulged lattice keyed in time, played back.

    The tool is a lattice round the tube's cross-section, ``tool_length`` long, with 7 layers
    of control points along the tube; :func:`sandbox.deformation.travelling_bulge` widens its
    middle layers by ``amount`` and slides it by a position keyed with a
    :class:`sandbox.keyframing.Track` (from below the middle of the tool at the tube's foot to
    its top, easing in and out). Every frame is deformed by the core and played by a
    :class:`~widgets.base.playback.ClipPlayer` as a flipbook; the tool's wireframe rides along
    on a position track. A change of a slider (on release) computes the clip again.

    Parameters
    ----------
    amount : float
        Widening of the tool's middle layers, -0.6 (a pinch) to 1.5.
    tool_length : float
        Length of the tool along the tube, 0.3 to 1.2 scene units.
    duration : float
        Length of the trip (s).
    fps : float
        Frames per second of the flipbook.
    autoplay : bool
        Play as soon as the browser shows the view.
    width, height : int
        Size of the 3D view.

    Attributes
    ----------
    tube : SolidMesh
        The tube at rest (radius 0.25, from y = 0 to 1.8).
    viewer : Viewer3D
    flipbook : Flipbook
        One tube mesh per frame.
    tool_lines : pythreejs.LineSegments
        The tool's lattice, drawn at its starting place and moved by its position track.
    player : ClipPlayer
        CSS classes of the kit (``anima-play``, ``anima-scrubber`` ...).
    amount_slider, length_slider : ipywidgets.FloatSlider
        CSS classes ``anima-bulge-amount`` and ``anima-bulge-length``.
    message : MessageLine
    state : dict
        ``"times"`` (F,), ``"positions"`` (F,) the keyed distance travelled, ``"vertices"``
        (F, n, 3) the deformed tube per frame, ``"origins"`` (F, 3) the tool's corner per
        frame, ``"tool_points"`` the tool's control points at its start, ``"duration"``.

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(self, amount: float = 0.8, tool_length: float = 0.6, duration: float = 3.0,
                 fps: float = 30.0, autoplay: bool = False, width: int = 640,
                 height: int = 420) -> None:
        super().__init__()
        self.duration = check_in_range("duration", duration, 0.5, 10.0).item()
        self.fps = check_in_range("fps", fps, 5.0, 60.0).item()
        self.tube = cylinder_mesh(radius=_TUBE_RADIUS, height=_TUBE_HEIGHT, segments=32,
                                  rings=60)
        self._index = _index(self.tube.faces)
        self._material = _object_material()
        self.viewer = Viewer3D(width=width, height=height, target=(0.0, 0.9, 0.0),
                               camera_position=(2.3, 1.9, 3.5), grid_size=3.0, axes_size=0.4)
        self.flipbook = Flipbook(self.viewer, "bulge-tube", self._frame)
        self.tool_lines = self.viewer.add(p3.LineSegments(
            p3.BufferGeometry(attributes={"position": p3.BufferAttribute(
                np.zeros((2, 3), dtype=np.float32))}),
            p3.LineBasicMaterial(color=GRAY), name="bulge-tool"))
        amount = check_in_range("amount", amount, -0.6, 1.5).item()
        tool_length = check_in_range("tool_length", tool_length, 0.3, 1.2).item()
        self.amount_slider = slider("bulge amount", amount, -0.6, 1.5, 0.05, "anima-bulge-amount",
                                    width="330px", continuous=False)
        self.length_slider = slider("tool length", tool_length, 0.3, 1.2, 0.05,
                                    "anima-bulge-length", width="330px", continuous=False)
        self._start_clip(self.viewer, [self.amount_slider, self.length_slider], autoplay=autoplay,
                         interpolation="step", css_class="anima-bulge")
        assert self.player is not None  # made by the first show
        self.player.widget.add_class("anima-bulge-player")

    def _frame(self, name: str, geometry: p3.BufferGeometry) -> p3.Mesh:
        """One frame of the flipbook: the tube's shape at that time."""
        return p3.Mesh(geometry, self._material, name=name)

    def tool(self, tool_length: float | None = None) -> Lattice:
        """The tool at its starting place: 3 x 7 x 3 control points round the tube, its middle
        at the tube's foot."""
        length = float(self.length_slider.value if tool_length is None else tool_length)
        side = 3.0 * _TUBE_RADIUS  # wider than the tube: it crosses only the end faces
        return Lattice((-0.5 * side, -0.5 * length, -0.5 * side),
                       np.diag([side, length, side]), (3, 7, 3))

    def compute(self) -> dict[str, Any]:
        """The keyed trip and the tube deformed by the tool at every frame (see ``state``)."""
        amount = float(self.amount_slider.value)
        start = self.tool()
        trip = Track([0.0, self.duration], [0.0, _TUBE_HEIGHT], interpolation="catmull-rom",
                     ends="zero")
        times = frame_times(0.0, self.duration, self.fps)
        positions = np.asarray(trip(times), dtype=float)
        tools = [travelling_bulge(start, float(p), amount, along="t") for p in positions]
        return {
            "times": times, "positions": positions, "amount": amount,
            "vertices": np.stack([tool.deform(self.tube.vertices) for tool in tools]),
            "origins": np.stack([tool.origin for tool in tools]),
            "tool_points": tools[0].control_points,  # the keyed trip starts at 0
            "duration": flipbook_duration(times),
        }

    def tracks(self, state: dict[str, Any]) -> dict:
        """The flipbook's step tracks, one tube per frame, and the tool's position track."""
        geometries = [p3.BufferGeometry(
            attributes={"position": p3.BufferAttribute(float32_array("vertices", v))},
            index=self._index) for v in state["vertices"]]
        tracks = self.flipbook.load(geometries, state["times"])
        tracks[self.tool_lines] = {"position": (state["times"],
                                                state["origins"] - state["origins"][0])}
        return tracks

    def redraw(self, state: dict[str, Any]) -> None:
        """The tool's wireframe at its starting place (the track moves it)."""
        rows = state["tool_points"].reshape(-1, 3)
        edges = lattice_edges(state["tool_points"].shape[:3])
        self.tool_lines.geometry.attributes["position"].array = float32_array(
            "tool", rows[edges].reshape(-1, 3))


def show_bulge_tool(**options) -> BulgeToolView:
    """One call: a :class:`BulgeToolView` (see its parameters)."""
    return BulgeToolView(**options)


class KeyedLatticeView(ClipView):
    """The lattice keyed in time, played: the object follows the in-between lattices.

    Poses of the lattice are keys of a :class:`sandbox.deformation.KeyedLattice` (every
    control-point coordinate interpolated by a chapter 02 Catmull-Rom track); at every frame
    the core gives the interpolated control points and the object deformed by them (the
    object's Bernstein weights bound once), and the browser plays the frames as two
    flipbooks, the object and the lattice's segments, with no kernel round trip per frame.

    The keys are either the example (rest, a squash, a stretch that leans, rest again, from
    :func:`sandbox.deformation.squash_lean_pose`, the extremes set by two sliders), or the poses
    a student keyed in a :class:`LatticeLab` with "Key this pose" (the button "Play the lab's
    poses", one key every ``key_spacing`` seconds).

    Parameters
    ----------
    lab : LatticeLab, optional
        Whose keyed poses the button plays (and whose object and lattice are used).
    solid, shape, margin
        As for :class:`LatticeLab`, without a lab.
    squash, lean : float
        The example's squash (0 to 0.6) and lean (-1 to 1, in units of the lattice's width).
    key_spacing : float
        Time between two of the lab's poses (s), 0.2 to 2.
    fps : float
        Frames per second of the flipbooks.
    autoplay : bool
    width, height : int

    Attributes
    ----------
    solid : SolidMesh
    lattice : Lattice
    bound : BoundPoints
    viewer : Viewer3D
    object_book, lattice_book : Flipbook
        One object mesh and one set of lattice segments per frame.
    squash_slider, lean_slider : ipywidgets.FloatSlider
        CSS classes ``anima-keyed-lattice-squash`` and ``-lean`` (on release; a change plays
        the example again).
    lab_button : ipywidgets.Button
        CSS class ``anima-keyed-lattice-lab``.
    readout : ipywidgets.HTML
        CSS class ``anima-keyed-lattice-readout``.
    message : MessageLine
    state : dict
        ``"source"`` ("example" or "lab"), ``"sliders"`` (squash, lean), ``"key_times"``
        (K,), ``"times"`` (F,),
        ``"control_points"`` (F, L+1, M+1, N+1, 3), ``"vertices"`` (F, n, 3), ``"duration"``.

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(self, lab: LatticeLab | None = None, solid: str | SolidMesh = "sphere",
                 shape: npt.ArrayLike = (3, 3, 3), margin: float = 0.15, squash: float = 0.35,
                 lean: float = 0.4, key_spacing: float = 0.6, fps: float = 30.0,
                 autoplay: bool = False, width: int = 640, height: int = 420) -> None:
        super().__init__()
        if lab is not None and not isinstance(lab, LatticeLab):
            raise ValueError(f"`lab` must be a LatticeLab or None; got {type(lab).__name__}")
        self.lab = lab
        if lab is None:
            self.solid = _solid(solid)
            self.lattice = enclosing_lattice(self.solid.vertices, _dims(shape),
                                             check_positive("margin", margin))
            self.bound = self.lattice.bind(self.solid.vertices)
        else:
            self.solid, self.lattice, self.bound = lab.solid, lab.lattice, lab.bound
        self.key_spacing = check_in_range("key_spacing", key_spacing, 0.2, 2.0).item()
        self.fps = check_in_range("fps", fps, 5.0, 60.0).item()
        self._edges = lattice_edges(self.lattice.shape)
        self._source = "example"
        lift, centre, size = _framing(self.lattice)
        self._lift = np.array([0.0, lift, 0.0])
        self.viewer = Viewer3D(width=width, height=height, target=centre,
                               camera_position=centre + size * _CAMERA_OFFSET,
                               grid_size=max(2.0, round(3 * size)), axes_size=0.3 * size)
        index = _index(self.solid.faces)
        material, line_material = _object_material(), p3.LineBasicMaterial(color=_EDGE_COLOUR)
        self._index = index
        self.object_book = Flipbook(self.viewer, "keyed-lattice-object",
                                    lambda name, g: p3.Mesh(g, material, name=name))
        self.lattice_book = Flipbook(self.viewer, "keyed-lattice-edges",
                                     lambda name, g: p3.LineSegments(g, line_material, name=name))
        squash = check_in_range("squash", squash, 0.0, 0.6).item()
        lean = check_in_range("lean", lean, -1.0, 1.0).item()
        self.squash_slider = slider("squash", squash, 0.0, 0.6, 0.05,
                                    "anima-keyed-lattice-squash", width="300px", continuous=False)
        self.lean_slider = slider("lean", lean, -1.0, 1.0, 0.05, "anima-keyed-lattice-lean",
                                  width="300px", continuous=False)
        self.lab_button = ipw.Button(description="Play the lab's poses", icon="play-circle",
                                     tooltip="The poses keyed above with 'Key this pose'",
                                     layout=ipw.Layout(width="auto"),
                                     disabled=lab is None)
        self.lab_button.add_class("anima-keyed-lattice-lab")
        self.lab_button.on_click(lambda _button: self.play_lab_poses())
        self.readout = ipw.HTML()
        self.readout.add_class("anima-keyed-lattice-readout")
        self._start_clip(self.viewer, [self.squash_slider, self.lean_slider, [self.lab_button]],
                         autoplay=autoplay, interpolation="step", below=[self.readout],
                         css_class="anima-keyed-lattice")

    # -- the keys ----------------------------------------------------------------------------
    def example_keys(self) -> tuple[np.ndarray, list[np.ndarray]]:
        """The example's key times and poses: rest, squash, a leaning stretch, rest."""
        squash, lean = float(self.squash_slider.value), float(self.lean_slider.value)
        grid = self.lattice.grid
        poses = [grid, squash_lean_pose(self.lattice, squash=squash),
                 squash_lean_pose(self.lattice, squash=-0.8 * squash, lean=lean), grid]
        return np.array([0.0, 0.4, 0.8, 1.4]), poses

    def play_lab_poses(self) -> None:
        """Play the poses keyed in the lab (a message if it has fewer than two); a move of a
        slider goes back to the example."""
        self._source = "lab"
        self.update()

    # -- the core call and the view ------------------------------------------------------------
    def compute(self) -> dict[str, Any]:
        """The keyed lattice sampled at every frame and the object deformed by it."""
        sliders = (float(self.squash_slider.value), float(self.lean_slider.value))
        if self.state is not None and sliders != self.state["sliders"]:
            self._source = "example"  # a slider moved: the example again
        if self._source == "lab":
            keys = [] if self.lab is None else self.lab.keyed_poses
            if len(keys) < 2:
                self._source = "example"
                raise ValueError("the lattice lab has "
                                 f"{len(keys)} keyed pose{'s' if len(keys) != 1 else ''}: key at "
                                 "least two with 'Key this pose', then press the button again")
            key_times, poses = self.key_spacing * np.arange(len(keys)), list(keys)
        else:
            key_times, poses = self.example_keys()
        keyed = KeyedLattice(self.lattice, key_times, poses)
        times = frame_times(0.0, keyed.duration, self.fps)
        control_points = keyed.control_points_at(times)
        return {"source": self._source, "sliders": sliders, "key_times": keyed.times,
                "times": times,
                "control_points": control_points,
                "vertices": np.stack([self.bound.deform(cp) for cp in control_points]),
                "duration": flipbook_duration(times)}

    def tracks(self, state: dict[str, Any]) -> dict:
        """The two flipbooks' step tracks: the object and the lattice at every frame."""
        lifted = state["vertices"] + self._lift
        objects = [p3.BufferGeometry(
            attributes={"position": p3.BufferAttribute(float32_array("vertices", v))},
            index=self._index) for v in lifted]
        lattices = [_edge_geometry(cp.reshape(-1, 3) + self._lift, self._edges)
                    for cp in state["control_points"]]
        tracks = self.object_book.load(objects, state["times"])
        tracks.update(self.lattice_book.load(lattices, state["times"]))
        return tracks

    def redraw(self, state: dict[str, Any]) -> None:
        where = ("the example: rest, squash, a leaning stretch, rest" if state["source"] ==
                 "example" else "the poses keyed in the lattice lab")
        times = ", ".join(f"{t:.2f}" for t in state["key_times"])
        self.readout.value = (f"<div style='font-size:12px'>Playing {where}: "
                              f"{len(state['key_times'])} keys at t = {times} s, "
                              f"{len(state['times'])} frames; every control point moves on its "
                              "own Catmull-Rom track.</div>")


def show_keyed_lattice(**options) -> KeyedLatticeView:
    """One call: a :class:`KeyedLatticeView` (see its parameters)."""
    return KeyedLatticeView(**options)
