"""Flipbooks: precomputed frames shipped once as separate objects and shown one at a time.

three.js r97 keyframe tracks animate an object's transform, never the contents of its
buffers, so a clip whose *contents* change from frame to frame (particles born and dying,
colours over life) cannot be interpolated by an AnimationMixer. A flipbook ships every
frame once, as its own object with its own buffers (uploaded to the GPU the first time it is
drawn), and gives each frame a step-interpolated position track: during its own frame time
it sits at the origin; the rest of the time it is parked far below the scene, where three.js
culls it by its bounding sphere, so a hidden frame costs no draw call. A
:class:`widgets.base.playback.ClipPlayer` then steps through the frames at the display's rate
with no kernel round trip per frame. (The frame rates measured for this design are in
docs/design-notes/widgets-base.md.)

The price is memory: all frames live in the browser at once (for particles about 15 bytes
per live particle per frame), which is why views keep clips to a few seconds.

Why a pool (:class:`Flipbook`). three.js's AnimationMixer caches its bindings by track name:
a new clip whose tracks name *new* objects called like old ones would keep moving the old,
removed objects. So the frame objects are made once and kept; a new clip replaces their
geometries (the contents), never the objects that the tracks address.

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.checks import as_finite_array, check_strictly_increasing

__all__ = ["PARKED", "Flipbook", "flipbook_duration", "flipbook_tracks", "park"]

#: Where a frame waits while another is shown: far below every scene (and beyond the far
#: plane of every camera in :class:`widgets.base.viewer.Viewer3D`), so three.js culls it.
PARKED = (0.0, -1.0e5, 0.0)
_HERE = (0.0, 0.0, 0.0)


def _frame_times(times: npt.ArrayLike, n_frames: int | None = None) -> np.ndarray:
    t = as_finite_array("times", times, ndim=1)
    if n_frames is not None and t.shape[0] != n_frames:
        raise ValueError(f"`times` must give one time per frame ({n_frames}); got {t.shape[0]}")
    if t.shape[0] == 0 or t[0] < 0:
        raise ValueError(f"`times` must be non-empty and start at t >= 0; got {t[:3]}")
    if t.shape[0] > 1:
        check_strictly_increasing("times", t)
    return t


def flipbook_duration(times: npt.ArrayLike) -> float:
    """Length of the clip showing frames at ``times`` (m,): the last frame lasts as long as
    the one before it (1 s for a single frame)."""
    t = _frame_times(times)
    step = t[-1] - t[-2] if t.shape[0] > 1 else 1.0
    return float(t[-1] + step)


def flipbook_tracks(frames: Sequence[p3.Object3D], times: npt.ArrayLike) -> dict:
    """Step position tracks that show frame k during ``[t_k, t_{k+1})`` and park the others.

    Parameters
    ----------
    frames : sequence of pythreejs.Object3D
        One object per frame, each with a name the viewer knows (see
        :meth:`widgets.base.viewer.Viewer3D.add_group`) and ``frustumCulled`` left on.
    times : array-like, shape (m,)
        When each frame starts (s), strictly increasing, from ``t >= 0``.

    Returns
    -------
    dict
        ``{frame: {"position": (key times, positions (k, 3))}}`` for
        :class:`widgets.base.playback.ClipPlayer` with ``interpolation="step"`` and
        ``duration=flipbook_duration(times)``.
    """
    t = _frame_times(times, len(frames))
    tracks = {}
    for k, frame in enumerate(frames):
        keys, values = [], []
        if k > 0 or t[0] > 0:
            keys.append(0.0)
            values.append(PARKED)
        keys.append(float(t[k]))
        values.append(_HERE)
        if k + 1 < len(frames):
            keys.append(float(t[k + 1]))
            values.append(PARKED)
        tracks[frame] = {"position": (np.array(keys), np.array(values))}
    return tracks


def park(frames: Sequence[p3.Object3D], shown: int = 0) -> None:
    """Place every frame but ``shown`` at :data:`PARKED` (the picture before playback)."""
    for k, frame in enumerate(frames):
        frame.position = _HERE if k == shown else PARKED


class Flipbook:
    """A pool of frame objects in one viewer whose geometries are replaced clip by clip.

    Parameters
    ----------
    viewer : widgets.base.viewer.Viewer3D
    name : str
        Frame k is called ``"<name>-<k>"``; the pool's groups ``"<name>-group<j>"``.
    make_frame : callable(name, geometry) -> pythreejs.Object3D
        Builds one frame object (for example a ``Points`` with a shared material).

    Attributes
    ----------
    frames : list of pythreejs.Object3D
        Every frame object made so far (the pool only grows).
    shown : int
        How many frames the current clip uses.
    """

    def __init__(self, viewer, name: str,
                 make_frame: Callable[[str, p3.BufferGeometry], p3.Object3D]) -> None:
        self.viewer, self.name, self._make = viewer, name, make_frame
        self.frames: list[p3.Object3D] = []
        self.shown = 0
        self._groups = 0  # groups added to the viewer so far (the pool grows group by group)

    def load(self, geometries: Sequence[p3.BufferGeometry], times: npt.ArrayLike) -> dict:
        """Put one geometry per frame time into the pool; return the ClipPlayer tracks.

        Frames beyond the clip keep a parked, empty geometry. Pass the tracks with
        ``duration=flipbook_duration(times)`` and ``interpolation="step"``.
        """
        t = _frame_times(times, len(geometries))
        if len(geometries) > len(self.frames):
            fresh = [self._make(f"{self.name}-{k}", g) for k, g in
                     enumerate(geometries[len(self.frames):], start=len(self.frames))]
            self.viewer.add_group(f"{self.name}-group{self._groups}", fresh)
            self._groups += 1
            self.frames.extend(fresh)
        for k, frame in enumerate(self.frames):
            if k < len(geometries) and frame.geometry is geometries[k]:
                continue
            old = frame.geometry
            frame.geometry = geometries[k] if k < len(geometries) else _empty_geometry()
            for attribute in old.attributes.values():
                attribute.close()
            old.close()
        self.shown = len(geometries)
        park(self.frames)
        return flipbook_tracks(self.frames[:self.shown], t)


def _empty_geometry() -> p3.BufferGeometry:
    return p3.BufferGeometry(attributes={
        "position": p3.BufferAttribute(np.array([PARKED], np.float32))})
