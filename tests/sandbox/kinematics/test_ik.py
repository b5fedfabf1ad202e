"""Tests for sandbox.kinematics.ik: the law-of-cosines two-link solution as the independent oracle,
FK(IK(target)) on seeded reachable targets for every method, joint limits, unreachable and
singular cases, orientation and multi-goal solves, the report, and bad input.

Targets are drawn as FK of random poses, so they are reachable by construction. The
Jacobian transpose and CCD converge linearly, at a rate set by how well conditioned the
Jacobian is; their targets stay away from the straight-arm boundary of the workspace, where
they would need thousands of iterations (that slowness is a lesson of the chapter, not a
bug; tests of pinv and DLS use the whole workspace).
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sandbox.kinematics import Goal, METHODS, solve, two_link_ik
from sandbox.kinematics.ik import MAX_ITER
from sandbox.kinematics import forward_kinematics, joint_positions
from sandbox.kinematics import humanoid, planar_chain, serial_chain

REACH = 1e-6          # the bar: FK(IK(target)) within 1e-6 of the target
SOLVE_TOL = 1e-7      # what we ask the solvers for, so that the bar is met with a margin


def tip(skeleton, pose, name="tip"):
    return forward_kinematics(skeleton, pose)[skeleton.index(name), :3, 3]


def wrap(angle):
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


# -- the analytic oracle --------------------------------------------------------------------

def test_two_link_reference_values():
    sol = two_link_ik([2.0, 0.0], 1.0, 1.0)          # straight: both elbows coincide
    np.testing.assert_allclose(sol.angles, [[0, 0], [0, 0]], atol=1e-7)
    sol = two_link_ik([1.0, 1.0], 1.0, 1.0)
    np.testing.assert_allclose(sol.angles, [[0, np.pi / 2], [np.pi / 2, -np.pi / 2]], atol=1e-12)
    sol = two_link_ik([0.0, 1.0], 2.0, 1.0)          # law of cosines: cos t2 = (1 - 4 - 1) / 4
    np.testing.assert_allclose(np.cos(sol.angles[:, 1]), -1.0, atol=1e-12)
    assert bool(sol.reachable)


@given(l1=st.floats(0.1, 3.0), l2=st.floats(0.1, 3.0), frac=st.floats(0.01, 0.99),
       angle=st.floats(-np.pi, np.pi))
def test_two_link_solutions_both_reach_the_target(l1, l2, frac, angle):
    d = abs(l1 - l2) + frac * (l1 + l2 - abs(l1 - l2))
    target = d * np.array([np.cos(angle), np.sin(angle)])
    sol = two_link_ik(target, l1, l2)
    assert bool(sol.reachable)
    arm = planar_chain(2, [l1, l2])
    for angles in sol.angles:
        np.testing.assert_allclose(tip(arm, angles)[:2], target, atol=1e-9)
    # the two elbows are mirror images about the base-target line
    assert sol.angles[0, 1] >= 0 >= sol.angles[1, 1]
    np.testing.assert_allclose(sol.angles[0, 1], -sol.angles[1, 1], atol=1e-12)


def test_two_link_unreachable_is_flagged_and_points_at_the_target():
    sol = two_link_ik([[5.0, 0.0], [0.0, 0.1], [0.0, 1.0]], 1.0, 0.5)
    np.testing.assert_array_equal(sol.reachable, [False, False, True])
    np.testing.assert_allclose(sol.angles[0], [[0, 0], [0, 0]], atol=1e-12)        # stretched
    np.testing.assert_allclose(np.abs(sol.angles[1, :, 1]), np.pi, atol=1e-12)      # folded


# -- FK(IK(target)) -------------------------------------------------------------------------

def well_conditioned_two_link_poses(rng, n):
    """Poses with |elbow| in [0.5, 2.5] rad: targets away from the straight and folded boundaries."""
    t1 = rng.uniform(-np.pi, np.pi, n)
    t2 = rng.choice([-1, 1], n) * rng.uniform(0.5, 2.5, n)
    return np.stack([t1, t2], axis=1)


def check_reached(skeleton, goals_of, truths, starts, method, effector="tip", max_iter=3000,
                  min_rate=1.0):
    """Solve from each start; every claimed success must pass an independent FK check to
    REACH, every failure must be reported as such, and the success rate must reach min_rate."""
    successes = 0
    for truth, start in zip(truths, starts):
        target = tip(skeleton, truth, effector)
        pose, report = solve(skeleton, start, goals_of(target), method=method, tol=SOLVE_TOL,
                             max_iter=max_iter)
        miss = np.linalg.norm(tip(skeleton, pose, effector) - target)
        if report.converged:
            assert miss <= REACH and report.reached == (True,)
            successes += 1
        else:  # a local minimum or a slow crawl: reported, never claimed
            assert miss > SOLVE_TOL and report.reached == (False,), report.summary()
    assert successes >= min_rate * len(truths), f"{successes} of {len(truths)} converged"
    return successes


@pytest.mark.parametrize("method", METHODS)
def test_planar_two_link_reaches_targets_and_lands_on_an_analytic_solution(method):
    l1, l2 = 1.0, 0.7
    arm = planar_chain(2, [l1, l2])
    rng = np.random.default_rng(10)
    truths = well_conditioned_two_link_poses(rng, 12)
    starts = truths + rng.normal(0, 0.5, truths.shape)
    check_reached(arm, lambda t: {"tip": t}, truths, starts, method)
    for truth, start in zip(truths, starts):
        target = tip(arm, truth)
        pose, _ = solve(arm, start, {"tip": target}, method=method, tol=SOLVE_TOL, max_iter=3000)
        # the oracle: an exact two-link solution is one of the two law-of-cosines elbows
        candidates = two_link_ik(target[:2], l1, l2).angles
        assert np.abs(wrap(candidates - pose)).max(axis=1).min() < 1e-5


@pytest.mark.parametrize("method", ["pinv", "dls"])
def test_pinv_and_dls_reach_random_targets_from_nearby_starts(method):
    # measured over 150 seeded cases per chain: 0 failures on the planar chain and 1 (a local
    # minimum where J loses rank with the error in its left null space) on the 3-D chain
    rng = np.random.default_rng(11)
    for chain in (planar_chain(5, 0.3), serial_chain([0.4] * 6, "alternate")):
        truths = rng.uniform(-np.pi, np.pi, (20, chain.n_dof))
        starts = truths + rng.normal(0, 0.5, truths.shape)
        check_reached(chain, lambda t: {"tip": t}, truths, starts, method, max_iter=1000,
                      min_rate=0.95)


@pytest.mark.parametrize("method", ["pinv", "dls"])
def test_arbitrary_starts_mostly_converge_and_local_minima_are_reported(method):
    # from starts anywhere, about 2 % (DLS) and 5 % (pinv) of solves stop at a stationary
    # point of the squared error (J^T e = 0 with e != 0): a property of the methods
    rng = np.random.default_rng(12)
    chain = serial_chain([0.4] * 6, "alternate")
    truths = rng.uniform(-1.5, 1.5, (40, 6))
    starts = rng.uniform(-1.5, 1.5, (40, 6))
    check_reached(chain, lambda t: {"tip": t}, truths, starts, method, max_iter=1000, min_rate=0.85)


@pytest.mark.parametrize("method", ["transpose", "ccd"])
def test_transpose_and_ccd_reach_moderate_targets_on_longer_chains(method):
    rng = np.random.default_rng(13)
    for chain in (planar_chain(4, 0.5), serial_chain([0.4] * 5, "alternate")):
        truths = rng.uniform(-1.2, 1.2, (5, chain.n_dof))
        starts = truths + rng.normal(0, 0.5, truths.shape)
        check_reached(chain, lambda t: {"tip": t}, truths, starts, method, max_iter=3000,
                      min_rate=0.8)


def interior_figure_poses(fig, rng, n):
    """Poses inside the limits (unlimited parameters in ±0.8), elbows bent at least 0.3 rad."""
    lo = np.where(np.isfinite(fig.lower), fig.lower, -0.8)
    hi = np.where(np.isfinite(fig.upper), fig.upper, 0.8)
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    poses = mid + 0.8 * half * rng.uniform(-1, 1, (n, fig.n_dof))
    poses[:, fig.dofs("l_elbow")] = np.maximum(poses[:, fig.dofs("l_elbow")], 0.3)
    return poses


@pytest.mark.parametrize("method", ["pinv", "dls"])
def test_the_figure_reaches_with_a_hand_from_the_chest(method):
    fig = humanoid()
    rng = np.random.default_rng(14)
    truths = interior_figure_poses(fig, rng, 10)
    starts = fig.clamp(truths + rng.normal(0, 0.15, truths.shape))
    check_reached(fig, lambda t: [Goal("l_hand", t, root="chest")], truths, starts, method,
                  effector="l_hand", max_iter=500, min_rate=0.9)
    pose, _ = solve(fig, starts[0], [Goal("l_hand", tip(fig, truths[0], "l_hand"), root="chest")],
                    method=method)
    outside = np.setdiff1d(np.arange(fig.n_dof), fig.chain_dofs("l_hand", "chest"))
    np.testing.assert_array_equal(pose[outside], starts[0][outside])  # nothing else moved


# -- joint limits ---------------------------------------------------------------------------

@pytest.mark.parametrize("method", METHODS)
def test_joint_limits_are_never_violated_at_any_iteration(method):
    rng = np.random.default_rng(15)
    for _ in range(6):
        lower = rng.uniform(-1.5, 0.0, 4)
        upper = lower + rng.uniform(0.2, 2.0, 4)
        chain = serial_chain([0.5] * 4, "alternate", limits=np.stack([lower, upper], axis=1))
        target = rng.uniform(-1.5, 1.5, 3)                      # often out of bounds
        start = rng.uniform(-3, 3, 4)                            # projected first
        pose, report = solve(chain, start, {"tip": target}, method=method, max_iter=200, record=True)
        assert np.all(report.poses >= lower) and np.all(report.poses <= upper)
        assert np.all(pose >= lower) and np.all(pose <= upper)
        np.testing.assert_array_equal(report.poses[-1], pose)


@pytest.mark.parametrize("method", METHODS)
def test_a_knee_bends_one_way_and_the_foot_still_reaches(method):
    fig = humanoid()
    knee = fig.dofs("l_knee")
    truth = fig.make_pose({"l_hip": [-0.6, 0.0, 0.1], "l_knee": 1.0})
    target = tip(fig, truth, "l_ankle")
    # start slightly bent (a "preferred angle"): from a straight leg the error points along
    # the leg, where no joint of a straight chain can move it (see the stalled test below)
    start = fig.make_pose({"l_knee": 0.2})
    pose, report = solve(fig, start, [Goal("l_ankle", target, root="l_hip")],
                         method=method, tol=1e-5, max_iter=3000, record=True)
    assert np.all(report.poses[:, knee] >= 0.0)
    assert report.converged, report.summary()
    assert pose[knee][0] > 0.5


def test_a_limit_that_blocks_the_target_is_reported_not_raised():
    chain = planar_chain(2, 1.0, limits=[(-0.1, 0.1), (0.0, 0.2)])
    for method in METHODS:
        pose, report = solve(chain, [0, 0], {"tip": [0.0, 1.5, 0.0]}, method=method)
        assert not report.converged and report.reached == (False,)
        assert report.reason in ("stalled", "max_iter")
        assert set(report.at_limit) >= {"j0"}
        assert np.all(pose <= [0.1, 0.2]) and np.all(pose >= [-0.1, 0.0])


# -- unreachable and singular -----------------------------------------------------------------

@pytest.mark.parametrize("method", METHODS)
def test_unreachable_targets_are_reported_and_the_chain_stretches_towards_them(method):
    chain = planar_chain(3, 1.0)
    target = np.array([4.0, 3.0, 0.0])                    # 5 away, reach 3
    pose, report = solve(chain, [0.3, 0.3, 0.3], {"tip": target}, method=method, max_iter=500)
    assert not report.converged and report.reached == (False,)
    assert report.reason == "stalled"
    assert report.target_distance[0] == pytest.approx(5.0)
    assert report.reach[0] == pytest.approx(3.0)
    assert "not reached: tip" in report.summary()
    assert report.residuals[-1] < report.residuals[0]
    if method != "pinv":  # pinv stalls earlier at the singular straight pose (see the next test)
        assert report.residuals[-1] == pytest.approx(2.0, abs=1e-2)


def test_pinv_steps_blow_up_near_a_singular_pose_and_dls_steps_do_not():
    chain = planar_chain(2, 1.0)
    start = [0.0, 1e-4]                                    # nearly straight: nearly singular
    target = [1.2, 0.9, 0.0]
    _, pinv = solve(chain, start, {"tip": target}, method="pinv", tol=1e-8)
    _, dls = solve(chain, start, {"tip": target}, method="dls", damping=0.1, tol=1e-8)
    assert pinv.step_sizes[0] > 100                        # |e| / sigma_min
    # DLS: |dtheta| <= |e| / (2 lambda) along every singular direction
    assert dls.step_sizes[0] <= np.hypot(*(np.array(target[:2]) - [2, 0])) / (2 * 0.1) + 1e-9
    assert dls.converged and pinv.converged


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("n_links", [2, 3, 5])
def test_a_straight_chain_reaches_a_target_straight_behind_its_base(method, n_links):
    chain = planar_chain(n_links, 1.0)
    target = [-0.5 * n_links, 0.0, 0.0]                   # behind the base, within reach
    pose, report = solve(chain, np.zeros(n_links), {"tip": target}, method=method,
                         tol=SOLVE_TOL, max_iter=2000)
    assert report.converged, report.summary()
    np.testing.assert_allclose(tip(chain, pose), target, atol=REACH)
    if report.singular_escapes:                           # what happened is in the report
        assert report.singular_escapes[0] == 0
        assert "bent out of a singular pose" in report.summary()


@pytest.mark.parametrize("method", ["transpose", "pinv", "dls"])
def test_the_jacobian_methods_report_the_bend_out_of_the_singular_start(method):
    chain = planar_chain(2, 1.0)
    pose, report = solve(chain, [0.0, 0.0], {"tip": [1.0, 0.0, 0.0]}, method=method)
    assert report.converged and report.singular_escapes == (0,)   # J^T e = 0 at the start
    assert "bent out of a singular pose once (iteration 0)" in report.summary()
    assert report.step_sizes[0] == pytest.approx(0.1)     # the bend: at most 0.1 rad per joint
    again, _ = solve(chain, [0.0, 0.0], {"tip": [1.0, 0.0, 0.0]}, method=method)
    np.testing.assert_array_equal(pose, again)            # deterministic, no random kick


@pytest.mark.parametrize("method", METHODS)
def test_a_target_beyond_reach_along_a_straight_arm_is_a_minimum_not_a_singularity(method):
    chain = planar_chain(2, 1.0)
    pose, report = solve(chain, [0.0, 0.0], {"tip": [3.0, 0.0, 0.0]}, method=method)
    assert report.reason == "stalled" and report.singular_escapes == ()
    np.testing.assert_array_equal(pose, [0.0, 0.0])       # straight is already the best pose


@given(st.integers(2, 6), st.floats(0.05, 0.9), st.sampled_from([-1.0, 1.0]),
       st.sampled_from(METHODS))
def test_straight_chains_reach_targets_along_their_line(n_links, frac, side, method):
    chain = planar_chain(n_links, 1.0)
    target = [side * frac * n_links, 0.0, 0.0]
    pose, report = solve(chain, np.zeros(n_links), {"tip": target}, method=method, max_iter=2000)
    assert report.converged, report.summary()
    assert np.linalg.norm(tip(chain, pose) - target) <= 1e-4


# -- several solutions, orientation, several goals -------------------------------------------

def test_different_starts_give_the_two_flipped_elbows():
    arm = planar_chain(2, 1.0)
    target = [1.0, 1.0, 0.0]
    up, _ = solve(arm, [0.0, 1.0], {"tip": target}, tol=1e-9)
    down, _ = solve(arm, [1.0, -1.0], {"tip": target}, tol=1e-9)
    expected = two_link_ik(target[:2], 1.0, 1.0).angles
    np.testing.assert_allclose(wrap(up), expected[0], atol=1e-6)
    np.testing.assert_allclose(wrap(down), expected[1], atol=1e-6)


def test_a_redundant_chain_reaches_one_target_from_a_continuum_of_poses():
    chain = planar_chain(3, 1.0)
    target = [1.5, 1.0, 0.0]
    rng = np.random.default_rng(16)
    poses = [solve(chain, rng.uniform(-1, 1, 3), {"tip": target}, tol=1e-9)[0] for _ in range(5)]
    for pose in poses:
        np.testing.assert_allclose(tip(chain, pose), target, atol=1e-8)
    assert np.ptp(wrap(np.array(poses))[:, 0]) > 0.1      # genuinely different solutions


@pytest.mark.parametrize("method", ["pinv", "dls"])
def test_position_and_orientation_goals_are_both_met(method):
    fig = humanoid()
    rng = np.random.default_rng(17)
    for _ in range(5):
        truth = fig.clamp(rng.uniform(-0.6, 0.6, fig.n_dof))
        W = forward_kinematics(fig, truth)[fig.index("l_wrist")]
        q = np.roll(Rotation.from_matrix(W[:3, :3]).as_quat(), 1)
        start = fig.clamp(truth + rng.normal(0, 0.2, fig.n_dof))
        goal = Goal("l_wrist", W[:3, 3], orientation=q, root="chest")
        pose, report = solve(fig, start, goal, method=method, tol=SOLVE_TOL, max_iter=500)
        assert report.converged, report.summary()
        got = forward_kinematics(fig, pose)[fig.index("l_wrist")]
        assert np.linalg.norm(got[:3, 3] - W[:3, 3]) <= REACH
        angle = Rotation.from_matrix(got[:3, :3] @ W[:3, :3].T).magnitude()
        assert angle <= REACH


def test_orientation_only_goal_with_ccd_turns_the_effector():
    chain = serial_chain([0.5] * 3, "alternate")
    q = np.roll(Rotation.from_rotvec([0.0, 0.4, 0.6]).as_quat(), 1)
    pose, report = solve(chain, np.zeros(3), Goal("tip", orientation=q), method="ccd", tol=1e-6,
                         max_iter=2000)
    assert report.converged, report.summary()
    R = forward_kinematics(chain, pose)[-1, :3, :3]
    assert Rotation.from_matrix(R @ Rotation.from_rotvec([0.0, 0.4, 0.6]).as_matrix().T).magnitude() < 1e-5


@pytest.mark.parametrize("method", METHODS)
def test_two_feet_planted_while_a_hand_reaches_each_on_its_own_chain(method):
    fig = humanoid().with_root([0.0, 0.85, 0.05])         # the pelvis drops and moves forward
    planted = joint_positions(humanoid(), humanoid().rest_pose())
    goals = [Goal("l_ankle", planted[fig.index("l_ankle")], root="l_hip"),
             Goal("r_ankle", planted[fig.index("r_ankle")], root="r_hip"),
             Goal("r_hand", [-0.25, 1.15, 0.35], root="r_shoulder")]
    start = fig.make_pose({"l_knee": 0.3, "r_knee": 0.3, "r_elbow": 0.3})
    pose, report = solve(fig, start, goals, method=method, tol=1e-5, max_iter=5000)
    assert report.converged, report.summary()
    assert report.reached == (True, True, True)
    P = joint_positions(fig, pose)
    for g in goals:
        assert np.linalg.norm(P[fig.index(g.effector)] - g.position) <= 1e-5
    used = np.unique(np.concatenate([fig.chain_dofs(g.effector, g.root) for g in goals]))
    others = np.setdiff1d(np.arange(fig.n_dof), used)
    np.testing.assert_array_equal(pose[others], start[others])


# -- the report -------------------------------------------------------------------------------

def test_report_history_shapes_and_the_start_pose_is_untouched():
    chain = planar_chain(3, 1.0)
    start = np.array([0.3, 0.3, 0.3])
    pose, report = solve(chain, start, {"tip": [1.0, 1.5, 0.0]}, record=True, tol=1e-8)
    np.testing.assert_array_equal(start, [0.3, 0.3, 0.3])
    assert report.converged and report.reason == "converged"
    assert report.residuals.shape == (report.iterations + 1,)
    assert report.step_sizes.shape == (report.iterations,)
    assert report.poses.shape == (report.iterations + 1, 3)
    np.testing.assert_array_equal(report.poses[0], start)
    np.testing.assert_array_equal(report.poses[-1], pose)
    initial = np.linalg.norm(tip(chain, start) - [1.0, 1.5, 0.0])
    assert report.residuals[0] == pytest.approx(initial)
    for k in (0, report.iterations // 2, report.iterations):   # each entry is that pose's error
        assert report.residuals[k] == pytest.approx(np.linalg.norm(tip(chain, report.poses[k])
                                                                   - [1.0, 1.5, 0.0]), abs=1e-15)
    assert np.all(np.diff(report.residuals) < 0)  # the step is halved until the error falls
    assert report.residuals[-1] <= 1e-8 < report.residuals[-2]
    _, plain = solve(chain, start, {"tip": [1.0, 1.5, 0.0]})
    assert plain.poses is None
    assert plain.summary().startswith("dls: converged after")


def test_max_iter_stops_and_says_so():
    chain = planar_chain(4, 0.5)
    _, report = solve(chain, [0.1] * 4, {"tip": [0.5, 1.2, 0.0]}, method="transpose", tol=1e-12,
                      max_iter=5)
    assert report.reason == "max_iter" and report.iterations == 5 and not report.converged
    _, report = solve(chain, [0.1] * 4, {"tip": [0.5, 1.2, 0.0]}, max_iter=0)
    assert report.iterations == 0 and report.residuals.shape == (1,)


# -- bad input --------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, message", [
    ({"method": "newton"}, "must be one of 'transpose', 'pinv', 'dls', 'ccd'; got 'newton'"),
    ({"goals": {"tip": [np.nan, 0, 0]}}, r"`goals\[0\].position` must be finite"),
    ({"goals": {"tip": [1, 0]}}, r"`goals\[0\].position` must have shape \(..., 3\)"),
    ({"goals": {"hand": [1, 0, 0]}}, "unknown joint 'hand'"),
    ({"goals": Goal("tip", [1, 0, 0], root="tip")}, "no joint parameters to move"),
    ({"goals": Goal("j0", [1, 0, 0], root="j1")}, "must be an ancestor of the effector 'j0'"),
    ({"goals": Goal("tip")}, "must set a position, an orientation or both"),
    ({"goals": Goal("tip", orientation=[0, 0, 0, 0])}, "non-zero quaternion"),
    ({"goals": Goal("tip", [1, 0, 0], weight=-1)}, "weight` must be a finite positive"),
    ({"goals": []}, "at least one goal"),
    ({"goals": [[1, 0, 0]]}, r"`goals\[0\]` must be a Goal"),
    ({"goals": "tip"}, "must be a Goal, a list of Goals or a mapping"),
    ({"pose": [0.0]}, "must have 2 values"),
    ({"pose": [0.0, np.nan]}, "must be finite"),
    ({"max_iter": MAX_ITER + 1}, "exceeds the limit 100,000"),
    ({"max_iter": -1}, "integer >= 0"),
    ({"tol": 0.0}, "`tol` must be a finite positive number"),
    ({"damping": -0.1}, "`damping` must be a finite positive number"),
    ({"max_step": np.inf}, "`max_step` must be a finite positive number"),
])
def test_bad_input_is_named(kwargs, message):
    args = {"pose": [0.0, 0.0], "goals": {"tip": [1.0, 1.0, 0.0]}}
    args.update(kwargs)
    pose, goals = args.pop("pose"), args.pop("goals")
    with pytest.raises(ValueError, match=message):
        solve(planar_chain(2, 1.0), pose, goals, **args)


def test_two_link_bad_input():
    with pytest.raises(ValueError, match="`l2` must be a finite positive number"):
        two_link_ik([1.0, 0.0], 1.0, 0.0)
    with pytest.raises(ValueError, match=r"`target` must have shape \(..., 2\)"):
        two_link_ik([1.0, 0.0, 0.0], 1.0, 1.0)
    with pytest.raises(ValueError, match="`target` must be finite"):
        two_link_ik([np.nan, 0.0], 1.0, 1.0)
