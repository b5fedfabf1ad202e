"""Anticipation, action and follow-through: one motion as three eased phases.

Before a big action a character winds up the other way (anticipation); the action then
overshoots its goal and settles back (follow-through) (§17.1). Here these are four poses
of one parameter, eased between them.

Conventions: seconds; the parameter is any scalar (an angle, a height).

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_positive
from ._guards import finite_or_refused
from .easing import EASINGS

__all__ = ["ThreePhaseMotion", "three_phase_motion"]


class ThreePhaseMotion(NamedTuple):
    """Result of :func:`three_phase_motion`. Taught in: chapters/01_principles.ipynb"""

    value: np.ndarray  #: x(t)
    velocity: np.ndarray  #: dx/dt
    phase: np.ndarray  #: 0 anticipation, 1 action, 2 follow-through (int)


def three_phase_motion(
    t: npt.ArrayLike,
    start: float,
    target: float,
    *,
    anticipation_time: float = 0.3,
    action_time: float = 0.2,
    settle_time: float = 0.4,
    anticipation: float = 0.15,
    overshoot: float = 0.1,
    easing: str = "sine_in_out",
) -> ThreePhaseMotion:
    """One 1-D motion in three phases: anticipation, action, follow-through.

    With D = target - start the motion passes through four poses, eased between them
    (slow in and slow out at every pose):

    start -> start - a D (wind up, ``anticipation_time``) -> target + o D (the action,
    ``action_time``, overshooting) -> target (follow-through, ``settle_time``).

    Parameters
    ----------
    t : array-like, any shape
        Times (s) from the start of the anticipation; clamped to the motion's span.
    start, target : float
        Start and end values.
    anticipation_time, action_time, settle_time : float
        Phase durations (s), > 0.
    anticipation, overshoot : float
        a, o >= 0: wind-up and overshoot as fractions of D.
    easing : str
        Key of :data:`sandbox.principles.easing.EASINGS` used in each phase.

    Returns
    -------
    ThreePhaseMotion
        ``value`` and ``velocity`` (shaped like ``t``) and ``phase`` (0, 1, 2).

    Examples
    --------
    >>> m = three_phase_motion([0.0, 0.3, 0.5, 0.9], 0.0, 1.0)
    >>> m.value.round(12).tolist(), m.phase.tolist()
    ([0.0, -0.15, 1.1, 1.0], [0, 1, 2, 2])

    Taught in: chapters/01_principles.ipynb
    """
    t = as_finite_array("t", t)
    start = float(as_finite_array("start", start, ndim=0))
    target = float(as_finite_array("target", target, ndim=0))
    spans = np.array(
        [
            check_positive(name, value)
            for name, value in (
                ("anticipation_time", anticipation_time),
                ("action_time", action_time),
                ("settle_time", settle_time),
            )
        ]
    )
    a = check_positive("anticipation", anticipation, strict=False)
    o = check_positive("overshoot", overshoot, strict=False)
    name = easing if isinstance(easing, str) else repr(easing)
    ease = EASINGS[check_choice("easing", name, tuple(EASINGS))]
    with np.errstate(over="ignore", invalid="ignore"):
        D = target - start
        poses = np.array([start, start - a * D, target + o * D, target])
        ends = np.cumsum(spans)
        rates = np.diff(poses) / spans  # the average speed of each phase
    if not (np.isfinite(poses).all() and np.isfinite(ends[-1]) and np.isfinite(rates).all()):
        raise ValueError(
            "`start`, `target`, `anticipation` and `overshoot` are too large for "
            "the phase durations (`anticipation_time`, `action_time`, "
            "`settle_time`): the poses or speeds overflow the floating-point range"
        )
    phase = np.minimum(np.searchsorted(ends, t, side="right"), 2)
    begin = np.where(phase > 0, ends[np.maximum(phase - 1, 0)], 0.0)
    x = (np.clip(t, 0.0, ends[-1]) - begin) / spans[phase]
    jump = poses[phase + 1] - poses[phase]
    value = poses[phase] + jump * ease(x)
    inside = (t >= 0) & (t <= ends[-1])
    with np.errstate(over="ignore"):  # the peak speed is a few times the average one
        velocity = np.where(inside, jump / spans[phase] * ease.derivative(x), 0.0)
    velocity = finite_or_refused(
        velocity, "`start` and `target` (for these phase durations)", "the velocity"
    )
    return ThreePhaseMotion(value, velocity, phase)
