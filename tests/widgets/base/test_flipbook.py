"""Flipbook headless: the step tracks show exactly one frame at every time (a slow evaluator of
three.js's discrete interpolation as the oracle), and the pool keeps its objects across clips."""

import numpy as np
import pytest
import pythreejs as p3

from widgets.base.flipbook import PARKED, Flipbook, flipbook_duration, flipbook_tracks
from widgets.base.viewer import Viewer3D


def _step_value(times, values, t):
    """Discrete interpolation as three.js does it: the value of the last key at or before t."""
    k = max(i for i, key in enumerate(times) if key <= t)
    return tuple(values[k])


def _frames(n):
    return [p3.Object3D(name=f"f{k}") for k in range(n)]


@pytest.mark.parametrize("times", [np.arange(6) / 30, np.array([0.0, 0.1, 0.15, 0.4]),
                                   np.array([0.2, 0.3, 0.5])])
def test_exactly_the_current_frame_is_at_the_origin(times):
    frames = _frames(len(times))
    tracks = flipbook_tracks(frames, times)
    end = flipbook_duration(times)
    for t in np.linspace(0.0, end - 1e-9, 200):
        here = [k for k, f in enumerate(frames)
                if _step_value(*tracks[f]["position"], t) == (0.0, 0.0, 0.0)]
        current = [k for k in range(len(times)) if times[k] <= t] or [None]
        if current[-1] is None:  # before the first frame: nothing is shown
            assert here == []
        else:
            assert here == [current[-1]], t
        for k, f in enumerate(frames):
            if k not in here:
                assert _step_value(*tracks[f]["position"], t) == PARKED
    assert end == pytest.approx(times[-1] + times[-1] - times[-2])


def test_bad_times_are_refused():
    with pytest.raises(ValueError, match="one time per frame"):
        flipbook_tracks(_frames(3), [0.0, 0.1])
    with pytest.raises(ValueError, match="increasing"):
        flipbook_tracks(_frames(3), [0.0, 0.2, 0.1])
    with pytest.raises(ValueError, match="t >= 0"):
        flipbook_tracks(_frames(2), [-0.1, 0.1])
    assert flipbook_duration([0.5]) == 1.5  # a single frame lasts a second


def _geometry(n):
    return p3.BufferGeometry(attributes={"position": p3.BufferAttribute(
        np.arange(3 * n, dtype=np.float32).reshape(n, 3))})


def test_pool_keeps_its_objects_and_replaces_geometries():
    viewer = Viewer3D()
    book = Flipbook(viewer, "pts", lambda name, g: p3.Points(g, p3.PointsMaterial(), name=name))
    first = [_geometry(k + 1) for k in range(4)]
    tracks = book.load(first, np.arange(4) / 10)
    frames = list(book.frames)
    assert [f.name for f in frames] == ["pts-0", "pts-1", "pts-2", "pts-3"]
    assert all(f in viewer for f in frames) and set(tracks) == set(frames)
    assert [tuple(f.position) for f in frames] == [(0, 0, 0), PARKED, PARKED, PARKED]
    # a shorter clip: same objects, new geometries, the spare frame parked and emptied
    second = [_geometry(5) for _ in range(3)]
    tracks = book.load(second, np.arange(3) / 10)
    assert book.frames[:4] == frames and book.shown == 3 and set(tracks) == set(frames[:3])
    assert [f.geometry for f in frames[:3]] == second
    assert frames[3].geometry.attributes["position"].array.tolist() == [list(PARKED)]
    assert first[0].comm is None  # the replaced geometry was closed
    # a longer clip grows the pool in a second group
    tracks = book.load([_geometry(2) for _ in range(6)], np.arange(6) / 10)
    assert len(book.frames) == 6 and book.frames[:4] == frames and "pts-group1" in viewer
