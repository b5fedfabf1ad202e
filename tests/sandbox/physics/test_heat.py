"""Tests for sandbox.physics.heat: FTCS growth above r = 1/2 and decay below, the sine mode
under each scheme against its discrete factor and the continuous decay, dense-matrix oracles
with boundary values in 1D and 2D, the stencil against the schemes' own dependence, and bad
input."""

import warnings

import numpy as np
import pytest

from sandbox.physics import (
    HeatGrid,
    UnstableStepError,
    fit_order,
    ftcs_limit,
    heat_stencil,
    sine_mode_factor,
)
from sandbox.physics import heat as H
from sandbox.principles import StabilityWarning


def sine(n_cells):
    """The lowest sine mode on n_cells cells over [0, 1] (zero at both edges) and dx."""
    x = np.linspace(0.0, 1.0, n_cells)
    return np.sin(np.pi * x), x[1] - x[0]


def dense_step(u, r, implicit):
    """Slow oracle: one step with the full matrix of the second difference (Dirichlet edges)."""
    shape = u.shape
    n = u.size
    L = np.zeros((n, n))
    index = np.arange(n).reshape(shape)
    inside = np.zeros(shape, bool)
    inside[(slice(1, -1),) * u.ndim] = True
    for cell in zip(*np.nonzero(inside), strict=True):
        i = index[cell]
        for axis in range(u.ndim):
            for sign in (-1, 1):
                nb = list(cell)
                nb[axis] += sign
                L[i, index[tuple(nb)]] += r[axis]
                L[i, i] -= r[axis]
    flat = u.ravel()
    if not implicit:
        return (flat + L @ flat).reshape(shape)
    return np.linalg.solve(np.eye(n) - L, flat).reshape(shape)


def test_ftcs_limit_is_r_one_half():
    alpha, dx = 0.7, 0.05
    assert ftcs_limit(alpha, dx) * alpha / dx**2 == pytest.approx(0.5, rel=1e-14)
    assert ftcs_limit(alpha, (0.05, 0.1), ndim=2) == pytest.approx(
        0.5 / (alpha * (1 / 0.05**2 + 1 / 0.1**2)), rel=1e-14)


def test_ftcs_decays_below_one_half_and_grows_without_bound_above():
    rng = np.random.default_rng(1)
    n, dx, alpha = 51, 0.02, 1.0
    u0 = rng.uniform(-1, 1, n)
    u0[[0, -1]] = 0.0
    peaks = {}
    for r in (0.45, 0.55):
        dt = r * dx**2 / alpha
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            grid = HeatGrid((n,), alpha, dx, dt, "ftcs")
        assert bool(caught) == (r > 0.5)
        peaks[r] = np.linalg.norm(grid.run(u0, 400, record_every=100), axis=1)
    # below 1/2 every mode's factor lies in (-1, 1), the slowest (lowest) one binds the norm
    slowest = sine_mode_factor("ftcs", 0.45, n - 1)
    bound = slowest ** (100 * np.arange(5)) * np.linalg.norm(u0)
    assert (np.diff(peaks[0.45]) < 0).all() and (peaks[0.45] <= bound * (1 + 1e-12)).all()
    # the highest mode's factor 1 - 4 r sin^2(49 pi / 100) is about -1.2: growth of 1e30
    assert (np.diff(peaks[0.55]) > 0).all() and peaks[0.55][-1] > 1e25


def test_ftcs_above_its_limit_ends_in_an_error_not_in_nan():
    with pytest.warns(StabilityWarning, match="FTCS limit"):
        grid = HeatGrid((21,), 1.0, 0.05, 1.0 * 0.05**2, "ftcs")  # r = 1
    u0 = np.r_[0.0, np.random.default_rng(0).uniform(-1, 1, 19), 0.0]
    with pytest.raises(UnstableStepError, match="FTCS limit is dt <= 0.00125") as info:
        grid.run(u0, 5000, record_every=1000)
    assert 100 < info.value.step < 5000 and info.value.limit == pytest.approx(0.00125)


@pytest.mark.parametrize("method", ["ftcs", "implicit"])
def test_a_sine_mode_decays_by_the_schemes_own_factor_exactly(method):
    u0, dx = sine(41)
    alpha = 0.3
    dt = (0.4 if method == "ftcs" else 5.0) * dx**2 / alpha  # implicit far past the FTCS limit
    grid = HeatGrid((41,), alpha, dx, dt, method)
    frames = grid.run(u0, 60, record_every=20)
    g = sine_mode_factor(method, float(grid.r[0]), 40)
    expected = g ** (20 * np.arange(4))[:, None] * u0
    np.testing.assert_allclose(frames, expected, rtol=1e-10, atol=1e-14)


def test_implicit_sine_mode_matches_the_continuous_decay_to_first_order_in_dt():
    u0, dx = sine(801)  # dx^2 error ~ 1e-6, below the dt errors measured
    alpha, t_end = 0.5, 0.2
    steps = np.array([10, 20, 40, 80])
    errors = []
    for n in steps:
        grid = HeatGrid((801,), alpha, dx, t_end / n, "implicit")
        u = grid.run(u0, int(n), record_every=int(n))[-1]
        errors.append(np.abs(u - np.exp(-alpha * np.pi**2 * t_end) * u0).max())
    assert fit_order(t_end / steps, errors) == pytest.approx(1.0, abs=0.1)
    assert errors[-1] < 0.01 * np.exp(-alpha * np.pi**2 * t_end)


@pytest.mark.parametrize("method", ["ftcs", "implicit"])
@pytest.mark.parametrize("shape", [(9,), (7, 6)])
def test_a_step_equals_the_dense_matrix_oracle_with_boundary_values(method, shape):
    rng = np.random.default_rng(7)
    u = rng.uniform(-1, 2, shape)  # edges are arbitrary Dirichlet values
    spacing = (0.1,) if len(shape) == 1 else (0.1, 0.15)
    dt = 0.8 * ftcs_limit(1.3, spacing, len(shape))
    grid = HeatGrid(shape, 1.3, spacing, dt, method)
    before = u.copy()
    np.testing.assert_allclose(grid.step(u), dense_step(u, grid.r, method == "implicit"),
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(u, before)  # input untouched


def test_implicit_run_reaches_the_linear_steady_state_between_two_boundary_values():
    n = 31
    u0 = np.zeros(n)
    u0[0], u0[-1] = 1.0, 3.0
    grid = HeatGrid((n,), 1.0, 1 / 30, 10.0, "implicit")
    np.testing.assert_allclose(grid.run(u0, 50, record_every=50)[-1],
                               np.linspace(1.0, 3.0, n), rtol=1e-12)


def test_2d_sine_mode_factor_of_the_implicit_scheme():
    ny, nx = 21, 31
    y, x = np.linspace(0, 1, ny), np.linspace(0, 1, nx)
    u0 = np.outer(np.sin(np.pi * y), np.sin(np.pi * x))
    grid = HeatGrid((ny, nx), 1.0, (y[1], x[1]), 0.01, "implicit")
    mu_y, mu_x = 4 * np.sin(np.pi / 40) ** 2, 4 * np.sin(np.pi / 60) ** 2
    g = 1 / (1 + grid.r[0] * mu_y + grid.r[1] * mu_x)
    np.testing.assert_allclose(grid.run(u0, 10, record_every=10)[-1], g**10 * u0,
                               rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("ndim", [1, 2])
@pytest.mark.parametrize("method", ["ftcs", "implicit"])
def test_the_stencil_lists_the_cells_a_new_value_depends_on(method, ndim):
    shape = (9,) * ndim
    grid = HeatGrid(shape, 1.0, 0.1, 0.001, method)
    centre = (4,) * ndim
    stencil = heat_stencil(method, ndim)
    for dependence in ("known", "unknown"):
        assert (np.abs(getattr(stencil, dependence)[:, 1:]).sum(axis=1) <= 1).all()
    # FTCS: a new value reads only the current cells listed, so a kick at one cell reaches
    # exactly those offsets; implicit: the unknowns couple, so the kick reaches every cell
    kick = np.zeros(shape)
    kick[centre] = 1.0
    reached = np.argwhere(grid.step(kick) != 0) - centre
    if method == "ftcs":
        listed = stencil.known[:, 1:]
        assert stencil.unknown.tolist() == [[1] + [0] * ndim]
        assert sorted(map(tuple, reached)) == sorted(map(tuple, listed))
    else:
        assert len(stencil.known) == 1 and len(stencil.unknown) == 1 + 2 * ndim
        assert len(reached) == 7**ndim  # every interior cell


def test_sine_mode_factor_values():
    assert sine_mode_factor("ftcs", 0.5, 2) == pytest.approx(0.0, abs=1e-15)  # 1 - r * 2
    assert sine_mode_factor("implicit", 1.0, 2) == pytest.approx(1 / 3)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        (dict(dt=0.0), "`dt`"),
        (dict(dt=-1.0), "`dt`"),
        (dict(dt=np.nan), "`dt`"),
        (dict(shape=(2,)), "`shape`"),
        (dict(shape=(5, 2)), "`shape`"),
        (dict(shape=(3, 3, 3)), "`shape`"),
        (dict(method="crank_nicolson"), "`method`"),
        (dict(alpha=0.0), "`alpha`"),
        (dict(spacing=(0.1, 0.1)), "`spacing`"),
        (dict(spacing=-0.1), "`spacing`"),
    ],
)
def test_bad_grid_names_the_parameter(kwargs, name):
    args = dict(shape=(5,), alpha=1.0, spacing=0.1, dt=0.001, method="implicit")
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        HeatGrid(**args)


def test_bad_run_and_helper_arguments():
    grid = HeatGrid((5,), 1.0, 0.1, 0.001)
    for call, name in [
        (lambda: grid.run([0, np.nan, 0, 0, 0], 3), "`u0`"),
        (lambda: grid.run(np.zeros(6), 3), "`u0`"),
        (lambda: grid.step(np.zeros((5, 1))), "`u`"),
        (lambda: grid.run(np.zeros(5), -1), "`steps`"),
        (lambda: grid.run(np.zeros(5), 3, record_every=0), "`record_every`"),
        (lambda: grid.run(np.zeros(5), 3, progress="bar"), "`progress`"),
        (lambda: ftcs_limit(1.0, 0.1, ndim=3), "`ndim`"),
        (lambda: heat_stencil("upwind"), "`method`"),
        (lambda: sine_mode_factor("ftcs", 0.5, 1), "`intervals`"),
    ]:
        with pytest.raises(ValueError, match=name):
            call()


def test_limits_say_how_to_raise_them(monkeypatch):
    monkeypatch.setattr(H, "MAX_HEAT_CELLS", 100)
    with pytest.raises(ValueError, match="MAX_HEAT_CELLS = 100"):
        HeatGrid((11, 11), 1.0, 0.1, 0.001)
    monkeypatch.setattr(H, "MAX_HEAT_VALUES", 50)
    with pytest.raises(ValueError, match="MAX_HEAT_VALUES"):
        HeatGrid((10,), 1.0, 0.1, 0.001).run(np.zeros(10), 5)
