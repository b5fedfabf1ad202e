"""A gimbal of three nested rings driven by Euler or fixed angles, and the lock it runs into.

Each ring is drawn in the plane of the turn it makes, so the ring's axle (the rod through its
centre) is the axis of its angle. Ring k turns by θk about the k-th axis of the order and
carries the rings inside it; the airplane sits in the innermost ring. With Euler angles
(intrinsic, rotating axes) the ring of θ1 is outermost: the first turn moves everything
after it. With fixed angles (extrinsic, world axes) the ring of θ3 is outermost: the last
turn is about a world axis and carries the two earlier ones.

Every orientation comes from the core: ring k's quaternion is
:func:`sandbox.rotations.euler.quat_from_euler` of the angles with those of the inner
rings set to 0, the airplane's is that of all three angles, and the plot is the smallest
singular value of :func:`~sandbox.rotations.euler.euler_rates_jacobian`, whose columns
are the three ring axes. When the axes of rings 1 and 3 line up the two rings lie in one
plane, the Jacobian loses rank and one direction of turning (the amber axis) is out of
reach: the widget says so in words.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

import functools
import io
from dataclasses import dataclass

import ipywidgets as ipw
import numpy as np
import PIL.Image
import pythreejs as p3

from sandbox.checks import as_finite_array, check_choice
from sandbox.rotations import (
    EULER_ORDERS,
    euler_from_quat,
    euler_rates_jacobian,
    matrix_from_quat,
    quat_from_axis_angle,
    quat_from_euler,
)

from .base.controls import slider
from .base.convert import threejs_quat_tuple
from .base.lab import Lab
from .base.static_figure import StaticFigure
from .base.style import (
    AMBER,
    BLUE,
    DARK_AMBER,
    ERROR_RED,
    FOG,
    GOLD,
    GREEN,
    MID_GRAY,
    NOTE_GRAY,
    ORANGE,
    PALE_GREEN,
    PALE_YELLOW,
    ROYAL_BLUE,
    RUST,
    SALMON,
    SIGNAL_RED,
    SKY_BLUE,
    VIOLET,
    WARNING_BROWN,
)
from .base.viewer import Viewer3D, check_object_name, label_sprite

__all__ = ["AXIS_COLORS", "LOCKED_SIGMA", "NEAR_LOCK_SIGMA", "GimbalLab", "GimbalState",
           "make_airplane", "orders_gallery", "ring_quaternions", "show_gimbal"]

#: Ring colours per axis, as the viewer's axes (red x, green y, blue z); the second of a
#: repeated axis (proper Euler orders such as ZXZ) is drawn in the lighter shade.
AXIS_COLORS = {"X": (SIGNAL_RED, SALMON), "Y": (GREEN, PALE_GREEN),
               "Z": (ROYAL_BLUE, SKY_BLUE)}
LOST_AXIS_COLOR = GOLD
#: Smallest singular value of the angle-rate Jacobian at 10° from the lock, for any order:
#: sqrt(1 - cos 10°). Below it the widget says the gimbal is close to locking.
NEAR_LOCK_SIGMA = float(np.sqrt(1.0 - np.cos(np.deg2rad(10.0))))
#: Below this the gimbal counts as locked (on a 1° slider only the lock angle itself).
LOCKED_SIGMA = 1e-3
#: Angles kept for ring k (rows): Euler angles keep the outer ones, fixed angles the later ones.
_KEEP = {True: np.tril(np.ones((3, 3))), False: np.triu(np.ones((3, 3)))}
_SWEEP_DEG = np.linspace(-180.0, 180.0, 721)
_STATUS_STYLE = {"free": NOTE_GRAY, "near": WARNING_BROWN, "locked": ERROR_RED}


def _align_z_to(axis: str) -> np.ndarray:
    """Quaternion turning local +z (a torus' normal) onto coordinate axis ``axis``."""
    turn = {"X": ([0.0, 1.0, 0.0], np.pi / 2), "Y": ([1.0, 0.0, 0.0], -np.pi / 2),
            "Z": ([0.0, 0.0, 1.0], 0.0)}[axis]
    return quat_from_axis_angle(*turn)


_Y_TO_Z = threejs_quat_tuple(quat_from_axis_angle([1.0, 0.0, 0.0], np.pi / 2))


def ring_quaternions(angles: np.ndarray, order: str, intrinsic: bool = True) -> np.ndarray:
    """World orientations (3, 4) [s, x, y, z] of the rings of θ1, θ2, θ3 (radians).

    Ring k turns with its own angle and every angle outside it in the gimbal, so its
    quaternion is :func:`quat_from_euler` with the angles of the rings inside it set to 0
    (Euler angles: the later ones; fixed angles: the earlier ones). The innermost ring has
    the full orientation.

    Examples
    --------
    >>> Q = ring_quaternions(np.deg2rad([30.0, 40.0, 50.0]), "XYZ")
    >>> bool(np.allclose(Q[2], quat_from_euler(np.deg2rad([30.0, 40.0, 50.0]), "XYZ")))
    True
    """
    theta = as_finite_array("angles", angles, ndim=1, last_axis=3)
    return quat_from_euler(_KEEP[bool(intrinsic)] * theta, order, intrinsic)


def _box(name: str, size, position, material) -> p3.Mesh:
    geometry = p3.BoxBufferGeometry(width=size[0], height=size[1], depth=size[2])
    return p3.Mesh(geometry, material, name=name, position=tuple(float(v) for v in position))


def make_airplane(name: str, size: float = 1.0, *, color: str = FOG,
                  wing_color: str = AMBER, position=(0.0, 0.0, 0.0)) -> p3.Group:
    """A toy airplane (a Group of boxes): nose along local +z, up +y, wings along x.

    Unlike a sphere or an arrow it shows all three turns: heading, pitch of the nose and
    roll of the wings. ``size`` is its length in scene units.

    Examples
    --------
    >>> plane = make_airplane("plane")
    >>> plane.name, len(plane.children)
    ('plane', 5)
    """
    check_object_name(name)
    k = float(size)
    body = p3.MeshStandardMaterial(color=color, roughness=0.5, metalness=0.1)
    wing = p3.MeshStandardMaterial(color=wing_color, roughness=0.5, metalness=0.1)
    nose = p3.Mesh(p3.ConeGeometry(radius=0.08 * k, height=0.2 * k, radialSegments=20), wing,
                   name=f"{name}-nose", position=(0.0, 0.0, 0.5 * k), quaternion=_Y_TO_Z)
    parts = [
        _box(f"{name}-body", (0.16 * k, 0.16 * k, 0.8 * k), (0, 0, 0), body),
        _box(f"{name}-wings", (1.1 * k, 0.035 * k, 0.24 * k), (0, 0, 0.05 * k), wing),
        _box(f"{name}-tail", (0.42 * k, 0.03 * k, 0.13 * k), (0, 0, -0.34 * k), wing),
        _box(f"{name}-fin", (0.03 * k, 0.22 * k, 0.15 * k), (0, 0.17 * k, -0.33 * k), wing),
        nose,
    ]
    return p3.Group(children=parts, name=name, position=tuple(float(v) for v in position))


def _ring_geometries(radius: float) -> tuple[p3.TorusBufferGeometry, p3.CylinderBufferGeometry]:
    """The torus and the axle (along local y, through the centre) of a ring of ``radius``."""
    torus = p3.TorusBufferGeometry(radius=radius, tube=0.03, radialSegments=16,
                                   tubularSegments=96)
    axle = p3.CylinderBufferGeometry(radiusTop=0.014, radiusBottom=0.014,
                                     height=2 * radius + 0.22, radialSegments=10)
    return torus, axle


def _ring(name: str, radius: float, color: str) -> tuple[p3.Group, p3.Group, p3.Material]:
    """A ring turning about local z (torus, axle, bead), wrapped in an aligning group.

    Returns (the ring's group, its aligning child, the shared material).
    """
    material = p3.MeshStandardMaterial(color=color, roughness=0.45, metalness=0.15)
    torus_geometry, axle_geometry = _ring_geometries(radius)
    torus = p3.Mesh(torus_geometry, material, name=f"{name}-torus")
    axle = p3.Mesh(axle_geometry, material, name=f"{name}-axle", quaternion=_Y_TO_Z)
    bead = p3.Mesh(p3.SphereBufferGeometry(radius=0.065, widthSegments=16, heightSegments=10),
                   material, name=f"{name}-bead", position=(radius, 0.0, 0.0))
    align = p3.Group(children=[torus, axle, bead], name=f"{name}-align")
    return p3.Group(children=[align], name=name), align, material


def _lost_axis_rod(name: str, length: float) -> p3.Group:
    """An amber double-headed rod along local z, hidden until the gimbal nears the lock."""
    material = p3.MeshStandardMaterial(color=LOST_AXIS_COLOR, roughness=0.4,
                                       emissive=DARK_AMBER)
    shaft = p3.Mesh(p3.CylinderBufferGeometry(radiusTop=0.03, radiusBottom=0.03,
                                              height=length, radialSegments=10),
                    material, name=f"{name}-shaft", quaternion=_Y_TO_Z)
    heads = [p3.Mesh(p3.ConeGeometry(radius=0.08, height=0.2, radialSegments=16), material,
                     name=f"{name}-head{i}", position=(0.0, 0.0, sign * length / 2),
                     quaternion=threejs_quat_tuple(
                         quat_from_axis_angle([1.0, 0.0, 0.0], sign * np.pi / 2)))
             for i, sign in enumerate((1.0, -1.0))]
    return p3.Group(children=[shaft, *heads], name=name, visible=False)


def _lock_of(sigma: float) -> str:
    """"locked", "near" or "free" for the smallest singular value ``sigma`` of the Jacobian."""
    return "locked" if sigma < LOCKED_SIGMA else "near" if sigma < NEAR_LOCK_SIGMA else "free"


def _lost_letter(order: str, intrinsic: bool) -> str:
    """The middle ring's local axis that is perpendicular to its own and to the inner ring's."""
    inner_axis = order[2] if intrinsic else order[0]
    return next(c for c in "XYZ" if c not in (order[1], inner_axis))


def _lost_direction(q_middle: np.ndarray, order: str, intrinsic: bool) -> np.ndarray:
    """World direction (3,) of the amber axis, carried by the middle ring (``q_middle``)."""
    return matrix_from_quat(q_middle) @ np.eye(3)["XYZ".index(_lost_letter(order, intrinsic))]


def _singular_value_sweep(angles: np.ndarray, order: str, intrinsic: bool) -> np.ndarray:
    """Singular values (n, 3) of the angle-rate Jacobian with θ2 swept over ``_SWEEP_DEG``
    (θ1, θ3 from ``angles``, radians)."""
    theta = np.tile(angles, (_SWEEP_DEG.size, 1))
    theta[:, 1] = np.deg2rad(_SWEEP_DEG)
    return np.linalg.svd(euler_rates_jacobian(theta, order, intrinsic), compute_uv=False)


@functools.lru_cache(maxsize=2 * len(EULER_ORDERS))
def _convention_sweep(order: str, intrinsic: bool) -> np.ndarray:
    """The plot's curves for one convention, computed once (θ1 and θ3 turn the three ring
    axes together, which leaves the singular values as they are; read-only)."""
    sigma = _singular_value_sweep(np.zeros(3), order, intrinsic)
    sigma.setflags(write=False)
    return sigma


@dataclass(frozen=True)
class GimbalState:
    """What a :class:`GimbalLab` shows: one setting of the gimbal and what it can do there.

    Attributes
    ----------
    angles_deg, angles : numpy.ndarray, shape (3,)
        (θ1, θ2, θ3) as on the sliders (degrees) and as the core takes them (radians).
    order : str
        One of :data:`sandbox.rotations.euler.EULER_ORDERS`.
    intrinsic : bool
        Euler angles (True) or fixed angles (False).
    rings : numpy.ndarray, shape (3, 4)
        World orientations [s, x, y, z] of the rings of θ1, θ2, θ3 (:func:`ring_quaternions`).
    quaternion : numpy.ndarray, shape (4,)
        The airplane's orientation [s, x, y, z].
    jacobian : numpy.ndarray, shape (3, 3)
        Angle rates to angular velocity (:func:`euler_rates_jacobian`): its columns are the
        world axes of the three rings.
    singular_values : numpy.ndarray, shape (3,)
        Of ``jacobian``, descending.
    lock : str
        ``"locked"``, ``"near"`` (within about 10° of the lock) or ``"free"``.
    lost_direction : numpy.ndarray, shape (3,)
        World direction of the amber axis (the turn that is lost at the lock).
    readback : numpy.ndarray, shape (3,)
        The angles :func:`euler_from_quat` reads back from ``quaternion`` (degrees).
    sweep : numpy.ndarray, shape (n, 3)
        Singular values along the plot's θ2 axis for this convention (read-only).
    """

    angles_deg: np.ndarray
    angles: np.ndarray
    order: str
    intrinsic: bool
    rings: np.ndarray
    quaternion: np.ndarray
    jacobian: np.ndarray
    singular_values: np.ndarray
    lock: str
    lost_direction: np.ndarray
    readback: np.ndarray
    sweep: np.ndarray


class GimbalLab(Lab):
    """A 3D gimbal with three angle sliders, an order menu, a lock report and a rank plot.

    A change of any control recomputes (throttled) a :class:`GimbalState` from the core and
    shows it; a change of the order or of Euler/fixed also re-nests and recolours the rings
    and redraws the plot's curves.

    Parameters
    ----------
    angles : array-like of 3 floats
        Starting (θ1, θ2, θ3) in degrees (the sliders are in degrees; radians inside).
    order : str
        One of the 12 orders of :data:`sandbox.rotations.euler.EULER_ORDERS`.
    intrinsic : bool
        Euler angles (rotating axes, True) or fixed angles (world axes, False).
    width, height : int
        Size of the 3D view in CSS pixels.
    throttle : float
        Minimum time between two redraws while a slider moves (s).

    Attributes
    ----------
    viewer : Viewer3D
    rings : tuple of 3 pythreejs.Group
        The rings of θ1, θ2, θ3 (``gimbal-ring-1`` ...), oriented by ``quaternion``.
    airplane : pythreejs.Group
        The object in the innermost ring.
    lost_axis : pythreejs.Group
        The amber rod along the direction that cannot be reached; visible near the lock.
    sliders : tuple of 3 ipywidgets.FloatSlider
        θ1, θ2, θ3 in degrees, each in [-180, 180].
    order : ipywidgets.Dropdown
    frame : ipywidgets.ToggleButtons
        True: Euler angles (intrinsic); False: fixed angles (extrinsic).
    status : ipywidgets.HTML
        What the gimbal can do now; at the lock, which degree of freedom is gone.
    readback : ipywidgets.HTML
        The angles :func:`euler_from_quat` reads back from the orientation.
    message : MessageLine
        The core's warnings (GimbalLockWarning, amber) and errors.
    plot : ipywidgets.Image
        PNG of the smallest singular value of the Jacobian against θ2, marker at θ2.
    figure : StaticFigure
        The figure behind ``plot``.
    state : GimbalState
        What the lab shows (the last setting the core accepted).

    Examples
    --------
    >>> lab = GimbalLab(angles=(20, 90, 30), order="XYZ")
    >>> lab.lock_state
    'locked'

    Taught in: chapters/04_rotations.ipynb
    """

    RADII = (1.25, 1.04, 0.83)  # outer, middle, inner

    def __init__(self, angles=(-60.0, 50.0, 20.0), order: str = "YXZ", intrinsic: bool = True,
                 width: int = 520, height: int = 440, throttle: float = 0.05) -> None:
        check_choice("order", order, EULER_ORDERS)
        start = as_finite_array("angles", angles, ndim=1, last_axis=3)
        super().__init__()
        self.centre = (0.0, 1.45, 0.0)
        self.viewer = Viewer3D(width=width, height=height, camera_position=(3.0, 4.45, 2.1),
                               target=self.centre, grid_size=5.0, axes_size=0.8)
        made = [_ring(f"gimbal-ring-{k + 1}", self.RADII[k], MID_GRAY) for k in range(3)]
        self.rings = tuple(group for group, _, _ in made)
        self._aligners = tuple(align for _, align, _ in made)
        self._materials = tuple(material for _, _, material in made)
        self.lost_axis = _lost_axis_rod("gimbal-lost-axis", 2 * self.RADII[0] + 0.7)
        self.rings[1].add(self.lost_axis)  # fixed in the middle ring (see lost_direction)
        self.airplane = make_airplane("gimbal-plane", size=1.0, position=self.centre)
        for ring in self.rings:
            ring.position = self.centre
            self.viewer.add(ring)
        self.viewer.add(self.airplane)

        self.sliders = tuple(slider("", float(np.clip(a, -180, 180)), -180.0, 180.0, 1.0,
                                    readout_format=".0f", width="440px", label_width="110px")
                             for a in start)
        for k, w in enumerate(self.sliders):
            w.add_class("anima-gimbal-angle")
            w.add_class(f"anima-gimbal-angle-{k + 1}")
        self.order = ipw.Dropdown(options=EULER_ORDERS, value=order, description="order",
                                  layout=ipw.Layout(width="150px"))
        self.frame = ipw.ToggleButtons(
            options=[("Euler: body axes", True), ("fixed: world axes", False)],
            value=bool(intrinsic), style={"button_width": "135px"},
            tooltips=["intrinsic: each turn about the axes as already turned",
                      "extrinsic: each turn about the world's axes"])
        self.status = ipw.HTML()
        self.status.add_class("anima-gimbal-status")
        self.readback = ipw.HTML()
        self.readback.add_class("anima-gimbal-readback")
        self.figure = StaticFigure(figsize=(4.6, 2.4), dpi=100)
        self._build_plot()
        self.plot = ipw.Image(format="png", layout=ipw.Layout(width="460px"))
        self.plot.add_class("anima-gimbal-plot")
        self._marker_drawn: float | None = None
        self._convention: tuple[str, bool] | None = None  # what rings and curves show
        self._quiet = False  # set while set_angles moves several sliders

        # the sliders right under the rings they turn; what the gimbal can do under them
        self._start([self.viewer.widget], [[self.order, self.frame], *self.sliders],
                    throttle=throttle, columns=1, below=[self.status, self.readback, self.plot],
                    css_class="anima-gimbal")

    # -- public state ------------------------------------------------------------------
    @property
    def angles_deg(self) -> np.ndarray:
        """(θ1, θ2, θ3) on the sliders, degrees."""
        return np.array([w.value for w in self.sliders], dtype=float)

    @property
    def angles(self) -> np.ndarray:
        """(θ1, θ2, θ3) in radians, as the core takes them."""
        return np.deg2rad(self.angles_deg)

    @property
    def intrinsic(self) -> bool:
        return bool(self.frame.value)

    def set_angles(self, theta1=None, theta2=None, theta3=None) -> None:
        """Move the sliders (degrees; None keeps one) and update once, at once."""
        self._quiet = True
        try:
            for w, value in zip(self.sliders, (theta1, theta2, theta3), strict=True):
                if value is not None:
                    w.value = float(value)
        finally:
            self._quiet = False
        self.update()

    @property
    def quaternion(self) -> np.ndarray:
        """The airplane's orientation [s, x, y, z] (from the core)."""
        return quat_from_euler(self.angles, self.order.value, self.intrinsic)

    @property
    def singular_values(self) -> np.ndarray:
        """Singular values (3,) of the angle-rate Jacobian at the current angles, descending."""
        J = euler_rates_jacobian(self.angles, self.order.value, self.intrinsic)
        return np.linalg.svd(J, compute_uv=False)

    @property
    def lock_state(self) -> str:
        """"locked", "near" (within about 10° of the lock) or "free"."""
        return _lock_of(float(self.singular_values[-1]))

    def lost_direction(self) -> np.ndarray:
        """World direction (3,) of the amber axis: perpendicular to the middle ring's axis and
        to the shared axis of rings 1 and 3 when they line up (the turn that is lost)."""
        q_middle = ring_quaternions(self.angles, self.order.value, self.intrinsic)[1]
        return _lost_direction(q_middle, self.order.value, self.intrinsic)

    # -- compute -> show ------------------------------------------------------------------
    def compute(self) -> GimbalState:
        """Everything the lab shows, from the core, for the angles and convention set."""
        order, intrinsic, degrees = self.order.value, self.intrinsic, self.angles_deg
        theta = np.deg2rad(degrees)
        rings = ring_quaternions(theta, order, intrinsic)
        q = rings[2] if intrinsic else rings[0]  # the ring that carries the airplane
        J = euler_rates_jacobian(theta, order, intrinsic)
        sigma = np.linalg.svd(J, compute_uv=False)
        return GimbalState(
            angles_deg=degrees, angles=theta, order=order, intrinsic=intrinsic, rings=rings,
            quaternion=q, jacobian=J, singular_values=sigma, lock=_lock_of(float(sigma[-1])),
            lost_direction=_lost_direction(rings[1], order, intrinsic),
            readback=euler_from_quat(q, order, intrinsic, degrees=True),  # warns at the lock
            sweep=_convention_sweep(order, intrinsic))

    def show(self, state: GimbalState) -> None:
        """Orient rings and airplane, report the lock, move the plot's marker."""
        if (state.order, state.intrinsic) != self._convention:
            self._show_convention(state)
        for ring, q in zip(self.rings, state.rings, strict=True):
            ring.quaternion = threejs_quat_tuple(q)
        self.airplane.quaternion = threejs_quat_tuple(state.quaternion)
        self.lost_axis.visible = state.lock != "free"
        self.status.value = self._status_html(state)
        self.readback.value = (
            "<div style='color:#555;line-height:1.35'>read back from the orientation by "
            "<code>euler_from_quat</code>: (θ1, θ2, θ3) = ("
            + ", ".join(f"{a:.1f}°" for a in state.readback + 0.0) + ")</div>")
        self._draw_marker(float(state.angles_deg[1]), float(state.singular_values[-1]))

    def update(self) -> None:
        """Recompute and show (skipped while :meth:`set_angles` moves several sliders)."""
        if not self._quiet:
            super().update()

    def _show_convention(self, state: GimbalState) -> None:
        """Nest, colour and label the rings for the state's order and frame; redraw the curves."""
        order, intrinsic = state.order, state.intrinsic
        kind = "body" if intrinsic else "world"
        nesting = (0, 1, 2) if intrinsic else (2, 1, 0)  # ring k -> 0 outer, 1 middle, 2 inner
        seen = set()
        for k, (align, material, letter) in enumerate(
                zip(self._aligners, self._materials, order, strict=True)):
            material.color = AXIS_COLORS[letter][letter in seen]
            seen.add(letter)
            align.quaternion = threejs_quat_tuple(_align_z_to(letter))
            radius = self.RADII[nesting[k]]
            torus, axle, bead = align.children
            if torus.geometry.radius != radius:  # Euler <-> fixed swaps the outer and inner
                torus.geometry, axle.geometry = _ring_geometries(radius)
                bead.position = (radius, 0.0, 0.0)
            self.sliders[k].description = f"θ{k + 1} · {kind} {letter} (°)"
        self.lost_axis.quaternion = threejs_quat_tuple(
            _align_z_to(_lost_letter(order, intrinsic)))
        self._plot_convention(order, state.sweep)
        self._convention = (order, intrinsic)

    def _status_html(self, state: GimbalState) -> str:
        order, sigma = state.order, float(state.singular_values[-1])
        colour = _STATUS_STYLE[state.lock]
        if state.lock == "free":
            text = (f"<b>3 degrees of freedom.</b> The three ring axes are independent: "
                    f"any small turn can be made (smallest singular value {sigma:.2f}).")
        else:
            J = state.jacobian
            together = "θ1 + θ3" if float(J[:, 0] @ J[:, 2]) > 0 else "θ1 − θ3"
            d = state.lost_direction + 0.0
            where = f"({d[0]:.2f}, {d[1]:.2f}, {d[2]:.2f})"
            if state.lock == "near":
                text = (f"<b>Close to gimbal lock</b> (smallest singular value {sigma:.3f}): "
                        f"rings 1 ({order[0]}) and 3 ({order[2]}) are nearly in one plane. "
                        f"Turning about the amber axis {where} needs ever faster angle changes.")
            else:
                text = (f"<b>Gimbal lock: one degree of freedom is lost.</b> Rings 1 ({order[0]}) "
                        f"and 3 ({order[2]}) now turn about the same axis, so θ1 and θ3 do "
                        f"one job (only {together} matters). No change of the three angles "
                        f"turns the airplane about the amber axis {where}.")
        return f"<div style='color:{colour};line-height:1.35'>{text}</div>"

    # -- the rank plot ------------------------------------------------------------------------
    def sweep(self) -> tuple[np.ndarray, np.ndarray]:
        """θ2 from -180° to 180° (degrees) and the singular values (n, 3) of the Jacobian there
        (θ1, θ3 as on the sliders; they do not change the singular values)."""
        return _SWEEP_DEG.copy(), _singular_value_sweep(self.angles, self.order.value,
                                                        self.intrinsic)

    def _build_plot(self) -> None:
        """Draw the figure's fixed parts once; :meth:`_plot_convention` fills in the curves."""
        fig = self.figure
        ax = fig.add_subplot()
        self._lock_marks = {}
        for kind, locks in (("tait-bryan", (-90.0, 90.0)), ("proper", (-180.0, 0.0, 180.0))):
            self._lock_marks[kind] = [artist for lock in locks for artist in (
                ax.axvspan(lock - 10, lock + 10, color=PALE_YELLOW, zorder=0),
                ax.axvline(lock, color=ORANGE, lw=1, ls=":", zorder=1))]
        x = _SWEEP_DEG
        self._sigma_lines = (ax.plot(x, 0 * x, color="0.8", lw=1)[0],
                             ax.plot(x, 0 * x, color="0.8", lw=1, label="the other two")[0],
                             ax.plot(x, 0 * x, color=BLUE, lw=2.2, label="smallest")[0])
        self._marker_line = ax.axvline(0.0, color=RUST, lw=1.2)
        self._marker, = ax.plot([], [], "o", color=RUST, ms=8, zorder=5)
        ax.set_xlim(-180, 180)
        ax.set_ylim(0, 1.8)
        ax.set_xticks(np.arange(-180, 181, 90))
        ax.set_xlabel("θ2, the middle angle (°)")
        ax.set_ylabel("singular value")
        ax.set_title("Jacobian dθ/dt → ω: rank drops at the lock", fontsize=10)
        ax.legend(loc="upper center", fontsize=8, framealpha=0.9, ncol=2)
        ax.grid(True, alpha=0.3)
        fig.subplots_adjust(left=0.13, right=0.97, bottom=0.2, top=0.88)
        self._ax = ax

    def _plot_convention(self, order: str, sigma: np.ndarray) -> None:
        """The singular values ``sigma`` (n, 3) along the sweep, and the lock bands of ``order``."""
        for line, values in zip(self._sigma_lines, sigma.T, strict=True):
            line.set_ydata(values)
        proper = order[0] == order[2]
        for kind, artists in self._lock_marks.items():
            for artist in artists:
                artist.set_visible((kind == "proper") == proper)
        # Render everything but the marker once; marker moves are then blitted over it.
        canvas = self.figure.canvas
        for artist in (self._marker, self._marker_line):
            artist.set_visible(False)
        canvas.draw()
        self._background = canvas.copy_from_bbox(self.figure.bbox)
        for artist in (self._marker, self._marker_line):
            artist.set_visible(True)
        self._marker_drawn = None

    def marker_position(self) -> tuple[float, float]:
        """(θ2 in degrees, smallest singular value there): where the plot's marker is."""
        return float(self.angles_deg[1]), float(self.singular_values[-1])

    def _draw_marker(self, x: float, y: float) -> None:
        """Blit the marker at (θ2 = ``x`` degrees, smallest singular value ``y``)."""
        if x == self._marker_drawn:
            return  # θ1 and θ3 do not move the marker
        self._marker.set_data([x], [y])
        self._marker_line.set_xdata([x, x])
        canvas = self.figure.canvas
        canvas.restore_region(self._background)
        self.figure.draw_artist(self._marker_line)
        self.figure.draw_artist(self._marker)
        buffer = io.BytesIO()
        PIL.Image.fromarray(np.asarray(canvas.buffer_rgba())).save(buffer, format="png",
                                                                    compress_level=1)
        self.plot.value = buffer.getvalue()
        self._marker_drawn = x


def show_gimbal(angles=(-60.0, 50.0, 20.0), order: str = "YXZ", intrinsic: bool = True,
                **options) -> GimbalLab:
    """One call: a :class:`GimbalLab` (display it as the cell's last value)."""
    return GimbalLab(angles, order, intrinsic, **options)


def orders_gallery(angles, intrinsic: bool = True, degrees: bool = True,
                   orders=EULER_ORDERS, columns: int = 6, spacing: float = 1.6,
                   width: int = 820, height: int = 330) -> Viewer3D:
    """The same three angles under every order: one airplane per order, in one 3D view.

    Row 1 holds the Tait-Bryan orders (three different axes), row 2 the proper Euler
    orders (first axis repeated). Each airplane is oriented by
    :func:`quat_from_euler` (angles, its order, ``intrinsic``); the order is written
    under it as a text sprite. The attribute ``gallery_quaternions`` of the returned viewer
    maps each order to the quaternion shown.

    Examples
    --------
    >>> view = orders_gallery([30, 45, 60])
    >>> len(view.gallery_quaternions)
    12
    """
    theta = as_finite_array("angles", angles, ndim=1, last_axis=3)
    orders = tuple(check_choice("order", o, EULER_ORDERS) for o in orders)
    rows = int(np.ceil(len(orders) / columns))
    span = columns * spacing
    middle = 0.75 * rows - 0.3  # halfway between the top airplanes and the lowest labels
    viewer = Viewer3D(width=width, height=height, grid_size=0.0, axes_size=0.0,
                      camera_position=(0.0, middle + 0.3, 0.6 * span + 0.4),
                      target=(0.0, middle, 0.0), fov=40.0)
    viewer.gallery_quaternions = {}
    for i, order in enumerate(orders):
        row, col = divmod(i, columns)
        x = (col - (columns - 1) / 2) * spacing
        y = (rows - 1 - row) * 1.5 + 0.6
        q = quat_from_euler(theta, order, intrinsic, degrees=degrees)
        plane = make_airplane(f"gallery-{order}", size=1.0, position=(x, y, 0.0),
                              wing_color=AMBER if order[0] != order[2] else VIOLET)
        plane.quaternion = threejs_quat_tuple(q)
        viewer.add(plane)
        label = label_sprite(f"gallery-{order}-label", order, (x, y - 0.72, 0.0), height=0.22)
        viewer.add(label)
        viewer.gallery_quaternions[order] = q
    return viewer

