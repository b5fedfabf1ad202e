"""Tests for sandbox.automata.clouds: conservation, closed forms, a per-voxel oracle, bad input."""

import re
import warnings

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from memory_use import refusal_peak

import sandbox.automata.clouds as automata3d
from sandbox.automata import (
    cloud_run, cloud_step, diffuse, random_vapour, saturation_profile, voxel_points,
)


def oracle_step(v, c, s, dv, dc, b, kc, ke):
    """The rules written out voxel by voxel, with explicit neighbours and boundaries."""
    nx, ny, nz = v.shape

    def relax(g, rate):
        out = np.empty_like(g)
        for i in range(nx):
            for j in range(ny):
                for k in range(nz):
                    total = (g[(i - 1) % nx, j, k] + g[(i + 1) % nx, j, k]
                             + g[i, j, (k - 1) % nz] + g[i, j, (k + 1) % nz]
                             + g[i, max(j - 1, 0), k] + g[i, min(j + 1, ny - 1), k])
                    out[i, j, k] = g[i, j, k] + rate * (total / 6 - g[i, j, k])
        return out

    v, c = relax(v, dv), relax(c, dc)
    means = [v[:, j].mean() for j in range(ny)]
    moved = np.zeros_like(v)
    for i in range(nx):
        for j in range(ny - 1):
            for k in range(nz):
                if s[0, j + 1, 0] <= s[0, j, 0]:  # only into colder air
                    moved[i, j, k] = b * max(v[i, j, k] - means[j], 0.0)
    for i in range(nx):
        for j in range(ny - 1):
            for k in range(nz):
                v[i, j, k] -= moved[i, j, k]
                v[i, j + 1, k] += moved[i, j, k]
    for index in np.ndindex(v.shape):
        sat = s[0, index[1], 0]
        if v[index] > sat:
            delta = kc * (v[index] - sat)
        else:
            delta = -min(c[index], ke * (sat - v[index]))
        v[index] -= delta
        c[index] += delta
    return v, c


def test_matches_the_per_voxel_oracle():
    rng = np.random.default_rng(0)
    for case in range(4):
        shape = tuple(int(x) for x in rng.integers(2, 6, 3))
        v, c = rng.random(shape), rng.random(shape) * 0.3
        s = saturation_profile(shape[1], 1.0, 0.2, inversion=0.6, top=0.8)
        rates = dict(vapour_diffusion=rng.random(), cloud_diffusion=rng.random(), buoyancy=rng.random(),
                     condensation=rng.random(), evaporation=rng.random())
        got = cloud_step(v, c, s, **rates)
        expected = oracle_step(v.copy(), c.copy(), s, *rates.values())
        np.testing.assert_allclose(got[0], expected[0], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(got[1], expected[1], rtol=1e-12, atol=1e-14)


def test_total_water_is_conserved_and_stays_non_negative():
    rng = np.random.default_rng(1)
    shape = (12, 10, 9)
    v, c = random_vapour(shape, rng, mean=0.4), np.zeros(shape)
    total = v.sum()
    s = saturation_profile(10)
    for _ in range(60):
        v, c = cloud_step(v, c, s)
        assert v.min() >= 0 and c.min() >= 0
    np.testing.assert_allclose((v + c).sum(), total, rtol=1e-12)
    assert c.sum() > 0  # something condensed


def test_clouds_form_at_altitude_under_the_inversion():
    rng = np.random.default_rng(2)
    shape = (24, 16, 24)
    s = saturation_profile(16)
    source = np.zeros(shape)
    source[:, 0] = 0.06 * random_vapour((24, 1, 24), rng, mean=1.0)[:, 0]
    frames, _ = cloud_run(random_vapour(shape, rng, mean=0.1), np.zeros(shape), s, 150, every=50,
                          source=source)
    assert frames.shape == (4,) + shape
    profile = frames[-1].sum(axis=(0, 2))
    top_of_clouds = 0.75 * (16 - 1)
    assert profile[:5].sum() < 1e-3 * profile.sum()  # no fog on the warm ground
    assert profile[int(np.ceil(top_of_clouds)) + 1:].sum() < 1e-3 * profile.sum()  # capped
    assert frames[0].sum() == 0 and frames[1].sum() < frames[2].sum() < frames[3].sum()  # growing


def test_diffusion_of_a_sine_mode_decays_by_the_closed_form_factor():
    """On the periodic x axis, sin(2 pi m i / n) is an eigenvector of the 6-neighbour mean
    with eigenvalue (2 cos(theta) + 4) / 6, so one step multiplies it by 1 - D (1 - cos theta) / 3."""
    n, m, rate = 16, 3, 0.4
    theta = 2 * np.pi * m / n
    mode = np.sin(theta * np.arange(n))[:, None, None] * np.ones((1, 5, 4))
    np.testing.assert_allclose(diffuse(mode, rate), (1 - rate * (1 - np.cos(theta)) / 3) * mode, atol=1e-13)
    flat = np.full((5, 4, 3), 2.5)
    np.testing.assert_allclose(diffuse(flat, 0.7), flat)


def test_condensation_and_evaporation_closed_forms():
    v = np.full((3, 2, 3), 0.9)
    c = np.full((3, 2, 3), 0.05)
    s = np.array([0.5, 1.0]).reshape(1, 2, 1)
    v2, c2 = cloud_step(v, c, s, vapour_diffusion=0, cloud_diffusion=0, buoyancy=0,
                        condensation=0.25, evaporation=0.5)
    np.testing.assert_allclose(c2[:, 0], 0.05 + 0.25 * 0.4)  # lower layer: 0.4 over saturation
    np.testing.assert_allclose(c2[:, 1], 0.0, atol=1e-15)  # upper: deficit 0.1 * 0.5 = 0.05 evaporates it all
    np.testing.assert_allclose(v2[:, 1], 0.95)


def test_inputs_not_modified_and_points():
    v = np.zeros((3, 4, 5))
    v[1, 2, 3] = 0.7
    before = v.copy()
    cloud_step(v, np.zeros_like(v), 1.0)
    np.testing.assert_array_equal(v, before)
    p, values = voxel_points(v, 0.5, spacing=0.5)
    np.testing.assert_allclose(p, [[0.0, 1.25, 0.5]])
    np.testing.assert_allclose(values, [0.7])
    np.testing.assert_allclose(saturation_profile(5, 1.0, 0.2, 0.5, 0.6).ravel(), [1.0, 0.6, 0.2, 0.4, 0.6])


def test_bad_input(monkeypatch):
    g = np.zeros((3, 3, 3))
    with pytest.raises(ValueError, match="`vapour` must have 3 dimension"):
        cloud_step(np.zeros((3, 3)), np.zeros((3, 3)), 1.0)
    with pytest.raises(ValueError, match="same shape"):
        cloud_step(g, np.zeros((3, 3, 4)), 1.0)
    with pytest.raises(ValueError, match=r"`cloud` must be >= 0.*index \(0, 1, 2\)"):
        bad = g.copy()
        bad[0, 1, 2] = -1
        cloud_step(g, bad, 1.0)
    with pytest.raises(ValueError, match=r"`buoyancy` must lie in \[0, 1\]; got 2"):
        cloud_step(g, g, 1.0, buoyancy=2)
    with pytest.raises(ValueError, match="`saturation` must broadcast"):
        cloud_step(g, g, np.ones(4))
    with pytest.raises(ValueError, match="`source` must be >= 0"):
        cloud_step(g, g, 1.0, source=-g - 1)
    with pytest.raises(ValueError, match="numpy Generator or a non-negative integer seed"):
        random_vapour((3, 3, 3), -5)
    with pytest.raises(ValueError, match="`steps` must be an integer >= 0"):
        cloud_run(g, g, 1.0, -1)
    monkeypatch.setattr(automata3d, "MAX_VOXELS", 20)
    with pytest.raises(ValueError, match="MAX_VOXELS = 20; set sandbox.automata.clouds.MAX_VOXELS"):
        cloud_step(g, g, 1.0)


# -- guards that could be bypassed or came too late ------------------------------------------------


@pytest.mark.parametrize("entry, words", [
    (lambda: random_vapour((10**5, 10**5, 10**5), 0), "MAX_VOXELS"),
    (lambda: saturation_profile(10**10), "`ny` = 10,000,000,000 exceeds the limit"),
    (lambda: random_vapour((8, 8, 8), 0, smoothing=10**7), "`smoothing` = 10,000,000 steps"),
    (lambda: cloud_run(np.zeros((4, 3, 4)), np.zeros((4, 3, 4)), 1.0, 10**8, every=10**8), "max_updates="),
])
def test_sizes_and_work_are_refused_before_allocating_or_looping(entry, words):
    peak, info = refusal_peak(entry)
    assert words in str(info.value)
    assert peak < 1_000_000


def test_cloud_run_counts_a_minimum_per_step_and_its_limit_is_finite():
    g = np.zeros((4, 3, 4))
    limit = 5 * automata3d.STEP_COST
    assert cloud_run(g, g, 1.0, 5, max_updates=limit)[0].shape == (6, 4, 3, 4)
    with pytest.raises(ValueError, match=r"2\.46e\+04 voxel updates \(a step counts at least 4,096\)"):
        cloud_run(g, g, 1.0, 6, max_updates=limit)
    for bad in (float("nan"), float("inf"), -1.0, True):
        with pytest.raises(ValueError, match="`max_updates` must be a"):
            cloud_run(g, g, 1.0, 1, max_updates=bad)


def test_cloud_run_checks_everything_even_for_zero_steps():
    g = np.zeros((4, 3, 4))
    cases = [(dict(buoyancy=float("nan")), "buoyancy"), (dict(saturation=np.ones(7)), "saturation"),
             (dict(saturation=None), "saturation"), (dict(source=-g - 1), "source"),
             (dict(evaporation=2.0), "evaporation"), (dict(cloud=np.zeros((4, 3, 5))), "cloud")]
    for change, name in cases:
        args = dict(vapour=g, cloud=g, saturation=1.0, steps=0)
        args.update(change)
        with pytest.raises(ValueError, match=f"`{name}`"):
            cloud_run(**args)
    with pytest.raises(ValueError, match="unknown rate"):
        cloud_run(g, g, 1.0, 0, bouyancy=0.5)


def test_cloud_run_equals_repeated_steps():
    rng = np.random.default_rng(4)
    v, c = rng.random((5, 4, 6)), rng.random((5, 4, 6)) * 0.2
    s, src = saturation_profile(4), rng.random((5, 1, 6)) * 0.01
    frames, v_end = cloud_run(v, c, s, 4, every=2, source=src, buoyancy=0.3)
    for _ in range(4):
        v, c = cloud_step(v, c, s, source=src, buoyancy=0.3)
    np.testing.assert_array_equal(frames[-1], c)
    np.testing.assert_array_equal(v_end, v)


# -- silent infinities from finite input -------------------------------------------------------------
@given(k=st.integers(0, 1022), seed=st.integers(0, 2**16))
@example(k=1022, seed=0)
@example(k=1000, seed=1)
def test_a_step_of_amounts_scaled_by_a_power_of_two_is_the_scaled_step(k, seed):
    """The rules are homogeneous of degree one, so a step commutes with an exact scaling by
    2^k, up to the top of the floating-point range: no overflow to inf or NaN on the way."""
    rng = np.random.default_rng(seed)
    v, c = rng.random((4, 3, 5)), rng.random((4, 3, 5)) * 0.3
    s, src = saturation_profile(3, 1.0, 0.2, 0.6, 0.8), rng.random((4, 3, 5)) * 0.01
    scale = 2.0**k
    v2, c2 = cloud_step(v * scale, c * scale, s * scale, source=src * scale)
    v1, c1 = cloud_step(v, c, s, source=src)
    np.testing.assert_array_equal(v2, v1 * scale)
    np.testing.assert_array_equal(c2, c1 * scale)
    g = rng.normal(size=(4, 3, 5))
    np.testing.assert_array_equal(diffuse(g * scale, 0.4), diffuse(g, 0.4) * scale)


def test_results_beyond_the_float_range_are_refused_not_infinite():
    full = np.full((2, 2, 2), 1.7e308)
    with pytest.raises(ValueError, match="exceeds the floating-point range"):
        cloud_step(full, full, 0.0, buoyancy=0.0, condensation=1.0)  # all cloud: 3.4e308
    with pytest.raises(ValueError, match="`mean`"):
        random_vapour((4, 4, 4), 0, mean=1e308)
    with pytest.raises(ValueError, match="`spacing`"):
        voxel_points(np.ones((3, 3, 3)), 0.5, spacing=1e308)
    mixed = np.where(np.arange(24).reshape(2, 3, 4) % 2, 1.7e308, -1.7e308)
    assert np.isfinite(diffuse(mixed, 1.0)).all()


def test_extreme_saturation_profiles_stay_finite_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for ground, coldest, inversion, top in [(1.7e308, 0.0, 1e-13, 1.7e308), (1.7e308, 1.7e308, 1.0, 0.0),
                                                (0.0, 1.7e308, 0.0, 1.7e308), (3.0, 0.15, 0.0, 1.5)]:
            profile = saturation_profile(9, ground, coldest, inversion, top).ravel()
            assert np.isfinite(profile).all() and profile.min() >= 0
            assert profile[0] == ground


def test_a_one_voxel_grid_of_vapour_has_the_mean_asked_for():
    np.testing.assert_allclose(random_vapour((1, 1, 1), 3, mean=0.5), [[[0.5]]])
    np.testing.assert_allclose(random_vapour((5, 1, 5), 3, mean=0.5, smoothing=400).mean(), 0.5)


# -- arguments checked at the public entry ---------------------------------------------------------
G = np.full((4, 3, 4), 0.3)


@pytest.mark.parametrize("entry, name", [
    (lambda: diffuse([[[1, 2]], [[3]]], 0.5), "grid"),
    (lambda: diffuse(G, 1.5), "rate"),
    (lambda: diffuse(G, True), "rate"),
    (lambda: diffuse(G, [0.5, 0.5]), "rate"),
    (lambda: diffuse(np.zeros((3, 3)), 0.5), "grid"),
    (lambda: saturation_profile(2.5), "ny"),
    (lambda: saturation_profile(True), "ny"),
    (lambda: saturation_profile(5, inversion=float("nan")), "inversion"),
    (lambda: cloud_step(G, G, True), "saturation"),
    (lambda: cloud_step(G, G, None), "saturation"),
    (lambda: cloud_step(G, G, [[1, 2], [3]]), "saturation"),
    (lambda: cloud_step(G, G, 1.0, buoyancy=True), "buoyancy"),
    (lambda: cloud_step(G, G, 1.0, condensation=np.array([0.1, 0.2])), "condensation"),
    (lambda: cloud_step(G, G, 1.0, source=np.ones((2, 2))), "source"),
    (lambda: cloud_step(G > 0, G, 1.0), "vapour"),
    (lambda: cloud_run(G, G, 1.0, 3.0), "steps"),
    (lambda: cloud_run(G, G, 1.0, 3, every=0), "every"),
    (lambda: random_vapour((4, 4.5, 4), 0), "shape[1]"),
    (lambda: random_vapour((4, 4), 0), "shape"),
    (lambda: random_vapour(64, 0), "shape"),
    (lambda: random_vapour((4, 4, 4), -1), "rng"),
    (lambda: random_vapour((4, 4, 4), 1.5), "rng"),
    (lambda: random_vapour((4, 4, 4), 0, smoothing=2.0), "smoothing"),
    (lambda: random_vapour((4, 4, 4), 0, smoothing=-1), "smoothing"),
    (lambda: random_vapour((4, 4, 4), 0, mean=True), "mean"),
    (lambda: voxel_points(G, float("nan")), "threshold"),
    (lambda: voxel_points(G, "0.5"), "threshold"),
    (lambda: voxel_points(G, 0.1, spacing=0), "spacing"),
])
def test_bad_arguments_are_refused_naming_the_parameter(entry, name):
    with pytest.raises(ValueError) as info:
        entry()
    assert f"`{name}`" in str(info.value), str(info.value)


@pytest.mark.parametrize("entry, name", [
    (lambda: diffuse(G, 0.5 + 0j), "rate"),
    (lambda: diffuse(G + 0j, 0.5), "grid"),
    (lambda: saturation_profile(5, ground=3 + 0j), "ground"),
    (lambda: saturation_profile(5, inversion=np.complex128(0.5)), "inversion"),
    (lambda: cloud_step(G, G, 1.0, buoyancy=0.5 + 0j), "buoyancy"),
    (lambda: cloud_step(G, G, 1.0 + 0j), "saturation"),
    (lambda: cloud_step(G, G, 1.0, source=G * 1j), "source"),
    (lambda: random_vapour((4, 4, 4), 0, mean=0.5 + 0j), "mean"),
    (lambda: voxel_points(G, 0.1 + 0j), "threshold"),
    (lambda: voxel_points(G, 0.1, spacing=1 + 0j), "spacing"),
])
def test_complex_input_is_refused_not_reduced_to_its_real_part(entry, name):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning would mean the real part was taken
        with pytest.raises(ValueError, match=re.escape(f"`{name}`")):
            entry()


def test_an_integer_seed_is_a_generator_seed():
    np.testing.assert_array_equal(random_vapour((4, 3, 4), 7), random_vapour((4, 3, 4), np.random.default_rng(7)))
