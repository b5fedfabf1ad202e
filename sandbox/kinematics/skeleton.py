"""Skeletons as trees of joints: joint types, offsets, rest rotations, limits and the pose vector.

A skeleton is a hierarchy of joints (§17.4). Each joint sits in its parent's frame at a fixed
``offset`` (the link to the parent), turned by a fixed ``rest`` rotation, and then moved by
its own joint parameters. Its *local* transform is

.. math::

    L_j(\\theta_j) = T(\\text{offset}_j)\\; R(\\text{rest}_j)\\; R_j(\\theta_j)

and its *world* transform is the product of the local transforms from the root down to it,
:math:`W_j = W_{\\text{parent}(j)} L_j`. Forward kinematics and the Jacobian are in
:mod:`sandbox.kinematics.forward`; ready-made skeletons (a chain, a planar arm, a humanoid) in
:mod:`sandbox.kinematics.examples`.

Joint types and the pose vector (one flat array, ``skeleton.n_dof`` values, radians):

- ``"revolute"``: one angle about a unit ``axis`` of the joint's rest frame (right-hand rule).
- ``"ball"``: three angles (a, b, c) applied as intrinsic x-y-z turns,
  :math:`R = R_x(a) R_y(b) R_z(c)` (:func:`sandbox.rotations.matrix_from_euler` with order
  "XYZ"). Each angle is then itself a turn about one axis, so the Jacobian stays exact; like
  every Euler-angle set it has a gimbal lock at b = ±90° (chapters/04_rotations.ipynb),
  where damped least squares keeps IK well behaved.
- ``"fixed"``: no parameters: an end site such as a fingertip or a toe.

Limits are closed intervals per parameter (a knee that bends one way is ``(0, 2.6)``).

Conventions (the project's): right-handed, y-up, active rotations of column vectors,
4x4 homogeneous matrices ``[[R, p], [0, 1]]`` acting on column vectors ``[x, y, z, 1]``,
quaternions scalar-first [s, x, y, z], radians, metres for the demo figures.

Taught in: chapters/06_skeletons_ik.ipynb
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from itertools import islice
from typing import Any

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_flag, preview
from ..rotations.conversions import matrix_from_quat
from ..rotations.euler import matrix_from_euler
from ..vectors import row_norms_scaled

__all__ = [
    "JOINT_TYPES",
    "MAX_JOINTS",
    "MAX_OFFSET",
    "Skeleton",
    "check_limits",
    "check_skeleton",
]

JOINT_TYPES = ("revolute", "ball", "fixed")
_DOF_COUNT = {"revolute": 1, "ball": 3, "fixed": 0}
MAX_JOINTS = 10_000
"""Largest skeleton accepted; raise it (``sandbox.kinematics.skeleton.MAX_JOINTS = ...``) on
purpose."""
MAX_OFFSET = 1e50
"""Largest offset coordinate accepted (in the skeleton's units).

World positions are sums of offsets, and inverse kinematics squares distances and
(weighted) Jacobian entries; below this bound those squares stay far from the largest
double (about 1.8e308), so no step of FK, the Jacobian or IK can overflow to inf or NaN.
"""


def _is_int(value: Any) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _sequence(name: str, value: Any) -> list:
    """A list from a non-string iterable, refusing numbers and other single objects."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise ValueError(f"`{name}` must be a sequence (one entry per joint); got {value!r}")
    if isinstance(value, Sequence) and len(value) > MAX_JOINTS:
        raise ValueError(
            f"`{name}` has {len(value):,} entries: a skeleton of that many joints "
            f"exceeds the limit {MAX_JOINTS:,}; raise sandbox.kinematics.skeleton.MAX_JOINTS on "
            "purpose if you need more"
        )
    items = list(islice(value, MAX_JOINTS + 1))  # an endless generator stops here
    if len(items) > MAX_JOINTS:
        raise ValueError(
            f"`{name}` has more than {MAX_JOINTS:,} entries: a skeleton of that many "
            f"joints exceeds the limit {MAX_JOINTS:,}; raise "
            "sandbox.kinematics.skeleton.MAX_JOINTS on purpose if you need more"
        )
    return items


def check_skeleton(name: str, value: Any) -> Skeleton:
    """Return ``value`` if it is a :class:`Skeleton`, else raise a ValueError naming ``name``.

    Examples
    --------
    >>> check_skeleton("skeleton", 3.0)
    Traceback (most recent call last):
    ...
    ValueError: `skeleton` must be a Skeleton (for example ...planar_chain(2)); got float

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    if not isinstance(value, Skeleton):
        raise ValueError(
            f"`{name}` must be a Skeleton (for example "
            f"sandbox.kinematics.examples.planar_chain(2)); got {type(value).__name__}"
        )
    return value


class Skeleton:
    """A tree of joints with local rest transforms, joint types and joint limits.

    Parameters
    ----------
    names : sequence of str
        Unique joint names.
    parents : sequence
        For each joint its parent: a name, an index into ``names``, or None / -1 for the
        root. Exactly one root; any order (parents need not come first).
    offsets : array-like, shape (n, 3)
        Position of each joint's origin in its parent's frame (the link from the parent;
        its length is the link length). The root's offset is its world position.
        Coordinates at most :data:`MAX_OFFSET` in size.
    rest_rotations : array-like, shape (n, 4), optional
        Rest orientation of each joint relative to its parent, quaternions [s, x, y, z]
        (normalised here). Default: identity.
    joint_types : str or sequence of str, optional
        "revolute", "ball" or "fixed" per joint (one string applies to all). Default "ball".
    axes : mapping or array-like, shape (n, 3), optional
        Axis of each revolute joint in its rest frame, by name ``{"knee": (1, 0, 0)}`` or one
        row per joint (rows of other joints ignored); normalised here. Default z (0, 0, 1).
    limits : mapping or array-like, shape (n_dof, 2), optional
        Closed intervals [low, high] per parameter: by name, ``{"knee": (0, 2.6)}`` for a
        revolute joint and ``{"hip": [(lo, hi)] * 3}`` (or one pair for all three angles) for a
        ball joint; or one row per parameter. ±inf means unlimited (the default).
    degrees : bool
        Read ``limits`` in degrees.

    Attributes
    ----------
    names, joint_types : tuple of str
    parents : ndarray of int, shape (n,)
        Parent index, -1 for the root.
    offsets : ndarray, shape (n, 3)
    rest_rotations : ndarray, shape (n, 4)
    axes : ndarray, shape (n, 3)
    lower, upper : ndarray, shape (n_dof,)
        Joint limits in radians.
    n_joints, n_dof, root : int
    dof_names : tuple of str
        "knee" for a revolute joint, "hip.x", "hip.y", "hip.z" for a ball joint.
    dof_joint : ndarray of int, shape (n_dof,)
        The joint each parameter belongs to.
    order : tuple of int
        Depth-first (pre-order) traversal from the root, children in index order.
    children : tuple of tuple of int
    depth : ndarray of int, shape (n,)
        Number of links between the root and each joint.
    levels : tuple of (index, index) pairs
        For each depth d = 1, 2, ...: the joints at that depth and their parents, each an
        index into the joint axis (a slice when the joints are consecutive, as along a chain,
        else an int array), so forward kinematics can walk the tree one level at a time.
    bones : ndarray of int, shape (n - 1, 2)
        (parent, child) index pairs, for drawing.

    Methods :meth:`local_rotations` and :meth:`local_dof_axes` give each joint's own turn
    and the axes of its parameters; :mod:`sandbox.kinematics.forward` chains them into world
    transforms and Jacobians.

    Raises
    ------
    ValueError
        Duplicate or empty names, more than :data:`MAX_JOINTS` joints, an unknown parent,
        no root or several, a cycle, wrong shapes or kinds (a number where a sequence is
        expected, ``degrees`` not a bool), NaN or complex values, offsets beyond
        :data:`MAX_OFFSET`, an unknown joint type, a zero axis, a limit with low > high.

    Examples
    --------
    >>> arm = Skeleton(["shoulder", "elbow", "hand"], [None, "shoulder", "elbow"],
    ...                [[0, 0, 0], [1, 0, 0], [1, 0, 0]],
    ...                joint_types=["revolute", "revolute", "fixed"])
    >>> arm.n_dof, arm.dof_names
    (2, ('shoulder', 'elbow'))

    Taught in: chapters/06_skeletons_ik.ipynb
    """

    def __init__(
        self,
        names: Sequence[str],
        parents: Sequence[Any],
        offsets: npt.ArrayLike,
        rest_rotations: npt.ArrayLike | None = None,
        joint_types: str | Sequence[str] | None = None,
        axes: Mapping[str, npt.ArrayLike] | npt.ArrayLike | None = None,
        limits: Mapping[str, Any] | npt.ArrayLike | None = None,
        degrees: bool = False,
    ) -> None:
        self._set_names(names)
        degrees = check_flag("degrees", degrees)
        self._set_tree(parents)
        self.offsets = self._check_offsets(offsets)
        self.rest_rotations = self._check_rest_rotations(rest_rotations)
        self.joint_types = self._check_joint_types(joint_types)
        self.axes = self._resolve_axes(axes)
        self._set_parameters()
        self.lower, self.upper = self._resolve_limits(limits, degrees)
        self._set_traversal()
        self._precompute()
        for arr in (
            self.parents,
            self.offsets,
            self.rest_rotations,
            self.axes,
            self.lower,
            self.upper,
            self.dof_joint,
            self.dof_start,
            self.dof_count,
            self.depth,
            self.bones,
        ):
            arr.setflags(write=False)

    # -- construction helpers -------------------------------------------------------------
    def _set_names(self, names: Sequence[str]) -> None:
        """``names``, ``n_joints`` and the name -> index table, checked."""
        names = tuple(_sequence("names", names)) if not isinstance(names, str) else (names,)
        n = len(names)
        if n == 0:
            raise ValueError("`names` must name at least one joint; got none")
        if n > MAX_JOINTS:
            raise ValueError(
                f"a skeleton of {n:,} joints exceeds the limit {MAX_JOINTS:,}; raise "
                "sandbox.kinematics.skeleton.MAX_JOINTS on purpose if you need more"
            )
        for i, name in enumerate(names):
            if not isinstance(name, str) or not name:
                raise ValueError(f"`names` must be non-empty strings; got {name!r} at index {i}")
        seen: dict[str, int] = {}
        for i, name in enumerate(names):
            if name in seen:
                raise ValueError(
                    f"`names` must be unique; got {name!r} at indices {seen[name]} and {i}"
                )
            seen[name] = i
        self.names = names
        self._index = seen
        self.n_joints = n

    def _set_tree(self, parents: Sequence[Any]) -> None:
        """``parents`` and ``root``: exactly one root, no cycle."""
        names = self.names
        self.parents = self._resolve_parents(parents)
        roots = np.flatnonzero(self.parents < 0)
        cycle = self._first_cycle()
        if roots.size == 0:
            raise ValueError(
                "`parents` must name exactly one root (None or -1); got none, and "
                "the joints form a cycle: " + " -> ".join(names[j] for j in cycle)
            )
        if roots.size > 1:
            shown = ", ".join(repr(names[j]) for j in roots[:6])
            raise ValueError(
                f"`parents` must name exactly one root (None or -1); got {roots.size}: {shown}"
            )
        if cycle:
            raise ValueError(
                "`parents` must form a tree; got a cycle: " + " -> ".join(names[k] for k in cycle)
            )
        self.root = int(roots[0])

    def _check_offsets(self, offsets: npt.ArrayLike) -> np.ndarray:
        n = self.n_joints
        arr = as_finite_array("offsets", offsets, ndim=2, last_axis=3)
        if arr.shape[0] != n:
            raise ValueError(
                f"`offsets` must have one row per joint, shape ({n}, 3); got shape {arr.shape}"
            )
        if arr.size and np.abs(arr).max() > MAX_OFFSET:
            i, k = (int(x) for x in np.argwhere(np.abs(arr) > MAX_OFFSET)[0])
            raise ValueError(
                f"`offsets` must have coordinates of at most {MAX_OFFSET:g} in size "
                f"(world positions and IK's squared distances must stay finite); got "
                f"{arr[i, k]:g} at index ({i}, {k}); use larger units"
            )
        return arr

    def _check_rest_rotations(self, rest_rotations: npt.ArrayLike | None) -> np.ndarray:
        """Unit rest quaternions (n, 4), identity by default."""
        n = self.n_joints
        if rest_rotations is None:
            return np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
        rest = as_finite_array("rest_rotations", rest_rotations, ndim=2, last_axis=4)
        if rest.shape[0] != n:
            raise ValueError(
                f"`rest_rotations` must have one row per joint, shape ({n}, 4); "
                f"got shape {rest.shape}"
            )
        norm = row_norms_scaled(rest)
        if (norm < 1e-12).any():
            i = int(np.argmax(norm < 1e-12))
            raise ValueError(
                f"`rest_rotations` must be non-zero quaternions; got norm "
                f"{norm[i]:g} at index {i} ({self.names[i]!r})"
            )
        return rest / norm[:, None]

    def _check_joint_types(self, joint_types: str | Sequence[str] | None) -> tuple[str, ...]:
        n = self.n_joints
        if joint_types is None:
            joint_types = "ball"
        if isinstance(joint_types, str):
            joint_types = [joint_types] * n
        types = tuple(_sequence("joint_types", joint_types))
        if len(types) != n:
            raise ValueError(
                f"`joint_types` must be one string or one per joint ({n}); got {len(types)}"
            )
        for jt in types:
            if not isinstance(jt, str):
                raise ValueError(
                    f"`joint_types` must be strings, one of {', '.join(map(repr, JOINT_TYPES))}; "
                    f"got {jt!r}"
                )
            check_choice("joint_types", jt, JOINT_TYPES)
        return types

    def _set_parameters(self) -> None:
        """The pose vector's layout: ``dof_start``, ``dof_count``, ``n_dof``, ``dof_joint``
        and ``dof_names``."""
        counts = np.array([_DOF_COUNT[t] for t in self.joint_types], dtype=int)
        self.dof_start = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(int)
        self.dof_count = counts
        self.n_dof = int(counts.sum())
        self.dof_joint = np.repeat(np.arange(self.n_joints), counts)
        dof_names: list[str] = []
        for name, jt in zip(self.names, self.joint_types, strict=True):
            if jt == "revolute":
                dof_names.append(name)
            elif jt == "ball":
                dof_names += [f"{name}.x", f"{name}.y", f"{name}.z"]
        self.dof_names = tuple(dof_names)

    def _set_traversal(self) -> None:
        """``children``, the depth-first ``order``, ``depth``, ``levels`` and ``bones``."""
        children: list[list[int]] = [[] for _ in range(self.n_joints)]
        for j, p in enumerate(self.parents):
            if p >= 0:
                children[p].append(j)
        self.children = tuple(tuple(c) for c in children)
        order, todo = [], [self.root]
        while todo:
            j = todo.pop()
            order.append(j)
            todo.extend(reversed(children[j]))
        self.order = tuple(order)
        depth = np.zeros(self.n_joints, dtype=int)
        for j in order[1:]:
            depth[j] = depth[self.parents[j]] + 1
        self.depth = depth
        self.levels = tuple(
            (_as_index(joints), _as_index(self.parents[joints]))
            for joints in (np.flatnonzero(depth == d) for d in range(1, int(depth.max()) + 1))
        )
        self.bones = np.array([(self.parents[j], j) for j in order[1:]], dtype=int).reshape(-1, 2)

    def _resolve_parents(self, parents: Sequence[Any]) -> np.ndarray:
        n = len(self.names)
        parents = _sequence("parents", parents) if not isinstance(parents, str) else [parents]
        if len(parents) != n:
            raise ValueError(f"`parents` must have one entry per joint ({n}); got {len(parents)}")
        out = np.empty(n, dtype=int)
        for i, p in enumerate(parents):
            if p is None or (_is_int(p) and p == -1):
                out[i] = -1
            elif isinstance(p, str):
                if p not in self._index:
                    known = ", ".join(repr(s) for s in self.names[:8]) + (", ..." if n > 8 else "")
                    raise ValueError(
                        f"`parents[{i}]` of joint {self.names[i]!r} names an unknown "
                        f"joint {p!r}; known joints: {known}"
                    )
                out[i] = self._index[p]
            elif _is_int(p):
                if not 0 <= p < n:
                    raise ValueError(
                        f"`parents[{i}]` of joint {self.names[i]!r} must be an index "
                        f"in [0, {n - 1}], a name, or None/-1 for the root; got {p}"
                    )
                out[i] = int(p)
            else:
                raise ValueError(
                    f"`parents[{i}]` must be a joint name, an index or None; got {p!r}"
                )
        return out

    def _first_cycle(self) -> list[int]:
        """The first cycle met walking up from joints 0, 1, ... (closed, e.g. [a, b, a]), or [].

        Each joint is walked over once in all (joints already known to lead to a root or to
        a reported cycle are not walked again), so the check costs O(n), not O(n^2).
        """
        done = np.zeros(self.n_joints, dtype=bool)
        for start in range(self.n_joints):
            seen: dict[int, int] = {}
            path: list[int] = []
            j = start
            while j >= 0 and not done[j]:
                if j in seen:
                    return path[seen[j] :] + [j]
                seen[j] = len(path)
                path.append(j)
                j = int(self.parents[j])
            done[path] = True
        return []

    def _resolve_axes(self, axes: Any) -> np.ndarray:
        n = len(self.names)
        out = np.tile([0.0, 0.0, 1.0], (n, 1))
        if axes is None:
            pass
        elif isinstance(axes, Mapping):
            for name, axis in axes.items():
                j = self.index(name, "axes")
                out[j] = as_finite_array(f"axes[{name!r}]", axis, ndim=1, last_axis=3)
        else:
            arr = as_finite_array("axes", axes, ndim=2, last_axis=3)
            if arr.shape[0] != n:
                raise ValueError(
                    f"`axes` must have one row per joint, shape ({n}, 3), or be a "
                    f"mapping from names; got shape {arr.shape}"
                )
            out[:] = arr
        norm = row_norms_scaled(out)
        for j, jt in enumerate(self.joint_types):
            if jt == "revolute" and norm[j] < 1e-12:
                raise ValueError(
                    f"`axes` of revolute joint {self.names[j]!r} must be a non-zero "
                    f"vector; got {preview(out[j])}"
                )
        return out / np.where(norm > 1e-12, norm, 1.0)[:, None]

    def _resolve_limits(self, limits: Any, degrees: bool) -> tuple[np.ndarray, np.ndarray]:
        m = self.n_dof
        box = np.tile([-np.inf, np.inf], (m, 1))
        if limits is None:
            pass
        elif isinstance(limits, Mapping):
            for name, value in limits.items():
                j = self.index(name, "limits")
                k = int(self.dof_count[j])
                if k == 0:
                    raise ValueError(
                        f"`limits` names the fixed joint {name!r}, which has no parameters"
                    )
                arr = check_limits(f"limits[{name!r}]", value)
                if arr.shape == (2,):
                    arr = np.tile(arr, (k, 1))
                if arr.shape != (k, 2):
                    raise ValueError(
                        f"`limits[{name!r}]` must be one (low, high) pair or {k} pairs; "
                        f"got shape {arr.shape}"
                    )
                start = self.dof_start[j]
                box[start : start + k] = arr
        else:
            arr = check_limits("limits", limits)
            if arr.shape != (m, 2):
                raise ValueError(
                    f"`limits` must have shape (n_dof, 2) = ({m}, 2) or be a mapping "
                    f"from joint names; got shape {arr.shape}"
                )
            box = arr.copy()
        if degrees:
            box = np.deg2rad(box)
        bad = np.flatnonzero(box[:, 0] > box[:, 1])
        if bad.size:
            k = int(bad[0])
            raise ValueError(
                f"`limits` of {self.dof_names[k]!r} must have low <= high; got "
                f"({box[k, 0]:g}, {box[k, 1]:g})"
            )
        return box[:, 0].copy(), box[:, 1].copy()

    def _precompute(self) -> None:
        """Index tables of the joint kinds, the rest rotations as matrices, and the three
        terms of every revolute joint's turn.

        Rodrigues' formula (:func:`sandbox.rotations.matrix_from_axis_angle`) with the rest
        rotation folded in once: R(rest) R(axis, θ) = A + sin θ B + (1 - cos θ) C with
        A = R(rest), B = R(rest) K, C = R(rest) K², K the cross-product matrix of the axis,
        so that forward kinematics, run at every IK iteration, evaluates a turn in three
        multiply-adds.
        """
        types = np.array(self.joint_types)
        self._rest_R = matrix_from_quat(self.rest_rotations).reshape(self.n_joints, 3, 3)
        self._rev = np.flatnonzero(types == "revolute")
        self._ball = np.flatnonzero(types == "ball")
        self._rev_dof = self.dof_start[self._rev]
        self._ball_dof = self.dof_start[self._ball]
        x, y, z = self.axes[self._rev].T
        o = np.zeros_like(x)
        K = np.stack([o, -z, y, z, o, -x, -y, x, o], axis=-1).reshape(-1, 3, 3)
        rest = self._rest_R[self._rev]
        self._rev_terms = (rest, rest @ K, rest @ K @ K)

    # -- public helpers -------------------------------------------------------------------
    def index(self, name: str | int, param: str = "name") -> int:
        """Index of a joint given by name (or an index, checked).

        Parameters
        ----------
        name : str or int
            A joint name, or an index in [0, n_joints).
        param : str
            The parameter name the error message uses (``"effector"``, ``"goals[0].root"``
            ...), so that a caller's message names the caller's parameter.

        Raises
        ------
        ValueError
            An unknown name, an index out of range, or neither a name nor an index.
        """
        if _is_int(name):
            k = int(name)
            if not 0 <= k < self.n_joints:
                raise ValueError(
                    f"`{param}` must be a joint name or an index in "
                    f"[0, {self.n_joints - 1}]; got {k}"
                )
            return k
        if not isinstance(name, str) or name not in self._index:
            known = ", ".join(repr(s) for s in self.names[:12])
            more = ", ..." if self.n_joints > 12 else ""
            what = (
                "names an unknown joint"
                if isinstance(name, str)
                else "must be a joint name or an index; got the unknown joint"
            )
            raise ValueError(f"`{param}` {what} {name!r}; known joints: {known}{more}")
        return self._index[name]

    def dofs(self, name: str | int, param: str = "name") -> slice:
        """Slice of the pose vector holding one joint's parameters (empty for a fixed joint).

        ``param`` names the parameter in error messages, as in :meth:`index`.
        """
        j = self.index(name, param)
        start = int(self.dof_start[j])
        return slice(start, start + int(self.dof_count[j]))

    def check_pose(self, pose: npt.ArrayLike, name: str = "pose") -> np.ndarray:
        """Validate a pose (n_dof,) or a batch (..., n_dof) and return it as a float array."""
        arr = as_finite_array(name, pose)
        if arr.ndim == 0 or arr.shape[-1] != self.n_dof:
            got = arr.shape[-1] if arr.ndim else "a scalar"
            raise ValueError(
                f"`{name}` must have {self.n_dof} values, one per joint parameter "
                f"({preview(self.dof_names, 4)}); got {got} (shape {arr.shape})"
            )
        return arr

    def rest_pose(self) -> np.ndarray:
        """The all-zero pose (every joint at its rest transform), projected onto the limits."""
        return self.clamp(np.zeros(self.n_dof))

    def clamp(self, pose: npt.ArrayLike) -> np.ndarray:
        """Project a pose (or a batch of poses) onto the joint limits."""
        return np.clip(self.check_pose(pose), self.lower, self.upper)

    def make_pose(
        self, values: Mapping[str, Any], base: npt.ArrayLike | None = None, degrees: bool = False
    ) -> np.ndarray:
        """A pose vector from ``{joint_name: value}`` (one angle, or three for a ball joint).

        Joints not named keep their value in ``base`` (default: the rest pose). Values are
        not clamped: pass the result through :meth:`clamp` to respect the limits.
        """
        if not isinstance(values, Mapping):
            raise ValueError(f"`values` must be a mapping {{joint name: value}}; got {values!r}")
        degrees = check_flag("degrees", degrees)
        pose = self.rest_pose() if base is None else self.check_pose(base, "base").copy()
        if pose.ndim != 1:
            raise ValueError(
                f"`base` must be one pose of shape ({self.n_dof},); got shape {pose.shape}"
            )
        for name, value in values.items():
            sl = self.dofs(name, "values")
            if sl.stop == sl.start:
                raise ValueError(f"joint {name!r} is fixed: it has no parameters to set")
            arr = as_finite_array(f"values[{name!r}]", value, ndim=(0, 1))
            if arr.size != sl.stop - sl.start:
                raise ValueError(
                    f"`values[{name!r}]` must have {sl.stop - sl.start} value(s); got {arr.size}"
                )
            pose[sl] = np.deg2rad(arr) if degrees else arr
        return pose

    def chain(
        self,
        effector: str | int,
        root: str | int | None = None,
        params: tuple[str, str] = ("effector", "root"),
    ) -> np.ndarray:
        """Joint indices on the path from ``root`` (default: the skeleton's root) to ``effector``.

        ``params`` are the parameter names the error messages use for the two joints.

        Raises ValueError unless ``root`` is ``effector`` or one of its ancestors.
        """
        e = self.index(effector, params[0])
        r = self.root if root is None else self.index(root, params[1])
        path = [e]
        while path[-1] != r:
            p = int(self.parents[path[-1]])
            if p < 0:
                raise ValueError(
                    f"`{params[1]}` {self.names[r]!r} must be an ancestor of the effector "
                    f"{self.names[e]!r} (or the effector itself); the effector's "
                    "ancestors are " + ", ".join(repr(self.names[k]) for k in path[1:] or [e])
                )
            path.append(p)
        return np.array(path[::-1], dtype=int)

    def chain_dofs(
        self,
        effector: str | int,
        root: str | int | None = None,
        params: tuple[str, str] = ("effector", "root"),
    ) -> np.ndarray:
        """Indices of the pose parameters that move ``effector`` on the chain from ``root``.

        The root joint's own parameters are included (its parent stays put); so are the
        effector's, which turn it without moving its origin. ``params`` as in :meth:`chain`.
        """
        joints = self.chain(effector, root, params)
        return np.concatenate(
            [np.arange(self.dof_start[j], self.dof_start[j] + self.dof_count[j]) for j in joints]
        ).astype(int)

    @property
    def link_lengths(self) -> np.ndarray:
        """Length of the link from each joint's parent to the joint, shape (n,); 0 for the root."""
        lengths = row_norms_scaled(self.offsets)
        lengths[self.root] = 0.0
        return lengths

    def with_offsets(self, offsets: npt.ArrayLike) -> Skeleton:
        """A copy with new offsets (stretched links, or the root moved), all else the same."""
        return Skeleton(
            self.names,
            self.parents.tolist(),
            offsets,
            self.rest_rotations,
            self.joint_types,
            self.axes,
            np.stack([self.lower, self.upper], axis=1),
        )

    def with_root(self, position: npt.ArrayLike) -> Skeleton:
        """A copy with the root placed at ``position`` (3,) in the world."""
        offsets = self.offsets.copy()
        offsets[self.root] = as_finite_array("position", position, ndim=1, last_axis=3)
        if np.abs(offsets[self.root]).max() > MAX_OFFSET:
            raise ValueError(
                f"`position` must have coordinates of at most {MAX_OFFSET:g} in size "
                f"(sandbox.kinematics.skeleton.MAX_OFFSET); got {preview(offsets[self.root])}"
            )
        return self.with_offsets(offsets)

    def __repr__(self) -> str:
        return (
            f"Skeleton({self.n_joints} joints, {self.n_dof} parameters, root "
            f"{self.names[self.root]!r})"
        )

    # -- the joints' own motion ------------------------------------------------------------
    def local_rotations(self, pose: npt.ArrayLike, checked: bool = False) -> np.ndarray:
        """Rotation of every joint relative to its parent's frame, shape (..., n, 3, 3).

        .. math::

            R(\\text{rest}_j)\\; R_j(\\theta_j)

        with :math:`R_j` the turn of the joint's parameters: about its axis for a revolute
        joint (:func:`sandbox.rotations.matrix_from_axis_angle`), the intrinsic x-y-z Euler
        angles for a ball joint (:func:`sandbox.rotations.matrix_from_euler`), none for a
        fixed one. Forward kinematics (:mod:`sandbox.kinematics.forward`) adds the offsets.

        Parameters
        ----------
        pose : array-like, shape (..., n_dof)
            Joint parameters in radians (one pose or a batch).
        checked : bool
            ``pose`` is already what :meth:`check_pose` returned (a solver's inner loop):
            skip the check.

        Raises
        ------
        ValueError
            A pose of the wrong length, NaN or infinity.
        """
        theta = np.asarray(pose) if checked else self.check_pose(pose)
        batch = theta.shape[:-1]
        out = np.broadcast_to(self._rest_R, batch + self._rest_R.shape).copy()
        if self._rev.size:
            t = theta[..., self._rev_dof, None, None]
            A, B, C = self._rev_terms  # Rodrigues' formula, premultiplied by the rest turn
            out[..., self._rev, :, :] = A + np.sin(t) * B + (1.0 - np.cos(t)) * C
        if self._ball.size:
            angles = theta[..., self._ball_dof[:, None] + np.arange(3)]
            out[..., self._ball, :, :] = self._rest_R[self._ball] @ matrix_from_euler(angles, "XYZ")
        return out

    def local_dof_axes(self, pose: npt.ArrayLike, checked: bool = False) -> np.ndarray:
        """Axis of every parameter's turn in the frame of its joint, shape (..., n_dof, 3).

        The frame is the joint's own, after its turn (the rotation part of its world
        transform W_j maps these axes into the world: the axes of the Jacobian). A revolute
        joint turns about its ``axis``. A ball joint with R = Rx(a) Ry(b) Rz(c) turns angle
        a about (Ry Rz)ᵀ e_x, b about Rzᵀ e_y and c about e_z:

        .. math::

            (\\cos b \\cos c,\\; -\\cos b \\sin c,\\; \\sin b), \\qquad
            (\\sin c,\\; \\cos c,\\; 0), \\qquad (0, 0, 1)

        (the columns of :func:`sandbox.rotations.euler_rates_jacobian` seen from the
        turned frame).

        Parameters
        ----------
        pose : array-like, shape (..., n_dof)
            Joint parameters in radians.
        checked : bool
            As for :meth:`local_rotations`.

        Raises
        ------
        ValueError
            A pose of the wrong length, NaN or infinity.
        """
        theta = np.asarray(pose) if checked else self.check_pose(pose)
        local = np.empty(theta.shape[:-1] + (self.n_dof, 3))
        local[..., self._rev_dof, :] = self.axes[self._rev]
        if self._ball.size:
            b, c = theta[..., self._ball_dof + 1], theta[..., self._ball_dof + 2]
            cb, sb, cc, sc = np.cos(b), np.sin(b), np.cos(c), np.sin(c)
            local[..., self._ball_dof, :] = np.stack([cb * cc, -cb * sc, sb], axis=-1)
            local[..., self._ball_dof + 1, :] = np.stack([sc, cc, np.zeros_like(c)], axis=-1)
            local[..., self._ball_dof + 2, :] = [0.0, 0.0, 1.0]
        return local


def _as_index(indices: np.ndarray) -> slice | np.ndarray:
    """A slice for consecutive joint indices (numpy then takes a view, not a copy), else the
    indices themselves (read-only)."""
    if indices.size and bool(np.all(np.diff(indices) == 1)):
        return slice(int(indices[0]), int(indices[-1]) + 1)
    indices = np.array(indices)
    indices.setflags(write=False)
    return indices


def check_limits(name: str, value: Any) -> np.ndarray:
    """Joint limits as a float array: real (low, high) pairs, ±inf for no limit, NaN refused.

    Only the kind of the entries is checked here; the shape (one pair per parameter, or one
    pair for all) and low <= high are the caller's, who knows how many parameters there are.

    Raises
    ------
    ValueError
        Text, complex numbers, objects that are not numbers, or NaN; the message names
        ``name``.

    Examples
    --------
    >>> check_limits("limits", [(0, 2.6), (-np.inf, np.inf)])
    array([[ 0. ,  2.6],
           [-inf,  inf]])

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    if isinstance(value, (str, bytes)):
        raise ValueError(f"`{name}` must be numeric (low, high) pairs; got {value!r}")
    try:
        raw = np.asarray(value)
        if raw.dtype.kind == "c":
            raise ValueError(f"`{name}` must be real (low, high) pairs; got {value!r}")
        if raw.dtype.kind not in "iuf":
            raise TypeError
        arr = raw.astype(float)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ValueError) and str(exc).startswith(f"`{name}`"):
            raise
        raise ValueError(f"`{name}` must be numeric (low, high) pairs; got {value!r}") from exc
    if np.isnan(arr).any():
        raise ValueError(
            f"`{name}` must not contain NaN (use ±inf for no limit); got {preview(arr)}"
        )
    return arr
