"""Tests for sandbox.deformation.global_deform: Barr's taper, twist and bend, the non-uniform
scale, composition and the deformers bound by `deformer`, against closed forms, Barr's
piecewise bend written out, finite differences of the analytic Jacobians, scipy.integrate for
the volume of a taper, and bad input.
"""

import re
from functools import partial

import numpy as np
import pytest
from scipy import integrate

from sandbox.deformation.global_deform import (
    AXES,
    DEFORMER_KINDS,
    bend,
    compose,
    deformer,
    nonuniform_scale,
    taper,
    taper_jacobian,
    twist,
    twist_jacobian,
)

TOL = 1e-12


def cloud(seed, n=200, spread=2.0):
    return np.random.default_rng(seed).uniform(-spread, spread, (n, 3))


def central_differences(f, p, h=1e-6):
    """Oracle: J[i, :, c] = (f(p + h e_c) - f(p - h e_c)) / 2h, one column at a time."""
    J = np.empty((len(p), 3, 3))
    for c in range(3):
        step = np.zeros(3)
        step[c] = h
        J[:, :, c] = (f(p + step) - f(p - step)) / (2 * h)
    return J


def barr_bend_y(p, k, y0, y_min, y_max):
    """Oracle: Barr's (1984) global linear bend along y, towards z, with its 1/k form and its
    three cases written out point by point."""
    out = np.empty_like(p)
    for n, (x, y, z) in enumerate(p):
        y_hat = min(max(y, y_min), y_max)
        theta = k * (y_hat - y0)
        C, S = np.cos(theta), np.sin(theta)
        if y < y_min:
            extra = y - y_min
        elif y > y_max:
            extra = y - y_max
        else:
            extra = 0.0
        Y = -S * (z - 1 / k) + y0 + C * extra
        Z = C * (z - 1 / k) + 1 / k + S * extra
        out[n] = x, Y, Z
    return out


def pairwise(p):
    return np.linalg.norm(p[:, None] - p[None], axis=-1)


# -- (a) identities and closed forms ---------------------------------------------------------

@pytest.mark.parametrize("axis", AXES)
def test_zero_twist_unit_taper_zero_bend_and_unit_scale_are_the_identity(axis):
    p = cloud(0)
    np.testing.assert_array_equal(twist(p, 0.0, axis), p)
    np.testing.assert_array_equal(twist(p, lambda c: np.zeros_like(c), axis), p)
    np.testing.assert_array_equal(taper(p, 1.0, axis), p)
    np.testing.assert_array_equal(taper(p, lambda c: np.ones_like(c), axis), p)
    np.testing.assert_array_equal(nonuniform_scale(p, 1.0, axis, preserve_volume=True), p)
    np.testing.assert_allclose(bend(p, 0.0, axis=axis), p, atol=TOL, rtol=0)
    np.testing.assert_allclose(bend(p, 0.0, 0.7, (-0.5, 1.0), axis=axis), p, atol=TOL, rtol=0)
    np.testing.assert_array_equal(compose([])(p), p)


def test_twist_of_a_point_turns_it_by_rate_times_height():
    # axis z: (1, 0, z) -> (cos kz, sin kz, z); axis x turns y towards z; axis y turns z to x
    z = np.linspace(-1, 1, 9)
    p = np.c_[np.ones_like(z), np.zeros_like(z), z]
    np.testing.assert_allclose(twist(p, 0.8, "z"), np.c_[np.cos(0.8 * z), np.sin(0.8 * z), z],
                               atol=TOL)
    np.testing.assert_allclose(twist([[2.0, 0.0, 0.0]], np.pi / 4, "x"),
                               [[2.0, 0.0, 0.0]], atol=TOL)       # on the axis: stays
    np.testing.assert_allclose(twist([[2.0, 0.0, 1.0]], np.pi / 4, "x"),
                               [[2.0, -1.0, 0.0]], atol=TOL)      # z turns towards -y
    np.testing.assert_allclose(twist([[1.0, 1.0, 0.0]], np.pi / 2, "x"), [[1.0, 0.0, 1.0]],
                               atol=TOL)
    np.testing.assert_allclose(twist([[0.0, 1.0, 1.0]], np.pi / 2, "y"), [[1.0, 1.0, 0.0]],
                               atol=TOL)


def test_a_callable_twist_angle_is_the_angle_itself():
    p = cloud(1)
    theta = lambda c: 0.5 * c**2 + 0.1  # noqa: E731
    expected = p.copy()
    t = theta(p[:, 1])
    expected[:, 2] = np.cos(t) * p[:, 2] - np.sin(t) * p[:, 0]
    expected[:, 0] = np.sin(t) * p[:, 2] + np.cos(t) * p[:, 0]
    np.testing.assert_allclose(twist(p, theta, "y"), expected, atol=TOL)


@pytest.mark.parametrize("axis", AXES)
def test_twist_keeps_the_distance_to_the_axis_and_the_axis_coordinate(axis):
    p = cloud(2)
    i = AXES.index(axis)
    for angle in (1.3, lambda c: np.sin(3 * c)):
        out = twist(p, angle, axis)
        np.testing.assert_allclose(np.delete(out, i, 1) ** 2 @ [1, 1],
                                   np.delete(p, i, 1) ** 2 @ [1, 1], rtol=1e-12)
        np.testing.assert_array_equal(out[:, i], p[:, i])


def test_taper_scales_each_slice_by_its_factor():
    p = cloud(3)
    out = taper(p, lambda c: 1 + 0.25 * c, axis="x")
    r = 1 + 0.25 * p[:, 0]
    np.testing.assert_allclose(out, np.c_[p[:, 0], r * p[:, 1], r * p[:, 2]], atol=TOL)
    np.testing.assert_allclose(taper(p, 0.5, "y"), p * [0.5, 1.0, 0.5], atol=0)


def test_nonuniform_scale_keeps_volume_when_asked():
    p = cloud(4)
    np.testing.assert_allclose(nonuniform_scale(p, 2.0, "z"), p * [1, 1, 2], atol=0)
    squashed = nonuniform_scale(p, 0.25, "y", preserve_volume=True)
    np.testing.assert_allclose(squashed, p * [2.0, 0.25, 2.0], rtol=1e-15)
    # each point scaled by the factor at its own coordinate
    out = nonuniform_scale(p, lambda c: 1 + c**2, "x")
    np.testing.assert_allclose(out[:, 0], (1 + p[:, 0] ** 2) * p[:, 0], rtol=1e-15)


# -- the bend against Barr's piecewise formula ------------------------------------------------

@pytest.mark.parametrize("k, y0, region", [
    (0.8, 0.0, (-np.inf, np.inf)),
    (1.5, 0.3, (-0.5, 1.0)),
    (-0.6, -1.0, (-1.0, 0.5)),
    (2.0, 0.5, (0.5, 0.5)),          # an empty bent region: two rigid halves
])
def test_bend_matches_barrs_piecewise_formula(k, y0, region):
    p = cloud(5, spread=3.0)
    np.testing.assert_allclose(bend(p, k, y0, region), barr_bend_y(p, k, y0, *region),
                               atol=1e-12)


def test_bend_is_continuous_as_the_rate_goes_to_zero():
    """The sinc form stays accurate where Barr's 1/k form loses digits."""
    p = cloud(6)
    for k in (1e-4, 1e-8, 1e-12):
        # first order in k: y' = y - k y z, z' = z + k y^2 / 2 (inside an unbounded region)
        first = p + k * np.c_[np.zeros(len(p)), -p[:, 1] * p[:, 2], p[:, 1] ** 2 / 2]
        np.testing.assert_allclose(bend(p, k), first, rtol=0, atol=160 * k**2 + 1e-15)


def test_bend_wraps_the_axis_round_a_circle_at_its_arc_length():
    k, y0 = 0.5, 1.0
    y = np.linspace(y0, y0 + np.pi / k, 11)       # half a circle of radius 2
    p = np.c_[np.zeros_like(y), y, np.zeros_like(y)]
    out = bend(p, k, y0)
    centre = np.array([y0, 1 / k])
    np.testing.assert_allclose(np.hypot(*(out[:, 1:] - centre).T), 1 / k, rtol=1e-12)
    angles = np.arctan2(out[:, 1] - y0, -(out[:, 2] - 1 / k))
    np.testing.assert_allclose(np.unwrap(angles), k * (y - y0), atol=1e-12)


@pytest.mark.parametrize("axis, toward", [("y", None), ("y", "x"), ("x", "z"), ("z", None)])
def test_bend_keeps_the_part_below_the_region_rigid(axis, toward):
    k, region = 1.2, (0.0, 1.0)
    a = AXES.index(axis)
    p = cloud(7)
    below = p[:, a] < region[0]
    above = p[:, a] > region[1]
    # with the centre at y_min the part below does not move at all ...
    out = bend(p, k, region[0], region, axis, toward)
    np.testing.assert_allclose(out[below], p[below], atol=TOL)
    # ... and with any centre it moves as one rigid body, as does the part above
    out = bend(p, k, 0.4, region, axis, toward)
    for part in (below, above):
        assert part.sum() > 20
        np.testing.assert_allclose(pairwise(out[part]), pairwise(p[part]), atol=1e-12)
    inside = ~below & ~above
    assert not np.allclose(pairwise(out[inside]), pairwise(p[inside]), atol=1e-3)


def test_bend_towards_another_axis_is_the_same_bend_relabelled():
    p = cloud(8)
    swap = [2, 1, 0]   # x <-> z: the bend along y towards x is the default bend of swapped points
    np.testing.assert_allclose(bend(p, 0.7, 0.2, (-1, 1), "y", "x"),
                               bend(p[:, swap], 0.7, 0.2, (-1, 1), "y")[:, swap], atol=TOL)
    # the third axis (x for the default bend along y towards z) never changes
    np.testing.assert_array_equal(bend(p, 0.7, 0.2)[:, 0], p[:, 0])


# -- composition ------------------------------------------------------------------------------

def test_twist_then_bend_differs_from_bend_then_twist():
    bar = np.stack(np.meshgrid([-0.2, 0.2], np.linspace(0, 2, 9), [-0.2, 0.2]), -1).reshape(-1, 3)
    do_twist = partial(twist, angle=0.8, axis="y")
    do_bend = partial(bend, rate=0.9, center=0.0, region=(0.0, 2.0), axis="y")
    first = compose([do_twist, do_bend])(bar)
    second = compose([do_bend, do_twist])(bar)
    np.testing.assert_allclose(first, do_bend(do_twist(bar)), atol=0)   # the first goes first
    np.testing.assert_allclose(second, do_twist(do_bend(bar)), atol=0)
    assert np.abs(first - second).max() > 0.1


def test_compose_of_twists_adds_their_rates():
    p = cloud(9)
    out = compose([partial(twist, angle=0.3), partial(twist, angle=0.5)])(p)
    np.testing.assert_allclose(out, twist(p, 0.8), atol=1e-12)


# -- (c) analytic Jacobians against finite differences ----------------------------------------

@pytest.mark.parametrize("axis", AXES)
def test_twist_jacobian_matches_finite_differences(axis):
    p = cloud(10, n=50)
    cases = [(1.7, None), (lambda c: np.sin(2 * c) + 0.3 * c, lambda c: 2 * np.cos(2 * c) + 0.3)]
    for angle, derivative in cases:
        J = twist_jacobian(p, angle, axis, derivative)
        numeric = central_differences(lambda q, angle=angle: twist(q, angle, axis), p)
        np.testing.assert_allclose(J, numeric, atol=1e-8)      # h^2 error of central differences
        np.testing.assert_allclose(np.linalg.det(J), 1.0, rtol=1e-12)


@pytest.mark.parametrize("axis", AXES)
def test_taper_jacobian_matches_finite_differences(axis):
    p = cloud(11, n=50)
    cases = [(0.6, None), (lambda c: 1 + 0.4 * np.sin(c), lambda c: 0.4 * np.cos(c))]
    for scale, derivative in cases:
        J = taper_jacobian(p, scale, axis, derivative)
        numeric = central_differences(lambda q, scale=scale: taper(q, scale, axis), p)
        np.testing.assert_allclose(J, numeric, atol=1e-8)
        r = scale(p[:, AXES.index(axis)]) if callable(scale) else scale
        np.testing.assert_allclose(np.linalg.det(J), r**2, rtol=1e-12)


def box_surface(lo, hi, n):
    """Triangles (m, 3, 3) of a box's surface, each face an n x n grid, normals outward."""
    tris = []
    u = np.linspace(0, 1, n + 1)
    for axis in range(3):
        j, k = (axis + 1) % 3, (axis + 2) % 3
        for side, sign in ((lo, -1), (hi, 1)):
            g = np.zeros((n + 1, n + 1, 3))
            g[..., axis] = side[axis]
            g[..., j] = lo[j] + (hi[j] - lo[j]) * u[:, None]
            g[..., k] = lo[k] + (hi[k] - lo[k]) * u[None, :]
            a, b, c, d = g[:-1, :-1], g[1:, :-1], g[1:, 1:], g[:-1, 1:]
            quads = [(a, b, c), (a, c, d)] if sign > 0 else [(a, c, b), (a, d, c)]
            tris += [np.stack(t, -2).reshape(-1, 3, 3) for t in quads]
    return np.concatenate(tris)


def enclosed_volume(tris):
    """Divergence theorem over a closed triangle mesh: sum of signed tetrahedra from the origin."""
    return np.einsum("ij,ij->i", tris[:, 0], np.cross(tris[:, 1], tris[:, 2])).sum() / 6


def test_the_volume_of_a_tapered_box_is_the_integral_of_the_jacobian_determinant():
    lo, hi = np.array([-0.5, -0.3, 0.0]), np.array([0.7, 0.4, 2.0])
    r = lambda c: 1 + 0.4 * np.sin(1.5 * c)     # noqa: E731
    dr = lambda c: 0.6 * np.cos(1.5 * c)        # noqa: E731

    def det_at(z, y, x):
        return np.linalg.det(taper_jacobian([[x, y, z]], r, "z", dr))[0]

    by_jacobian, _ = integrate.tplquad(det_at, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2],
                                       epsabs=1e-10, epsrel=1e-10)
    # closed form: every slice z is a rectangle scaled by r(z) in both directions
    area = (hi[0] - lo[0]) * (hi[1] - lo[1])
    z0, z1 = lo[2], hi[2]
    F = lambda z: z - (0.8 / 1.5) * np.cos(1.5 * z) + 0.16 * (z / 2 - np.sin(3 * z) / 6)  # noqa
    closed = area * (F(z1) - F(z0))
    assert by_jacobian == pytest.approx(closed, rel=1e-9)
    # and the tapered box itself, measured as a closed triangle mesh (second-order accurate)
    tris = box_surface(lo, hi, 64)
    moved = taper(tris.reshape(-1, 3), r, "z").reshape(tris.shape)
    assert enclosed_volume(tris) == pytest.approx(np.prod(hi - lo), rel=1e-12)
    assert enclosed_volume(moved) == pytest.approx(closed, rel=1e-4)


def test_twist_keeps_the_volume_of_a_box():
    lo, hi = np.array([-0.5, -0.3, 0.0]), np.array([0.7, 0.4, 2.0])
    tris = box_surface(lo, hi, 64)
    moved = twist(tris.reshape(-1, 3), 0.6, "z").reshape(tris.shape)
    assert enclosed_volume(moved) == pytest.approx(np.prod(hi - lo), rel=1e-4)


# -- inputs are not changed -------------------------------------------------------------------

def test_inputs_are_never_mutated():
    p = cloud(12)
    kept = p.copy()

    def greedy(c):
        c[:] = 0.0           # a callable that writes into its argument must not reach `p`
        return np.ones_like(c)

    for f in (lambda: taper(p, greedy), lambda: twist(p, 0.4), lambda: bend(p, 0.5),
              lambda: nonuniform_scale(p, greedy), lambda: compose([partial(twist, angle=1)])(p),
              lambda: twist_jacobian(p, 0.3), lambda: taper_jacobian(p, greedy, derivative=greedy)):
        f()
        np.testing.assert_array_equal(p, kept)


# -- bad input --------------------------------------------------------------------------------

@pytest.mark.parametrize("call", [
    lambda **kw: taper(scale=0.5, **kw), lambda **kw: twist(angle=0.5, **kw),
    lambda **kw: bend(rate=0.5, **kw), lambda **kw: nonuniform_scale(scale=2.0, **kw),
    lambda **kw: twist_jacobian(angle=0.5, **kw), lambda **kw: taper_jacobian(scale=0.5, **kw),
])
def test_bad_points_and_axes_are_named(call):
    p = cloud(13, n=5)
    call(points=p)
    for bad in ("w", "X", 1, None, ["x"]):
        with pytest.raises(ValueError, match=r"`axis` must be one of 'x', 'y', 'z'; got"):
            call(points=p, axis=bad)
    spoiled = p.copy()
    spoiled[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"`points` must be finite; got nan at index \(2, 1\)"):
        call(points=spoiled)
    with pytest.raises(ValueError, match=r"`points` must have shape \(\.\.\., 3\); got shape"):
        call(points=p[:, :2])
    with pytest.raises(ValueError, match=r"`points` must have 2 dimension"):
        call(points=p[0])
    with pytest.raises(ValueError, match="`points` must be numeric"):
        call(points="abc")


@pytest.mark.parametrize("fn, name", [(taper, "scale"), (twist, "angle"),
                                      (nonuniform_scale, "scale")])
def test_bad_parameters_and_callables_are_named(fn, name):
    p = cloud(14, n=5)
    for bad in (np.nan, np.inf, "1", [1.0, 2.0], 1j, True):
        with pytest.raises(ValueError, match=f"`{name}` must be"):
            fn(p, bad)
    with pytest.raises(ValueError, match=rf"`{name}` must return a scalar or one value per "
                                         rf"point, shape \(5,\); got shape \(5, 1\)"):
        fn(p, lambda c: c[:, None])
    with pytest.raises(ValueError, match=rf"`{name}` must return .* got shape \(4,\)"):
        fn(p, lambda c: c[:4])
    with pytest.raises(ValueError, match=rf"`{name}\(c\)` must be finite; got nan at index 3"):
        fn(p, lambda c: np.where(np.arange(5) == 3, np.nan, c))
    with pytest.raises(ValueError, match=rf"`{name}\(c\)` must be numeric"):
        fn(p, lambda c: "big")
    # a callable returning one scalar for all points is accepted
    np.testing.assert_array_equal(fn(p, lambda c: 0.0 if fn is twist else 1.0), p)


def test_bad_bend_arguments_are_named():
    p = cloud(15, n=5)
    for name, bad in (("rate", np.nan), ("rate", lambda c: c), ("center", np.inf),
                      ("center", "0")):
        with pytest.raises(ValueError, match=f"`{name}` must be a (finite )?real number"):
            bend(p, **{"rate": 0.5, name: bad})
    for bad in ((1.0,), 3.0, (0.0, 1.0, 2.0), "ab"):
        with pytest.raises(ValueError, match=r"`region` must be two numbers \(low, high\)"):
            bend(p, 0.5, region=bad)
    with pytest.raises(ValueError, match=r"`region` must have low <= high; got \(1, 0\)"):
        bend(p, 0.5, region=(1.0, 0.0))
    with pytest.raises(ValueError, match="`region` must be a finite real number"):
        bend(p, 0.5, region=(np.nan, 1.0))
    with pytest.raises(ValueError, match="`toward` must be one of 'x', 'y', 'z'; got 'w'"):
        bend(p, 0.5, toward="w")
    with pytest.raises(ValueError, match=r"`toward` must be an axis other than `axis` \('y'\)"):
        bend(p, 0.5, axis="y", toward="y")


def test_bad_derivatives_are_named():
    p = cloud(16, n=5)
    with pytest.raises(ValueError, match="`derivative` must be given with a callable `angle`"):
        twist_jacobian(p, lambda c: c)
    with pytest.raises(ValueError, match="`derivative` must be given with a callable `scale`"):
        taper_jacobian(p, lambda c: 1 + c)
    with pytest.raises(ValueError, match="`derivative` is only used with a callable `angle`"):
        twist_jacobian(p, 0.5, derivative=lambda c: c)
    with pytest.raises(ValueError, match="`derivative` must be a callable"):
        taper_jacobian(p, lambda c: 1 + c, derivative=1.0)
    with pytest.raises(ValueError, match=r"`derivative` must return .* got shape \(5, 3\)"):
        taper_jacobian(p, lambda c: 1 + c, derivative=lambda c: np.ones((5, 3)))
    with pytest.raises(ValueError, match=r"`derivative\(c\)` must be finite"):
        twist_jacobian(p, lambda c: c, derivative=lambda c: np.full_like(c, np.inf))


def test_preserving_volume_needs_a_positive_scale():
    p = cloud(17, n=5)
    with pytest.raises(ValueError, match="`scale` must be positive with preserve_volume=True; "
                                         "got 0 at point 0"):
        nonuniform_scale(p, 0.0, preserve_volume=True)
    with pytest.raises(ValueError, match="`scale` must be positive .* got -1 at point 2"):
        nonuniform_scale(p, lambda c: np.where(np.arange(5) == 2, -1.0, 1.0), preserve_volume=True)
    with pytest.raises(ValueError, match="`preserve_volume` must be True or False; got 'no'"):
        nonuniform_scale(p, 2.0, preserve_volume="no")
    np.testing.assert_array_equal(nonuniform_scale(p, 0.0)[:, 1], 0.0)  # flattening is fine


def test_bad_deformers_are_named():
    p = cloud(18, n=5)
    for bad in (twist, "twist", 3):
        with pytest.raises(ValueError, match="`deformers` must be a sequence"):
            compose(bad)
    with pytest.raises(ValueError, match=r"`deformers\[1\]` must be callable; got 0.5"):
        compose([partial(twist, angle=1.0), 0.5])
    with pytest.raises(ValueError, match=r"`deformers\[1\]` must return shape \(5, 3\); "
                                         r"got shape \(5, 2\)"):
        compose([partial(twist, angle=1.0), lambda q: q[:, :2]])(p)
    with pytest.raises(ValueError, match=r"`deformers\[0\]` must be finite"):
        compose([lambda q: q * np.nan])(p)
    with pytest.raises(ValueError, match=r"`points` must have shape \(\.\.\., 3\)"):
        compose([partial(twist, angle=1.0)])(p[:, :2])


# -- deformer(): one way to bind a deformer to its parameters ----------------------------------

def wave(c):
    return 1.0 + 0.2 * np.sin(c)


BINDINGS = [
    ("taper", {"scale": 0.7}, lambda p: taper(p, 0.7)),
    ("taper", {"scale": wave, "axis": "x"}, lambda p: taper(p, wave, axis="x")),
    ("twist", {"angle": 1.6, "axis": "y"}, lambda p: twist(p, 1.6, axis="y")),
    ("twist", {"angle": np.cos}, lambda p: twist(p, np.cos)),
    ("bend", {"rate": 0.9}, lambda p: bend(p, 0.9)),
    ("bend", {"rate": 0.9, "center": 0.2, "region": (0.0, 1.6), "axis": "y", "toward": "x"},
     lambda p: bend(p, 0.9, center=0.2, region=(0.0, 1.6), axis="y", toward="x")),
    ("scale", {"scale": 1.3, "axis": "z", "preserve_volume": True},
     lambda p: nonuniform_scale(p, 1.3, axis="z", preserve_volume=True)),
    ("scale", {"scale": wave}, lambda p: nonuniform_scale(p, wave)),
]

# the parameters of each kind after `points`, written out (not read from the signatures)
PARAMETERS = {
    "taper": ("scale", "axis"),
    "twist": ("angle", "axis"),
    "bend": ("rate", "center", "region", "axis", "toward"),
    "scale": ("scale", "axis", "preserve_volume"),
}


@pytest.mark.parametrize("kind, parameters, direct", BINDINGS)
def test_a_bound_deformer_is_the_direct_call_exactly(kind, parameters, direct):
    p = cloud(30, n=300)
    bound = deformer(kind, **parameters)
    np.testing.assert_array_equal(bound(p), direct(p))
    assert bound.kind == kind and bound.parameters == parameters
    assert np.abs(bound(p) - p).max() > 0.01  # each binding really deforms


def test_every_kind_is_bound_and_composes_in_order():
    assert DEFORMER_KINDS == ("taper", "twist", "bend", "scale")
    assert {kind for kind, _, _ in BINDINGS} == set(DEFORMER_KINDS)
    p = cloud(31, n=100)
    twisting = deformer("twist", angle=1.6, axis="y")
    bending = deformer("bend", rate=0.9, region=(0.0, 1.6), axis="y", toward="x")
    np.testing.assert_array_equal(
        compose([twisting, bending])(p),
        bend(twist(p, 1.6, axis="y"), 0.9, region=(0.0, 1.6), axis="y", toward="x"),
    )
    assert np.abs(compose([twisting, bending])(p) - compose([bending, twisting])(p)).max() > 0.1


def test_the_parameters_are_copied_and_not_shared():
    bound = deformer("twist", angle=1.0)
    bound.parameters["angle"] = 5.0
    p = cloud(32, n=20)
    np.testing.assert_array_equal(bound(p), twist(p, 1.0))


@pytest.mark.parametrize("kind", DEFORMER_KINDS)
def test_an_unknown_parameter_is_named_with_the_kinds_parameters(kind):
    first = PARAMETERS[kind][0]
    expected = ", ".join(PARAMETERS[kind])
    for unknown in ("k", "points", "derivative"):
        with pytest.raises(ValueError, match=rf"^a {kind} takes the parameters {expected}; "
                                             rf"got an unknown parameter `{unknown}`$"):
            deformer(kind, **{first: 1.0, unknown: 0.5})


@pytest.mark.parametrize("kind", DEFORMER_KINDS)
def test_a_missing_parameter_is_named_with_the_kinds_parameters(kind):
    expected = ", ".join(PARAMETERS[kind])
    first = PARAMETERS[kind][0]
    with pytest.raises(ValueError, match=rf"^a {kind} needs the parameter `{first}` "
                                         rf"\(its parameters: {expected}\); it was not given$"):
        deformer(kind, axis="y")


@pytest.mark.parametrize("bad", ["shear", "Twist", "nonuniform_scale", 3, None, ["twist"]])
def test_an_unknown_kind_is_named(bad):
    with pytest.raises(ValueError, match=r"`kind` must be one of 'taper', 'twist', 'bend', "
                                         rf"'scale'; got {re.escape(repr(bad))}"):
        deformer(bad, angle=1.0)


def test_the_values_are_checked_by_the_function_when_called():
    bound = deformer("twist", angle=np.nan, axis="w")  # names are fine, values are not
    with pytest.raises(ValueError, match="`axis` must be one of 'x', 'y', 'z'; got 'w'"):
        bound(cloud(33, n=5))
    with pytest.raises(ValueError, match="`angle` must be"):
        deformer("twist", angle=np.nan)(cloud(33, n=5))


def test_the_repr_reads_as_the_call_it_makes():
    assert repr(deformer("twist", angle=1.6, axis="y")) == "twist(angle=1.6, axis='y')"
    # the given parameters in the function's order, whatever order they were passed in
    assert (repr(deformer("bend", toward="x", region=(0.0, 1.6), rate=0.9))
            == "bend(rate=0.9, region=(0.0, 1.6), toward='x')")
    assert repr(deformer("scale", scale=np.float64(1.5))) == "scale(scale=1.5)"
    assert repr(deformer("taper", scale=wave, axis="z")) == "taper(scale=wave, axis='z')"
    assert repr(deformer("taper", scale=lambda c: 1 - c)).startswith("taper(scale=")
    assert "0x" not in repr(deformer("taper", scale=lambda c: 1 - c))  # no memory address
    # evaluated with each kind bound by deformer, the repr rebuilds the same deformer
    p = cloud(34, n=50)
    names = {kind: partial(deformer, kind) for kind in DEFORMER_KINDS}
    for kind, parameters, _ in BINDINGS:
        if callable(parameters.get("scale", parameters.get("angle"))):
            continue
        bound = deformer(kind, **parameters)
        np.testing.assert_array_equal(eval(repr(bound), names)(p), bound(p))
