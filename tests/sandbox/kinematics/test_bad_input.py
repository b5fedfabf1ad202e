"""Bad input at every public entry of the skeleton, kinematics, IK and skinning modules.

One section per kind of fault: resource guards that must hold before anything is allocated,
complex numbers (never silently reduced to their real part), finite input that must not come
back as inf or NaN (huge and tiny scales), objects of the wrong kind, and messages that name
the public parameter rather than an internal variable. Each case asserts the exact parameter
named in the ValueError, or a finite result that matches the well-scaled answer.
"""

import itertools

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

import sandbox.kinematics.skeleton as skeleton_module
from sandbox.kinematics import Goal, solve, two_link_ik
from sandbox.kinematics import (
    dof_axes, finite_difference_jacobian, forward_kinematics, forward_kinematics_vectorized,
    jacobian, joint_positions, local_transforms, MIN_STEP,
)
from sandbox.kinematics.forward import MAX_STEP
from sandbox.kinematics import check_limits, check_skeleton, Skeleton
from sandbox.kinematics.skeleton import MAX_JOINTS, MAX_OFFSET
from sandbox.kinematics import planar_chain, serial_chain
from sandbox.kinematics import (
    bone_distances, corrective_bulge, dense_weights, distance_weights, linear_blend_skin,
    nearest_joint, normalize_weights, point_segment_distance, rigid_skin, tube_arm,
)

ARM = planar_chain(2, 1.0)
EYE2 = np.stack([np.eye(4), np.eye(4)])
MOVED = EYE2.copy()
MOVED[1, :3, 3] = [2.0, 0.0, 0.0]


def three(**kwargs):
    base = dict(names=["a", "b", "c"], parents=[None, "a", "b"],
                offsets=[[0, 0, 0], [1.0, 0, 0], [1.0, 0, 0]],
                joint_types=["ball", "revolute", "fixed"])
    base.update(kwargs)
    return Skeleton(**base)


def solve_arm(**kwargs):
    args = dict(skeleton=ARM, pose=[0.3, 0.3], goals={"tip": [1.0, 1.0, 0.0]})
    args.update(kwargs)
    return solve(**args)


def named(param):
    """A regex matching the parameter in backticks, as every message writes it."""
    return "`" + param.replace("[", r"\[").replace("]", r"\]").replace(".", r"\.") + "`"


# -- resource guards hold before anything is allocated ---------------------------------------

@pytest.mark.parametrize("n_links", [10**10, 10**30, MAX_JOINTS])
def test_planar_chain_refuses_a_huge_chain_before_allocating(n_links):
    with pytest.raises(ValueError, match=f"exceeds the limit {MAX_JOINTS - 1:,}.*MAX_JOINTS"):
        planar_chain(n_links)


def test_the_chain_limit_is_inclusive_and_can_be_raised(monkeypatch):
    assert planar_chain(MAX_JOINTS - 1).n_joints == MAX_JOINTS
    monkeypatch.setattr(skeleton_module, "MAX_JOINTS", 4)
    with pytest.raises(ValueError, match="exceeds the limit 3"):
        planar_chain(4)
    with pytest.raises(ValueError, match="more than the limit 4"):
        serial_chain([1.0] * 4)
    monkeypatch.setattr(skeleton_module, "MAX_JOINTS", 50)
    assert planar_chain(20).n_dof == 20


@pytest.mark.parametrize("n_links", [0, -3, 2.0, True, np.nan, "3", None])
def test_planar_chain_refuses_counts_that_are_not_positive_integers(n_links):
    with pytest.raises(ValueError, match="`n_links` must be a positive integer"):
        planar_chain(n_links)


def test_a_long_chain_with_a_cycle_is_reported_without_quadratic_work():
    n = MAX_JOINTS
    parents = [None] + list(range(n - 2)) + [n - 1]  # the last joint is its own parent
    with pytest.raises(ValueError, match=f"got a cycle: j{n - 1} -> j{n - 1}"):
        Skeleton([f"j{k}" for k in range(n)], parents, np.zeros((n, 3)))


def test_sequences_longer_than_the_joint_limit_are_refused_by_name():
    with pytest.raises(ValueError, match="`names` has 10,001 entries.*exceeds the limit 10,000"):
        Skeleton([f"j{k}" for k in range(MAX_JOINTS + 1)], [None], np.zeros((1, 3)))


def test_an_endless_generator_of_names_stops_at_the_limit():
    with pytest.raises(ValueError, match="`names` has more than 10,000 entries"):
        Skeleton(itertools.count(), [None], np.zeros((1, 3)))
    with pytest.raises(ValueError, match="`parents` has more than 10,000 entries"):
        Skeleton(["a"], itertools.repeat(None), np.zeros((1, 3)))


@pytest.mark.parametrize("n_joints", [10**10, MAX_JOINTS + 1])
def test_dense_weights_refuses_a_huge_table_before_allocating(n_joints):
    with pytest.raises(ValueError, match=f"`n_joints` = {n_joints:,} exceeds the limit"):
        dense_weights([[1.0]], [[0]], n_joints)


@pytest.mark.parametrize("kwargs", [
    {"lengths": [1e300, 1.0, 1.0]},            # more rings than a float-to-int cast can hold
    {"spacing": 1e-300},
    {"spacing": 1e-320},
    {"sides": 10**12},
])
def test_tube_arm_counts_its_vertices_before_any_cast_or_allocation(kwargs):
    with pytest.raises(ValueError, match=r"exceeds the limit|`lengths` must be at most"):
        tube_arm(**kwargs)


@pytest.mark.parametrize("kwargs, param", [
    ({"max_iter": np.nan}, "max_iter"), ({"max_iter": 10.0}, "max_iter"),
    ({"max_iter": True}, "max_iter"), ({"max_iter": 10**20}, "max_iter"),
    ({"tol": np.nan}, "tol"), ({"damping": np.nan}, "damping"),
    ({"max_step": np.nan}, "max_step"), ({"tol": np.inf}, "tol"),
])
def test_nan_and_wrong_kinds_cannot_switch_the_solver_limits_off(kwargs, param):
    with pytest.raises(ValueError, match=named(param)):
        solve_arm(**kwargs)


@pytest.mark.parametrize("h", [0.0, 1e-13, 1e-300, 2.0, np.nan, np.inf])
def test_the_finite_difference_step_has_documented_bounds(h):
    with pytest.raises(ValueError, match="`h`"):
        finite_difference_jacobian(ARM, [0.3, 0.2], "tip", h=h)


def test_a_step_lost_against_huge_angles_is_refused_not_a_zero_jacobian():
    with pytest.raises(ValueError, match="`h` = 1e-06 is lost against the angle 1e\\+12"):
        finite_difference_jacobian(ARM, [1e12, 0.0], "tip", h=1e-6)
    J = finite_difference_jacobian(ARM, [0.3, 0.2], "tip", h=MIN_STEP)
    np.testing.assert_allclose(J, jacobian(ARM, [0.3, 0.2], "tip"), atol=1e-3)
    assert np.isfinite(finite_difference_jacobian(ARM, [0.3, 0.2], "tip", h=MAX_STEP)).all()


# -- complex input is refused, never reduced to its real part ----------------------------------

COMPLEX_CASES = [
    (lambda v: three(offsets=np.array([[0, 0, 0], [1, 0, 0], [1, 0, v]])), "offsets"),
    (lambda v: three(limits=np.array([[-1, 1]] * 4) * v), "limits"),
    (lambda v: three(limits={"b": (-v, v)}), "limits['b']"),
    (lambda v: three(axes={"b": (0, 0, v)}), "axes['b']"),
    (lambda v: three(rest_rotations=[[v, 0, 0, 0]] * 3), "rest_rotations"),
    (lambda v: serial_chain([1.0, v]), "lengths"),
    (lambda v: serial_chain([1.0], limits=(-v, v)), "limits"),
    (lambda v: planar_chain(2, v), "link_length"),
    (lambda v: ARM.make_pose({"j0": v}), "values['j0']"),
    (lambda v: forward_kinematics(ARM, [v, 0.0]), "pose"),
    (lambda v: finite_difference_jacobian(ARM, [0.1, 0.1], "tip", h=v * 1e-6), "h"),
    (lambda v: check_limits("limits", [(-v, v)]), "limits"),
    (lambda v: ARM.local_rotations([v, 0.0]), "pose"),
    (lambda v: dof_axes(ARM, [v, 0.0]), "pose"),
    (lambda v: two_link_ik([1.0, 1.0], v, 1.0), "l1"),
    (lambda v: two_link_ik([v, 1.0], 1.0, 1.0), "target"),
    (lambda v: solve_arm(tol=v * 1e-4), "tol"),
    (lambda v: solve_arm(damping=v * 0.1), "damping"),
    (lambda v: solve_arm(max_step=v * 0.5), "max_step"),
    (lambda v: solve_arm(goals={"tip": [v, 1.0, 0.0]}), "goals[0].position"),
    (lambda v: solve_arm(goals=Goal("tip", [1, 1, 0], weight=v)), "goals[0].weight"),
    (lambda v: solve_arm(goals=Goal("tip", orientation=[v, 0, 0, 0])), "goals[0].orientation"),
    (lambda v: normalize_weights([[0.5, v]]), "weights"),
    (lambda v: linear_blend_skin([[0, 1.0, 0]], [[0.5, v]], [[0, 1]], EYE2, MOVED), "weights"),
    (lambda v: dense_weights([[1.0]], [[0]], v), "n_joints"),
    (lambda v: nearest_joint([[0.1, v]]), "distances"),
    (lambda v: distance_weights([[0.1, 0.2]], falloff=v), "falloff"),
    (lambda v: corrective_bulge([[0, 1.0, 0]], [[0, 1.0, 0]], [0, 0, 0], [0, 0, 0], v), "radius"),
    (lambda v: tube_arm(radius=v * 0.05), "radius"),
    (lambda v: tube_arm(sides=v), "sides"),
    (lambda v: point_segment_distance([[0, v, 0]], [[0, 0, 0]], [[1, 0, 0]]), "points"),
]


@pytest.mark.parametrize("value", [1 + 2j, np.complex128(1 + 0j), np.array([1 + 0j])[0]])
@pytest.mark.parametrize("call, param", COMPLEX_CASES, ids=[p for _, p in COMPLEX_CASES])
def test_complex_input_is_refused_by_name(call, param, value):
    with pytest.raises(ValueError, match=named(param)):
        call(value)


# -- finite input never comes back as inf or NaN -------------------------------------------------

@given(st.integers(-300, 49))
@example(-300)
@example(49)
def test_link_lengths_and_fk_are_exact_at_any_scale(exponent):
    scale = 10.0 ** exponent
    arm = serial_chain([3.0 * scale, 4.0 * scale], direction=(3.0, 4.0, 0.0))
    np.testing.assert_allclose(arm.link_lengths[1:], [3.0 * scale, 4.0 * scale], rtol=1e-14)
    tip = joint_positions(arm, [0.0, 0.0])[-1]
    np.testing.assert_allclose(tip, [4.2 * scale, 5.6 * scale, 0.0], rtol=1e-14, atol=0)


def test_offsets_beyond_the_documented_bound_are_refused():
    with pytest.raises(ValueError, match=r"`offsets` must have coordinates of at most 1e\+50"):
        three(offsets=[[0, 0, 0], [1e300, 0, 0], [1, 0, 0]])
    with pytest.raises(ValueError, match="`position` must have coordinates of at most"):
        ARM.with_root([0.0, 1e60, 0.0])
    with pytest.raises(ValueError, match=r"`goals\[0\].position` must have coordinates of at most"):
        solve_arm(goals={"tip": [1e300, 0.0, 0.0]})
    with pytest.raises(ValueError, match=r"`goals\[0\].weight` must be at most"):
        solve_arm(goals=Goal("tip", [1.0, 1.0, 0.0], weight=1e300))
    assert three(offsets=[[0, 0, 0], [MAX_OFFSET, 0, 0], [1, 0, 0]]).link_lengths[1] == MAX_OFFSET


@given(st.integers(-300, 307))
@example(-300)
@example(307)
def test_two_link_ik_is_scale_free(exponent):
    scale = 10.0 ** exponent
    ref = two_link_ik([1.2, 0.9], 1.0, 1.0)
    sol = two_link_ik([1.2 * scale, 0.9 * scale], scale, scale)
    np.testing.assert_allclose(sol.angles, ref.angles, atol=1e-12)
    assert bool(sol.reachable)


@pytest.mark.parametrize("l1, l2, target", [
    (1e-320, 1.0, [1.0, 0.0]),       # a link negligible against the other
    (1e-200, 1e-200, [1.0, 0.0]),    # both links negligible against the target
    (1.0, 1.0, [1e300, 1e300]),      # a target whose squared distance overflows
])
def test_two_link_ik_stays_finite_at_extreme_ratios(l1, l2, target):
    sol = two_link_ik(target, l1, l2)
    assert np.isfinite(sol.angles).all()
    assert bool(sol.reachable) == (l1 == 1e-320)


@pytest.mark.parametrize("method", ["dls"])
@pytest.mark.parametrize("damping", [1e-200, 1e-300, 5e-324])
def test_tiny_damping_works_at_a_singular_pose_instead_of_raising(method, damping):
    pose, report = solve(ARM, [0.0, 0.0], {"tip": [1.0, 1.0, 0.0]}, method=method, damping=damping)
    assert report.converged and np.isfinite(pose).all()
    np.testing.assert_allclose(joint_positions(ARM, pose)[-1], [1.0, 1.0, 0.0], atol=1e-4)


@pytest.mark.parametrize("damping", [1e160, 1e300])
def test_huge_damping_stalls_honestly_instead_of_nan(damping):
    pose, report = solve_arm(damping=damping)
    assert report.reason == "stalled" and np.isfinite(pose).all()
    np.testing.assert_array_equal(pose, [0.3, 0.3])


def test_orientation_goals_of_any_magnitude_are_normalised():
    half = np.array([np.cos(0.4), 0.0, 0.0, np.sin(0.4)])
    poses = [solve(ARM, [0.1, 0.1], Goal("tip", orientation=half * s), method="dls")[0]
             for s in (1.0, 1e300, 1e-300)]
    for pose in poses[1:]:
        np.testing.assert_allclose(pose, poses[0], atol=1e-12)


@given(st.integers(-300, 300))
@example(-300)
@example(300)
def test_point_segment_distance_scales_exactly(exponent):
    scale = 10.0 ** exponent
    d = point_segment_distance(np.array([[0.5, 2.0, 0.0], [3.0, 4.0, 0.0]]) * scale,
                               np.array([[0.0, 0.0, 0.0]]) * scale,
                               np.array([[1.0, 0.0, 0.0]]) * scale)
    np.testing.assert_allclose(d[:, 0], np.array([2.0, np.hypot(2.0, 4.0)]) * scale, rtol=1e-12)


def test_huge_vertices_and_bones_give_finite_distances_and_bulges():
    d = bone_distances(ARM, [[1e300, 0.0, 0.0]])
    assert d[0, 0] == pytest.approx(1e300 - 1.0) and np.isinf(d[0, 2])  # the tip owns no bone
    out = corrective_bulge([[0.0, 0.5e300, 0.0]], [[0.0, 1e300, 0.0]], [0, 0, 0], [0, 0, 0],
                           radius=4e300)
    np.testing.assert_allclose(out, [[0.0, 1e300, 0.0]])
    with pytest.raises(ValueError, match="`strength` and the vertex coordinates"):
        corrective_bulge([[0.0, 0.5e300, 0.0]], [[0.0, 1e300, 0.0]], [0, 0, 0], [0, 0, 0],
                         radius=4e300, strength=1e10)
    with pytest.raises(ValueError, match="overflow"):
        point_segment_distance([[1.7e308, 0, 0]], [[-1.7e308, 0, 0]], [[-1.7e308, 1, 0]])


def test_a_tiny_falloff_or_radius_is_rigid_not_a_warning():
    w, j = distance_weights([[0.1, 0.1 + 1e-10, 2.0]], falloff=1e-320)
    np.testing.assert_array_equal(w, [[1.0, 0.0, 0.0]])
    out = corrective_bulge([[0.0, 0.5, 0.0]], [[0.0, 1.0, 0.0]], [0, 0, 0], [0, 0, 0], 1e-320)
    np.testing.assert_array_equal(out, [[0.0, 0.5, 0.0]])


def test_blends_that_overflow_are_reported_not_returned_as_inf():
    big = MOVED.copy()
    big[1, :3, :3] *= 1e300
    with pytest.raises(ValueError, match="overflow"):
        linear_blend_skin([[0.0, 1e10, 0.0]], [[0.5, 0.5]], [[0, 1]], EYE2, big)
    with pytest.raises(ValueError, match="overflow"):
        rigid_skin([[0.0, 1e10, 0.0]], [1], EYE2, big)
    with pytest.raises(ValueError, match="`weights` of row 0 must have a finite sum"):
        normalize_weights([[1.7e308, 1.7e308]])


def test_float_indices_out_of_range_are_refused_before_the_cast():
    for bad in (1e300, -1e300, 2.0**70):
        with pytest.raises(ValueError, match="`joints` must index joints 0 ... 1"):
            rigid_skin([[0.0, 1.0, 0.0]], [bad], EYE2, MOVED)


# -- objects of the wrong kind are refused at the public entry ---------------------------------

SKELETON_ENTRIES = [
    (local_transforms, ([0.0, 0.0],)),
    (forward_kinematics, ([0.0, 0.0],)),
    (forward_kinematics_vectorized, ([0.0, 0.0],)),
    (joint_positions, ([0.0, 0.0],)),
    (dof_axes, ([0.0, 0.0],)),
    (jacobian, ([0.0, 0.0], "tip")),
    (finite_difference_jacobian, ([0.0, 0.0], "tip")),
    (solve, ([0.0, 0.0], {"tip": [1.0, 1.0, 0.0]})),
    (bone_distances, ([[0.0, 0.0, 0.0]],)),
]


@pytest.mark.parametrize("wrong", [3.0, "arm", None, [1, 2], np.eye(4)])
@pytest.mark.parametrize("entry, args", SKELETON_ENTRIES, ids=[e.__name__ for e, _ in SKELETON_ENTRIES])
def test_a_number_or_anything_else_where_a_skeleton_is_expected(entry, args, wrong):
    with pytest.raises(ValueError, match="`skeleton` must be a Skeleton"):
        entry(wrong, *args)


def test_check_skeleton_passes_a_skeleton_through():
    assert check_skeleton("skeleton", ARM) is ARM


@pytest.mark.parametrize("call, param", [
    (lambda: three(names=5), "names"),
    (lambda: three(parents=None), "parents"),
    (lambda: three(joint_types=7), "joint_types"),
    (lambda: three(joint_types=["ball", 2, "fixed"]), "joint_types"),
    (lambda: three(degrees="yes"), "degrees"),
    (lambda: three(limits="wide"), "limits"),
    (lambda: three(limits=[[-1, 1], [-1, 1], [-1, 1], ["low", "high"]]), "limits"),
    (lambda: ARM.make_pose([0.1, 0.2]), "values"),
    (lambda: ARM.make_pose({"j0": 0.1}, degrees="no"), "degrees"),
    (lambda: ARM.make_pose({"j0": 0.1}, base=np.zeros((2, 2))), "base"),
    (lambda: forward_kinematics(ARM, [0.0, 0.0], trace="yes"), "trace"),
    (lambda: jacobian(ARM, [0.0, 0.0], "tip", orientation=1), "orientation"),
    (lambda: finite_difference_jacobian(ARM, np.zeros((2, 2)), "tip"), "pose"),
    (lambda: dof_axes(ARM, [0.0, 0.0], world=np.zeros((2, 4, 4))), "world"),
    (lambda: ARM.local_dof_axes(np.zeros(3)), "pose"),
    (lambda: solve_arm(record="yes"), "record"),
    (lambda: solve_arm(goals={3: [1.0, 1.0, 0.0]}), "goals"),
    (lambda: serial_chain([1.0], axes=None), "axes"),
    (lambda: dense_weights([[1.0]], [[0]], 2.5), "n_joints"),
    (lambda: dense_weights([[1.0]], [[0]], True), "n_joints"),
    (lambda: distance_weights([[0.1, 0.2]], 0.5, max_influences=2.0), "max_influences"),
    (lambda: distance_weights([[0.1, 0.2]], 0.5, normalize="yes"), "normalize"),
    (lambda: tube_arm(sides=8.0), "sides"),
    (lambda: rigid_skin([[0.0, 1.0, 0.0]], [[0, 1], [1]], EYE2, MOVED), "joints"),
    (lambda: planar_chain(2, [1.0, 1.0, 1.0]), "link_length"),
    (lambda: bone_distances(ARM, [[0.0, 0.0, 0.0]], pose=np.zeros((3, 2))), "pose"),
])
def test_wrong_kinds_and_shapes_are_named(call, param):
    with pytest.raises(ValueError, match=named(param)):
        call()


# -- messages name the public parameter, not an internal variable ------------------------------

@pytest.mark.parametrize("call, param", [
    (lambda bad: ARM.index(bad), "name"),
    (lambda bad: ARM.dofs(bad), "name"),
    (lambda bad: ARM.chain(bad), "effector"),
    (lambda bad: ARM.chain("tip", bad), "root"),
    (lambda bad: ARM.chain_dofs(bad), "effector"),
    (lambda bad: ARM.index(bad, "goals[2].root"), "goals[2].root"),
    (lambda bad: ARM.chain(bad, params=("hand", "shoulder")), "hand"),
    (lambda bad: ARM.make_pose({bad: 0.1}), "values"),
    (lambda bad: jacobian(ARM, [0.0, 0.0], bad), "effector"),
    (lambda bad: jacobian(ARM, [0.0, 0.0], "tip", root=bad), "root"),
    (lambda bad: finite_difference_jacobian(ARM, [0.0, 0.0], bad), "effector"),
    (lambda bad: three(axes={bad: (1, 0, 0)}), "axes"),
    (lambda bad: three(limits={bad: (0, 1)}), "limits"),
    (lambda bad: solve_arm(goals=Goal(bad, [1.0, 1.0, 0.0])), "goals[0].effector"),
    (lambda bad: solve_arm(goals=[Goal("tip", [1, 1, 0]), Goal("tip", [1, 1, 0], root=bad)]),
     "goals[1].root"),
])
@pytest.mark.parametrize("bad", ["hand", 17, -2, 2.5, None, ("j0",), np.bool_(True)])
def test_unknown_joints_are_reported_under_the_parameter_that_named_them(call, param, bad):
    if bad is None and param in ("root", "goals[1].root"):
        return  # None is the documented default root
    with pytest.raises(ValueError, match=named(param)):
        call(bad)


def test_link_length_errors_name_link_length_not_lengths():
    with pytest.raises(ValueError, match="`link_length` must be one or more positive numbers"):
        planar_chain(2, -1.0)
    with pytest.raises(ValueError, match="`link_length` must be at most"):
        planar_chain(2, 1e300)
    with pytest.raises(ValueError, match="`lengths` must be one or more positive numbers"):
        serial_chain([1.0, 0.0])


def test_orientation_errors_name_the_goal_field():
    for tiny in ([0, 0, 0, 0], [1e-320, 0, 0, 0]):  # subnormal entries hold no direction
        with pytest.raises(ValueError, match=r"`goals\[0\].orientation` must be a non-zero"):
            solve_arm(goals=Goal("tip", orientation=tiny))
    with pytest.raises(ValueError, match=r"`goals\[0\].orientation` must have shape"):
        solve_arm(goals=Goal("tip", orientation=[1, 0, 0]))
