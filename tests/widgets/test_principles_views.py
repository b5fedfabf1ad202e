"""widgets.principles_views headless: what the views of chapter 01 ship is the core's output,
every slider extreme is accepted or explained in the message line, and the contrasts they
teach are really there. (The easing and in-between views have their own test files.)
"""

import numpy as np
import pytest
from clip_views import F32, as_scalar_first, shipped, sweep_extremes

from sandbox.principles import ease
from sandbox.motion import ConstantAcceleration
from sandbox.principles import (
    bouncing_ball, deformation_matrix, exaggerate, spring_chain, spring_chain_max_dt,
    squash_stretch, three_phase_motion,
)
from sandbox.rotations import quat_angle_between, quat_from_axis_angle, quat_rotate
from widgets.principles_views import (
    AnticipationView,
    FollowThroughView,
    SquashStretchView,
    TimingView,
    playback_stretch_rotations,
)

# -- timing ------------------------------------------------------------------------------------
def test_timing_heads_turn_with_the_core_easing_and_the_slider_duration():
    view = TimingView(duration=1.2)
    t, values = shipped(view, view.heads[1], "quaternion")
    Q = as_scalar_first(values)
    start = TimingView.START
    x = (t - start) / 1.2
    expected = -TimingView.TURN + 2 * TimingView.TURN * ease("sine_in_out", x)
    turning = t < start + 2.4 + TimingView.PAUSE   # before any head turns back
    yaw = 2 * np.arctan2(Q[turning, 2], Q[turning, 0])
    np.testing.assert_allclose(yaw, expected[turning], **F32)
    view.duration_slider.value = 0.3
    assert view.state["durations"].tolist() == [0.25, 0.3, 2.4]


def test_heavy_box_is_the_core_push_and_slide_and_goes_less_far():
    view = TimingView(heavy_mass=6.0)
    t = view.state["t"]
    push = ConstantAcceleration(0.0, TimingView.FORCE / 6.0, TimingView.PUSH_TIME,
                                start=TimingView.START)
    during = t <= push.end
    np.testing.assert_allclose(view.state["x"]["heavy"][during], push(t[during]), rtol=1e-12)
    # closed form: F Tp^2 / (2 m) while pushed, then v1^2 / (2 b) braking, v1 = F Tp / m
    F, Tp, b = TimingView.FORCE, TimingView.PUSH_TIME, TimingView.FRICTION
    for name, m in (("light", 1.0), ("heavy", 6.0)):
        expected = F * Tp**2 / (2 * m) + (F * Tp / m) ** 2 / (2 * b)
        np.testing.assert_allclose(view.state["x"][name][-1], expected, rtol=1e-6)
    assert view.state["x"]["heavy"][-1] < 0.1 * view.state["x"]["light"][-1]
    view.mass_slider.value = 1.0
    np.testing.assert_allclose(view.state["x"]["heavy"], view.state["x"]["light"])
    assert view.box_labels["heavy"].material.map.string == "1 kg"


def test_timing_extremes_are_accepted():
    assert sweep_extremes(TimingView()) == ""


# -- squash and stretch ------------------------------------------------------------------------
def test_squash_tracks_are_the_core_scales_and_keep_the_volume():
    view = SquashStretchView(gain=0.3, max_stretch=2.5, restitution=0.6)
    ball = bouncing_ball(SquashStretchView.HEIGHT, SquashStretchView.DURATION, 1 / 60,
                         restitution=0.6, radius=SquashStretchView.RADIUS,
                         horizontal_speed=SquashStretchView.SPEED_X)
    scales, Q = squash_stretch(ball.v, ball.contact, gain=0.3, max_stretch=2.5)
    t, shipped_scales = shipped(view, view.ball, "scale")
    np.testing.assert_allclose(t, ball.t, **F32)
    np.testing.assert_allclose(shipped_scales, scales, **F32)
    np.testing.assert_allclose(np.prod(view.state["scales"], axis=1), 1.0, atol=1e-12)
    # the rotations shipped give the same deformation as the core's
    _, q_values = shipped(view, view.ball, "quaternion")
    np.testing.assert_allclose(deformation_matrix(scales, as_scalar_first(q_values)),
                               deformation_matrix(scales, Q), atol=1e-5)
    assert "volume" in view.readout.value


def test_the_ball_visibly_changes_shape_and_rigid_keeps_it_round():
    view = SquashStretchView()
    s = view.state["scales"]
    assert s[:, 1].max() > 1.4 and s[view.state["ball"].contact, 1].min() < 0.75
    stretched = s[:, 1].max()
    view.gain.value = 0.5
    assert view.state["scales"][:, 1].max() > stretched  # more gain, more stretch
    view.rigid.value = True
    np.testing.assert_array_equal(view.state["scales"], 1.0)
    _, shipped_scales = shipped(view, view.ball, "scale")
    np.testing.assert_array_equal(shipped_scales, 1.0)


def test_playback_rotations_never_jump_half_a_turn_but_deform_alike():
    ball = bouncing_ball(1.4, 3.0, 1 / 60, horizontal_speed=0.8)
    scales, Q = squash_stretch(ball.v, ball.contact)
    smooth = playback_stretch_rotations(Q)
    big = ball.t[1:] < 2.0  # the large bounces (later ones are a frame or two apart)
    jumps = quat_angle_between(Q[:-1], Q[1:], degrees=True)
    assert jumps[big].max() > 150  # the core's shortest arcs flip at each impact
    assert quat_angle_between(smooth[:-1], smooth[1:], degrees=True)[big].max() < 30
    np.testing.assert_allclose(deformation_matrix(scales, smooth), deformation_matrix(scales, Q),
                               atol=1e-12)


def test_squash_extremes_are_accepted():
    view = SquashStretchView()
    assert sweep_extremes(view) == ""
    view.max_stretch.value = 1.0
    np.testing.assert_allclose(view.state["scales"], 1.0)


# -- anticipation and exaggeration -------------------------------------------------------------
def test_anticipation_is_the_core_three_phases_times_the_gain():
    view = AnticipationView(anticipation=0.3, overshoot=0.2, gain=1.5)
    t = view.state["t"]
    s = {k: w.value for k, w in view.sliders.items()}
    motion = three_phase_motion(t - AnticipationView.LEAD, 0.0, AnticipationView.TARGET,
                                anticipation_time=s["anticipation_time"],
                                action_time=s["action_time"], settle_time=s["settle_time"],
                                anticipation=0.3, overshoot=0.2)
    np.testing.assert_allclose(view.state["phased"],
                               exaggerate(motion.value, view.state["plain"], 1.5))
    # the wind-up goes the other way first, by the asked fraction (times the gain)
    wind_up = view.state["phased"].max()
    assert wind_up > 0.3 * abs(AnticipationView.TARGET)
    view.sliders["gain"].value = 0.0
    np.testing.assert_allclose(view.state["phased"], view.state["plain"])
    _, q_values = shipped(view, view.arms["phased"], "quaternion")
    angle = 2 * np.arctan2(q_values[:, 2], q_values[:, 3])  # about +z, (x, y, z, w) order
    np.testing.assert_allclose(angle, view.state["plain"], **F32)


def test_anticipation_plot_follows_the_sliders():
    view = AnticipationView()
    before = view.plot.widget.value
    view.sliders["anticipation"].value = 0.4
    np.testing.assert_allclose(view._lines["phased"].get_ydata(), np.rad2deg(view.state["phased"]))
    assert view.plot.widget.value != before
    assert sweep_extremes(view) == ""


# -- follow-through ----------------------------------------------------------------------------
def test_spring_hair_is_the_core_chain_and_rigid_hair_keeps_its_shape():
    view = FollowThroughView(stiffness=80.0, damping=0.1)
    state = view.state
    substeps = round(1 / 60 / state["sim_dt"])
    t_sim = np.arange((state["t"].size - 1) * substeps + 1) * state["sim_dt"]
    turn = quat_from_axis_angle([0.0, 1.0, 0.0], view._head_angle(t_sim))
    lead = FollowThroughView.CENTRES["spring"] + quat_rotate(turn, FollowThroughView.ANCHOR)
    chain = spring_chain(lead, state["sim_dt"], n_masses=FollowThroughView.MASSES,
                         rest_length=FollowThroughView.REST,
                         stiffness=80.0, damping=0.1, mass=FollowThroughView.MASS,
                         drag=FollowThroughView.DRAG)[::substeps]
    np.testing.assert_allclose(state["chains"]["spring"], chain)
    rigid = state["chains"]["rigid"]
    lengths = np.linalg.norm(np.diff(rigid, axis=1), axis=-1)
    np.testing.assert_allclose(lengths, lengths[:1].repeat(len(lengths), 0), atol=1e-12)


def test_after_the_head_stops_only_the_spring_hair_keeps_moving():
    view = FollowThroughView()
    t = view.state["t"]
    stop = FollowThroughView.START + view.sliders["turn_time"].value
    after = (t > stop + 0.2) & (t < stop + 1.0)
    for name, moving in (("spring", True), ("rigid", False)):
        tip = view.state["chains"][name][:, -1]
        speed = np.linalg.norm(np.diff(tip, axis=0), axis=1) * 60
        assert (speed[after[1:]].max() > 0.05) == moving, name


def test_hair_is_stable_at_every_stiffness():
    view = FollowThroughView()
    assert sweep_extremes(view) == ""
    view.sliders["stiffness"].value = 400.0
    view.sliders["damping"].value = 0.0
    assert np.abs(view.state["chains"]["spring"]).max() < 5  # no blow-up
    limit = spring_chain_max_dt(FollowThroughView.MASSES, 400.0, 0.0, FollowThroughView.MASS,
                                FollowThroughView.DRAG)
    assert view.state["sim_dt"] <= 0.5 * limit


def test_a_refused_update_keeps_the_clip_and_explains(monkeypatch):
    view = SquashStretchView()
    tracks = view.player.tracks

    def refuse():
        raise ValueError("`restitution` must lie in [0, 1]; got 2")

    monkeypatch.setattr(view, "compute", refuse)
    view.update()
    assert view.player.tracks == tracks and "restitution" in view.message.text


@pytest.mark.parametrize("cls", [TimingView, SquashStretchView, AnticipationView,
                                 FollowThroughView])
def test_every_view_starts_clean_with_one_player(cls):
    view = cls()
    assert view.message.text == ""
    assert view.player.widget in view.children
    assert view.player.duration == pytest.approx(view.state["duration"])
