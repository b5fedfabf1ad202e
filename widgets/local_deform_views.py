"""Views of local deformation: pull one vertex of a mesh and watch its neighbours follow.

:class:`LocalDeformLab` shows one of the chapter's small meshes (a flat grid, a folded strip,
closed lips: :mod:`sandbox.deformation.meshes`) in a 3D view. A student picks the seed vertex
by double-clicking the mesh (or with the seed slider), pulls it along its normal or by
(dx, dy, dz), and sets the radius, the attenuation kernel and the metric. Every vertex is
moved by :func:`sandbox.deformation.local_pull`, which returns with the moved mesh the
weight of each vertex (:func:`sandbox.deformation.attenuation` of its distance to the seed);
a vertex's colour is its weight, on a ramp from pale grey (0, it stays) through gold to
crimson (1, it moves with the seed). A "spike" toggle moves the seed alone, the naive
version for contrast; on the folded strip and the closed lips, the straight-line metric
drags the far sheet while the metric over the surface leaves it in place (the readout counts
the far sheet's vertices that move).

Each change replaces the position and colour buffers in place; a new geometry is made only
when the menu picks another mesh. Every number comes from the core; this module only
converts and draws. Conventions: y up, scene units; each mesh is drawn centred on
:data:`ANCHOR`, so a picked point in the scene is the mesh's own point plus the mesh's offset.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

from collections.abc import Mapping

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt
import pythreejs as p3
from matplotlib.colors import LinearSegmentedColormap

from sandbox.checks import as_finite_array, check_choice, check_in_range
from sandbox.deformation import (
    ATTENUATIONS,
    METRICS,
    SheetMesh,
    closed_lips,
    folded_strip,
    grid_mesh,
    local_pull,
)
from sandbox.mesh_normals import vertex_normals
from sandbox.vectors import row_norms

from .base.controls import slider
from .base.convert import float32_array, vector_tuple
from .base.lab import Lab
from .base.style import CRIMSON, DARK_TEAL, GOLD, GRAPHITE, GRAY, PALE_SILVER
from .base.viewer import Viewer3D, points_geometry

__all__ = [
    "ANCHOR",
    "METRIC_LABELS",
    "SPIKE_RADIUS",
    "WEIGHT_RAMP",
    "LocalDeformLab",
    "chapter_meshes",
    "default_seed",
    "show_local_deform",
    "weight_colours",
]

#: Where every mesh's bounding-box centre is drawn (scene units, y up).
ANCHOR = (0.0, 1.1, 0.0)
#: Radius of the naive pull, far below any edge of the chapter's meshes: the seed moves alone.
SPIKE_RADIUS = 1e-6
#: The weight ramp's colours, from weight 0 (stays) to weight 1 (moves with the seed).
WEIGHT_RAMP = (PALE_SILVER, GOLD, CRIMSON)
#: Menu labels of the core's metrics (:data:`sandbox.deformation.METRICS`).
METRIC_LABELS = {"surface": "over the surface", "euclidean": "straight line (Euclidean)"}
_RAMP = LinearSegmentedColormap.from_list("anima-weight", list(WEIGHT_RAMP))
#: Where each chapter mesh's default seed lies (its own coordinates; a vertex of sheet 0).
_SEED_NEAR = {"flat grid": (1.0, 1.0, 0.0), "folded strip": (1.0, 0.0, 0.3),
              "closed lips": (0.0, 0.0, 0.15)}
_PULL_LIMIT = 1.0  # largest pull the sliders offer, scene units
_RADIUS_RANGE = (0.02, 2.0)


def chapter_meshes() -> dict[str, SheetMesh]:
    """The three meshes of the lab's menu, from :mod:`sandbox.deformation.meshes`.

    ``"flat grid"``: 21 x 21 vertices 0.1 apart in the plane z = 0; ``"folded strip"``: two
    sheets 2 long and 0.2 apart, folded at x = 2; ``"closed lips"``: the core's default mouth.
    Each is about 2 scene units across.
    """
    return {"flat grid": grid_mesh((21, 21), (0.1, 0.1)),
            "folded strip": folded_strip(length=2.0, width=0.6, gap=0.2, cells=40),
            "closed lips": closed_lips()}


def default_seed(mesh: SheetMesh, near: npt.ArrayLike | None = None) -> int:
    """The vertex of sheet 0 nearest ``near`` (default: the centre of sheet 0's bounding box),
    or of the whole mesh when no vertex is on sheet 0."""
    v = np.asarray(mesh.vertices, dtype=float)
    candidates = np.flatnonzero(np.asarray(mesh.sheet) == 0)
    if candidates.size == 0:
        candidates = np.arange(v.shape[0])
    box = v[candidates]
    point = (0.5 * (box.min(axis=0) + box.max(axis=0)) if near is None
             else as_finite_array("near", near, ndim=1, last_axis=3))
    return int(candidates[np.argmin(row_norms(box - point))])


def weight_colours(weights: npt.ArrayLike) -> np.ndarray:
    """Vertex colours (n, 3) in [0, 1] for attenuation weights (n,) in [0, 1], on
    :data:`WEIGHT_RAMP`."""
    w = np.clip(as_finite_array("weights", weights, ndim=1), 0.0, 1.0)
    return np.asarray(_RAMP(w))[:, :3]


def _ramp_legend() -> ipw.HTML:
    stops = ", ".join(WEIGHT_RAMP)
    return ipw.HTML(
        "<div style='font-size:12px;display:flex;align-items:center;gap:6px'>weight 0 "
        f"<span style='display:inline-block;width:160px;height:10px;"
        f"background:linear-gradient(to right, {stops})'></span> 1 (moves with the seed)</div>")


class LocalDeformLab(Lab):
    """Pick a vertex, pull it, and watch the attenuation spread the pull over the mesh.

    A :class:`~widgets.base.lab.Lab`: a change of any control (throttled) calls
    :func:`sandbox.deformation.local_pull` once, for the positions and the weights the
    colours show, then replaces the buffers in place. A double-click on the mesh picks the
    corner of the clicked triangle nearest the click as the new seed.

    Parameters
    ----------
    mesh : str
        The mesh shown first, a key of ``meshes``.
    meshes : mapping of str to SheetMesh, optional
        The menu (default :func:`chapter_meshes`).
    pull : {"normal", "xyz"}
        Pull the seed along its rest normal (:func:`sandbox.mesh_normals.vertex_normals`) by one
        amount, or by (dx, dy, dz).
    amount : float
        Pull along the normal, in [-1, 1] scene units.
    displacement : array-like, shape (3,)
        (dx, dy, dz), each in [-1, 1].
    radius : float
        Radius of the region that follows, in [0.02, 2].
    kernel : str
        One of :data:`sandbox.deformation.ATTENUATIONS`.
    metric : str
        One of :data:`sandbox.deformation.METRICS`.
    spike : bool
        Start with the naive one-vertex pull.
    width, height : int
        Size of the 3D view (CSS pixels).

    Attributes
    ----------
    meshes : dict of str to SheetMesh
    normals : dict of str to ndarray, shape (n, 3)
        Unit rest normals of each mesh.
    viewer : Viewer3D
    surface : pythreejs.Mesh
        The deformed mesh: ``geometry.attributes["position"].array`` holds the core's
        vertices, ``["color"]`` the weight colours (float32), offset by ``surface.position``.
    wire : pythreejs.Mesh
        Its edges (the same geometry, drawn as a wireframe).
    seed_marker : pythreejs.Mesh
        A sphere on the moved seed; ``pull_line`` runs from its rest place to it.
    picker : pythreejs.Picker
        Double-click on ``surface``.
    mesh_menu, kernel_menu, metric_menu : ipywidgets.Dropdown
    pull_toggle : ipywidgets.Dropdown
    amount_slider, radius_slider : ipywidgets.FloatSlider
    offset_sliders : tuple of ipywidgets.FloatSlider
        dx, dy, dz.
    seed_slider : ipywidgets.IntSlider
    spike_toggle : ipywidgets.Checkbox
    readout : ipywidgets.HTML
    message : MessageLine
    state : dict
        What is shown: ``"mesh"`` (name), ``"seed"`` (int), ``"displacement"`` (3,),
        ``"radius"`` (the one used: :data:`SPIKE_RADIUS` for a spike), ``"kernel"``,
        ``"metric"``, ``"pull"``, ``"spike"``,
        ``"weights"`` (n,) and ``"vertices"`` (n, 3), the moved mesh.

    CSS classes: ``anima-local`` on the lab; ``anima-local-mesh``, ``-kernel``, ``-metric``,
    ``-pull``, ``-amount``, ``-dx``, ``-dy``, ``-dz``, ``-radius``, ``-seed``, ``-spike``,
    ``-readout`` on the controls.

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(self, mesh: str = "flat grid", meshes: Mapping[str, SheetMesh] | None = None,
                 pull: str = "normal", amount: float = 0.4,
                 displacement: npt.ArrayLike = (0.0, 0.4, 0.0), radius: float = 0.5,
                 kernel: str = "smoothstep", metric: str = "surface", spike: bool = False,
                 width: int = 720, height: int = 420) -> None:
        super().__init__()
        self.meshes = dict(chapter_meshes() if meshes is None else meshes)
        if not self.meshes:
            raise ValueError("`meshes` must name at least one mesh")
        check_choice("mesh", mesh, tuple(self.meshes))
        self.normals: dict[str, np.ndarray] = {}
        self._seeds: dict[str, int] = {}
        self._quiet = False  # set while show moves the seed slider itself
        self._build_controls(mesh, pull, amount, displacement, radius, kernel, metric, spike)
        self._build_scene(width, height)
        self._start([self.viewer.widget],
                    [[self.mesh_menu, self.metric_menu], [self.kernel_menu, self.radius_slider],
                     [self.pull_toggle, self.amount_slider], list(self.offset_sliders),
                     [self.seed_slider, self.spike_toggle]],
                    throttle=0.04, below=[self.legend, self.readout], css_class="anima-local")

    # -- building ------------------------------------------------------------------------------
    def _build_controls(self, mesh: str, pull: str, amount: float, displacement: npt.ArrayLike,
                        radius: float, kernel: str, metric: str, spike: bool) -> None:
        """Menus, sliders, toggles, the legend and the readout."""
        def menu(description: str, options, value: str, css: str) -> ipw.Dropdown:
            widget = ipw.Dropdown(options=options, value=value, description=description,
                                  style={"description_width": "initial"},
                                  layout=ipw.Layout(width="300px"))
            widget.add_class(css)
            return widget

        def bounded(description: str, value: float, low: float, high: float, step: float,
                    css: str) -> ipw.FloatSlider:
            value = float(check_in_range(description, value, low, high))
            return slider(description, value, low, high, step, css, width="300px")

        self.mesh_menu = menu("mesh", list(self.meshes), mesh, "anima-local-mesh")
        self.kernel_menu = menu("kernel", list(ATTENUATIONS),
                                check_choice("kernel", kernel, tuple(ATTENUATIONS)),
                                "anima-local-kernel")
        self.metric_menu = menu("distance", [(METRIC_LABELS.get(m, m), m) for m in METRICS],
                                check_choice("metric", metric, METRICS), "anima-local-metric")
        self.pull_toggle = menu("pull", [("along the normal", "normal"), ("by dx, dy, dz", "xyz")],
                                check_choice("pull", pull, ("normal", "xyz")), "anima-local-pull")
        self.amount_slider = bounded("along the normal", amount, -_PULL_LIMIT, _PULL_LIMIT,
                                     0.01, "anima-local-amount")
        d = as_finite_array("displacement", displacement, ndim=1, last_axis=3)
        self.offset_sliders = tuple(
            bounded(axis, float(d[i]), -_PULL_LIMIT, _PULL_LIMIT, 0.01, f"anima-local-{axis}")
            for i, axis in enumerate(("dx", "dy", "dz")))
        for s in self.offset_sliders:
            s.layout.width = "240px"
        self.radius_slider = bounded("radius", radius, *_RADIUS_RANGE, 0.01, "anima-local-radius")
        self.seed_slider = slider("seed vertex", 0, 0, 1, 1, "anima-local-seed", width="300px")
        self.spike_toggle = ipw.Checkbox(value=bool(spike), indent=False,
                                         description="spike: move the seed alone (naive)")
        self.spike_toggle.add_class("anima-local-spike")
        self.legend = _ramp_legend()
        self.readout = ipw.HTML()
        self.readout.add_class("anima-local-readout")

    def _build_scene(self, width: int, height: int) -> None:
        """The viewer, the surface and its wireframe, the seed marker, the pull line and the
        picker."""
        anchor = np.asarray(ANCHOR)
        self.viewer = Viewer3D(width=width, height=height, target=anchor - [0.0, 0.1, 0.0],
                               camera_position=anchor + [1.3, 1.1, 2.9], grid_size=4.0,
                               grid_divisions=16, axes_size=0.0)
        material = p3.MeshStandardMaterial(vertexColors="VertexColors", flatShading=True,
                                           roughness=0.7, metalness=0.0, side="DoubleSide",
                                           polygonOffset=True, polygonOffsetFactor=1.0,
                                           polygonOffsetUnits=1.0)
        empty = self._geometry(np.zeros((3, 3)), np.zeros((3, 3)), np.array([[0, 1, 2]]))
        self.surface = self.viewer.add(p3.Mesh(empty, material, name="local-surface"))
        self.wire = self.viewer.add(p3.Mesh(
            empty, p3.MeshBasicMaterial(color=GRAY, wireframe=True, transparent=True,
                                        opacity=0.35), name="local-wire"))
        self.seed_marker = self.viewer.add(p3.Mesh(
            p3.SphereBufferGeometry(radius=0.035, widthSegments=16, heightSegments=12),
            p3.MeshStandardMaterial(color=DARK_TEAL, roughness=0.4), name="local-seed"))
        self.pull_line = self.viewer.add(p3.Line(
            points_geometry(np.zeros((2, 3))),
            p3.LineBasicMaterial(color=GRAPHITE, depthTest=False), name="local-pull"))
        self.picker = p3.Picker(controlling=self.surface, event="dblclick")
        self.viewer.renderer.controls = list(self.viewer.renderer.controls) + [self.picker]
        self.picker.observe(self._on_pick, names="point")

    @staticmethod
    def _geometry(vertices: np.ndarray, colours: np.ndarray,
                  faces: np.ndarray) -> p3.BufferGeometry:
        index_type = np.uint16 if vertices.shape[0] < 65_536 else np.uint32
        return p3.BufferGeometry(
            attributes={"position": p3.BufferAttribute(float32_array("vertices", vertices)),
                        "color": p3.BufferAttribute(float32_array("colours", colours))},
            index=p3.BufferAttribute(np.asarray(faces).ravel().astype(index_type),
                                     normalized=False))

    # -- state ---------------------------------------------------------------------------------
    @property
    def mesh(self) -> SheetMesh:
        """The mesh shown (``meshes[state["mesh"]]``)."""
        return self.meshes[self.state["mesh"]]

    @property
    def offset(self) -> np.ndarray:
        """Where the shown mesh's own origin sits in the scene (``surface.position``)."""
        return np.asarray(self.surface.position, dtype=float)

    def rest_normals(self, name: str) -> np.ndarray:
        """Unit rest normals (n, 3) of the mesh ``name`` (computed once by the core)."""
        if name not in self.normals:
            m = self.meshes[name]
            self.normals[name] = vertex_normals(m.vertices, m.faces)
        return self.normals[name]

    def seed_for(self, name: str) -> int:
        """The seed to start from on mesh ``name``: the last one used there, else its
        default (:func:`default_seed`)."""
        if name not in self._seeds:
            self._seeds[name] = default_seed(self.meshes[name], _SEED_NEAR.get(name))
        return self._seeds[name]

    def displacement(self, name: str, seed: int) -> np.ndarray:
        """The seed's move d (3,) for the pull controls: the amount times the seed's rest
        normal, or (dx, dy, dz)."""
        if self.pull_toggle.value == "normal":
            return float(self.amount_slider.value) * self.rest_normals(name)[seed]
        return np.array([float(s.value) for s in self.offset_sliders])

    def set_seed(self, index: int) -> None:
        """Make vertex ``index`` of the shown mesh the seed (clamped to the slider) and show it."""
        s = self.seed_slider
        s.value = int(np.clip(int(index), s.min, s.max))

    def seed_at(self, point: npt.ArrayLike, face: npt.ArrayLike) -> int:
        """The corner of triangle ``face`` (3 vertex indices of the shown mesh) nearest the
        scene point ``point`` (3,), by the positions shown now."""
        corners = np.asarray(face).astype(int).ravel()
        n = self.state["vertices"].shape[0]
        if corners.size != 3 or np.any((corners < 0) | (corners >= n)):
            raise ValueError(f"`face` must be 3 vertex indices in 0 ... {n - 1}; got {face!r}")
        local = as_finite_array("point", point, ndim=1, last_axis=3) - self.offset
        return int(corners[np.argmin(row_norms(self.state["vertices"][corners] - local))])

    def _on_pick(self, change: dict) -> None:
        picker = self.picker
        if picker.object is not self.surface or picker.distance is None:
            return  # a double-click beside the mesh
        with self.message.catching():
            self.set_seed(self.seed_at(change["new"], picker.face))

    # -- the core call and the view ------------------------------------------------------------
    def compute(self) -> dict:
        """The moved mesh and the weights for the controls (see :attr:`state` for the keys).

        After a change of mesh the seed is that mesh's own (:meth:`seed_for`); otherwise it
        is the seed slider's value.
        """
        name = self.mesh_menu.value
        m = self.meshes[name]
        shown = self.state
        same = shown is not None and shown["mesh"] == name
        seed = int(self.seed_slider.value) if same else self.seed_for(name)
        spike = bool(self.spike_toggle.value)
        radius = SPIKE_RADIUS if spike else float(self.radius_slider.value)
        kernel, metric = self.kernel_menu.value, self.metric_menu.value
        d = self.displacement(name, seed)
        pull = local_pull(m.vertices, m.faces, seed, d, radius, kernel, metric)
        self._seeds[name] = seed
        return {"mesh": name, "seed": seed, "displacement": d, "radius": radius,
                "kernel": kernel, "metric": metric, "pull": self.pull_toggle.value,
                "spike": spike, "weights": pull.weights, "vertices": pull.vertices}

    def show(self, state: dict) -> None:
        """Replace the buffers in place (a new geometry for a new mesh), move the seed marker
        and the pull line, match the controls to the state, rewrite the readout."""
        m = self.meshes[state["mesh"]]
        colours = weight_colours(state["weights"])
        if self.state is None or self.state["mesh"] != state["mesh"]:
            geometry = self._geometry(state["vertices"], colours, m.faces)
            box = np.asarray(m.vertices)
            offset = vector_tuple("offset", np.asarray(ANCHOR)
                                  - 0.5 * (box.min(axis=0) + box.max(axis=0)))
            for obj in (self.surface, self.wire):
                with obj.hold_sync():
                    obj.geometry, obj.position = geometry, offset
            self.pull_line.position = offset
        else:
            attributes = self.surface.geometry.attributes
            attributes["position"].array = float32_array("vertices", state["vertices"])
            attributes["color"].array = float32_array("colours", colours)
        seed = state["seed"]
        self.seed_marker.position = vector_tuple("seed", self.offset + state["vertices"][seed])
        self.pull_line.geometry.attributes["position"].array = float32_array(
            "pull", np.stack([m.vertices[seed], state["vertices"][seed]]))
        self._match_controls(state, m.vertices.shape[0])
        self.readout.value = self._readout(state, m)

    def _match_controls(self, state: dict, n_vertices: int) -> None:
        """The seed slider's range and value, and which controls apply, as the state says."""
        s = self.seed_slider
        self._quiet = True
        try:
            with s.hold_sync():
                if s.max != n_vertices - 1:
                    s.max = n_vertices - 1
                s.value = state["seed"]
        finally:
            self._quiet = False
        normal = state["pull"] == "normal"
        self.amount_slider.disabled = not normal
        for o in self.offset_sliders:
            o.disabled = normal
        self.radius_slider.disabled = state["spike"]

    def update(self) -> None:
        """Recompute and show, unless :meth:`show` itself is moving the seed slider."""
        if not self._quiet:
            super().update()

    def _readout(self, state: dict, m: SheetMesh) -> str:
        seed, w, d = state["seed"], state["weights"], state["displacement"]
        sheet = np.asarray(m.sheet)
        moving = int(np.count_nonzero(w > 0))
        radius = "spike (radius 0)" if state["spike"] else f"radius {state['radius']:.2f}"
        text = (f"seed {seed}: pulled by {float(np.linalg.norm(d)):.2f}; {radius}, "
                f"{METRIC_LABELS.get(state['metric'], state['metric'])}; "
                f"{moving} of {w.size} vertices move")
        if sheet[seed] in (0, 1) and np.any(sheet == 1 - sheet[seed]):
            far = sheet == 1 - sheet[seed]
            dragged = int(np.count_nonzero(w[far] > 0))
            if dragged:
                most = float(np.max(w[far])) * float(np.linalg.norm(d))
                text += (f"; <b style='color:{CRIMSON}'>the far sheet is dragged</b>: "
                         f"{dragged} vertices, up to {most:.2f}")
            else:
                text += "; the far sheet stays in place"
        return f"<div style='font-size:12px'>{text}.</div>"


def show_local_deform(**options) -> LocalDeformLab:
    """One call: a :class:`LocalDeformLab` (see its parameters)."""
    return LocalDeformLab(**options)
