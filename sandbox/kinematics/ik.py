"""Inverse kinematics: joint parameters that put end effectors where the animator wants them.

Given goals for one or several effectors (a position, optionally an orientation, each on its
own chain from a chosen root joint), IK looks for a pose θ with F(θ) = goal. The chapter's
loop (§17.4, its IK diagram) linearises FK around the current pose, δx ≈ J δθ, solves for
δθ, updates θ ← θ + δθ, re-runs FK and *recomputes* the Jacobian, until the residual is
small. :func:`solve` implements that loop with three ways of solving the (usually
under-determined) linear system, and Cyclic Coordinate Descent for contrast:

- ``"transpose"``: δθ = α Jᵀ e, step α = ⟨e, JJᵀe⟩ / |JJᵀe|² (cheap; slow near the end);
- ``"pinv"``: δθ = J⁺ e, the least-norm solution (fast, but steps blow up near singular poses);
- ``"dls"``: damped least squares δθ = Jᵀ (JJᵀ + λ² I)⁻¹ e (smooth through singular poses);
- ``"ccd"``: turn one joint parameter at a time, from the effector back to the root, by the
  angle that best aligns the effector with its goal (no Jacobian).

Every Jacobian step is halved until it lowers the squared error (a backtracking line search):
the linearisation only holds near the current pose, and without this check pinv and small
damping overshoot and oscillate on far targets. CCD lowers the error by construction.

Joint limits are respected by every method: a parameter at a limit that the step would push
further out is frozen for that step and the system re-solved without it; every update is
then projected onto the limits. Goals that cannot be reached (too far, blocked by limits, a
local minimum) are *reported*, not raised: the solver stops when the residual no longer
falls.

A straight arm whose target lies along its line is singular in a special way: the error is
orthogonal to every joint's motion, Jᵀe = 0, and every method's step is zero. When a solve
stops there and the pose is a saddle of the error rather than its minimum (the target is
within reach, in front of or behind the base), the solver bends the chain out of it along
the direction of most negative curvature of |e|² (deterministically, at most 0.1 rad per
parameter) and carries on; ``report.singular_escapes`` and the summary say so. Animation
packages avoid the case with a slightly bent "preferred angle" for each limb.

:func:`two_link_ik` is the closed-form answer for a planar two-link arm (law of cosines),
with both elbow solutions: the independent check of the iterative solvers.

Conventions: positions in the skeleton's units (metres for the demo figures), orientation
goals as world-frame quaternions [s, x, y, z], orientation errors as rotation vectors
(radians), angles in radians.

Taught in: chapters/06_skeletons_ik.ipynb
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_flag, check_int, check_positive, preview
from ..rotations.conversions import matrix_from_axis_angle, matrix_from_quat, rotvec_from_matrix
from ..rotations.quaternion import check_quat
from . import skeleton as _skeleton
from .forward import dof_axes, forward_kinematics_vectorized
from .skeleton import Skeleton, check_skeleton

__all__ = [
    "MAX_ITER",
    "MAX_WEIGHT",
    "METHODS",
    "Goal",
    "IKReport",
    "TwoLinkSolution",
    "solve",
    "two_link_ik",
]

METHODS = ("transpose", "pinv", "dls", "ccd")
MAX_ITER = 100_000
"""Largest ``max_iter`` accepted; raise it (``sandbox.kinematics.ik.MAX_ITER = ...``) on purpose."""
_PATIENCE = 10  # iterations over which the residual must fall ...
_PROGRESS = 1e-6  # ... by at least this fraction, or the solve counts as stalled
_SINGULAR = 1e-10  # relative size below which a singular value of J counts as zero (pinv)
_AT_LIMIT = 1e-12  # a parameter this close to a limit is "at" it
_HALVINGS = 12  # largest number of step halvings before a step counts as no progress
_DAMPING_FLOOR = 1e-10  # λ² below this fraction of max J² is lost in JJᵀ + λ²I: use the SVD
_ESCAPES = 3  # most bends out of a singular pose in one solve
_BEND = 0.1  # largest parameter change of such a bend (radians)
_FLAT = 1e-9  # gradient |Jᵀe| below this fraction of |J| |e| counts as zero
MAX_WEIGHT = 1e50
"""Largest goal weight accepted: weighted errors are squared, and must stay finite."""


@dataclass(frozen=True)
class Goal:
    """Where one end effector should be: a position, an orientation, or both.

    Parameters
    ----------
    effector : str
        Name of the joint whose origin (and frame) is the end effector.
    position : array-like, shape (3,), optional
        World position of the target.
    orientation : array-like, shape (4,), optional
        World orientation of the target frame, a quaternion [s, x, y, z] (normalised).
    root : str, optional
        First joint of this goal's chain (its parameters move; its parent stays put).
        Default: the skeleton's root. Goals whose chains share no joint are solved
        independently (the stacked system is block diagonal); shared joints compromise.
    weight : float
        Relative importance of this goal in the stacked least-squares system, in
        (0, :data:`MAX_WEIGHT`].
    """

    effector: str
    position: Any = None
    orientation: Any = None
    root: str | None = None
    weight: float = 1.0


@dataclass(frozen=True)
class IKReport:
    """What a solve did.

    Attributes
    ----------
    method : str
    converged : bool
        Every goal within ``tol``.
    reason : str
        "converged", "stalled" (the residual stopped falling: unreachable, blocked by
        limits or a local minimum) or "max_iter".
    iterations : int
        Updates made (CCD: sweeps over the chain).
    residuals : ndarray, shape (iterations + 1,)
        Largest goal error before each update and after the last one: position error in
        skeleton units or orientation error in radians, whichever is larger.
    goal_residuals : ndarray, shape (n_goals,)
        Final error of each goal.
    reached : tuple of bool
        Per goal, whether its final error is within ``tol``.
    effectors : tuple of str
    reach : ndarray, shape (n_goals,)
        Length of each goal's chain (sum of its link lengths).
    target_distance : ndarray, shape (n_goals,)
        Distance from the chain's root joint to the target position (0 for a goal with no
        position). A distance above ``reach`` can never be reached.
    step_sizes : ndarray, shape (iterations,)
        Largest |δθ| each method asked for before clipping to ``max_step`` (radians): pinv's
        steps blow up near singular poses, damped least squares' do not.
    at_limit : tuple of str
        Parameters at one of their limits in the final pose.
    poses : ndarray, shape (iterations + 1, n_dof), or None
        The start pose and the pose after every update, with ``record=True``.
    singular_escapes : tuple of int
        Iterations at which the solver stood at a singular pose whose error no joint can
        reduce to first order (a straight arm with the target along its line) and bent the
        chain out of it (see :func:`solve`); empty when that never happened.
    """

    method: str
    converged: bool
    reason: str
    iterations: int
    residuals: np.ndarray
    goal_residuals: np.ndarray
    reached: tuple[bool, ...]
    effectors: tuple[str, ...]
    reach: np.ndarray
    target_distance: np.ndarray
    step_sizes: np.ndarray
    at_limit: tuple[str, ...]
    poses: np.ndarray | None = None
    singular_escapes: tuple[int, ...] = ()

    def summary(self) -> str:
        """One line for a notebook or a widget, e.g. "dls: converged in 7 iterations ..."."""
        words = {
            "converged": "converged",
            "stalled": "stopped making progress",
            "max_iter": "stopped at max_iter",
        }[self.reason]
        head = (
            f"{self.method}: {words} after {self.iterations} "
            f"iteration{'s' if self.iterations != 1 else ''}, residual {self.residuals[-1]:.2g}"
        )
        if self.singular_escapes:
            times = len(self.singular_escapes)
            head += (
                f"; bent out of a singular pose {'once' if times == 1 else f'{times} times'}"
                f" (iteration {', '.join(map(str, self.singular_escapes))})"
            )
        missed = [
            f"{name} (target {d:.3g} from its root, reach {r:.3g})"
            for name, ok, d, r in zip(
                self.effectors, self.reached, self.target_distance, self.reach, strict=True
            )
            if not ok
        ]
        return head + ("; not reached: " + ", ".join(missed) if missed else "")


class _Goal(NamedTuple):
    name: str
    effector: int
    root: int
    mask: np.ndarray  # (n_active,) 1.0 where the parameter is on this goal's chain
    position: np.ndarray | None
    rotation: np.ndarray | None  # target rotation matrix (3, 3)
    weight: float
    reach: float


class TwoLinkSolution(NamedTuple):
    """Both elbow solutions of a planar two-link arm.

    ``angles[..., 0, :]`` is (θ1, θ2) with θ2 >= 0 (the elbow turned counter-clockwise),
    ``angles[..., 1, :]`` the mirror solution with θ2 <= 0. ``reachable`` is False where the
    target lies outside the annulus |l1 - l2| <= d <= l1 + l2; the angles then point the arm
    straight at the target (stretched, or folded when too close).
    """

    angles: np.ndarray
    reachable: np.ndarray


def two_link_ik(target: npt.ArrayLike, l1: float, l2: float) -> TwoLinkSolution:
    """Closed-form IK of a planar two-link arm by the law of cosines.

    The tip of links l1, l2 at angles θ1, θ1 + θ2 (about z, from +x) is at distance d from
    the base, with d² = l1² + l2² + 2 l1 l2 cos θ2. Hence

    .. math::

        \\cos\\theta_2 = \\frac{d^2 - l_1^2 - l_2^2}{2 l_1 l_2}, \\qquad
        \\theta_1 = \\operatorname{atan2}(y, x)
            - \\operatorname{atan2}(l_2 \\sin\\theta_2,\\; l_1 + l_2 \\cos\\theta_2)

    with θ2 = ±arccos(...): the two "flipped" elbows of the chapter's figure.

    Parameters
    ----------
    target : array-like, shape (..., 2)
        Target (x, y) in the arm's plane, relative to its base.
    l1, l2 : float
        Positive link lengths.

    Returns
    -------
    TwoLinkSolution
        ``angles`` shape (..., 2, 2), ``reachable`` shape (...).

    Raises
    ------
    ValueError
        Non-positive lengths, a wrong shape, NaN or infinity. Huge and tiny values are
        fine: the lengths are divided by the largest one before squaring.

    Examples
    --------
    >>> sol = two_link_ik([1.0, 1.0], 1.0, 1.0)
    >>> np.round(np.degrees(sol.angles), 9) + 0.0, bool(sol.reachable)
    (array([[  0.,  90.],
           [ 90., -90.]]), True)

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    t = as_finite_array("target", target, last_axis=2)
    l1 = check_positive("l1", l1)
    l2 = check_positive("l2", l2)
    # The law of cosines is scale-free: divide every length by the largest one first, so
    # that squaring neither overflows (huge targets) nor underflows (tiny arms).
    scale = np.maximum(np.maximum(np.abs(t).max(axis=-1), l1), l2)
    x, y = t[..., 0] / scale, t[..., 1] / scale
    a, b = l1 / scale, l2 / scale
    top = (x * x + y * y) - a * a - b * b
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        c2 = top / (2 * a * b)  # a link negligible against the other: ±inf, out of reach
    c2 = np.where(top == 0, 0.0, c2)  # d² = l1² + l2² exactly: a right angle at the elbow
    reachable = np.abs(c2) <= 1 + 1e-12
    theta2 = np.arccos(np.clip(c2, -1.0, 1.0))
    out = np.empty(t.shape[:-1] + (2, 2))
    for k, sign in enumerate((1.0, -1.0)):
        t2 = sign * theta2
        out[..., k, 0] = np.arctan2(y, x) - np.arctan2(b * np.sin(t2), a + b * np.cos(t2))
        out[..., k, 1] = t2
    out[..., 0] = (out[..., 0] + np.pi) % (2 * np.pi) - np.pi
    return TwoLinkSolution(out, reachable)


def _as_goals(goals: Any) -> list[Goal]:
    if isinstance(goals, Goal):
        return [goals]
    if isinstance(goals, Mapping):
        out = []
        for name, g in goals.items():
            if isinstance(g, Goal):
                out.append(g)
            elif isinstance(name, str):
                out.append(Goal(name, position=g))
            else:
                raise ValueError(
                    f"`goals` as a mapping must have effector names as keys; got {name!r}"
                )
        return out
    if isinstance(goals, Sequence) and not isinstance(goals, str):
        items = list(goals)
        for i, g in enumerate(items):
            if not isinstance(g, Goal):
                raise ValueError(f"`goals[{i}]` must be a Goal; got {type(g).__name__}")
        return items
    raise ValueError(
        "`goals` must be a Goal, a list of Goals or a mapping {effector: position}; "
        f"got {type(goals).__name__}"
    )


def _prepare(skeleton: Skeleton, goals: list[Goal]) -> tuple[list[_Goal], np.ndarray]:
    """The checked goals and the parameters they move (every chain's, sorted)."""
    if not goals:
        raise ValueError("`goals` must hold at least one goal; got none")
    chains = []
    for i, g in enumerate(goals):
        if g.position is None and g.orientation is None:
            raise ValueError(
                f"`goals[{i}]` for {g.effector!r} must set a position, an orientation "
                "or both; got neither"
            )
        cols = skeleton.chain_dofs(g.effector, g.root, (f"goals[{i}].effector", f"goals[{i}].root"))
        if cols.size == 0:
            raise ValueError(
                f"`goals[{i}]`: the chain from {g.root or skeleton.names[skeleton.root]!r} "
                f"to {g.effector!r} has no joint parameters to move"
            )
        chains.append(cols)
    active = np.unique(np.concatenate(chains))
    out = [
        _check_goal(skeleton, i, g, np.isin(active, cols).astype(float))
        for i, (g, cols) in enumerate(zip(goals, chains, strict=True))
    ]
    return out, active


def _check_goal(skeleton: Skeleton, i: int, g: Goal, mask: np.ndarray) -> _Goal:
    """Goal ``i`` with its target checked: position, rotation matrix, weight, reach."""
    position = None
    if g.position is not None:
        position = as_finite_array(f"goals[{i}].position", g.position, ndim=1, last_axis=3)
        if np.abs(position).max() > _skeleton.MAX_OFFSET:
            raise ValueError(
                f"`goals[{i}].position` must have coordinates of at most "
                f"{_skeleton.MAX_OFFSET:g} in size (sandbox.kinematics.skeleton.MAX_OFFSET: "
                f"squared distances must stay finite); got {preview(position)}"
            )
    rotation = None
    if g.orientation is not None:
        name = f"goals[{i}].orientation"
        q = _scaled_quat(as_finite_array(name, g.orientation, ndim=1, last_axis=4))
        rotation = matrix_from_quat(check_quat(name, q, normalize=True).reshape(4))
    weight = check_positive(f"goals[{i}].weight", g.weight)
    if weight > MAX_WEIGHT:
        raise ValueError(
            f"`goals[{i}].weight` must be at most {MAX_WEIGHT:g} (weights are "
            f"relative; weighted errors are squared); got {weight:g}"
        )
    joints = skeleton.chain(g.effector, g.root, (f"goals[{i}].effector", f"goals[{i}].root"))
    reach = float(skeleton.link_lengths[joints[1:]].sum())
    name = skeleton.names[joints[-1]]
    return _Goal(name, int(joints[-1]), int(joints[0]), mask, position, rotation, weight, reach)


def _scaled_quat(q: np.ndarray) -> np.ndarray:
    """q divided by its largest entry, so |q|² can neither overflow nor underflow.

    Entries below the smallest normal float carry too few digits to give a direction; such
    a quaternion is returned as zero, which the normalising check then refuses.
    """
    big = float(np.abs(q).max())
    return q / big if big >= np.finfo(float).tiny else np.zeros_like(q)


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross products of rows, a (n, 3) x b (n, 3), returned transposed as (3, n).

    Written out by components: np.cross costs several times more for these small arrays.
    """
    a0, a1, a2 = a.T
    b0, b1, b2 = b.T
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def _evaluate(goals: list[_Goal], Rw: np.ndarray, pw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Stacked weighted error e (m,) and each goal's error max(distance, angle) (n_goals,)."""
    rows, err = [], np.zeros(len(goals))
    for i, g in enumerate(goals):
        if g.position is not None:
            ep = g.position - pw[g.effector]
            rows.append(g.weight * ep)
            err[i] = np.sqrt(ep @ ep)
        if g.rotation is not None:
            eo = rotvec_from_matrix(g.rotation @ Rw[g.effector].T)
            rows.append(g.weight * eo)
            err[i] = max(err[i], float(np.sqrt(eo @ eo)))
    return np.concatenate(rows), err


def _jacobian_rows(
    goals: list[_Goal], pw: np.ndarray, axes: np.ndarray, pivots: np.ndarray
) -> np.ndarray:
    """Stacked weighted Jacobian (m, n_active), rows in the order of :func:`_evaluate`."""
    rows = []
    for g in goals:
        if g.position is not None:
            rows.append(g.weight * _cross_rows(axes, pw[g.effector] - pivots) * g.mask)
        if g.rotation is not None:
            rows.append(g.weight * axes.T * g.mask)
    return np.vstack(rows)


def _linear_step(method: str, J: np.ndarray, e: np.ndarray, damping: float) -> np.ndarray:
    if method == "transpose":
        g = J.T @ e
        Jg = J @ g
        denom = Jg @ Jg
        return g * (e @ Jg / denom) if denom > 1e-300 else np.zeros(J.shape[1])
    if method == "pinv":
        U, s, Vt = np.linalg.svd(J, full_matrices=False)
        keep = s > _SINGULAR * (s[0] if s.size else 0.0)
        inv = np.where(keep, 1.0 / np.where(keep, s, 1.0), 0.0)
        return Vt.T @ (inv * (U.T @ e))
    m, n = J.shape
    lam2 = damping * damping  # a Python float: inf when damping > 1e154, never a warning
    biggest = float(np.abs(J).max(initial=0.0))
    if np.isfinite(lam2) and lam2 > _DAMPING_FLOOR * biggest * biggest:
        # solve the smaller of the two equivalent normal systems; λ²I keeps it invertible
        if m <= n:
            return J.T @ np.linalg.solve(J @ J.T + lam2 * np.eye(m), e)
        return np.linalg.solve(J.T @ J + lam2 * np.eye(n), J.T @ e)
    # λ² lost against JJᵀ (or overflowed): the same step from the SVD, σ / (σ² + λ²) per
    # direction, exact for any λ; directions with σ ≈ 0 get no step, as in pinv
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    keep = s > _SINGULAR * (s[0] if s.size else 0.0)
    gain = np.where(keep, s / np.where(keep, s * s + lam2, 1.0), 0.0)
    return Vt.T @ (gain * (U.T @ e))


@dataclass(frozen=True)
class _Problem:
    """What one solve works on: the checked goals, the parameters they move (``active``),
    those parameters' limits and joints, and the method's settings."""

    skeleton: Skeleton
    goals: list[_Goal]
    active: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    pivots: np.ndarray  # the joint each active parameter turns
    method: str
    damping: float
    max_step: float


class _State(NamedTuple):
    """A pose with its forward kinematics, stacked weighted error and per-goal errors."""

    theta: np.ndarray
    world: np.ndarray  # (n, 4, 4), from sandbox.kinematics.forward
    e: np.ndarray
    err: np.ndarray


class _History(NamedTuple):
    reason: str
    residuals: list[float]
    steps: list[float]
    poses: list[np.ndarray] | None
    escapes: list[int]


def _state(problem: _Problem, theta: np.ndarray) -> _State:
    """Run the chapter's FK at ``theta`` and measure every goal's error there."""
    world = forward_kinematics_vectorized(problem.skeleton, theta, checked=True)
    e, err = _evaluate(problem.goals, world[:, :3, :3], world[:, :3, 3])
    return _State(theta, world, e, err)


def _active_axes(problem: _Problem, state: _State) -> np.ndarray:
    """World axes (n_active, 3) of the parameters the goals move, at ``state``."""
    return dof_axes(problem.skeleton, state.theta, state.world, checked=True)[problem.active]


def _ccd_plan(problem: _Problem) -> tuple[np.ndarray, list[list[int]]]:
    """CCD's visiting order of the active parameters (deepest joint first; z, y, x within a
    ball joint) and, per parameter, the goals whose chains it is on."""
    skeleton, active = problem.skeleton, problem.active
    order = np.lexsort((-active, -skeleton.depth[problem.pivots]))
    users = [[i for i, g in enumerate(problem.goals) if g.mask[k]] for k in range(active.size)]
    return order, users


def _ccd_objective(
    goals: list[_Goal], users: list[int], a: np.ndarray, p: np.ndarray, x: list, Re: list
) -> tuple[float, float]:
    """(A, B) with A cos δ + B sin δ the weighted alignment, up to a constant, of the goals
    after turning by δ about the axis ``a`` through ``p``."""
    A = B = 0.0
    for i in users:
        g = goals[i]
        if g.position is not None:
            u, v = x[i] - p, g.position - p
            A += g.weight * (u @ v - (a @ u) * (a @ v))
            B += g.weight * (v @ _cross_rows(a[None], u[None])[:, 0])
        if g.rotation is not None:
            U, V = Re[i], g.rotation  # columns: the frames' axes
            A += g.weight * (np.sum(U * V) - (a @ U) @ (a @ V))
            B += g.weight * np.sum(V * _cross_rows(np.broadcast_to(a, (3, 3)), U.T))
    return A, B


def _ccd_turn(A: float, B: float, th: float, lo: float, hi: float) -> float:
    """The new angle: the turn maximising A cos δ + B sin δ, kept within [lo, hi]."""
    best = np.arctan2(B, A)  # maximises A cos δ + B sin δ: the best single turn
    inside = [d for d in (best, best - 2 * np.pi, best + 2 * np.pi) if lo <= th + d <= hi]
    if inside:
        delta = min(inside, key=abs)
    else:  # the objective is unimodal on the circle: the better bound is the answer
        bounds = [b - th for b in (lo, hi) if np.isfinite(b)]
        delta = max(bounds, key=lambda d: A * np.cos(d) + B * np.sin(d))
    return float(np.clip(th + delta, lo, hi))


def _ccd_sweep(
    problem: _Problem, state: _State, plan: tuple[np.ndarray, list[list[int]]]
) -> tuple[np.ndarray, float]:
    """One CCD sweep from ``state``: the new pose and the largest |change| made.

    Parameters are visited deepest first, so the pivots and axes still to be visited do not
    move; the effectors they carry are turned along incrementally (one FK per sweep).
    """
    skeleton, goals, active = problem.skeleton, problem.goals, problem.active
    theta = state.theta.copy()
    Rw, pw = state.world[:, :3, :3], state.world[:, :3, 3]
    axes = _active_axes(problem, state)
    x = [pw[g.effector].copy() for g in goals]
    Re = [Rw[g.effector].copy() for g in goals]
    largest = 0.0
    order, users = plan
    for k in order:
        dof = active[k]
        a, p = axes[k], pw[skeleton.dof_joint[dof]]
        A, B = _ccd_objective(goals, users[k], a, p, x, Re)
        if A == 0.0 and B == 0.0:
            continue
        th = theta[dof]
        new = _ccd_turn(A, B, th, skeleton.lower[dof], skeleton.upper[dof])
        delta = new - th
        if delta == 0.0:
            continue
        theta[dof] = new
        largest = max(largest, abs(delta))
        R = matrix_from_axis_angle(a, delta)
        for i in users[k]:
            x[i] = p + R @ (x[i] - p)
            Re[i] = R @ Re[i]
    return theta, largest


def solve(
    skeleton: Skeleton,
    pose: npt.ArrayLike,
    goals: Goal | Sequence[Goal] | Mapping[str, Any],
    method: str = "dls",
    max_iter: int = 200,
    tol: float = 1e-4,
    damping: float = 0.1,
    max_step: float = 0.5,
    record: bool = False,
) -> tuple[np.ndarray, IKReport]:
    """Solve inverse kinematics from a start pose; return the new pose and a report.

    Each iteration runs FK, stacks every goal's error e = goal - current (position
    difference; rotation vector of R_goal R_currentᵀ for orientation) and Jacobian J (rows
    of :func:`sandbox.kinematics.forward.jacobian`, columns of all chains' parameters), and updates

    .. math::

        \\delta\\theta = \\alpha J^T e \\;(\\text{transpose}), \\quad
        J^+ e \\;(\\text{pinv}), \\quad
        J^T (J J^T + \\lambda^2 I)^{-1} e \\;(\\text{dls})

    scaled down if its largest entry exceeds ``max_step``, with parameters pushed past a
    limit frozen and the rest projected onto the limits, then halved (up to 12 times) until
    the squared error |e|² falls. ``"ccd"`` instead sweeps the parameters from the effectors
    to the roots, each turned by the angle that best aligns the effectors (and their frames)
    with the goals, within its limits. The solve stops when every goal is within ``tol``
    ("converged"), when no step lowers the error or the residual fell by less than a
    millionth over 10 iterations ("stalled"), or after ``max_iter`` updates. Before
    stalling at a singular pose whose error no joint can reduce to first order (Jᵀe = 0),
    the solver checks the second-order term: if the pose is a saddle of |e|², it bends the
    chain along the Hessian's most negative eigenvector (at most 0.1 rad, halved until the
    error falls; at most 3 times per solve) and goes on; ``report.singular_escapes`` lists
    the iterations where that happened.

    Parameters
    ----------
    skeleton : Skeleton
    pose : array-like, shape (n_dof,)
        Start pose (radians), first projected onto the limits; not modified.
    goals : Goal, sequence of Goal, or mapping {effector: position (3,)}
        What to reach; see :class:`Goal`.
    method : {"dls", "pinv", "transpose", "ccd"}
    max_iter : int
        Largest number of updates (CCD: sweeps), at most :data:`MAX_ITER`.
    tol : float
        Success when every goal's error (distance, and angle in radians) is at most ``tol``.
    damping : float
        λ of damped least squares (skeleton units); larger is smoother and slower. Steps
        along a direction with singular value σ are scaled by σ / (σ² + λ²), at most 1 / (2λ).
        Any positive value works: when λ² is lost against JJᵀ (below 1e-10 of its largest
        squared entry, or underflowing to 0) the step is taken from the SVD of J, which
        then behaves as the pseudo-inverse; a λ whose square overflows gives no step.
    max_step : float
        Largest change of one parameter per update (radians), for the Jacobian methods.
    record : bool
        Keep the pose after every update in ``report.poses`` (to redraw the chain per step).

    Returns
    -------
    pose : ndarray, shape (n_dof,)
        The final pose, within the joint limits.
    report : IKReport
        Converged or not, iterations, residual history, per-goal residuals and reach.

    Raises
    ------
    ValueError
        Not a Skeleton, a bad pose, NaN targets or targets beyond
        :data:`sandbox.kinematics.skeleton.MAX_OFFSET`, weights above :data:`MAX_WEIGHT`, unknown
        effectors or roots, a root that is not an ancestor of its effector, an unknown
        method, non-positive ``tol``, ``damping`` or ``max_step``, ``max_iter`` not an
        integer or above :data:`MAX_ITER`, ``record`` not a bool. Unreachable targets are
        not errors: see ``report.reached``.

    References
    ----------
    Buss, S. R. (2004). Introduction to inverse kinematics with Jacobian transpose,
    pseudoinverse and damped least squares methods. Tech. report, UC San Diego.
    Wampler, C. W. (1986). Manipulator inverse kinematic solutions based on vector
    formulations and damped least-squares methods. IEEE Trans. SMC 16(1), 93-101.
    Wang, L.-C. T. & Chen, C. C. (1991). A combined optimization method for solving the
    inverse kinematics problem of mechanical manipulators. IEEE Trans. Robotics and
    Automation 7(4), 489-499 (cyclic coordinate descent). §17.4 and its IK diagram.

    Examples
    --------
    >>> from sandbox.kinematics import forward_kinematics
    >>> from sandbox.kinematics import planar_chain
    >>> arm = planar_chain(3, 1.0)
    >>> pose, report = solve(arm, [0.3, 0.3, 0.3], {"tip": [1.5, 1.5, 0.0]}, tol=1e-8)
    >>> report.converged, bool(np.allclose(forward_kinematics(arm, pose)[-1, :3, 3], [1.5, 1.5, 0]))
    (True, True)

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    skeleton = check_skeleton("skeleton", skeleton)
    method = check_choice("method", method, METHODS)
    theta = skeleton.clamp(pose)
    if theta.ndim != 1:
        raise ValueError(f"`pose` must be one pose of shape ({skeleton.n_dof},); got {theta.shape}")
    max_iter = check_int(
        "max_iter",
        max_iter,
        low=0,
        high=MAX_ITER,
        hint="; raise sandbox.kinematics.ik.MAX_ITER on purpose if you need more",
    )
    tol = check_positive("tol", tol)
    damping = check_positive("damping", damping)
    max_step = check_positive("max_step", max_step)
    record = check_flag("record", record)
    goal_list, active = _prepare(skeleton, _as_goals(goals))
    problem = _Problem(
        skeleton,
        goal_list,
        active,
        skeleton.lower[active],
        skeleton.upper[active],
        skeleton.dof_joint[active],
        method,
        damping,
        max_step,
    )
    state, history = _iterate(problem, _state(problem, theta), max_iter, tol, record)
    return state.theta, _report(problem, state, history, tol)


def _iterate(
    problem: _Problem, state: _State, max_iter: int, tol: float, record: bool
) -> tuple[_State, _History]:
    """The IK loop: step, check, repeat, until converged, stalled or out of iterations."""
    residuals: list[float] = []
    steps: list[float] = []
    poses = [state.theta.copy()] if record else None
    escapes: list[int] = []
    plan = _ccd_plan(problem) if problem.method == "ccd" else None
    reason = "max_iter"
    for it in range(max_iter + 1):
        residuals.append(float(state.err.max()))
        if residuals[-1] <= tol:
            reason = "converged"
            break
        if it == max_iter:
            break
        since = it - (escapes[-1] if escapes else 0)  # the patience rule restarts after a bend
        stalled = since >= _PATIENCE and residuals[-1] > (1 - _PROGRESS) * residuals[-1 - _PATIENCE]
        trial = None
        if not stalled:
            trial, size = _step(problem, state, plan)
            steps.append(size)
        if trial is None and len(escapes) < _ESCAPES:
            bent = _escape_singular(problem, state)
            if bent is not None:  # a saddle of the error, not a minimum: bend out of it
                trial, size = bent
                if stalled:
                    steps.append(size)
                else:
                    steps[-1] = size
                escapes.append(it)
        if trial is None and stalled:
            reason = "stalled"
            break
        if trial is not None:
            state = trial
        if poses is not None:
            poses.append(state.theta.copy())
        if trial is None:
            residuals.append(float(state.err.max()))
            reason = "stalled"
            break
    return state, _History(reason, residuals, steps, poses, escapes)


def _step(
    problem: _Problem, state: _State, plan: tuple[np.ndarray, list[list[int]]] | None
) -> tuple[_State | None, float]:
    """One update from ``state`` (None if it lowers nothing) and the largest |δθ| asked for.

    CCD sweeps the parameters; the Jacobian methods solve the linear system, clip the step
    to ``max_step`` and halve it until the squared error falls (:func:`_line_search`).
    """
    if plan is not None:
        theta, largest = _ccd_sweep(problem, state, plan)
        # CCD lowers the error by construction; it failed only when nothing turned
        return (_state(problem, theta) if largest > 0.0 else None), largest
    pw = state.world[:, :3, 3]
    J = _jacobian_rows(problem.goals, pw, _active_axes(problem, state), pw[problem.pivots])
    d, largest = _limited_step(
        problem.method,
        J,
        state.e,
        state.theta[problem.active],
        problem.lo,
        problem.hi,
        problem.damping,
    )
    if largest > problem.max_step:
        d *= problem.max_step / largest
    return _line_search(problem, state, d), largest


def _report(problem: _Problem, state: _State, history: _History, tol: float) -> IKReport:
    """The :class:`IKReport` of a finished solve."""
    skeleton, goals, theta = problem.skeleton, problem.goals, state.theta
    pw = state.world[:, :3, 3]
    distance = np.array(
        [
            0.0 if g.position is None else float(np.linalg.norm(g.position - pw[g.root]))
            for g in goals
        ]
    )
    pinned = (theta <= skeleton.lower + _AT_LIMIT) | (theta >= skeleton.upper - _AT_LIMIT)
    return IKReport(
        method=problem.method,
        converged=history.reason == "converged",
        reason=history.reason,
        iterations=len(history.residuals) - 1,
        residuals=np.array(history.residuals),
        goal_residuals=state.err,
        reached=tuple(bool(err <= tol) for err in state.err),
        effectors=tuple(g.name for g in goals),
        reach=np.array([g.reach for g in goals]),
        target_distance=distance,
        step_sizes=np.array(history.steps),
        at_limit=tuple(skeleton.dof_names[k] for k in np.flatnonzero(pinned)),
        poses=None if history.poses is None else np.array(history.poses),
        singular_escapes=tuple(history.escapes),
    )


def _limited_step(
    method: str,
    J: np.ndarray,
    e: np.ndarray,
    th: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    damping: float,
) -> tuple[np.ndarray, float]:
    """The linear step with parameters that it pushes past their limits frozen (re-solved)."""
    at_lo, at_hi = th <= lo + _AT_LIMIT, th >= hi - _AT_LIMIT
    free = np.ones(th.size, dtype=bool)
    for _ in range(4):  # freeze parameters the step would push past their limits
        d = np.zeros(th.size)
        if free.any():
            d[free] = _linear_step(method, J[:, free], e, damping)
        outward = free & ((at_lo & (d < 0)) | (at_hi & (d > 0)))
        if not outward.any():
            break
        free &= ~outward
    d[~free] = 0.0
    return d, float(np.abs(d).max(initial=0.0))


def _line_search(problem: _Problem, state: _State, d: np.ndarray) -> _State | None:
    """Halve ``d`` until the squared error falls below the current one; the new state, or None."""
    merit = state.e @ state.e
    th = state.theta[problem.active]
    for _ in range(_HALVINGS):
        theta = state.theta.copy()
        theta[problem.active] = np.clip(th + d, problem.lo, problem.hi)
        trial = _state(problem, theta)
        if trial.e @ trial.e < merit:
            return trial
        d = d * 0.5
    return None


def _gradient(problem: _Problem, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Jᵀe (minus the gradient of ½|e|² for position goals), with J and e, at ``theta``."""
    state = _state(problem, theta)
    pw = state.world[:, :3, 3]
    J = _jacobian_rows(problem.goals, pw, _active_axes(problem, state), pw[problem.pivots])
    return J.T @ state.e, J, state.e


def _hessian(problem: _Problem, theta: np.ndarray) -> np.ndarray:
    """Hessian of ½|e|² over the active parameters, by central differences of Jᵀe."""
    h = 1e-5
    active = problem.active
    H = np.empty((active.size, active.size))
    for k, dof in enumerate(active):
        up, down = theta.copy(), theta.copy()
        up[dof] += h
        down[dof] -= h
        H[:, k] = -(_gradient(problem, up)[0] - _gradient(problem, down)[0]) / (up[dof] - down[dof])
    return 0.5 * (H + H.T)


def _escape_singular(problem: _Problem, state: _State) -> tuple[_State, float] | None:
    """Bend out of a singular pose where the error is orthogonal to every joint's motion.

    There Jᵀe = 0, so every Jacobian step (and every CCD turn) is zero: the pose is a
    critical point of f = ½|e|². If it is a saddle or a maximum (a straight arm whose
    target lies along its line within reach), the Hessian of f, taken by central
    differences of the analytic Jᵀe, has a negative eigenvalue; the chain is bent along
    that eigenvector (sign fixed so that its largest entry is positive: deterministic) by
    at most ``_BEND`` radians, halved until f falls. A minimum (a target beyond reach along
    the arm) has no such direction: None, and the solve reports "stalled".
    """
    g, J, e = _gradient(problem, state.theta)
    size = np.linalg.norm(J) * np.linalg.norm(e)
    if size == 0 or np.linalg.norm(g) > _FLAT * size:
        return None  # progress is blocked by limits or by the line search, not by a singularity
    curvature, vectors = np.linalg.eigh(_hessian(problem, state.theta))
    if curvature[0] >= -1e-6 * max(float(np.abs(curvature).max()), 1e-300):
        return None
    v = vectors[:, 0]
    v = v * (np.sign(v[np.argmax(np.abs(v))]) * _BEND / np.abs(v).max())
    trial = _line_search(problem, state, v)
    if trial is None:  # the limits block that side: try the mirror bend
        trial = _line_search(problem, state, -v)
    if trial is None:
        return None
    active = problem.active
    return trial, float(np.abs(trial.theta[active] - state.theta[active]).max())
