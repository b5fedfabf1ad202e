"""Tests for sandbox.kinematics.skinning: rigid and linear blend skinning against closed forms and a
per-vertex loop, the rest pose, distance weights, the corrective bulge, the tube-arm mesh,
and bad input.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sandbox.kinematics import forward_kinematics
from sandbox.kinematics import humanoid
from sandbox.kinematics import (
    bone_distances, corrective_bulge, dense_weights, distance_weights, linear_blend_skin,
    nearest_joint, normalize_weights, point_segment_distance, rigid_skin, skinning_matrices,
    tube_arm,
)
from sandbox.kinematics.skinning import MAX_TUBE_VERTICES

TOL = 1e-12


def random_rigid(rng, n):
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = Rotation.random(n, random_state=int(rng.integers(1 << 30))).as_matrix()
    T[:, :3, 3] = rng.normal(size=(n, 3))
    T[:, 3, 3] = 1.0
    return T


def loop_blend(vertices, weights, indices, rest, pose):
    """Oracle: the chapter's d = sum_i w_i d_i, one vertex and one influence at a time."""
    out = np.zeros((len(vertices), 3))
    for v, (x, ws, js) in enumerate(zip(vertices, weights, indices)):
        for w, j in zip(ws, js):
            local = np.linalg.solve(rest[j], np.r_[x, 1.0])      # into the joint's rest space
            out[v] += w * (pose[j] @ local)[:3]                  # and out with its pose
    return out


def bent(arm, elbow=0.0, twist=0.0):
    pose = arm.skeleton.make_pose({"elbow": elbow, "wrist": [twist, 0.0, 0.0]})
    return forward_kinematics(arm.skeleton, pose)


# -- (a) reference values and closed forms ---------------------------------------------------

def test_all_weight_on_one_joint_is_that_joints_rigid_transform():
    rng = np.random.default_rng(0)
    rest, pose = random_rigid(rng, 5), random_rigid(rng, 5)
    v = rng.normal(size=(200, 3))
    joint = rng.integers(0, 5, 200)
    M = pose @ np.linalg.inv(rest)
    expected = np.einsum("vij,vj->vi", M[joint], np.c_[v, np.ones(200)])[:, :3]
    # one influence, or four with the other three weights zero
    w4 = np.zeros((200, 4))
    w4[:, 0] = 1.0
    idx4 = np.c_[joint, rng.integers(0, 5, (200, 3))]
    np.testing.assert_allclose(linear_blend_skin(v, np.ones((200, 1)), joint[:, None], rest, pose),
                               expected, atol=1e-12)
    np.testing.assert_allclose(linear_blend_skin(v, w4, idx4, rest, pose), expected, atol=1e-12)
    np.testing.assert_allclose(rigid_skin(v, joint, rest, pose), expected, atol=1e-12)


def test_half_and_half_blend_shrinks_by_the_cosine_of_half_the_bend():
    """Two joints at the origin, the second turned by theta about z: a vertex weighted 50/50
    lands at (v + R v) / 2, at distance |v| cos(theta / 2) from the axis: the elbow collapse."""
    rest = np.stack([np.eye(4), np.eye(4)])
    for theta in (0.3, np.pi / 2, 2.5):
        pose = rest.copy()
        pose[1, :3, :3] = Rotation.from_rotvec([0, 0, theta]).as_matrix()
        v = np.array([[1.0, 0.0, 0.5]])
        out = linear_blend_skin(v, [[0.5, 0.5]], [[0, 1]], rest, pose)
        np.testing.assert_allclose(out, (v + v @ pose[1, :3, :3].T) / 2, atol=TOL)
        assert np.hypot(*out[0, :2]) == pytest.approx(np.cos(theta / 2))


def test_a_half_turn_twist_collapses_the_blended_ring_onto_the_axis():
    """The candy wrapper: halfway between a wrist turned 180 degrees about the bone and the
    untwisted forearm, every vertex of the ring lands on the bone."""
    arm = tube_arm()
    P = bent(arm, twist=np.pi)
    x_mid = arm.skeleton.offsets[1, 0] + arm.skeleton.offsets[2, 0]  # the wrist ring
    ring = np.flatnonzero(np.isclose(arm.axial, x_mid) & (np.arange(len(arm.axial)) < len(arm.axial) - 2))
    n = len(ring)
    idx = np.tile([arm.skeleton.index("elbow"), arm.skeleton.index("wrist")], (n, 1))
    out = linear_blend_skin(arm.rest_vertices[ring], np.full((n, 2), 0.5), idx,
                            arm.rest_transforms, P)
    np.testing.assert_allclose(out[:, 1:], 0.0, atol=1e-12)
    rigid = rigid_skin(arm.rest_vertices[ring], idx[:, 1], arm.rest_transforms, P)
    np.testing.assert_allclose(np.linalg.norm(rigid[:, 1:], axis=1), 0.05, atol=1e-12)


def test_unnormalised_weights_scale_the_mesh():
    """The chapter's remark: weights need not sum to one, but then even the rest pose moves."""
    rest = np.stack([np.eye(4), np.eye(4)])
    v = np.array([[1.0, 2.0, 3.0]])
    np.testing.assert_allclose(linear_blend_skin(v, [[1.0, 1.0]], [[0, 1]], rest, rest), 2 * v)
    np.testing.assert_allclose(linear_blend_skin(v, normalize_weights([[1.0, 1.0]]), [[0, 1]],
                                                 rest, rest), v)


def test_skinning_matrices_and_point_segment_distance_reference_values():
    rest = np.eye(4)[None].copy()
    rest[0, :3, 3] = [1, 0, 0]
    pose = np.eye(4)[None].copy()
    pose[0, :3, 3] = [1, 1, 0]
    np.testing.assert_allclose(skinning_matrices(rest, pose)[0, :3, 3], [0, 1, 0])
    d = point_segment_distance([[0, 1, 0], [2, 0, 0], [-3, 4, 0]], [[0, 0, 0], [0, 0, 0]],
                               [[1, 0, 0], [0, 0, 0]])
    np.testing.assert_allclose(d, [[1, 1], [1, 2], [5, 5]])


def test_distance_weights_reference_values():
    D = [[0.0, 0.0, np.inf], [0.0, 0.125, np.inf], [0.0, 1.0, 2.0]]
    w, j = distance_weights(D, falloff=0.5, normalize=False)
    np.testing.assert_allclose(w, [[1, 1, 0], [1, 0.84375, 0], [1, 0, 0]])  # S(3/4) = 27/32
    np.testing.assert_array_equal(j[:, 0], [0, 0, 0])
    w, _ = distance_weights(D, falloff=0.5)
    np.testing.assert_allclose(w.sum(axis=1), 1.0)
    w, j = distance_weights(D, falloff=0.0, max_influences=1)
    np.testing.assert_array_equal(w, [[1], [1], [1]])
    np.testing.assert_array_equal(j[:, 0], nearest_joint(D))


# -- (b) properties -----------------------------------------------------------------------------

def test_rest_pose_leaves_the_mesh_unchanged():
    arm = tube_arm()
    D = bone_distances(arm.skeleton, arm.rest_vertices)
    w, j = distance_weights(D, falloff=0.06)
    rest = arm.rest_transforms
    np.testing.assert_allclose(linear_blend_skin(arm.rest_vertices, w, j, rest, rest),
                               arm.rest_vertices, atol=1e-15)
    np.testing.assert_allclose(rigid_skin(arm.rest_vertices, nearest_joint(D), rest, rest),
                               arm.rest_vertices, atol=1e-15)
    np.testing.assert_array_equal(
        corrective_bulge(arm.rest_vertices, arm.rest_vertices, rest[1, :3, 3], rest[1, :3, 3], 0.1),
        arm.rest_vertices)
    # the same with the humanoid's bind pose and random normalised weights
    fig = humanoid()
    W = forward_kinematics(fig, fig.rest_pose())
    rng = np.random.default_rng(1)
    v = rng.normal(size=(300, 3))
    w = normalize_weights(rng.random((300, 4)))
    np.testing.assert_allclose(linear_blend_skin(v, w, rng.integers(0, fig.n_joints, (300, 4)), W, W),
                               v, atol=1e-12)


def test_moving_every_joint_by_one_rigid_motion_moves_the_skin_rigidly():
    rng = np.random.default_rng(2)
    rest = random_rigid(rng, 6)
    G = random_rigid(rng, 1)[0]
    v = rng.normal(size=(100, 3))
    w = normalize_weights(rng.random((100, 4)))
    out = linear_blend_skin(v, w, rng.integers(0, 6, (100, 4)), rest, G @ rest)
    np.testing.assert_allclose(out, v @ G[:3, :3].T + G[:3, 3], atol=1e-12)


def test_distance_weights_are_normalised_sorted_and_continuous():
    arm = tube_arm()
    D = bone_distances(arm.skeleton, arm.rest_vertices)
    w, j = distance_weights(D, falloff=0.06)
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-12)
    assert np.all(np.diff(w, axis=1) <= 0) and np.all(w >= 0)
    assert not np.any(j[w > 0] == arm.skeleton.index("hand"))   # the end site owns no bone
    # across the elbow, the elbow joint's weight rises from 0 to 1 without jumps
    x = np.linspace(0.1, 0.45, 3501)
    pts = np.c_[x, np.full_like(x, 0.05), np.zeros_like(x)]
    dense = dense_weights(*distance_weights(bone_distances(arm.skeleton, pts), 0.06), 4)
    elbow = dense[:, arm.skeleton.index("elbow")]
    assert elbow[0] == 0.0 and elbow[-1] == 1.0
    assert np.abs(np.diff(elbow)).max() < 5e-3                  # (c) finite differences: smooth
    assert elbow[np.argmin(np.abs(x - 0.30))] == pytest.approx(0.5, abs=1e-3)  # at the joint


def test_point_segment_distance_matches_dense_sampling():
    rng = np.random.default_rng(3)
    p, a, b = rng.normal(size=(50, 3)), rng.normal(size=(4, 3)), rng.normal(size=(4, 3))
    t = np.linspace(0, 1, 2001)
    samples = a[:, None] + t[None, :, None] * (b - a)[:, None]
    brute = np.linalg.norm(p[:, None, None] - samples[None], axis=-1).min(axis=-1)
    d = point_segment_distance(p, a, b)
    assert np.all(d <= brute + 1e-12)
    np.testing.assert_allclose(d, brute, atol=2e-3)             # sampling step |ab| / 2000


def test_bone_distances_take_the_nearest_of_a_joints_bones():
    fig = humanoid()
    chest = fig.index("chest")
    D = bone_distances(fig, [[0.18, 1.44, 0.0], [0.0, 1.27, 0.0]])
    assert D[0, chest] == pytest.approx(0.0, abs=1e-12)          # on the chest-shoulder bone
    assert D[1, chest] == 0.0
    assert np.isinf(D[:, fig.index("l_hand")]).all()


# -- (d) the per-vertex loop oracle and the dense path ------------------------------------------

def test_linear_blend_skin_matches_the_per_vertex_loop_and_the_dense_path():
    rng = np.random.default_rng(4)
    J = 7
    rest, pose = random_rigid(rng, J), random_rigid(rng, J)
    v = rng.normal(size=(150, 3))
    w = rng.random((150, 4))
    w[rng.random((150, 4)) < 0.3] = 0.0
    w[:, 0] += 0.1
    idx = rng.integers(0, J, (150, 4))
    fast = linear_blend_skin(v, w, idx, rest, pose)
    np.testing.assert_allclose(fast, loop_blend(v, w, idx, rest, pose), atol=1e-12)
    np.testing.assert_allclose(fast, linear_blend_skin(v, dense_weights(w, idx, J), None, rest, pose),
                               atol=1e-12)


# -- the corrective bulge and the elbow ------------------------------------------------------

def test_corrective_bulge_restores_the_elbow_thickness():
    arm = tube_arm()
    D = bone_distances(arm.skeleton, arm.rest_vertices)
    w, j = distance_weights(D, falloff=0.06)
    P = bent(arm, elbow=np.deg2rad(120))
    lbs = linear_blend_skin(arm.rest_vertices, w, j, arm.rest_transforms, P)
    c0, c = arm.rest_transforms[1, :3, 3], P[1, :3, 3]
    near = np.linalg.norm(arm.rest_vertices - c0, axis=1) < 0.055   # rings at the elbow
    r_rest = np.linalg.norm(arm.rest_vertices[near] - c0, axis=1)
    r_lbs = np.linalg.norm(lbs[near] - c, axis=1)
    assert r_lbs.min() < 0.6 * r_rest.min()                         # linear blending collapses
    fixed = corrective_bulge(lbs, arm.rest_vertices, c0, c, radius=0.1)
    r_fixed = np.linalg.norm(fixed[near] - c, axis=1)
    assert np.all(r_fixed >= r_lbs - 1e-12)
    assert r_fixed.min() > 0.85 * r_rest.min()
    far = np.linalg.norm(arm.rest_vertices - c0, axis=1) >= 0.1
    np.testing.assert_array_equal(fixed[far], lbs[far])             # untouched beyond the radius
    np.testing.assert_array_equal(corrective_bulge(lbs, arm.rest_vertices, c0, c, 0.1, strength=0),
                                  lbs)
    more = corrective_bulge(lbs, arm.rest_vertices, c0, c, 0.1, strength=2.0)
    assert np.linalg.norm(more[near] - c, axis=1).min() > r_fixed.min()


def test_rigid_skin_keeps_each_part_rigid_and_tears_at_the_elbow():
    arm = tube_arm()
    joint = nearest_joint(bone_distances(arm.skeleton, arm.rest_vertices))
    P = bent(arm, elbow=np.pi / 2)
    out = rigid_skin(arm.rest_vertices, joint, arm.rest_transforms, P)
    for j in range(3):
        part = joint == j
        pairs = np.linalg.norm(out[part][:, None] - out[part][None], axis=-1)
        rest = np.linalg.norm(arm.rest_vertices[part][:, None] - arm.rest_vertices[part][None], axis=-1)
        np.testing.assert_allclose(pairs, rest, atol=1e-12)
    forearm = joint == arm.skeleton.index("elbow")
    np.testing.assert_allclose(out[forearm][:, 0], 0.30 - arm.rest_vertices[forearm][:, 1], atol=1e-12)


# -- the tube arm -------------------------------------------------------------------------------

def test_tube_arm_is_a_closed_outward_mesh_with_rings_on_the_joints():
    arm = tube_arm(lengths=(0.3, 0.27, 0.1), radius=0.05, sides=16, spacing=0.015)
    v, f = arm.rest_vertices, arm.faces
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)                                      # watertight
    tri = v[f]
    volume = np.einsum("fi,fi->f", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6
    polygon = 0.5 * 16 * 0.05**2 * np.sin(2 * np.pi / 16)
    assert volume == pytest.approx(polygon * 0.67, rel=1e-12)        # positive: normals outward
    for x in (0.0, 0.3, 0.57, 0.67):
        assert np.isclose(arm.axial, x).sum() >= 16
    assert np.diff(np.unique(arm.axial)).max() <= 0.015 + 1e-12
    np.testing.assert_allclose(arm.rest_transforms[:, :3, 3], [[0, 0, 0], [0.3, 0, 0], [0.57, 0, 0],
                                                               [0.67, 0, 0]], atol=TOL)
    np.testing.assert_array_equal(arm.rest_pose, np.zeros(arm.skeleton.n_dof))
    elbow_up = bent(arm, elbow=np.pi / 2)[arm.skeleton.index("wrist"), :3, 3]
    np.testing.assert_allclose(elbow_up, [0.3, 0.27, 0.0], atol=TOL)  # the forearm lifts to +y


# -- bad input ---------------------------------------------------------------------------------

def eye(n):
    return np.broadcast_to(np.eye(4), (n, 4, 4)).copy()


@pytest.mark.parametrize("weights, indices, message", [
    ([[0.5, -0.5]], [[0, 1]], r"non-negative; got -0.5 at index \(0, 1\)"),
    ([[0.0, 0.0]], [[0, 1]], "row 0 sums to 0"),
    ([[np.nan, 1.0]], [[0, 1]], "`weights` must be finite"),
    ([[1.0, 0.0, 0.0]], [[0, 1]], r"`indices` must have shape \(1, 3\)"),
    ([[1.0], [1.0]], [[0], [1]], r"one row per vertex \(1\)"),
    ([[1.0, 0.0]], [[0, 2]], r"must index joints 0 ... 1; got 2"),
    ([[1.0, 0.0]], [[-1, 0]], "got -1"),
    ([[1.0, 0.0]], [[0.5, 1.0]], "integer joint indices"),
    ([[1.0, 0.0, 0.0]], None, r"one column per joint \(2\)"),
    ([1.0, 0.0], [0, 1], "2 dimension"),
])
def test_bad_weights_and_indices_are_named(weights, indices, message):
    with pytest.raises(ValueError, match=message):
        linear_blend_skin([[0.0, 0.0, 0.0]], weights, indices, eye(2), eye(2))


def test_bad_transforms_and_vertices_are_named():
    with pytest.raises(ValueError, match=r"`rest_transforms` must have shape \(J, 4, 4\)"):
        rigid_skin([[0, 0, 0]], [0], np.zeros((1, 3, 4)), eye(1))
    bad = eye(1)
    bad[0, 3] = [0, 0, 1, 1]
    with pytest.raises(ValueError, match=r"`pose_transforms\[0\]` must be an affine transform"):
        rigid_skin([[0, 0, 0]], [0], eye(1), bad)
    singular = eye(1)
    singular[0, 2, 2] = 0.0
    with pytest.raises(ValueError, match=r"`rest_transforms\[0\]` must be invertible"):
        rigid_skin([[0, 0, 0]], [0], singular, eye(1))
    with pytest.raises(ValueError, match="the same shape"):
        rigid_skin([[0, 0, 0]], [0], eye(1), eye(2))
    with pytest.raises(ValueError, match=r"`rest_vertices` must have shape \(..., 3\)"):
        rigid_skin([[0, 0]], [0], eye(1), eye(1))
    with pytest.raises(ValueError, match="`rest_vertices` must be finite"):
        linear_blend_skin([[0, np.inf, 0]], [[1.0]], [[0]], eye(1), eye(1))
    with pytest.raises(ValueError, match=r"`joints` must have shape \(2,\)"):
        rigid_skin([[0, 0, 0], [1, 1, 1]], [0], eye(1), eye(1))


def test_bad_distances_falloff_and_builders_are_named():
    with pytest.raises(ValueError, match="must not contain NaN"):
        distance_weights([[np.nan, 1.0]], 0.1)
    with pytest.raises(ValueError, match="non-negative; got -1"):
        distance_weights([[-1.0, 1.0]], 0.1)
    with pytest.raises(ValueError, match="row 1 is all inf"):
        nearest_joint([[0.0, 1.0], [np.inf, np.inf]])
    with pytest.raises(ValueError, match="`falloff` must be a finite non-negative"):
        distance_weights([[0.0, 1.0]], -0.1)
    with pytest.raises(ValueError, match="`max_influences` must be an integer >= 1"):
        distance_weights([[0.0, 1.0]], 0.1, max_influences=0)
    with pytest.raises(ValueError, match="`radius` must be a finite positive"):
        corrective_bulge([[0, 0, 0]], [[0, 0, 0]], [0, 0, 0], [0, 0, 0], radius=0)
    with pytest.raises(ValueError, match="the same shape"):
        corrective_bulge([[0, 0, 0]], [[0, 0, 0], [1, 1, 1]], [0, 0, 0], [0, 0, 0], radius=1)
    with pytest.raises(ValueError, match="`lengths` must be three positive numbers"):
        tube_arm(lengths=(0.3, 0.0, 0.1))
    with pytest.raises(ValueError, match="`sides` must be an integer >= 3"):
        tube_arm(sides=2)
    with pytest.raises(ValueError, match=f"exceeds the limit {MAX_TUBE_VERTICES:,}"):
        tube_arm(spacing=1e-7)
