"""Checkers for the keyframing chapter's exercises.

Taught in: chapters/02_keyframing.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..keyframing.track import hermite_segment, printed_tcb_tangents, tcb_tangents
from .checking import CheckResult, call_student, check_arguments, first_difference

__all__ = ["check_hermite_segment", "check_tcb_tangents"]


def _random_cases(rng: np.random.Generator, count: int, uniform_first: int = 3):
    for case in range(count):
        n = int(rng.integers(3, 7))
        if case < uniform_first:
            times = np.arange(n, dtype=float)
        else:
            times = np.cumsum(rng.uniform(0.2, 2.0, n))
        values = rng.normal(size=n)
        tcb = [rng.uniform(-1, 1, n) for _ in range(3)]
        yield case, times, values, tcb


def check_tcb_tangents(fn: Callable, cases: int = 25, seed: int = 0) -> CheckResult:
    """Compare ``fn(times, values, tension, continuity, bias) -> (incoming, outgoing)``
    with :func:`sandbox.keyframing.track.tcb_tangents` at the interior keys.

    ``fn`` receives 1-D arrays of shape (n,) and returns two arrays of shape (n,);
    only entries 1 .. n-2 are compared (the end keys depend on an end condition).
    The first cases have uniformly spaced keys, the later ones uneven spacing.
    """
    cases, rng = check_arguments(fn, cases, seed)
    for case, times, values, (t, c, b) in _random_cases(rng, cases):
        got, failure = call_student(fn, times, values, t, c, b)
        if failure is not None:
            return failure
        if got.ndim != 2 or got.shape[0] != 2 or got.shape[1] != times.shape[0]:
            return CheckResult(
                False,
                f"return (incoming, outgoing), each of shape ({times.shape[0]},); "
                f"got an array of shape {got.shape}",
            )
        expected = np.array(tcb_tangents(times, values, t, c, b, ends="chord"))
        where = first_difference(got[:, 1:-1], expected[:, 1:-1])
        if where is None:
            continue
        side, key = ("incoming", "outgoing")[where[0]], where[1] + 1
        hint = ""
        printed = np.array(printed_tcb_tangents(times, values, t, c, b))
        if first_difference(got[:, 1:-1], printed[:, 1:-1]) is None:
            hint = (
                " Your tangents match the formula as printed in the chapter: check which chord "
                "the (1 + b) factor multiplies (bias near +1 should lean on the left neighbour)."
            )
        elif case >= 3:
            hint = " Uniform keys passed; remember the adjustment for uneven key spacing."
        return CheckResult(
            False,
            f"case {case} (times {np.round(times, 3).tolist()}), key {key}: your {side} tangent is "
            f"{got[where[0], key]:.6g}, expected {expected[where[0], key]:.6g}.{hint}",
        )
    return CheckResult(True, f"your TCB tangents match the core on {cases} random key sets.")


def check_hermite_segment(fn: Callable, cases: int = 25, seed: int = 0) -> CheckResult:
    """Compare ``fn(p0, p1, m0, m1, x) -> values`` with the cubic Hermite segment.

    ``p0, p1`` are end values, ``m0, m1`` end tangents per unit of the segment parameter,
    ``x`` an array of shape (m,) in [0, 1]; the result has shape (m,).
    """
    cases, rng = check_arguments(fn, cases, seed)
    x = np.linspace(0.0, 1.0, 11)
    for case in range(cases):
        p0, p1, m0, m1 = rng.normal(size=4)
        got, failure = call_student(fn, p0, p1, m0, m1, x)
        if failure is not None:
            return failure
        expected = hermite_segment(p0, p1, m0, m1, x)
        where = first_difference(got, expected)
        if where == "shape":
            return CheckResult(
                False, f"return one value per x, shape {x.shape}; got shape {got.shape}"
            )
        if where is not None:
            i = where[0]
            return CheckResult(
                False,
                f"case {case}: at x = {x[i]:g} you return {got[i]:.6g}, "
                f"expected {expected[i]:.6g} (p0={p0:.3g}, p1={p1:.3g}, "
                f"m0={m0:.3g}, m1={m1:.3g}).",
            )
    return CheckResult(True, f"your Hermite segment matches on {cases} random segments.")
