"""Views of free-form deformation: a lattice whose control points a student moves, and a
deformation tool that travels along a tube.

:class:`LatticeLab` puts an object (a sphere from :func:`sandbox.deformation.uv_sphere` or a
cylinder from :func:`sandbox.deformation.cylinder_mesh`) inside an L x M x N lattice
(:func:`sandbox.deformation.enclosing_lattice`), drawn as small spheres joined by line
segments (:func:`sandbox.deformation.lattice_edges`). A student selects a control point, by
double-clicking its sphere in the 3D view or from a menu, and moves it with three sliders; the
object follows through :meth:`sandbox.deformation.Lattice.bind`, whose Bernstein weights are
computed once, so each move is one matrix product (:meth:`sandbox.deformation.BoundPoints.deform`).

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
    Lattice,
    SolidMesh,
    cylinder_mesh,
    enclosing_lattice,
    lattice_edges,
    travelling_bulge,
    uv_sphere,
)
from sandbox.keyframing import Track, frame_times

from .base.controls import slider
from .base.convert import float32_array, vector_tuple
from .base.flipbook import Flipbook, flipbook_duration
from .base.lab import ClipView, Lab
from .base.style import CHARCOAL_GRAY, DARK_GRAY, GRAY, RED, STEEL_BLUE
from .base.viewer import Viewer3D

__all__ = ["SOLIDS", "BulgeToolView", "LatticeLab", "show_bulge_tool", "show_lattice"]

#: The objects a :class:`LatticeLab` can deform.
SOLIDS = ("sphere", "tube")
_OBJECT_COLOUR = STEEL_BLUE
_POINT_COLOUR = CHARCOAL_GRAY
_SELECTED_COLOUR = RED
_EDGE_COLOUR = DARK_GRAY
_TUBE_RADIUS, _TUBE_HEIGHT = 0.25, 1.8  # the bulge tool's tube


def _solid(solid: str | SolidMesh) -> SolidMesh:
    """The object to deform: a named solid of the chapter, or a mesh given."""
    if isinstance(solid, SolidMesh):
        return solid
    if check_choice("solid", solid, SOLIDS) == "sphere":
        return uv_sphere(radius=0.6, center=(0.0, 0.75, 0.0), rings=24, segments=48)
    return cylinder_mesh(radius=0.3, height=1.5, segments=32, rings=30)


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
    place; the lattice's spheres and segments follow. Selecting another point (a double-click on its
    sphere, or the menu) sets the sliders to that point's offset; Reset puts every point back.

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
    picker : pythreejs.Picker
        A double-click on a control point's sphere selects it.
    point_menu : ipywidgets.Dropdown
        CSS class ``anima-lattice-point``; values are flat indices.
    offset_sliders : tuple of ipywidgets.FloatSlider
        dx, dy, dz of the selected point from its grid place (CSS classes
        ``anima-lattice-dx``, ``-dy``, ``-dz``), bounded to about 0.6 of the lattice's largest
        edge, in 100 steps each way.
    reset_button : ipywidgets.Button
        CSS class ``anima-lattice-reset``.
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
        dims = [check_int(f"shape[{a}]", n, low=2, high=6)
                for a, n in enumerate(np.ravel(np.asarray(shape, dtype=object)))]
        if len(dims) != 3:
            raise ValueError(f"`shape` must hold three integers (L+1, M+1, N+1); got {shape!r}")
        self.solid = _solid(solid)
        margin = check_positive("margin", margin)
        self.lattice = enclosing_lattice(self.solid.vertices, dims, margin)
        self.bound = self.lattice.bind(self.solid.vertices)
        self.edges = lattice_edges(self.lattice.shape)
        self._syncing = False  # set while the sliders are moved to show a selection
        self._pending: npt.ArrayLike | None = None  # control points given whole
        first = (dims[0] // 2, dims[1] - 1, dims[2] // 2) if selected is None else selected
        self._build_scene(width, height)
        self._build_controls(self._flat(first, "selected"))
        self._start([self.viewer.widget],
                    [self.point_menu, self.reset_button, *self.offset_sliders],
                    watch=list(self.offset_sliders), throttle=0.03, below=[self.readout],
                    css_class="anima-lattice")

    # -- building ------------------------------------------------------------------------------
    def _build_scene(self, width: int, height: int) -> None:
        """The viewer, the object, the lattice's segments and its control-point spheres."""
        grid = self.lattice.grid
        low, high = grid.reshape(-1, 3).min(axis=0), grid.reshape(-1, 3).max(axis=0)
        size = float((high - low).max())
        lift = max(0.0, -float(low[1])) + 0.02 * size  # the whole lattice above the floor
        centre = 0.5 * (low + high) + [0.0, lift, 0.0]
        self.viewer = Viewer3D(width=width, height=height, target=centre,
                               camera_position=centre + size * np.array([1.0, 0.75, 2.2]),
                               grid_size=max(2.0, round(3 * size)), axes_size=0.3 * size)
        self.object_mesh = _mesh("lattice-object", self.solid.vertices, _index(self.solid.faces),
                                 _object_material())
        self.edge_lines = p3.LineSegments(
            p3.BufferGeometry(attributes={"position": p3.BufferAttribute(
                float32_array("edges", grid.reshape(-1, 3)[self.edges].reshape(-1, 3)))}),
            p3.LineBasicMaterial(color=_EDGE_COLOUR, linewidth=1), name="lattice-edges")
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
        self.picker = p3.Picker(controlling=points, event="dblclick")
        self.viewer.renderer.controls = [*self.viewer.renderer.controls, self.picker]
        self.picker.observe(self._on_pick, names=["object", "point"])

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
        self.readout = ipw.HTML()
        self.readout.add_class("anima-lattice-readout")
        self.point_menu.observe(lambda _change: self._show_selection(), names="value")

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
        return (f"<div style='font-size:12px'>control point <b>[{i}, {j}, {k}]</b> of "
                f"{rows.shape[0]} ({L + 1} x {M + 1} x {N + 1}, degrees {L}, {M}, {N}) moved by "
                f"({d[0]:+.3f}, {d[1]:+.3f}, {d[2]:+.3f}); {moved} point"
                f"{'s' if moved != 1 else ''} off the grid. Click a sphere to select it.</div>")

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

    def _on_pick(self, change: dict) -> None:
        picked = self.picker.object
        for n, mesh in enumerate(self.point_meshes):
            if mesh is picked:
                if n != self.point_menu.value:
                    self.point_menu.value = n
                return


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
