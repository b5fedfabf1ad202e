"""Colliders: solids that particles bounce off, and how far a step may go (§17.7).

A collider finds the particles that ended a step inside it, puts them back outside and
reflects their inward normal velocity with a coefficient of restitution e (the normal speed
after the bounce is e times the speed before), damping the tangential velocity by
``friction``. :class:`PlaneCollider` bounds a half-space (the ground); :class:`SphereCollider`
a ball.

Tunnelling bounds: detection is discrete, at the end of each step, and a particle found
inside a ball is pushed to the *nearest* surface point. One aimed at the centre that moves
more than the radius R in a step can be found past the centre and leave by the far side
(``max_step`` = R); one that moves more than the diameter 2R can jump the ball with no end
position inside (``thickness`` = 2R). ``SphereCollider(continuous=True)`` tests each step's
whole segment instead. A half-space has no far side: both bounds are infinite for a plane.

Conventions: y up, seconds; unit normals point to the free side; restitution and friction
in [0, 1]; coordinates and radii finite, of magnitude at most 1e100. The collision pass of a
step, in place on blocks of the particle system's storage, is in the system's kernel
(:mod:`sandbox.particles._kernel`); here are the colliders, their signed distances and the
tunnelling bounds.

References
----------
Reeves, W. T. (1983). Particle systems - a technique for modeling a class of fuzzy
objects. ACM Transactions on Graphics 2(2), 91-108.

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..checks import check_flag
from ..vectors import (
    bounded_in_range,
    bounded_positive,
    check_points,
    check_unit,
    check_vec3,
    row_norms,
)

__all__ = ["PlaneCollider", "SphereCollider"]


@dataclass(frozen=True, eq=False, init=False)
class PlaneCollider:
    """A solid half-space behind a plane (the ground): particles bounce off its face.

    A particle found at signed distance d < 0 is mirrored to -e d and its normal velocity
    v_n < 0 becomes -e v_n; the tangential velocity of a bouncing particle is scaled by
    (1 - friction). A half-space has no far side to come out of, so no step is too long
    for it: ``thickness`` and ``max_step`` are infinite.
    """

    point: np.ndarray
    normal: np.ndarray
    restitution: float
    friction: float

    thickness = math.inf  # a half-space cannot be tunnelled through
    max_step = math.inf

    def __init__(
        self,
        point: npt.ArrayLike = (0.0, 0.0, 0.0),
        normal: npt.ArrayLike = (0.0, 1.0, 0.0),
        restitution: float = 0.5,
        friction: float = 0.0,
    ) -> None:
        object.__setattr__(self, "point", check_vec3("point", point))
        object.__setattr__(self, "normal", check_unit("normal", normal))
        object.__setattr__(self, "restitution", bounded_in_range("restitution", restitution, 0, 1))
        object.__setattr__(self, "friction", bounded_in_range("friction", friction, 0, 1))

    def signed_distance(self, p: npt.ArrayLike) -> np.ndarray:
        """Distance of points p (n, 3) from the plane, negative behind it; shape (n,).

        Examples
        --------
        >>> PlaneCollider((0, 1, 0), (0, 1, 0)).signed_distance([[0.0, 3.0, 0.0]]).tolist()
        [2.0]
        """
        return (check_points("p", p) - self.point) @ self.normal


@dataclass(frozen=True, eq=False, init=False)
class SphereCollider:
    """A solid ball that particles bounce off.

    Discrete (default): a particle found inside at depth δ = R - |p - c| is put back at
    R + e δ along its radius and its inward normal velocity reflected with restitution e.
    The push goes to the *nearest* surface point, so a particle that went past the centre
    in one step comes out of the far side: a step longer than the radius R (``max_step``)
    can already let a particle fired at the centre through, and one longer than the
    diameter 2R (``thickness``) can jump the ball with no end point inside.
    ``continuous=True`` tests the straight path of each step instead, so a particle that
    crossed the ball between two steps still bounces where it first touched (no
    tunnelling; it costs a few more array passes).
    """

    center: np.ndarray
    radius: float
    restitution: float
    friction: float
    continuous: bool

    def __init__(
        self,
        center: npt.ArrayLike = (0.0, 0.0, 0.0),
        radius: float = 1.0,
        restitution: float = 0.5,
        friction: float = 0.0,
        continuous: bool = False,
    ) -> None:
        object.__setattr__(self, "center", check_vec3("center", center))
        object.__setattr__(self, "radius", bounded_positive("radius", radius))
        object.__setattr__(self, "continuous", check_flag("continuous", continuous))
        object.__setattr__(self, "restitution", bounded_in_range("restitution", restitution, 0, 1))
        object.__setattr__(self, "friction", bounded_in_range("friction", friction, 0, 1))

    @property
    def thickness(self) -> float:
        """The ball's diameter 2R: a longer step can jump it without ending inside."""
        return 2 * self.radius

    @property
    def max_step(self) -> float:
        """Longest move per step that a particle aimed at the centre survives: R (infinite
        for a continuous collider).

        A particle caught inside is pushed to the nearest surface point, which is on the
        side it came from only while it has not passed the centre. A particle entering at
        an angle θ from the inward normal passes the midpoint of its chord after R cos θ,
        so a grazing one can slip out of the far side at any step size, but only sideways.
        """
        return math.inf if self.continuous else self.radius

    def signed_distance(self, p: npt.ArrayLike) -> np.ndarray:
        """Distance of points p (n, 3) from the surface, negative inside; shape (n,).

        Examples
        --------
        >>> SphereCollider((0, 0, 0), 1.0).signed_distance([[0.0, 3.0, 0.0]]).tolist()
        [2.0]
        """
        return row_norms(check_points("p", p) - self.center) - self.radius
