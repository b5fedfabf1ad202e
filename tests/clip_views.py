"""Shared steps of the headless tests of the views built on widgets.base.lab.ClipView:
what a view shipped to three.js, and a sweep of every slider to its ends."""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np

F32 = dict(rtol=1e-6, atol=1e-6)  # tracks travel as float32


def shipped(view, obj, prop="position"):
    """(times, values) of the track ``obj.prop`` as sent to three.js (quaternions x, y, z, w)."""
    name = f"{obj.name}.{prop}"
    track = next(tr for tr in view.player.tracks if tr.name == name)
    return np.asarray(track.times, dtype=float), np.asarray(track.values, dtype=float)


def as_scalar_first(Q_threejs):
    """three.js quaternions (x, y, z, w) as [s, x, y, z]."""
    return np.concatenate([Q_threejs[:, 3:], Q_threejs[:, :3]], axis=1)


def sliders_of(view):
    """The float sliders a view keeps as attributes (alone or in a dict)."""
    found = []
    for value in vars(view).values():
        if isinstance(value, ipw.FloatSlider):
            found.append(value)
        elif isinstance(value, dict):
            found += [v for v in value.values() if isinstance(v, ipw.FloatSlider)]
    return found


def sweep_extremes(view):
    """Set every slider to its ends, one at a time and all together: nothing may raise, and
    whatever the message says, the scene keeps a valid clip. Returns the message."""
    sliders = sliders_of(view)
    assert sliders, f"{type(view).__name__} has no sliders"
    start = [s.value for s in sliders]
    for slider, value in zip(sliders, start):
        for end in (slider.min, slider.max, value):
            slider.value = end
            assert view.state["duration"] > 0 and view.player.tracks
    for end in ("min", "max"):
        for slider in sliders:
            slider.value = getattr(slider, end)
        assert view.state["duration"] > 0
    for slider, value in zip(sliders, start):
        slider.value = value
    return view.message.text
