"""Tests for widgets.base.playback: what the clip ships to three.js, and what the controls send.

The browser side (motion, scrubbing on screen) is tested in tests/browser; here the
messages to the browser are recorded by replacing ``AnimationAction.send``.
"""

import numpy as np
import pytest
import pythreejs as p3
from scipy.spatial.transform import Rotation

import widgets.base.playback as playback
from widgets.base.playback import ClipPlayer, keyframe_tracks, play_clip
from widgets.base.viewer import Viewer3D, make_mesh

T = np.linspace(0.0, 2.0, 21)
P = np.stack([np.cos(np.pi * T), 0.3 + 0.0 * T, np.sin(np.pi * T)], axis=1)


@pytest.fixture
def sent(monkeypatch):
    """Custom messages (play/pause/stop) sent to any AnimationAction, as (action, type)."""
    log = []
    monkeypatch.setattr(
        p3.AnimationAction, "send",
        lambda self, content, buffers=None: log.append((self, content["type"])),
    )
    return log


@pytest.fixture
def clock(monkeypatch):
    """A controllable monotonic clock for the player's playhead estimate."""
    now = [100.0]
    monkeypatch.setattr(playback._time, "monotonic", lambda: now[0])
    return now


def types(log):
    return [kind for _, kind in log]


def shown(player):
    """Pretend the browser displays the renderer."""
    player.viewer.renderer._view_count = 1


# -- what is shipped -----------------------------------------------------------------------
def test_tracks_carry_the_given_times_and_values():
    viewer = Viewer3D()
    ball = make_mesh("sphere", "ball")
    S = np.column_stack([1 + T, np.ones_like(T), 2 - T / 2])
    opacity = np.linspace(1.0, 0.2, T.size)
    made, end = keyframe_tracks(viewer, {ball: {"position": (T, P), "scale": (T, S),
                                                "opacity": (T, opacity)}})
    assert end == 2.0
    by_name = {track.name: track for track in made}
    assert set(by_name) == {"ball.position", "ball.scale", "ball.material.opacity"}
    assert isinstance(by_name["ball.position"], p3.VectorKeyframeTrack)
    assert isinstance(by_name["ball.scale"], p3.VectorKeyframeTrack)
    assert isinstance(by_name["ball.material.opacity"], p3.NumberKeyframeTrack)
    for track, values in [(by_name["ball.position"], P), (by_name["ball.scale"], S),
                          (by_name["ball.material.opacity"], opacity)]:
        assert track.times.dtype == np.float32 and track.values.dtype == np.float32
        np.testing.assert_array_equal(track.times, T.astype(np.float32))
        np.testing.assert_array_equal(track.values, values.astype(np.float32))
        assert track.interpolation == "InterpolateLinear"
    assert ball.material.transparent  # needed for the opacity to show
    assert "ball" in viewer  # added on the way


def test_quaternion_track_is_in_threejs_order_like_scipy_as_quat():
    rotations = Rotation.from_rotvec(np.outer(T, [0.0, np.pi / 2, 0.0]))
    Q = rotations.as_quat(scalar_first=True)
    viewer = Viewer3D()
    viewer.add(make_mesh("arrow", "needle"))
    (track,), _ = keyframe_tracks(viewer, {"needle": {"quaternion": (T, Q)}})
    assert isinstance(track, p3.QuaternionKeyframeTrack) and track.name == "needle.quaternion"
    # scipy's as_quat() is scalar-last, the order three.js uses; float32 on the wire.
    np.testing.assert_allclose(track.values, rotations.as_quat(), atol=1e-7)
    np.testing.assert_array_equal(track.times, T.astype(np.float32))


def test_step_interpolation_maps_to_discrete():
    viewer = Viewer3D()
    (track,), _ = keyframe_tracks(viewer, {make_mesh("sphere", "b"): {"position": (T, P)}}, "step")
    assert track.interpolation == "InterpolateDiscrete"


def test_given_arrays_are_not_modified():
    times, values = T.copy(), P.copy()
    keyframe_tracks(Viewer3D(), {make_mesh("sphere", "b"): {"position": (times, values)}})
    np.testing.assert_array_equal(times, T)
    np.testing.assert_array_equal(values, P)


def test_player_builds_one_clip_and_one_action():
    viewer = Viewer3D()
    player = ClipPlayer(viewer, {make_mesh("sphere", "ball"): {"position": (T, P)}})
    assert player.duration == 2.0 and player.clip.duration == 2.0
    assert player.clip.tracks == player.tracks
    assert player.action.clip is player.clip and player.action.mixer is player.mixer
    assert player.action.localRoot is viewer.scene and player.mixer.rootObject is viewer.scene
    assert player.action.loop == "LoopRepeat" and player.action.clampWhenFinished
    assert player.time_slider.max == 2.0 and player.time_slider.value == 0.0
    link = player._link
    assert link.source == (player.time_slider, "value") and link.target == (player.action, "time")
    assert viewer.widget in player.widget.children
    bundle = player._repr_mimebundle_()
    assert bundle["application/vnd.jupyter.widget-view+json"]["model_id"] == player.widget.model_id


def test_explicit_duration_and_loop_off():
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}}, 3.0, loop=False)
    assert player.duration == 3.0 and player.action.loop == "LoopOnce"


def test_interpolation_and_time_step_carry_over_to_new_tracks():
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}},
                        interpolation="step", time_step=0.05)
    assert player.time_slider.step == 0.05
    player.set_tracks({"b": {"position": (T, P)}})
    assert player.tracks[0].interpolation == "InterpolateDiscrete" and player.time_slider.step == 0.05
    player.set_tracks({"b": {"position": (T, P)}}, interpolation="linear")
    assert player.tracks[0].interpolation == "InterpolateLinear"
    with pytest.raises(ValueError, match="`time_step` must be a finite positive number; got 0"):
        ClipPlayer(Viewer3D(), {make_mesh("sphere", "c"): {"position": (T, P)}}, time_step=0)


def test_short_clips_get_a_finer_scrubber():
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T / 10, P)}})
    assert player.time_slider.step == pytest.approx(0.2 / 50)


def test_play_clip_one_call():
    player = play_clip({make_mesh("sphere", "ball"): {"position": (T, P)}}, loop=False)
    assert isinstance(player.viewer, Viewer3D) and player.viewer.names == ("ball",)
    assert not player.loop


# -- bad input -----------------------------------------------------------------------------
@pytest.mark.parametrize(
    "tracks, message",
    [
        ({}, "`tracks` must be a non-empty mapping"),
        ({"ghost": {"position": (T, P)}}, "no object named 'ghost' in the viewer"),
        ({3: {"position": (T, P)}}, "keys must be pythreejs objects or object names; got int"),
        ({"ball": {}}, r"`tracks\['ball'\]` must be a non-empty mapping"),
        ({"ball": {"color": (T, P)}}, r"property` must be one of 'position', 'scale', 'quaternion', 'opacity'; got 'color'"),
        ({"ball": {"position": T}}, r"`tracks\['ball'\]\['position'\]` must be a pair \(times, values\)"),
        ({"ball": {"position": (T[::-1], P)}}, r"times` must be strictly increasing; got 2, 1.9 at index 1"),
        ({"ball": {"position": (T - 1, P)}}, "times` must be non-negative"),
        ({"ball": {"position": (T[:5], P)}}, r"values` must have one sample per time, shape \(5, 3\); got shape \(21, 3\)"),
        ({"ball": {"position": (T, P[:, :2])}}, r"values` must have shape \(\.\.\., 3\); got shape \(21, 2\)"),
        ({"ball": {"position": (T, np.where(T[:, None] > 1, np.nan, P))}}, "values` must be finite; got nan at index"),
        ({"ball": {"quaternion": (T, np.tile([2.0, 0, 0, 0], (21, 1)))}}, r"must be unit quaternions \[s, x, y, z\]; got norm 2 at index 0"),
        ({"ball": {"opacity": (T, np.full(21, 1.5))}}, r"values` must lie in \[0, 1\]; got 1.5 at index 0"),
        ({"ball": {"position": ([], [])}}, "must hold at least one time"),
    ],
)
def test_bad_tracks(tracks, message):
    viewer = Viewer3D()
    viewer.add(make_mesh("sphere", "ball"))
    with pytest.raises(ValueError, match=message):
        ClipPlayer(viewer, tracks)


def test_opacity_needs_a_mesh():
    viewer = Viewer3D()
    viewer.add(make_mesh("arrow", "arrow"))
    with pytest.raises(ValueError, match="needs a mesh with one material; 'arrow' is a Group"):
        ClipPlayer(viewer, {"arrow": {"opacity": (T, np.ones(21))}})


def test_other_bad_arguments():
    ball = make_mesh("sphere", "ball")
    with pytest.raises(ValueError, match="`viewer` must be a widgets.base.viewer.Viewer3D; got dict"):
        ClipPlayer({}, {ball: {"position": (T, P)}})
    with pytest.raises(ValueError, match="`interpolation` must be one of 'linear', 'step'; got 'cubic'"):
        ClipPlayer(Viewer3D(), {ball: {"position": (T, P)}}, interpolation="cubic")
    with pytest.raises(ValueError, match="needs a positive `duration`"):
        ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": ([0.0], [[0, 0, 0]])}})
    with pytest.raises(ValueError, match="`duration` must be a finite positive number; got -1"):
        ClipPlayer(Viewer3D(), {make_mesh("sphere", "c"): {"position": (T, P)}}, duration=-1)
    with pytest.raises(ValueError, match="must be a non-empty string"):
        ClipPlayer(Viewer3D(), {p3.Group(): {"position": (T, P)}})


# -- controls and what they send ------------------------------------------------------------
def test_nothing_is_sent_before_a_view_exists(sent):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}})
    player.play()  # a play sent now would be lost in the browser (BROWSER_NOTES trap 2)
    assert sent == [] and not player.playing


def test_first_view_draws_the_paused_frame(sent):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}})
    shown(player)
    assert types(sent) == ["play", "pause"] and not player.playing
    assert player.action.timeScale == 0.0  # frozen while paused
    player.viewer.renderer._view_count = 2  # a second view: nothing new
    assert types(sent) == ["play", "pause"]


def test_autoplay_and_a_play_pressed_early_start_with_the_view(sent):
    for make in (lambda p: ClipPlayer(Viewer3D(), p, autoplay=True),
                 lambda p: ClipPlayer(Viewer3D(), p)):
        sent.clear()
        player = make({make_mesh("sphere", "b"): {"position": (T, P)}})
        if not player._want_play:
            player.play()
        shown(player)
        assert types(sent) == ["play"] and player.playing
        assert player.action.timeScale == 1.0


def test_play_pause_buttons(sent, clock):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}})
    shown(player)
    sent.clear()
    player.play_button.click()
    assert types(sent) == ["play"] and player.playing
    player.play_button.click()  # already playing: no second render hook
    assert types(sent) == ["play"]
    clock[0] += 0.75
    assert player.time == pytest.approx(0.75)
    player.pause_button.click()
    assert types(sent) == ["play", "pause"] and not player.playing
    assert player.action.timeScale == 0.0
    player.pause()
    assert types(sent) == ["play", "pause"]
    assert player.message.text == ""


def test_playhead_estimate_wraps_when_looping_and_stops_at_the_end_otherwise(sent, clock):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}})
    shown(player)
    player.play()
    clock[0] += 2.5
    assert player.time == pytest.approx(0.5)
    player.loop = False  # re-anchors at the looped time
    assert player.action.loop == "LoopOnce"
    clock[0] += 10.0
    assert player.time == 2.0
    player.loop = True
    assert player.action.loop == "LoopRepeat"


def test_scrubbing_while_paused_draws_once_per_real_change(sent):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}})
    shown(player)
    sent.clear()
    player.time_slider.value = 0.5  # in the browser jslink has set action.time already
    assert types(sent) == ["play", "pause"]
    player.time_slider.value = 0.5 + 1e-4  # the browser echoing the drawn time back
    assert types(sent) == ["play", "pause"]
    player.seek(1.25)
    assert types(sent) == ["play", "pause"] * 2
    player.seek(99.0)
    assert player.time_slider.value == 2.0
    with pytest.raises(ValueError, match="`t` must be a finite non-negative number; got -1"):
        player.seek(-1)


def test_scrubbing_while_playing_sends_nothing_and_moves_the_estimate(sent, clock):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}})
    shown(player)
    player.play()
    sent.clear()
    clock[0] += 0.3
    player.time_slider.value = 1.5
    assert sent == []
    clock[0] += 0.2
    assert player.time == pytest.approx(1.7)


def test_play_after_the_end_of_a_non_looping_clip_restarts(sent):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}}, loop=False)
    shown(player)
    player.time_slider.value = 2.0  # paused at the end
    sent.clear()
    player.play()
    assert types(sent) == ["play"] and player.action.time == 0.0 and player._anchor_time == 0.0


def test_play_while_playing_past_the_end_restarts_without_a_second_render_hook(sent, clock):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "b"): {"position": (T, P)}}, loop=False)
    shown(player)
    player.play()
    clock[0] += 5.0  # ended in the browser; the kernel has not paused yet
    sent.clear()
    player.play()
    assert types(sent) == ["pause", "play"] and player.action.time == 0.0
    assert player.time == 0.0


def test_set_tracks_replaces_the_clip_and_keeps_the_scene(sent):
    viewer = Viewer3D()
    ball = make_mesh("sphere", "ball")
    player = ClipPlayer(viewer, {ball: {"position": (T, P)}})
    shown(player)
    player.seek(1.0)
    old_action, old_clip, old_tracks, old_link = player.action, player.clip, player.tracks, player._link
    children = viewer.scene.children
    sent.clear()
    T2 = np.linspace(0.0, 4.0, 9)
    P2 = np.zeros((9, 3))
    player.set_tracks({"ball": {"position": (T2, P2)}})
    assert sent[0] == (old_action, "stop")  # unhook the old clip first
    assert types(sent[1:]) == ["play", "pause"] and all(a is player.action for a, _ in sent[1:])
    assert old_action.comm is None and old_clip.comm is None and old_link.comm is None
    assert all(track.comm is None for track in old_tracks)
    assert player.action is not old_action and player.duration == 4.0
    np.testing.assert_array_equal(player.tracks[0].times, T2.astype(np.float32))
    assert player.time_slider.max == 4.0 and player.time_slider.value == 1.0
    assert player.action.time == 1.0  # the playhead carried over
    assert player._link.target == (player.action, "time")
    assert viewer.scene.children == children


def test_set_tracks_while_playing_keeps_playing(sent):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "ball"): {"position": (T, P)}})
    shown(player)
    player.play()
    sent.clear()
    player.set_tracks({"ball": {"position": (T, P[::-1])}})
    assert types(sent) == ["stop", "play"] and player.playing


def test_bad_set_tracks_keeps_the_current_clip(sent):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "ball"): {"position": (T, P)}})
    action = player.action
    with pytest.raises(ValueError, match="strictly increasing"):
        player.set_tracks({"ball": {"position": (T[::-1], P)}})
    assert player.action is action and action.comm is not None


def test_close_stops_and_closes(sent):
    player = ClipPlayer(Viewer3D(), {make_mesh("sphere", "ball"): {"position": (T, P)}})
    shown(player)
    action = player.action
    player.close()
    assert sent[-1] == (action, "stop")
    assert player.widget.comm is None and action.comm is None
