"""Tests for sandbox.deformation.lattice_keys: a keyed lattice passes through its poses at the
key times; interpolating the lattice and then deforming equals deforming at the keys and
blending the deformed objects with the track's weights (the object is linear in the control
points); the squash keeps the volume of a closed mesh (divergence theorem), the lean bends by
the closed form; bad input names the parameter."""

import numpy as np
import pytest

from sandbox.deformation import KeyedLattice, Lattice, squash_lean_pose, uv_sphere
from sandbox.keyframing import Track


def enclosed_volume(vertices, faces):
    """Volume of a closed triangle mesh (sum of signed tetrahedra from the origin)."""
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


@pytest.fixture()
def lattice():
    return Lattice((-1.0, 0.0, -1.0), np.diag([2.0, 2.0, 2.0]), (3, 4, 3))


@pytest.fixture()
def poses(lattice):
    rng = np.random.default_rng(7)
    return [lattice.grid + rng.normal(0.0, 0.1, lattice.grid.shape) for _ in range(4)]


def test_the_keyed_lattice_passes_through_its_poses(lattice, poses):
    keyed = KeyedLattice(lattice, [0.0, 0.4, 1.0, 1.5], poses)
    for t, pose in zip(keyed.times, poses, strict=True):
        np.testing.assert_allclose(keyed.control_points_at(t), pose, atol=1e-12)
    frames = keyed.control_points_at([0.0, 1.0])
    assert frames.shape == (2, 3, 4, 3, 3)
    np.testing.assert_allclose(frames[1], poses[2], atol=1e-12)
    assert keyed.duration == pytest.approx(1.5)
    np.testing.assert_allclose(keyed.control_points_at(9.0), poses[-1], atol=1e-12)  # held


@pytest.mark.parametrize("interpolation", ["linear", "catmull-rom", "tcb"])
def test_interpolating_the_lattice_equals_blending_the_deformed_objects(lattice, poses,
                                                                       interpolation):
    times = [0.0, 0.4, 1.0, 1.5]
    keyed = KeyedLattice(lattice, times, poses, interpolation=interpolation)
    points = np.random.default_rng(3).uniform((-1, 0, -1), (1, 2, 1), (400, 3))
    t = np.linspace(0.0, 1.5, 23)
    at_keys = np.stack([_deform(lattice, pose, points) for pose in poses])  # (K, n, 3)
    # the track's weight of each key at t: the track of the unit vectors
    weights = np.asarray(Track(times, np.eye(4), interpolation=interpolation, ends="zero")(t))
    expected = np.einsum("fk,knc->fnc", weights, at_keys)
    np.testing.assert_allclose(keyed.deform(points, t), expected, atol=1e-12)
    bound = lattice.bind(points)  # the same through bound points
    np.testing.assert_allclose(keyed.deform(bound, t), expected, atol=1e-12)
    np.testing.assert_allclose(keyed.deform(bound, 0.4), at_keys[1], atol=1e-12)


def _deform(lattice, pose, points):
    fresh = Lattice(lattice.origin, lattice.axes, lattice.shape)
    fresh.control_points = pose
    return fresh.deform(points)


@pytest.mark.parametrize("squash", [0.35, -0.3, 0.0])
def test_the_squash_keeps_the_volume_of_a_closed_mesh(squash):
    sphere = uv_sphere(radius=0.6, center=(0.0, 0.75, 0.0), rings=24, segments=48)
    lattice = Lattice((-0.8, 0.0, -0.8), np.diag([1.6, 1.6, 1.6]), (3, 3, 3))
    pose = squash_lean_pose(lattice, squash=squash)
    moved = _deform(lattice, pose, sphere.vertices)
    before = enclosed_volume(sphere.vertices, sphere.faces)
    assert enclosed_volume(moved, sphere.faces) == pytest.approx(before, rel=1e-9)
    # the height scales by 1 - squash about the bottom face, which stays at y = 0
    np.testing.assert_allclose(pose[:, 0, :, 1], 0.0, atol=1e-12)
    np.testing.assert_allclose(pose[:, -1, :, 1], 1.6 * (1.0 - squash), atol=1e-12)
    if squash:
        assert np.ptp(moved[:, 1]) == pytest.approx(1.2 * (1.0 - squash), rel=1e-9)


def test_the_lean_moves_each_layer_by_the_square_of_its_height(lattice):
    pose = squash_lean_pose(lattice, lean=0.5, along="t", toward="s")
    shift = pose - lattice.grid
    for j, v in enumerate(np.linspace(0.0, 1.0, 4)):
        np.testing.assert_allclose(shift[:, j, :], np.broadcast_to([0.5 * v * v * 2.0, 0, 0],
                                                                   shift[:, j, :].shape),
                                   atol=1e-12)
    points = np.array([[0.0, 1.0, 0.0], [0.0, 2.0, 0.0]])  # a lean that bends: not affine
    moved = _deform(lattice, pose, points)
    assert moved[1, 0] == pytest.approx(1.0) and 0.0 < moved[0, 0] < 0.5


@pytest.mark.parametrize("make, word", [
    (lambda L, g: KeyedLattice(L, [0.0], [g]), "at least two"),
    (lambda L, g: KeyedLattice(L, [0.0, 1.0], [g, g[:2]]), r"poses\[1\]"),
    (lambda L, g: KeyedLattice(L, [0.0, 1.0], [g, np.full_like(g, np.nan)]), r"poses\[1\]"),
    (lambda L, g: KeyedLattice(L, [1.0, 0.0], [g, g]), "times"),
    (lambda L, g: KeyedLattice("lattice", [0.0, 1.0], [g, g]), "lattice"),
    (lambda L, g: KeyedLattice(L, [0.0, 1.0], [g, g], interpolation="cubic"), "interpolation"),
    (lambda L, g: squash_lean_pose(L, squash=1.0), "squash"),
    (lambda L, g: squash_lean_pose(L, lean=np.inf), "lean"),
    (lambda L, g: squash_lean_pose(L, along="t", toward="t"), "toward"),
    (lambda L, g: squash_lean_pose(L, along="y"), "along"),
])
def test_bad_input_names_the_parameter(lattice, make, word):
    with pytest.raises(ValueError, match=word):
        make(lattice, lattice.grid)


def test_points_bound_to_another_lattice_are_refused(lattice, poses):
    keyed = KeyedLattice(lattice, [0.0, 1.0], poses[:2])
    other = Lattice((0.0, 0.0, 0.0), np.eye(3), (3, 4, 3)).bind([[0.5, 0.5, 0.5]])
    with pytest.raises(ValueError, match="points"):
        keyed.deform(other, 0.5)
