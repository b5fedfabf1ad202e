"""Tests for widgets.base.timer_player: the frame shown for a time, the controls, the timer.

The timer runs on a real asyncio loop with a short clip; nothing is asserted about how long
a tick takes, only about the order and the end of what was shown.
"""

import asyncio
import doctest

import ipywidgets as ipw
import numpy as np
import pytest

import widgets.base.timer_player as timer_player
from widgets.base.messages import MessageLine
from widgets.base.timer_player import TimerPlayer

TIMES = np.arange(7) / 30.0  # 0.2 s at 30 frames per second


def make(times=TIMES, **kwargs):
    shown = []
    return TimerPlayer(times, shown.append, **kwargs), shown


def test_the_docstring_example_runs():
    result = doctest.testmod(timer_player, report=True)
    assert result.failed == 0 and result.attempted > 0


def test_the_frame_for_a_time_is_the_nearest_one():
    times = np.array([0.0, 0.1, 0.4, 1.0])
    player, _ = make(times)
    rng = np.random.default_rng(0)
    for t in rng.uniform(-0.5, 1.5, 200):  # the slow obvious oracle: argmin of the distance
        distance = np.abs(times - t)
        nearest, second = np.sort(distance)[:2]
        if second - nearest > 1e-9:  # not half-way between two frames
            assert player.frame(t) == int(np.argmin(distance)), t
    assert [player.frame(t) for t in times] == [0, 1, 2, 3]
    assert player.frame(-10.0) == 0 and player.frame(10.0) == 3


def test_the_controls_carry_the_classes_the_browser_tests_find():
    player, _ = make()
    assert isinstance(player.widget, ipw.HBox)
    assert list(player.widget.children) == [player.play_button, player.pause_button,
                                            player.time_slider]
    assert "anima-play" in player.play_button._dom_classes
    assert "anima-pause" in player.pause_button._dom_classes
    assert "anima-scrubber" in player.time_slider._dom_classes
    assert (player.time_slider.min, player.time_slider.max) == (0.0, pytest.approx(0.2))
    assert player.time_slider.step == pytest.approx(1 / 30)
    assert player.duration == pytest.approx(0.2)


def test_moving_the_scrubber_shows_that_frame_and_seek_clamps():
    player, shown = make()
    player.time_slider.value = 0.1  # a drag
    assert shown == [3]
    player.seek(99.0)
    assert player.time_slider.value == pytest.approx(TIMES[-1]) and shown[-1] == 6
    player.seek(TIMES[-1])  # no change of the slider: the frame is shown all the same
    assert shown[-2:] == [6, 6]
    player.seek(-1.0)
    assert player.time_slider.value == 0.0 and shown[-1] == 0


def test_a_clip_that_starts_later_scrubs_from_its_first_frame():
    player, shown = make(TIMES + 2.0)
    assert player.time_slider.min == 2.0 and player.time_slider.value == 2.0
    player.seek(0.0)
    assert player.time_slider.value == 2.0
    player.play()  # no running loop: the last frame at once
    assert shown[-1] == TIMES.size - 1 and not player.playing


def test_the_timer_steps_forward_through_every_part_of_the_clip_and_ends_on_the_last_frame():
    player, shown = make()

    async def play_and_wait():
        player.play()
        assert player.playing
        while player.playing:
            await asyncio.sleep(0.01)

    asyncio.run(play_and_wait())
    assert len(shown) >= 3, f"only {len(shown)} frames shown during playback"
    assert shown == sorted(shown), "frames went backwards"
    assert shown[-1] == TIMES.size - 1 and player.time_slider.value == pytest.approx(TIMES[-1])
    assert not player.playing


def test_pause_stops_the_timer_and_play_starts_again_from_the_first_frame():
    player, shown = make(np.arange(61) / 30.0)  # 2 s

    async def start_pause_restart():
        player.play()
        await asyncio.sleep(0.1)
        player.pause()
        assert not player.playing
        stopped = len(shown)
        await asyncio.sleep(0.15)
        assert len(shown) == stopped, "frames shown after Pause"
        player.play()
        await asyncio.sleep(0.05)
        player.pause()

    asyncio.run(start_pause_restart())
    assert shown[-1] < 30, "after Play the clip ran from the start, not from where it stopped"
    assert shown.count(0) >= 2


def test_buttons_play_and_pause():
    player, shown = make()
    player.play_button.click()  # no running loop: the last frame
    assert shown[-1] == TIMES.size - 1
    player.pause_button.click()
    assert not player.playing


def test_a_refusal_from_the_view_is_shown_as_a_sentence():
    message = MessageLine()

    def show_frame(i):
        if i == 2:
            raise ValueError("frame 2 is refused")

    player = TimerPlayer(TIMES, show_frame, message=message)
    player.seek(TIMES[2])
    assert message.text == "frame 2 is refused" and message.level == "error"
    player.seek(TIMES[3])
    assert message.text == ""


@pytest.mark.parametrize("times, show, fps, words", [
    ([], print, 30, "at least one"),
    ([0.0, 0.5, 0.5], print, 30, "strictly increasing"),
    ([[0.0, 1.0]], print, 30, "dimension"),
    ([0.0, np.nan], print, 30, "finite"),
    ([0.0, 1.0], "not a function", 30, "callable"),
    ([0.0, 1.0], print, 0.0, "fps"),
    ([0.0, 1.0], print, -5, "fps"),
])
def test_bad_arguments_are_refused_naming_them(times, show, fps, words):
    with pytest.raises(ValueError, match=words):
        TimerPlayer(times, show, fps)
