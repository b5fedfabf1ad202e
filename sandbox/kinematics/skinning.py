"""Skinning: moving a skin mesh with the skeleton, rigidly or by blending joint transforms.

A skin vertex is bound to the skeleton in its rest (bind) pose, where joint j has world
transform :math:`B_j`. When the skeleton moves to world transforms :math:`P_j`, the vertex
rides along with the joint through the skinning matrix

.. math::

    M_j = P_j B_j^{-1}

(first into the joint's local space as it was at rest, then out with the joint's new
transform; §17.4). *Rigid* skinning gives each vertex one joint (the nearest bone, or one
chosen by hand): :math:`v' = M_{j(v)} v`. *Smooth* (linear blend) skinning averages the
positions proposed by several joints, :math:`v' = \\sum_i w_i M_{j_i} v`, usually with
weights that sum to one. Linear blending collapses a bending elbow and pinches a twisting
wrist into a "candy wrapper", because an average of rotations is not a rotation;
:func:`corrective_bulge` is a simple corrective deformer for the elbow.

Weights here come from distances to bones (the segment from a joint to each child):
:func:`bone_distances`, then :func:`distance_weights` (nearest bone weight 1, others
falling off smoothly with how much farther they are) keeps the ``max_influences`` largest.

Conventions: vertices (V, 3) in world units, transforms (J, 4, 4) homogeneous matrices
acting on column vectors [x, y, z, 1], weights (V, K) with joint indices (V, K).

Taught in: chapters/07_skinning.ipynb
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import scipy.sparse

from ..checks import as_finite_array, check_flag, check_int, check_positive
from ..principles.easing import smoothstep
from ..vectors import row_norms_scaled
from . import skeleton as _skeleton
from .forward import forward_kinematics_vectorized
from .skeleton import Skeleton, check_skeleton

__all__ = [
    "MAX_TUBE_VERTICES",
    "TubeArm",
    "bone_distances",
    "corrective_bulge",
    "dense_weights",
    "distance_weights",
    "linear_blend_skin",
    "nearest_joint",
    "normalize_weights",
    "point_segment_distance",
    "rigid_skin",
    "skinning_matrices",
    "tube_arm",
]

MAX_TUBE_VERTICES = 1_000_000
"""Largest mesh :func:`tube_arm` builds; raise it
(``sandbox.kinematics.skinning.MAX_TUBE_VERTICES``) on purpose."""


def _check_transforms(name: str, T: npt.ArrayLike) -> np.ndarray:
    arr = as_finite_array(name, T, ndim=3)
    if arr.shape[1:] != (4, 4):
        raise ValueError(f"`{name}` must have shape (J, 4, 4); got shape {arr.shape}")
    bottom = np.abs(arr[:, 3] - [0.0, 0.0, 0.0, 1.0]).max(axis=1)
    if (bottom > 1e-9).any():
        j = int(np.argmax(bottom > 1e-9))
        raise ValueError(
            f"`{name}[{j}]` must be an affine transform with last row 0, 0, 0, 1; "
            f"got {', '.join(f'{x:g}' for x in arr[j, 3])}"
        )
    return arr


def _check_vertices(name: str, vertices: npt.ArrayLike) -> np.ndarray:
    return as_finite_array(name, vertices, ndim=2, last_axis=3)


def _check_indices(
    name: str, indices: npt.ArrayLike, shape: tuple[int, ...], n_joints: int
) -> np.ndarray:
    """Joint indices of the given shape in [0, n_joints), returned as contiguous int32."""
    try:
        arr = np.asarray(indices)
    except ValueError as exc:  # ragged nested lists
        raise ValueError(f"`{name}` must be an array of joint indices; got {indices!r}") from exc
    if arr.dtype.kind not in "iu":
        whole = (
            arr.dtype.kind == "f"
            and arr.size
            and np.isfinite(arr).all()
            and (arr == np.round(arr)).all()
        )
        if whole and np.abs(arr).max() >= n_joints:  # out of range: report before any cast
            bad = float(arr.ravel()[np.argmax(np.abs(arr) >= n_joints)])
            raise ValueError(f"`{name}` must index joints 0 ... {n_joints - 1}; got {bad:g}")
        if whole:
            arr = arr.astype(np.int64)
        else:
            raise ValueError(f"`{name}` must hold integer joint indices; got dtype {arr.dtype}")
    if arr.shape != shape:
        raise ValueError(f"`{name}` must have shape {shape}; got shape {arr.shape}")
    arr = np.ascontiguousarray(arr)
    if arr.size:
        # one pass: seen as unsigned, a negative index is huge, so max() catches both ends
        unsigned = arr.view(np.dtype(f"u{arr.dtype.itemsize}"))
        if unsigned.max() >= n_joints:
            bad = int(arr.min()) if arr.min() < 0 else int(arr.max())
            raise ValueError(f"`{name}` must index joints 0 ... {n_joints - 1}; got {bad}")
    return arr.astype(np.int32, copy=False)


def _check_weights(weights: npt.ArrayLike, n_vertices: int | None = None) -> np.ndarray:
    """Non-negative finite weights (V, K) whose rows have positive sums; not copied if float."""
    try:
        raw = np.asarray(weights)
        if raw.dtype.kind == "c":
            raise ValueError(
                f"`weights` must be real; got complex values such as "
                f"{raw.ravel()[np.flatnonzero(np.iscomplex(raw))[:1]]}"
            )
        if raw.dtype.kind not in "biuf":
            raise TypeError
        w = raw.astype(float, copy=False)
    except (TypeError, ValueError) as exc:
        if str(exc).startswith("`weights`"):
            raise
        raise ValueError(f"`weights` must be numeric; got {weights!r}") from exc
    if w.ndim != 2:
        raise ValueError(f"`weights` must have 2 dimension(s); got shape {w.shape}")
    if n_vertices is not None and w.shape[0] != n_vertices:
        raise ValueError(
            f"`weights` must have one row per vertex ({n_vertices}); got shape {w.shape}"
        )
    if w.shape[1] == 0:
        raise ValueError(
            f"`weights` must have at least one influence per vertex; got shape {w.shape}"
        )
    if w.size == 0:
        return w
    with np.errstate(over="ignore", invalid="ignore"):  # overflowing sums are reported below
        sums = w @ np.ones(w.shape[1])  # a BLAS pass: far quicker than w.sum(axis=1) for small K
    if not np.isfinite(sums).all():  # NaN or inf somewhere (or sums that overflow)
        as_finite_array("weights", w)
    if w.min() < 0:
        i, k = (int(x) for x in np.argwhere(w < 0)[0])
        raise ValueError(f"`weights` must be non-negative; got {w[i, k]:g} at index ({i}, {k})")
    if (sums <= 0).any():
        i = int(np.argmax(sums <= 0))
        raise ValueError(
            f"every row of `weights` must have a positive sum (a vertex must follow "
            f"some joint); row {i} sums to 0"
        )
    if not np.isfinite(sums).all():  # finite weights whose sum overflows
        i = int(np.argmax(~np.isfinite(sums)))
        raise ValueError(
            f"`weights` of row {i} must have a finite sum; they add up past the "
            f"largest float (largest weight {w[i].max():g})"
        )
    return w


def _finite_result(out: np.ndarray, what: str) -> np.ndarray:
    """Refuse a result that overflowed although every input was finite."""
    if not np.isfinite(out).all():
        raise ValueError(
            f"the skinned vertices overflow (beyond about 1.8e308): {what} are too "
            "large together; scale the mesh or the transforms down"
        )
    return out


def _flat(M: np.ndarray) -> np.ndarray:
    """The top three rows of each skinning matrix, flattened: shape (J, 12)."""
    return np.ascontiguousarray(M[:, :3, :].reshape(M.shape[0], 12))


def _apply(blended: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Apply per-vertex 3x4 matrices, flattened as (V, 12), to vertices (V, 3)."""
    B = blended.reshape(-1, 3, 4)
    return np.einsum("vij,vj->vi", B[:, :, :3], v) + B[:, :, 3]


def skinning_matrices(rest_transforms: npt.ArrayLike, pose_transforms: npt.ArrayLike) -> np.ndarray:
    """Skinning matrix M_j = P_j B_j^{-1} of every joint: rest (bind) pose to current pose.

    Parameters
    ----------
    rest_transforms : array-like, shape (J, 4, 4)
        World transforms B_j of the joints in the pose the skin was bound in.
    pose_transforms : array-like, shape (J, 4, 4)
        World transforms P_j now (for example ``forward_kinematics(skeleton, pose)``).

    Returns
    -------
    ndarray, shape (J, 4, 4)

    Raises
    ------
    ValueError
        Wrong or different shapes, NaN, a last row other than [0, 0, 0, 1], or a rest
        transform that cannot be inverted.

    Taught in: chapters/07_skinning.ipynb
    """
    B = _check_transforms("rest_transforms", rest_transforms)
    P = _check_transforms("pose_transforms", pose_transforms)
    if B.shape != P.shape:
        raise ValueError(
            f"`rest_transforms` and `pose_transforms` must have the same shape; got "
            f"{B.shape} and {P.shape}"
        )
    det = np.linalg.det(B[:, :3, :3])
    if (np.abs(det) < 1e-12).any():
        j = int(np.argmax(np.abs(det) < 1e-12))
        raise ValueError(
            f"`rest_transforms[{j}]` must be invertible; its 3x3 part has determinant {det[j]:g}"
        )
    return P @ np.linalg.inv(B)


def rigid_skin(
    rest_vertices: npt.ArrayLike,
    joints: npt.ArrayLike,
    rest_transforms: npt.ArrayLike,
    pose_transforms: npt.ArrayLike,
) -> np.ndarray:
    """Rigid skinning: each vertex frozen in the local space of one joint, v' = M_j(v) v.

    Parameters
    ----------
    rest_vertices : array-like, shape (V, 3)
        Skin vertices in the rest pose (world coordinates).
    joints : array-like of int, shape (V,)
        The joint carrying each vertex: the nearest bone (:func:`nearest_joint`) or chosen.
    rest_transforms, pose_transforms : array-like, shape (J, 4, 4)
        See :func:`skinning_matrices`.

    Returns
    -------
    ndarray, shape (V, 3)

    Raises
    ------
    ValueError
        Wrong shapes, NaN or complex values, joint indices out of range, bad transforms,
        or vertices and transforms so large together that the result overflows.

    Examples
    --------
    >>> B = np.eye(4)[None]
    >>> P = np.eye(4)[None].copy(); P[0, :3, 3] = [1.0, 0.0, 0.0]
    >>> rigid_skin([[0.0, 2.0, 0.0]], [0], B, P)
    array([[1., 2., 0.]])

    Taught in: chapters/07_skinning.ipynb
    """
    v = _check_vertices("rest_vertices", rest_vertices)
    M = skinning_matrices(rest_transforms, pose_transforms)
    j = _check_indices("joints", joints, (v.shape[0],), M.shape[0])
    with np.errstate(over="ignore", invalid="ignore"):
        out = _apply(_flat(M)[j], v)
    return _finite_result(out, "`rest_vertices` and the transforms")


def linear_blend_skin(
    rest_vertices: npt.ArrayLike,
    weights: npt.ArrayLike,
    indices: npt.ArrayLike | None,
    rest_transforms: npt.ArrayLike,
    pose_transforms: npt.ArrayLike,
) -> np.ndarray:
    """Smooth (linear blend) skinning: v' = Σ_k w_k M_{j_k} v, vectorised over vertices.

    .. math::

        \\mathbf{v}' = \\Big(\\sum_k w_{vk} M_{j_{vk}}\\Big) \\mathbf{v}, \\qquad
        M_j = P_j B_j^{-1}

    The blended matrix of every vertex is one sparse (V x J) by dense (J x 12) product,
    then applied to the vertex. Weights are used as given: normalised weights (rows summing
    to 1) keep the rest pose fixed; others scale the mesh about the origin, which is what
    the chapter's remark on normalisation is about (see :func:`normalize_weights`).

    Parameters
    ----------
    rest_vertices : array-like, shape (V, 3)
    weights : array-like, shape (V, K)
        Non-negative weights of each vertex's K influences (K = 4 is usual); or, with
        ``indices=None``, one column per joint, shape (V, J).
    indices : array-like of int, shape (V, K), or None
        Joint of each influence (repeats allowed; a zero weight ignores its index).
    rest_transforms, pose_transforms : array-like, shape (J, 4, 4)
        See :func:`skinning_matrices`.

    Returns
    -------
    ndarray, shape (V, 3)

    Raises
    ------
    ValueError
        Wrong shapes, NaN or complex values, negative weights, a row of weights summing to
        zero (or past the largest float), joint indices out of range, bad transforms, or a
        blend that overflows.

    References
    ----------
    Magnenat-Thalmann, N., Laperrière, R. & Thalmann, D. (1988). Joint-dependent local
    deformations for hand animation and object grasping. Graphics Interface '88.
    Lewis, J. P., Cordner, M. & Fong, N. (2000). Pose space deformation. SIGGRAPH 2000
    (the collapsing elbow and candy-wrapper artefacts).

    Examples
    --------
    >>> B = np.stack([np.eye(4), np.eye(4)])
    >>> P = B.copy(); P[1, :3, 3] = [2.0, 0.0, 0.0]
    >>> linear_blend_skin([[0.0, 1.0, 0.0]], [[0.5, 0.5]], [[0, 1]], B, P)
    array([[1., 1., 0.]])

    Taught in: chapters/07_skinning.ipynb
    """
    v = _check_vertices("rest_vertices", rest_vertices)
    M = skinning_matrices(rest_transforms, pose_transforms)
    n_joints = M.shape[0]
    w = _check_weights(weights, v.shape[0])
    flat = _flat(M)
    if indices is None:
        if w.shape[1] != n_joints:
            raise ValueError(
                f"`weights` without `indices` must have one column per joint "
                f"({n_joints}); got shape {w.shape}"
            )
        blended = w @ flat
    else:
        idx = _check_indices("indices", indices, w.shape, n_joints)
        V, K = w.shape
        indptr = np.arange(0, V * K + 1, K, dtype=np.int32 if V * K < 2**31 else np.int64)
        W = scipy.sparse.csr_array((w.ravel(), idx.ravel(), indptr), shape=(V, n_joints))
        blended = W @ flat
    with np.errstate(over="ignore", invalid="ignore"):
        out = _apply(blended, v)
    return _finite_result(out, "`rest_vertices`, `weights` and the transforms")


def normalize_weights(weights: npt.ArrayLike) -> np.ndarray:
    """Weights divided by their row sums, so each vertex's weights add up to one.

    Raises
    ------
    ValueError
        Not 2-D, NaN, negative weights, or a row summing to zero.

    Taught in: chapters/07_skinning.ipynb
    """
    w = _check_weights(weights)
    return w / w.sum(axis=1, keepdims=True)  # the sums are finite and positive: checked


def dense_weights(weights: npt.ArrayLike, indices: npt.ArrayLike, n_joints: int) -> np.ndarray:
    """Weights (V, K) with indices (V, K) spread into one column per joint, shape (V, n_joints).

    Column j is joint j's weight at every vertex, ready to show as vertex colours.
    Repeated indices in a row add up.

    Raises
    ------
    ValueError
        Bad weights or indices, or ``n_joints`` not an integer in [1,
        :data:`sandbox.kinematics.skeleton.MAX_JOINTS`] (checked before the table is allocated).

    Taught in: chapters/07_skinning.ipynb
    """
    w = _check_weights(weights)
    n_joints = check_int(
        "n_joints",
        n_joints,
        low=1,
        high=_skeleton.MAX_JOINTS,
        hint=" (the largest skeleton); raise sandbox.kinematics.skeleton.MAX_JOINTS on "
        "purpose if you need more",
    )
    idx = _check_indices("indices", indices, w.shape, n_joints)
    out = np.zeros((w.shape[0], n_joints))
    np.add.at(out, (np.arange(w.shape[0])[:, None], idx), w)
    return out


def point_segment_distance(
    points: npt.ArrayLike, starts: npt.ArrayLike, ends: npt.ArrayLike
) -> np.ndarray:
    """Distance from every point to every segment [start, end], shape (V, m).

    A segment of zero length is a point. Lengths are taken without squaring, so huge and
    tiny coordinates give exact distances.

    Raises
    ------
    ValueError
        Wrong shapes, NaN or complex values, or points and segments so far apart that
        their differences overflow.

    Taught in: chapters/07_skinning.ipynb
    """
    p = _check_vertices("points", points)
    a = as_finite_array("starts", starts, ndim=2, last_axis=3)
    b = as_finite_array("ends", ends, ndim=2, last_axis=3)
    if a.shape != b.shape:
        raise ValueError(
            f"`starts` and `ends` must have the same shape; got {a.shape} and {b.shape}"
        )
    with np.errstate(over="ignore", invalid="ignore"):
        ab = b - a
        length = row_norms_scaled(ab)  # no squares: huge and tiny coordinates stay finite
        unit = ab / np.where(length > 0, length, 1.0)[:, None]
        ap = p[:, None, :] - a[None, :, :]
        # parameter of the closest point, t = (ap . u) / |ab|, clipped to the segment
        t = np.einsum("vmi,mi->vm", ap, unit) / np.where(length > 0, length, 1.0)
        t = np.clip(np.nan_to_num(t, nan=0.0), 0.0, 1.0)
        closest = a[None] + t[..., None] * ab[None]
        out = row_norms_scaled(p[:, None, :] - closest)
    if not np.isfinite(out).all():
        raise ValueError(
            "`points`, `starts` and `ends` must be closer together than about "
            "1.8e308 (their differences overflow); scale them down"
        )
    return out


def bone_distances(
    skeleton: Skeleton, vertices: npt.ArrayLike, pose: npt.ArrayLike | None = None
) -> np.ndarray:
    """Distance from each vertex to each joint's bone(s), shape (V, n_joints).

    Joint j's bones are the segments from j to each of its children, in ``pose`` (default:
    the rest pose). A joint with no child (an end site) owns no bone: its column is inf,
    so it never receives weight.

    Taught in: chapters/07_skinning.ipynb
    """
    skeleton = check_skeleton("skeleton", skeleton)
    v = _check_vertices("vertices", vertices)
    theta = skeleton.rest_pose() if pose is None else skeleton.check_pose(pose)
    if theta.ndim != 1:
        raise ValueError(
            f"`pose` must be one pose of shape ({skeleton.n_dof},); got shape {theta.shape}"
        )
    origins = forward_kinematics_vectorized(skeleton, theta)[:, :3, 3]
    parents, children = skeleton.bones[:, 0], skeleton.bones[:, 1]
    out = np.full((v.shape[0], skeleton.n_joints), np.inf)
    if parents.size:
        d = point_segment_distance(v, origins[parents], origins[children])
        for k, j in enumerate(parents):
            np.minimum(out[:, j], d[:, k], out=out[:, j])
    return out


def _check_distances(distances: npt.ArrayLike) -> np.ndarray:
    try:
        raw = np.asarray(distances)
        if raw.dtype.kind not in "biuf":
            raise TypeError
        D = np.array(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        what = "real" if np.iscomplexobj(distances) else "numeric"
        raise ValueError(f"`distances` must be {what}; got {distances!r}") from exc
    if D.ndim != 2 or D.shape[1] == 0:
        raise ValueError(f"`distances` must have shape (V, J) with J >= 1; got shape {D.shape}")
    if np.isnan(D).any():
        i, j = (int(x) for x in np.argwhere(np.isnan(D))[0])
        raise ValueError(f"`distances` must not contain NaN; got NaN at index ({i}, {j})")
    if (D < 0).any():
        i, j = (int(x) for x in np.argwhere(D < 0)[0])
        raise ValueError(f"`distances` must be non-negative; got {D[i, j]:g} at index ({i}, {j})")
    unbound = ~np.isfinite(D).any(axis=1)
    if unbound.any():
        raise ValueError(
            f"every vertex needs one finite distance; row {int(np.argmax(unbound))} "
            "is all inf (no bone)"
        )
    return D


def nearest_joint(distances: npt.ArrayLike) -> np.ndarray:
    """For rigid skinning: the joint whose bone is nearest each vertex, shape (V,).

    Parameters
    ----------
    distances : array-like, shape (V, J)
        From :func:`bone_distances` (inf for joints without a bone).

    Taught in: chapters/07_skinning.ipynb
    """
    return np.argmin(_check_distances(distances), axis=1)


def distance_weights(
    distances: npt.ArrayLike,
    falloff: float,
    max_influences: int = 4,
    normalize: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """Smooth-skinning weights from distances to bones, with at most ``max_influences`` each.

    The nearest bone gets weight 1; a bone farther by an excess δ = d - d_min gets

    .. math::

        w = S(1 - \\delta / \\text{falloff}), \\qquad S(x) = 3x^2 - 2x^3 \\text{ on } [0, 1]

    so only bones within ``falloff`` of the nearest one share a vertex, and the weights
    vary smoothly across the blend zone around a joint (where two bones are equally near,
    they share it half and half). ``falloff = 0`` gives rigid skinning.

    Parameters
    ----------
    distances : array-like, shape (V, J)
        Vertex-to-bone distances (:func:`bone_distances`); inf for joints without a bone.
    falloff : float
        Width of the blend zone in world units (>= 0).
    max_influences : int
        K, the number of (joint, weight) pairs kept per vertex (the largest weights).
    normalize : bool
        Divide each row by its sum (the usual choice); False keeps the raw falloff values,
        which add up to more than one in the blend zones.

    Returns
    -------
    weights : ndarray, shape (V, K)
        Sorted largest first; K = min(max_influences, J).
    indices : ndarray of int, shape (V, K)
        Joint of each weight.

    Raises
    ------
    ValueError
        NaN, complex or negative distances, a vertex with no finite distance, a negative
        falloff, ``max_influences`` not an integer >= 1, ``normalize`` not a bool.

    Examples
    --------
    >>> w, j = distance_weights([[0.0, 0.0, np.inf], [0.0, 1.0, np.inf]], falloff=0.5)
    >>> w.round(3), j[:, 0]
    (array([[0.5, 0.5, 0. ],
           [1. , 0. , 0. ]]), array([0, 0]))

    Taught in: chapters/07_skinning.ipynb
    """
    D = _check_distances(distances)
    falloff = check_positive("falloff", falloff, strict=False)
    max_influences = check_int("max_influences", max_influences, low=1)
    normalize = check_flag("normalize", normalize)
    excess = D - D.min(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", over="ignore"):  # inf / falloff: far beyond the zone
        raw = (excess == 0).astype(float) if falloff == 0 else smoothstep(1.0 - excess / falloff)
    raw[~np.isfinite(D)] = 0.0
    K = min(int(max_influences), D.shape[1])
    order = np.ascontiguousarray(np.argsort(-raw, axis=1, kind="stable")[:, :K])
    w = np.take_along_axis(raw, order, axis=1)
    if normalize:
        w = w / w.sum(axis=1, keepdims=True)
    return w, order


def corrective_bulge(
    deformed: npt.ArrayLike,
    rest_vertices: npt.ArrayLike,
    rest_center: npt.ArrayLike,
    center: npt.ArrayLike,
    radius: float,
    strength: float = 1.0,
) -> np.ndarray:
    """A simple corrective deformer: push skin that collapsed towards a joint back out.

    Linear blending pulls the skin around a bent joint towards the joint's centre. For a
    vertex at rest distance r0 from the centre (rest position ``rest_center``) and current
    distance r < r0 from the centre (``center``, after the bend), this moves it outward
    along its direction from the centre by

    .. math::

        \\Delta = \\text{strength}\\; S\\!\\left(2 - \\frac{2 r_0}{\\text{radius}}\\right)\\,
        \\max(r_0 - r, 0), \\qquad S(x) = 3x^2 - 2x^3 \\text{ clipped to } [0, 1]

    so ``strength = 1`` restores the rest distance within ``radius / 2`` of the joint (make
    that reach the skin: at least the limb's thickness), fading out smoothly at ``radius``;
    more than 1 makes a bulge, in the spirit of the chapter's flexors. Vertices that did not
    move closer (including the whole rest pose) are left exactly as they are.

    Parameters
    ----------
    deformed : array-like, shape (V, 3)
        Skinned vertices (for example from :func:`linear_blend_skin`).
    rest_vertices : array-like, shape (V, 3)
        The same vertices in the rest pose.
    rest_center, center : array-like, shape (3,)
        The joint's world position at rest and now.
    radius : float
        Reach of the corrective around the joint (world units, > 0).
    strength : float
        Non-negative gain; 1 restores, 0 does nothing.

    Returns
    -------
    ndarray, shape (V, 3)

    Raises
    ------
    ValueError
        Wrong shapes, NaN or complex values, a non-positive radius, a negative strength, or
        a strength so large that the corrected vertices overflow.

    Taught in: chapters/07_skinning.ipynb
    """
    d = _check_vertices("deformed", deformed)
    v = _check_vertices("rest_vertices", rest_vertices)
    if d.shape != v.shape:
        raise ValueError(
            f"`deformed` and `rest_vertices` must have the same shape; got {d.shape} and {v.shape}"
        )
    c0 = as_finite_array("rest_center", rest_center, ndim=1, last_axis=3)
    c = as_finite_array("center", center, ndim=1, last_axis=3)
    radius = check_positive("radius", radius)
    strength = check_positive("strength", strength, strict=False)
    with np.errstate(over="ignore", invalid="ignore"):
        r0 = row_norms_scaled(v - c0)  # no squares: huge coordinates do not overflow
        offset = d - c
        r = row_norms_scaled(offset)
        push = strength * smoothstep(2.0 - 2.0 * (r0 / radius)) * np.maximum(r0 - r, 0.0)
        push[r < 1e-12] = 0.0  # no direction to push along
        out = d + (push / np.where(r < 1e-12, 1.0, r))[:, None] * offset
    if not np.isfinite(out).all():
        raise ValueError(
            "the corrected vertices overflow (beyond about 1.8e308): `strength` and "
            "the vertex coordinates are too large together"
        )
    return out


@dataclass(frozen=True)
class TubeArm:
    """A tube-shaped arm mesh bound to a shoulder-elbow-wrist skeleton.

    Attributes
    ----------
    skeleton : Skeleton
        Joints "shoulder" (ball, at the origin), "elbow" (revolute about z: a positive angle
        lifts the forearm towards +y, 0 to 150°), "wrist" (ball; its x angle twists the hand
        about the bone, ±180°) and the end site "hand". The arm lies along +x at rest.
    rest_vertices : ndarray, shape (V, 3)
        Rings of ``sides`` vertices around the x axis, plus one centre vertex per end cap.
    faces : ndarray of int, shape (F, 3)
        Triangles, counter-clockwise seen from outside (outward normals).
    rest_pose : ndarray, shape (n_dof,)
        All zeros: the pose the mesh was modelled in.
    rest_transforms : ndarray, shape (J, 4, 4)
        World transforms of the joints in the rest pose (the bind pose).
    axial : ndarray, shape (V,)
        Distance of each vertex along the arm from the shoulder (for colouring and tests).

    Make poses with ``arm.skeleton.make_pose({"elbow": 1.2, "wrist": [3.0, 0, 0]})``.
    """

    skeleton: Skeleton
    rest_vertices: np.ndarray
    faces: np.ndarray
    rest_pose: np.ndarray
    rest_transforms: np.ndarray
    axial: np.ndarray


def tube_arm(
    lengths: npt.ArrayLike = (0.30, 0.27, 0.10),
    radius: float = 0.05,
    sides: int = 16,
    spacing: float = 0.015,
) -> TubeArm:
    """Build a capped tube along +x over an upper arm, a forearm and a hand.

    Parameters
    ----------
    lengths : array-like, shape (3,)
        Upper arm, forearm and hand lengths (world units; default metres).
    radius : float
        Tube radius.
    sides : int
        Vertices around each ring (>= 3).
    spacing : float
        Largest distance between rings along the arm; rings fall on every joint.

    Returns
    -------
    TubeArm

    Raises
    ------
    ValueError
        Non-positive sizes, lengths above :data:`sandbox.kinematics.skeleton.MAX_OFFSET`,
        ``sides`` not an integer >= 3, or a mesh above :data:`MAX_TUBE_VERTICES` (counted
        before anything is allocated).

    Examples
    --------
    >>> arm = tube_arm()
    >>> arm.rest_vertices.shape, arm.skeleton.names
    ((754, 3), ('shoulder', 'elbow', 'wrist', 'hand'))

    Taught in: chapters/07_skinning.ipynb
    """
    L = as_finite_array("lengths", lengths, ndim=1)
    if L.shape != (3,) or (L <= 0).any():
        raise ValueError(f"`lengths` must be three positive numbers; got {L.tolist()}")
    if L.max() > _skeleton.MAX_OFFSET:
        raise ValueError(
            f"`lengths` must be at most {_skeleton.MAX_OFFSET:g} "
            f"(sandbox.kinematics.skeleton.MAX_OFFSET); got {L.max():g}"
        )
    radius = check_positive("radius", radius)
    spacing = check_positive("spacing", spacing)
    try:
        sides = check_int("sides", sides, low=3)
    except ValueError:
        raise ValueError(f"`sides` must be an integer >= 3; got {sides!r}") from None
    with np.errstate(over="ignore"):
        rings = np.maximum(np.ceil(L / spacing), 1.0)  # floats: counted before any cast
    total = (float(rings.sum()) + 1.0) * sides + 2.0
    if not total <= MAX_TUBE_VERTICES:
        shown = f"{int(total):,}" if np.isfinite(total) and total < 1e18 else f"{total:.3g}"
        raise ValueError(
            f"a tube of {shown} vertices exceeds the limit {MAX_TUBE_VERTICES:,}; "
            "use a larger `spacing` or fewer `sides`, or raise "
            "sandbox.kinematics.skinning.MAX_TUBE_VERTICES on purpose"
        )
    vertices, faces = _tube_mesh(L, rings.astype(int), radius, sides)
    skeleton = _arm_skeleton(L)
    rest_pose = skeleton.rest_pose()
    rest_transforms = forward_kinematics_vectorized(skeleton, rest_pose)
    return TubeArm(skeleton, vertices, faces, rest_pose, rest_transforms, vertices[:, 0].copy())


def _tube_mesh(
    L: np.ndarray, counts: np.ndarray, radius: float, sides: int
) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (rings of ``sides`` around the x axis, ``counts`` rings per part, then the two
    cap centres) and outward triangles of a capped tube over the parts of lengths ``L``."""
    starts = np.concatenate([[0.0], np.cumsum(L)[:-1]])
    x = np.concatenate(
        [
            s + np.linspace(0.0, length, c, endpoint=False)
            for s, length, c in zip(starts, L, counts, strict=True)
        ]
        + [[L.sum()]]
    )
    phi = 2 * np.pi * np.arange(sides) / sides
    rings = np.stack(
        np.broadcast_arrays(x[:, None], radius * np.cos(phi), radius * np.sin(phi)), axis=-1
    ).reshape(-1, 3)
    vertices = np.vstack([rings, [[0.0, 0.0, 0.0]], [[L.sum(), 0.0, 0.0]]])
    n_rings = x.size
    r, s = np.meshgrid(np.arange(n_rings - 1), np.arange(sides), indexing="ij")
    a = r * sides + s
    b = r * sides + (s + 1) % sides
    c, d = b + sides, a + sides
    side_faces = np.concatenate(
        [np.stack([a, b, d], axis=-1).reshape(-1, 3), np.stack([b, c, d], axis=-1).reshape(-1, 3)]
    )
    first, last = n_rings * sides, n_rings * sides + 1
    ring0 = np.arange(sides)
    ringN = (n_rings - 1) * sides + ring0
    cap0 = np.stack([np.full(sides, first), (ring0 + 1) % sides, ring0], axis=-1)
    capN = np.stack(
        [np.full(sides, last), ringN, (n_rings - 1) * sides + (ring0 + 1) % sides], axis=-1
    )
    faces = np.vstack([side_faces, cap0, capN]).astype(np.int64)

    return vertices, faces


def _arm_skeleton(L: np.ndarray) -> Skeleton:
    """Shoulder (ball), elbow (revolute about z, 0 to 150°), wrist (ball) and hand, along +x."""
    return Skeleton(
        ["shoulder", "elbow", "wrist", "hand"],
        [None, "shoulder", "elbow", "wrist"],
        [[0.0, 0.0, 0.0], [L[0], 0.0, 0.0], [L[1], 0.0, 0.0], [L[2], 0.0, 0.0]],
        joint_types=["ball", "revolute", "ball", "fixed"],
        axes={"elbow": (0.0, 0.0, 1.0)},
        limits={
            "elbow": (0.0, np.deg2rad(150)),
            "wrist": [(-np.pi, np.pi), (-1.0, 1.0), (-1.0, 1.0)],
        },
    )
