"""Bad input to the principles modules (easing, squash and stretch, the bouncing ball, the
spring chain, anticipation, exaggeration): every public entry refuses it by name, the
generators have documented work limits, and finite input never comes back as NaN or infinity.
"""

import numpy as np
import pytest
from bad_input import assert_complex_refused, assert_nan_and_text_refused, entry_label

from sandbox.principles import (
    bouncing_ball, cubic_bezier, CubicBezierEasing, deformation_matrix, ease, ease_derivative,
    Easing, EASINGS, exaggerate, quat_aligning_y, spring_chain, spring_chain_max_dt,
    squash_stretch, three_phase_motion,
)
from sandbox.principles import bounce

SMOOTH = EASINGS["smoothstep"]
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
]


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_complex_input_is_refused_by_name(entry):
    assert_complex_refused(entry)


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_nan_and_text_are_refused_by_name(entry):
    assert_nan_and_text_refused(entry)


# -- guards: frame limits, bounded loops ---------------------------------------------------------


def test_frame_counts_that_overflow_are_refused():
    with pytest.raises(ValueError, match="more than can be counted frames.*MAX_FRAMES"):
        bouncing_ball(duration=1e300, dt=1e-300)


def test_the_bounce_loop_has_a_work_bound(monkeypatch):
    monkeypatch.setattr(bounce, "MAX_FRAMES", 1000)
    with pytest.raises(ValueError, match="more than 1,000 bounces; raise `rest_speed`"):
        bouncing_ball(height=1e-12, restitution=1.0, rest_speed=1e-300, duration=1.0, dt=0.1)


def test_spring_chain_sizes_are_checked_before_allocating():
    with pytest.raises(ValueError, match="200,000,002 frames, more than the limit"):
        spring_chain(np.zeros((2, 3)), 1e-6, n_masses=10**8)
    with pytest.raises(ValueError, match="`n_masses` must be an integer >= 1; got 2.0"):
        spring_chain(np.zeros((2, 3)), 1e-6, n_masses=2.0)


# -- finite input never gives NaN or infinity ---------------------------------------------------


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
    (lambda: cubic_bezier(0.4, 1e308, 0.6, -1e308), "`y1` and `y2`"),
])


def test_results_beyond_the_float_range_raise_instead_of_inf(call, names):
    with pytest.raises(ValueError, match=names):
        call()


# -- arguments of the wrong kind and shape -----------------------------------------------------


@pytest.mark.parametrize("call, message", [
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
])


def test_wrong_kinds_and_shapes_are_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()
