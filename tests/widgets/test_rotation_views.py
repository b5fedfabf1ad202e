"""Tests for widgets.rotation_views: the race ships the core's samples, the matrix blend is
shown exactly, and the collapsing object is the core's matrix applied to the vertices.

Headless; tests/browser/test_chapter_04.py plays the race in a real browser.
"""

import numpy as np
import pytest
import pythreejs as p3

from sandbox.keyframing import Track
from sandbox.rotations import (
    QuaternionTrack,
    euler_from_quat,
    matrix_from_quat,
    matrix_lerp,
    quat_angle_between,
    quat_de_casteljau,
    quat_from_axis_angle,
    quat_from_euler,
    quat_slerp,
    random_quat,
)
from widgets.base.convert import threejs_quat_from_quat, threejs_quat_tuple
from widgets.base.static_figure import StaticFigure
from widgets.rotation_views import (
    DEFAULT_METHODS,
    METHODS,
    InterpolationRace,
    MatrixLerpDemo,
    airplane_triangles,
    angular_speed,
    angular_speed_figure,
    chord_projection_figure,
    default_race_keys,
    matrix_lerp_2d_figure,
    race_samples,
    sample_method,
    slerp_nlerp_figure,
)

TIMES, KEYS = default_race_keys()


def same_rotations(a, b, tol=1e-9):
    return float(np.max(quat_angle_between(a, b))) < tol


@pytest.fixture(scope="module")
def race():
    return InterpolationRace()


# -- the race ships exactly the core's samples ------------------------------------------------
def test_one_player_one_airplane_per_method_spaced_along_x(race):
    assert tuple(race.airplanes) == DEFAULT_METHODS
    xs = [race.airplanes[m].position[0] for m in DEFAULT_METHODS]
    assert xs == sorted(xs) and len(set(np.round(np.diff(xs), 9))) == 1
    assert {race.airplanes[m].position[1:] for m in DEFAULT_METHODS} == {(1.0, 0.0)}
    names = sorted(track.name for track in race.player.tracks)
    expected = [f"race-{m}.quaternion" for m in DEFAULT_METHODS] + ["race-matrix.scale"]
    assert names == sorted(expected)
    assert race.player.duration == pytest.approx(TIMES[-1] - TIMES[0])


def test_tracks_shipped_equal_the_core_samples(race):
    by_name = {track.name: track for track in race.player.tracks}
    for method, (t, q, _scale) in race.samples.items():
        track = by_name[f"race-{method}.quaternion"]
        assert isinstance(track, p3.QuaternionKeyframeTrack)
        np.testing.assert_array_equal(track.times, t.astype(np.float32))
        np.testing.assert_array_equal(track.values, threejs_quat_from_quat(q).astype(np.float32))
    np.testing.assert_array_equal(by_name["race-matrix.scale"].values,
                                  race.samples["matrix"][2].astype(np.float32))


@pytest.mark.parametrize("method", ["slerp", "nlerp", "squad"])
def test_quaternion_methods_are_the_quaternion_track(race, method):
    t, q, scale = race.samples[method]
    assert same_rotations(q, QuaternionTrack(TIMES, KEYS, method)(t + TIMES[0]))
    np.testing.assert_array_equal(scale, 1.0)
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)  # sign-aligned: no flips for three.js


def test_euler_method_interpolates_the_keys_angles(race):
    t, q, _ = race.samples["euler"]
    angles = np.unwrap(euler_from_quat(KEYS, "XYZ"), axis=0)
    assert np.all(np.abs(np.diff(angles, axis=0)) <= np.pi)
    expected = quat_from_euler(Track(TIMES, angles, "linear")(t + TIMES[0]), "XYZ")
    assert same_rotations(q, expected)


def test_matrix_method_is_exactly_the_element_wise_blend(race):
    t, q, scale = race.samples["matrix"]
    R = matrix_from_quat(KEYS)
    shown = matrix_from_quat(q) * scale[:, None, :]  # rotation times scale along local axes
    for k in range(len(TIMES) - 1):
        inside = (t >= TIMES[k] - TIMES[0]) & (t <= TIMES[k + 1] - TIMES[0])
        x = (t[inside] + TIMES[0] - TIMES[k]) / (TIMES[k + 1] - TIMES[k])
        np.testing.assert_allclose(shown[inside], matrix_lerp(R[k], R[k + 1], x), atol=1e-9)
    assert scale.min() < 0.5  # it visibly shrinks between keys
    np.testing.assert_allclose(np.linalg.det(shown), np.prod(scale, axis=1), atol=1e-9)


def test_every_method_passes_through_the_keys():
    for method in DEFAULT_METHODS:
        q, scale = sample_method(method, TIMES, KEYS, TIMES)
        assert same_rotations(q, KEYS), method
        np.testing.assert_allclose(scale, 1.0, atol=1e-12)
    q, _ = sample_method("bezier", TIMES, KEYS, TIMES)  # control points: only the ends
    assert same_rotations(q[[0, -1]], KEYS[[0, -1]])
    assert same_rotations(q, quat_de_casteljau(KEYS, (TIMES - TIMES[0]) / (TIMES[-1] - TIMES[0])))


def test_slerp_speed_is_constant_per_segment_and_nlerp_is_not(race):
    t, q, _ = race.samples["slerp"]
    mid, speed = angular_speed(t, q)
    inside = (mid > 0.05) & (mid < TIMES[1] - TIMES[0] - 0.05)
    step = quat_angle_between(KEYS[0], KEYS[1]) / (TIMES[1] - TIMES[0])
    np.testing.assert_allclose(speed[inside], step, rtol=1e-6)
    _, speed_n = angular_speed(*race.samples["nlerp"][:2])
    assert np.ptp(speed_n[inside]) > 0.1 * step


def test_general_keys_refuse_the_matrix_method_with_the_reason():
    Q = random_quat(np.random.default_rng(0), 3)
    with pytest.raises(ValueError, match="one of the object's own axes"):
        sample_method("matrix", [0.0, 1.0, 2.0], Q, np.linspace(0, 2, 9))
    race = InterpolationRace(methods=("slerp", "matrix"))
    before = race.player.tracks
    race.set_keys([0.0, 1.0, 2.0], Q)
    assert race.message.level == "error" and "own axes" in race.message.text
    assert race.player.tracks == before  # the old clip stays
    race.set_keys(TIMES, KEYS)
    assert race.message.text == ""


def test_set_keys_replaces_the_clip_and_the_plot():
    race = InterpolationRace(methods=("slerp", "nlerp"))
    png = race.plot.value
    keys = np.array([quat_from_axis_angle([0, 1, 0], a, degrees=True) for a in (0, 90, 170)])
    race.set_keys([0.0, 1.0, 3.0], keys)
    assert race.player.duration == pytest.approx(3.0)
    assert race.plot.value != png
    t, q, _ = race.samples["slerp"]
    assert same_rotations(q, QuaternionTrack([0.0, 1.0, 3.0], keys)(t))


def test_bad_race_arguments():
    with pytest.raises(ValueError, match="`method` must be one of"):
        InterpolationRace(methods=("slerp", "cubic"))
    with pytest.raises(ValueError, match="each method once"):
        InterpolationRace(methods=("slerp", "slerp"))
    with pytest.raises(ValueError, match="give both"):
        InterpolationRace(times=TIMES)


def test_race_samples_start_at_zero_and_share_times():
    samples = race_samples(TIMES + 5.0, KEYS, ("slerp", "euler"), fps=20)
    (t1, *_), (t2, *_) = samples.values()
    np.testing.assert_array_equal(t1, t2)
    assert t1[0] == 0.0 and t1[-1] == pytest.approx(TIMES[-1] - TIMES[0])


def test_speed_figure_has_one_line_per_method():
    fig = angular_speed_figure(TIMES, KEYS)
    assert isinstance(fig, StaticFigure)
    labels = [line.get_label() for line in fig.axes[0].get_lines()
              if not line.get_label().startswith("_")]
    assert labels == [METHODS[m][0] for m in DEFAULT_METHODS]


# -- the collapsing object ------------------------------------------------------------------
def test_matrix_demo_applies_the_core_blend_to_the_vertices():
    demo = MatrixLerpDemo(u=0.5)
    M = demo.blend()
    np.testing.assert_allclose(M, np.diag([0.0, 0.0, 1.0]), atol=1e-12)  # squashed onto z
    positions = demo.blended.geometry.attributes["position"].array
    np.testing.assert_allclose(positions, (demo.points @ M.T).astype(np.float32))
    assert np.abs(positions[:, :2]).max() < 1e-6 and np.ptp(positions[:, 2]) > 1.0
    assert "flattened" in demo.readout.value and "+0.000" in demo.readout.value
    assert tuple(demo.rigid.quaternion) == threejs_quat_tuple(quat_slerp(demo.q0, demo.q1, 0.5))
    assert quat_angle_between(demo.q0, quat_slerp(demo.q0, demo.q1, 0.5),
                              degrees=True) == pytest.approx(90.0)  # slerp passes the identity


def test_matrix_demo_slider_moves_the_vertices():
    demo = MatrixLerpDemo(u=0.0)
    np.testing.assert_allclose(demo.blended.geometry.attributes["position"].array,
                               (demo.points @ demo.R0.T).astype(np.float32), atol=1e-7)
    demo.slider.value = 0.3
    M = matrix_lerp(demo.R0, demo.R1, 0.3)
    np.testing.assert_allclose(demo.blended.geometry.attributes["position"].array,
                               (demo.points @ M.T).astype(np.float32), atol=1e-7)
    assert "det M = +0.160" in demo.readout.value  # (1 - 2u)^2 in the xy-plane, 1 along z


def test_matrix_demo_refuses_non_rotations():
    with pytest.raises(ValueError, match="`R1`"):
        MatrixLerpDemo(R1=np.diag([1.0, 1.0, -1.0]))


def test_airplane_triangles_are_closed_boxes():
    points, parts = airplane_triangles()
    assert points.shape[1] == 3 and points.shape[0] % 3 == 0 and parts.shape == points.shape[:1]
    assert set(np.unique(parts)) == {0, 1}


# -- static figures ---------------------------------------------------------------------------
def test_2d_figure_collapses_to_the_null_matrix_at_half():
    fig = matrix_lerp_2d_figure()
    middle = fig.axes[2]  # top row, u = 0.5
    patch = middle.patches[0]
    np.testing.assert_allclose(patch.get_xy(), 0.0, atol=1e-12)
    turned = fig.axes[7].patches[0].get_xy()  # bottom row, u = 0.5: the F itself (identity)
    assert np.ptp(turned[:, 1]) > 1.0


def test_slerp_nlerp_and_chord_figures_build():
    assert len(slerp_nlerp_figure().axes) == 2
    fig = chord_projection_figure(steps=4)
    assert isinstance(fig, StaticFigure) and fig._repr_png_()[:4] == b"\x89PNG"


# -- the lab contract: compute -> show, the state kept on a refusal --------------------------
def test_the_race_is_a_clip_lab_over_its_keys():
    race = InterpolationRace(methods=("slerp", "squad"))
    assert race.children == (race.player.widget, race.message.widget, race.plot)
    assert "anima-race" in race._dom_classes
    np.testing.assert_array_equal(race.state["times"], TIMES)
    assert race.samples is race.state["samples"] and race.figure is race.state["figure"]
    assert race.state["duration"] == race.player.duration == pytest.approx(TIMES[-1] - TIMES[0])


def test_a_refused_key_set_keeps_the_keys_that_are_shown():
    race = InterpolationRace(methods=("slerp", "matrix"))
    state = race.state
    race.set_keys([0.0, 1.0, 2.0], random_quat(np.random.default_rng(1), 3))
    assert race.state is state and race.message.level == "error"
    race.update()  # recomputes the keys still shown, not the refused ones
    assert race.message.text == "" and race.state is not state
    np.testing.assert_array_equal(race.state["times"], TIMES)
    for method, (_t, q, _scale) in state["samples"].items():
        np.testing.assert_array_equal(race.samples[method][1], q)


def test_matrix_demo_is_a_lab_whose_refused_blend_keeps_the_shape(monkeypatch):
    import widgets.rotation_views as views

    demo = MatrixLerpDemo(u=0.25)
    view, row, message, readout = demo.children
    assert (view, list(row.children), message, readout) == (
        demo.viewer.widget, [demo.slider], demo.message.widget, demo.readout)
    assert demo.state["u"] == 0.25 and demo.state["det"] == pytest.approx(0.25)  # (1 - 2u)^2
    positions = demo.blended.geometry.attributes["position"].array

    def refuse(*args, **kwargs):
        raise ValueError("`u` must lie in [0, 1]; got 2")

    monkeypatch.setattr(views, "matrix_lerp", refuse)
    demo.slider.value = 0.5
    assert demo.message.level == "error" and "`u`" in demo.message.text
    assert demo.state["u"] == 0.25
    assert demo.blended.geometry.attributes["position"].array is positions
    monkeypatch.undo()
    demo.slider.value = 0.6
    assert demo.message.text == "" and demo.state["det"] == pytest.approx(0.04)
