"""Views of skeletons, forward kinematics and inverse kinematics.

:class:`IKLab` is the chapter's IK loop as a widget: a skeleton drawn in 3D as thick bones and
joint spheres, a target sphere moved by three sliders (or placed by double-clicking the
figure's plane), a solver menu (``transpose``, ``pinv``, ``dls``, ``ccd``) with a damping
slider, the residual of every iteration plotted, a status line from the core's
:class:`sandbox.kinematics.ik.IKReport`, and the recorded iterations replayed in the browser by a
:class:`~widgets.base.playback.ClipPlayer` (a translucent "ghost" chain that walks from the start
pose to the solution, one iteration per frame). Extra goals hold other effectors where they
were (two feet planted while a hand reaches).

:class:`FKStackView` steps through the matrix stack of :func:`sandbox.kinematics.forward.forward_kinematics`
(push going down, pop when backtracking). Static figures compare the solvers' residuals, show
the two elbow solutions of a two-link arm and a continuum of solutions of a three-link arm, and
draw skeletons from the front.

Every number is computed by the core (:mod:`sandbox.kinematics.skeleton`, :mod:`sandbox.kinematics.forward`,
:mod:`sandbox.kinematics.ik`); this module only converts and draws. Conventions: y up, metres for the demo figure, angles in radians in the
core; quaternions scalar-first ``[s, x, y, z]`` until :mod:`widgets.base.convert` reorders them.

Taught in: chapters/06_skeletons_ik.ipynb
"""

from __future__ import annotations

import html
import warnings
from collections.abc import Mapping

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.checks import as_finite_array, check_choice, check_positive
from sandbox.kinematics import (
    METHODS,
    Goal,
    IKReport,
    Skeleton,
    forward_kinematics,
    humanoid,
    joint_positions,
    planar_chain,
    solve,
    two_link_ik,
)
from sandbox.principles import quat_aligning_y
from sandbox.vectors import EPS

from .base.controls import slider
from .base.convert import threejs_quat_tuple, vector_tuple
from .base.lab import Lab
from .base.playback import ClipPlayer
from .base.static_figure import StaticFigure
from .base.style import (
    BRIGHT_BLUE,
    CHARCOAL_GRAY,
    CRIMSON,
    DARK_GRAY,
    GOLD,
    GRAY,
    GREEN,
    LIGHT_BLUE,
    LIGHT_GRAY,
    MAROON,
    ORANGE,
    RED,
    SILVER_GRAY,
    VIOLET,
)
from .base.view_parts import FigureImage
from .base.viewer import Viewer3D

__all__ = [
    "METHOD_COLOURS", "FKStackView", "IKLab", "SkeletonDrawing", "bone_frames", "status_html",
    "elbow_solutions_figure", "fk_trace_html", "residuals_figure", "show_ik",
    "skeleton_figure", "solver_comparison",
]

#: Solver -> (label, colour) for plots and the menu.
METHOD_COLOURS = {
    "transpose": ("Jacobian transpose", ORANGE),
    "pinv": ("pseudo-inverse", VIOLET),
    "dls": ("damped least squares", BRIGHT_BLUE),
    "ccd": ("CCD", GREEN),
}
TARGET_COLOUR = RED
_BONE_COLOUR = DARK_GRAY
_CHAIN_COLOUR = BRIGHT_BLUE
_JOINT_COLOUR = CHARCOAL_GRAY
_GHOST_COLOUR = GOLD
_PLANTED_COLOUR = GREEN


# -- drawing a skeleton ------------------------------------------------------------------------

def bone_frames(P: npt.ArrayLike, bones: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Midpoints, orientations and lengths of bones drawn as unit cylinders along +y.

    Parameters
    ----------
    P : array-like, shape (..., n, 3)
        Joint positions (one pose or a batch).
    bones : array-like of int, shape (b, 2)
        (parent, child) pairs, as ``Skeleton.bones``.

    Returns
    -------
    mids : ndarray, shape (..., b, 3)
    Q : ndarray, shape (..., b, 4)
        Unit quaternions [s, x, y, z] turning +y onto each bone
        (:func:`sandbox.principles.quat_aligning_y`; a bone pointing straight down turns
        180° about x, a bone of zero length stays upright).
    lengths : ndarray, shape (..., b)
    """
    P = as_finite_array("P", P, last_axis=3)
    bones = np.asarray(bones, dtype=int).reshape(-1, 2)
    a, b = P[..., bones[:, 0], :], P[..., bones[:, 1], :]
    d = b - a
    lengths = np.linalg.norm(d, axis=-1)
    direction = np.where((lengths < EPS)[..., None], [0.0, 1.0, 0.0], d)  # a point: upright
    return 0.5 * (a + b), quat_aligning_y(direction), lengths


class SkeletonDrawing:
    """Joint spheres and bone cylinders of one skeleton, added to a viewer under a prefix.

    Each object is a top-level mesh of the viewer, named ``<prefix>-<joint>`` (spheres) and
    ``<prefix>-bone-<child joint>`` (cylinders), so keyframe tracks can address them.

    Parameters
    ----------
    viewer : Viewer3D
    skeleton : Skeleton
    prefix : str
    joint_radius, bone_radius : float
        Sizes in scene units.
    colour, joint_colour : str
        Bone and joint colours; ``highlight`` maps joint names to another bone colour (the
        bone *ending* at that joint), for showing the IK chain.
    opacity : float
        Below 1 makes a translucent ghost.
    """

    def __init__(self, viewer: Viewer3D, skeleton: Skeleton, prefix: str, *,
                 joint_radius: float = 0.035, bone_radius: float = 0.018,
                 colour: str = _BONE_COLOUR, joint_colour: str = _JOINT_COLOUR,
                 highlight: Mapping[str, str] | None = None, opacity: float = 1.0) -> None:
        self.skeleton = skeleton
        self.prefix = prefix
        transparent = opacity < 1.0
        sphere = p3.SphereGeometry(radius=check_positive("joint_radius", joint_radius),
                                   widthSegments=16, heightSegments=12)
        cylinder = p3.CylinderGeometry(radiusTop=bone_radius, radiusBottom=bone_radius, height=1.0,
                                       radialSegments=12)
        joint_material = p3.MeshStandardMaterial(color=joint_colour, roughness=0.5,
                                                 transparent=transparent, opacity=opacity)
        materials: dict[str, p3.Material] = {}

        def material(c: str) -> p3.Material:
            if c not in materials:
                materials[c] = p3.MeshStandardMaterial(color=c, roughness=0.6, metalness=0.05,
                                                       transparent=transparent, opacity=opacity)
            return materials[c]

        highlight = dict(highlight or {})
        self.joints = [viewer.add(p3.Mesh(sphere, joint_material, name=f"{prefix}-{name}"))
                       for name in skeleton.names]
        self.bones = [viewer.add(p3.Mesh(cylinder, material(highlight.get(skeleton.names[c], colour)),
                                         name=f"{prefix}-bone-{skeleton.names[c]}"))
                      for _, c in skeleton.bones]
        self.positions = np.zeros((skeleton.n_joints, 3))

    @property
    def objects(self) -> list[p3.Mesh]:
        return self.joints + self.bones

    def set_positions(self, P: npt.ArrayLike) -> None:
        """Draw the skeleton with its joints at ``P`` (n, 3)."""
        P = as_finite_array("P", P, ndim=2, last_axis=3)
        mids, Q, lengths = bone_frames(P, self.skeleton.bones)
        for mesh, p in zip(self.joints, P, strict=True):
            mesh.position = vector_tuple("position", p)
        for mesh, m, q, length in zip(self.bones, mids, Q, lengths, strict=True):
            with mesh.hold_sync():  # one message per bone, so a bone never shows half-moved
                mesh.position = vector_tuple("position", m)
                mesh.quaternion = threejs_quat_tuple(q)
                mesh.scale = (1.0, max(float(length), 1e-6), 1.0)
        self.positions = P.copy()

    def set_pose(self, pose: npt.ArrayLike) -> np.ndarray:
        """Draw the skeleton in ``pose`` (radians, from the core's FK); return the positions."""
        P = joint_positions(self.skeleton, pose)
        self.set_positions(P)
        return P

    def set_visible(self, visible: bool) -> None:
        for mesh in self.objects:
            mesh.visible = bool(visible)

    def tracks(self, t: np.ndarray, P: np.ndarray) -> dict:
        """Keyframe tracks for :class:`ClipPlayer`: joint positions (m, n, 3) at times t (m,)."""
        mids, Q, _ = bone_frames(P, self.skeleton.bones)
        out = {mesh: {"position": (t, P[:, j])} for j, mesh in enumerate(self.joints)}
        for k, mesh in enumerate(self.bones):
            out[mesh] = {"position": (t, mids[:, k]), "quaternion": (t, Q[:, k])}
        return out


# -- the IK widget ---------------------------------------------------------------------------------

def _frame(skeleton: Skeleton, pose: np.ndarray) -> tuple[np.ndarray, float]:
    """Centre and size of the region to show: the rest joints, padded by the longest reach."""
    P = joint_positions(skeleton, pose)
    lo, hi = P.min(axis=0), P.max(axis=0)
    size = float(max(np.max(hi - lo), skeleton.link_lengths.sum() * 0.5, 1e-3))
    return 0.5 * (lo + hi), size


class IKLab(Lab):
    """Move a target; watch an IK solver pull the chain to it, iteration by iteration.

    A :class:`~widgets.base.lab.Lab`: a change of the target sliders, the solver or the
    damping solves again (throttled) and shows the result; the ghost toggle only shows or
    hides the replay, and a double-click on the pick plane moves the target (one solve).

    Parameters
    ----------
    skeleton : Skeleton, optional
        Default :func:`sandbox.kinematics.examples.humanoid`.
    effector, root : str
        The chain being solved (its root's parent stays put). Default the left arm, from
        the shoulder to the hand.
    start : array-like, shape (n_dof,), optional
        Pose every solve starts from (default: the rest pose with elbows and knees bent
        0.2 rad, clear of the straight-limb singularity).
    target : array-like, shape (3,), optional
        Initial target (default: a point in front of the chain's end).
    planted : mapping, optional
        Extra goals on their own sub-chains, ``{effector: root}`` (held where the effector
        is in the start pose) or ``{effector: (root, position)}``:
        ``{"l_ankle": "l_hip", "r_ankle": "r_hip"}`` plants two feet.
    method : str
        Initial solver, one of :data:`sandbox.kinematics.ik.METHODS`.
    damping : float
        λ of damped least squares.
    max_iter, tol : int, float
        Passed to :func:`sandbox.kinematics.ik.solve`.
    show_iterations : bool
        Show the ghost chain that replays the iterations.

    Attributes
    ----------
    viewer : Viewer3D
    drawing, ghost : SkeletonDrawing
        The solved pose and the replayed iterations (translucent).
    target_mesh : pythreejs.Mesh
    sliders : tuple of ipywidgets.FloatSlider
        Target x, y, z (CSS classes ``anima-ik-x``, ``-y``, ``-z``).
    method_menu : ipywidgets.Dropdown
    damping_slider : ipywidgets.FloatSlider
    iterations_toggle : ipywidgets.Checkbox
    player : ClipPlayer
    status : ipywidgets.HTML
    message : MessageLine
    plot : FigureImage
        Residual per iteration (log scale) with the tolerance.
    picker : pythreejs.Picker
        Double-click on the translucent plane through the target moves it there.
    state : tuple of (ndarray, IKReport)
        The solved pose and its report, as last shown.
    pose : ndarray
        The last solved pose (``state[0]``).
    report : IKReport
        The last report (``state[1]``).

    Taught in: chapters/06_skeletons_ik.ipynb
    """

    def __init__(self, skeleton: Skeleton | None = None, effector: str = "l_hand",
                 root: str | None = "l_shoulder", start: npt.ArrayLike | None = None,
                 target: npt.ArrayLike | None = None, planted: Mapping[str, str] | None = None,
                 method: str = "dls", damping: float = 0.1, max_iter: int = 200,
                 tol: float = 1e-4, show_iterations: bool = True, width: int = 720,
                 height: int = 440) -> None:
        super().__init__()
        target = self._set_chain(skeleton, effector, root, start, target, planted)
        self.max_iter, self.tol = int(max_iter), check_positive("tol", tol)
        centre, size = _frame(self.skeleton, self.start)
        self.size = size
        self._build_scene(centre, size, target, width, height)
        self._build_controls(centre, size, target, method, damping, show_iterations)
        self._build_plot()
        self.player: ClipPlayer | None = None
        self._moving_target = False  # set while set_target moves several sliders
        self.ghost.set_pose(self.start)
        self.ghost.set_visible(self.iterations_toggle.value)
        # showing the ghost or not changes no solve: wired here, not watched by the base
        self.iterations_toggle.observe(lambda change: self.ghost.set_visible(change["new"]),
                                       names="value")
        self._start(self._view, [[self.method_menu, self.damping_slider], *self.sliders,
                                 self.iterations_toggle],
                    watch=[self.method_menu, self.damping_slider, *self.sliders],
                    below=[ipw.HBox([self.status, self.plot.widget])], css_class="anima-ik")

    def _set_chain(self, skeleton: Skeleton | None, effector: str, root: str | None,
                   start: npt.ArrayLike | None, target: npt.ArrayLike | None,
                   planted: Mapping[str, str] | None) -> np.ndarray:
        """The skeleton, the solved chain, the start pose and the planted goals; returns the
        initial target (3,)."""
        self.skeleton = humanoid() if skeleton is None else skeleton
        sk = self.skeleton
        self.effector = sk.names[sk.index(effector)]
        self.root = None if root is None else sk.names[sk.index(root)]
        sk.chain(self.effector, self.root)  # validates the chain
        if start is None:
            bent = {n: 0.2 for n in ("l_elbow", "r_elbow", "l_knee", "r_knee") if n in sk.names}
            start = sk.make_pose(bent) if bent else sk.rest_pose() + 0.1
        self.start = sk.clamp(start)
        P0 = joint_positions(sk, self.start)
        self.planted, self._planted_goals = {}, []
        for e, spec in (planted or {}).items():
            r, where = (spec, P0[sk.index(e)]) if isinstance(spec, str) or spec is None else spec
            where = as_finite_array(f"planted[{e!r}] position", where, ndim=1, last_axis=3)
            sk.chain(e, r)
            self.planted[sk.names[sk.index(e)]] = r
            self._planted_goals.append(Goal(e, where, root=r))
        if target is None and skeleton is None and self.effector == "l_hand":
            target = (0.32, 1.2, 0.38)  # in front of the left shoulder, within reach
        if target is None:
            chain = sk.chain(self.effector, self.root)
            end, base = P0[chain[-1]], P0[chain[0]]
            target = end + 0.35 * np.linalg.norm(end - base) * np.array([0.3, 0.5, 1.0])
        return as_finite_array("target", target, ndim=1, last_axis=3)

    def _build_scene(self, centre: np.ndarray, size: float, target: np.ndarray, width: int,
                     height: int) -> None:
        """The viewer, the solved and ghost skeletons, the target, the planted feet and the
        plane a double-click picks the target on."""
        sk = self.skeleton
        eye = centre + size * np.array([0.45, 0.22, 0.98])
        self.viewer = Viewer3D(width=width, height=height, camera_position=eye, target=centre,
                               grid_size=max(2.0, round(3 * size)), grid_divisions=12,
                               axes_size=0.25 * size)
        chain_names = {sk.names[j]: _CHAIN_COLOUR for j in sk.chain(self.effector, self.root)[1:]}
        for e, r in self.planted.items():
            chain_names.update({sk.names[j]: _PLANTED_COLOUR for j in sk.chain(e, r)[1:]})
        jr, br = 0.017 * size, 0.012 * size
        self.drawing = SkeletonDrawing(self.viewer, sk, "ik", joint_radius=jr, bone_radius=br,
                                       highlight=chain_names)
        self.ghost = SkeletonDrawing(self.viewer, sk, "ghost", joint_radius=0.8 * jr,
                                     bone_radius=0.8 * br, colour=_GHOST_COLOUR,
                                     joint_colour=_GHOST_COLOUR, opacity=0.45)
        self.target_mesh = self.viewer.add(p3.Mesh(
            p3.SphereGeometry(radius=1.7 * jr, widthSegments=20, heightSegments=14),
            p3.MeshStandardMaterial(color=TARGET_COLOUR, emissive=MAROON, roughness=0.4),
            name="ik-target"))
        for k, goal in enumerate(self._planted_goals):
            self.viewer.add(p3.Mesh(p3.BoxGeometry(2.6 * jr, 0.6 * jr, 2.6 * jr),
                                    p3.MeshStandardMaterial(color=_PLANTED_COLOUR),
                                    name=f"ik-planted-{k}", position=vector_tuple("p", goal.position)))
        # A barely visible plane through the target, facing the camera's side: double-click
        # on it to move the target there (pythreejs' Picker; a drag would fight the orbit).
        self.pick_plane = self.viewer.add(p3.Mesh(
            p3.PlaneGeometry(width=1.5 * size, height=1.5 * size),
            p3.MeshBasicMaterial(color=LIGHT_BLUE, transparent=True, opacity=0.06,
                                 depthWrite=False, side="DoubleSide"),
            name="ik-pick-plane", position=(float(centre[0]), float(centre[1]), float(target[2]))))
        self.picker = p3.Picker(controlling=self.pick_plane, event="dblclick")
        self.viewer.renderer.controls = list(self.viewer.renderer.controls) + [self.picker]
        self.picker.observe(self._on_pick, names="point")

    def _build_controls(self, centre: np.ndarray, size: float, target: np.ndarray, method: str,
                        damping: float, show_iterations: bool) -> None:
        """Target sliders, the solver menu, the damping slider, the ghost toggle, the status."""
        low, high = centre - 1.1 * size, centre + 1.1 * size
        low[1] = min(low[1], 0.0)
        self.sliders = tuple(
            slider(f"target {axis}", float(np.clip(target[i], low[i], high[i])), float(low[i]),
                   float(high[i]), 0.01 * size, width="330px")
            for i, axis in enumerate("xyz"))
        for s, axis in zip(self.sliders, "xyz", strict=True):
            s.add_class(f"anima-ik-{axis}")
        self.method_menu = ipw.Dropdown(options=[(METHOD_COLOURS[m][0], m) for m in METHODS],
                                        value=check_choice("method", method, METHODS),
                                        description="solver", layout=ipw.Layout(width="330px"))
        self.method_menu.add_class("anima-ik-method")
        self.damping_slider = ipw.FloatLogSlider(value=check_positive("damping", damping), base=10,
                                                 min=-3, max=0.5, step=0.05, description="damping λ",
                                                 readout_format=".3f",
                                                 style={"description_width": "initial"},
                                                 layout=ipw.Layout(width="330px"))
        self.damping_slider.add_class("anima-ik-damping")
        self.iterations_toggle = ipw.Checkbox(value=bool(show_iterations),
                                              description="show iterations (ghost replay)",
                                              indent=False)
        self.iterations_toggle.add_class("anima-ik-iterations")
        self.status = ipw.HTML()
        self.status.add_class("anima-ik-status")

    def _build_plot(self) -> None:
        """The residual-per-iteration figure (log scale) with the tolerance line."""
        fig = StaticFigure(figsize=(3.9, 2.5), dpi=100)
        ax = fig.add_subplot()
        self._line, = ax.semilogy([0], [1], "o-", ms=3, lw=1.6)
        self._tol_line = ax.axhline(self.tol, color="0.4", ls="--", lw=1)
        ax.set_xlabel("iteration")
        ax.set_ylabel("residual")
        ax.grid(True, which="both", alpha=0.25)
        ax.set_title("residual per iteration", fontsize=9)
        self._ax = ax
        fig.tight_layout()
        self.plot = FigureImage(fig, "anima-ik-plot")

    # -- state ---------------------------------------------------------------------------------
    @property
    def method(self) -> str:
        return self.method_menu.value

    @property
    def target(self) -> np.ndarray:
        return np.array([s.value for s in self.sliders])

    @property
    def pose(self) -> np.ndarray:
        """The pose shown: the last successful solve's (``state[0]``)."""
        return self.state[0]

    @property
    def report(self) -> IKReport:
        """The report of the last successful solve (``state[1]``)."""
        return self.state[1]

    def goals(self) -> list[Goal]:
        """What :func:`sandbox.kinematics.ik.solve` is asked: the target, then the planted
        effectors."""
        return [Goal(self.effector, self.target, root=self.root), *self._planted_goals]

    def set_target(self, x: float | None = None, y: float | None = None,
                   z: float | None = None) -> None:
        """Move the target (sliders clamp to their ranges) and solve once."""
        self._moving_target = True
        try:
            for s, v in zip(self.sliders, (x, y, z), strict=True):
                if v is not None:
                    s.value = float(np.clip(v, s.min, s.max))
        finally:
            self._moving_target = False
        self.update()

    # -- the core call and the view ------------------------------------------------------------
    def compute(self) -> tuple[np.ndarray, IKReport]:
        """Solve from the start pose for the current target, solver and damping, recording
        every iteration for the replay: ``(pose, report)``. Warns (the message line shows
        it) when a goal stays out of reach."""
        pose, report = solve(self.skeleton, self.start, self.goals(), method=self.method,
                             max_iter=self.max_iter, tol=self.tol,
                             damping=float(self.damping_slider.value), record=True)
        if not all(report.reached):
            warnings.warn("target out of reach (or blocked by joint limits): the chain "
                          "stretches toward it and the solver reports it", stacklevel=2)
        return pose, report

    def show(self, state: tuple[np.ndarray, IKReport]) -> None:
        """Ship the replay of the iterations, draw the solved pose, the target, the residual
        plot and the status line."""
        pose, report = state
        tracks, duration = self._replay_tracks(report.poses)
        if self.player is None:
            self.player = ClipPlayer(self.viewer, tracks, duration=duration, loop=False,
                                     interpolation="step")
            self.player.widget.add_class("anima-ik-player")
        else:
            self.player.set_tracks(tracks, duration)
            self.player.seek(0.0)
        self.damping_slider.disabled = report.method != "dls"
        self.drawing.set_pose(pose)
        self.target_mesh.position = vector_tuple("target", self.target)
        pp = self.pick_plane.position
        self.pick_plane.position = (pp[0], pp[1], float(self.target[2]))
        self._draw_residuals(report)
        self.status.value = status_html(report)

    def update(self) -> None:
        """Solve and show (see :meth:`compute`); while :meth:`set_target` moves several
        sliders at once it waits, and solves once after the last."""
        if not self._moving_target:
            super().update()

    def _view(self) -> list[ipw.Widget]:
        if self.player is None:  # made by the first show, before the layout asks for it
            raise RuntimeError("the replay player is made by the first show")
        return [self.player.widget]

    def _replay_tracks(self, poses: np.ndarray) -> tuple[dict, float]:
        """Ghost tracks through the recorded poses (at most 60 of them), and their length."""
        if poses.shape[0] > 60:  # keep the clip short: every k-th iteration and the last
            keep = np.unique(np.r_[np.linspace(0, poses.shape[0] - 1, 60).round().astype(int)])
            poses = poses[keep]
        dt = 0.3 if poses.shape[0] <= 12 else 3.6 / poses.shape[0]
        t = dt * np.arange(poses.shape[0])
        P = joint_positions(self.skeleton, poses)
        return self.ghost.tracks(t, P), float(t[-1] + dt)

    def _draw_residuals(self, report: IKReport) -> None:
        label, colour = METHOD_COLOURS[report.method]
        residuals = report.residuals
        self._line.set_data(np.arange(residuals.size), np.maximum(residuals, 1e-12))
        self._line.set_color(colour)
        self._ax.set_xlim(-0.5, max(residuals.size - 0.5, 1.5))
        self._ax.set_ylim(min(residuals.min(), self.tol) * 0.3, residuals.max() * 3)
        self._ax.set_title(f"{label}: residual per iteration", fontsize=9)
        self.plot.refresh()

    def _on_pick(self, change: dict) -> None:
        point = change["new"]
        if point is None or len(point) != 3:
            return
        self.set_target(point[0], point[1], None)


def status_html(report: IKReport) -> str:
    """One line from an IK report: a green tick or an amber cross, then the core's summary."""
    if report.converged:
        head = (f"<b style='color:#2b8a3e'>✓ converged</b> in {report.iterations} "
                f"iteration{'s' if report.iterations != 1 else ''}")
    else:
        head = (f"<b style='color:#c92a2a'>✗ did not reach</b> the target "
                f"({report.reason}, {report.iterations} iterations)")
    return (f"<div class='anima-ik-status-line' style='font-size:12px;line-height:1.35'>{head}"
            f"<br><span style='color:#555'>{html.escape(report.summary())}</span></div>")


def show_ik(**options) -> IKLab:
    """One call: an :class:`IKLab` (see its parameters)."""
    return IKLab(**options)


# -- the matrix stack, step by step -----------------------------------------------------------

def _fmt_matrix(M: np.ndarray) -> str:
    rows = "".join("<tr>" + "".join(f"<td style='padding:0 5px;text-align:right'>{v:+.2f}</td>"
                                    for v in row + 0.0) + "</tr>" for row in M)
    return (f"<table style='font-family:monospace;font-size:11px;border-left:1px solid #888;"
            f"border-right:1px solid #888'>{rows}</table>")


def fk_trace_html(skeleton: Skeleton, pose: npt.ArrayLike, upto: int | None = None) -> str:
    """The push/pop trace of :func:`forward_kinematics` as an HTML table (steps 1..upto).

    Each row: step, action, joint, stack depth after the step, the names on the stack
    (bottom to top) and the origin of the current matrix.
    """
    _, steps = forward_kinematics(skeleton, pose, trace=True)
    upto = len(steps) if upto is None else int(np.clip(upto, 0, len(steps)))
    stack: list[str] = []
    rows = []
    for k, st in enumerate(steps[:upto], start=1):
        if st.action == "push":
            stack.append(st.joint)
        else:
            stack.pop()
        colour = BRIGHT_BLUE if st.action == "push" else CRIMSON
        p = st.matrix[:3, 3] + 0.0
        rows.append(f"<tr><td>{k}</td><td style='color:{colour}'>{st.action}</td><td>{st.joint}</td>"
                    f"<td>{st.depth}</td><td style='text-align:left'>{' · '.join(stack) or '(identity)'}</td>"
                    f"<td style='font-family:monospace'>({p[0]:+.2f}, {p[1]:+.2f}, {p[2]:+.2f})</td></tr>")
    head = ("<tr><th>#</th><th>action</th><th>joint</th><th>depth</th><th>joints on the stack</th>"
            "<th>current origin</th></tr>")
    return (f"<table class='anima-fk-table' style='font-size:11px;border-collapse:collapse'>"
            f"{head}{''.join(rows)}</table>")


class FKStackView(Lab):
    """Step through forward kinematics: the stack, the current matrix and the figure so far.

    A step slider walks the trace of ``forward_kinematics(skeleton, pose, trace=True)``; the
    3D view shows the joints whose world transform is known after that step (blue), the joint
    just visited (red for push, grey for pop), and the readout beside it shows the stack and
    the current matrix. A :class:`~widgets.base.lab.Lab`: the trace is computed once, and a
    change of the slider computes the stack after that step and shows it.

    Attributes
    ----------
    steps : list of FKStep
    slider : ipywidgets.IntSlider
    readout : ipywidgets.HTML
    viewer : Viewer3D
    drawing : SkeletonDrawing
    state : dict
        What is shown: ``"step"`` (int), ``"stack"`` (joint names, bottom first),
        ``"seen"`` (joints visited) and ``"current"`` (the FKStep just taken, or None).

    Taught in: chapters/06_skeletons_ik.ipynb
    """

    def __init__(self, skeleton: Skeleton | None = None, pose: npt.ArrayLike | None = None,
                 step: int = 5, width: int = 380, height: int = 380) -> None:
        super().__init__()
        self.skeleton = humanoid() if skeleton is None else skeleton
        sk = self.skeleton
        self.pose = sk.rest_pose() if pose is None else sk.check_pose(pose)
        self.world, self.steps = forward_kinematics(sk, self.pose, trace=True)
        centre, size = _frame(sk, self.pose)
        self.viewer = Viewer3D(width=width, height=height, target=centre,
                               camera_position=centre + size * np.array([0.55, 0.25, 1.5]),
                               grid_size=max(2.0, round(2 * size)), axes_size=0.2 * size)
        self.drawing = SkeletonDrawing(self.viewer, sk, "fk", joint_radius=0.022 * size,
                                       bone_radius=0.01 * size, colour=SILVER_GRAY)
        self.drawing.set_positions(self.world[:, :3, 3])
        self._materials = []
        for mesh in self.drawing.joints:  # one material per joint, to colour them one by one
            mesh.material = p3.MeshStandardMaterial(color=LIGHT_GRAY, roughness=0.5)
            self._materials.append(mesh.material)
        self.slider = slider("step", int(np.clip(step, 0, len(self.steps))), 0,
                             len(self.steps), 1, width="360px", label_width="",
                             css_class="anima-fk-step")
        self.readout = ipw.HTML()
        self.readout.add_class("anima-fk-readout")
        self._start([ipw.HBox([self.viewer.widget, self.readout])], [self.slider],
                    css_class="anima-fk")

    def stack_after(self, k: int) -> tuple[list[str], set[str]]:
        """Names on the stack (bottom first) and joints visited after ``k`` steps."""
        stack, seen = [], set()
        for st in self.steps[:k]:
            if st.action == "push":
                stack.append(st.joint)
                seen.add(st.joint)
            else:
                stack.pop()
        return stack, seen

    def compute(self) -> dict:
        """The stack, the visited joints and the step just taken, after the slider's step."""
        k = int(self.slider.value)
        stack, seen = self.stack_after(k)
        return {"step": k, "stack": stack, "seen": seen,
                "current": self.steps[k - 1] if k else None}

    def show(self, state: dict) -> None:
        """Colour the joints and write the step, the stack and the current matrix."""
        k, stack, seen, current = state["step"], state["stack"], state["seen"], state["current"]
        for name, material in zip(self.skeleton.names, self._materials, strict=True):
            if current is not None and name == current.joint:
                material.color = RED if current.action == "push" else GRAY
            else:
                material.color = BRIGHT_BLUE if name in seen else LIGHT_GRAY
        if current is None:
            what = "start: the current matrix is the identity, the stack is empty"
            M = np.eye(4)
        elif current.action == "push":
            what = (f"push, then multiply by L({current.joint}): the current matrix is the world "
                    f"transform of <b>{current.joint}</b>")
            M = current.matrix
        else:
            what = (f"pop after <b>{current.joint}</b>'s subtree: the parent's matrix is back, "
                    f"ready for the next branch")
            M = current.matrix
        names = "".join(f"<div style='border:1px solid #868e96;padding:1px 6px;margin:1px 0;"
                        f"background:#e7f5ff'>{n}</div>" for n in reversed(stack)) or "<i>empty</i>"
        self.readout.value = (
            f"<div style='font-size:12px'>step {k} of {len(self.steps)}: {what}</div>"
            f"<div style='display:flex;gap:14px;margin-top:6px'><div><b>stack</b> (top first, "
            f"{len(stack)})<div style='font-size:11px'>{names}</div></div>"
            f"<div><b>current matrix</b>{_fmt_matrix(M)}</div></div>")


# -- static figures ------------------------------------------------------------------------------

def solver_comparison(skeleton: Skeleton, start: npt.ArrayLike, goals, methods=METHODS,
                      **options) -> dict[str, tuple[np.ndarray, IKReport]]:
    """``{method: (pose, report)}`` of :func:`sandbox.kinematics.ik.solve` for each method, same start."""
    return {m: solve(skeleton, start, goals, method=m, **options) for m in methods}


def residuals_figure(results: Mapping[str, tuple[np.ndarray, IKReport]], tol: float | None = None,
                     title: str = "Residual per iteration", figsize=(6.4, 3.2)) -> StaticFigure:
    """Residual histories (log scale) of several solves, one line per method."""
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax = fig.add_subplot()
    for m, (_, r) in results.items():
        label, colour = METHOD_COLOURS.get(r.method, (m, "0.3"))
        word = "converged" if r.converged else r.reason
        ax.semilogy(np.arange(r.residuals.size), np.maximum(r.residuals, 1e-14), "o-", ms=2.5,
                    lw=1.6, color=colour, label=f"{label}: {word}, {r.iterations} it.")
    if tol is not None:
        ax.axhline(tol, color="0.4", ls="--", lw=1, label="tolerance")
    ax.set_xlabel("iteration")
    ax.set_ylabel("largest goal error")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _planar(ax, P, colour, lw=3.0, alpha=1.0, label=None, ls="-"):
    ax.plot(P[:, 0], P[:, 1], ls, color=colour, lw=lw, alpha=alpha, label=label,
            solid_capstyle="round")
    ax.plot(P[:, 0], P[:, 1], "o", color=colour, ms=4.5, alpha=alpha)


def elbow_solutions_figure(target: npt.ArrayLike = (1.2, 0.9), l1: float = 1.0, l2: float = 1.0,
                           n_starts: int = 6, seed: int = 0, figsize=(8.6, 3.6)) -> StaticFigure:
    """Left: the two elbow solutions of a planar two-link arm (law of cosines, the core's
    :func:`two_link_ik`) and where damped least squares lands from an elbow-up and an
    elbow-down start. Right: a three-link arm solved from ``n_starts`` seeded random starts:
    every final pose touches the target, and no two agree (a continuum of solutions)."""
    target = as_finite_array("target", target, ndim=1, last_axis=2)
    sol = two_link_ik(target, l1, l2)
    arm2 = planar_chain(2, [l1, l2])
    goal = {"tip": [target[0], target[1], 0.0]}
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax1, ax2 = fig.subplots(1, 2)
    for k, (colour, name) in enumerate(((BRIGHT_BLUE, "elbow solution 1 (θ2 ≥ 0)"),
                                        (ORANGE, "elbow solution 2 (θ2 ≤ 0)"))):
        _planar(ax1, joint_positions(arm2, sol.angles[k]), colour, label=name, alpha=0.9)
    for start in ([0.2, 0.8], [1.2, -0.8]):  # an elbow-up and an elbow-down start
        pose, _ = solve(arm2, start, goal, method="dls", tol=1e-8)
        _planar(ax1, joint_positions(arm2, pose), "black", lw=1.0, ls="--")
    ax1.plot([], [], "k--", lw=1, label="DLS from two starts")
    rng = np.random.default_rng(seed)
    arm3 = planar_chain(3, [0.8, 0.7, 0.5])
    for i in range(int(n_starts)):
        start = rng.uniform(-1.5, 1.5, 3)
        pose, report = solve(arm3, start, goal, method="dls", tol=1e-8, max_iter=500)
        _planar(ax2, joint_positions(arm3, pose), f"C{i}", lw=2.2, alpha=0.85)
    for ax, title in ((ax1, "Two links: two solutions"), (ax2, "Three links: a continuum")):
        ax.plot(*target, "*", color=TARGET_COLOUR, ms=14, zorder=5, label="target")
        ax.plot(0, 0, "ks", ms=6)
        ax.set_aspect("equal")
        ax.set_xlim(-0.7, 1.9)
        ax.set_ylim(-0.6, 1.6)
        ax.grid(True, alpha=0.25)
        ax.set_title(title, fontsize=10)
    ax1.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig


def skeleton_figure(skeleton: Skeleton, poses: Mapping[str, npt.ArrayLike] | npt.ArrayLike,
                    skeletons: Mapping[str, Skeleton] | None = None, title: str = "",
                    figsize=(6.0, 4.2)) -> StaticFigure:
    """Front view (x right, y up) of one or several poses side by side, bones as lines.

    ``poses`` is ``{label: pose}`` (or one pose); ``skeletons`` optionally gives a different
    skeleton per label (stretched links, say). Positions come from the core's FK.
    """
    if not isinstance(poses, Mapping):
        poses = {"": poses}
    skeletons = dict(skeletons or {})
    fig = StaticFigure(figsize=figsize, dpi=100)
    axes = np.atleast_1d(fig.subplots(1, len(poses), sharey=True))
    drawn = [joint_positions(skeletons.get(label, skeleton), pose) for label, pose in poses.items()]
    every = np.concatenate(drawn)
    pad = 0.05 * np.ptp(every[:, :2], axis=0).max()
    for ax, label, P in zip(axes, poses, drawn, strict=True):
        sk = skeletons.get(label, skeleton)
        for a, b in sk.bones:
            ax.plot(P[[a, b], 0], P[[a, b], 1], color=_BONE_COLOUR, lw=3, solid_capstyle="round")
        ax.plot(P[:, 0], P[:, 1], "o", color=_CHAIN_COLOUR, ms=4)
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xlim(every[:, 0].min() - pad, every[:, 0].max() + pad)
        ax.set_ylim(min(every[:, 1].min(), 0.0) - pad, every[:, 1].max() + pad)
        ax.set_aspect("equal")
        ax.set_title(label, fontsize=9)
        ax.grid(True, alpha=0.2)
        ax.set_xlabel("x (m)")
    axes[0].set_ylabel("y (m)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
