"""Test curves with known arc length, for the motion-control lessons and their checks.

Each curve follows the curve protocol of :mod:`sandbox.motion.arclength`: ``curve(u)`` takes a
scalar or an array (m,) and returns (d,) or (m, d); ``curve.derivative(u)`` returns dp/du
of the same shape. ``s(u)`` gives the exact arc length from u = 0 where a closed form exists.
Each raises ValueError for a ``u`` that is not finite and real, or so large that the point
overflows.

Taught in: chapters/03_motion_control.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_positive

__all__ = ["CircleArc", "CubicBezier", "Helix"]


def _param(u: npt.ArrayLike) -> np.ndarray:
    return as_finite_array("u", u)


def _finite(out: np.ndarray) -> np.ndarray:
    if not np.isfinite(out).all():
        raise ValueError("`u` is too large: the curve's value overflows the floating-point range")
    return out


class Helix:
    """p(u) = (r cos u, r sin u, c u): constant speed sqrt(r^2 + c^2).

    Examples
    --------
    >>> round(float(Helix().s(4 * np.pi)), 6)
    25.906237
    """

    def __init__(self, radius: float = 2.0, pitch: float = 0.5) -> None:
        self.radius = check_positive("radius", radius)
        self.pitch = check_positive("pitch", pitch, strict=False)

    def __call__(self, u: npt.ArrayLike) -> np.ndarray:
        u = _param(u)
        with np.errstate(over="ignore"):
            return _finite(
                np.stack(
                    [self.radius * np.cos(u), self.radius * np.sin(u), self.pitch * u], axis=-1
                )
            )

    def derivative(self, u: npt.ArrayLike) -> np.ndarray:
        u = _param(u)
        return np.stack(
            [-self.radius * np.sin(u), self.radius * np.cos(u), self.pitch + 0 * u], axis=-1
        )

    def s(self, u: npt.ArrayLike) -> np.ndarray:
        """Exact arc length from u = 0: u sqrt(r^2 + c^2)."""
        with np.errstate(over="ignore"):
            return _finite(_param(u) * np.hypot(self.radius, self.pitch))


class CircleArc:
    """A circle of radius r traversed with the uneven angle theta(u) = angle * u^2 (2-D).

    Its speed is zero at u = 0, the hard case for Newton refinement of u(s).
    """

    def __init__(self, radius: float = 1.5, angle: float = 2.0) -> None:
        self.radius = check_positive("radius", radius)
        self.angle = check_positive("angle", angle)

    def __call__(self, u: npt.ArrayLike) -> np.ndarray:
        th = self._angle(_param(u))
        return self.radius * np.stack([np.cos(th), np.sin(th)], axis=-1)

    def derivative(self, u: npt.ArrayLike) -> np.ndarray:
        u = _param(u)
        th = self._angle(u)
        with np.errstate(over="ignore"):
            dth = 2 * self.angle * u
            return _finite(
                self.radius * dth[..., None] * np.stack([-np.sin(th), np.cos(th)], axis=-1)
            )

    def s(self, u: npt.ArrayLike) -> np.ndarray:
        """Exact arc length from u = 0: r * angle * u^2."""
        with np.errstate(over="ignore"):
            return _finite(self.radius * self._angle(_param(u)))

    def _angle(self, u: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore"):
            return _finite(self.angle * u**2)


class CubicBezier:
    """A cubic Bezier curve from four control points P (4, d), for u in [0, 1].

    The default control points (0,0), (0,1), (1,1), (1,0) give a curve of length exactly 2.
    """

    def __init__(
        self, control_points: npt.ArrayLike = ((0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0))
    ):
        P = as_finite_array("control_points", control_points, ndim=2)
        if P.shape[0] != 4:
            raise ValueError(f"`control_points` must hold 4 points; got {P.shape[0]}")
        with np.errstate(over="ignore"):
            bound = 24 * np.abs(P).sum(axis=0)  # above |p(u)| and |p'(u)| on [0, 1]
        if not np.isfinite(bound).all():
            raise ValueError(
                "`control_points` are too large: the curve would overflow the floating-point range"
            )
        self.P = P

    def __call__(self, u: npt.ArrayLike) -> np.ndarray:
        u = _param(u)[..., None]
        v, P = 1 - u, self.P
        with np.errstate(over="ignore", invalid="ignore"):
            return _finite(v**3 * P[0] + 3 * v * v * u * P[1] + 3 * v * u * u * P[2] + u**3 * P[3])

    def derivative(self, u: npt.ArrayLike) -> np.ndarray:
        u = _param(u)[..., None]
        v, P = 1 - u, self.P
        with np.errstate(over="ignore", invalid="ignore"):
            return _finite(
                3 * (v * v * (P[1] - P[0]) + 2 * v * u * (P[2] - P[1]) + u * u * (P[3] - P[2]))
            )
