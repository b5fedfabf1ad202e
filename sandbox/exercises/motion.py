"""Checkers for the motion-control chapter's exercises: the chord-length table s(u_i), and
u(s) by searching that table and interpolating linearly.

Taught in: chapters/03_motion_control.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..motion.arclength import ArcLengthTable
from .checking import CheckResult, call_student, check_arguments, first_difference

__all__ = ["check_chord_table", "check_u_of_s"]


class _Polynomial:
    """A random cubic space curve (the curve protocol of sandbox.motion.arclength)."""

    def __init__(self, rng: np.random.Generator, dim: int) -> None:
        self.c = rng.normal(size=(4, dim))

    def __call__(self, u):
        u = np.asarray(u, dtype=float)[:, None]
        return self.c[0] + u * (self.c[1] + u * (self.c[2] + u * self.c[3]))

    def derivative(self, u):
        u = np.asarray(u, dtype=float)[:, None]
        return self.c[1] + u * (2 * self.c[2] + 3 * u * self.c[3])


def _tables(rng: np.random.Generator, cases: int):
    for case in range(cases):
        curve = _Polynomial(rng, dim=int(rng.integers(2, 4)))
        n = int(rng.integers(2, 40)) if case else 2  # the first case: a single chord
        yield case, rng, ArcLengthTable(curve, 0.0, 1.0, n, method="chord")


def check_chord_table(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(points) -> s_nodes`` with the chord-length table (§17.2.1).

    ``points`` has shape (n, d): a curve sampled at n equal steps of u; the answer has
    shape (n,), the length of the polyline from the first point to each point, starting
    at 0. Compared with ``ArcLengthTable(..., method="chord").s_nodes`` on random cubics.
    """
    cases, rng = check_arguments(fn, cases, seed)
    for case, _rng, table in _tables(rng, cases):
        points = np.asarray(table.curve(table.u_nodes))
        got, failure = call_student(fn, points)
        if failure is not None:
            return failure
        where = first_difference(got, table.s_nodes)
        if where == "shape":
            return CheckResult(
                False,
                f"return one arc length per point, shape "
                f"({points.shape[0]},); got shape {got.shape}",
            )
        if where is not None:
            i = where[0]
            hint = " The table starts at s = 0 for the first point." if i == 0 else ""
            n, d = points.shape
            return CheckResult(
                False,
                f"case {case} ({n} points in {d}D): at point {i} you give "
                f"{got[i]:.6g}, expected {table.s_nodes[i]:.6g}.{hint}",
            )
    return CheckResult(True, f"your chord table matches on {cases} random curves.")


def check_u_of_s(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(u_nodes, s_nodes, s) -> u`` with the table lookup of the core.

    ``u_nodes`` and ``s_nodes`` have shape (n,) (s_nodes strictly increasing from 0),
    ``s`` shape (m,) in [0, s_nodes[-1]]: find the interval with s_nodes[i] <= s <=
    s_nodes[i + 1] and interpolate u linearly there. The queries include s = 0, the
    total length and the nodes themselves, where off-by-one searches go wrong.
    Compared with :meth:`sandbox.motion.arclength.ArcLengthTable.u` (no Newton refinement).
    """
    cases, rng = check_arguments(fn, cases, seed)
    for case, case_rng, table in _tables(rng, cases):
        u_nodes, s_nodes = np.array(table.u_nodes), np.array(table.s_nodes)
        s = np.concatenate(
            [[0.0, table.length], s_nodes[1:-1], case_rng.uniform(0.0, table.length, 25)]
        )
        got, failure = call_student(fn, u_nodes, s_nodes, s)
        if failure is not None:
            return failure
        expected = table.u(s)
        where = first_difference(got, expected)
        if where == "shape":
            return CheckResult(False, f"return one u per s, shape {s.shape}; got shape {got.shape}")
        if where is not None:
            i = where[0]
            at = (
                " (s = 0)"
                if s[i] == 0
                else " (the total length)"
                if s[i] == table.length
                else " (exactly on a table entry)"
                if np.isin(s[i], s_nodes)
                else ""
            )
            return CheckResult(
                False,
                f"case {case} ({u_nodes.size} entries): for s = "
                f"{s[i]:.6g}{at} you give u = {got[i]:.6g}, expected "
                f"{expected[i]:.6g}.",
            )
    return CheckResult(
        True,
        f"your u(s) lookup matches the core on {cases} random tables, ends "
        "and table entries included.",
    )
