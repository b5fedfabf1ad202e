"""Checkers for the principles chapter's exercises: smoothstep with its derivative, and
volume-preserving squash-and-stretch scales.

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..principles.easing import EASINGS
from .checking import CheckResult, call_student, check_arguments, check_function, first_difference

__all__ = ["check_smoothstep", "check_squash_scales"]


def check_smoothstep(
    value: Callable, derivative: Callable, samples: int = 101, seed: int = 0
) -> CheckResult:
    """Compare ``value(x)`` and ``derivative(x)`` with smoothstep, f(x) = 3x^2 - 2x^3, on [0, 1].

    ``x`` is an array of shape (m,) in [0, 1] (the ends included, the rest seeded random);
    each function returns shape (m,). The verdict names the first x that differs and says
    whether the ends are right (f(0) = 0, f(1) = 1, f'(0) = f'(1) = 0: slow in, slow out).
    ``samples`` >= 3: the two ends and the middle come first.
    """
    check_function("derivative", derivative)
    samples, rng = check_arguments(
        value, samples, seed, low=3, fn_name="value", cases_name="samples"
    )
    x = np.concatenate([[0.0, 1.0, 0.5], rng.random(samples - 3)])
    reference = EASINGS["smoothstep"]
    for label, fn, expected in (
        ("value", value, reference(x)),
        ("derivative", derivative, reference.derivative(x)),
    ):
        got, failure = call_student(fn, x)
        if failure is not None:
            return failure
        where = first_difference(got, expected)
        if where == "shape":
            return CheckResult(
                False,
                f"your {label} function must return one number per x, shape "
                f"{x.shape}; got shape {got.shape}",
            )
        if where is not None:
            i = where[0]
            hint = ""
            if label == "value" and np.isclose(got[i], x[i]):
                hint = " That is linear timing: smoothstep starts and ends slowly."
            elif label == "derivative" and i < 2:
                hint = " The speed must be 0 at both ends (slow in and slow out)."
            return CheckResult(
                False,
                f"at x = {x[i]:.4g} your {label} is {got[i]:.6g}, expected "
                f"{expected[i]:.6g}.{hint}",
            )
    return CheckResult(
        True,
        f"your smoothstep and its derivative match on {samples} points, "
        "and the motion starts and stops at rest.",
    )


def check_squash_scales(fn: Callable, cases: int = 200, seed: int = 0) -> CheckResult:
    """Check ``fn(k) -> scales``: stretch by k along y, keeping the volume.

    ``k`` has shape (m,), values in (0, 3] (k < 1 is a squash); ``fn`` returns shape (m, 3)
    with s_y = k, s_x = s_z and s_x s_y s_z = 1 to 1e-12: the scales
    :func:`sandbox.principles.squash_stretch` gives for a stretch (or squash) k along y.
    ``cases`` >= 1 stretch factors: 1, 2 and 0.5 first, then seeded random ones.
    """
    cases, rng = check_arguments(fn, cases, seed)
    k = np.concatenate([[1.0, 2.0, 0.5], rng.uniform(0.2, 3.0, max(cases - 3, 0))])[:cases]
    got, failure = call_student(fn, k)
    if failure is not None:
        return failure
    if got.shape != (k.shape[0], 3):
        return CheckResult(
            False,
            f"return one (s_x, s_y, s_z) per k, shape ({k.shape[0]}, 3); got shape {got.shape}",
        )
    volume = got.prod(axis=1)
    bad = np.flatnonzero(np.abs(volume - 1.0) > 1e-12)
    if bad.size:
        i = int(bad[0])
        return CheckResult(
            False,
            f"for k = {k[i]:.4g} your scales {np.round(got[i], 6).tolist()} "
            f"change the volume by a factor {volume[i]:.6g}; it must stay 1 "
            "(what do s_x and s_z have to be if s_y = k?)",
        )
    # with s_y = k and s_x = s_z the volume fixes s_x = 1 / sqrt(k): squash_stretch's scales
    expected = np.column_stack([1 / np.sqrt(k), k, 1 / np.sqrt(k)])
    where = first_difference(got, expected, rtol=1e-9, atol=1e-12)
    if where is not None:
        i, j = where
        return CheckResult(
            False,
            f"for k = {k[i]:.4g} your s_{'xyz'[j]} is {got[i, j]:.6g}, "
            f"expected {expected[i, j]:.6g}; the volume is kept, but the "
            "stretch must be along y and the other two scales equal",
        )
    return CheckResult(
        True, f"your scales keep the volume and match the core on {cases} stretch factors."
    )
