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


def test_a_refused_edit_keeps_the_state_and_names_the_parameter(editor):
    state, shown = editor.state, editor._curve.get_ydata().copy()
    editor.move_key(1, t=float("nan"))
    assert "`t` must be finite" in editor.message.text
    editor.set_tcb(1, tension=3.0)
    assert "`tension` must lie in [-1, 1]" in editor.message.text
    assert editor.state is state and editor.track is state["track"]
    np.testing.assert_array_equal(editor._curve.get_ydata(), shown)
    editor.tension.value = 0.5  # the next good edit starts from the kept keys
    assert editor.message.text == ""
    assert editor.track.keys.tension.tolist() == [0, 0, 0.5, 0]
    assert editor.track.keys.times.tolist() == [0.0, 1.0, 2.0, 3.0]


def test_the_ends_menu_rebuilds_and_the_component_menu_only_redraws():
    times = [0.0, 1.0, 2.0, 3.0]
    values = np.array([[0, 0, 0], [1, 2, 3], [2, 0, 1], [0, 1, 0]], dtype=float)
    editor = KeyEditor(Track(times, values), throttle=0.0)
    editor.ends.value = "zero"
    assert editor.track.ends == "zero" and editor.state["ends"] == "zero"
    t = editor.curve_data()["t"]
    np.testing.assert_allclose(editor.track(t), Track(times, values, ends="zero")(t))
    assert not np.allclose(editor.track(t), Track(times, values)(t))
    state = editor.state
    editor.component.value = 2
    assert editor.state is state and editor.track is state["track"]
    np.testing.assert_allclose(editor._curve.get_ydata(), state["track"](t)[:, 2])
    np.testing.assert_allclose(editor._key_marks.get_ydata(), values[:, 2])


def test_selecting_a_key_shows_its_tcb_and_rebuilds_nothing():
    track = Track([0.0, 1.0, 2.0, 3.0], [0.0, 2.0, 0.5, 1.5], tension=[0, 0.5, 0, -0.25],
                  bias=[0, 0, 0.75, 0])
    editor = KeyEditor(track, throttle=0.0)
    assert editor.track is track  # shown as given until the first edit
    editor.canvas.draw()
    _mouse(editor, "button_press_event", 1.0, 2.0)
    _mouse(editor, "button_release_event", 1.0, 2.0)
    assert editor.selected == 1 and editor.tension.value == 0.5 and editor.bias.value == 0.0
    editor._select(2)
    assert editor.tension.value == 0.0 and editor.bias.value == 0.75
    assert "key 2" in editor.key_label.value and "t = 2.000 s" in editor.key_label.value
    assert editor.track is track


def test_a_drag_is_throttled_and_ends_where_the_key_is_let_go():
    import asyncio

    editor = KeyEditor(Track([0.0, 1.0, 2.0, 3.0], [0.0, 2.0, 0.5, 1.5]), throttle=0.2)
    editor.canvas.draw()
    built = []
    editor.observe(lambda change: built.append(change["new"]), "track")

    async def drag():
        _mouse(editor, "button_press_event", 1.0, 2.0)
        for k in range(1, 6):  # five moves well inside one throttle interval
            _mouse(editor, "motion_notify_event", 1.0 + 0.05 * k, 2.0 - 0.2 * k)
        assert len(built) == 1  # the first move at once, the others held
        _mouse(editor, "button_release_event", 1.25, 1.0)
        assert len(built) == 2  # letting go applies the last move held
        await asyncio.sleep(0.3)  # the held call then finds nothing left to do

    asyncio.run(drag())
    assert len(built) == 2
    keys = built[-1].keys
    assert keys.times[1] == pytest.approx(1.25, abs=1e-6)
    assert keys.values[1] == pytest.approx(1.0, abs=1e-6)
    assert "t = 1.250 s" in editor.key_label.value


def test_a_slider_change_held_by_the_throttle_goes_to_its_own_key():
    import asyncio

    editor = KeyEditor(Track([0.0, 1.0, 2.0, 3.0], [0.0, 2.0, 0.5, 1.5]), throttle=10.0)
    editor.canvas.draw()

    async def slide_then_pick():
        editor._select(1)
        editor.tension.value = 0.5  # at once
        editor.tension.value = 0.75  # held by the throttle
        assert editor.track.keys.tension.tolist() == [0, 0.5, 0, 0]
        _mouse(editor, "button_press_event", 2.0, 0.5)  # another key
        _mouse(editor, "button_release_event", 2.0, 0.5)

    asyncio.run(slide_then_pick())
    assert editor.track.keys.tension.tolist() == [0, 0.75, 0, 0]
    assert editor.selected == 2 and editor.tension.value == 0.0


def test_the_layout_is_the_labs(editor):
    canvas, menus, tcb, message = editor.children
    assert canvas is editor.canvas and message is editor.message.widget
    assert list(menus.children) == [editor.interpolation, editor.ends, editor.component,
                                    editor.delete_button]
    assert tcb.children[1] is editor.key_label
    assert list(tcb.children[0].children) == [editor.tension, editor.continuity, editor.bias]
    assert "anima-key-editor" in editor._dom_classes
