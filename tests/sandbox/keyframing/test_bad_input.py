"""Bad input to the principles, easing, keyframing and motion-control modules: every public
entry refuses it by name, resources have documented limits, and finite input never comes
back as NaN or infinity.

Covers sandbox.principles.principles, easing, keyframes, keysets, curves, interval_lookup, motion and
arclength, one test (or parametrized table) per kind of fault.
"""

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from bad_input import assert_complex_refused, entry_label, spoiled

from sandbox.keyframing import track as keyframes
from sandbox.principles import principles
from sandbox.motion import arc_length, ArcLengthTable
from sandbox.motion import CircleArc, CubicBezier, Helix
from sandbox.principles import (
    cubic_bezier, CubicBezierEasing, ease, ease_derivative, Easing, EASINGS,
)
from sandbox.keyframing import IntervalLookup, search_interval
from sandbox.keyframing import (
    check_keys, frame_times, hermite_segment, Keys, printed_tcb_tangents, tcb_tangents, Track,
)
from sandbox.keyframing import Animation, delete_key, insert_key, move_key, nearest_key
from sandbox.motion import (
    ConstantAcceleration, ConstantSpeed, DistanceCurve, EaseInOut, from_acceleration,
    from_velocity, reparameterize,
)
from sandbox.principles import (
    bouncing_ball, deformation_matrix, exaggerate, quat_aligning_y, spring_chain,
    spring_chain_max_dt, squash_stretch, three_phase_motion,
)

TIMES, VALUES = [0.0, 1.0, 2.0], [0.0, 1.0, 0.5]
TRACK = Track(TIMES, VALUES)
KEYS = TRACK.keys
VECTOR_KEYS = Track([0.0, 1.0], [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]).keys
TABLE = ArcLengthTable(Helix(), 0.0, 1.0, 50)
SMOOTH = EASINGS["smoothstep"]
MOTION = ConstantSpeed(1.0, 2.0)
PATH = reparameterize(Helix(), ConstantSpeed(0.5, 2.0), u0=0.0, u1=1.0)
Q = [0.9, 0.1, -0.3, 0.2]

# (entry, keyword arguments that work, parameter to spoil)
ENTRIES = [
    (quat_aligning_y, dict(direction=[1.0, 2.0, 3.0]), "direction"),
    (squash_stretch, dict(v=[1.0, -2.0, 0.0]), "v"),
    (squash_stretch, dict(v=[1.0, -2.0, 0.0], gain=0.15), "gain"),
    (squash_stretch, dict(v=[1.0, -2.0, 0.0], max_stretch=2.0), "max_stretch"),
    (squash_stretch, dict(v=[1.0, -2.0, 0.0], normal=[0.0, 1.0, 0.0]), "normal"),
    (deformation_matrix, dict(scales=[1.0, 2.0, 0.5], Q=Q), "scales"),
    (deformation_matrix, dict(scales=[1.0, 2.0, 0.5], Q=Q), "Q"),
    (bouncing_ball, dict(height=1.0), "height"),
    (bouncing_ball, dict(dt=0.05), "dt"),
    (bouncing_ball, dict(restitution=0.7), "restitution"),
    (bouncing_ball, dict(horizontal_speed=0.5), "horizontal_speed"),
    (spring_chain_max_dt, dict(n_masses=3, stiffness=80.0, damping=0.1, mass=0.05), "mass"),
    (spring_chain, dict(lead=np.zeros((5, 3)), dt=1 / 120), "lead"),
    (spring_chain, dict(lead=np.zeros((5, 3)), dt=1 / 120), "dt"),
    (spring_chain, dict(lead=np.zeros((5, 3)), dt=1 / 120, gravity=[0, -9.81, 0]), "gravity"),
    (three_phase_motion, dict(t=[0.0, 0.3], start=0.0, target=1.0), "t"),
    (three_phase_motion, dict(t=[0.0, 0.3], start=0.0, target=1.0), "target"),
    (three_phase_motion, dict(t=[0.0, 0.3], start=0.0, target=1.0, overshoot=0.1), "overshoot"),
    (exaggerate, dict(x=[0.0, 1.0], reference=0.5, gain=1.5), "reference"),
    (exaggerate, dict(x=[0.0, 1.0], reference=0.5, gain=1.5), "gain"),
    (ease, dict(name="quad_in", x=[0.0, 0.5]), "x"),
    (ease_derivative, dict(name="quad_in", x=[0.0, 0.5]), "x"),
    (SMOOTH.__call__, dict(x=[0.2]), "x"),
    (cubic_bezier, dict(x1=0.4, y1=0.0, x2=0.6, y2=1.0), "x1"),
    (cubic_bezier, dict(x1=0.4, y1=0.0, x2=0.6, y2=1.0), "y2"),
    (check_keys, dict(times=TIMES, values=VALUES), "times"),
    (check_keys, dict(times=TIMES, values=VALUES), "values"),
    (tcb_tangents, dict(times=TIMES, values=VALUES, tension=0.2), "tension"),
    (printed_tcb_tangents, dict(times=TIMES, values=VALUES, bias=0.2), "bias"),
    (hermite_segment, dict(p0=0.0, p1=1.0, m0=0.0, m1=0.0, x=[0.5]), "m1"),
    (hermite_segment, dict(p0=0.0, p1=1.0, m0=0.0, m1=0.0, x=[0.5]), "x"),
    (frame_times, dict(start=0.0, end=1.0, fps=30.0), "start"),
    (frame_times, dict(start=0.0, end=1.0, fps=30.0), "end"),
    (frame_times, dict(start=0.0, end=1.0, fps=30.0), "fps"),
    (Track, dict(times=TIMES, values=VALUES, continuity=0.1), "continuity"),
    (Track.from_tangents, dict(times=TIMES, values=VALUES, incoming=[0.0] * 3,
                               outgoing=[0.0] * 3), "outgoing"),
    (TRACK.__call__, dict(t=[0.5]), "t"),
    (Track(TIMES, VALUES, "linear", extrapolation="linear").__call__, dict(t=[5.0]), "t"),
    (TRACK.derivative, dict(t=[0.5]), "t"),
    (TRACK.sample, dict(fps=30.0), "fps"),
    (insert_key, dict(keys=KEYS, t=0.5, value=0.3), "t"),
    (insert_key, dict(keys=KEYS, t=0.5, value=0.3), "value"),
    (move_key, dict(keys=KEYS, index=1, t=0.7), "t"),
    (nearest_key, dict(keys=KEYS, t=0.9, value=1.0), "t"),
    (nearest_key, dict(keys=KEYS, t=0.9, value=1.0), "value"),
    (nearest_key, dict(keys=KEYS, t=0.9, value=1.0, t_scale=1.0), "t_scale"),
    (nearest_key, dict(keys=KEYS, t=0.9, value=1.0, value_scale=1.0), "value_scale"),
    (Animation({"x": TRACK}).sample, dict(fps=30.0), "fps"),
    (Helix, dict(radius=2.0, pitch=0.5), "pitch"),
    (Helix().__call__, dict(u=[0.5]), "u"),
    (CircleArc().derivative, dict(u=[0.5]), "u"),
    (CubicBezier().__call__, dict(u=[0.5]), "u"),
    (search_interval, dict(nodes=[0.0, 1.0, 3.0], values=[0.5]), "values"),
    (IntervalLookup, dict(nodes=[0.0, 1.0, 3.0]), "nodes"),
    (IntervalLookup([0.0, 1.0, 3.0]).__call__, dict(values=[0.5]), "values"),
    (ConstantAcceleration, dict(v0=0.0, acceleration=2.0, duration=3.0), "acceleration"),
    (ConstantSpeed, dict(speed=2.0, duration=3.0, start=0.0), "start"),
    (EaseInOut, dict(distance=10.0, duration=4.0, accel_fraction=0.25), "accel_fraction"),
    (DistanceCurve, dict(times=[0.0, 1.0], distances=[0.0, 5.0]), "distances"),
    (MOTION.derivative, dict(t=[0.5]), "t"),
    (from_velocity, dict(velocity=[1.0, 2.0], times=[0.0, 1.0]), "velocity"),
    (from_acceleration, dict(acceleration=[1.0, 2.0], times=[0.0, 1.0], v0=0.0), "v0"),
    (PATH.__call__, dict(t=[0.5]), "t"),
    (PATH.derivative, dict(t=[0.5]), "t"),
    (arc_length, dict(curve=Helix(), u0=0.0, u1=1.0), "u1"),
    (arc_length, dict(curve=Helix(), u0=0.0, u1=1.0, epsrel=1e-10), "epsrel"),
    (ArcLengthTable, dict(curve=Helix(), u0=0.0, u1=1.0), "u0"),
    (TABLE.s, dict(u=[0.5]), "u"),
    (TABLE.u, dict(s=[0.5]), "s"),
    (TABLE.u, dict(s=[0.5], tol=1e-12), "tol"),
]


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_complex_input_is_refused_by_name(entry):
    assert_complex_refused(entry)


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_nan_and_text_are_refused_by_name(entry):
    fn, kwargs, name = entry
    with pytest.raises(ValueError, match=f"`{name}`"):
        fn(**spoiled(kwargs, name, lambda a: np.full(a.shape, np.nan)))
    with pytest.raises(ValueError, match=f"`{name}`"):
        fn(**{**kwargs, name: "abc"})


# -- guards: frame limits, bounded loops ---------------------------------------------------------

@pytest.mark.parametrize("sample", [TRACK.sample, Animation({"x": TRACK}).sample,
                                    lambda fps: (frame_times(0.0, 2.0, fps), None)])
def test_sampling_has_a_documented_frame_limit(sample, monkeypatch):
    with pytest.raises(ValueError, match=r"`fps` = 1e\+09 .* gives 2,000,000,001 frames, more "
                                         r"than the limit 1,000,000; lower `fps` or raise "
                                         r"sandbox.keyframing.track.MAX_FRAMES"):
        sample(1e9)
    monkeypatch.setattr(keyframes, "MAX_FRAMES", 100)
    assert sample(49.5)[0].shape == (100,)  # up to the limit ...
    with pytest.raises(ValueError, match="limit 100"):
        sample(50.0)  # ... and not one frame more


@pytest.mark.parametrize("fps", [np.nan, np.inf, 0.0, -30.0, True, 1 + 1j])
def test_a_bad_fps_cannot_switch_the_frame_limit_off(fps):
    with pytest.raises(ValueError, match="`fps`"):
        TRACK.sample(fps)


def test_frame_counts_that_overflow_are_refused():
    with pytest.raises(ValueError, match="more than can be counted frames"):
        frame_times(-1e308, 1e308, 1.0)
    with pytest.raises(ValueError, match="`end` must be later than `start`"):
        frame_times(1.0, 0.0, 30.0)
    with pytest.raises(ValueError, match="more than can be counted frames.*MAX_FRAMES"):
        bouncing_ball(duration=1e300, dt=1e-300)


def test_the_bounce_loop_has_a_work_bound(monkeypatch):
    monkeypatch.setattr(principles, "MAX_FRAMES", 1000)
    with pytest.raises(ValueError, match="more than 1,000 bounces; raise `rest_speed`"):
        bouncing_ball(height=1e-12, restitution=1.0, rest_speed=1e-300, duration=1.0, dt=0.1)


def test_spring_chain_sizes_are_checked_before_allocating():
    with pytest.raises(ValueError, match="200,000,002 frames, more than the limit"):
        spring_chain(np.zeros((2, 3)), 1e-6, n_masses=10**8)
    with pytest.raises(ValueError, match="`n_masses` must be an integer >= 1; got 2.0"):
        spring_chain(np.zeros((2, 3)), 1e-6, n_masses=2.0)


# -- finite input never gives NaN or infinity ---------------------------------------------------

@pytest.mark.parametrize("interpolation", ["catmull-rom", "tcb"])
@pytest.mark.parametrize("times", [[0.0, 1e-300, 2e-300], [0.0, 1e200, 2e200]])
def test_keys_too_close_or_too_far_apart_for_their_values_are_refused(times, interpolation):
    with pytest.raises(ValueError, match=r"`times` and `values` give a curve that floating "
                                         r"point cannot represent between keys 0 and 1"):
        Track(times, [0.0, 1.0, 0.0], interpolation)


def test_close_keys_that_the_curve_can_represent_still_work():
    fine = Track([0.0, 1e-100, 2e-100], [0.0, 1.0, 0.0], "catmull-rom")
    np.testing.assert_allclose(fine([0.0, 5e-101, 1e-100, 2e-100]), [0.0, 0.6875, 1.0, 0.0],
                               atol=1e-15)
    linear = Track([0.0, 1e-300], [0.0, 1.0], "linear")  # slope 1e300 is representable
    assert linear(5e-301) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="floating point cannot represent"):
        Track([0.0, 1e-310], [0.0, 1.0], "linear")  # slope 1e310 is not


def test_values_whose_differences_overflow_are_refused():
    with pytest.raises(ValueError, match="difference between keys 0 and 1 overflows"):
        Track([0.0, 1.0], [-1e308, 1e308])
    with pytest.raises(ValueError, match="`times` must span a finite duration"):
        Track([-1e308, 1e308], [0.0, 1.0])


def test_extrapolation_that_overflows_raises_by_name():
    linear = Track([0.0, 1.0], [0.0, 10.0], "linear", extrapolation="linear")
    with pytest.raises(ValueError, match="`t` = 1e\\+308 is too far outside the keys"):
        linear(1e308)
    assert linear(1e306) == pytest.approx(1e307)


finite = st.floats(-1e308, 1e308, allow_nan=False)


@given(st.lists(finite, min_size=3, max_size=3, unique=True).map(sorted),
       st.lists(finite, min_size=3, max_size=3),
       st.sampled_from(["linear", "catmull-rom", "tcb", "step"]))
@example([0.0, 1e-300, 2e-300], [0.0, 1.0, 0.0], "tcb")
@example([0.0, 1e200, 2e200], [0.0, 1.0, 0.0], "catmull-rom")
def test_a_track_from_finite_keys_is_finite_or_refused(times, values, interpolation):
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            track = Track(times, values, interpolation)
            samples = np.linspace(times[0], times[-1], 33)
            out, slope = track(samples), track.derivative(samples)
    except ValueError as exc:
        assert "`" in str(exc)
        return
    assert np.isfinite(out).all() and np.isfinite(slope).all()
    np.testing.assert_allclose(track(np.array(times)), values, rtol=1e-9,
                               atol=1e-9 * max(map(abs, values)))


def test_quaternion_normalisation_in_principles_is_exact():
    np.testing.assert_allclose(quat_aligning_y([1e200, 1e200, 0.0]),
                               quat_aligning_y([1.0, 1.0, 0.0]), rtol=0, atol=1e-16)
    np.testing.assert_allclose(deformation_matrix([1.0, 2.0, 3.0], np.multiply(Q, 1e200)),
                               deformation_matrix([1.0, 2.0, 3.0], Q), atol=1e-14)
    with pytest.raises(ValueError, match="`Q` must be a non-zero quaternion"):
        deformation_matrix([1.0, 1.0, 1.0], [0.0, 0.0, 0.0, 0.0])


@pytest.mark.parametrize("x", [5e-324, 1e-170, 1e-160, -5e-324])
def test_directions_near_minus_y_with_tiny_components_are_exact(x):
    q = quat_aligning_y([x, -1.0, 0.0])
    assert np.isfinite(q).all() and np.linalg.norm(q) == pytest.approx(1.0)
    scales, Q_ = squash_stretch([x, -1.0, 0.0])
    assert np.isfinite(scales).all() and np.isfinite(Q_).all()
    # the turn is (nearly) the half turn about -z or +z: y goes to -y
    R = deformation_matrix([1.0, 2.0, 1.0], Q_)
    np.testing.assert_allclose(R, np.diag([1.0, 2.0, 1.0]), atol=1e-15)


def test_huge_speeds_saturate_the_stretch():
    scales, _ = squash_stretch([1.7e308, 1.7e308, 0.0], max_stretch=2.0)
    np.testing.assert_allclose(scales, [2**-0.5, 2.0, 2**-0.5])
    rigid, _ = squash_stretch([1.7e308, 1.7e308, 0.0], gain=0.0)
    np.testing.assert_allclose(rigid, [1.0, 1.0, 1.0])


@pytest.mark.parametrize("call, names", [
    (lambda: exaggerate([1e308], -1e308, 2.0), "`x`, `reference` and `gain`"),
    (lambda: three_phase_motion([0.0], -1e308, 1e308), "`start`, `target`"),
    (lambda: three_phase_motion([0.0], 0.0, 1.0, anticipation_time=1e-310, action_time=1e-310,
                                settle_time=1e-310), "`anticipation_time`"),
    (lambda: bouncing_ball(duration=1e300, dt=1e299, horizontal_speed=1e300),
     "`horizontal_speed`"),
    (lambda: spring_chain(np.random.default_rng(0).normal(size=(3000, 3)), 0.1,
                          check_stability=False), "`dt` at or above the stability limit"),
    (lambda: hermite_segment(0.0, 1.0, 0.0, 0.0, [1e300]), "`x`"),
    (lambda: CircleArc().s(1e300), "`u`"),
    (lambda: CubicBezier([[0, 0], [1e308, 0], [0, 0], [0, 0]]), "`control_points`"),
    (lambda: cubic_bezier(0.4, 1e308, 0.6, -1e308), "`y1` and `y2`"),
    (lambda: ConstantAcceleration(1e300, 1e300, 1e300), "`v0`, `acceleration`"),
    (lambda: EaseInOut(1e308, 1e-300), "`distance`"),
    (lambda: EaseInOut(1.0, 1.0, 1e-320, 0.0), "`distance`"),
    (lambda: from_velocity([1e308, 1e308], [0.0, 10.0]), "`velocity`"),
    (lambda: from_acceleration([1e308, 1e308], [0.0, 10.0]), "`acceleration`"),
    (lambda: DistanceCurve([0.0, 1e-300, 2e-300], [0.0, 1.0, 2.0]), "`times` and `distances`"),
    (lambda: ArcLengthTable(Helix(1e307, 1e307), -1e307, 1e307, 10), "`curve` is too long"),
    (lambda: ArcLengthTable(Helix(), -1e308, 1e308, 10), "`u1` - `u0` must be finite"),
    (lambda: nearest_key(KEYS, 0.0, 1e300, value_scale=1e-300), "`t_scale` = 1 and `value_scale`"),
    (lambda: ConstantSpeed(1.0, 4.0, start=1e300), "`duration` = 4 s is lost in rounding"),
])
def test_results_beyond_the_float_range_raise_instead_of_inf(call, names):
    with pytest.raises(ValueError, match=names):
        call()


def test_newton_on_tiny_and_huge_tables_stays_finite():
    tiny = ArcLengthTable(Helix(), 0.0, 1e-300, 10)
    u = tiny.u(np.linspace(0.0, tiny.length, 7), newton=True)
    np.testing.assert_allclose(u, np.linspace(0.0, 1e-300, 7), rtol=1e-9)
    huge = ArcLengthTable(Helix(1.0, 1.0), -1e300, 1.0, 100)
    assert np.isfinite(huge.u(huge.length / 3, newton=True))


# -- arguments of the wrong kind, numbers in helpers, shapes ----------------------------------

@pytest.mark.parametrize("edit", [
    lambda keys: insert_key(keys, 0.5, 0.3),
    lambda keys: move_key(keys, 1, t=0.7),
    lambda keys: delete_key(keys, 1),
    lambda keys: nearest_key(keys, 0.5, 0.3),
])
@pytest.mark.parametrize("wrong", [3.0, TRACK, (TIMES, VALUES), None])
def test_key_edits_refuse_what_is_not_keys(edit, wrong):
    with pytest.raises(ValueError, match="`keys` must be the Keys of a track"):
        edit(wrong)


def test_hand_made_keys_are_validated():
    assert insert_key(Keys([0.0, 1.0], [0.0, 1.0], 0.0, 0.0, 0.0), 0.5, 0.5).times.tolist() == \
        [0.0, 0.5, 1.0]
    with pytest.raises(ValueError, match="`times` must be strictly increasing"):
        delete_key(Keys(np.array([0.0, 1.0, 1.0]), np.zeros(3), *np.zeros((3, 3))), 0)
    with pytest.raises(ValueError, match="`keys.tension` must be a scalar or have one value"):
        move_key(Keys(np.array([0.0, 1.0]), np.zeros(2), np.zeros(3), 0.0, 0.0), 0, t=0.5)


@pytest.mark.parametrize("call, message", [
    (lambda: move_key(KEYS, True, t=0.5), "`index` must be a key index"),
    (lambda: delete_key(KEYS, 1.0), "`index` must be a key index"),
    (lambda: move_key(KEYS, 1, value=[1.0, 2.0]), "`value` must have 0 dimension"),
    (lambda: move_key(VECTOR_KEYS, 1, value=[1.0, 2.0]), r"`value` must have shape \(3,\)"),
    (lambda: nearest_key(KEYS, 0.0, 0.0, component=2.0), "`component` must be None"),
    (lambda: nearest_key(VECTOR_KEYS, 0.0, 0.0), "`component` must pick a coordinate"),
    (lambda: nearest_key(VECTOR_KEYS, 0.0, 0.0, component=2.0), "`component` must be an int"),
    (lambda: nearest_key(VECTOR_KEYS, 0.0, 0.0, component=3), "`component` = 3 exceeds"),
    (lambda: nearest_key(VECTOR_KEYS, 0.0, 0.0, component=-1), "`component` must be an int"),
    (lambda: nearest_key(KEYS, 0.0, 0.0, t_scale=0.0), "`t_scale` must be a finite positive"),
    (lambda: Animation({"x": 3.0}), r"`tracks\['x'\]` must be a Track"),
    (lambda: squash_stretch([1.0, 0, 0], contact="yes"), "`contact` must be True, False"),
    (lambda: squash_stretch(np.ones((2, 3)), [True, False, True]), "`contact` must have the batch"),
    (lambda: squash_stretch([1.0, 0, 0], rigid="no"), "`rigid` must be True or False"),
    (lambda: squash_stretch([1.0, 0, 0], max_stretch=[2.0, 3.0]), "`max_stretch` must have 0"),
    (lambda: spring_chain(np.zeros((5, 3)), 0.01, check_stability=None), "`check_stability`"),
    (lambda: deformation_matrix(np.ones((2, 3)), np.tile(Q, (3, 1))), "`scales`.*`Q`"),
    (lambda: exaggerate([1.0, 2.0], [1.0, 2.0, 3.0], 1.0), "`reference`"),
    (lambda: bouncing_ball(restitution=[0.5, 0.6]), "`restitution` must have 0"),
    (lambda: three_phase_motion(0.1, 0.0, 1.0, easing=np.array(["linear"] * 2)), "`easing`"),
    (lambda: ease(np.array(["linear"] * 2), 0.5), "`name` must be one of"),
    (lambda: Easing(3, lambda x: x, lambda x: x), "`name` must be a str"),
    (lambda: cubic_bezier([0.1, 0.2], 0.0, 0.5, 1.0), "`x1` must have 0"),
    (lambda: CubicBezierEasing(0.1, 0.0, np.array([0.5, 0.6]), 1.0), "`x2` must have 0"),
    (lambda: hermite_segment([0.0, 1.0], [0.0, 1.0, 2.0], 0.0, 0.0, 0.5), "`p0` .*`p1`"),
    (lambda: Track(TIMES, VALUES, interpolation=np.array(["tcb"] * 3)), "`interpolation`"),
    (lambda: tcb_tangents(TIMES, VALUES, ends=["natural"]), "`ends`"),
    (lambda: EaseInOut(1.0, 1.0, profile=np.array(["sine"] * 2)), "`profile`"),
    (lambda: EaseInOut(1.0, 1.0, accel_fraction=[0.1, 0.2]), "`accel_fraction` must have 0"),
    (lambda: MOTION.derivative(0.5, order=1.0), "`order` must be an integer"),
    (lambda: MOTION.derivative(0.5, order=True), "`order` must be an integer"),
    (lambda: from_velocity([1.0, 1.0], [0.0, 1.0], order=8.0), "`order` must be an integer"),
    (lambda: from_velocity(lambda t: t + 1j, [0.0, 1.0]), "`velocity` must return real"),
    (lambda: reparameterize(Helix(), MOTION, u0=0.0, u1=1.0, newton="yes"), "`newton`"),
    (lambda: reparameterize(Helix(), lambda t: 0 * t + 0.1j, u0=0.0, u1=1.0)(0.5),
     "`s_of_t` must return real"),
    (lambda: ArcLengthTable(Helix(), samples=50.0), "`samples` must be an integer"),
    (lambda: ArcLengthTable(Helix(), method=np.array(["chord"] * 2)), "`method`"),
    (lambda: TABLE.s(0.5, exact="yes"), "`exact` must be True or False"),
    (lambda: TABLE.u(0.5, newton=1), "`newton` must be True or False"),
    (lambda: TABLE.u(0.5, return_iterations=None), "`return_iterations`"),
    (lambda: TABLE.u(0.5, start=np.array(["linear"] * 2)), "`start`"),
    (lambda: arc_length(Helix(), 0.0, 1.0, epsrel=1e-20), "`epsrel` must be at least"),
    (lambda: IntervalLookup([0.0, 2.0, 1.0]), "`nodes` must be non-decreasing"),
    (lambda: IntervalLookup([0.0, 1.0], max_buckets=2.5), "`max_buckets` must be an integer"),
    (lambda: IntervalLookup([0.0, 1.0, 3.0])([np.nan]), r"`values` must lie in \[0, 3\]"),
    (lambda: search_interval([0.0], [0.5]), "`nodes` must hold at least 2"),
])
def test_wrong_kinds_and_shapes_are_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_curves_and_tables_still_accept_scalars():
    assert IntervalLookup([0.0, 1.0, 3.0])(2.0) == 1
    assert search_interval([0.0, 1.0, 3.0], 0.5) == 0
    assert PATH.derivative([]).shape == (0, 3)
    key, distance = nearest_key(VECTOR_KEYS, 1.0, 2.0, component=1)
    assert (key, distance) == (1, 0.0)


# -- tolerances ------------------------------------------------------------------------------

@pytest.mark.parametrize("tol", [np.nan, np.inf, -1e-12, 0.0, 1 + 1j, None])
def test_a_bad_newton_tolerance_is_refused_with_or_without_newton(tol):
    for newton in (True, False):
        with pytest.raises(ValueError, match="`tol`"):
            TABLE.u(0.5, newton=newton, tol=tol)


@pytest.mark.parametrize("epsrel", [np.nan, np.inf, -1e-10, 0.0])
def test_a_bad_quadrature_tolerance_is_refused(epsrel):
    with pytest.raises(ValueError, match="`epsrel`"):
        arc_length(Helix(), 0.0, 1.0, epsrel=epsrel)
