"""Tests for sandbox.mesh_normals: closed forms (a sphere's normals are its normalised
positions, a flat grid's the normal of its plane, an area-weighted sum at one vertex), the
winding convention, degenerate vertices, independence of the mesh's size, a slow loop as
oracle, and bad input by name."""

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

from sandbox.deformation.meshes import grid_mesh
from sandbox.mesh_normals import check_faces, mesh_scale, vertex_normals

TOL = 1e-12
TETRA = np.array([[0.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
TETRA_FACES = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]  # counter-clockwise from outside


def icosahedron():
    """The regular icosahedron on the unit sphere, faces counter-clockwise from outside."""
    g = (1 + 5**0.5) / 2
    v = np.array([[-1, g, 0], [1, g, 0], [-1, -g, 0], [1, -g, 0], [0, -1, g], [0, 1, g],
                  [0, -1, -g], [0, 1, -g], [g, 0, -1], [g, 0, 1], [-g, 0, -1], [-g, 0, 1]])
    f = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9],
                  [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2],
                  [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
                  [8, 6, 7], [9, 8, 1]])
    return v / np.linalg.norm(v, axis=1, keepdims=True), f


def subdivided(v, f):
    """Each triangle cut into four at its sides' midpoints, pushed out onto the unit sphere."""
    points, middle, out = list(v), {}, []

    def mid(a, b):
        key = (min(a, b), max(a, b))
        if key not in middle:
            m = (v[a] + v[b]) / 2
            points.append(m / np.linalg.norm(m))
            middle[key] = len(points) - 1
        return middle[key]

    for a, b, c in f:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        out += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
    return np.array(points), np.array(out)


def slow_normals(v, faces):
    """Oracle: the cross product of every triangle added to each of its corners, one by one."""
    total = np.zeros_like(v)
    for a, b, c in faces:
        n = np.cross(v[b] - v[a], v[c] - v[a])
        for i in (a, b, c):
            total[i] += n
    out = np.zeros_like(v)
    for i, n in enumerate(total):
        if np.linalg.norm(n) > 0:
            out[i] = n / np.linalg.norm(n)
    return out


# -- closed forms -----------------------------------------------------------------------------

def test_on_the_icosahedron_and_its_first_subdivision_the_normals_are_the_positions():
    # every vertex lies on an axis of symmetry of the mesh: its normal is exactly radial
    v, f = icosahedron()
    for _ in range(2):
        np.testing.assert_allclose(vertex_normals(v, f), v, atol=TOL)
        v, f = subdivided(v, f)


def test_on_a_finer_sphere_the_normals_tend_to_the_positions():
    # beyond the first subdivision the vertices are no longer all symmetric; the error is
    # first order in the edge length (the valences differ), so it halves with each step
    v, f = subdivided(*icosahedron())
    errors = []
    for _ in range(3):
        v, f = subdivided(v, f)
        errors.append(np.abs(vertex_normals(v, f) - v).max())
    assert errors[0] < 0.021
    assert all(0.45 < b / a < 0.56 for a, b in zip(errors, errors[1:], strict=False))


def test_on_a_random_hull_of_the_sphere_the_normals_are_nearly_radial():
    rng = np.random.default_rng(3)
    p = rng.normal(size=(300, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    tri = ConvexHull(p).simplices.copy()
    cross = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
    inward = np.einsum("ij,ij->i", cross, p[tri].mean(axis=1)) < 0
    tri[inward] = tri[inward][:, ::-1]
    n = vertex_normals(p, tri)
    assert np.min(np.einsum("ij,ij->i", n, p)) > 0.97  # 300 points: triangles about 0.2 across
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=TOL)


@pytest.mark.parametrize("seed", range(4))
def test_a_flat_grid_anywhere_has_the_normal_of_its_plane(seed):
    rng = np.random.default_rng(seed)
    mesh = grid_mesh((6, 7), (0.3, 0.2))  # in the plane z = 0, counter-clockwise from +z
    flat = mesh.vertices.copy()
    flat[:, :2] += rng.uniform(-0.05, 0.05, (flat.shape[0], 2))  # irregular, still flat
    np.testing.assert_allclose(vertex_normals(flat, mesh.faces),
                               np.tile([0.0, 0.0, 1.0], (flat.shape[0], 1)), atol=TOL)
    R = Rotation.random(random_state=seed).as_matrix()
    moved = flat @ R.T + rng.normal(size=3)
    np.testing.assert_allclose(vertex_normals(moved, mesh.faces),
                               np.tile(R[:, 2], (flat.shape[0], 1)), atol=TOL)


def test_reversing_the_winding_flips_every_normal():
    v, f = subdivided(*subdivided(*icosahedron()))
    np.testing.assert_allclose(vertex_normals(v, f[:, ::-1]), -vertex_normals(v, f), atol=TOL)
    # the corner of the tetrahedron at the origin faces away from it, along -(1, 1, 1); the
    # apex (0, 0, 1) sums the cross products (1, 1, 1), (0, -1, 0), (-1, 0, 0)
    outward = vertex_normals(TETRA, TETRA_FACES)
    np.testing.assert_allclose(outward[[0, 3]], [-np.ones(3) / np.sqrt(3), [0, 0, 1]], atol=TOL)
    inward = vertex_normals(TETRA, np.array(TETRA_FACES)[:, ::-1])
    np.testing.assert_allclose(inward, -outward, atol=TOL)


def test_the_triangles_are_weighted_by_their_areas():
    # a triangle of area 2 facing +z and one of area 1/2 facing +y share vertex 0:
    # the cross products (0, 0, 4) and (0, 1, 0) add up; an unweighted mean would give
    # (0, 1, 1) / sqrt(2)
    v = [[0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 1], [1, 0, 0]]
    n = vertex_normals(v, [[0, 1, 2], [0, 3, 4]])
    np.testing.assert_allclose(n[0], np.array([0, 1, 4]) / np.sqrt(17), atol=TOL)
    np.testing.assert_allclose(n[[1, 2, 3, 4]], [[0, 0, 1], [0, 0, 1], [0, 1, 0], [0, 1, 0]],
                               atol=TOL)


def test_a_degenerate_vertex_has_the_zero_normal():
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5], [2, 0, 0], [3, 0, 0], [4, 0, 0],
         [0, 0, 3], [1, 0, 3], [0, 1, 3]]
    faces = [[0, 1, 2],  # a proper triangle
             [4, 5, 6],  # collinear corners: no area
             [7, 8, 9], [7, 9, 8]]  # the same triangle both ways: the normals cancel
    n = vertex_normals(v, faces)
    np.testing.assert_allclose(n[:3], np.tile([0, 0, 1.0], (3, 1)), atol=TOL)
    np.testing.assert_array_equal(n[3:], np.zeros((7, 3)))  # vertex 3 is in no triangle


def test_against_a_slow_loop_on_random_triangles():
    rng = np.random.default_rng(4)
    v = rng.normal(size=(30, 3))
    tri = rng.integers(0, 30, size=(50, 3))
    tri = tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])]
    np.testing.assert_allclose(vertex_normals(v, tri), slow_normals(v, tri), atol=TOL)


@given(st.integers(-300, 300))
@example(-300)
@example(300)
def test_the_normals_do_not_depend_on_the_size_of_the_mesh(exponent):
    scale = 10.0**exponent
    np.testing.assert_allclose(vertex_normals(TETRA * scale, TETRA_FACES),
                               vertex_normals(TETRA, TETRA_FACES), atol=TOL)


def test_the_input_is_not_changed():
    v, f = icosahedron()
    before = v.copy()
    vertex_normals(v, f)
    np.testing.assert_array_equal(v, before)


# -- the shared checks ------------------------------------------------------------------------

def test_mesh_scale_is_the_largest_coordinate_and_one_for_nothing():
    assert mesh_scale(np.array([[1.0, -4.0, 2.0], [0.5, 3.0, -1.0]])) == 4.0
    assert mesh_scale(np.zeros((0, 3))) == 1.0 and mesh_scale(np.zeros((2, 3))) == 1.0


def test_check_faces_passes_triangles_through_and_allows_none():
    np.testing.assert_array_equal(check_faces([[0, 1, 2], [2, 1, 3]], 4), [[0, 1, 2], [2, 1, 3]])
    assert check_faces(np.zeros((0, 3), int), 0).shape == (0, 3)


@pytest.mark.parametrize("vertices, faces, name, message", [
    (TETRA[:, :2], TETRA_FACES, "vertices", r"3"),
    (np.where(TETRA == 1, np.nan, TETRA), TETRA_FACES, "vertices", "finite"),
    (TETRA * (1 + 2j), TETRA_FACES, "vertices", ""),
    (TETRA * np.complex128(1 + 0j), TETRA_FACES, "vertices", ""),
    (TETRA, [[0, 1, 2, 3]], "faces", r"shape \(F, 3\)"),
    (TETRA, [[0.0, 1.0, 2.0]], "faces", "integer"),
    (TETRA, [[0, 1, 4]], "faces", r"0\.\.3; got indices 0\.\.4"),
    (TETRA, [[-1, 1, 2]], "faces", r"got indices -1\.\.2"),
])
def test_bad_input_is_refused_by_name(vertices, faces, name, message):
    with pytest.raises(ValueError, match=f"`{name}`.*{message}"):
        vertex_normals(vertices, faces)
