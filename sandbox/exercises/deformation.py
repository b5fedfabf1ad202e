"""Checkers for the deformations chapter's exercises: the Bernstein sum of one lattice point,
a twist about z, the smoothstep attenuation kernel, and one question on composition order.

Each function checker runs hand-picked cases first, then seeded random ones, compares the
student's answer with the core (:mod:`sandbox.deformation`), and explains the first case
that differs, with a hint when the answer matches a common slip (t and u swapped as the
misprinted P(s, u, t) suggests, the binomial left out, a degree one too high; a twist angle
that does not grow with z, turned the wrong way or in degrees; a linear falloff, no clamp
beyond the radius, a distance not divided by the radius). A function that raises, returns
``None``, the wrong shape, NaN or infinity gets a failing result that says so.

Conventions: points are rows (n, 3), components x, y, z; angles in radians; control points
(L+1, M+1, N+1, 3) indexed [i, j, k] along the lattice's edges S, T, U.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from functools import partial
from typing import TypeVar

import numpy as np

from ..deformation.global_deform import bend, compose, twist
from ..deformation.lattice import Lattice
from ..deformation.local import attenuation
from .checking import CheckResult, call_student, check_arguments

__all__ = [
    "check_attenuation",
    "check_bernstein_point",
    "check_composition_order",
    "check_twist",
]

_ATOL = 1e-9
"""Absolute tolerance of a matching answer (the cases' values are of order one)."""

_Case = TypeVar("_Case")


def _cases(fixed: Sequence[_Case], count: int, draw: Callable[[], _Case]) -> Iterator[_Case]:
    """The hand-picked cases, then ``count`` drawn ones (``draw`` uses the seeded generator)."""
    yield from fixed
    for _ in range(count):
        yield draw()


def _show(values: object) -> str:
    """A vector or a number, rounded for a message: (0.5, 1, 0.25)."""
    flat = np.atleast_1d(np.asarray(values, dtype=float)).ravel()
    flat = np.where(np.abs(flat) < 1e-12, 0.0, flat)  # rounding noise of a cos, and no "-0"
    text = ", ".join(f"{x:.4g}" for x in flat)
    return text if flat.size == 1 else f"({text})"


def _answer(
    fn: Callable, args: tuple, size: int, shape: tuple[int, ...], what: str
) -> np.ndarray | CheckResult:
    """Call the student's ``fn(*args)``: its answer reshaped to ``shape``, or a failure.

    The answer must hold ``size`` finite real numbers laid out as ``shape`` (a flat answer
    of the right size is accepted for one point or one number); ``what`` names it in the
    message ("one point (x, y, z)").
    """
    returned: list[object] = []

    def recorded(*a: object) -> object:
        out = fn(*a)
        returned.append(out)
        return out

    got, failure = call_student(recorded, *args)
    if returned and returned[0] is None:
        return CheckResult(
            False, f"your function returned None; it must return {what} (a `return` missing?)"
        )
    if failure is not None:
        return failure
    flat_ok = len(shape) <= 1 and got.size == size
    if got.shape != shape and not flat_ok:
        return CheckResult(
            False, f"your function must return {what}, shape {shape}; got shape {got.shape}"
        )
    got = got.reshape(shape)
    if not np.isfinite(got).all():
        return CheckResult(
            False, f"your function returned NaN or infinity: {_show(got)}; it must return {what}"
        )
    return got


def _matching_hint(got: np.ndarray, slips: list[tuple[Callable[[], object], str]]) -> str:
    """The hint of the first slip whose answer equals ``got`` (each computed on demand)."""
    for slip, hint in slips:
        if np.allclose(
            got, np.reshape(np.asarray(slip(), dtype=float), got.shape), rtol=0, atol=_ATOL
        ):
            return hint
    return ""


# -- the Bernstein sum of one lattice point --------------------------------------------------------
def _tensor_sum(
    stu: np.ndarray, cp: np.ndarray, degree_offset: int = 0, binomial: bool = True
) -> np.ndarray:
    """A slip's Bernstein sum: sum_ijk w_i(s) w_j(t) w_k(u) P_ijk with w_i(x) = C(n, i)
    (1 - x)^(n - i) x^i, n = (number of layers - 1) + ``degree_offset``, i = 0 ... layers - 1;
    ``binomial=False`` leaves C(n, i) out."""
    weights = []
    for x, layers in zip(stu, cp.shape[:3], strict=True):
        n = layers - 1 + degree_offset
        i = np.arange(layers)
        w = (1.0 - x) ** (n - i) * x**i
        if binomial:
            w = w * np.array([math.comb(n, int(k)) for k in i], dtype=float)
        weights.append(w)
    return np.einsum("i,j,k,ijkc->c", *weights, cp)


def _unit_grid(shape: tuple[int, int, int]) -> np.ndarray:
    """The undeformed control points of the unit cube's lattice: P_ijk = (i/L, j/M, k/N)."""
    return Lattice(np.zeros(3), np.eye(3), shape).grid.copy()


def _bernstein_cases() -> list[tuple[np.ndarray, np.ndarray]]:
    """Hand-picked (stu, control points): trilinear, a reproduced grid, a lifted middle
    layer of an uneven lattice, a far corner."""
    trilinear = _unit_grid((2, 2, 2))
    trilinear[1, 1, 1] += 0.5
    uneven = _unit_grid((3, 2, 4))
    uneven[1, :, 2, 1] += 0.5
    tilted = _unit_grid((4, 3, 2)) @ np.array([[1.0, 0.2, 0.0], [0.0, 1.0, 0.3], [0.0, 0.0, 2.0]])
    return [
        (np.array([0.5, 0.5, 0.5]), trilinear),
        (np.array([0.2, 0.3, 0.9]), _unit_grid((3, 3, 3))),
        (np.array([0.5, 0.25, 0.75]), uneven),
        (np.array([1.0, 1.0, 1.0]), tilted),
        (np.array([0.1, 0.6, 0.35]), tilted),
    ]


def check_bernstein_point(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(stu, control_points) -> point`` with the lattice's Bernstein sum.

    ``stu`` has shape (3,): the local coordinates (s, t, u) of one point, each in [0, 1];
    ``control_points`` has shape (L+1, M+1, N+1, 3). ``fn`` returns the deformed point,
    shape (3,):

    .. math::

        P(s, t, u) = \\sum_{i=0}^{L} \\binom{L}{i} (1-s)^{L-i} s^i
                     \\sum_{j=0}^{M} \\binom{M}{j} (1-t)^{M-j} t^j
                     \\sum_{k=0}^{N} \\binom{N}{k} (1-u)^{N-k} u^k \\, P_{ijk}

    with s paired with i, t with j and u with k (the chapter's P(s, u, t) is a misprint).
    The reference is :meth:`sandbox.deformation.Lattice.deform` of the unit-cube lattice
    carrying those control points. Five hand-picked cases come first (trilinear, an
    undeformed grid that must give the point back, an uneven lattice with a lifted layer, a
    far corner), then ``cases`` seeded random lattices of 2 to 4 layers per direction.

    Examples
    --------
    >>> def my_point(stu, P):
    ...     s, t, u = stu
    ...     L, M, N = (n - 1 for n in P.shape[:3])
    ...     B = lambda n, i, x: math.comb(n, i) * (1 - x) ** (n - i) * x**i
    ...     return sum(B(L, i, s) * B(M, j, t) * B(N, k, u) * P[i, j, k]
    ...                for i in range(L + 1) for j in range(M + 1) for k in range(N + 1))
    >>> check_bernstein_point(my_point)
    PASSED: your Bernstein sum matches the lattice on 25 points.

    Taught in: chapters/05_deformations.ipynb
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = _bernstein_cases()

    def draw() -> tuple[np.ndarray, np.ndarray]:
        a, b, c = (int(n) for n in rng.integers(2, 5, 3))
        cp = _unit_grid((a, b, c)) + rng.normal(0.0, 0.2, (a, b, c, 3))
        return rng.uniform(0.0, 1.0, 3), cp

    for stu, cp in _cases(fixed, cases, draw):
        lattice = Lattice(np.zeros(3), np.eye(3), cp.shape[:3])
        lattice.control_points = cp
        expected = lattice.deform(stu[None])[0]
        got = _answer(fn, (stu.copy(), cp.copy()), 3, (3,), "one point (x, y, z)")
        if isinstance(got, CheckResult):
            return got
        if np.allclose(got, expected, rtol=0, atol=_ATOL):
            continue
        hint = _matching_hint(
            got,
            [
                (
                    partial(lattice.deform, stu[None, [0, 2, 1]]),
                    " t and u are swapped: the sums pair s with i, t with j and u with k. "
                    "The chapter's P(s, u, t) is a misprint for P(s, t, u).",
                ),
                (
                    partial(_tensor_sum, stu, cp, binomial=False),
                    " The binomial coefficient is missing: B_i^L(s) = C(L, i) (1 - s)^(L - i) "
                    "s^i (math.comb(L, i)); without it the weights do not sum to one.",
                ),
                (
                    partial(_tensor_sum, stu, cp, degree_offset=1),
                    " The degree is one less than the number of control points: L = "
                    "control_points.shape[0] - 1 (L + 1 points along S), not L + 1.",
                ),
            ],
        )
        L, M, N = lattice.degrees
        return CheckResult(
            False,
            f"for (s, t, u) = {_show(stu)} on a lattice of {L + 1} x {M + 1} x {N + 1} control "
            f"points (degrees L, M, N = {L}, {M}, {N}) the point is {_show(expected)}; yours "
            f"gave {_show(got)}.{hint}",
        )
    return CheckResult(
        True, f"your Bernstein sum matches the lattice on {len(fixed) + cases} points."
    )


# -- a twist about z -------------------------------------------------------------------------------
def _twist_cases() -> list[tuple[np.ndarray, float]]:
    """Hand-picked (points, rate): no twist, a half turn per unit length, a negative rate."""
    bar = np.array(
        [[1.0, 0.0, 0.0], [1.0, 0.0, 0.5], [0.0, 1.0, 1.0], [0.5, -0.5, 2.0], [0.3, 0.4, -0.25]]
    )
    return [(bar, 0.0), (bar, np.pi), (bar[::-1] * [1.0, 2.0, 1.5], -0.8)]


def _rigid_turn(points: np.ndarray, angle: float) -> np.ndarray:
    """The slip of a twist whose angle does not grow with z: every point turned by ``angle``."""
    return twist(points, lambda c: np.full(c.shape, angle), axis="z")


def check_twist(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(points, rate) -> points`` with a twist about the z axis.

    ``points`` has shape (n, 3), ``rate`` is the twist rate k in radians per unit length.
    Each point turns about z by θ = k z, counter-clockwise seen from +z for k > 0:

    .. math::

        x' = x \\cos\\theta - y \\sin\\theta, \\qquad
        y' = x \\sin\\theta + y \\cos\\theta, \\qquad z' = z

    as :func:`sandbox.deformation.twist` computes it (``twist(points, rate, axis="z")``).
    ``fn`` returns the twisted points, shape (n, 3). Three hand-picked bars come first
    (rate 0, a half turn per unit length, a negative rate), then ``cases`` seeded random
    sets of 1 to 12 points with rates in [-2, 2].

    Examples
    --------
    >>> def my_twist(points, rate):
    ...     x, y, z = points.T
    ...     theta = rate * z
    ...     return np.column_stack([x * np.cos(theta) - y * np.sin(theta),
    ...                             x * np.sin(theta) + y * np.cos(theta), z])
    >>> check_twist(my_twist)
    PASSED: your twist matches the core on 23 sets of points.

    Taught in: chapters/05_deformations.ipynb
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = _twist_cases()

    def draw() -> tuple[np.ndarray, float]:
        n = int(rng.integers(1, 13))
        points = rng.uniform([-1.0, -1.0, -2.0], [1.0, 1.0, 2.0], (n, 3))
        return points, float(rng.uniform(-2.0, 2.0))

    for points, rate in _cases(fixed, cases, draw):
        expected = twist(points, rate, axis="z")
        n = points.shape[0]
        got = _answer(fn, (points.copy(), rate), 3 * n, (n, 3), "one row per point")
        if isinstance(got, CheckResult):
            return got
        bad = ~np.isclose(got, expected, rtol=0, atol=_ATOL).all(axis=1)
        if not bad.any():
            continue
        i = int(np.argmax(bad))
        hint = _matching_hint(
            got,
            [
                (
                    partial(_rigid_turn, points, rate),
                    " Every point turned by the same angle: a twist turns each slice by an "
                    "angle proportional to its height, θ = rate · z.",
                ),
                (
                    partial(twist, points, -rate, axis="z"),
                    " The rotation turns the wrong way: for a positive rate, x' = x cos θ - "
                    "y sin θ and y' = x sin θ + y cos θ (counter-clockwise seen from +z).",
                ),
                (
                    partial(twist, points, np.deg2rad(rate), axis="z"),
                    " The rate is already in radians per unit length: do not convert it "
                    "from degrees.",
                ),
                (
                    partial(twist, points, np.rad2deg(rate), axis="z"),
                    " np.cos and np.sin take radians: do not convert the angle to degrees.",
                ),
            ],
        )
        if not hint and not np.allclose(got[:, 2], points[:, 2], rtol=0, atol=_ATOL):
            hint = " A twist about z turns each slice in its own plane: z must not change."
        return CheckResult(
            False,
            f"for rate = {rate:.4g} the point {_show(points[i])} (row {i}) goes to "
            f"{_show(expected[i])}; yours gave {_show(got[i])}.{hint}",
        )
    return CheckResult(True, f"your twist matches the core on {len(fixed) + cases} sets of points.")


# -- the smoothstep attenuation kernel -------------------------------------------------------------
_ATTENUATION_CASES = (
    (0.0, 1.0),
    (0.25, 1.0),
    (1.5, 1.0),
    (0.5, 2.5),
    (1.0, 1.0),
    (2.5, 2.5),
    (0.3, 0.4),
    (1.0, 0.4),
)
"""Hand-picked (distance, radius): the seed, inside, beyond, and a radius other than 1."""


def _falloff_slips(d: float, r: float) -> list[tuple[Callable[[], object], str]]:
    x = d / r
    linear = " That is the linear falloff 1 - d/r: smoothstep's is 1 - (3x^2 - 2x^3), x = d/r."
    return [
        (lambda: max(0.0, 1.0 - x), linear),
        (lambda: 1.0 - x, linear),
        (
            lambda: 1.0 - 3.0 * x**2 + 2.0 * x**3,
            " Beyond the radius the weight must stay 0: clamp x = d/r to [0, 1] (the "
            "polynomial rises again past x = 1).",
        ),
        (
            lambda: float(attenuation(d, 1.0)),
            " Divide the distance by the radius: the kernel is a function of x = d/r.",
        ),
        (
            lambda: 1.0 - 3.0 * d**2 + 2.0 * d**3,
            " Divide the distance by the radius: the kernel is a function of x = d/r "
            "(and clamp x to [0, 1]).",
        ),
        (
            lambda: 1.0 - float(attenuation(d, r)),
            " That is smoothstep itself, 0 at the seed: the weight is 1 - smoothstep(d/r), "
            "1 at the seed and 0 at the radius.",
        ),
    ]


def check_attenuation(fn: Callable, cases: int = 40, seed: int = 0) -> CheckResult:
    """Compare ``fn(distance, radius) -> weight`` with the smoothstep attenuation kernel.

    ``distance`` >= 0 and ``radius`` > 0 are floats; ``fn`` returns one number, the weight
    with which a vertex at that distance follows the seed:

    .. math::

        w = 1 - (3x^2 - 2x^3), \\quad x = \\min(d / r, 1),

    1 at the seed, 0 at and beyond the radius, flat at both ends, as
    :func:`sandbox.deformation.attenuation` computes it with ``kernel="smoothstep"``. Eight
    hand-picked cases come first (the seed, inside, on and beyond the radius, radii other
    than 1), then ``cases`` seeded random ones with radii in [0.2, 5] and distances up to
    1.5 radii.

    Examples
    --------
    >>> def my_weight(distance, radius):
    ...     x = min(distance / radius, 1.0)
    ...     return 1 - (3 * x**2 - 2 * x**3)
    >>> check_attenuation(my_weight)
    PASSED: your attenuation matches the smoothstep kernel on 48 distances.

    Taught in: chapters/05_deformations.ipynb
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = _ATTENUATION_CASES

    def draw() -> tuple[float, float]:
        r = float(rng.uniform(0.2, 5.0))
        return float(rng.uniform(0.0, 1.5 * r)), r

    for d, r in _cases(fixed, cases, draw):
        expected = float(attenuation(d, r, "smoothstep"))
        got = _answer(fn, (d, r), 1, (), "one number, the weight")
        if isinstance(got, CheckResult):
            return got
        if np.isclose(got, expected, rtol=0, atol=_ATOL):
            continue
        hint = _matching_hint(got, _falloff_slips(d, r))
        return CheckResult(
            False,
            f"at distance {d:.4g} with radius {r:.4g} (x = d/r = {d / r:.4g}) the weight is "
            f"{expected:.6g}; yours gave {float(got):.6g}.{hint}",
        )
    return CheckResult(
        True, f"your attenuation matches the smoothstep kernel on {len(fixed) + cases} distances."
    )


# -- composition order -----------------------------------------------------------------------------
_POINT = np.array([[0.0, 1.0, 0.0]])
_OPTIONS = {"a": (0.536, 0.637, 0.344), "b": (0.0, 0.637, 0.637)}
"""The two printed results of the question, rounded to three decimals as printed."""


def _twist_about_y(points: np.ndarray) -> np.ndarray:
    return twist(points, np.pi / 2, axis="y")


def _bend_along_y(points: np.ndarray) -> np.ndarray:
    return bend(points, np.pi / 2)


def _composition_key() -> str:
    """The right answer of :func:`check_composition_order`, computed with the core."""
    twist_first = compose([_twist_about_y, _bend_along_y])(_POINT)[0]
    bend_first = compose([_bend_along_y, _twist_about_y])(_POINT)[0]
    if np.allclose(twist_first, bend_first):
        return "c"
    return next(k for k, v in _OPTIONS.items() if np.allclose(twist_first, v, atol=6e-4))


def check_composition_order(answer: object) -> CheckResult:
    """Check the answer to the question on composition order.

    The question. A bar lies along the y axis; p = (0, 1, 0) is a point on its axis. Two
    deformations of the chapter act on it:

    - ``twist(p, np.pi / 2, axis="y")``: a twist about y at π/2 radians per unit length;
    - ``bend(p, np.pi / 2)``: a bend along y towards z at rate π/2 (the part 0 <= y <= 1 of
      the axis becomes a quarter circle of radius 2/π).

    Applied one after the other, in the two orders, they move p to

    - (a) (0.536, 0.637, 0.344)
    - (b) (0.000, 0.637, 0.637)
    - (c) the same point in both orders.

    Which is "twist then bend", ``compose([twist about y, bend])(p)``? Answer with the
    letter as a string: ``check_composition_order("a")``, ``"b"`` or ``"c"``. (Reason it out
    before computing it with :func:`sandbox.deformation.compose`.)

    Parameters
    ----------
    answer : str
        "a", "b" or "c" (case and surrounding spaces or brackets do not matter).

    Returns
    -------
    CheckResult
        Passed for the right letter; otherwise why, and for anything but a letter, what to
        give.

    Examples
    --------
    >>> check_composition_order("c")
    NOT YET: the order matters here: ...

    Taught in: chapters/05_deformations.ipynb
    """
    letter = answer.strip().strip("()").strip().lower() if isinstance(answer, str) else None
    if letter not in ("a", "b", "c"):
        return CheckResult(
            False, f'answer with one letter as a string, "a", "b" or "c"; got {answer!r}'
        )
    key = _composition_key()
    if letter == key:
        return CheckResult(
            True,
            f"({key}) is twist then bend. The twist leaves points on its axis where they "
            "are, so twisting first hands p to the bend unchanged and it stays in the plane "
            "x = 0; bending first lifts p off the y axis, and the twist then carries it round "
            "that straight axis.",
        )
    if letter == "c":
        return CheckResult(
            False,
            "the order matters here: compose([f, g]) applies f first, and the twist of a bent "
            "bar turns about the straight y axis, not about the bent one. Which of the two "
            "deformations moves a point that lies on the y axis?",
        )
    return CheckResult(
        False,
        f"({letter}) is bend then twist: after the bend p is off the y axis, so the twist "
        "turns it round y and out of the plane x = 0. What does a twist do to a point on its "
        "own axis?",
    )
