"""The run loop the simulations share: step a fixed number of times and record a clip.

:class:`sandbox.flocking.Flock` and :class:`sandbox.particles.ParticleSystem` keep one
contract, ``run(steps, dt, record_every=1, progress=None) -> clip``; this module is the one
place that loop and its ``progress`` check are written. Each simulation says what a frame
holds (its ``record`` callback) and checks its own limits.

Taught in: chapters/14_flocking.ipynb, chapters/15_particles.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

__all__: list[str] = []

Progress = Callable[[int, int], object]


def check_progress(progress: object) -> Progress | None:
    """``progress`` if it is None or a callable ``(done, total)``; a ValueError otherwise."""
    if progress is not None and not callable(progress):
        raise ValueError(
            f"`progress` must be None or a callable(done, total); got {type(progress).__name__}"
        )
    return progress


def run_recorded(
    step: Callable[[float], object],
    record: Callable[[int], object],
    steps: int,
    dt: float,
    record_every: int = 1,
    progress: Progress | None = None,
) -> None:
    """Record frame 0, then step ``steps`` times, recording after every ``record_every``-th.

    Frame ``k // record_every`` is recorded after step ``k``, so a run of ``steps`` steps
    fills ``steps // record_every + 1`` frames; ``progress(k, steps)`` is called after
    each step (for a progress bar). Arguments are checked by the caller.

    Examples
    --------
    >>> frames = []
    >>> run_recorded(lambda dt: None, frames.append, steps=5, dt=0.1, record_every=2)
    >>> frames
    [0, 1, 2]
    """
    record(0)
    for k in range(1, steps + 1):
        step(dt)
        if k % record_every == 0:
            record(k // record_every)
        if progress is not None:
            progress(k, steps)
