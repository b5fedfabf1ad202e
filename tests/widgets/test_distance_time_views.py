"""widgets.distance_time_views headless: every kind of timing covers the distance in the
duration with the core's objects, refused combinations are explained and keep the previous
motion, and the lab plots the picked motion."""

import numpy as np
import pytest

from sandbox.motion import ConstantSpeed, DistanceCurve, EaseInOut, from_velocity
from widgets.distance_time_views import KINDS, DistanceTimeLab, TimingPicker, distance_time_figure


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


def test_a_refused_combination_keeps_the_state_and_shows_its_sliders():
    picker = TimingPicker(20.0, 10.0, "ease in / ease out")
    state = picker.state
    assert state[0] is picker.motion and state[1] is None and picker.key_marks is None
    picker.sliders["accel_fraction"].value = 0.8  # 0.8 + 0.3 of T: the ramps overlap
    assert picker.message.level == "error" and "decel" in picker.message.text
    assert picker.state is state and picker.motion is state[0]
    picker.kind.value = "constant speed"
    assert picker.message.text == "" and isinstance(picker.motion, ConstantSpeed)
    assert all(s.layout.display == "none" for s in picker.sliders.values())
    picker.kind.value = "ease in / ease out"  # refused again, but its sliders are there to fix it
    assert picker.message.level == "error" and isinstance(picker.motion, ConstantSpeed)
    shown = [n for n, s in picker.sliders.items() if s.layout.display != "none"]
    assert shown == ["accel_fraction", "decel_fraction"] and picker.profile.layout.display == ""
    picker.sliders["decel_fraction"].value = 0.2
    np.testing.assert_allclose(picker.motion([0.0, 5.0, 10.0]),
                               EaseInOut(20.0, 10.0, 0.8, 0.2)([0.0, 5.0, 10.0]))


def test_the_picker_refuses_a_bad_distance_or_duration():
    with pytest.raises(ValueError, match="`distance` and `duration` must be positive"):
        TimingPicker(0.0, 10.0)
    with pytest.raises(ValueError, match="`distance` and `duration` must be positive"):
        TimingPicker(20.0, -1.0)


def test_the_lab_follows_accepted_motions_only():
    lab = DistanceTimeLab(8.0, 4.0, "constant speed")
    assert lab.children[0] is lab.plot.widget and lab.children[1] is lab.readout
    assert "anima-distance-lab" in lab._dom_classes
    np.testing.assert_allclose(lab.state["v"], 2.0)  # D / T everywhere
    lab.picker.kind.value = "edited s(t) keys"
    times, values, panel = lab.state["keys"]
    np.testing.assert_allclose(times, [0.0, 1.0, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(values, [0.0, 0.96, 3.6, 6.4, 8.0])
    np.testing.assert_allclose(lab._marks[0].get_ydata(), values)  # the keys, on the s panel
    assert panel == 0 and len(lab._marks[1].get_xdata()) == 0
    state, picture = lab.state, lab.plot.widget.value
    lab.picker.sliders["s1"].value = 0.9  # not non-decreasing: the plot keeps the last motion
    assert "non-decreasing" in lab.picker.message.text
    assert lab.state is state and lab.plot.widget.value == picture
