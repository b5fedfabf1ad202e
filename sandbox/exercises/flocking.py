"""Checkers for the flocking chapter's exercises (§17.7).

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..flocking import (
    allocate_acceleration,
    average_urges,
    find_neighbours,
    separation_velocity,
)
from .checking import CheckResult, call_student, check_arguments, first_difference

__all__ = ["check_allocation", "check_separation"]


def check_separation(fn: Callable, cases: int = 12, seed: int = 0) -> CheckResult:
    """Compare ``fn(p, v, separation_radius, speed) -> desired (n, 3)`` with
    :func:`sandbox.flocking.flock.separation_velocity` (every mate visible, no field of view).

    Each mate j closer than r_s pushes boid i along the unit vector from j to i with
    strength ``speed (1 - d / r_s)``; the desired velocity is v plus the pushes.
    """
    cases, rng = check_arguments(fn, cases, seed)
    for case in range(cases):
        n = int(rng.integers(2, 9))
        p = rng.uniform(-1.5, 1.5, (n, 3))
        v = rng.normal(size=(n, 3))
        rs, speed = float(rng.uniform(0.8, 2.0)), float(rng.uniform(0.5, 3.0))
        nb = find_neighbours(p, rs, v, 360.0)
        expected = separation_velocity(p, v, nb, rs, speed)
        got, failure = call_student(fn, p.copy(), v.copy(), rs, speed)
        if failure is not None:
            return failure
        where = first_difference(got, expected, rtol=1e-7, atol=1e-9)
        if where is None:
            continue
        if where == "shape":
            return CheckResult(
                False,
                "return one desired velocity per boid, shape "
                f"{expected.shape}; got shape {got.shape}",
            )
        i = where[0]
        hint = ""
        pushes = expected - v
        if np.allclose(got, v - pushes):
            hint = " Your pushes point the wrong way: away from the mate is p_i - p_j."
        elif np.allclose(got, pushes):
            hint = " You returned only the push: the desired velocity is v plus the push."
        return CheckResult(
            False,
            f"case {case} ({n} boids, r_s={rs:.3f}, speed={speed:.3f}): "
            f"boid {i} should want {np.round(expected[i], 4).tolist()}, "
            f"yours is {np.round(got[i], 4).tolist()}.{hint}",
        )
    return CheckResult(True, f"your separation matches the sandbox on {cases} random flocks.")


def check_allocation(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(requests (u, n, 3), budget) -> acceleration (n, 3)`` with
    :func:`sandbox.flocking.flock.allocate_acceleration`: requests served fully in priority order
    (row 0 first) until the budget of acceleration magnitude runs out, the one that
    exhausts it in part, the rest not at all.
    """
    cases, rng = check_arguments(fn, cases, seed)
    for case in range(cases):
        u, n = int(rng.integers(1, 5)), int(rng.integers(1, 6))
        requests = rng.normal(scale=3.0, size=(u, n, 3))
        if case % 4 == 1:
            requests[0] = 0.0  # an urge with nothing to ask
        budget = 0.0 if case == 2 else float(rng.uniform(0.5, 8.0))
        expected = allocate_acceleration(requests, budget)
        got, failure = call_student(fn, requests.copy(), budget)
        if failure is not None:
            return failure
        where = first_difference(got, expected)
        if where is None:
            continue
        if where == "shape":
            return CheckResult(
                False,
                f"return one acceleration per boid, shape {expected.shape}; got shape {got.shape}",
            )
        i = where[0]
        hint = ""
        norms = np.linalg.norm(got, axis=1)
        if u > 1 and np.allclose(got, average_urges(requests, np.ones(u))):
            hint = " That is plain averaging; hand the budget out in priority order instead."
        elif norms.max() > budget + 1e-9:
            k = int(np.argmax(norms))
            hint = (
                f" Boid {k}'s acceleration has length {norms[k]:.4f}, over the budget {budget:g}."
            )
        return CheckResult(
            False,
            f"case {case} ({u} urges, budget {budget:.3f}): boid {i} "
            f"should get {np.round(expected[i], 4).tolist()}, yours is "
            f"{np.round(got[i], 4).tolist()}.{hint}",
        )
    return CheckResult(
        True,
        f"your allocation matches the sandbox on {cases} random cases "
        "(including an empty budget and an urge with nothing to ask).",
    )
