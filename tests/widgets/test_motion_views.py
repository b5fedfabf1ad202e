"""widgets.motion_views headless: what the views of chapter 03 show is the core's output,
refused controls are explained, and the timings they contrast really differ. (The timing
picker and the distance-time lab have their own test file.)
"""

import numpy as np
import pytest
from clip_views import F32, shipped

from sandbox.motion import ArcLengthTable
from sandbox.keyframing import Track
from sandbox.motion import ConstantSpeed, EaseInOut, reparameterize
from widgets.motion_views import (
    DEFAULT_PATH_KEYS,
    DEFAULT_PATH_TIMES,
    KeysOnlyView,
    TicksAlongPath,
    arc_length_accuracy,
    arc_length_accuracy_figure,
    arc_length_table_figure,
    chapter_motions,
    keys_only_figure,
)

@pytest.fixture(scope="module")
def path():
    return Track(DEFAULT_PATH_TIMES, DEFAULT_PATH_KEYS, interpolation="catmull-rom")


# -- keys alone do not fix speed -------------------------------------------------------------
def test_both_chapter_motions_meet_the_keys_and_differ_between_them():
    motions = chapter_motions()
    for motion in motions.values():
        np.testing.assert_allclose(motion([0.0, 10.0]), [0.0, 20.0], atol=1e-12)
    np.testing.assert_allclose(motions["jerky"](1.0), 11.0)  # 11 m in the first second
    np.testing.assert_allclose(motions["uniform"](1.0), 2.0)
    view = KeysOnlyView()
    t, p = shipped(view, view.balls["jerky"])
    lane_x = KeysOnlyView.X0 + KeysOnlyView.SCALE * view.state["s"]["jerky"]
    np.testing.assert_allclose(p[:, 0], lane_x, **F32)
    ticks = view.ticks["uniform"].geometry.attributes["position"].array
    np.testing.assert_allclose(np.diff(ticks[:, 0]), 0.4, atol=1e-6)  # 2 m per second, drawn 1/5
    assert len(keys_only_figure().axes) == 2


# -- arc-length table figures ----------------------------------------------------------------
def test_accuracy_numbers_show_the_orders_of_the_two_tables(path):
    acc = arc_length_accuracy(path, 0.0, 10.0, sizes=(128, 256, 512, 1024), queries=201,
                              breakpoints=path.keys.times)
    ratio = acc["chord_length"][:-1] / acc["chord_length"][1:]
    np.testing.assert_allclose(ratio, 4.0, rtol=0.08)       # chord table: error ~ 1/N^2
    assert acc["quadrature_length"].max() < 1e-12            # Gauss-Legendre: rounding level
    assert acc["newton_lookup"].max() < 2e-12                # Newton to tol 1e-12
    assert np.all(acc["chord_lookup"] > acc["newton_lookup"])


def test_table_and_accuracy_figures_build(path):
    fig = arc_length_table_figure(path, 0.0, 10.0, samples=6)
    assert len(fig.axes) == 2 and len(fig.axes[1].lines) >= 4
    fig = arc_length_accuracy_figure(path, 0.0, 10.0, sizes=(4, 16, 64),
                                     breakpoints=path.keys.times)
    assert len(fig.axes[1].lines) == 3


# -- Figure 17.7 -----------------------------------------------------------------------------
def test_ticks_rows_are_the_core_reparameterizations(path):
    view = TicksAlongPath()
    t = view.state["t"]
    table = ArcLengthTable(path, 0.0, 10.0, 1000, breakpoints=path.keys.times)
    uniform = reparameterize(path, ConstantSpeed(table.length / 10.0, 10.0), table)
    np.testing.assert_allclose(view.state["p"]["uniform"], uniform(t), atol=1e-12)
    yours = reparameterize(path, EaseInOut(table.length, 10.0, 0.3, 0.3), table)
    np.testing.assert_allclose(view.state["p"]["yours"], yours(t), atol=1e-12)
    np.testing.assert_allclose(view.state["p"]["fitted"], path(np.clip(t, 0, 10)))
    _, p = shipped(view, view.balls["yours"])
    lift = [0.0, TicksAlongPath.ROWS["yours"] + 0.1, 0.0]
    np.testing.assert_allclose(p, view.state["p"]["yours"] + lift, **F32)


def test_uniform_row_moves_at_constant_speed_and_fitted_does_not():
    view = TicksAlongPath()
    ticks = view.state["ticks"]
    gaps = {name: np.linalg.norm(np.diff(p, axis=0), axis=1) for name, p in ticks.items()}
    # equal arc length per Δt: chords between ticks nearly equal on the uniform row
    assert gaps["uniform"].max() / gaps["uniform"].min() < 1.1
    assert gaps["fitted"].max() / gaps["fitted"].min() > 2.0
    speed = view.state["speed"]["uniform"][view.state["t"] < 10.0]
    np.testing.assert_allclose(speed, view.table.length / 10.0, rtol=1e-9)
    # finite differences of p(t) agree with the speed (the core's derivative)
    t = np.linspace(1.0, 9.0, 9)
    h = 1e-5
    uniform = reparameterize(view.track, ConstantSpeed(view.table.length / 10, 10), view.table)
    fd = np.linalg.norm(uniform(t + h) - uniform(t - h), axis=1) / (2 * h)
    np.testing.assert_allclose(fd, view.table.length / 10, rtol=1e-6)


def test_ticks_follow_the_slider_and_the_picker():
    view = TicksAlongPath(dt=0.5)
    assert view.ticks["uniform"].geometry.attributes["position"].array.shape == (21, 3)
    view.dt_slider.value = 2.0
    assert view.ticks["uniform"].geometry.attributes["position"].array.shape == (6, 3)
    before = view.state["p"]["yours"].copy()
    view.picker.kind.value = "constant acceleration"
    assert not np.allclose(before, view.state["p"]["yours"])
    view.picker.sliders["accel_fraction"].value = 1.0  # hidden control of another kind
    kept = view.state
    view.picker.kind.value = "ease in / ease out"      # 1.0 + 0.3 > 1: refused by the core
    assert "must be <= 1" in view.picker.message.text and view.state is kept
    for value in (0.25, 2.0):
        view.dt_slider.value = value
        assert view.message.text == ""
