"""Tests for sandbox.deformation.shapes: the bar and the cylinder are closed, outward-facing
surfaces of the right size, with vertices evenly along the axis, and bad sizes are refused."""

import math
import re
from collections import Counter

import numpy as np
import pytest

from sandbox.deformation import SolidMesh, bar_mesh, cylinder_mesh, twist
from sandbox.deformation import meshes as meshes_module


def signed_volume(mesh: SolidMesh) -> float:
    """Divergence theorem: the sum of the tetrahedra from the origin to each triangle."""
    a, b, c = (mesh.vertices[mesh.faces[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def directed_edges(faces: np.ndarray) -> Counter:
    return Counter((int(f[k]), int(f[(k + 1) % 3])) for f in faces for k in range(3))


def assert_closed_and_oriented(mesh: SolidMesh) -> None:
    """Every directed edge appears once and its reverse once: a closed, consistent surface."""
    edges = directed_edges(mesh.faces)
    assert max(edges.values()) == 1
    assert all((b, a) in edges for a, b in edges)
    # every vertex is used, no triangle is degenerate
    assert np.array_equal(np.unique(mesh.faces), np.arange(mesh.vertices.shape[0]))
    a, b, c = (mesh.vertices[mesh.faces[:, k]] for k in range(3))
    assert np.linalg.norm(np.cross(b - a, c - a), axis=1).min() > 1e-9


@pytest.mark.parametrize(
    "size, cells",
    [((0.4, 1.6, 0.4), (4, 16, 4)), ((1.0, 2.0, 3.0), (1, 1, 1)), ((0.3, 0.7, 1.1), (2, 5, 3))],
)
def test_bar_is_a_closed_box_of_the_given_size(size, cells):
    bar = bar_mesh(size, cells)
    a, b, c = cells
    n_pairs = a * b + b * c + c * a
    assert bar.vertices.shape == (2 * n_pairs + 2, 3)
    assert bar.faces.shape == (4 * n_pairs, 3)
    assert_closed_and_oriented(bar)
    # Euler characteristic of a sphere-like surface: V - E + F = 2
    n_edges = len(directed_edges(bar.faces)) // 2
    assert bar.vertices.shape[0] - n_edges + bar.faces.shape[0] == 2
    w, h, d = size
    np.testing.assert_allclose(bar.vertices.min(axis=0), [-w / 2, 0.0, -d / 2], atol=1e-15)
    np.testing.assert_allclose(bar.vertices.max(axis=0), [w / 2, h, d / 2], atol=1e-15)
    # outward triangles: a positive signed volume equal to the box's
    assert signed_volume(bar) == pytest.approx(w * h * d, rel=1e-12)


def test_bar_vertices_lie_on_the_box_surface_at_the_cell_corners():
    bar = bar_mesh((1.0, 2.0, 1.0), (2, 4, 2))
    v = bar.vertices
    on_side = (
        np.isclose(np.abs(v[:, 0]), 0.5)
        | np.isclose(np.abs(v[:, 2]), 0.5)
        | np.isclose(v[:, 1], 0.0)
        | np.isclose(v[:, 1], 2.0)
    )
    assert on_side.all()
    np.testing.assert_allclose(np.unique(v[:, 1]), np.linspace(0.0, 2.0, 5), atol=1e-15)
    np.testing.assert_allclose(np.unique(v[:, 0]), [-0.5, 0.0, 0.5], atol=1e-15)
    # no vertex twice (the sides share their edges)
    assert np.unique(v.round(12), axis=0).shape[0] == v.shape[0]


@pytest.mark.parametrize("segments, rings", [(24, 16), (3, 1), (7, 2)])
def test_cylinder_is_closed_and_its_volume_is_the_inscribed_prism(segments, rings):
    radius, height = 0.3, 1.4
    tube = cylinder_mesh(radius, height, segments, rings)
    assert tube.vertices.shape == (segments * (rings + 1) + 2, 3)
    assert tube.faces.shape == (2 * segments * (rings + 1), 3)
    assert_closed_and_oriented(tube)
    polygon_area = 0.5 * segments * radius**2 * math.sin(2 * math.pi / segments)
    assert signed_volume(tube) == pytest.approx(polygon_area * height, rel=1e-12)


def test_cylinder_side_vertices_are_on_the_circle_at_the_documented_angles():
    tube = cylinder_mesh(radius=0.5, height=2.0, segments=8, rings=4)
    side = tube.vertices[:-2]
    np.testing.assert_allclose(np.hypot(side[:, 0], side[:, 2]), 0.5, rtol=1e-14)
    phi = 2 * np.pi * 3 / 8
    np.testing.assert_allclose(
        side[2 * 8 + 3], [0.5 * np.cos(phi), 1.0, -0.5 * np.sin(phi)], atol=1e-15
    )
    np.testing.assert_allclose(tube.vertices[-2:], [[0, 0, 0], [0, 2.0, 0]])


def test_a_twisted_bar_keeps_each_slice_at_its_height_and_turns_it():
    # the builders give the deformers vertices all along the axis
    bar = bar_mesh((0.4, 1.0, 0.4), (2, 10, 2))
    turned = twist(bar.vertices, np.pi / 2, axis="y")
    np.testing.assert_allclose(turned[:, 1], bar.vertices[:, 1])
    top = np.isclose(bar.vertices[:, 1], 1.0)
    corner = top & np.isclose(bar.vertices[:, 0], 0.2) & np.isclose(bar.vertices[:, 2], 0.2)
    # a quarter turn about y (z towards x) at the top: (x, z) = (0.2, 0.2) -> (0.2, -0.2)
    np.testing.assert_allclose(turned[corner][0], [0.2, 1.0, -0.2], atol=1e-12)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: bar_mesh((0.0, 1.0, 1.0)), "size[0]"),
        (lambda: bar_mesh((1.0, float("nan"), 1.0)), "size[1]"),
        (lambda: bar_mesh((1.0, 1.0)), "size"),
        (lambda: bar_mesh(cells=(1, 0, 1)), "cells[1]"),
        (lambda: bar_mesh(cells=(1, 2.5, 1)), "cells[1]"),
        (lambda: bar_mesh(cells="abc"), "cells"),
        (lambda: cylinder_mesh(radius=-1.0), "radius"),
        (lambda: cylinder_mesh(height=float("inf")), "height"),
        (lambda: cylinder_mesh(segments=2), "segments"),
        (lambda: cylinder_mesh(rings=0), "rings"),
    ],
)
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=rf"`{re.escape(name)}`"):
        call()


def test_the_vertex_limit_is_enforced_and_can_be_raised(monkeypatch):
    monkeypatch.setattr(meshes_module, "MAX_MESH_VERTICES", 100)
    with pytest.raises(ValueError, match=r"`cells`.*limit 100"):
        bar_mesh(cells=(4, 16, 4))
    with pytest.raises(ValueError, match=r"`segments and rings`.*limit 100"):
        cylinder_mesh(segments=24, rings=16)
    monkeypatch.setattr(meshes_module, "MAX_MESH_VERTICES", 1000)
    assert bar_mesh(cells=(4, 16, 4)).vertices.shape[0] == 290
