"""Shared skeletons of the kinematics tests: random trees listed in a shuffled order, and a
slow FK oracle built with scipy's Rotation."""

import numpy as np
from scipy.spatial.transform import Rotation

from sandbox.kinematics import Skeleton


def to_scipy(q):
    return np.roll(np.asarray(q, dtype=float), -1, axis=-1)


def random_tree(rng, n):
    """A random skeleton whose parents are listed in a shuffled order (not parents-first)."""
    perm = rng.permutation(n)                 # perm[k] is the index of the k-th joint created
    parents = [None] * n
    for k in range(1, n):
        parents[perm[k]] = int(perm[rng.integers(0, k)])
    types = rng.choice(["revolute", "ball", "fixed"], size=n).tolist()
    rest = Rotation.random(n, random_state=int(rng.integers(1 << 30))).as_quat()
    return Skeleton([f"n{k}" for k in range(n)], parents, rng.normal(size=(n, 3)),
                    rest_rotations=np.roll(rest, 1, axis=1), joint_types=types,
                    axes=rng.normal(size=(n, 3)))


def slow_fk(skeleton, pose):
    """Oracle: each joint's world matrix as the product of local matrices along its path from the
    root, each local matrix built from scratch with scipy's Rotation."""
    world = np.empty((skeleton.n_joints, 4, 4))
    for j in range(skeleton.n_joints):
        path = [j]
        while skeleton.parents[path[-1]] >= 0:
            path.append(int(skeleton.parents[path[-1]]))
        M = np.eye(4)
        for k in reversed(path):
            turn = Rotation.from_quat(to_scipy(skeleton.rest_rotations[k]))
            angles = pose[skeleton.dofs(skeleton.names[k])]
            if skeleton.joint_types[k] == "revolute":
                turn = turn * Rotation.from_rotvec(angles[0] * skeleton.axes[k])
            elif skeleton.joint_types[k] == "ball":
                turn = turn * Rotation.from_euler("XYZ", angles)  # upper case: intrinsic
            L = np.eye(4)
            L[:3, :3] = turn.as_matrix()
            L[:3, 3] = skeleton.offsets[k]
            M = M @ L
        world[j] = M
    return world
