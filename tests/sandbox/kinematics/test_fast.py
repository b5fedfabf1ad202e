"""Tests for sandbox.kinematics._fast: the per-joint kernel of one pose against the
level-by-level loop (a batch of poses), the matrix stack and a slow oracle, on random trees."""

import numpy as np
import pytest
from skeletons import random_tree, slow_fk

from sandbox.kinematics import (
    forward_kinematics,
    forward_kinematics_vectorized,
    humanoid,
    local_transforms,
    planar_chain,
)
from sandbox.kinematics._fast import world_from_local


def test_one_pose_gives_the_numbers_of_the_level_loop_on_random_trees():
    rng = np.random.default_rng(11)
    for _ in range(30):
        sk = random_tree(rng, int(rng.integers(1, 18)))
        poses = rng.uniform(-np.pi, np.pi, (3, sk.n_dof))
        levels = forward_kinematics_vectorized(sk, poses)  # a batch: the level loop
        for k, pose in enumerate(poses):
            kernel = world_from_local(local_transforms(sk, pose), sk.order, sk.parents.tolist())
            np.testing.assert_allclose(kernel, levels[k], atol=1e-12)
            np.testing.assert_array_equal(forward_kinematics_vectorized(sk, pose), kernel)
            np.testing.assert_allclose(kernel, slow_fk(sk, pose), atol=1e-12)


@pytest.mark.parametrize("skeleton", [planar_chain(20), humanoid()], ids=["chain", "humanoid"])
def test_the_kernel_agrees_with_the_matrix_stack(skeleton):
    pose = np.random.default_rng(3).uniform(-1.0, 1.0, skeleton.n_dof)
    np.testing.assert_allclose(forward_kinematics_vectorized(skeleton, pose),
                               forward_kinematics(skeleton, pose), atol=1e-12)


def test_the_kernel_writes_a_new_array_and_leaves_the_local_transforms():
    sk = planar_chain(4)
    local = local_transforms(sk, np.full(sk.n_dof, 0.3))
    before = local.copy()
    world = world_from_local(local, sk.order, sk.parents.tolist())
    assert world is not local and not np.shares_memory(world, local)
    np.testing.assert_array_equal(local, before)
