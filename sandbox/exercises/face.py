"""Checkers for the facial-animation chapter's exercises.

Taught in: chapters/08_facial_animation.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..face.facs import action_unit_displacements, blend
from ..face.head_mesh import generic_face
from .checking import CheckResult, call_student, check_arguments, first_difference

__all__ = ["check_blend"]


def check_blend(fn: Callable, cases: int = 8, seed: int = 0, density: float = 0.5) -> CheckResult:
    """Compare ``fn(neutral, fields, weights) -> vertices`` with :func:`sandbox.face.facs.blend`.

    ``neutral`` has shape (V, 3); ``fields`` maps AU names (``"AU12"``) to displacement
    fields of shape (V, 3); ``weights`` maps some of those names to intensities in [0, 1]
    (names absent from ``weights`` have intensity 0). The result must have shape (V, 3):
    ``neutral + sum_k weights[k] * fields[k]``. The first case is the neutral face (no
    weights), the second one AU, the rest random mixes.
    """
    cases, rng = check_arguments(fn, cases, seed)
    face = generic_face(density)
    fields = action_unit_displacements(face)
    names = sorted(fields)
    for case in range(cases):
        if case == 0:
            weights = {}
        elif case == 1:
            weights = {"AU12": 1.0}
        else:
            chosen = rng.choice(names, size=int(rng.integers(2, 6)), replace=False)
            weights = {str(k): float(rng.uniform(0.0, 1.0)) for k in chosen}
        neutral = np.array(face.vertices)
        given = {k: v.copy() for k, v in fields.items()}
        got, failure = call_student(fn, neutral, given, dict(weights))
        if failure is not None:
            return failure
        expected = blend(face, weights)
        where = first_difference(got, expected, rtol=1e-9, atol=1e-12)
        if where is None:
            continue
        if where == "shape":
            return CheckResult(
                False,
                f"case {case}: return the vertices, shape {expected.shape}; got shape {got.shape}",
            )
        hint = ""
        if not weights:
            hint = " With no weights the face must stay neutral."
        elif np.allclose(got, sum(weights[k] * fields[k] for k in weights)):
            hint = " You returned the displacement only: add the neutral positions."
        elif np.allclose(got, neutral + sum(fields[k] for k in weights)):
            hint = " Each field must be multiplied by its intensity."
        return CheckResult(
            False,
            f"case {case} (weights {weights}): vertex {where[0]} axis {where[1]} is "
            f"{got[where]:.6g}, expected {expected[where]:.6g}.{hint}",
        )
    return CheckResult(
        True,
        f"your blend matches sandbox.face.facs.blend on {cases} AU mixes "
        f"({face.vertices.shape[0]} vertices).",
    )
