"""Tests for sandbox.deformation.meshes: the flat grid's vertices and triangles against their
closed form, the folded strip's sheets and fold, the closed lips' doubled slit, that each
mesh is one consistently oriented piece, and bad input.
"""

import math
from collections import Counter

import numpy as np
import pytest

from sandbox.deformation import meshes
from sandbox.deformation.local import surface_distances
from sandbox.deformation.meshes import closed_lips, folded_strip, grid_mesh

TOL = 1e-12


def normals(mesh):
    """Unnormalised triangle normals (p1 - p0) x (p2 - p0): twice the area, along the normal."""
    p = mesh.vertices[mesh.faces]
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


def assert_oriented_surface(mesh):
    """Every side is used by one or two triangles, and a shared side runs opposite ways in the
    two (the triangles agree on their orientation); every vertex is in a triangle."""
    directed = Counter()
    for a, b, c in mesh.faces.tolist():
        for side in ((a, b), (b, c), (c, a)):
            directed[side] += 1
    assert max(directed.values()) == 1  # a side used twice the same way would flip a triangle
    undirected = Counter(tuple(sorted(side)) for side in directed)
    assert max(undirected.values()) <= 2
    assert set(mesh.faces.ravel()) == set(range(len(mesh.vertices)))
    assert mesh.sheet.shape == (len(mesh.vertices),)
    assert np.isfinite(surface_distances(mesh.vertices, mesh.faces, 0)).all()  # one piece


# -- the grid ---------------------------------------------------------------------------------

def test_grid_vertices_and_triangles_follow_the_closed_form():
    rows, cols, dx, dy = 4, 5, 0.3, 0.7
    mesh = grid_mesh((rows, cols), (dx, dy))
    r, c = np.divmod(np.arange(rows * cols), cols)
    np.testing.assert_allclose(mesh.vertices, np.c_[c * dx, r * dy, np.zeros(rows * cols)],
                               atol=TOL)
    assert mesh.faces.shape == (2 * (rows - 1) * (cols - 1), 3)
    np.testing.assert_allclose(normals(mesh), [[0, 0, dx * dy]] * len(mesh.faces), atol=TOL)
    # both triangles of a cell hold its diagonal from (r, c) to (r + 1, c + 1)
    for diagonal in (mesh.faces[0::2, [0, 2]], mesh.faces[1::2, [0, 1]]):
        assert (diagonal[:, 1] - diagonal[:, 0] == cols + 1).all()
    assert_oriented_surface(mesh)
    assert (mesh.sheet == 0).all()


# -- the folded strip -----------------------------------------------------------------------

def test_folded_strip_sheets_lie_gap_apart_and_the_fold_is_a_half_circle():
    length, width, gap = 2.0, 0.5, 0.1
    strip = folded_strip(length, width, gap, cells=20)
    v, sheet = strip.vertices, strip.sheet
    lower, upper, fold = v[sheet == 0], v[sheet == 1], v[sheet == -1]
    np.testing.assert_allclose(lower[:, 1], 0.0, atol=TOL)
    np.testing.assert_allclose(upper[:, 1], gap, atol=TOL)
    assert lower[:, 0].min() == 0.0 and lower[:, 0].max() == pytest.approx(length)
    np.testing.assert_allclose(np.sort(upper[:, 0]), np.sort(lower[:, 0]), atol=TOL)
    np.testing.assert_allclose(np.hypot(fold[:, 0] - length, fold[:, 1] - gap / 2), gap / 2,
                               atol=TOL)
    assert (fold[:, 0] > length).all()
    assert v[:, 2].min() == 0.0 and v[:, 2].max() == pytest.approx(width)
    assert_oriented_surface(strip)


def test_folded_strip_faces_point_out_of_the_fold():
    strip = folded_strip(cells=10)
    n = normals(strip)
    first = strip.sheet[strip.faces]
    assert (n[(first == 0).all(axis=1), 1] < 0).all()  # the lower sheet faces down
    assert (n[(first == 1).all(axis=1), 1] > 0).all()  # the upper sheet faces up


def test_over_the_surface_the_sheets_are_round_the_fold_apart():
    length, gap = 2.0, 0.1
    strip = folded_strip(length, 0.5, gap, cells=20)
    v = strip.vertices
    tip = length + gap / 2
    assert v[:, 0].max() == pytest.approx(tip)  # a row of vertices at the tip of the fold
    lower = np.flatnonzero(strip.sheet == 0)
    for seed in lower[::7]:
        above = np.flatnonzero(np.all(np.abs(v - v[seed] - [0, gap, 0]) < 1e-9, axis=1))
        assert above.size == 1 and strip.sheet[above[0]] == 1
        d = surface_distances(v, strip.faces, int(seed))[above[0]]
        assert d >= 2 * (tip - v[seed, 0]) - TOL  # every path crosses the tip: out and back


# -- the closed lips ------------------------------------------------------------------------

def test_closed_lips_double_the_slit_and_meet_at_the_corners():
    mouth, gap, cells = 0.6, 0.02, 10
    lips = closed_lips(half_width=1.0, half_height=0.6, mouth=mouth, gap=gap, pout=0.0,
                       cells=cells)
    v, sheet = lips.vertices, lips.sheet
    step = 1.0 / cells
    on_slit = np.abs(np.abs(v[:, 1]) - gap / 2) < TOL
    slit_x = np.arange(-5, 6) * step
    np.testing.assert_allclose(np.sort(v[on_slit & (sheet == 0), 0]), slit_x, atol=TOL)
    np.testing.assert_allclose(np.sort(v[on_slit & (sheet == 1), 0]), slit_x, atol=TOL)
    np.testing.assert_allclose(v[on_slit & (sheet == 0), 1], -gap / 2, atol=TOL)
    np.testing.assert_allclose(v[on_slit & (sheet == 1), 1], gap / 2, atol=TOL)
    corners = v[sheet == -1]
    assert np.allclose(corners[:, 1], 0.0)
    assert np.isclose(np.abs(corners[:, 0]), mouth).sum() == 2
    assert len(v) == 21 * 13 + 11
    n = normals(lips)
    assert (n[:, 2] > 0).all()  # flat, every triangle facing +z
    off_slit = (np.abs(v[lips.faces][:, :, 1]) > gap).all(axis=1)
    np.testing.assert_allclose(n[off_slit], [[0, 0, step * step]] * off_slit.sum(), atol=TOL)
    assert_oriented_surface(lips)


def test_the_lips_touch_only_through_the_corners():
    lips = closed_lips(mouth=0.6, gap=0.0, pout=0.1, cells=20)
    v = lips.vertices
    lower = np.flatnonzero((lips.sheet == 0) & (v[:, 1] == 0))
    upper = np.flatnonzero((lips.sheet == 1) & (v[:, 1] == 0))
    d = surface_distances(v, lips.faces, lower)
    for row, i in zip(d, lower, strict=True):
        twin = upper[np.argmin(np.linalg.norm(v[upper] - v[i], axis=1))]
        assert np.linalg.norm(v[twin] - v[i]) == 0.0  # closed: the same point in space
        assert row[twin] >= 2 * (0.6 - abs(v[i, 0])) - TOL  # but round a corner over the skin
    above = lips.faces[(v[lips.faces][:, :, 1] > 0).any(axis=1)]
    below = lips.faces[(v[lips.faces][:, :, 1] < 0).any(axis=1)]
    assert not set(above.ravel()) & set(lower)
    assert not set(below.ravel()) & set(upper)


def test_the_lips_pout_towards_the_viewer():
    lips = closed_lips(pout=0.2, gap=0.0)
    assert lips.vertices[:, 2].max() == pytest.approx(0.2)
    assert lips.vertices[:, 2].min() == 0.0


# -- bad input ------------------------------------------------------------------------------

@pytest.mark.parametrize("call, name", [
    (lambda: grid_mesh((1, 4)), "shape[0]"),
    (lambda: grid_mesh((4, 2.5)), "shape[1]"),
    (lambda: grid_mesh((4,)), "shape"),
    (lambda: grid_mesh((3, 3), (0.0, 1.0)), "spacing[0]"),
    (lambda: grid_mesh((3, 3), (1.0, math.nan)), "spacing[1]"),
    (lambda: folded_strip(gap=0.0), "gap"),
    (lambda: folded_strip(length=-1.0), "length"),
    (lambda: folded_strip(width=math.inf), "width"),
    (lambda: folded_strip(cells=0), "cells"),
    (lambda: closed_lips(mouth=1.0), "mouth"),
    (lambda: closed_lips(mouth=0.01), "mouth"),
    (lambda: closed_lips(gap=-0.1), "gap"),
    (lambda: closed_lips(pout=math.nan), "pout"),
    (lambda: closed_lips(cells=1), "cells"),
])
def test_bad_sizes_are_refused_by_name(call, name):
    with pytest.raises(ValueError, match=f"`{name}`".replace("[", r"\[").replace("]", r"\]")):
        call()


def test_the_vertex_limit_is_guarded(monkeypatch):
    monkeypatch.setattr(meshes, "MAX_MESH_VERTICES", 100)
    grid_mesh((10, 10))
    for call in (lambda: grid_mesh((10, 11)), lambda: folded_strip(cells=40),
                 lambda: closed_lips(cells=20)):
        with pytest.raises(ValueError, match="MAX_MESH_VERTICES"):
            call()
