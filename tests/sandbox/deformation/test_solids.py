"""Tests for sandbox.deformation.solids: the sphere's vertices on the sphere, its volume against
scipy's convex hull and the closed form, a closed outward surface; the enclosing lattice
against its closed form and the FFD identity; the lattice's wireframe against a slow loop;
and bad input.
"""

import math
from collections import Counter

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from sandbox.deformation import lattice as lattice_module
from sandbox.deformation import meshes
from sandbox.deformation.shapes import cylinder_mesh
from sandbox.deformation.solids import enclosing_lattice, lattice_edges, uv_sphere

TOL = 1e-12


def signed_volume(vertices, faces):
    """Sum of the signed volumes of the tetrahedra (origin, triangle): the divergence theorem."""
    p = vertices[faces]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6)


# -- the sphere -------------------------------------------------------------------------------


@pytest.mark.parametrize("rings, segments", [(3, 3), (4, 5), (12, 24), (7, 40)])
def test_sphere_vertices_lie_on_the_sphere_at_their_latitudes(rings, segments):
    centre = np.array([0.5, -1.0, 2.0])
    ball = uv_sphere(radius=1.5, center=centre, rings=rings, segments=segments)
    n = (rings - 1) * segments
    assert ball.vertices.shape == (n + 2, 3)
    assert ball.faces.shape == (2 * n, 3)
    offsets = ball.vertices - centre
    np.testing.assert_allclose(np.linalg.norm(offsets, axis=1), 1.5, rtol=0, atol=TOL)
    np.testing.assert_allclose(offsets[n:], [[0, -1.5, 0], [0, 1.5, 0]], atol=TOL)
    # ring by ring from the south: the polar angles pi k / rings, k = rings - 1 ... 1
    theta = np.arccos(np.clip(offsets[:n, 1] / 1.5, -1, 1)).reshape(rings - 1, segments)
    expected = np.pi * np.arange(rings - 1, 0, -1) / rings
    np.testing.assert_allclose(theta, np.repeat(expected[:, None], segments, 1), atol=1e-9)


def test_sphere_is_a_closed_surface_facing_out():
    ball = uv_sphere(rings=9, segments=11)
    directed = Counter()
    for a, b, c in ball.faces.tolist():
        for side in ((a, b), (b, c), (c, a)):
            directed[side] += 1
    assert max(directed.values()) == 1
    assert all(directed[(b, a)] == 1 for a, b in directed)  # each edge once each way
    v, e, f = len(ball.vertices), len(directed) // 2, len(ball.faces)
    assert v - e + f == 2  # Euler: a sphere
    p = ball.vertices[ball.faces]
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    assert (np.einsum("ij,ij->i", normals, p.mean(axis=1)) > 0).all()


@pytest.mark.parametrize("rings, segments", [(3, 4), (10, 16), (24, 48)])
def test_sphere_volume_equals_its_convex_hull(rings, segments):
    """Every quad of two latitude rings is planar, so the mesh is the hull of its vertices."""
    ball = uv_sphere(radius=0.8, center=(0.3, 0.2, -0.1), rings=rings, segments=segments)
    hull = ConvexHull(ball.vertices)
    assert signed_volume(ball.vertices, ball.faces) == pytest.approx(hull.volume, rel=1e-12)


def test_sphere_volume_approaches_the_ball_from_below():
    ball_volume = 4 / 3 * math.pi
    volumes = [signed_volume(*uv_sphere(rings=n, segments=2 * n)) for n in (4, 8, 16, 32, 64)]
    assert all(v < ball_volume for v in volumes)
    errors = ball_volume - np.array(volumes)
    assert (np.diff(errors) < 0).all()
    # inscribed polyhedron: the error falls like h^2, a quarter per halving of the cells
    np.testing.assert_allclose(errors[1:] / errors[:-1], 0.25, atol=0.03)


def test_sphere_keeps_the_cylinder_triangles():
    ball = uv_sphere(rings=6, segments=7)
    np.testing.assert_array_equal(ball.faces, cylinder_mesh(segments=7, rings=4).faces)


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"radius": 0.0}, "radius"),
        ({"radius": np.nan}, "radius"),
        ({"center": (0, np.inf, 0)}, "center"),
        ({"center": (0, 0)}, "center"),
        ({"rings": 2}, "rings"),
        ({"rings": 4.5}, "rings"),
        ({"segments": 2}, "segments"),
    ],
)
def test_sphere_bad_input(kwargs, word):
    with pytest.raises(ValueError, match=word):
        uv_sphere(**kwargs)


def test_sphere_size_limit(monkeypatch):
    monkeypatch.setattr(meshes, "MAX_MESH_VERTICES", 100)
    uv_sphere(rings=10, segments=10)  # 92 vertices
    with pytest.raises(ValueError, match="MAX_MESH_VERTICES"):
        uv_sphere(rings=11, segments=10)


# -- the enclosing lattice ---------------------------------------------------------------------


def test_enclosing_lattice_closed_form():
    rng = np.random.default_rng(3)
    p = rng.uniform([-1, 0, 2], [3, 1, 2.5], size=(200, 3))
    lattice = enclosing_lattice(p, shape=(3, 4, 5), margin=0.2)
    low, high = p.min(axis=0), p.max(axis=0)
    pad = 0.2 * float((high - low).max())
    np.testing.assert_allclose(lattice.origin, low - pad, atol=TOL)
    np.testing.assert_allclose(lattice.axes, np.diag(high - low + 2 * pad), atol=TOL)
    assert lattice.shape == (3, 4, 5)
    stu = lattice.local_coordinates(p)
    assert (stu > 0).all() and (stu < 1).all()
    # the widest direction: its extremes sit exactly margin / (1 + 2 margin) from the faces
    widest = int(np.argmax(high - low))
    assert stu[:, widest].min() == pytest.approx(0.2 / 1.4, abs=TOL)
    assert stu[:, widest].max() == pytest.approx(1.2 / 1.4, abs=TOL)


def test_enclosing_lattice_of_a_flat_object_has_thickness():
    flat = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
    lattice = enclosing_lattice(flat, margin=0.1)
    assert lattice.axes[2, 2] == pytest.approx(0.4)
    np.testing.assert_allclose(lattice.local_coordinates(flat)[:, 2], 0.5, atol=TOL)


def test_undeformed_enclosing_lattice_reproduces_the_sphere():
    ball = uv_sphere(center=(0.0, 0.7, 0.0), rings=10, segments=20)
    lattice = enclosing_lattice(ball.vertices, shape=(4, 4, 4))
    bound = lattice.bind(ball.vertices)
    assert bound.inside.all()
    np.testing.assert_allclose(bound.deform(), ball.vertices, rtol=0, atol=TOL)


@pytest.mark.parametrize(
    "points, kwargs, word",
    [
        (np.zeros((0, 3)), {}, "points"),
        ([[1.0, 2.0, 3.0]] * 4, {}, "coincide"),
        ([[0, 0, 0], [1, np.nan, 0]], {}, "points"),
        ([[0, 0], [1, 1]], {}, "points"),
        ([[0, 0, 0], [1, 1, 1]], {"margin": 0.0}, "margin"),
        ([[0, 0, 0], [1, 1, 1]], {"margin": -1.0}, "margin"),
        ([[0, 0, 0], [1, 1, 1]], {"shape": (3, 1, 3)}, "shape"),
    ],
)
def test_enclosing_lattice_bad_input(points, kwargs, word):
    with pytest.raises(ValueError, match=word):
        enclosing_lattice(points, **kwargs)


# -- the wireframe -------------------------------------------------------------------------------


def slow_edges(shape):
    """Every pair of control points one step apart along one direction, by a plain loop."""
    L, M, N = shape
    flat = {}
    for i in range(L):
        for j in range(M):
            for k in range(N):
                flat[i, j, k] = len(flat)
    pairs = set()
    for (i, j, k), a in flat.items():
        for step in ((1, 0, 0), (0, 1, 0), (0, 0, 1)):
            b = flat.get((i + step[0], j + step[1], k + step[2]))
            if b is not None:
                pairs.add((a, b))
    return pairs


@pytest.mark.parametrize(
    "shape", [(2, 2, 2), (3, 3, 3), (4, 2, 5), (1, 3, 2), (1, 1, 1), np.array([2, 3, 2])]
)
def test_lattice_edges_against_a_loop(shape):
    edges = lattice_edges(shape)
    shape = tuple(int(n) for n in shape)
    L, M, N = (n - 1 for n in shape)
    count = L * (M + 1) * (N + 1) + (L + 1) * M * (N + 1) + (L + 1) * (M + 1) * N
    assert edges.shape == (count, 2)
    assert {tuple(e) for e in edges.tolist()} == slow_edges(shape)


def test_lattice_edges_follow_control_points_rows():
    """The flat indices are rows of control_points.reshape(-1, 3): each edge joins grid points
    one cell apart along one of S, T, U."""
    lattice = enclosing_lattice([[0, 0, 0], [1, 2, 3]], shape=(3, 4, 2))
    rows = lattice.grid.reshape(-1, 3)
    edges = lattice_edges(lattice.shape)
    steps = rows[edges[:, 1]] - rows[edges[:, 0]]
    cells = np.diag(lattice.axes) / (np.array(lattice.shape) - 1)
    for axis in range(3):
        along = np.abs(steps[:, axis]) > TOL
        np.testing.assert_allclose(steps[along, axis], cells[axis], atol=TOL)
        assert (np.count_nonzero(np.abs(steps) > TOL, axis=1) == 1).all()
    interior = (1 * 4 + 1) * 2 + 0  # control point [1, 1, 0] has 5 neighbours
    assert np.count_nonzero(edges == interior) == 5


@pytest.mark.parametrize("shape", [(2, 2), "abc", (2, 0, 2), (2, 2.5, 2), None])
def test_lattice_edges_bad_input(shape):
    with pytest.raises(ValueError, match="shape"):
        lattice_edges(shape)


def test_lattice_edges_limit(monkeypatch):
    monkeypatch.setattr(lattice_module, "MAX_CONTROL_POINTS", 26)
    with pytest.raises(ValueError, match="MAX_CONTROL_POINTS"):
        lattice_edges((3, 3, 3))
