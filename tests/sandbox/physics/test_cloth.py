"""The mass-spring cloth: rest, energy, collisions, the implicit system, derivatives, blow-ups,
the collision grid and bad input."""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest

from sandbox.particles import PlaneCollider, SphereCollider
from sandbox.physics import cloth as cloth_module
from sandbox.physics import colliders as colliders_module
from sandbox.physics.cloth import Cloth, ClothInstabilityError
from sandbox.physics.integrators import UnstableStepError
from sandbox.physics.colliders import close_pairs, collision_tests


def hanging(**kw):
    """An 8 x 8 cloth hanging in the x-y plane from its two top corners."""
    args = dict(shape=(8, 8), spacing=0.1, damping=0.05, pins=["top_left", "top_right"],
                plane="xy")
    args.update(kw)
    return Cloth(**args)


def drape(**kw):
    """A 12 x 12 cloth falling onto a sphere that rests on the ground."""
    sphere = SphereCollider((0.0, 0.5, 0.0), 0.5, restitution=0.0)
    ground = PlaneCollider((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), restitution=0.0)
    args = dict(shape=(12, 12), spacing=0.1, origin=(-0.55, 1.1, -0.55),
                colliders=[sphere, ground])
    args.update(kw)
    return Cloth(**args), sphere, ground


def spring_energy_slow(cloth, x):
    """Σ ½ k (l - L)², one spring at a time."""
    total = 0.0
    for (i, j), k, rest in zip(cloth.springs, cloth.spring_stiffness, cloth.rest_lengths,
                               strict=True):
        total += 0.5 * k * (np.linalg.norm(x[j] - x[i]) - rest) ** 2
    return total


# ------------------------------------------------------------------ structure


def test_the_grid_has_its_structural_shear_and_bend_springs():
    rows, cols = 4, 5
    cloth = Cloth((rows, cols), 0.2, stiffness=(30.0, 20.0, 10.0))
    structural = rows * (cols - 1) + (rows - 1) * cols
    shear = 2 * (rows - 1) * (cols - 1)
    bend = rows * (cols - 2) + (rows - 2) * cols
    assert len(cloth.springs) == structural + shear + bend
    counts = {k: int(np.sum(cloth.spring_stiffness == k)) for k in (30.0, 20.0, 10.0)}
    assert counts == {30.0: structural, 20.0: shear, 10.0: bend}
    rest = dict(zip((30.0, 20.0, 10.0), (0.2, 0.2 * np.sqrt(2), 0.4), strict=True))
    np.testing.assert_allclose(cloth.rest_lengths, [rest[k] for k in cloth.spring_stiffness])
    assert len({tuple(sorted(p)) for p in cloth.springs.tolist()}) == len(cloth.springs)
    assert cloth.faces.shape == (2 * (rows - 1) * (cols - 1), 3)
    a, b, c = (cloth.positions[cloth.faces[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    np.testing.assert_allclose(normals / np.linalg.norm(normals, axis=1)[:, None],
                               [[0.0, 1.0, 0.0]] * len(normals), atol=1e-12)  # face +y


def test_corner_names_pin_the_corners():
    cloth = Cloth((3, 4), pins=["top_left", "top_right", "bottom_left", "bottom_right", 5])
    assert cloth.pinned.tolist() == [0, 3, 5, 8, 11]


def test_energy_of_one_stretched_spring_matches_the_hand_sum():
    cloth = Cloth((2, 2), 1.0, stiffness=(10.0, 4.0, 0.0), mass=2.0,
                  gravity=(0.0, -10.0, 0.0))
    cloth.positions[1, 0] += 0.5  # particle (0, 1) moved along +x
    cloth.velocities[2] = (0.0, 3.0, 0.0)
    # structural (0,1) stretched 1 -> 1.5; (1,3) from length 1 to |(-0.5, 0, 1)|
    l13 = np.hypot(0.5, 1.0)
    # shear (0,3) unchanged, (1,2) from sqrt 2 to |(-1.5, 0, 1)|
    l12 = np.hypot(1.5, 1.0)
    springs = 0.5 * 10 * (0.5**2 + (l13 - 1) ** 2) + 0.5 * 4 * (l12 - np.sqrt(2)) ** 2
    kinetic = 0.5 * 2.0 * 9.0
    assert cloth.energy() == pytest.approx(springs + kinetic, rel=1e-14)  # all at y = 0


# ------------------------------------------------------------------ rest and energy


@pytest.mark.parametrize("method,dt", [("semi-implicit", 1e-3), ("implicit", 1e-2)])
def test_a_cloth_at_rest_with_no_gravity_stays_at_rest(method, dt):
    cloth = Cloth((6, 7), 0.1, gravity=(0.0, 0.0, 0.0), pins=["top_left"])
    start = cloth.positions.copy()
    for _ in range(200):
        cloth.step(dt, method)
    np.testing.assert_allclose(cloth.positions, start, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cloth.velocities, 0.0, rtol=0, atol=1e-12)


@pytest.mark.parametrize("method,dt", [("semi-implicit", 1e-3), ("implicit", 1e-2)])
def test_a_hanging_damped_cloth_loses_energy_monotonically(method, dt):
    # checked at every step from the first one: with this damping (c / m = 5 per second)
    # no transient needs to be skipped; the tolerance only absorbs rounding and the
    # conjugate-gradient residual near rest (a few 1e-16 J)
    cloth = hanging()
    energy = [cloth.energy()]
    for _ in range(round(2.0 / dt)):
        cloth.step(dt, method)
        energy.append(cloth.energy())
    rises = np.diff(energy)
    assert rises.max() <= 1e-12 * abs(energy[0])
    assert energy[-1] < energy[0] - 0.02  # it really sagged and settled (J)
    assert np.abs(cloth.velocities).max() < 0.05  # nearly at rest after 2 s


def test_pinned_particles_do_not_move():
    cloth = hanging()
    start = cloth.positions[cloth.pinned].copy()
    cloth.run(0.5, 1e-3)
    cloth.run(0.5, 1e-2, "implicit")
    np.testing.assert_array_equal(cloth.positions[cloth.pinned], start)
    assert np.abs(cloth.positions - hanging().positions).max() > 0.01  # the rest sagged


def test_the_implicit_step_converges_to_the_motion_at_first_order():
    # reference: semi-implicit Euler at a tiny step; backward Euler's error after 0.1 s
    # halves with the step (order 1)
    reference = hanging()
    reference.run(0.1, 1e-5)
    errors = []
    for dt in (4e-4, 2e-4, 1e-4):
        cloth = hanging(cg_rtol=1e-12)
        cloth.run(0.1, dt, "implicit")
        errors.append(np.abs(cloth.positions - reference.positions).max())
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    np.testing.assert_allclose(orders, 1.0, atol=0.1)
    moved = np.abs(reference.positions - hanging().positions).max()
    assert errors[-1] < 0.01 * moved  # and small against the motion itself


# ------------------------------------------------------------------ collisions


@pytest.mark.parametrize("method,dt", [("semi-implicit", 1e-3), ("implicit", 5e-3)])
def test_no_particle_ends_inside_the_sphere_or_the_ground(method, dt):
    cloth, sphere, ground = drape()
    touched = 0
    for _ in range(round(1.0 / dt)):
        cloth.step(dt, method)
        d_sphere = sphere.signed_distance(cloth.positions)
        assert d_sphere.min() >= -1e-12  # the projection lands on the surface, up to rounding
        assert ground.signed_distance(cloth.positions).min() >= -1e-12
        touched = max(touched, int(np.sum(d_sphere < 1e-9)))
    assert touched >= 10  # the cloth really lay on the sphere


def test_a_particle_in_contact_keeps_no_inward_velocity():
    cloth = Cloth((2, 2), 0.1, gravity=(0.0, 0.0, 0.0), damping=0.0,
                  colliders=[PlaneCollider((0, 0, 0), (0, 1, 0), restitution=0.0)],
                  origin=(0.0, 0.05, 0.0))
    cloth.velocities[:] = (1.0, -10.0, 0.0)
    cloth.step(0.01)
    np.testing.assert_allclose(cloth.positions[:, 1], 0.0, atol=1e-15)
    np.testing.assert_allclose(cloth.velocities, [[1.0, 0.0, 0.0]] * 4, atol=1e-12)


# ------------------------------------------------------------------ derivatives


def perturbed(cloth, rng, scale=0.03):
    return cloth.positions + rng.normal(0.0, scale, cloth.positions.shape)


def test_spring_forces_are_minus_the_gradient_of_the_spring_energy():
    rng = np.random.default_rng(1)
    cloth = Cloth((3, 4), 0.1, stiffness=(50.0, 20.0, 5.0))
    x = perturbed(cloth, rng)
    assert cloth.spring_energy(x) == pytest.approx(spring_energy_slow(cloth, x), rel=1e-12)
    eps = 1e-6
    grad = np.zeros_like(x)
    for p, a in itertools.product(range(cloth.n), range(3)):
        up, down = x.copy(), x.copy()
        up[p, a] += eps
        down[p, a] -= eps
        grad[p, a] = (cloth.spring_energy(up) - cloth.spring_energy(down)) / (2 * eps)
    np.testing.assert_allclose(cloth.spring_forces(x), -grad, rtol=0, atol=1e-7)


def finite_difference_jacobian(cloth, x, eps=1e-6):
    J = np.zeros((3 * cloth.n, 3 * cloth.n))
    for p, a in itertools.product(range(cloth.n), range(3)):
        up, down = x.copy(), x.copy()
        up[p, a] += eps
        down[p, a] -= eps
        column = (cloth.spring_forces(up) - cloth.spring_forces(down)) / (2 * eps)
        J[:, 3 * p + a] = column.ravel()
    return J


def test_the_force_jacobian_matches_finite_differences():
    rng = np.random.default_rng(2)
    cloth = Cloth((3, 3), 0.1, stiffness=(50.0, 20.0, 5.0))
    x = perturbed(cloth, rng)
    exact = cloth.force_jacobian(x, definite=False).toarray()
    np.testing.assert_allclose(exact, finite_difference_jacobian(cloth, x), rtol=0, atol=1e-6)
    np.testing.assert_array_equal(exact, exact.T)


def test_the_definite_jacobian_differs_only_for_compressed_springs():
    rng = np.random.default_rng(3)
    cloth = Cloth((3, 3), 0.1, stiffness=(50.0, 20.0, 5.0))
    stretched = 1.2 * cloth.positions + rng.normal(0.0, 1e-3, cloth.positions.shape)
    np.testing.assert_allclose(cloth.force_jacobian(stretched).toarray(),
                               cloth.force_jacobian(stretched, definite=False).toarray(),
                               rtol=0, atol=1e-12)
    squeezed = 0.8 * cloth.positions
    gap = cloth.force_jacobian(squeezed).toarray() - cloth.force_jacobian(
        squeezed, definite=False).toarray()
    assert np.abs(gap).max() > 1.0


def test_the_implicit_system_is_symmetric_positive_definite():
    cloth, _, _ = drape(shape=(5, 5), spacing=0.25, origin=(-0.5, 1.1, -0.5))
    cloth.run(0.6, 5e-3, "implicit")  # draped: some springs compressed, some stretched
    i, j = cloth.springs.T
    length = np.linalg.norm(cloth.positions[j] - cloth.positions[i], axis=1)
    assert (length < cloth.rest_lengths - 1e-4).any() and (length > cloth.rest_lengths).any()
    for dt in (1e-3, 1e-2, 0.1, 1.0):
        A, b = cloth.implicit_system(dt)
        dense = A.toarray()
        np.testing.assert_array_equal(dense, dense.T)
        assert np.linalg.eigvalsh(dense).min() > 0
        assert b.shape == (3 * cloth.n,)
    # the exact Jacobian would not be: at a long step the compressed springs win
    h = 1.0
    exact = cloth.force_jacobian(definite=False).toarray()
    raw = (cloth.mass + h * cloth.damping) * np.eye(3 * cloth.n) - h * h * exact
    assert np.linalg.eigvalsh(raw).min() < 0


def test_the_implicit_step_solves_its_system():
    cloth = hanging(cg_rtol=1e-10)
    cloth.run(0.3, 1e-2, "implicit")
    A, b = cloth.implicit_system(1e-2)
    v0 = cloth.velocities.copy()
    cloth.step(1e-2, "implicit")
    dv = (cloth.velocities - v0).ravel()
    assert np.linalg.norm(A @ dv - b) <= 1e-9 * np.linalg.norm(b)
    dense = np.linalg.solve(A.toarray(), b)
    np.testing.assert_allclose(dv, dense, rtol=0, atol=1e-9 * np.abs(dense).max())


# ------------------------------------------------------------------ stability


def test_the_stable_step_bound_is_below_the_true_limit():
    cloth = Cloth((4, 4), 0.1, gravity=(0.0, 0.0, 0.0))
    stiffness = -cloth.force_jacobian().toarray() / cloth.mass
    true_limit = 2.0 / np.sqrt(np.linalg.eigvalsh(stiffness).max())
    assert cloth.max_stable_dt <= true_limit
    assert cloth.max_stable_dt > 0.5 * true_limit


def test_semi_implicit_blows_up_past_the_limit_where_implicit_stays_bounded():
    dt = 0.01
    cloth = hanging(damping=0.0)
    assert dt > 3 * cloth.max_stable_dt
    with pytest.raises(ClothInstabilityError) as caught:
        cloth.run(2.0, dt)
    message = str(caught.value)
    assert re.search(r"at step \d+ ", message), message
    error = caught.value
    assert isinstance(error, UnstableStepError)  # one except catches the integrators' too
    assert f"at step {error.step} " in message and error.dt == dt
    assert error.limit == pytest.approx(cloth.max_stable_dt)
    assert error.t == pytest.approx(error.step * dt)  # the time the failed step reached
    assert "smaller dt" in message and "method='implicit'" in message
    assert np.isfinite(cloth.positions).all() or "not finite" in message
    stable = hanging(damping=0.0)
    clip = stable.run(2.0, dt, "implicit")
    assert np.isfinite(clip.positions).all()
    assert clip.energy.max() <= clip.energy[0] + 1e-9
    # and below the safe bound semi-implicit Euler is bounded too
    calm = hanging(damping=0.0)
    clip = calm.run(0.5, 0.9 * calm.max_stable_dt)
    # symplectic Euler keeps an O(h) energy error that stays bounded (here below 0.1 %)
    assert np.abs(clip.energy - clip.energy[0]).max() <= 2e-3 * abs(clip.energy[0])


# ------------------------------------------------------------------ runs


def test_run_records_frames_at_their_times():
    cloth = hanging()
    clip = cloth.run(0.5, 1e-3, frames=11)
    np.testing.assert_allclose(clip.t, np.linspace(0.0, 0.5, 11), atol=1e-12)
    assert clip.positions.shape == (11, 64, 3)
    np.testing.assert_array_equal(clip.positions[-1], cloth.positions)
    assert clip.energy[-1] == cloth.energy()
    assert clip.faces.shape == (2 * 7 * 7, 3) and clip.faces.max() == 63
    every = hanging().run(0.01, 1e-3)
    assert every.positions.shape == (11, 64, 3)


# ------------------------------------------------------------------ collision grid


def brute_force_pairs(p, radius):
    """Every pair i < j closer than radius, one pair at a time."""
    return [[i, j] for i in range(len(p)) for j in range(i + 1, len(p))
            if np.linalg.norm(p[i] - p[j]) < radius]


@pytest.mark.parametrize("radius", [0.05, 0.1, 0.3, 2.0])
def test_the_grid_finds_exactly_the_brute_force_pairs(radius):
    rng = np.random.default_rng(4)
    p = rng.uniform(-1.0, 1.0, (250, 3)) * [1.0, 0.2, 1.0]
    assert close_pairs(p, radius).tolist() == brute_force_pairs(p, radius)


def test_the_grid_finds_the_pairs_of_a_draped_cloth():
    cloth, _, _ = drape(shape=(10, 10))
    cloth.run(0.8, 2e-3)
    for radius in (0.05, 0.1, 0.1 * np.sqrt(2) + 1e-9):
        assert close_pairs(cloth.positions, radius).tolist() == brute_force_pairs(
            cloth.positions, radius)


def test_collision_tests_count_both_ways():
    cloth, sphere, ground = drape(shape=(20, 20), spacing=0.05)
    counts = cloth.collision_tests()
    n = 400
    assert counts.particles == n and counts.brute_force_pairs == n * (n - 1) // 2
    assert counts.collider_tests == 2 * n
    assert counts.close_pairs == 0  # a flat cloth: neighbours sit at the spacing, not closer
    assert 0 < counts.grid_pairs < counts.brute_force_pairs / 20
    near = collision_tests(cloth.positions, 0.051)
    assert near.close_pairs == 2 * 20 * 19  # the structural neighbours
    assert near.grid_pairs >= near.close_pairs


def test_too_many_candidates_is_refused(monkeypatch):
    monkeypatch.setattr(colliders_module, "MAX_CANDIDATE_PAIRS", 10)
    with pytest.raises(ValueError, match="radius.*MAX_CANDIDATE_PAIRS"):
        close_pairs(np.zeros((10, 3)), 1.0)


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(shape=(1, 5)), "`shape` must be an integer >= 2"),
        (dict(shape=(5,)), "`shape` must be \\(rows, cols\\)"),
        (dict(shape=(4, 4), stiffness=-1.0), "`stiffness` must be non-negative"),
        (dict(shape=(4, 4), stiffness=(1.0, 2.0)), "`stiffness` must be one number or three"),
        (dict(shape=(4, 4), mass=-0.1), "`mass`"),
        (dict(shape=(4, 4), mass=0.0), "`mass`"),
        (dict(shape=(4, 4), damping=-1.0), "`damping`"),
        (dict(shape=(4, 4), spacing=0.0), "`spacing`"),
        (dict(shape=(4, 4), pins=[16]), "`pins` must lie in \\[0, 16\\)"),
        (dict(shape=(4, 4), pins=[-1]), "`pins` must lie in"),
        (dict(shape=(4, 4), pins=["middle"]), "`pins` names must be one of"),
        (dict(shape=(4, 4), pins=[1.5]), "`pins` must hold integers"),
        (dict(shape=(4, 4), colliders=["sphere"]), "`colliders` must hold"),
        (dict(shape=(4, 4), plane="yz"), "`plane`"),
        (dict(shape=(4, 4), gravity=(0.0, np.nan, 0.0)), "`gravity`"),
    ],
)
def test_bad_cloth_arguments_name_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Cloth(**kwargs)


def test_a_cloth_beyond_the_limit_says_how_to_raise_it(monkeypatch):
    monkeypatch.setattr(cloth_module, "MAX_CLOTH_PARTICLES", 100)
    with pytest.raises(ValueError, match="MAX_CLOTH_PARTICLES = 100.*raise"):
        Cloth((11, 10))
    assert Cloth((10, 10)).n == 100


@pytest.mark.parametrize("dt", [0.0, -1e-3, np.nan, "0.1"])
def test_a_bad_step_is_refused(dt):
    cloth = Cloth((3, 3))
    with pytest.raises(ValueError, match="`dt`"):
        cloth.step(dt)
    with pytest.raises(ValueError, match="`dt`"):
        cloth.run(1.0, dt)
    with pytest.raises(ValueError, match="`dt`"):
        cloth.implicit_system(dt)


def test_bad_run_arguments_are_refused(monkeypatch):
    cloth = Cloth((3, 3))
    with pytest.raises(ValueError, match="`method`"):
        cloth.step(1e-3, "explicit")
    with pytest.raises(ValueError, match="`frames`"):
        cloth.run(1.0, 1e-3, frames=1)
    with pytest.raises(ValueError, match="`duration`"):
        cloth.run(-1.0, 1e-3)
    monkeypatch.setattr(cloth_module, "MAX_RUN_STEPS", 100)
    with pytest.raises(ValueError, match="MAX_RUN_STEPS"):
        cloth.run(1.0, 1e-3)
    monkeypatch.setattr(cloth_module, "MAX_CLIP_BYTES", 9 * 24 * 10)
    with pytest.raises(ValueError, match="`frames`.*MAX_CLIP_BYTES"):
        cloth.run(0.011, 1e-3, frames=11)
    assert cloth.t == 0.0  # nothing was stepped
    assert cloth.run(0.009, 1e-3, frames=10).positions.shape == (10, 9, 3)  # at the limit
