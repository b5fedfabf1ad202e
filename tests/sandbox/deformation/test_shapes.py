"""Tests for sandbox.deformation.shapes: the bar, the cylinder and the arm are closed,
outward-facing surfaces of the right size, standing on the floor along y with vertices evenly
along the axis, and bad sizes are refused."""

import math
import re
from collections import Counter

import numpy as np
import pytest

from sandbox.deformation import SolidMesh, arm_mesh, bar_mesh, bend, cylinder_mesh, twist
from sandbox.deformation import meshes as meshes_module
from sandbox.kinematics import tube_arm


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
        (lambda: arm_mesh(lengths=(0.7, -0.6, 0.2)), "lengths"),
        (lambda: arm_mesh(lengths=(0.7, 0.6)), "lengths"),
        (lambda: arm_mesh(radius=0.0), "radius"),
        (lambda: arm_mesh(radius=float("nan")), "radius"),
        (lambda: arm_mesh(sides=2), "sides"),
        (lambda: arm_mesh(spacing=-0.1), "spacing"),
        (lambda: arm_mesh(hand_depth=0.0), "hand_depth"),
        (lambda: arm_mesh(hand_depth=1.5), "hand_depth"),
        (lambda: arm_mesh(hand_depth=float("nan")), "hand_depth"),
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
    with pytest.raises(ValueError, match=r"`spacing and sides`.*limit 100"):
        arm_mesh()
    monkeypatch.setattr(meshes_module, "MAX_MESH_VERTICES", 1000)
    assert bar_mesh(cells=(4, 16, 4)).vertices.shape[0] == 290


# -- the arm: a character part -----------------------------------------------------------------

@pytest.mark.parametrize(
    "lengths, radius, sides, spacing",
    [((0.72, 0.64, 0.24), 0.12, 24, 0.04), ((0.3, 0.27, 0.1), 0.05, 3, 0.2),
     ((1.0, 0.5, 0.5), 0.2, 7, 0.1)],
)
def test_the_arm_is_a_closed_outward_tube_standing_on_the_floor_along_y(
    lengths, radius, sides, spacing
):
    arm = arm_mesh(lengths, radius, sides, spacing, hand_depth=1.0)  # chapter 07's round hand
    height = sum(lengths)
    n_rings = sum(math.ceil(length / spacing) for length in lengths) + 1
    assert arm.vertices.shape == (n_rings * sides + 2, 3)
    assert arm.faces.shape == (2 * sides * n_rings, 3)
    assert arm.faces.dtype.kind == "i"
    assert arm.faces.min() == 0 and arm.faces.max() == arm.vertices.shape[0] - 1
    assert_closed_and_oriented(arm)
    n_edges = len(directed_edges(arm.faces)) // 2
    assert arm.vertices.shape[0] - n_edges + arm.faces.shape[0] == 2
    # the foot on the floor, the hand at the top, the cap centres on the y axis
    assert arm.vertices[:, 1].min() == 0.0
    assert arm.vertices[:, 1].max() == pytest.approx(height, rel=1e-15)
    np.testing.assert_allclose(arm.vertices[-2:], [[0.0, 0.0, 0.0], [0.0, height, 0.0]],
                               atol=1e-15)
    ring = arm.vertices[:-2]
    np.testing.assert_allclose(np.hypot(ring[:, 0], ring[:, 2]), radius, rtol=1e-14)
    # rings on the floor, at the elbow, at the wrist and at the top
    heights = np.unique(ring[:, 1].round(12))
    for y in (0.0, lengths[0], lengths[0] + lengths[1], height):
        assert np.abs(heights - y).min() < 1e-12
    assert np.diff(heights).max() <= spacing + 1e-12
    # outward triangles: the volume of the inscribed prism, positive
    polygon_area = 0.5 * sides * radius**2 * math.sin(2 * math.pi / sides)
    assert signed_volume(arm) == pytest.approx(polygon_area * height, rel=1e-12)


def test_the_arm_is_chapter_07s_tube_turned_a_quarter_turn_about_z():
    arm, tube = arm_mesh(hand_depth=1.0), tube_arm((0.72, 0.64, 0.24), 0.12, 24, 0.04)
    x, y, z = tube.rest_vertices.T
    np.testing.assert_array_equal(arm.vertices, np.c_[-y, x, z])
    np.testing.assert_array_equal(arm.faces, tube.faces)
    np.testing.assert_array_equal(arm_mesh().faces, tube.faces)
    # the default keeps chapter 07's proportions (0.30, 0.27, 0.10, radius 0.05) at height 1.6
    np.testing.assert_allclose(np.array([0.72, 0.64, 0.24, 0.12]) / 1.6,
                               np.array([0.30, 0.27, 0.10, 0.05]) / 0.67, atol=0.003)


def smoothstep_oracle(t):
    t = min(max(t, 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


@pytest.mark.parametrize("depth", [0.4, 0.25, 1.0])
def test_the_hand_is_flattened_across_z_from_the_wrist_to_its_middle(depth):
    round_arm, arm = arm_mesh(hand_depth=1.0), arm_mesh(hand_depth=depth)
    wrist, hand = 0.72 + 0.64, 0.24
    # only z changes, by sigma(y) = 1 - (1 - d) smoothstep((y - wrist) / (hand / 2))
    np.testing.assert_array_equal(arm.vertices[:, :2], round_arm.vertices[:, :2])
    sigma = np.array([1.0 - (1.0 - depth) * smoothstep_oracle((y - wrist) / (hand / 2))
                      for y in round_arm.vertices[:, 1]])
    np.testing.assert_allclose(arm.vertices[:, 2], sigma * round_arm.vertices[:, 2],
                               rtol=1e-14, atol=1e-16)
    below = arm.vertices[:-2, 1] <= wrist + 1e-12
    np.testing.assert_allclose(np.hypot(*arm.vertices[:-2][below][:, [0, 2]].T), 0.12,
                               rtol=1e-14)
    top = np.isclose(arm.vertices[:, 1], 1.6)
    assert np.abs(arm.vertices[top, 0]).max() == pytest.approx(0.12, rel=1e-14)
    assert np.abs(arm.vertices[top, 2]).max() == pytest.approx(0.12 * depth, rel=1e-2)
    assert_closed_and_oriented(arm)
    # outward: positive volume, between the flat hand's and the round arm's
    full = signed_volume(round_arm)
    assert 0 < signed_volume(arm) <= full + 1e-15
    assert signed_volume(arm) > full * (1 - (1 - depth) * hand / 1.6) - 1e-12


def test_a_twisted_arm_keeps_every_vertex_at_its_height_and_distance_from_the_axis():
    arm = arm_mesh()
    rate = 1.3  # rad per unit height
    turned = twist(arm.vertices, rate, axis="y")
    v = arm.vertices
    np.testing.assert_allclose(turned[:, 1], v[:, 1], rtol=0, atol=0)
    np.testing.assert_allclose(np.hypot(turned[:, 0], turned[:, 2]), np.hypot(v[:, 0], v[:, 2]),
                               rtol=1e-14, atol=1e-15)
    # closed form: each vertex turned about y by rate * y (z towards x)
    theta = rate * v[:, 1]
    expected = np.c_[np.cos(theta) * v[:, 0] + np.sin(theta) * v[:, 2], v[:, 1],
                     -np.sin(theta) * v[:, 0] + np.cos(theta) * v[:, 2]]
    np.testing.assert_allclose(turned, expected, atol=1e-15)
    assert signed_volume(SolidMesh(turned, arm.faces)) > 0  # still outward


def test_a_bent_arm_curls_its_axis_onto_the_circle():
    arm = arm_mesh()
    k = np.deg2rad(60.0)
    hand = bend(arm.vertices, k, axis="y")[-1]  # the top cap centre, at arc length 1.6
    np.testing.assert_allclose(hand, [0.0, np.sin(1.6 * k) / k, (1 - np.cos(1.6 * k)) / k],
                               atol=1e-12)
