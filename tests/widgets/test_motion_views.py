"""Views of chapter 03 headless: what they show is the core's output, refused controls are
explained, and the timings they contrast really differ.

Also covers widgets.distance_time_views.
"""

import numpy as np
import pytest

from sandbox.motion import ArcLengthTable
from sandbox.keyframing import Track
from sandbox.motion import ConstantSpeed, DistanceCurve, EaseInOut, from_velocity, reparameterize
from widgets.distance_time_views import KINDS, DistanceTimeLab, TimingPicker, distance_time_figure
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

F32 = dict(rtol=1e-6, atol=1e-6)


def shipped(view, obj, prop="position"):
    track = next(tr for tr in view.player.tracks if tr.name == f"{obj.name}.{prop}")
    return np.asarray(track.times, dtype=float), np.asarray(track.values, dtype=float)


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


# -- the timing picker and the distance-time lab ---------------------------------------------
@pytest.mark.parametrize("label", list(KINDS))
def test_each_kind_covers_the_distance_in_the_duration(label):
    picker = TimingPicker(20.0, 10.0, label)
    assert picker.message.text == ""
    np.testing.assert_allclose(picker.motion([0.0, 10.0]), [0.0, 20.0], atol=1e-9)
    t = np.linspace(0.0, 10.0, 201)
    assert np.all(np.diff(picker.motion(t)) >= -1e-12)


def test_picker_objects_are_the_core_objects():
    picker = TimingPicker(20.0, 10.0, "ease in / ease out")
    t = np.linspace(0, 10, 51)
    np.testing.assert_allclose(picker.motion(t), EaseInOut(20.0, 10.0, 0.3, 0.3)(t))
    picker.profile.value = "sine"
    sine = EaseInOut(20.0, 10.0, 0.3, 0.3, profile="sine")
    np.testing.assert_allclose(picker.motion(t), sine(t))
    picker.kind.value = "edited s(t) keys"
    np.testing.assert_allclose(picker.motion(t), DistanceCurve([0, 2.5, 5, 7.5, 10],
                                                               [0, 2.4, 9.0, 16.0, 20.0])(t))
    picker.kind.value = "velocity keys v(t), integrated"
    times, v, panel = picker.key_marks
    assert panel == 1
    np.testing.assert_allclose(picker.motion(t), from_velocity(v, times)(t))
    visible = [n for n, s in picker.sliders.items() if s.layout.display != "none"]
    assert visible == [f"v{i}" for i in range(5)]


def test_refused_combinations_explain_and_keep_the_previous_motion():
    picker = TimingPicker(20.0, 10.0, "ease in / ease out")
    kept = picker.motion
    picker.sliders["accel_fraction"].value = 0.9
    assert "must be <= 1" in picker.message.text and picker.motion is kept
    picker.sliders["accel_fraction"].value = 0.5
    assert picker.message.text == "" and picker.motion is not kept
    picker.kind.value = "edited s(t) keys"
    picker.sliders["s1"].value = 0.9
    assert "non-decreasing" in picker.message.text
    picker.kind.value = "acceleration keys a(t), integrated twice"
    picker.sliders["a0"].value = -1.0
    assert "negative velocity" in picker.message.text
    picker.kind.value = "velocity keys v(t), integrated"
    for i in range(5):
        picker.sliders[f"v{i}"].value = 0.0
    assert "never moves forward" in picker.message.text


def test_every_slider_end_is_accepted_or_explained():
    picker = TimingPicker(5.0, 4.0)
    for label in KINDS:
        picker.kind.value = label
        for slider in picker.sliders.values():
            start = slider.value
            for value in (slider.min, slider.max, start):
                slider.value = value  # never raises
                assert picker.motion is not None


def test_lab_plots_the_picked_motion():
    lab = DistanceTimeLab()
    c = lab.curves()
    motion = lab.picker.motion
    np.testing.assert_allclose(lab._lines[0].get_ydata(), motion(c["t"]))
    np.testing.assert_allclose(lab._lines[1].get_ydata(), motion.derivative(c["t"]))
    np.testing.assert_allclose(lab._lines[2].get_ydata(), motion.derivative(c["t"], 2))
    before = lab.plot.widget.value
    lab.picker.kind.value = "constant acceleration"
    assert lab.plot.widget.value != before
    np.testing.assert_allclose(lab._lines[1].get_ydata()[[0, -1]], [0.0, 4.0], atol=1e-12)
    assert "s(T) = <b>20.000</b>" in lab.readout.value
    assert len(distance_time_figure({"a": ConstantSpeed(1.0, 2.0)}).axes) == 3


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
