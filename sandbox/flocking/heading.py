"""Heading and bank: an orientation for a boid's model from its velocity (§17.7).

A boid is a point with a velocity; to draw it as a bird or a cone it needs an orientation.
:func:`quat_from_heading` turns the model's nose onto the direction of flight and rolls its
top into the turn by the bank angle of a coordinated turn, computed from the sideways part
of the acceleration and g. A boid at rest has no heading and gets the identity.

Conventions: right-handed, y up; velocities and accelerations of shape (n, 3); the model's
own ``forward`` and ``body_up`` axes are given in its frame (orthogonal); quaternions
scalar-first ``[s, x, y, z]``, active rotations body to world (converted to three.js order
only in ``widgets/``).

References
----------
Reynolds, C. W. (1987). Flocks, herds and schools: a distributed behavioral model.
SIGGRAPH '87, Computer Graphics 21(4), 25-34 (banking into turns).

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..rotations.conversions import quat_from_matrix
from ..vectors import (
    bounded_positive,
    bounded_real,
    check_points,
    check_unit,
    row_norms,
    unit_rows,
)

__all__ = ["quat_from_heading"]


def quat_from_heading(
    v: npt.ArrayLike,
    acceleration: npt.ArrayLike | None = None,
    bank: float = 1.0,
    gravity: float = 9.81,
    up: npt.ArrayLike = (0.0, 1.0, 0.0),
    forward: npt.ArrayLike = (0.0, 0.0, 1.0),
    body_up: npt.ArrayLike = (0.0, 1.0, 0.0),
) -> np.ndarray:
    """Orientation quaternions that point a model along its velocity and bank it into turns.

    The model's ``forward`` axis is turned onto v̂ and its ``body_up`` axis onto the world
    ``up`` tilted by the bank angle φ about v̂, as in a coordinated turn:

    .. math::

        \\tan\\varphi = \\frac{\\text{bank}\\; \\mathbf a \\cdot \\hat{\\mathbf r}}{g}, \\qquad
        \\hat{\\mathbf r} = \\frac{\\hat{\\mathbf v} \\times \\mathbf{up}}{|\\hat{\\mathbf v}
        \\times \\mathbf{up}|}

    so a boid accelerating to its right rolls its up axis towards the right (into the turn).

    Parameters
    ----------
    v : array-like, shape (n, 3)
        Velocities. A zero velocity has no heading: that boid gets the identity.
    acceleration : array-like, shape (n, 3), optional
        Accelerations for banking; None gives no bank.
    bank : float
        Gain on the bank angle (0 switches banking off), |bank| <= 1e100.
    gravity : float, > 0
        g in the bank formula.
    up : array-like, shape (3,)
        World up (non-zero). Velocities parallel to it use the world x axis as a stand-in
        (z when they also lie along x).
    forward, body_up : array-like, shape (3,)
        The model's nose and top axes in its own frame (orthogonal). A three.js cone points
        along +y: use forward=(0, 1, 0), body_up=(0, 0, 1).

    Returns
    -------
    ndarray, shape (n, 4)
        Unit quaternions [s, x, y, z] (active rotation, body to world).

    Examples
    --------
    >>> q = quat_from_heading([[1.0, 0.0, 0.0]])  # nose +z turned onto +x: +90 deg about y
    >>> np.round(q, 6).tolist()
    [[0.707107, 0.0, 0.707107, 0.0]]
    """
    v = check_points("v", v)
    a = None if acceleration is None else check_points("acceleration", acceleration, v.shape[0])
    bank = bounded_real("bank", bank)
    g = bounded_positive("gravity", gravity)
    up = check_unit("up", up)
    fb, ub = check_unit("forward", forward), check_unit("body_up", body_up)
    if abs(float(fb @ ub)) > 1e-9:
        raise ValueError(
            f"`forward` and `body_up` must be orthogonal; got {fb.tolist()} and "
            f"{ub.tolist()} (unit)"
        )
    f = unit_rows(v)
    moving = f.any(axis=1)
    right = np.cross(f, up)
    parallel = row_norms(right) < 1e-9
    if parallel.any():  # a stand-in axis that is not along v itself: x, else z
        fp = f[parallel]
        stand_in = np.where(np.abs(fp[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]])
        right[parallel] = np.cross(fp, stand_in)
    right = unit_rows(right)
    top = np.cross(right, f)
    if a is not None and bank != 0:
        phi = np.arctan2(bank * np.einsum("ni,ni->n", a, right), g)
        c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
        top, right = c * top + s * right, c * right - s * top
    world = np.stack([f, top, np.cross(f, top)], axis=-1)  # columns: images of axes
    body = np.stack([fb, ub, np.cross(fb, ub)], axis=-1)
    R = world @ body.T
    R[~moving] = np.eye(3)
    return quat_from_matrix(R)
