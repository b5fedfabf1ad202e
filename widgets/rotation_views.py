"""Views of interpolating orientations: five methods side by side, and the collapsing matrix.

:class:`InterpolationRace` flies one airplane per method through the same orientation keys in
one 3D view, played in the browser by a single :class:`~widgets.base.playback.ClipPlayer`, with the
angular speed of each method plotted under it. :class:`MatrixLerpDemo` blends two rotation
matrices entry by entry and applies the blend to a mesh's vertices, so the object visibly
flattens. Static figures show the chapter's 2D example, slerp against nlerp, and the 4D chord
that nlerp projects back onto the sphere.

Every orientation is sampled by the core (:mod:`sandbox.rotations.interpolation`,
:mod:`sandbox.rotations.quaternion_track`, :mod:`sandbox.rotations.conversions`,
:mod:`sandbox.rotations.euler`, :class:`sandbox.keyframing.track.Track`); this module only converts
and draws. Quaternions are scalar-first ``[s, x, y, z]`` here, as in the core;
three.js order is made in :mod:`widgets.base.convert`.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.checks import as_finite_array, check_choice, check_in_range, check_positive
from sandbox.keyframing import Track
from sandbox.rotations import (
    EULER_ORDERS,
    QuaternionTrack,
    align_keys,
    euler_from_quat,
    matrix_from_quat,
    matrix_lerp,
    quat_angle_between,
    quat_de_casteljau,
    quat_from_axis_angle,
    quat_from_euler,
    quat_from_matrix,
    quat_multiply,
    quat_nlerp,
    quat_slerp,
    unwrap_euler,
)

from .base.controls import slider
from .base.convert import float32_array, threejs_quat_tuple
from .base.lab import ClipView, Lab
from .base.static_figure import StaticFigure
from .base.style import (
    BRIGHT_BLUE,
    GRAY,
    GREEN,
    LIGHT_GRAY,
    NAVY,
    ORANGE,
    PINK,
    RASPBERRY,
    VIOLET,
    WINE,
)
from .base.viewer import Viewer3D, label_sprite
from .gimbal import make_airplane

__all__ = [
    "DEFAULT_METHODS", "METHODS", "InterpolationRace", "MatrixLerpDemo", "airplane_edges",
    "airplane_triangles",
    "angular_speed_figure", "chord_projection_figure", "default_race_keys",
    "matrix_lerp_2d_figure", "race_samples", "sample_method", "slerp_nlerp_figure",
]

#: Method name -> (label, colour). The colour paints the airplane's wings and its plot line.
METHODS = {
    "euler": ("Euler lerp", ORANGE),
    "matrix": ("matrix lerp", RASPBERRY),
    "nlerp": ("nlerp", VIOLET),
    "slerp": ("slerp", BRIGHT_BLUE),
    "squad": ("squad", GREEN),
    "bezier": ("de Casteljau (keys as control points)", GRAY),
}
DEFAULT_METHODS = ("euler", "matrix", "nlerp", "slerp", "squad")


def default_race_keys() -> tuple[np.ndarray, np.ndarray]:
    """Key times (4,) in s and orientations (4, 4) [s, x, y, z] for the side-by-side race.

    From a slight heading, the airplane rolls 120° about its nose (z), pitches -110° about
    its wings (x), then turns 130° about its own up axis (y): each step is a turn about one
    of the airplane's own axes, which is what lets the matrix blend be shown exactly (see
    :func:`sample_method`).
    """
    start = quat_from_axis_angle([0.0, 1.0, 0.0], 25.0, degrees=True)
    keys = [start]
    for axis, angle in (([0, 0, 1], 120.0), ([1, 0, 0], -110.0), ([0, 1, 0], 130.0)):
        keys.append(quat_multiply(keys[-1], quat_from_axis_angle(axis, angle, degrees=True)))
    return np.array([0.0, 1.3, 2.6, 3.9]), np.array(keys)


def sample_method(method: str, times: npt.ArrayLike, Q: npt.ArrayLike, t: npt.ArrayLike,
                  order: str = "XYZ") -> tuple[np.ndarray, np.ndarray]:
    """Orientations (m, 4) and scale factors (m, 3) of one method at times ``t`` (m,).

    * ``"slerp"``, ``"nlerp"``, ``"squad"``: :class:`QuaternionTrack` with that interpolation.
    * ``"euler"``: the keys' Euler angles (:func:`euler_from_quat`, intrinsic ``order``,
      made continuous by :func:`sandbox.rotations.unwrap_euler` so that no angle jumps by
      more than 180° between keys, as an animator keys them) interpolated linearly by
      :class:`sandbox.keyframing.track.Track`, then :func:`quat_from_euler`.
    * ``"matrix"``: the keys' rotation matrices interpolated entry by entry (a linear
      :class:`Track` on the 9 entries: :func:`matrix_lerp` on each segment). The blend is not
      a rotation. Between keys that differ by a turn about one of the object's own axes its
      columns stay orthogonal, so it is exactly a rotation times a scale along those axes,
      which three.js can show: the scale is the column lengths, the rotation
      :func:`quat_from_matrix` of the normalised columns (which refuses other keys).
    * ``"bezier"``: :func:`quat_de_casteljau` with the keys as control points, over the
      keyed span (it passes through the first and last key only).

    Scale is 1 except for ``"matrix"``. Quaternions are sign-aligned sample to sample
    (:func:`align_keys`).

    Raises
    ------
    ValueError
        An unknown method, bad keys, or (``"matrix"``) keys that are not one-axis turns apart.
    """
    check_choice("method", method, tuple(METHODS))
    times = as_finite_array("times", times, ndim=1)
    t = as_finite_array("t", t, ndim=1)
    ones = np.ones((t.shape[0], 3))
    if method in ("slerp", "nlerp", "squad"):
        return align_keys(QuaternionTrack(times, Q, interpolation=method)(t)), ones
    keys = QuaternionTrack(times, Q).keys.Q  # validated, unit
    if method == "euler":
        angles = unwrap_euler(euler_from_quat(keys, order))  # warns at gimbal lock
        return align_keys(quat_from_euler(Track(times, angles, "linear")(t), order)), ones
    if method == "bezier":
        u = (np.clip(t, times[0], times[-1]) - times[0]) / (times[-1] - times[0])
        return align_keys(quat_de_casteljau(keys, u)), ones
    entries = Track(times, matrix_from_quat(keys).reshape(-1, 9), "linear")(t)
    M = entries.reshape(-1, 3, 3)
    scale = np.linalg.norm(M, axis=-2)  # length of each column: the image of a local axis
    try:
        q = quat_from_matrix(M / scale[:, None, :])
    except ValueError as exc:
        raise ValueError(
            "the matrix blend can be shown only between keys that differ by a turn about one "
            "of the object's own axes (then it is a rotation times a scale); these keys are "
            f"not: {exc}") from None
    return align_keys(q), scale


def race_samples(times: npt.ArrayLike, Q: npt.ArrayLike, methods: Sequence[str] = DEFAULT_METHODS,
                 fps: float = 30.0, order: str = "XYZ") -> dict[str, tuple[np.ndarray, ...]]:
    """``{method: (t, Q_t, scale)}`` sampled every 1/fps s over the keys (t from 0)."""
    times = as_finite_array("times", times, ndim=1)
    fps = check_positive("fps", fps)
    t, _ = QuaternionTrack(times, Q).sample(fps)
    return {m: (t - t[0], *sample_method(m, times, Q, t, order)) for m in methods}


def angular_speed(t: np.ndarray, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mid-sample times and angular speed (rad/s) from consecutive orientations."""
    return 0.5 * (t[1:] + t[:-1]), quat_angle_between(Q[:-1], Q[1:]) / np.diff(t)


def angular_speed_figure(times: npt.ArrayLike, Q: npt.ArrayLike,
                         methods: Sequence[str] = DEFAULT_METHODS, order: str = "XYZ",
                         fps: float = 240.0, figsize=(8.6, 4.0)) -> StaticFigure:
    """Angular speed (deg/s) of each method against time, and the matrix blend's smallest scale.

    The speed is the angle between consecutive samples over the time step (``fps`` samples
    per second), the same measure for every method; for the matrix blend it is the speed of
    its rotation part.
    """
    samples = race_samples(times, Q, methods, fps, order)
    key_t = as_finite_array("times", times, ndim=1)
    key_t = key_t - key_t[0]
    fig = StaticFigure(figsize=figsize, dpi=100)
    has_matrix = "matrix" in samples
    axes = fig.subplots(2 if has_matrix else 1, 1, sharex=True, squeeze=False,
                        gridspec_kw={"height_ratios": [3, 1.2] if has_matrix else [1]})[:, 0]
    for method, (t, q, scale) in samples.items():
        label, colour = METHODS[method]
        mid, speed = angular_speed(t, q)
        axes[0].plot(mid, np.rad2deg(speed), color=colour, lw=2 if method != "matrix" else 1.6,
                     label=label)
        if method == "matrix":
            axes[1].plot(t, scale.min(axis=1), color=colour, lw=1.8)
    for ax in axes:
        for k in key_t:
            ax.axvline(k, color="0.6", lw=0.8, ls=":")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("angular speed (°/s)")
    axes[0].legend(fontsize=8, ncol=3, loc="upper center", framealpha=0.9)
    axes[0].set_title("Same keys (dotted), different in-betweens", fontsize=10)
    if has_matrix:
        axes[1].set_ylim(0, 1.1)
        axes[1].set_ylabel("matrix lerp:\nsmallest scale", fontsize=8)
    axes[-1].set_xlabel("time t (s)")
    fig.tight_layout()
    return fig


def _png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


class InterpolationRace(ClipView):
    """One airplane per interpolation method, flying through the same keys side by side.

    The keys are the lab's input: :meth:`compute` samples every method from the core and
    draws the angular-speed figure; :meth:`tracks` ships the samples to the one player;
    :meth:`set_keys` flies through new keys (a refused key set keeps the last good one).

    Parameters
    ----------
    times, Q : array-like, shapes (n,) and (n, 4), optional
        Key times (s) and orientations [s, x, y, z]; default :func:`default_race_keys`.
    methods : sequence of str
        Keys of :data:`METHODS`, left to right along x.
    order : str
        Axis order of the Euler-angle object (intrinsic).
    fps : float
        Samples per second shipped to the browser.
    spacing : float
        Distance between neighbouring airplanes along x (scene units).

    Attributes
    ----------
    viewer : Viewer3D
    player : ClipPlayer
        One player for all airplanes (Play, Pause, Loop, scrubber).
    airplanes : dict
        Method -> pythreejs.Group (named ``race-<method>``).
    samples : dict
        Method -> (t, Q_t, scale): exactly what was shipped (before the float32 cast).
    figure : StaticFigure
        Angular speed of each method (:func:`angular_speed_figure`).
    plot : ipywidgets.Image
    message : MessageLine
    state : dict
        ``times`` (n,) and ``Q`` (n, 4) of the keys shown, ``samples``, ``figure`` and the
        clip's ``duration`` (s).

    Taught in: chapters/04_rotations.ipynb
    """

    def __init__(self, times=None, Q=None, methods: Sequence[str] = DEFAULT_METHODS,
                 order: str = "XYZ", fps: float = 30.0, spacing: float = 1.8,
                 width: int = 820, height: int = 330, autoplay: bool = False) -> None:
        if (times is None) != (Q is None):
            raise ValueError("give both `times` and `Q`, or neither (for the default keys)")
        if times is None:
            times, Q = default_race_keys()
        methods = tuple(check_choice("method", m, tuple(METHODS)) for m in methods)
        if not methods or len(set(methods)) != len(methods):
            raise ValueError(f"`methods` must name each method once; got {methods}")
        check_choice("order", order, EULER_ORDERS)
        super().__init__()
        self.methods, self.order, self.fps = methods, order, float(fps)
        x0 = -(len(methods) - 1) / 2 * spacing
        self.positions = {m: (x0 + i * spacing, 1.0, 0.0) for i, m in enumerate(methods)}
        viewer = Viewer3D(width=width, height=height, camera_position=(0.0, 1.75, 4.6),
                          target=(0.0, 0.7, 0.0), grid_size=10.0, grid_divisions=20,
                          axes_size=0.0)
        self.airplanes = {}
        for m in methods:
            plane = make_airplane(f"race-{m}", size=1.2, wing_color=METHODS[m][1],
                                  position=self.positions[m])
            self.airplanes[m] = viewer.add(plane)
            x, _, z = self.positions[m]
            viewer.add(label_sprite(f"race-{m}-label", METHODS[m][0].split(" (")[0],
                                    (x, 0.08, z + 0.75), METHODS[m][1]))
        self.plot = ipw.Image(format="png", layout=ipw.Layout(width=f"{min(width, 860)}px"))
        self.plot.add_class("anima-race-plot")
        self._keys = (times, Q)  # what the next compute flies through
        self._start_clip(viewer, [], autoplay=autoplay, below=[self.plot], css_class="anima-race")

    @property
    def samples(self) -> dict[str, tuple[np.ndarray, ...]]:
        """Method -> (t, Q_t, scale) of the clip shown."""
        return self.state["samples"]

    @property
    def figure(self) -> StaticFigure:
        """The angular-speed figure of the keys shown."""
        return self.state["figure"]

    def compute(self) -> dict:
        """Sample every method through the keys, and draw their angular speeds (the core
        validates the keys)."""
        times, Q = self._keys
        samples = race_samples(times, Q, self.methods, self.fps, self.order)
        figure = angular_speed_figure(times, Q, self.methods, self.order)
        t = samples[self.methods[0]][0]
        return {"times": np.array(times, dtype=float), "Q": np.array(Q, dtype=float),
                "samples": samples, "figure": figure, "duration": float(t[-1])}

    def tracks(self, state: dict) -> dict:
        tracks = {}
        for m, (t, q, scale) in state["samples"].items():
            tracks[self.airplanes[m]] = {"quaternion": (t, q)}
            if m == "matrix":
                tracks[self.airplanes[m]]["scale"] = (t, scale)
        return tracks

    def redraw(self, state: dict) -> None:
        self.plot.value = _png(state["figure"])

    def set_keys(self, times: npt.ArrayLike, Q: npt.ArrayLike) -> None:
        """Fly through new keys (a bad key set is explained in the message line, and the
        race keeps the keys it shows)."""
        self._keys = (times, Q)
        self.update()
        self._keys = (self.state["times"], self.state["Q"])


# -- the collapsing object ------------------------------------------------------------------
_BOXES = (  # (size, centre) of the airplane's parts, as in widgets.gimbal.make_airplane
    ((0.16, 0.16, 0.8), (0.0, 0.0, 0.0), 0),
    ((1.1, 0.035, 0.24), (0.0, 0.0, 0.05), 1),
    ((0.42, 0.03, 0.13), (0.0, 0.0, -0.34), 1),
    ((0.03, 0.22, 0.15), (0.0, 0.17, -0.33), 1),
    ((0.1, 0.1, 0.16), (0.0, 0.0, 0.48), 1),  # a square nose
)
_CUBE_FACES = np.array([[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4],
                        [1, 5, 7, 3]])


def airplane_triangles(size: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (m, 3) of the toy airplane as a triangle soup, and a part index (m,) (0 body,
    1 wings and tail), for meshes whose vertices are transformed in the kernel."""
    corners = np.array([[i, j, k] for i in (-0.5, 0.5) for j in (-0.5, 0.5) for k in (-0.5, 0.5)])
    tris = np.concatenate([_CUBE_FACES[:, [0, 1, 2]], _CUBE_FACES[:, [0, 2, 3]]])
    points, parts = [], []
    for dims, centre, part in _BOXES:
        box = corners * dims + centre
        points.append(box[tris].reshape(-1, 3))
        parts.append(np.full(tris.size, part))
    return float(size) * np.concatenate(points), np.concatenate(parts)


_CUBE_EDGES = np.array([[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7],
                        [0, 4], [1, 5], [2, 6], [3, 7]])


def airplane_edges(size: float = 1.0) -> np.ndarray:
    """End points (2e, 3) of the toy airplane's box edges, in pairs (for LineSegments): they
    stay visible when the triangles are flattened to nothing."""
    corners = np.array([[i, j, k] for i in (-0.5, 0.5) for j in (-0.5, 0.5) for k in (-0.5, 0.5)])
    return float(size) * np.concatenate(
        [(corners * dims + centre)[_CUBE_EDGES].reshape(-1, 3) for dims, centre, _ in _BOXES])


def _colours(parts: np.ndarray, body: str, wings: str) -> np.ndarray:
    rgb = {0: np.array([int(body[i:i + 2], 16) for i in (1, 3, 5)]) / 255,
           1: np.array([int(wings[i:i + 2], 16) for i in (1, 3, 5)]) / 255}
    return np.array([rgb[p] for p in parts])


def _vertex_mesh(name: str, points: np.ndarray, colours: np.ndarray, position) -> p3.Mesh:
    geometry = p3.BufferGeometry(attributes={
        "position": p3.BufferAttribute(float32_array("points", points, ndim=2, last_axis=3)),
        "color": p3.BufferAttribute(float32_array("colours", colours, ndim=2, last_axis=3)),
    })
    # Flat shading takes each face's normal from the screen-space slope of its positions, so
    # no normals are needed: a flattened or sheared shape is still lit correctly.
    material = p3.MeshStandardMaterial(vertexColors="VertexColors", flatShading=True,
                                       roughness=0.55, metalness=0.05, side="DoubleSide")
    return p3.Mesh(geometry, material, name=name, position=tuple(float(v) for v in position))


def _edge_lines(name: str, points: np.ndarray, colour: str, position) -> p3.LineSegments:
    geometry = p3.BufferGeometry(attributes={
        "position": p3.BufferAttribute(float32_array("points", points, ndim=2, last_axis=3))})
    return p3.LineSegments(geometry, p3.LineBasicMaterial(color=colour), name=name,
                           position=tuple(float(v) for v in position))


class MatrixLerpDemo(Lab):
    """The element-wise blend (1 - u) R0 + u R1 applied to an airplane's vertices, beside slerp.

    Left: every vertex p of the airplane is drawn at M(u) p with M from the core's
    :func:`matrix_lerp` (a plain matrix product; no rotation is involved), so the shape
    shrinks and flattens. Right: the same airplane turned rigidly by
    :func:`quat_slerp` (q0, q1; u). The default keys are the turns by +90° and -90° about
    z, whose halfway blend is diag(0, 0, 1): the airplane collapses onto the z axis.

    Parameters
    ----------
    R0, R1 : array-like, shape (3, 3), optional
        Rotation matrices (validated by the core).
    u : float
        Starting blend parameter in [0, 1].

    Attributes
    ----------
    viewer : Viewer3D
    blended, rigid : pythreejs.Mesh
    slider : ipywidgets.FloatSlider
        u in [0, 1].
    readout : ipywidgets.HTML
        M(u) and its determinant (the factor by which volumes shrink).
    message : MessageLine
    state : dict
        ``u``, the blend ``M`` (3, 3), its determinant ``det`` and the slerped ``q`` (4,)
        [s, x, y, z] shown.

    Taught in: chapters/04_rotations.ipynb
    """

    def __init__(self, R0=None, R1=None, u: float = 0.25, width: int = 620,
                 height: int = 340) -> None:
        super().__init__()
        self.R0 = matrix_from_quat(quat_from_axis_angle([0, 0, 1], 90.0, degrees=True)) \
            if R0 is None else np.array(R0, dtype=float)
        self.R1 = matrix_from_quat(quat_from_axis_angle([0, 0, 1], -90.0, degrees=True)) \
            if R1 is None else np.array(R1, dtype=float)
        matrix_lerp(self.R0, self.R1, 0.0)  # validates both (rotation matrices, same size)
        self.q0, self.q1 = quat_from_matrix(self.R0), quat_from_matrix(self.R1)
        self.points, parts = airplane_triangles(1.3)
        self.edges = airplane_edges(1.3)
        self.viewer = Viewer3D(width=width, height=height, camera_position=(2.3, 2.1, 3.4),
                               target=(0.0, 0.8, 0.0), grid_size=6.0)
        left, right = (-1.0, 0.95, 0.0), (1.0, 0.95, 0.0)
        self.blended = self.viewer.add(_vertex_mesh(
            "matrix-blend", self.points, _colours(parts, LIGHT_GRAY, RASPBERRY), left))
        self.blended_edges = self.viewer.add(_edge_lines("matrix-blend-edges", self.edges,
                                                         WINE, left))
        self.start_ghost = self.viewer.add(_edge_lines(  # where the blend starts (u = 0)
            "matrix-blend-start", self.edges @ self.R0.T, PINK, left))
        self.rigid = self.viewer.add(_vertex_mesh(
            "matrix-slerp", self.points, _colours(parts, LIGHT_GRAY, BRIGHT_BLUE), right))
        self.rigid_edges = self.viewer.add(_edge_lines("matrix-slerp-edges", self.edges,
                                                       NAVY, right))
        self.viewer.add(label_sprite("matrix-blend-label", "(1-u) R0 + u R1", (-1.0, 0.05, 0.9),
                                     RASPBERRY))
        self.viewer.add(label_sprite("matrix-slerp-label", "slerp", (1.0, 0.05, 0.9), BRIGHT_BLUE))
        self.slider = slider("u", float(check_in_range("u", u, 0.0, 1.0)), 0.0, 1.0, 0.01,
                             width="420px", label_width="")
        self.slider.add_class("anima-matrix-u")
        self.readout = ipw.HTML()
        self._start([self.viewer.widget], [self.slider], below=[self.readout],
                    css_class="anima-matrix-lerp")

    def blend(self) -> np.ndarray:
        """M(u) = (1 - u) R0 + u R1 at the slider's u (from the core)."""
        return matrix_lerp(self.R0, self.R1, self.slider.value)

    def compute(self) -> dict:
        """The blend and the slerp at the slider's u (from the core)."""
        u = float(self.slider.value)
        M = matrix_lerp(self.R0, self.R1, u)
        return {"u": u, "M": M, "det": float(np.linalg.det(M)),
                "q": quat_slerp(self.q0, self.q1, u)}

    def show(self, state: dict) -> None:
        """Blend the left airplane's vertices, turn the right one, write M(u) and det M."""
        M, det = state["M"], state["det"]
        self.blended.geometry.attributes["position"].array = float32_array(
            "points", self.points @ M.T)
        self.blended_edges.geometry.attributes["position"].array = float32_array(
            "edges", self.edges @ M.T)
        self.rigid.quaternion = self.rigid_edges.quaternion = threejs_quat_tuple(state["q"])
        rows = "".join("<tr>" + "".join(f"<td style='padding:0 6px'>{v:+.2f}</td>"
                                        for v in row + 0.0) + "</tr>" for row in M)
        self.readout.value = (
            f"<div style='display:flex;gap:18px;align-items:center'><div>M(u) =</div>"
            f"<table style='font-family:monospace;border-left:1px solid #888;"
            f"border-right:1px solid #888'>{rows}</table><div>det M = {det:+.3f}: volumes "
            f"scaled by {abs(det):.3f}{' (flattened)' if abs(det) < 1e-9 else ''}</div></div>")


# -- static figures --------------------------------------------------------------------------
_F_SHAPE = np.array([[0, 0], [0.25, 0], [0.25, 0.45], [0.6, 0.45], [0.6, 0.68], [0.25, 0.68],
                     [0.25, 0.85], [0.75, 0.85], [0.75, 1.08], [0, 1.08], [0, 0]]) - [0.3, 0.5]


def matrix_lerp_2d_figure(u_values: Sequence[float] = (0.0, 0.25, 0.5, 0.75, 1.0)) -> StaticFigure:
    """The chapter's 2D example: an F under (1 - u) R(+90°) + u R(-90°) and under slerp.

    Top row: the element-wise blend (:func:`matrix_lerp` on 2x2 matrices) shrinks the F to a
    point at u = 0.5 (the null matrix). Bottom row: interpolating the turn itself
    (:func:`quat_slerp` about z, as a 2x2 matrix) keeps it rigid and passes the identity.
    """
    plus = np.array([[0.0, -1.0], [1.0, 0.0]])
    minus = plus.T
    q0 = quat_from_axis_angle([0, 0, 1], 90.0, degrees=True)
    q1 = quat_from_axis_angle([0, 0, 1], -90.0, degrees=True)
    fig = StaticFigure(figsize=(8.4, 3.6), dpi=100)
    axes = fig.subplots(2, len(u_values))
    for col, u in enumerate(u_values):
        blend = matrix_lerp(plus, minus, u)
        turn = matrix_from_quat(quat_slerp(q0, q1, u))[:2, :2]
        for row, (M, colour) in enumerate(((blend, RASPBERRY), (turn, BRIGHT_BLUE))):
            ax = axes[row, col]
            ax.plot(*_F_SHAPE.T, color="0.85", lw=1)
            ax.fill(*(_F_SHAPE @ M.T).T, color=colour, alpha=0.85)
            ax.plot(0, 0, "k+", ms=6)
            ax.set_xlim(-1, 1)
            ax.set_ylim(-1, 1)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            if row == 0:
                ax.set_title(f"u = {u:g}", fontsize=10)
    axes[0, 0].set_ylabel("(1-u) R0 + u R1", fontsize=9)
    axes[1, 0].set_ylabel("slerp", fontsize=9)
    fig.suptitle("From +90° to −90°: blending the matrices versus interpolating the turn",
                 fontsize=10)
    fig.tight_layout()
    return fig


def slerp_nlerp_figure(angle: float = 150.0, figsize=(8.4, 3.0)) -> StaticFigure:
    """Rotation angle and angular speed against t for slerp and nlerp, identity to ``angle``°
    about z: slerp's angle is a straight line, nlerp's an S (fast in the middle)."""
    q1 = quat_from_axis_angle([0, 0, 1], angle, degrees=True)
    identity = np.array([1.0, 0.0, 0.0, 0.0])
    t = np.linspace(0.0, 1.0, 401)
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax_angle, ax_speed = fig.subplots(1, 2)
    for fn, name, colour in ((quat_slerp, "slerp", METHODS["slerp"][1]),
                             (quat_nlerp, "nlerp", METHODS["nlerp"][1])):
        q = fn(identity, q1, t)
        ax_angle.plot(t, quat_angle_between(identity, q, degrees=True), color=colour, lw=2,
                      label=name)
        mid, speed = angular_speed(t, q)
        ax_speed.plot(mid, np.rad2deg(speed), color=colour, lw=2, label=name)
    ax_angle.set_xlabel("t")
    ax_angle.set_ylabel("angle turned (°)")
    ax_speed.set_xlabel("t")
    ax_speed.set_ylabel("angular speed (° per unit t)")
    ax_speed.set_ylim(bottom=0)
    for ax in (ax_angle, ax_speed):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=9)
    fig.suptitle(f"Identity to {angle:g}° about z", fontsize=10)
    fig.tight_layout()
    return fig


def chord_projection_figure(angle: float = 150.0, steps: int = 8,
                            figsize=(4.6, 4.0)) -> StaticFigure:
    """The 4D picture in the plane of q0 and q1 (compare §17.2.2, Figure 17.12).

    For turns about z the quaternions [cos(φ/2), 0, 0, sin(φ/2)] lie on the unit circle of
    the (s, z) plane. nlerp takes equal steps along the chord (open circles) and projects
    them onto the circle (filled), which bunches them near the ends; slerp's steps (crosses)
    are equal arcs.
    """
    q1 = quat_from_axis_angle([0, 0, 1], angle, degrees=True)
    identity = np.array([1.0, 0.0, 0.0, 0.0])
    t = np.linspace(0.0, 1.0, steps + 1)
    chord = (1 - t)[:, None] * identity + t[:, None] * q1
    projected = quat_nlerp(identity, q1, t)
    arc = quat_slerp(identity, q1, t)
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax = fig.add_subplot()
    phi = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(phi), np.sin(phi), color="0.8", lw=1)
    ax.plot(chord[:, 0], chord[:, 3], color="0.5", lw=1)
    for b in projected:  # the projection: along the ray from the centre
        ax.plot([0, b[0]], [0, b[3]], color="0.85", lw=0.8, zorder=0)
    ax.plot(chord[:, 0], chord[:, 3], "o", mfc="white", mec=METHODS["nlerp"][1], ms=7,
            label="4D lerp (chord)")
    ax.plot(projected[:, 0], projected[:, 3], "o", color=METHODS["nlerp"][1], ms=6,
            label="projected: nlerp")
    ax.plot(arc[:, 0], arc[:, 3], "x", color=METHODS["slerp"][1], ms=8, mew=2, label="slerp")
    ax.set_aspect("equal")
    ax.set_xlim(-0.35, 1.15)
    ax.set_ylim(-0.15, 1.15)
    ax.set_xlabel("s (scalar part)")
    ax.set_ylabel("z part")
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(True, alpha=0.3)
    ax.set_title(f"{steps} equal steps in t, identity to {angle:g}° about z", fontsize=9)
    fig.tight_layout()
    return fig
