"""Tests for sandbox.principles.follow_through: the stability limit against the update matrix,
rest, static sag, follow-through, bounded energy, and a per-mass oracle."""

import numpy as np
import pytest

from sandbox.principles import spring_chain, spring_chain_max_dt, StabilityWarning

Y = np.array([0.0, 1.0, 0.0])


def _chain_matrix(n):
    A = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    A[-1, -1] = 1.0
    return A


def _spectral_radius(n, k, c, m, cd, dt):
    """Semi-implicit Euler on the linearised chain: [x, v] -> [x + dt v', v'] (the oracle)."""
    K, C = k / m * _chain_matrix(n), (c * _chain_matrix(n) + cd * np.eye(n)) / m
    eye = np.eye(n)
    step = np.block([[eye - dt * dt * K, dt * (eye - dt * C)], [-dt * K, eye - dt * C]])
    return np.abs(np.linalg.eigvals(step)).max()


@pytest.mark.parametrize("n, k, c, m, cd", [(1, 100.0, 0.0, 1.0, 0.0), (3, 40.0, 0.2, 0.05, 0.02),
                                              (6, 40.0, 0.2, 0.05, 0.02), (10, 500.0, 1.0, 0.1, 0.0)])
def test_stability_limit_matches_the_linear_update_matrix(n, k, c, m, cd):
    lam = np.linalg.eigvalsh(_chain_matrix(n)).max()
    assert 4 * np.sin((2 * n - 1) * np.pi / (2 * (2 * n + 1))) ** 2 == pytest.approx(lam, rel=1e-12)
    limit = spring_chain_max_dt(n, k, c, m, cd)
    assert _spectral_radius(n, k, c, m, cd, 0.99 * limit) <= 1 + 1e-9
    assert _spectral_radius(n, k, c, m, cd, 1.01 * limit) > 1 + 1e-4


def _nudged_lead(steps):
    lead = np.zeros((steps, 3))
    lead[1:4, 1] = 1e-3  # a small jolt along the chain, then still
    return lead


def test_the_chain_really_diverges_beyond_the_limit_and_not_below():
    kw = dict(n_masses=6, stiffness=40.0, damping=0.0, mass=0.05, drag=0.0, gravity=(0, 0, 0))
    limit = spring_chain_max_dt(6, 40.0, 0.0, 0.05)
    rest = spring_chain(np.zeros((2, 3)), 0.5 * limit, **kw)[0]
    below = spring_chain(_nudged_lead(400), 0.95 * limit, check_stability=False, **kw)
    above = spring_chain(_nudged_lead(400), 1.05 * limit, check_stability=False, **kw)
    assert np.abs(below[-50:] - rest).max() < 1e-2
    assert np.abs(above[-1] - rest).max() > 1.0


def test_stability_check_raises_and_warns():
    limit = spring_chain_max_dt(6, 80.0, 0.1, 0.05, 0.05)  # the defaults
    with pytest.raises(ValueError, match=r"`dt` = .* s is too large.*unstable.*dt >= "):
        spring_chain(np.zeros((5, 3)), 1.001 * limit)
    with pytest.warns(StabilityWarning, match="80 %") as record:
        spring_chain(np.zeros((5, 3)), 0.9 * limit)
    assert record[0].filename == __file__  # stacklevel=2


def test_a_still_lead_leaves_the_chain_at_rest():
    out = spring_chain(np.tile([1.0, 2.0, 3.0], (100, 1)), 1 / 60, n_masses=4, rest_length=0.25,
                       gravity=(0, 0, 0))
    assert out.shape == (100, 5, 3)
    expected = np.array([1.0, 2.0, 3.0]) - 0.25 * np.arange(5)[:, None] * Y
    np.testing.assert_allclose(out, np.broadcast_to(expected, out.shape), atol=1e-15)
    # under gravity the chain starts in its static sag, so it stays still as well
    hanging = spring_chain(np.zeros((600, 3)), 1 / 60)
    np.testing.assert_allclose(hanging, np.broadcast_to(hanging[0], hanging.shape), atol=1e-12)
    assert np.all(-np.diff(hanging[0, :, 1]) > 0.1)  # stretched by the weight below


def test_hanging_chain_settles_to_the_static_sag():
    n, k, m, g = 5, 40.0, 0.05, 9.81
    # start tilted at rest length, far from equilibrium: it must swing down and settle
    out = spring_chain(np.zeros((6000, 3)), 1 / 300, n_masses=n, stiffness=k, mass=m, damping=0.3,
                       drag=0.1, gravity=(0, -g, 0), direction=(0.5, -1.0, 0.0))
    assert out[0, -1, 0] > 0.2
    np.testing.assert_allclose(out[-1, :, 0], 0.0, atol=1e-9)
    lengths = -np.diff(out[-1, :, 1])
    extension = m * g * np.arange(n, 0, -1) / k  # spring j carries the masses below it
    np.testing.assert_allclose(lengths, 0.1 + extension, atol=1e-9)


def test_follow_through_lags_then_overshoots_then_settles():
    # hair hanging from a head that moves 1 along +x in 1 s (eased) and stops
    dt = 1 / 120
    t = np.arange(0, 8, dt)
    x = np.clip(t, 0, 1)
    lead = np.stack([np.where(t < 1, 0.5 * (1 - np.cos(np.pi * x)), 1.0), 0 * t, 0 * t], axis=-1)
    out = spring_chain(lead, dt)
    tip_x = out[:, -1, 0]
    speeding_up = (t > 0.05) & (t < 0.6)
    assert np.all(tip_x[speeding_up] < lead[speeding_up, 0])  # the tip drags behind the head
    first_swing = np.abs(tip_x[(t > 1) & (t < 3)] - 1.0).max()
    assert first_swing > 0.2  # and keeps going after the head has stopped (follow-through)
    assert np.abs(tip_x[t > 6] - 1.0).max() < first_swing / 4  # then settles under the head
    assert np.all(np.abs(out[:, :, 2]) < 1e-15)  # a planar motion stays planar


def test_undamped_chain_keeps_its_energy_bounded():
    # symplectic Euler: the energy oscillates but does not drift
    n, k, m, L, dt = 4, 40.0, 0.05, 0.1, 1 / 240
    lead = _nudged_lead(5000)
    lead[1:4, 0] = 0.02  # and a sideways jolt
    out = spring_chain(lead, dt, n_masses=n, stiffness=k, mass=m, damping=0.0, drag=0.0, rest_length=L,
                       gravity=(0, 0, 0))
    p = out[5:, 1:]
    v = np.diff(out[4:, 1:], axis=0) / dt
    stretch = np.linalg.norm(np.diff(out[5:], axis=1), axis=-1) - L
    energy = 0.5 * m * (v**2).sum(axis=(1, 2)) + 0.5 * k * (stretch**2).sum(axis=1)
    assert p.shape[0] == energy.shape[0]
    assert energy.max() < 1.3 * energy[:200].max() and energy.min() > 0.5 * energy[:200].mean()


def _chain_oracle(lead, dt, n, L, k, c, m, cd, g, direction):
    """The same scheme one mass at a time in plain Python (the slow obvious version)."""
    lead_v = np.gradient(lead, dt, axis=0)
    p = [lead[0] + L * (j + 1) * direction for j in range(n)]
    v = [np.zeros(3) for _ in range(n)]
    frames = [np.array([lead[0], *p])]
    for i in range(len(lead) - 1):
        forces = []
        for j in range(n):
            force = m * g - cd * v[j]
            for a, b, va, vb, sign in ((j - 1, j, None, None, 1.0), (j, j + 1, None, None, -1.0)):
                if b >= n:
                    continue
                pa = lead[i] if a < 0 else p[a]
                va_ = lead_v[i] if a < 0 else v[a]
                d = p[b] - pa
                length = np.linalg.norm(d)
                unit = d / length
                f = -(k * (length - L) + c * np.dot(v[b] - va_, unit)) * unit
                force = force + sign * f
            forces.append(force)
        v = [v[j] + dt * forces[j] / m for j in range(n)]
        p = [p[j] + dt * v[j] for j in range(n)]
        frames.append(np.array([lead[i + 1], *p]))
    return np.array(frames)


def test_spring_chain_matches_a_per_mass_oracle():
    rng = np.random.default_rng(22)
    lead = np.cumsum(rng.normal(scale=0.01, size=(80, 3)), axis=0)
    kw = dict(n=4, L=0.15, k=30.0, c=0.3, m=0.04, cd=0.05, g=np.array([0, -9.81, 0]),
              direction=np.array([0.6, -0.8, 0.0]))
    fast = spring_chain(lead, 1 / 200, n_masses=4, rest_length=0.15, stiffness=30.0, damping=0.3,
                        mass=0.04, drag=0.05, gravity=(0, -9.81, 0), direction=(3, -4, 0))
    np.testing.assert_allclose(fast, _chain_oracle(lead, 1 / 200, **kw), atol=1e-12)


def test_spring_chain_errors():
    with pytest.raises(ValueError, match=r"`lead` must have shape \(\.\.\., 3\)"):
        spring_chain(np.zeros((5, 2)), 0.01)
    with pytest.raises(ValueError, match="`lead` must hold at least 2 positions"):
        spring_chain(np.zeros((1, 3)), 0.01)
    with pytest.raises(ValueError, match="`n_masses` must be an integer >= 1"):
        spring_chain(np.zeros((5, 3)), 0.01, n_masses=0)
    with pytest.raises(ValueError, match="`stiffness` must be a finite positive number"):
        spring_chain(np.zeros((5, 3)), 0.01, stiffness=0.0)
    with pytest.raises(ValueError, match="`direction` must be non-zero"):
        spring_chain(np.zeros((5, 3)), 0.01, direction=(0, 0, 0))
    with pytest.raises(ValueError, match="`dt` must be a finite positive number"):
        spring_chain(np.zeros((5, 3)), 0.0)
