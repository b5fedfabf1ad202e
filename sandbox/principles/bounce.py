"""A bouncing ball whose timing follows from gravity and a coefficient of restitution.

The classic first exercise of timing and of squash and stretch (§17.1): exact parabolic
flights between impacts, each rebound slower by the restitution, and the frame nearest each
impact marked as the contact pose.

Conventions: right-handed, y-up, the ground is y = 0; seconds; positions and velocities
(n, 3).

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..checks import as_finite_array, check_in_range, check_positive
from ._guards import check_frame_count, finite_or_refused

__all__ = ["MAX_FRAMES", "BallTrajectory", "bouncing_ball"]

MAX_FRAMES = 1_000_000
"""Most frames (and bounces) :func:`bouncing_ball` produces; raise it
(``sandbox.principles.bounce.MAX_FRAMES = ...``) on purpose."""


class BallTrajectory(NamedTuple):
    """Frames of :func:`bouncing_ball`. Taught in: chapters/01_principles.ipynb"""

    t: np.ndarray  #: (n,) frame times (s)
    p: np.ndarray  #: (n, 3) centre positions
    v: np.ndarray  #: (n, 3) velocities (the incoming velocity on a contact frame)
    contact: np.ndarray  #: (n,) bool, the frame nearest each impact
    impact_times: np.ndarray  #: (k,) exact times of the impacts with a frame in the clip (s)
    impact_speeds: np.ndarray  #: (k,) speeds just before each impact


def bouncing_ball(
    height: float = 1.0,
    duration: float = 3.0,
    dt: float = 1 / 30,
    *,
    restitution: float = 0.7,
    gravity: float = 9.81,
    radius: float = 0.1,
    horizontal_speed: float = 0.5,
    rest_speed: float = 0.05,
) -> BallTrajectory:
    """A ball dropped from rest, bouncing on the ground y = 0 with restitution e.

    Each flight is an exact parabola. The first impact is at :math:`T_0 = \\sqrt{2h/g}`
    with speed :math:`w_0 = g T_0`; each bounce returns :math:`w_{k+1} = e\\, w_k`, and the
    next impact follows after the flight time :math:`2 w_{k+1} / g`, so apex heights fall
    as :math:`e^{2k} h`. Once a rebound would be slower than ``rest_speed`` the ball stays
    on the ground (the geometric series of ever shorter bounces is cut there). The ball
    moves along +x at ``horizontal_speed`` all along (no friction).

    Frames are at t = 0, dt, 2 dt, ... up to ``duration``. The frame nearest an impact
    is the contact frame: there the ball is placed on the ground (centre at y = radius)
    with its incoming velocity, the key pose an animator would draw for the squash.

    Parameters
    ----------
    height : float
        Initial height of the ball's bottom above the ground, > 0.
    duration, dt : float
        Length of the clip and frame step (s), > 0.
    restitution : float
        e in [0, 1]: rebound speed over impact speed.
    gravity, radius, horizontal_speed : float
        g > 0 (m/s^2); ball radius >= 0; constant speed along +x.
    rest_speed : float
        Rebound speed below which the ball stops bouncing, > 0.

    Returns
    -------
    BallTrajectory
        ``t`` (n,), ``p`` (n, 3), ``v`` (n, 3), ``contact`` (n,), ``impact_times`` (k,),
        ``impact_speeds`` (k,).

    Raises
    ------
    ValueError
        Non-positive values where positive ones are needed, ``restitution`` outside
        [0, 1], or more than :data:`MAX_FRAMES` frames.

    Examples
    --------
    >>> ball = bouncing_ball(height=1.0, duration=2.0, restitution=0.5)
    >>> round(float(ball.impact_times[0]), 6), int(ball.contact.sum())
    (0.451524, 6)

    Taught in: chapters/01_principles.ipynb
    """
    h = check_positive("height", height)
    duration = check_positive("duration", duration)
    dt = check_positive("dt", dt)
    e = float(
        check_in_range("restitution", as_finite_array("restitution", restitution, ndim=0), 0.0, 1.0)
    )
    g = check_positive("gravity", gravity)
    radius = check_positive("radius", radius, strict=False)
    vx = float(as_finite_array("horizontal_speed", horizontal_speed, ndim=0))
    rest_speed = check_positive("rest_speed", rest_speed)
    with np.errstate(over="ignore"):
        steps = np.floor(duration / dt + 1e-9)
    check_frame_count(
        steps + 1,
        MAX_FRAMES,
        "bouncing_ball",
        "use a larger `dt` or a shorter `duration`",
        "sandbox.principles.bounce.MAX_FRAMES",
    )
    count = int(steps) + 1
    t = np.arange(count) * dt
    impacts, speeds = _impacts(h, g, e, duration, rest_speed)
    y, vy = _flights(t, impacts, speeds, h, g)
    contact = np.zeros(count, dtype=bool)
    nearest = np.rint(impacts / dt)  # float: an impact far beyond the clip cannot be an int
    seen = nearest < count  # impacts whose nearest frame lies in the clip
    frame = nearest[seen].astype(int)
    contact[frame] = True
    # The first impact of a frame is the one shown (the largest, since speeds fall).
    first = np.unique(frame, return_index=True)[1]
    y[frame[first]] = 0.0
    vy[frame[first]] = -speeds[seen][first]
    with np.errstate(over="ignore"):
        p = np.stack([vx * t, radius + y, np.zeros(count)], axis=-1)
    p = finite_or_refused(p, "`horizontal_speed`, `duration`, `height` and `radius`", "a position")
    v = np.stack([np.full(count, vx), vy, np.zeros(count)], axis=-1)
    return BallTrajectory(t, p, v, contact, impacts[seen], speeds[seen])


def _impacts(
    h: float, g: float, e: float, duration: float, rest_speed: float
) -> tuple[np.ndarray, np.ndarray]:
    """Times and speeds of the impacts up to the first one after ``duration`` (or the last
    one before the ball comes to rest)."""
    with np.errstate(over="ignore"):
        first_impact, first_speed = np.sqrt(2 * h / g), np.sqrt(2 * g * h)
    if not (np.isfinite(first_impact) and np.isfinite(first_speed)):
        raise ValueError(
            f"`height` = {h:g} and `gravity` = {g:g} are too far apart: the fall "
            "time or the impact speed overflows"
        )
    impacts, speeds = [first_impact], [first_speed]
    while impacts[-1] <= duration and e * speeds[-1] >= rest_speed:
        if len(impacts) > MAX_FRAMES:  # e.g. restitution 1 with a tiny bounce height
            raise ValueError(
                f"bouncing_ball would compute more than {MAX_FRAMES:,} bounces; "
                "raise `rest_speed`, lower `restitution` or raise "
                "sandbox.principles.bounce.MAX_FRAMES"
            )
        w = e * speeds[-1]  # rebound speed, also the speed of the next impact
        impacts.append(impacts[-1] + 2 * w / g)
        speeds.append(w)
    return np.array(impacts), np.array(speeds)


def _flights(
    t: np.ndarray, impacts: np.ndarray, speeds: np.ndarray, h: float, g: float
) -> tuple[np.ndarray, np.ndarray]:
    """Height of the ball's bottom and its vertical velocity at the frame times ``t``: the
    drop, then a parabola after each impact, then rest after the last one."""
    # launch[k] is the upward speed after impact k; the flight before impact 0 is the drop.
    launch = np.append(speeds[1:], 0.0)  # 0: at rest after the last impact
    k = np.searchsorted(impacts, t, side="right") - 1  # last impact before t, -1 for the drop
    tau = t - np.where(k >= 0, impacts[np.maximum(k, 0)], 0.0)
    w = np.where(k >= 0, launch[np.maximum(k, 0)], 0.0)
    # Each branch is evaluated everywhere and overflows where it is not used (a long rest
    # after the last impact): only the chosen values must be finite.
    with np.errstate(over="ignore", invalid="ignore"):
        y = np.where(k >= 0, w * tau - 0.5 * g * tau**2, h - 0.5 * g * t**2)
        vy = np.where(k >= 0, w - g * tau, -g * t)
    resting = k == impacts.shape[0] - 1  # after the last impact the ball lies still
    return np.where(resting, 0.0, y), np.where(resting, 0.0, vy)
