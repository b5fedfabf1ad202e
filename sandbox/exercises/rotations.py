"""Checkers for the rotations chapter's exercises: quaternion multiplication and slerp.

Quaternions are scalar-first ``[s, x, y, z]`` arrays of shape (4,), as everywhere in the
sandbox. A wrong answer is explained with the first failing case and, where a common
slip explains it (factors swapped, the cross product's sign, no shortest path, nlerp's
timing, a division by sin θ = 0), a hint.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..rotations.interpolation import quat_nlerp, quat_slerp
from ..rotations.quaternion import quat_from_axis_angle, quat_multiply, random_quat
from .checking import CheckResult, call_student, check_arguments

__all__ = ["check_quat_multiply", "check_slerp"]

_BASIS = {"1": [1.0, 0, 0, 0], "i": [0, 1.0, 0, 0], "j": [0, 0, 1.0, 0], "k": [0, 0, 0, 1.0]}


def _fmt(q: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in np.asarray(q, dtype=float) + 0.0) + "]"


def _matches(got: np.ndarray, expected: np.ndarray, atol: float) -> bool:
    return got.shape == expected.shape and bool(np.allclose(got, expected, rtol=0, atol=atol))


def _same_rotation(got: np.ndarray, expected: np.ndarray, atol: float) -> bool:
    """Equal up to the sign: q and -q are the same rotation."""
    return _matches(got, expected, atol) or _matches(got, -expected, atol)


def _product_hint(got: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> str:
    s1, v1, s2, v2 = q1[0], q1[1:], q2[0], q2[1:]
    slips = [
        (
            quat_multiply(q2, q1),
            " You computed q2 q1: the product is not commutative, and "
            "the cross product v1 × v2 changes sign when the factors swap.",
        ),
        (
            np.concatenate([[s1 * s2 + v1 @ v2], s1 * v2 + s2 * v1 + np.cross(v1, v2)]),
            " The scalar part is s1 s2 − v1 · v2 (minus the dot product).",
        ),
        (
            np.concatenate([[s1 * s2 - v1 @ v2], s1 * v2 + s2 * v1]),
            " The vector part needs the cross product v1 × v2 as well.",
        ),
        (q1 * q2, " Multiplying component by component is not the quaternion product."),
    ]
    for candidate, hint in slips:
        if _matches(got, candidate, 1e-9):
            return hint
    return ""


def check_quat_multiply(fn: Callable, cases: int = 25, seed: int = 0) -> CheckResult:
    """Compare ``fn(q1, q2) -> q1 q2`` with :func:`sandbox.rotations.quaternion.quat_multiply`.

    ``fn`` receives two arrays of shape (4,) (scalar first) and returns one. The basis
    products (i j = k, j i = -k, i i = -1 ...) come first, then random quaternions that are
    not unit length (the product is defined for any quaternions).
    """
    cases, rng = check_arguments(fn, cases, seed)
    basis_cases = [(a, b) for a in "ijk" for b in "ijk"] + [("1", "i"), ("k", "1")]
    for case in range(len(basis_cases) + cases):
        if case < len(basis_cases):
            names = basis_cases[case]
            q1, q2 = (np.array(_BASIS[n]) for n in names)
            what = f"{names[0]} {names[1]}"
        else:
            q1, q2 = rng.normal(size=4) * 1.5, rng.normal(size=4) * 1.5
            what = f"q1 = {_fmt(q1)}, q2 = {_fmt(q2)}"
        got, failure = call_student(fn, q1.copy(), q2.copy())
        if failure is not None:
            return failure
        expected = quat_multiply(q1, q2)
        if got.shape != (4,):
            return CheckResult(
                False,
                f"return one quaternion of shape (4,) [s, x, y, z]; "
                f"got an array of shape {got.shape}",
            )
        if not _matches(got, expected, 1e-9):
            return CheckResult(
                False,
                f"case {case} ({what}): you return {_fmt(got)}, expected "
                f"{_fmt(expected)}.{_product_hint(got, q1, q2)}",
            )
    return CheckResult(
        True, f"your product gives i j = k and matches the sandbox on {cases} random pairs."
    )


_TINY_HINT = (
    " For nearly equal keys θ is close to 0: clip q0 · q1 to [-1, 1] before arccos "
    "(rounding can push it just above 1), and where sin θ is tiny use a normalised "
    "linear blend instead of dividing by it."
)


def _slerp_hint(got: np.ndarray, q0, q1, t: float, kind: str) -> str:
    if kind == "opposite" and _same_rotation(got, quat_slerp(q0, q1, t, shortest=False), 1e-7):
        return (
            " Your slerp takes the long way round: when q0 · q1 < 0, use -q1 (the same "
            "rotation) so that the arc is the short one."
        )
    if _matches(got, quat_nlerp(q0, q1, t), 1e-7):
        return (
            " That is nlerp: the right arc but the wrong timing. Slerp weights q0 and q1 by "
            "sin((1 - t)θ)/sin θ and sin(tθ)/sin θ."
        )
    return _TINY_HINT if kind == "tiny" else ""


def check_slerp(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(q0, q1, t) -> q`` with :func:`sandbox.rotations.interpolation.quat_slerp`.

    ``fn`` receives unit quaternions q0, q1 of shape (4,) and a float t in [0, 1] and
    returns the unit quaternion of shape (4,) on the short great arc. Cases: turns about
    one axis, random pairs, pairs with q0 · q1 < 0 (the shortest path must flip q1), and
    nearly equal keys (sin θ close to 0). Answers equal up to the sign count as right:
    q and -q are the same rotation.
    """
    cases, rng = check_arguments(fn, cases, seed)
    t_values = (0.0, 0.25, 0.5, 0.8, 1.0)
    identity = np.array([1.0, 0.0, 0.0, 0.0])
    pairs = [(identity, quat_from_axis_angle([0, 0, 1], 120, degrees=True), "axis")]
    for _ in range(cases):
        q0, q1 = random_quat(rng, 2)
        if q0 @ q1 < 0:
            q1 = -q1
        pairs.append((q0, q1, "random"))
    for _ in range(3):
        q0, q1 = random_quat(rng, 2)
        pairs.append((q0, -q1 if q0 @ q1 > 0 else q1, "opposite"))
    q0 = random_quat(rng)
    pairs.append((q0, quat_slerp(q0, random_quat(rng), 1e-9), "tiny"))
    pairs.append((q0, q0.copy(), "tiny"))
    for case, (q0, q1, kind) in enumerate(pairs):
        for t in t_values:
            got, failure = call_student(fn, q0.copy(), q1.copy(), float(t))
            if failure is not None:
                return CheckResult(
                    False,
                    f"case {case}, t = {t:g}: {failure.message}."
                    + (_TINY_HINT if kind == "tiny" else ""),
                )
            if got.shape != (4,):
                return CheckResult(
                    False, f"return one quaternion of shape (4,); got an array of shape {got.shape}"
                )
            if not np.all(np.isfinite(got)):
                return CheckResult(
                    False, f"case {case}: at t = {t:g} you return {_fmt(got)}." + _TINY_HINT
                )
            expected = quat_slerp(q0, q1, t)
            if not _same_rotation(got, expected, 1e-7):
                return CheckResult(
                    False,
                    f"case {case} (q0 = {_fmt(q0)}, q1 = {_fmt(q1)}): at t = {t:g} you "
                    f"return {_fmt(got)}, expected {_fmt(expected)}."
                    + _slerp_hint(got, q0, q1, t, kind),
                )
    return CheckResult(
        True,
        f"your slerp matches the sandbox on {len(pairs)} pairs at "
        f"t = {', '.join(map(str, t_values))}, including the shortest path "
        "and nearly equal keys.",
    )
