"""Tests for sandbox.physics.integrators: the closed forms of explicit and implicit Euler on
y' = -lambda y, measured orders, energy under each Euler scheme, the stability limits,
instability reported (never NaN), scipy's solve_ivp on nonlinear problems, and bad input."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sandbox.physics import (
    METHODS,
    UnstableStepError,
    decay,
    fit_order,
    integrate,
    oscillator_stability_limit,
    spring_oscillator,
    stability_limit,
)
from sandbox.physics import integrators as I


def grid(dt, n):
    """n + 1 times 0, dt, ..., n dt (dt a power of two keeps every interval exactly dt)."""
    return np.arange(n + 1) * dt


def test_explicit_euler_on_decay_is_one_minus_lambda_dt_to_the_n():
    lam, dt, n = 3.0, 0.125, 40
    y = integrate(decay(lam).f, [1.0, -2.0], grid(dt, n), "explicit_euler")
    expected = (1 - lam * dt) ** np.arange(n + 1)[:, None] * [1.0, -2.0]
    np.testing.assert_allclose(y, expected, rtol=1e-13, atol=0)


@pytest.mark.parametrize("with_jacobian", [True, False])
def test_implicit_euler_on_decay_is_one_over_one_plus_lambda_dt_to_the_n(with_jacobian):
    lam, dt, n = 3.0, 0.5, 30  # far past the explicit limit 2/3
    p = decay(lam)
    y = integrate(p.f, [1.0], grid(dt, n), "implicit_euler",
                  p.jacobian if with_jacobian else None)
    expected = (1 + lam * dt) ** -np.arange(n + 1.0)
    # Newton on a linear problem is exact in one iteration; the finite-difference Jacobian
    # needs a second one and leaves round-off of order 1e-16 per step
    np.testing.assert_allclose(y[:, 0], expected, rtol=1e-12, atol=0)


@pytest.mark.parametrize(("method", "order"), [("explicit_euler", 1), ("implicit_euler", 1),
                                               ("midpoint", 2), ("rk4", 4)])
def test_measured_convergence_order_on_the_oscillator(method, order):
    p = spring_oscillator(4.0, 1.0)
    y0 = np.array([1.0, 0.5])
    counts = np.array([40, 80, 160, 320])
    errors = []
    for n in counts:
        t = np.linspace(0.0, 2.0, n + 1)
        y = integrate(p.f, y0, t, method, p.jacobian)
        errors.append(np.abs(y[-1] - p.exact([2.0], y0)[0]).max())
    assert fit_order(2.0 / counts, errors) == pytest.approx(order, abs=0.1)


def test_symplectic_euler_is_first_order_on_positions_then_velocities():
    p = spring_oscillator(1.0, 1.0)
    counts = np.array([100, 200, 400, 800])
    errors = [np.abs(integrate(p.f, [1.0, 0.0], np.linspace(0, 3, n + 1),
                               "symplectic_euler")[-1] - p.exact([3.0], [1.0, 0.0])[0]).max()
              for n in counts]
    assert fit_order(3.0 / counts, errors) == pytest.approx(1.0, abs=0.1)


def test_symplectic_euler_energy_stays_bounded_over_1e5_steps():
    p = spring_oscillator(1.0, 1.0)
    dt, n = 0.05, 100_000
    y = integrate(p.f, [1.0, 0.0], grid(dt, n), "symplectic_euler")
    energy = 0.5 * (y[:, 0] ** 2 + y[:, 1] ** 2)
    error = np.abs(energy / 0.5 - 1)
    # its modified energy C = x^2 + v^2 - dt x v is conserved exactly and |x v| <= E, so
    # 2E stays in [C / (1 + dt/2), C / (1 - dt/2)] forever: no drift between the first and
    # the last ten thousand steps
    assert error.max() <= dt / 2 / (1 - dt / 2) + 1e-9
    assert error[-10_000:].max() == pytest.approx(error[:10_000].max(), rel=0.01)
    modified = y[:, 0] ** 2 + y[:, 1] ** 2 - dt * y[:, 0] * y[:, 1]
    np.testing.assert_allclose(modified, modified[0], rtol=1e-9)


def test_explicit_euler_energy_grows_and_implicit_euler_energy_decays_in_closed_form():
    # with k = m = 1 one step of either scales |y|^2 by (1 + dt^2) or 1 / (1 + dt^2)
    p = spring_oscillator(1.0, 1.0)
    dt, n = 0.1, 500
    steps = np.arange(n + 1)
    for method, power in (("explicit_euler", 1), ("implicit_euler", -1)):
        y = integrate(p.f, [1.0, 0.0], grid(dt, n), method, p.jacobian)
        energy = np.array([p.energy(s) for s in y])
        np.testing.assert_allclose(energy, 0.5 * (1 + dt**2) ** (power * steps), rtol=1e-10)


def test_decay_limits_and_the_factor_at_them():
    lam = 5.0
    assert stability_limit("explicit_euler", lam) == pytest.approx(2 / lam, rel=1e-15)
    assert stability_limit("midpoint", lam) == pytest.approx(2 / lam, rel=1e-15)
    assert stability_limit("implicit_euler", lam) == np.inf
    z = stability_limit("rk4", lam) * lam
    assert z == pytest.approx(2.785293563405282, rel=1e-12)
    assert abs(1 - z + z**2 / 2 - z**3 / 6 + z**4 / 24) == pytest.approx(1.0, abs=1e-12)
    for method in ("explicit_euler", "midpoint", "rk4"):
        limit = stability_limit(method, lam)
        runs = {f: integrate(decay(lam).f, [1.0], grid(f * limit, 200), method)[-1, 0]
                for f in (0.98, 1.02)}
        assert abs(runs[0.98]) < 1 < abs(runs[1.02])


def test_oscillator_limits_bound_the_energy_of_each_method():
    k, m = 9.0, 1.0
    omega = 3.0
    p = spring_oscillator(k, m)
    assert oscillator_stability_limit("symplectic_euler", omega) == pytest.approx(2 / 3)
    assert oscillator_stability_limit("explicit_euler", omega) == 0.0
    assert oscillator_stability_limit("implicit_euler", omega) == np.inf
    for method in ("symplectic_euler", "rk4"):
        limit = oscillator_stability_limit(method, omega)
        energies = {}
        for f in (0.97, 1.03):
            y = integrate(p.f, [1.0, 0.0], grid(f * limit, 400), method)
            energies[f] = p.energy(y[-1]) / p.energy(y[0])
        assert energies[0.97] < 50 and energies[1.03] > 1e3, (method, energies)


def test_instability_is_raised_with_step_dt_and_limit_never_nan():
    lam = 10.0
    limit = stability_limit("explicit_euler", lam)
    times = grid(0.25, 2000)  # factor -1.5 per step overflows near step 1745
    with pytest.raises(UnstableStepError, match=r"dt = 0\.25 .*dt <= 0\.2") as info:
        integrate(decay(lam).f, [1.0], times, "explicit_euler", dt_limit=limit)
    err = info.value
    # |y_n| = 1.5^n overflows once f(y) = -10 y does, or y itself
    biggest = np.finfo(float).max
    assert np.log(biggest / 10) / np.log(1.5) < err.step <= np.log(biggest) / np.log(1.5) + 1
    assert err.dt == 0.25 and err.limit == limit and err.t == times[err.step]


def test_energy_growth_is_caught_at_the_first_step_past_the_bound():
    p = spring_oscillator(1.0, 1.0)
    dt = 0.1
    first = int(np.ceil(np.log(10.0) / np.log(1 + dt**2)))  # (1 + dt^2)^n > 10
    with pytest.raises(UnstableStepError, match="energy grew") as info:
        integrate(p.f, [1.0, 0.0], grid(dt, 1000), "explicit_euler", energy=p.energy)
    assert info.value.step == first


def test_a_nan_from_f_is_reported_not_returned():
    with pytest.raises(UnstableStepError, match="step 1 "):
        integrate(lambda t, y: y * np.nan, [1.0], [0.0, 0.1], "rk4")


def test_states_keep_the_shape_of_y0():
    rng = np.random.default_rng(3)
    y0 = rng.normal(size=(2, 4, 3))  # positions then velocities of four points
    for method in METHODS:
        out = integrate(lambda t, y: np.concatenate([y[1:], -y[:1]]), y0, grid(0.01, 5), method)
        assert out.shape == (6, 2, 4, 3)
        np.testing.assert_array_equal(out[0], y0)


def pendulum(t, y):
    return np.array([y[1], -np.sin(y[0]) - 0.1 * y[1]])


def test_rk4_and_midpoint_match_solve_ivp_on_a_damped_pendulum():
    t = np.linspace(0.0, 10.0, 2001)
    ref = solve_ivp(pendulum, (0, 10), [2.5, 0.0], t_eval=t, method="DOP853",
                    rtol=1e-12, atol=1e-12).y.T
    np.testing.assert_allclose(integrate(pendulum, [2.5, 0.0], t, "rk4"), ref, atol=1e-9)
    np.testing.assert_allclose(integrate(pendulum, [2.5, 0.0], t, "midpoint"), ref, atol=1e-3)


def test_implicit_euler_with_a_finite_difference_jacobian_on_a_stiff_nonlinear_problem():
    # van der Pol with mu = 50 is stiff; explicit Euler at this dt blows up, implicit does not
    def vdp(t, y):
        return np.array([y[1], 50.0 * (1 - y[0] ** 2) * y[1] - y[0]])

    t = grid(2.0**-6, 640)
    y = integrate(vdp, [2.0, 0.0], t, "implicit_euler")
    dt = t[1] - t[0]
    residual = y[1:] - y[:-1] - dt * np.array([vdp(0.0, s) for s in y[1:]])
    assert np.abs(residual).max() < 1e-10  # each step solves its own equation
    ref = solve_ivp(vdp, (0, t[-1]), [2.0, 0.0], method="Radau", rtol=1e-10, atol=1e-10).y[:, -1]
    np.testing.assert_allclose(y[-1, 0], ref[0], atol=0.05)  # first order, dt = 1/64
    with pytest.raises(UnstableStepError):
        integrate(vdp, [2.0, 0.0], t, "explicit_euler")


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        (dict(times=[0.0, 0.1, 0.1]), "`times`"),
        (dict(times=[0.0, -0.1]), "`times`"),
        (dict(times=[0.0, np.nan]), "`times`"),
        (dict(y0=[np.nan]), "`y0`"),
        (dict(method="leapfrog"), "`method`"),
        (dict(f="f"), "`f`"),
        (dict(jacobian=3), "`jacobian`"),
        (dict(method="symplectic_euler", y0=[1.0, 2.0, 3.0]), "`y0`"),
        (dict(max_energy_growth=0.0), "`max_energy_growth`"),
        (dict(dt_limit=-1.0), "`dt_limit`"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, name):
    args = dict(f=decay(1.0).f, y0=[1.0], times=[0.0, 0.1], method="rk4")
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        integrate(**args)


def test_bad_problem_and_limit_arguments():
    for call, name in [(lambda: decay(0.0), "`lam`"), (lambda: spring_oscillator(-1, 1), "`k`"),
                       (lambda: spring_oscillator(1, 0), "`m`"),
                       (lambda: stability_limit("symplectic_euler", 1.0), "`method`"),
                       (lambda: oscillator_stability_limit("rk4", np.nan), "`omega`")]:
        with pytest.raises(ValueError, match=name):
            call()


def test_the_states_limit_says_how_to_raise_it(monkeypatch):
    monkeypatch.setattr(I, "MAX_STATES", 10)
    with pytest.raises(ValueError, match="MAX_STATES"):
        integrate(decay(1.0).f, [1.0, 2.0], grid(0.5, 5), "rk4")
