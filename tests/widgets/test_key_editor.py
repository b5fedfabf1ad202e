"""KeyEditor headless: edits go through the core, bad edits show a message and lose nothing."""

import numpy as np
import pytest
from matplotlib.backend_bases import MouseEvent

from sandbox.keyframing import Track
from widgets.key_editor import KeyEditor


@pytest.fixture
def editor():
    return KeyEditor(Track([0.0, 1.0, 2.0, 3.0], [0.0, 2.0, 0.5, 1.5]), throttle=0.0)


def test_tcb_slider_edits_the_selected_key_and_redraws(editor):
    editor._select(2)
    before = editor.curve_data()["f"].copy()
    editor.tension.value = 0.5
    assert editor.track.keys.tension.tolist() == [0, 0, 0.5, 0]
    expected = Track([0.0, 1.0, 2.0, 3.0], [0.0, 2.0, 0.5, 1.5], tension=[0, 0, 0.5, 0])
    data = editor.curve_data()
    np.testing.assert_allclose(data["f"], expected(data["t"]))
    np.testing.assert_allclose(editor._curve.get_ydata(), expected(data["t"]))
    assert not np.allclose(before, data["f"])


def test_deleting_below_two_keys_shows_a_message_and_keeps_the_track(editor):
    editor.delete_key(0)
    editor.delete_key(0)
    kept = editor.track
    editor.delete_key(0)
    assert editor.track is kept and len(kept.keys.times) == 2
    assert "at least 2 keys" in editor.message.text


def test_a_good_edit_clears_the_message(editor):
    editor.add_key(1.0, 5.0)  # coincides with a key: refused
    assert "must not coincide" in editor.message.text
    editor.add_key(1.5, 5.0)
    assert editor.message.text == ""
    assert editor.track(1.5) == pytest.approx(5.0)
    assert editor.selected == 2


def test_moving_a_key_past_its_neighbour_is_clamped(editor):
    editor.move_key(1, t=10.0, value=3.0)
    times = editor.track.keys.times
    assert times[1] < times[2] and editor.track.keys.values[1] == 3.0


def _mouse(editor, name, t, value, dblclick=False):
    x, y = editor._ax_curve.transData.transform((t, value))
    event = MouseEvent(name, editor.canvas, x, y, button=1, dblclick=dblclick)
    editor.canvas.callbacks.process(name, event)


def test_dragging_a_key_with_the_mouse(editor):
    editor.canvas.draw()
    _mouse(editor, "button_press_event", 1.0, 2.0)
    assert editor.selected == 1
    _mouse(editor, "motion_notify_event", 1.2, 1.0)
    _mouse(editor, "button_release_event", 1.2, 1.0)
    keys = editor.track.keys
    assert keys.times[1] == pytest.approx(1.2, abs=1e-6)
    assert keys.values[1] == pytest.approx(1.0, abs=1e-6)


def test_double_click_adds_a_key(editor):
    editor.canvas.draw()
    _mouse(editor, "button_press_event", 2.5, 0.0, dblclick=True)
    assert len(editor.track.keys.times) == 5


def test_vector_track_edits_one_component():
    values = np.array([[0, 0, 0], [1, 2, 3], [2, 0, 1]], dtype=float)
    editor = KeyEditor(Track([0, 1, 2], values), throttle=0.0)
    editor.component.value = 1
    editor.move_key(1, value=-1.0)
    np.testing.assert_array_equal(editor.track.keys.values[1], [1, -1, 3])
    np.testing.assert_allclose(editor.curve_data()["key_values"], [0, -1, 0])


def test_interpolation_menu_rebuilds_and_disables_tcb(editor):
    editor.interpolation.value = "linear"
    assert editor.track.interpolation == "linear" and editor.tension.disabled
    assert editor.track(0.5) == pytest.approx(1.0)


def test_rejects_a_non_track():
    with pytest.raises(ValueError, match="`track` must be a sandbox.keyframing.track.Track; got list"):
        KeyEditor([1, 2])


def test_a_track_with_hand_set_tangents_is_edited_as_tcb_keys():
    times, values = [0.0, 1.0, 2.0], [0.0, 1.0, 0.0]
    hand = Track.from_tangents(times, values, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    assert hand.ends is None
    editor = KeyEditor(hand, throttle=0.0)
    assert editor.interpolation.value == "tcb" and editor.ends.value == "natural"
    editor.move_key(1, value=2.0)
    np.testing.assert_allclose(editor.track(np.linspace(0, 2, 9)),
                               Track(times, [0.0, 2.0, 0.0])(np.linspace(0, 2, 9)))
