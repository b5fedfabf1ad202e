"""Tests for sandbox.deformation.local: surface distances against the closed form of a flat
grid and a plain-Python Bellman-Ford relaxation, the attenuation kernels at their ends and in
between, the local pull (the seed moves by the displacement, nothing beyond the radius
moves), the folded strip and the closed lips where only the surface distance leaves the far
sheet in place, the one-call pull that finds the distances once, the limit on the size of
a many-seed distance matrix, and bad input.
"""

import math
from unittest.mock import Mock

import numpy as np
import pytest

import sandbox.deformation.local as local
from sandbox.deformation.local import (
    ATTENUATIONS,
    METRICS,
    LocalPull,
    attenuation,
    local_deform,
    local_pull,
    local_weights,
    surface_distances,
)
from sandbox.deformation.meshes import closed_lips, folded_strip, grid_mesh
from sandbox.principles.easing import smoothstep

TOL = 1e-12
KERNELS = sorted(ATTENUATIONS)


def relaxed_distances(vertices, faces, seed):
    """Oracle (Bellman-Ford): relax every side of every triangle, both ways, until no
    distance shrinks; slow, and independent of the order Dijkstra visits the vertices in."""
    sides = set()
    for tri in np.asarray(faces).tolist():
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            if a != b:
                sides |= {(a, b), (b, a)}
    dist = [math.inf] * len(vertices)
    dist[seed] = 0.0
    shrunk = True
    while shrunk:
        shrunk = False
        for a, b in sorted(sides):
            through_a = dist[a] + math.dist(vertices[a], vertices[b])
            if through_a < dist[b]:
                dist[b] = through_a
                shrunk = True
    return np.array(dist)


def bumpy_grid(rng, shape=(9, 12), jitter=0.3):
    """A unit grid with every coordinate of every vertex jittered by up to `jitter`."""
    mesh = grid_mesh(shape, (1.0, 1.0))
    v = mesh.vertices + rng.uniform(-jitter, jitter, mesh.vertices.shape)
    return v, mesh.faces


# -- surface distances: closed forms --------------------------------------------------------

def grid_closed_form(rows, cols, dx, dy, seed_r, seed_c):
    """Shortest edge path on grid_mesh: diagonals run (r, c) -> (r + 1, c + 1), so where the
    row and column offsets have the same sign min(|dr|, |dc|) diagonals replace a step of
    each; otherwise the path is the staircase |dr| dy + |dc| dx."""
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    dr, dc = np.abs(r - seed_r), np.abs(c - seed_c)
    same_sign = (r - seed_r) * (c - seed_c) > 0
    k = np.where(same_sign, np.minimum(dr, dc), 0)
    return (k * math.hypot(dx, dy) + (dr - k) * dy + (dc - k) * dx).ravel()


@pytest.mark.parametrize("spacing", [(1.0, 1.0), (0.3, 0.7), (2.0, 0.5)])
def test_on_a_flat_grid_the_distance_is_the_exact_edge_path_length(spacing):
    rows, cols = 7, 10
    mesh = grid_mesh((rows, cols), spacing)
    for seed_r, seed_c in [(0, 0), (3, 4), (6, 9), (2, 8)]:
        seed = seed_r * cols + seed_c
        got = surface_distances(mesh.vertices, mesh.faces, seed)
        np.testing.assert_allclose(got, grid_closed_form(rows, cols, *spacing, seed_r, seed_c),
                                   rtol=TOL, atol=TOL)


def test_along_a_grid_line_the_distance_is_the_straight_length():
    dx, dy = 0.25, 0.4
    mesh = grid_mesh((6, 11), (dx, dy))
    d = surface_distances(mesh.vertices, mesh.faces, 2 * 11 + 3).reshape(6, 11)
    np.testing.assert_allclose(d[2], np.abs(np.arange(11) - 3) * dx, atol=TOL)  # the row
    np.testing.assert_allclose(d[:, 3], np.abs(np.arange(6) - 2) * dy, atol=TOL)  # the column
    straight = np.linalg.norm(mesh.vertices - mesh.vertices[2 * 11 + 3], axis=1).reshape(6, 11)
    np.testing.assert_allclose(d[2], straight[2], atol=TOL)


def test_surface_distance_is_never_shorter_than_the_straight_line():
    rng = np.random.default_rng(1)
    v, faces = bumpy_grid(rng)
    v[:, 2] = rng.uniform(-1, 1, len(v))
    d = surface_distances(v, faces, range(len(v)))
    straight = np.linalg.norm(v[:, None] - v[None], axis=2)
    assert d.shape == (len(v), len(v))
    assert (d >= straight - TOL).all()
    assert (d > straight + 1e-3).any()  # and the bound is not always met with equality
    np.testing.assert_allclose(d, d.T, atol=TOL)  # the distance is symmetric


def test_against_a_plain_python_relaxation_oracle():
    rng = np.random.default_rng(2)
    for _ in range(3):
        v, faces = bumpy_grid(rng, shape=(8, 7))
        v[:, 2] = rng.normal(0, 0.5, len(v))
        seeds = rng.choice(len(v), 4, replace=False)
        got = surface_distances(v, faces, seeds)
        assert got.shape == (4, len(v))
        for row, seed in zip(got, seeds, strict=True):
            np.testing.assert_allclose(row, relaxed_distances(v, faces, int(seed)), rtol=TOL)


def test_repeated_reversed_and_degenerate_faces_change_nothing():
    """A side shared by two triangles, or listed twice, still counts its length once."""
    rng = np.random.default_rng(3)
    v, faces = bumpy_grid(rng, shape=(5, 6))
    expected = relaxed_distances(v, faces, 7)
    degenerate = np.array([[3, 3, 4], [9, 9, 9]])
    for f in (faces[:, ::-1], np.concatenate([faces, faces, degenerate])):
        np.testing.assert_allclose(surface_distances(v, f, 7), expected, rtol=TOL)


def test_one_seed_gives_a_row_and_a_sequence_gives_a_matrix():
    mesh = grid_mesh((3, 4))
    one = surface_distances(mesh.vertices, mesh.faces, np.int64(5))
    many = surface_distances(mesh.vertices, mesh.faces, [5])
    assert one.shape == (12,) and many.shape == (1, 12)
    np.testing.assert_array_equal(one, many[0])
    assert one[5] == 0.0


def test_many_seeds_beyond_the_limit_are_refused_before_any_distance_is_found(monkeypatch):
    mesh = grid_mesh((3, 4))  # 12 vertices
    search = Mock(wraps=local.dijkstra)
    monkeypatch.setattr(local, "dijkstra", search)
    monkeypatch.setattr(local, "MAX_DISTANCE_ENTRIES", 3 * 12)
    at_limit = surface_distances(mesh.vertices, mesh.faces, [0, 5, 11])
    assert at_limit.shape == (3, 12) and search.call_count == 1
    with pytest.raises(ValueError, match=(
            r"`seeds` has 4 seeds on a mesh of 12 vertices, 48 distances, more than the "
            r"limit MAX_DISTANCE_ENTRIES = 36; .*sandbox\.deformation\.local\.MAX_DISTANCE")):
        surface_distances(mesh.vertices, mesh.faces, [0, 5, 11, 2])
    assert search.call_count == 1  # refused before Dijkstra allocated anything
    monkeypatch.setattr(local, "MAX_DISTANCE_ENTRIES", 11)
    with pytest.raises(ValueError, match="`seeds` has 1 seed on a mesh of 12 vertices, 12 dis"):
        surface_distances(mesh.vertices, mesh.faces, 3)


def test_the_default_distance_limit_allows_every_seed_of_a_chapter_mesh():
    # all-pairs distances on a mesh of a few thousand vertices, as a student may ask for
    assert local.MAX_DISTANCE_ENTRIES >= 4_000 * 4_000


def test_unreachable_vertices_are_infinitely_far_and_coincident_ones_at_zero():
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0], [9, 9, 9], [0, 0, 0]]
    faces = [[0, 1, 2], [3, 4, 5], [0, 7, 1]]  # vertex 7 sits on vertex 0; 6 is in no face
    d = surface_distances(v, faces, 0)
    np.testing.assert_array_equal(d, [0, 1, 1, np.inf, np.inf, np.inf, np.inf, 0])


# -- attenuation kernels --------------------------------------------------------------------

def test_the_kernels_are_the_three_named_ones():
    assert set(ATTENUATIONS) == {"linear", "smoothstep", "gaussian"}
    assert METRICS == ("surface", "euclidean")


@pytest.mark.parametrize("kernel", KERNELS)
def test_every_kernel_is_one_at_the_seed_and_zero_from_the_radius_on(kernel):
    r = 0.7
    w = attenuation([0.0, r, r * (1 + 1e-12), 2 * r, 1e300, np.inf], r, kernel)
    np.testing.assert_array_equal(w, [1, 0, 0, 0, 0, 0])
    x = np.linspace(0, 1.5 * r, 2001)
    w = attenuation(x, r, kernel)
    assert ((0 <= w) & (w <= 1)).all()
    assert (np.diff(w) <= 0).all()  # falls with distance
    assert w[x < r].min() > 0  # and only reaches 0 at the radius
    # continuous at the rim: just inside, almost nothing is left
    assert attenuation(r * (1 - 1e-9), r, kernel) < 1e-8


def test_kernel_values_against_their_formulas():
    x = np.array([0.0, 0.1, 0.25, 0.5, 0.8, 0.999])
    r = 2.0
    np.testing.assert_allclose(attenuation(x * r, r, "linear"), 1 - x, atol=TOL)
    np.testing.assert_allclose(attenuation(x * r, r, "smoothstep"), 1 - (3 * x**2 - 2 * x**3),
                               atol=TOL)
    np.testing.assert_allclose(attenuation(x * r, r, "smoothstep"), 1 - smoothstep(x), atol=0)
    low = math.exp(-4.5)
    np.testing.assert_allclose(attenuation(x * r, r, "gaussian"),
                               (np.exp(-4.5 * x**2) - low) / (1 - low), atol=TOL)
    assert attenuation(0.5, 1.0, "smoothstep") == 0.5


def test_smoothstep_and_gaussian_kernels_are_flat_at_the_seed():
    h = 1e-6
    for kernel in ("smoothstep", "gaussian"):
        slope = (attenuation(h, 1.0, kernel) - 1.0) / h
        assert abs(slope) < 1e-4, kernel
    slope = (attenuation(1.0, 1.0, "smoothstep") - attenuation(1 - h, 1.0, "smoothstep")) / h
    assert abs(slope) < 1e-4  # smoothstep is flat at the rim too
    assert (attenuation(h, 1.0, "linear") - 1.0) / h == pytest.approx(-1.0)  # the cone is not


def test_attenuation_depends_only_on_distance_over_radius():
    x = np.random.default_rng(4).uniform(0, 1.2, 50)
    for kernel in KERNELS:
        np.testing.assert_allclose(attenuation(x, 1.0, kernel), attenuation(8 * x, 8.0, kernel),
                                   atol=TOL)
        np.testing.assert_allclose(attenuation(x, 1.0, kernel), ATTENUATIONS[kernel](x), atol=0)
    assert attenuation(np.zeros((2, 3)), 1.0).shape == (2, 3)


# -- local_deform ---------------------------------------------------------------------------

@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("kernel", KERNELS)
def test_the_seed_moves_by_the_displacement_and_far_vertices_stay(kernel, metric):
    rng = np.random.default_rng(5)
    v, faces = bumpy_grid(rng, shape=(10, 10))
    before = v.copy()
    seed, d, r = 44, np.array([0.3, -1.2, 0.7]), 2.5
    out = local_deform(v, faces, seed, d, r, kernel=kernel, metric=metric)
    np.testing.assert_array_equal(v, before)  # input untouched
    np.testing.assert_array_equal(out[seed], v[seed] + d)
    dist = (surface_distances(v, faces, seed) if metric == "surface"
            else np.linalg.norm(v - v[seed], axis=1))
    far = dist >= r
    assert far.sum() > 10 and (~far).sum() > 10
    np.testing.assert_array_equal(out[far], v[far])
    np.testing.assert_allclose(out - v, attenuation(dist, r, kernel)[:, None] * d, atol=TOL)
    pull = local_pull(v, faces, seed, d, r, kernel, metric)  # the same, with the weights
    np.testing.assert_array_equal(pull.vertices, out)
    np.testing.assert_array_equal(pull.weights, local_weights(v, faces, seed, r, kernel, metric))


def test_a_radius_shorter_than_every_edge_moves_the_seed_alone():
    """The naive pull: one vertex moved, its neighbours left behind, a spike."""
    mesh = grid_mesh((5, 5), (0.5, 0.5))
    out = local_deform(mesh.vertices, mesh.faces, 12, [0, 0, 1.0], radius=0.4)
    moved = np.flatnonzero((out != mesh.vertices).any(axis=1))
    assert moved.tolist() == [12]


def test_surface_falloff_on_a_grid_against_the_oracle():
    mesh = grid_mesh((6, 6), (1.0, 1.0))
    out = local_deform(mesh.vertices, mesh.faces, 14, [0, 0, 2.0], radius=3.0, kernel="linear")
    expected = 2.0 * np.clip(1 - relaxed_distances(mesh.vertices, mesh.faces, 14) / 3.0, 0, 1)
    np.testing.assert_allclose(out[:, 2], expected, atol=TOL)


def test_the_folded_strip_far_sheet_stays_with_surface_falloff_only():
    gap, radius = 0.1, 0.6
    strip = folded_strip(length=2.0, width=0.5, gap=gap, cells=40)
    v = strip.vertices
    lower = np.flatnonzero(strip.sheet == 0)
    seed = int(lower[np.argmin(np.linalg.norm(v[lower] - [1.0, 0.0, 0.25], axis=1))])
    d = np.array([0.0, -0.3, 0.0])
    far = strip.sheet == 1
    surface = local_deform(v, strip.faces, seed, d, radius, metric="surface")
    euclid = local_deform(v, strip.faces, seed, d, radius, metric="euclidean")
    np.testing.assert_array_equal(surface[far], v[far])
    above = np.flatnonzero(far)[np.argmin(np.linalg.norm(v[far] - (v[seed] + [0, gap, 0]),
                                                         axis=1))]
    assert np.linalg.norm(v[above] - v[seed]) == pytest.approx(gap)
    np.testing.assert_allclose(euclid[above] - v[above], attenuation(gap, radius)[None] * d,
                               atol=TOL)
    assert (euclid[far] != v[far]).any(axis=1).sum() > 10  # a whole patch is dragged along
    near = (strip.sheet == 0) & (np.linalg.norm(v - v[seed], axis=1) < radius / 2)
    assert (surface[near] != v[near]).any(axis=1).all()  # while the near sheet does follow


def test_closed_lips_the_upper_lip_stays_with_surface_falloff_only():
    lips = closed_lips(mouth=0.6, gap=0.02, cells=20)
    v = lips.vertices
    seed = int(np.flatnonzero((lips.sheet == 0) & (np.abs(v[:, 0]) < 1e-12)
                              & (np.abs(v[:, 1] + 0.01) < 1e-12))[0])
    d = np.array([0.0, -0.2, 0.0])  # open the mouth by pulling the lower lip down
    upper = lips.sheet == 1
    surface = local_deform(v, lips.faces, seed, d, radius=0.4)
    euclid = local_deform(v, lips.faces, seed, d, radius=0.4, metric="euclidean")
    np.testing.assert_array_equal(surface[upper], v[upper])
    assert (euclid[upper] != v[upper]).any(axis=1).sum() > 10
    assert np.abs(euclid[upper] - v[upper]).max() == pytest.approx(0.2 * attenuation(0.02, 0.4))


# -- bad input ------------------------------------------------------------------------------

MESH = grid_mesh((3, 3))
GOOD = dict(vertices=MESH.vertices, faces=MESH.faces, seed=4, displacement=[0, 0, 1.0],
            radius=1.0)


@pytest.mark.parametrize("name, value, message", [
    ("radius", 0.0, "positive"),
    ("radius", -1.0, "positive"),
    ("radius", np.nan, "finite"),
    ("seed", 9, "0 ... 8; got 9"),
    ("seed", -1, "0 ... 8; got -1"),
    ("seed", 1.5, "integer"),
    ("seed", True, "integer"),
    ("seed", [1, 2], "one vertex index"),
    ("displacement", [0, np.nan, 0], "finite"),
    ("displacement", [0, 1], r"\(\.\.\., 3\)"),
    ("vertices", np.where(np.arange(27).reshape(9, 3) == 4, np.nan, 1.0), "finite"),
    ("vertices", np.zeros((9, 2)), r"\(\.\.\., 3\)"),
    ("faces", [[0, 1, 9]], r"0 \.\.\. 8; got 9 at index \(0, 2\)"),
    ("faces", [[0, -1, 2]], "got -1"),
    ("faces", [[0.0, 1.0, 2.0]], "integer"),
    ("faces", [[0, 1, 2, 3]], r"shape \(m, 3\)"),
    ("kernel", "cosine", "'linear'"),
    ("metric", "geodesic", "'surface', 'euclidean'"),
])
def test_bad_input_is_refused_by_name(name, value, message):
    local_deform(**GOOD)
    with pytest.raises(ValueError, match=f"`{name}`.*{message}"):
        local_deform(**{**GOOD, name: value})


@pytest.mark.parametrize("seeds, message", [
    (9, "0 ... 8; got 9"), ([0, 12], "got 12 at index 1"), ([], "non-empty"),
    ([[0, 1]], "non-empty"), (2.0, "integer"), ("a", "integer"),
])
def test_bad_seeds_are_refused_by_name(seeds, message):
    with pytest.raises(ValueError, match=f"`seeds`.*{message}"):
        surface_distances(MESH.vertices, MESH.faces, seeds)


@pytest.mark.parametrize("distance, radius, kernel, name", [
    ([0.5, -0.1], 1.0, "linear", "distance"), ([np.nan], 1.0, "linear", "distance"),
    (["x"], 1.0, "linear", "distance"), (0.5, 0.0, "linear", "radius"),
    (0.5, np.inf, "linear", "radius"), (0.5, 1.0, "box", "kernel"),
])
def test_bad_attenuation_arguments_are_refused_by_name(distance, radius, kernel, name):
    with pytest.raises(ValueError, match=f"`{name}`"):
        attenuation(distance, radius, kernel)


@pytest.mark.parametrize("metric", ["surface", "euclidean"])
def test_the_weights_are_the_factor_of_the_pull(metric):
    strip = folded_strip(cells=12)
    v, f = strip.vertices, strip.faces
    w = local_weights(v, f, 5, 0.5, "gaussian", metric)
    moved = local_deform(v, f, 5, (0.0, 0.3, -0.1), 0.5, "gaussian", metric)
    np.testing.assert_allclose(moved - v, w[:, None] * np.array([0.0, 0.3, -0.1]), atol=1e-15)
    assert w[5] == 1.0 and w.min() >= 0.0


def test_one_pull_is_a_tuple_of_the_vertices_and_the_weights():
    pull = local_pull(**GOOD)
    assert isinstance(pull, LocalPull) and pull.vertices.shape == (9, 3)
    vertices, weights = pull  # unpacked in order
    assert vertices is pull.vertices and weights is pull.weights


@pytest.mark.parametrize("metric, searches", [("surface", 1), ("euclidean", 0)])
def test_one_pull_searches_the_mesh_once(monkeypatch, metric, searches):
    search = Mock(wraps=local.dijkstra)
    monkeypatch.setattr(local, "dijkstra", search)
    local_pull(MESH.vertices, MESH.faces, 4, (0.0, 0.0, 1.0), 1.0, metric=metric)
    assert search.call_count == searches


@pytest.mark.parametrize("name, value, message", [
    ("displacement", [0, np.nan, 0], "finite"), ("seed", 9, "0 ... 8; got 9"),
    ("vertices", np.zeros((9, 2)), r"\(\.\.\., 3\)"), ("metric", "geodesic", "'surface'"),
])
def test_one_pull_refuses_bad_input_by_name(name, value, message):
    with pytest.raises(ValueError, match=f"`{name}`.*{message}"):
        local_pull(**{**GOOD, name: value})
