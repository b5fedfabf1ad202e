"""Tests for sandbox.flocking.environment: signed distances and normals of the obstacles, the
path's arc length, projection and lookahead, and the goals' checks."""

import math

import numpy as np
import pytest

from sandbox.flocking import (
    LeaderGoal,
    MigrationGoal,
    PathGoal,
    PlaneObstacle,
    SphereObstacle,
)


def test_path_goal_projection_and_lookahead():
    path = PathGoal([[0, 0, 0], [10, 0, 0], [10, 10, 0]], lookahead=2.0)
    assert path.length == pytest.approx(20.0)
    np.testing.assert_allclose(path.project(np.array([[3.0, 1.0, 0], [11.0, 4.0, 0]])), [3, 14])
    np.testing.assert_allclose(path.point_at(np.array([12.0, 99.0])), [[10, 2, 0], [10, 10, 0]])
    loop = PathGoal([[0, 0, 0], [4, 0, 0], [4, 4, 0]], closed=True, lookahead=1.0)
    np.testing.assert_allclose(loop.point_at(np.array([loop.length + 1.0])), [[1, 0, 0]])


def test_obstacles_report_signed_distances_and_outward_normals():
    ball = SphereObstacle((1.0, 0.0, 0.0), 2.0)
    d, normal = ball.signed_distance([[4.0, 0, 0], [1.0, 1.0, 0], [1.0, 0, 0]])
    np.testing.assert_allclose(d, [1.0, -1.0, -2.0])
    np.testing.assert_allclose(normal, [[1, 0, 0], [0, 1, 0], [0, 1, 0]])  # centre: up
    wall = PlaneObstacle((0, 2.0, 0), (0, 0, -3.0))
    assert wall.normal.tolist() == [0.0, 0.0, -1.0]
    d, normal = wall.signed_distance([[5.0, 1.0, -2.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(d, [2.0, -1.0])
    np.testing.assert_allclose(normal, [[0, 0, -1.0]] * 2)


@pytest.mark.parametrize("seed", range(3))
def test_projection_is_the_nearest_point_of_the_path(seed):
    # oracle: sample the path densely and take the nearest sample
    rng = np.random.default_rng(seed)
    path = PathGoal(rng.uniform(-5, 5, (6, 3)), closed=bool(seed % 2), lookahead=1.0)
    s = np.linspace(0.0, path.length, 20_001)
    samples = path.point_at(s)
    p = rng.uniform(-6, 6, (30, 3))
    got = path.point_at(path.project(p))
    best = samples[np.argmin(np.linalg.norm(p[:, None] - samples[None], axis=-1), axis=1)]
    np.testing.assert_allclose(np.linalg.norm(got - p, axis=1),
                               np.linalg.norm(best - p, axis=1), atol=2 * path.length / 20_000)
    np.testing.assert_allclose(path.arc_lengths[-1], path.length)
    assert math.isclose(path.arc_lengths[0], 0.0)


def test_goals_normalise_their_fields():
    goal = MigrationGoal([[0, 3.0, 0], [0, 0, 0]], speed=2.0)
    np.testing.assert_allclose(goal.direction, [[0, 1.0, 0], [0, 0, 0]])
    assert goal.speed == 2.0 and MigrationGoal((1, 0, 0)).speed is None
    assert LeaderGoal(3).distance == 2.0 and LeaderGoal(0, distance=0.0).distance == 0.0
    with pytest.raises(ValueError, match="`points` must not repeat a vertex"):
        PathGoal([[0, 0, 0], [0, 0, 0], [1, 0, 0]])
    with pytest.raises(ValueError, match="`points` must hold at least 2"):
        PathGoal([[0, 0, 0]])
