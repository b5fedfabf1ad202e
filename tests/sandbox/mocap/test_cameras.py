"""Tests for sandbox.mocap.cameras: projection against the 3 x 4 matrix written out; the DLT
recovers a synthetic camera's K, R and t; triangulation of noise-free pixels is exact for 2, 3
and 8 cameras and agrees with a per-point SVD oracle; its error with noisy pixels falls as
cameras are added; hidden points are masked, never NaN; nearly parallel views warn with the
angle; bad input names the parameter."""

import warnings

import numpy as np
import pytest

from sandbox.mocap import (
    Camera,
    ParallaxWarning,
    calibrate_dlt,
    look_at_camera,
    ring_of_cameras,
    triangulate,
)


def volume(rng, n):
    """n points in a 2 x 2 x 2 capture volume round (0, 1, 0)."""
    return rng.uniform(-1.0, 1.0, (n, 3)) + [0.0, 1.0, 0.0]


def skewed_camera():
    """A camera with unequal focal lengths, skew and an off-centre principal point."""
    base = look_at_camera([2.5, 1.8, 4.0], [0.2, 0.9, -0.1])
    K = np.array([[900.0, 1.5, 310.0], [0.0, 870.0, 250.0], [0.0, 0.0, 1.0]])
    return Camera(K, base.R, base.t)


def svd_triangulate(cameras, pixels):
    """Oracle: the homogeneous DLT of Hartley & Zisserman, one point at a time, by SVD."""
    out = []
    for n in range(pixels.shape[1]):
        rows = []
        for c, cam in enumerate(cameras):
            P = cam.projection_matrix
            u, v = pixels[c, n]
            rows += [u * P[2] - P[0], v * P[2] - P[1]]
        X = np.linalg.svd(np.array(rows))[2][-1]
        out.append(X[:3] / X[3])
    return np.array(out)


def test_projection_is_the_projection_matrix_applied():
    cam = skewed_camera()
    X = volume(np.random.default_rng(0), 50)
    h = np.hstack([X, np.ones((50, 1))]) @ cam.projection_matrix.T
    np.testing.assert_allclose(cam.project(X), h[:, :2] / h[:, 2:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(cam.R @ cam.center + cam.t, 0.0, atol=1e-12)
    assert cam.in_front(X).all() and not cam.in_front(2 * cam.center - X).any()


def test_look_at_puts_the_target_at_the_image_centre_and_up_up():
    cam = look_at_camera([1.0, 2.0, 5.0], [0.0, 1.0, 0.0], focal=500.0, image_size=(800, 600))
    np.testing.assert_allclose(cam.project([0.0, 1.0, 0.0]), [400.0, 300.0], atol=1e-9)
    above = cam.project([0.0, 1.5, 0.0])
    assert above[1] < 300.0  # image v grows downwards
    assert np.linalg.det(cam.R) == pytest.approx(1.0)
    assert cam.in_image([0.0, 1.0, 0.0]) and not cam.in_image([50.0, 1.0, 0.0])


def test_ring_spreads_the_cameras_evenly_round_the_target():
    cams = ring_of_cameras(6, radius=4.0, height=2.0, target=(0.5, 1.0, -0.5))
    centres = np.array([c.center for c in cams])
    np.testing.assert_allclose(np.linalg.norm(centres[:, [0, 2]] - [0.5, -0.5], axis=1), 4.0)
    np.testing.assert_allclose(centres[:, 1], 2.0)
    gaps = np.diff(np.unwrap(np.arctan2(centres[:, 0] - 0.5, centres[:, 2] + 0.5)))
    np.testing.assert_allclose(gaps, 2 * np.pi / 6)
    for cam in cams:
        np.testing.assert_allclose(cam.project([0.5, 1.0, -0.5]), [320.0, 240.0], atol=1e-9)


def test_dlt_recovers_k_r_t_of_a_synthetic_camera():
    cam = skewed_camera()
    X = volume(np.random.default_rng(1), 20)
    found = calibrate_dlt(X, cam.project(X))
    np.testing.assert_allclose(found.K, cam.K, rtol=1e-8)
    np.testing.assert_allclose(found.R, cam.R, atol=1e-8)
    np.testing.assert_allclose(found.t, cam.t, atol=1e-8)
    assert found.K[0, 0] > 0 and found.K[1, 1] > 0 and np.linalg.det(found.R) > 0


@pytest.mark.parametrize("seed", range(5))
def test_dlt_from_six_points_in_general_position(seed):
    rng = np.random.default_rng(seed)
    cam = ring_of_cameras(5, start_angle=rng.uniform(0, 2 * np.pi))[seed]
    X = volume(rng, 6)
    found = calibrate_dlt(X, cam.project(X))
    np.testing.assert_allclose(found.projection_matrix, cam.projection_matrix, rtol=1e-6,
                               atol=1e-6 * np.abs(cam.projection_matrix).max())


@pytest.mark.parametrize("n_cameras", [2, 3, 8])
def test_noise_free_triangulation_is_exact(n_cameras):
    cams = ring_of_cameras(n_cameras)
    X = volume(np.random.default_rng(n_cameras), 500).reshape(50, 10, 3)
    found = triangulate(cams, np.stack([c.project(X) for c in cams]))
    assert found.points.shape == (50, 10, 3) and found.valid.all()
    np.testing.assert_allclose(found.points, X, rtol=0, atol=1e-9)


def test_triangulation_agrees_with_a_per_point_svd_oracle_on_noisy_pixels():
    rng = np.random.default_rng(3)
    cams = ring_of_cameras(4)
    X = volume(rng, 40)
    pixels = np.stack([c.project(X) for c in cams]) + rng.normal(0.0, 0.5, (4, 40, 2))
    found = triangulate(cams, pixels).points
    oracle = svd_triangulate(cams, pixels)
    # both minimise an algebraic error of the same equations, weighted differently per view,
    # so with noise they differ by a fraction of the noise's effect (about 1 mm here)
    assert np.abs(found - X).max() < 0.01
    np.testing.assert_allclose(found, oracle, atol=2e-3)


def test_error_falls_as_cameras_are_added():
    rng = np.random.default_rng(7)
    X = volume(rng, 4000)
    rms = {}
    for n in (2, 4, 8):
        cams = ring_of_cameras(n, start_angle=0.3)
        pixels = np.stack([c.project(X) for c in cams]) + rng.normal(0.0, 1.0, (n, 4000, 2))
        found = triangulate(cams, pixels).points
        rms[n] = np.sqrt(np.mean(np.sum((found - X) ** 2, axis=-1)))
    assert rms[8] < rms[4] < rms[2]
    assert rms[8] <= 0.5 * rms[2]


def test_points_seen_by_fewer_than_two_cameras_are_masked_not_nan():
    cams = ring_of_cameras(3)
    X = volume(np.random.default_rng(2), 6)
    pixels = np.stack([c.project(X) for c in cams])
    visible = np.ones((3, 6), dtype=bool)
    visible[:, 0] = False  # nobody
    visible[1:, 1] = False  # one camera
    visible[2, 2] = False  # two cameras: still fine
    pixels[~visible] = np.nan  # hidden pixels may hold anything
    found = triangulate(cams, pixels, visible)
    assert found.valid.tolist() == [False, False, True, True, True, True]
    assert np.isfinite(found.points).all() and (found.points[:2] == 0).all()
    np.testing.assert_allclose(found.points[2:], X[2:], atol=1e-9)
    assert (found.parallax[:2] == 0).all() and (found.parallax[2:] > 0.5).all()


def test_a_point_seen_by_one_camera_is_never_valid_whatever_the_rounding():
    """A ray's cosine with itself can round below 1 (a "parallax" of 1e-8 rad): one camera
    alone must still give no point, for every one of many rays."""
    cams = ring_of_cameras(4)
    X = volume(np.random.default_rng(5), 2000)
    pixels = np.stack([c.project(X) for c in cams])
    visible = np.zeros((4, 2000), dtype=bool)
    visible[np.arange(2000) % 4, np.arange(2000)] = True  # each point in one camera only
    found = triangulate(cams, pixels, visible)
    assert not found.valid.any()
    assert (found.parallax == 0).all() and (found.points == 0).all()


def test_nearly_parallel_views_warn_with_the_angle():
    X = np.array([[0.0, 1.0, 0.0]])
    cams = [look_at_camera([x, 1.0, 10.0], [0.0, 1.0, 0.0]) for x in (0.0, 0.01)]
    pixels = np.stack([c.project(X) for c in cams])
    with pytest.warns(ParallaxWarning, match=r"1 of 1 points .* \(smallest 0\.001 rad\)"):
        found = triangulate(cams, pixels)
    np.testing.assert_allclose(found.points, X, atol=1e-6)
    wide = ring_of_cameras(2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        triangulate(wide, np.stack([c.project(X) for c in wide]))


def test_cameras_at_one_centre_are_refused():
    a = look_at_camera([0.0, 1.0, 5.0], [0.0, 1.0, 0.0])
    b = look_at_camera([0.0, 1.0, 5.0], [1.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="one centre"):
        triangulate([a, b], np.zeros((2, 3, 2)))


@pytest.mark.parametrize("args, word", [
    (lambda cams: ([cams[0]], np.zeros((1, 4, 2))), "at least two cameras"),
    (lambda cams: (cams, np.zeros((3, 4, 2))), "pixels"),
    (lambda cams: (cams, np.full((2, 4, 2), np.nan)), "pixels"),
    (lambda cams: (cams, np.zeros((2, 4, 2)), np.ones((2, 3), bool)), "visible"),
    (lambda cams: (cams, np.zeros((2, 4, 2)), np.ones((2, 4))), "visible"),
    (lambda cams: (cams[0], np.zeros((2, 4, 2))), "cameras"),
    (lambda cams: ([cams[0], "camera"], np.zeros((2, 4, 2))), "cameras"),
])
def test_bad_triangulation_input_names_the_parameter(args, word):
    with pytest.raises(ValueError, match=word):
        triangulate(*args(ring_of_cameras(2)))


def test_bad_calibration_input_names_the_problem():
    cam = skewed_camera()
    X = volume(np.random.default_rng(5), 10)
    with pytest.raises(ValueError, match="at least 6"):
        calibrate_dlt(X[:5], cam.project(X[:5]))
    with pytest.raises(ValueError, match="pixels"):
        calibrate_dlt(X, cam.project(X)[:9])
    flat = X.copy()
    flat[:, 1] = 1.0
    with pytest.raises(ValueError, match="one plane"):
        calibrate_dlt(flat, cam.project(flat))
    with pytest.raises(ValueError, match="pixels"):
        calibrate_dlt(X, np.full((10, 2), np.nan))
    # the same pixels seen by a camera looking the other way: every point is behind it
    behind = cam.center + (cam.center - X)
    with pytest.raises(ValueError, match="behind"):
        calibrate_dlt(behind, cam.project(X))


@pytest.mark.parametrize("K, R, t, word", [
    (np.eye(2), np.eye(3), np.zeros(3), "K"),
    ([[1, 0, 0], [1, 1, 0], [0, 0, 1]], np.eye(3), np.zeros(3), "upper triangular"),
    (np.diag([-1.0, 1.0, 1.0]), np.eye(3), np.zeros(3), "focal"),
    (np.eye(3), np.diag([1.0, 1.0, -1.0]), np.zeros(3), "reflection"),
    (np.eye(3), np.eye(3), np.zeros(2), "t"),
    (np.eye(3), np.eye(3), [0, np.nan, 0], "t"),
])
def test_bad_camera_names_the_parameter(K, R, t, word):
    with pytest.raises(ValueError, match=word):
        Camera(K, R, t)


def test_bad_placement_names_the_parameter():
    with pytest.raises(ValueError, match="target"):
        look_at_camera([0, 1, 0], [0, 1, 0])
    with pytest.raises(ValueError, match="focal"):
        look_at_camera([0, 1, 5], [0, 1, 0], focal=0.0)
    with pytest.raises(ValueError, match="`n`"):
        ring_of_cameras(1)
    with pytest.raises(ValueError, match="depth 0"):
        Camera(np.eye(3), np.eye(3), np.zeros(3)).project([1.0, 0.0, 0.0])
