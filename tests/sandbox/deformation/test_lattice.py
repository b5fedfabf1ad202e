"""Tests for sandbox.deformation.lattice: free-form deformation against closed forms (identity,
affine maps, the bulge's displacement), a slow triple loop over the Bernstein sum, finite
differences of the continuity at the lattice's boundary, the bound (precomputed) evaluation,
and bad input.
"""

import math

import numpy as np
import pytest

from sandbox.deformation.lattice import (
    MAX_CONTROL_POINTS,
    BoundPoints,
    Lattice,
    bernstein,
    travelling_bulge,
)

TOL = 1e-12


def random_lattice(rng, shape=None):
    """A slanted lattice of edges about 1-2 long near the origin (well conditioned)."""
    axes = np.diag(rng.uniform(1.0, 2.0, 3)) + rng.uniform(-0.3, 0.3, (3, 3))
    shape = tuple(int(n) for n in rng.integers(2, 7, 3)) if shape is None else shape
    return Lattice(rng.uniform(-1, 1, 3), axes, shape)


def points_at(lattice, stu):
    """World points of local coordinates (s, t, u)."""
    return lattice.origin + np.asarray(stu) @ lattice.axes


def interior_moved(lattice, rng, scale=0.2):
    """Control points with every point off the two outer layers of each face moved at random."""
    cp = lattice.grid.copy()
    keep = np.zeros(lattice.shape, dtype=bool)
    keep[2:-2, 2:-2, 2:-2] = True
    cp[keep] += rng.normal(0.0, scale, (int(keep.sum()), 3))
    return cp


def loop_sum(lattice, stu):
    """Oracle: the chapter's triple sum for one point, term by term with math.comb."""
    s, t, u = stu
    L, M, N = (n - 1 for n in lattice.shape)
    total = np.zeros(3)
    for i in range(L + 1):
        bi = math.comb(L, i) * (1 - s) ** (L - i) * s**i
        for j in range(M + 1):
            bj = math.comb(M, j) * (1 - t) ** (M - j) * t**j
            for k in range(N + 1):
                bk = math.comb(N, k) * (1 - u) ** (N - k) * u**k
                total += bi * bj * bk * lattice.control_points[i, j, k]
    return total


def jacobian(f, x, h):
    """Central-difference Jacobian (3, 3) of f: R^3 -> R^3 at every row of x, shape (n, 3, 3)."""
    cols = []
    for c in range(3):
        e = np.zeros(3)
        e[c] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=-1)


# -- (a) closed forms ----------------------------------------------------------------------------

def test_bernstein_matches_the_binomial_formula_sums_to_one_and_reproduces_lines():
    x = np.linspace(0.0, 1.0, 11)
    for n in range(7):
        B = bernstein(n, x)
        expected = [[math.comb(n, i) * (1 - v) ** (n - i) * v**i for i in range(n + 1)] for v in x]
        np.testing.assert_allclose(B, expected, rtol=0, atol=TOL)
        np.testing.assert_allclose(B.sum(axis=-1), 1.0, rtol=0, atol=TOL)
        if n:
            np.testing.assert_allclose(B @ (np.arange(n + 1) / n), x, rtol=0, atol=TOL)
    assert bernstein(3, [[0.0, 1.0]]).shape == (1, 2, 4)
    np.testing.assert_array_equal(bernstein(3, 0.0), [1, 0, 0, 0])  # exact at the ends
    np.testing.assert_array_equal(bernstein(3, 1.0), [0, 0, 0, 1])


def test_local_coordinates_solve_x_equals_origin_plus_s_S_t_T_u_U():
    rng = np.random.default_rng(1)
    for _ in range(10):
        lattice = random_lattice(rng)
        p = rng.uniform(-3, 3, (50, 3))
        stu = lattice.local_coordinates(p)
        np.testing.assert_allclose(stu, np.linalg.solve(lattice.axes.T, (p - lattice.origin).T).T,
                                   rtol=0, atol=TOL)
        np.testing.assert_allclose(points_at(lattice, stu), p, rtol=0, atol=TOL)
    corner = Lattice([1, 2, 3], np.diag([2.0, 4.0, 8.0]), (2, 2, 2))
    np.testing.assert_allclose(corner.local_coordinates([[2, 3, 5], [3, 6, 11]]),
                               [[0.5, 0.25, 0.25], [1, 1, 1]], rtol=0, atol=TOL)


def test_the_grid_starts_as_the_control_points_and_spans_the_frame():
    lattice = Lattice([1, 0, -1], np.diag([2.0, 3.0, 4.0]), (3, 4, 2))
    assert lattice.control_points.shape == (3, 4, 2, 3) and lattice.degrees == (2, 3, 1)
    np.testing.assert_array_equal(lattice.control_points, lattice.grid)
    np.testing.assert_allclose(lattice.grid[2, 3, 1], [3, 3, 3], rtol=0, atol=TOL)
    np.testing.assert_allclose(lattice.grid[1, 1, 0], [2, 1, -1], rtol=0, atol=TOL)


def test_an_undeformed_lattice_reproduces_every_point():
    rng = np.random.default_rng(2)
    for _ in range(20):
        lattice = random_lattice(rng)
        stu = rng.uniform(-0.2, 1.2, (300, 3))
        stu[:20] = rng.integers(0, 2, (20, 3))  # corners, exactly on the boundary
        p = points_at(lattice, stu)
        np.testing.assert_allclose(lattice.deform(p), p, rtol=0, atol=TOL)
        np.testing.assert_allclose(lattice.bind(p).deform(), p, rtol=0, atol=TOL)


def test_a_lattice_moved_by_an_affine_map_moves_every_inside_point_by_that_map():
    rng = np.random.default_rng(3)
    for _ in range(20):
        lattice = random_lattice(rng)
        A, b = rng.normal(size=(3, 3)), rng.normal(size=3)
        lattice.control_points = lattice.grid @ A.T + b
        p = points_at(lattice, rng.uniform(0, 1, (200, 3)))
        np.testing.assert_allclose(lattice.deform(p), p @ A.T + b, rtol=0, atol=1e-11)


def test_points_outside_the_lattice_do_not_move():
    rng = np.random.default_rng(4)
    lattice = random_lattice(rng, (4, 4, 4))
    lattice.control_points = lattice.grid + rng.normal(0, 0.3, lattice.grid.shape)
    stu = rng.uniform(0, 1, (400, 3))
    outside = np.arange(400) % 2 == 0
    beyond = rng.uniform(1e-9, 2, 200)  # past a face by this much, on one side or the other
    stu[outside, rng.integers(0, 3, 200)] = np.where(rng.random(200) < 0.5, -beyond, 1 + beyond)
    p = points_at(lattice, stu)
    np.testing.assert_array_equal(lattice.inside(p), ~outside)
    out = lattice.deform(p)
    np.testing.assert_array_equal(out[outside], p[outside])
    assert np.abs(out[~outside] - p[~outside]).min(axis=1).max() > 1e-3  # the inside ones move


def test_one_point_of_the_bernstein_sum_matches_a_triple_loop():
    rng = np.random.default_rng(5)
    for shape in [(2, 2, 2), (3, 5, 4), (6, 2, 3)]:
        lattice = random_lattice(rng, shape)
        lattice.control_points = lattice.grid + rng.normal(0, 0.5, lattice.grid.shape)
        for stu in rng.uniform(0, 1, (5, 3)):
            got = lattice.deform(points_at(lattice, stu[None]))[0]
            np.testing.assert_allclose(got, loop_sum(lattice, stu), rtol=0, atol=TOL)


def test_the_moved_middle_layer_of_a_quadratic_lattice_lifts_by_half_at_the_middle():
    """Lifting the middle layer of a degree-2 direction by h lifts a point at s by
    2 s (1 - s) h: the Bernstein weight B_1^2(s)."""
    lattice = Lattice([0, 0, 0], np.eye(3), (3, 2, 2))
    cp = lattice.grid.copy()
    cp[1, :, :, 1] += 1.0
    lattice.control_points = cp
    s = np.linspace(0, 1, 9)
    p = np.c_[s, np.full(9, 0.3), np.full(9, 0.6)]
    np.testing.assert_allclose(lattice.deform(p) - p, np.c_[0 * s, 2 * s * (1 - s), 0 * s],
                               rtol=0, atol=TOL)


# -- (c) continuity at the boundary, by finite differences --------------------------------------

def boundary_errors(lattice, rng, delta):
    """Largest |f(x) - x| and |J(x) - I| at points a distance ``delta`` (in s, t or u) inside
    each of the six faces."""
    value, slope = 0.0, 0.0
    for d in range(3):
        for side in (0.0, 1.0):
            stu = rng.uniform(0.1, 0.9, (40, 3))
            stu[:, d] = delta if side == 0.0 else 1.0 - delta
            x = points_at(lattice, stu)
            value = max(value, float(np.abs(lattice.deform(x) - x).max()))
            J = jacobian(lattice.deform, x, h=delta / 20)
            slope = max(slope, float(np.abs(J - np.eye(3)).max()))
    return value, slope


def test_keeping_the_two_outer_layers_fixed_keeps_the_deformation_c1_at_the_boundary():
    """Outside the lattice the map is the identity (value x, Jacobian I). Inside, at a
    distance delta from a face, f(x) - x shrinks like delta^2 and J - I like delta: both the
    value and the first derivatives join the outside ones across the boundary."""
    rng = np.random.default_rng(6)
    lattice = random_lattice(rng, (6, 7, 6))
    lattice.control_points = interior_moved(lattice, rng, scale=0.3)
    v3, j3 = boundary_errors(lattice, np.random.default_rng(7), 1e-3)
    v4, j4 = boundary_errors(lattice, np.random.default_rng(7), 1e-4)
    assert v3 > 1e-7 and j3 > 1e-3  # the interior really moved: the test can see a change
    assert v4 < 0.02 * v3 and v4 < 1e-6  # ~ delta^2
    assert j4 < 0.15 * j3 and j4 < 1e-2  # ~ delta: no jump in the derivative
    outside = points_at(lattice, [[-0.01, 0.5, 0.5], [0.5, 1.01, 0.5]])
    np.testing.assert_allclose(jacobian(lattice.deform, outside, 1e-5), np.broadcast_to(
        np.eye(3), (2, 3, 3)), rtol=0, atol=1e-9)


def test_moving_a_second_layer_point_breaks_the_derivative_at_the_boundary():
    """The contrast: with a point of the second layer moved the value still joins (the face
    layer is fixed) but the Jacobian jumps by a finite amount at the face."""
    rng = np.random.default_rng(8)
    lattice = random_lattice(rng, (6, 6, 6))
    cp = lattice.grid.copy()
    cp[1, 2:4, 2:4] += [0.3, -0.2, 0.25]
    lattice.control_points = cp
    v3, j3 = boundary_errors(lattice, np.random.default_rng(9), 1e-3)
    v4, j4 = boundary_errors(lattice, np.random.default_rng(9), 1e-4)
    assert v4 < 0.2 * v3  # still continuous
    assert j4 > 0.5 * j3 and j4 > 0.05  # the slope does not tend to the identity's


# -- (d) the bound evaluation against the readable one ------------------------------------------

def test_bound_points_equal_deform_for_any_control_points():
    rng = np.random.default_rng(10)
    for _ in range(10):
        lattice = random_lattice(rng)
        p = points_at(lattice, rng.uniform(-0.3, 1.3, (500, 3)))
        bound = lattice.bind(p)
        assert isinstance(bound, BoundPoints)
        np.testing.assert_array_equal(bound.inside, lattice.inside(p))
        for _ in range(3):
            lattice.control_points = lattice.grid + rng.normal(0, 0.4, lattice.grid.shape)
            expected = lattice.deform(p)
            np.testing.assert_allclose(bound.deform(), expected, rtol=0, atol=TOL)
            # the one matrix product of the formula, with the weights formed in full
            inside = bound.weights @ lattice.control_points.reshape(-1, 3)
            np.testing.assert_allclose(inside, expected[bound.inside], rtol=0, atol=TOL)
        other = lattice.grid * 1.5
        before = lattice.control_points.copy()
        np.testing.assert_allclose(bound.deform(other), Lattice(
            lattice.origin, lattice.axes, lattice.shape).bind(p).deform(other), rtol=0, atol=TOL)
        np.testing.assert_array_equal(lattice.control_points, before)  # not changed


def test_bound_points_all_inside_and_the_weights_are_the_bernstein_products():
    rng = np.random.default_rng(11)
    lattice = random_lattice(rng, (3, 4, 2))
    stu = rng.uniform(0, 1, (30, 3))
    bound = lattice.bind(points_at(lattice, stu))
    assert bound.inside.all() and bound.weights.shape == (30, 24)
    expected = np.einsum("ni,nj,nk->nijk", bernstein(2, stu[:, 0]), bernstein(3, stu[:, 1]),
                         bernstein(1, stu[:, 2])).reshape(30, 24)
    np.testing.assert_allclose(bound.weights, expected, rtol=0, atol=TOL)
    np.testing.assert_allclose(bound.weights.sum(axis=1), 1.0, rtol=0, atol=TOL)
    lattice.control_points = lattice.grid + 0.1
    np.testing.assert_allclose(bound.deform(), points_at(lattice, stu) + 0.1, rtol=0, atol=TOL)


def test_bound_points_of_a_large_mesh_equal_deform_across_the_evaluation_blocks():
    """Thousands of points are evaluated in blocks of rows: every block, the last one short,
    agrees with the readable sum."""
    rng = np.random.default_rng(15)
    lattice = random_lattice(rng, (5, 5, 5))
    lattice.control_points = lattice.grid + rng.normal(0, 0.3, lattice.grid.shape)
    p = points_at(lattice, rng.uniform(-0.05, 1.0, (5001, 3)))
    bound = lattice.bind(p)
    assert 3000 < bound.inside.sum() < 5001
    np.testing.assert_allclose(bound.deform(), lattice.deform(p), rtol=0, atol=TOL)
    inside = p[bound.inside]
    np.testing.assert_allclose(lattice.bind(inside).deform(), lattice.deform(inside), rtol=0,
                               atol=TOL)


def test_inputs_are_not_mutated_and_arrays_handed_out_are_read_only():
    rng = np.random.default_rng(12)
    lattice = random_lattice(rng, (3, 3, 3))
    p = points_at(lattice, rng.uniform(0, 1, (10, 3)))
    p_copy, cp = p.copy(), lattice.grid + 0.1
    cp_copy = cp.copy()
    lattice.control_points = cp
    bound = lattice.bind(p)
    lattice.deform(p)
    bound.deform(cp)
    np.testing.assert_array_equal(p, p_copy)
    np.testing.assert_array_equal(cp, cp_copy)
    cp[0, 0, 0] = 99.0  # the lattice keeps its own copy
    assert lattice.control_points[0, 0, 0, 0] != 99.0
    with pytest.raises(ValueError, match="read-only"):
        lattice.control_points[0, 0, 0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        bound.points[0] = 0.0


# -- the travelling bulge ----------------------------------------------------------------------

def test_the_bulge_displacement_has_its_closed_form():
    """Along u with N + 1 layers, a point at (s, t, u) moves by
    amount * (B_2 + ... + B_{N-2})(u) * ((s - 1/2) S + (t - 1/2) T)."""
    rng = np.random.default_rng(13)
    tool = random_lattice(rng, (3, 4, 7))
    moved = travelling_bulge(tool, position=0.8, amount=0.4, along="u")
    stu = rng.uniform(0, 1, (100, 3))
    x = points_at(moved, stu)
    middle = bernstein(6, stu[:, 2])[:, 2:5].sum(axis=1)
    across = (stu[:, :1] - 0.5) * tool.axes[0] + (stu[:, 1:2] - 0.5) * tool.axes[1]
    np.testing.assert_allclose(moved.deform(x) - x, 0.4 * middle[:, None] * across,
                               rtol=0, atol=TOL)


def test_the_bulge_slides_with_position_and_keeps_its_outer_layers_on_the_grid():
    rng = np.random.default_rng(14)
    tool = random_lattice(rng, (5, 6, 4))
    edge = tool.axes[1] / np.linalg.norm(tool.axes[1])
    x = points_at(tool, rng.uniform(-0.2, 1.2, (200, 3)))
    start = travelling_bulge(tool, 0.0, 0.5, along="t")
    for position in (0.3, -1.2, 2.5):
        moved = travelling_bulge(tool, position, 0.5, along="t")
        np.testing.assert_allclose(moved.origin, tool.origin + position * edge, rtol=0, atol=TOL)
        shifted = x + position * edge
        np.testing.assert_allclose(moved.deform(shifted), start.deform(x) + position * edge,
                                   rtol=0, atol=1e-11)
        offset = moved.control_points - moved.grid
        np.testing.assert_array_equal(offset[:, [0, 1, -2, -1]], 0.0)
        assert np.abs(offset[:, 2:-2]).max() > 0.1
    np.testing.assert_allclose(travelling_bulge(tool, 1.0, 0.0, "s").deform(x), x, rtol=0,
                               atol=TOL)


def test_the_centre_line_of_the_tool_does_not_move():
    tool = Lattice([-1, -1, 0], np.diag([2.0, 2.0, 3.0]), (4, 4, 6))
    moved = travelling_bulge(tool, 1.0, 0.7)
    axis_points = np.c_[np.zeros(20), np.zeros(20), np.linspace(1, 4, 20)]
    np.testing.assert_allclose(moved.deform(axis_points), axis_points, rtol=0, atol=TOL)


# -- bad input ----------------------------------------------------------------------------------

@pytest.mark.parametrize("axes", [
    [[1, 0, 0], [0, 1, 0], [1, 1, 0]],          # in one plane
    [[1, 0, 0], [0, 0, 0], [0, 0, 1]],          # a zero edge
    [[1, 0, 0], [2, 0, 0], [0, 0, 1]],          # two parallel edges
    [[1, 0, 0], [0, 1, 0], [1, 1, 1e-12]],      # nearly flat
])
def test_axes_that_do_not_span_3d_are_refused(axes):
    with pytest.raises(ValueError, match="`axes` must span 3D"):
        Lattice([0, 0, 0], axes, (3, 3, 3))


@pytest.mark.parametrize("kwargs, pattern", [
    ({"axes": np.eye(2)}, r"`axes` must have shape \(3, 3\)"),
    ({"axes": np.eye(4)}, r"`axes` must have shape \(3, 3\)"),
    ({"axes": [[np.nan, 0, 0], [0, 1, 0], [0, 0, 1]]}, "`axes` must be finite"),
    ({"origin": [0, np.nan, 0]}, "`origin` must be finite"),
    ({"origin": [0, 0]}, "`origin`"),
    ({"shape": (1, 3, 3)}, "`shape` must hold three integers >= 2"),
    ({"shape": (3, 0, 3)}, "`shape` must hold three integers >= 2"),
    ({"shape": (3, 3)}, "`shape` must hold three integers >= 2"),
    ({"shape": (3, 3, 2.5)}, "`shape` must hold three integers >= 2"),
    ({"shape": (3, True, 3)}, "`shape` must hold three integers >= 2"),
    ({"shape": 4}, "`shape` must hold three integers >= 2"),
    ({"shape": (100, 100, 100)}, "MAX_CONTROL_POINTS"),
])
def test_bad_lattice_arguments_are_named(kwargs, pattern):
    good = {"origin": [0, 0, 0], "axes": np.eye(3), "shape": (3, 3, 3)}
    with pytest.raises(ValueError, match=pattern):
        Lattice(**{**good, **kwargs})
    assert MAX_CONTROL_POINTS < 100**3


def test_bad_control_points_and_points_are_named():
    lattice = Lattice([0, 0, 0], np.eye(3), (3, 4, 5))
    ragged = [[[[0.0, 0.0, 0.0]] * 5] * 4] * 2 + [[[[0.0, 0.0]] * 5] * 4]
    for wrong in (np.zeros((3, 4, 5)), np.zeros((4, 3, 5, 3)), np.zeros((3, 4, 5, 2)), 1.0,
                  "abc", ragged):
        with pytest.raises(ValueError, match=r"`control_points` must have shape \(3, 4, 5, 3\)"):
            lattice.control_points = wrong
        with pytest.raises(ValueError, match=r"`control_points` must have shape \(3, 4, 5, 3\)"):
            lattice.bind([[0.5, 0.5, 0.5]]).deform(wrong)
    bad = lattice.grid.copy()
    bad[1, 2, 3, 0] = np.nan
    with pytest.raises(ValueError, match=r"`control_points` must be finite; got nan at index "
                                         r"\(1, 2, 3, 0\)"):
        lattice.control_points = bad
    bad[1, 2, 3, 0] = np.inf
    with pytest.raises(ValueError, match="`control_points` must be finite"):
        lattice.control_points = bad
    np.testing.assert_array_equal(lattice.control_points, lattice.grid)  # unchanged by refusals
    for call in (lattice.deform, lattice.local_coordinates, lattice.inside, lattice.bind):
        with pytest.raises(ValueError, match="`points` must be finite"):
            call([[0.5, np.nan, 0.5]])
        with pytest.raises(ValueError, match=r"`points` must have shape \(\.\.\., 3\)"):
            call([[0.5, 0.5]])
        with pytest.raises(ValueError, match="`points` must have 2 dimension"):
            call([0.5, 0.5, 0.5])
    with pytest.raises(ValueError, match="`lattice` must be a Lattice"):
        BoundPoints("lattice", [[0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="`degree` must be an integer >= 0"):
        bernstein(-1, 0.5)
    with pytest.raises(ValueError, match="`x` must be finite"):
        bernstein(2, [0.5, np.nan])


def test_bad_bulge_arguments_are_named():
    tool = Lattice([0, 0, 0], np.eye(3), (3, 3, 5))
    with pytest.raises(ValueError, match="`lattice` must have at least 5 layers .* along 's'"):
        travelling_bulge(tool, 0.0, 0.5, along="s")
    with pytest.raises(ValueError, match="`along` must be one of 's', 't', 'u'; got 'z'"):
        travelling_bulge(tool, 0.0, 0.5, along="z")
    with pytest.raises(ValueError, match="`amount` must be greater than -1"):
        travelling_bulge(tool, 0.0, -1.0)
    with pytest.raises(ValueError, match="`amount` must be a finite real number"):
        travelling_bulge(tool, 0.0, np.nan)
    with pytest.raises(ValueError, match="`position` must be a finite real number"):
        travelling_bulge(tool, np.inf, 0.5)
    with pytest.raises(ValueError, match="`lattice` must be a Lattice"):
        travelling_bulge(np.eye(3), 0.0, 0.5)
