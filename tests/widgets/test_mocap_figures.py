"""The chapter 09 figures draw what the core computes: every plotted curve, point and image is
recomputed here from sandbox.mocap (and, where one exists, from an independent oracle) and
compared with what the figure holds."""

import numpy as np
import pytest
from matplotlib.image import AxesImage
from matplotlib.patches import Circle

from sandbox.mocap import (
    ConstraintErrors,
    Performance,
    RetargetSweep,
    best_transition,
    body_capsules,
    bone_lengths,
    clean_foot_skate,
    contact_intervals,
    electromagnetic_readings,
    error_by_cameras,
    fill_gaps,
    filter_effect,
    joint_centres_from_pairs,
    joint_centres_from_single,
    pose_distance,
    skin_markers,
    smooth,
    stage_cameras,
    triangulate,
    walk,
)
from widgets.base.static_figure import StaticFigure
from widgets.mocap_figures import (
    bone_length_figure,
    cameras_figure,
    em_distortion_figure,
    filter_figure,
    foot_skate_figure,
    gap_figure,
    pose_distance_figure,
    retarget_figure,
    triangulation_figure,
)


def _lines(ax):
    """The axes' lines by label (matplotlib's own, starting with '_', left out)."""
    return {line.get_label(): line for line in ax.get_lines()
            if not line.get_label().startswith("_")}


def _xy(line):
    return tuple(np.asarray(a, dtype=float) for a in line.get_data())


@pytest.fixture(scope="module")
def stroll():
    perf = walk()
    markers, layout = skin_markers(perf)
    return perf, markers, layout


@pytest.mark.parametrize(("make", "panels"), [
    (em_distortion_figure, 1), (cameras_figure, 2), (filter_figure, 2), (gap_figure, 1),
    (bone_length_figure, 2), (foot_skate_figure, 4), (retarget_figure, 2),
    (pose_distance_figure, 2),  # the image and its colour bar
    (triangulation_figure, 2)])
def test_every_figure_draws_its_panels(make, panels):
    fig = make()
    assert isinstance(fig, StaticFigure) and len(fig.axes) == panels
    assert fig._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_em_readings_are_the_cores_and_the_region_is_outlined():
    centre, radius, strength = (0.3, 1.0, 0.2), 0.6, 0.08
    ax = em_distortion_figure(noise=0.004, strength=strength, radius=radius, center=centre,
                              direction=(1.0, 0.0, 0.5), cells=9, rng=3).axes[0]
    lines = _lines(ax)
    x, z = _xy(lines["true"])
    assert x.size == 81
    true = np.stack([x, np.full_like(x, 1.0), z], axis=-1)
    read = electromagnetic_readings(true[None], 0.004, 3, centre, radius, strength,
                                    (1.0, 0.0, 0.5))[0]
    np.testing.assert_allclose(np.c_[_xy(lines["measured"])], read[:, [0, 2]], atol=1e-12)
    (arrows,) = ax.collections
    np.testing.assert_allclose(arrows.U, read[:, 0] - x, atol=1e-12)
    np.testing.assert_allclose(arrows.V, read[:, 2] - z, atol=1e-12)
    (circle,) = [p for p in ax.patches if isinstance(p, Circle)]
    assert circle.center == (0.3, 0.2) and circle.radius == radius
    # outside the region only the noise moves a sensor; near its centre the field bends
    shift = np.linalg.norm(read - true, axis=1)
    far = np.hypot(x - 0.3, z - 0.2) > radius
    assert shift[far].max() < 5 * 0.004 * np.sqrt(3) and shift[~far].max() > 0.04


def test_the_camera_curves_are_error_by_cameras_with_and_without_the_body(stroll):
    perf, markers, _ = stroll
    segments, radii = body_capsules(perf)
    left, right = cameras_figure(step=4).axes
    plain = error_by_cameras(markers[::4])
    hidden = error_by_cameras(markers[::4], occluders=(segments[::4], radii))
    for label, (n, rms, recovered) in (("nothing hides", plain), ("the body hides", hidden)):
        x, y = _xy(_lines(left)[label])
        np.testing.assert_array_equal(x, n)
        np.testing.assert_allclose(y, rms * 1000.0, rtol=1e-12)
        x, y = _xy(_lines(right)[label])
        np.testing.assert_allclose(y, recovered * 100.0, rtol=1e-12)
    # nothing hidden: every marker-frame is recovered; hidden: two cameras lose many
    assert np.all(plain[2] == 1.0) and hidden[2][0] < 0.8 * hidden[2][-1]


def test_the_camera_figure_draws_given_markers_alone_and_refuses_lone_occluders(stroll):
    _, markers, _ = stroll
    left, _ = cameras_figure(markers[:20], step=5, counts=(2, 4)).axes
    (line,) = left.get_lines()
    _, rms, _ = error_by_cameras(markers[:20:5], counts=(2, 4))
    np.testing.assert_allclose(_xy(line)[1], rms * 1000.0, rtol=1e-12)
    with pytest.raises(ValueError, match="occluders"):
        cameras_figure(occluders=(np.zeros((1, 2, 3)), [0.1]))
    with pytest.raises(ValueError, match="step"):
        cameras_figure(step=0)


def test_the_filter_figure_draws_the_cores_filters_and_their_effect(stroll):
    perf, markers, layout = stroll
    cutoffs = (2.0, 4.0, 8.0)
    left, right = filter_figure(cutoffs=cutoffs, shown=4.0, noise=0.004, rng=5).axes
    m = layout.names.index("l_ankle_front")
    clean = markers[:, m, 1]
    noisy = electromagnetic_readings(markers[:, [m]], 0.004, 5)[:, 0, 1]
    lines = _lines(left)
    np.testing.assert_allclose(_xy(lines["measured"])[1], noisy, atol=1e-12)
    np.testing.assert_allclose(_xy(lines["truth"])[1], clean, atol=1e-12)
    dt = perf.frame_time
    for label, zero_phase in (("causal, 4 Hz", False), ("zero phase, 4 Hz", True)):
        np.testing.assert_allclose(_xy(lines[label])[1],
                                   smooth(noisy, 4.0, dt, zero_phase=zero_phase), atol=1e-12)
    points = _lines(right)
    for label, zero_phase in (("causal", False), ("zero phase", True)):
        effects = [filter_effect(clean, smooth(noisy, fc, dt, zero_phase=zero_phase), dt)
                   for fc in cutoffs]
        lag, residual = _xy(points[label])
        np.testing.assert_allclose(lag, [e.lag * 1000.0 for e in effects], rtol=1e-12)
        np.testing.assert_allclose(residual, [e.residual * 1000.0 for e in effects], rtol=1e-12)
    causal_lag, zero_lag = _xy(points["causal"])[0], _xy(points["zero phase"])[0]
    assert np.all(np.diff(causal_lag) < 0)  # a lower cut-off lags more
    assert np.abs(zero_lag).max() < causal_lag.min()
    with pytest.raises(ValueError, match="shown"):
        filter_figure(cutoffs=(2.0, 3.0), shown=4.0)


def test_the_gaps_are_filled_by_fill_gaps_and_the_long_one_is_left(stroll):
    perf, markers, layout = stroll
    gaps = ((20, 32), (95, 115))
    ax = gap_figure(marker="l_toe", axis="y", gaps=gaps, max_gap=15).axes[0]
    m = layout.names.index("l_toe")
    valid = np.ones(markers.shape[:2], dtype=bool)
    for a, b in gaps:
        valid[a:b, m] = False
    filled = fill_gaps(markers, valid, perf.times, 15)
    lines = _lines(ax)
    t, y = _xy(lines["filled"])
    np.testing.assert_allclose(t, perf.times[20:32], atol=1e-12)  # the 20-frame gap stays
    np.testing.assert_allclose(y, filled.points[20:32, m, 1], atol=1e-12)
    np.testing.assert_allclose(_xy(lines["truth"])[1], markers[:, m, 1], atol=1e-12)
    assert _xy(lines["captured"])[0].size == perf.n_frames - 12 - 20
    assert np.abs(y - markers[20:32, m, 1]).max() < 0.01  # a curve through a planted toe
    with pytest.raises(ValueError, match="gaps"):
        gap_figure(gaps=((0, 5),))
    with pytest.raises(ValueError, match="marker"):
        gap_figure(marker="l_nose")


def test_pair_midpoints_keep_the_bones_and_single_markers_breathe(stroll):
    perf, markers, layout = stroll
    bones = (("l_hip", "l_knee"), ("l_shoulder", "l_elbow"))
    pairs_ax, single_ax = bone_length_figure(bones=bones).axes
    rows = [layout.bones.tolist().index([layout.centres.index(a), layout.centres.index(b)])
            for a, b in bones]
    for ax, estimate in ((pairs_ax, joint_centres_from_pairs),
                         (single_ax, joint_centres_from_single)):
        expected = bone_lengths(estimate(markers, layout), layout.bones[rows])
        drawn = np.stack([_xy(line)[1] for line in ax.get_lines()], axis=1)
        np.testing.assert_allclose(drawn, expected, atol=1e-12)
    # an independent oracle: the distance between the true joints of the walk
    joints = perf.joint_positions([name for bone in bones for name in bone])
    truth = np.linalg.norm(joints[:, 1::2] - joints[:, 0::2], axis=-1)
    flat = np.stack([_xy(line)[1] for line in pairs_ax.get_lines()], axis=1)
    np.testing.assert_allclose(flat, truth, atol=1e-9)
    breathing = np.stack([_xy(line)[1] for line in single_ax.get_lines()], axis=1)
    assert np.ptp(flat, axis=0).max() < 1e-9 and np.ptp(breathing[:, 0]) > 0.01
    with pytest.raises(ValueError, match="bones"):
        bone_length_figure(bones=(("l_knee", "l_hip"),))


def test_the_foot_skate_figure_draws_the_foot_before_and_after_cleanup():
    perf = walk(n_steps=2, skate=0.05)
    cleanup = clean_foot_skate(perf.skeleton, perf.poses, perf.root_positions,
                               feet=("l_ankle",), frame_time=perf.frame_time)
    fig = foot_skate_figure(perf, cleanup, foot="l_ankle")
    fixed = Performance(perf.skeleton, cleanup.poses, perf.root_positions, perf.frame_time)
    spans = contact_intervals(cleanup.contacts["l_ankle"])
    assert spans.shape[0] >= 1
    slow = np.zeros(perf.n_frames, dtype=bool)
    for a, b in spans:
        slow[a + 1:b - 1] = True  # inside a contact, away from its edges
    speeds = []
    for column, (motion, skate) in enumerate(((perf, cleanup.before), (fixed, cleanup.after))):
        height_ax, speed_ax = fig.axes[column], fig.axes[column + 2]
        p = motion.joint_positions(["l_ankle"])[:, 0]
        (height,) = height_ax.get_lines()
        np.testing.assert_allclose(_xy(height)[1], p[:, 1], atol=1e-12)
        # the speed oracle: a forward difference of (x, z) inside the contacts
        (speed,) = speed_ax.get_lines()
        step = np.linalg.norm(np.diff(p[:, [0, 2]], axis=0), axis=1) / perf.frame_time
        drawn = _xy(speed)[1]
        np.testing.assert_allclose(drawn[slow], step[slow[:-1]], atol=0.02)
        speeds.append(drawn[slow])
        assert len(height_ax.patches) == len(speed_ax.patches) == spans.shape[0]
        assert f"{skate['l_ankle'].worst * 1000:.1f} mm" in height_ax.get_title()
    # a planted foot barely moves after cleanup (the most near a contact's fading edge)
    assert speeds[0].min() > 0.02 and speeds[1].max() < 0.2 * speeds[0].min()
    assert np.median(speeds[1]) < 0.01 * np.median(speeds[0])
    with pytest.raises(ValueError, match="foot"):
        foot_skate_figure(perf, cleanup, foot="r_ankle")


def test_the_retarget_figure_draws_the_sweep_it_is_given():
    scales = np.array([0.8, 1.0, 1.25])

    def errors(k):
        return ConstraintErrors(k * np.array([2e-3, 0.0, 3e-3]), k * np.array([1e-3, 0.0, 4e-3]),
                                np.zeros(3))

    sweep = RetargetSweep(scales, errors(1.0), errors(1e-3), np.array([0.05, 0.0, 0.02]))
    left, right = retarget_figure(sweep).axes
    lines = _lines(left)
    for field, name in (("foot_height", "foot height"), ("foot_slide", "foot slide")):
        for when, k in (("before", 1.0), ("after", 1e-3)):
            x, y = _xy(lines[f"{name}, {when}"])
            np.testing.assert_array_equal(x, scales)
            np.testing.assert_allclose(y, getattr(errors(k), field) * 1000.0, rtol=1e-12)
    (correction,) = [line for line in right.get_lines() if line.get_marker() == "o"]
    np.testing.assert_allclose(_xy(correction)[1], np.rad2deg([0.05, 0.0, 0.02]), rtol=1e-12)
    with pytest.raises(ValueError, match="sweep"):
        retarget_figure(sweep=scales)


def test_the_default_retarget_sweep_is_fixed_by_enforcement():
    lines = _lines(retarget_figure().axes[0])
    scales, before = _xy(lines["foot height, before"])
    after = _xy(lines["foot height, after"])[1]
    np.testing.assert_allclose(scales, np.linspace(0.6, 1.4, 5))
    moved = scales != 1.0
    assert np.all(before[moved] > 100 * after[moved])


def test_the_pose_distance_image_is_the_cores_matrix_and_the_cut_is_marked(stroll):
    perf = stroll[0]
    a, b = perf.clip().frames(0, 60), walk(stride=1.2, cadence=2.0).clip().frames(0, 50)
    ax = pose_distance_figure(a, b, blend_frames=8).axes[0]
    (image,) = [im for im in ax.get_images() if isinstance(im, AxesImage)]
    np.testing.assert_allclose(np.asarray(image.get_array()), pose_distance(a, b), atol=1e-12)
    cut = best_transition(a, b, 8)
    (mark,) = [line for line in ax.get_lines() if line.get_marker() == "o"]
    assert _xy(mark)[0][0] == cut.frame_b and _xy(mark)[1][0] == cut.frame_a
    # a clip cut against a later piece of itself: the cut is where the frames coincide
    whole = perf.clip()
    ax = pose_distance_figure(whole.frames(0, 40), whole.frames(30), blend_frames=5).axes[0]
    (mark,) = [line for line in ax.get_lines() if line.get_marker() == "o"]
    assert _xy(mark)[0][0] == 0 and _xy(mark)[1][0] == 30


def _distance_to_line(point, line):
    (x0, x1), (z0, z1) = _xy(line)
    d = np.array([x1 - x0, z1 - z0])
    r = np.array([point[0] - x0, point[2] - z0])
    return abs(d[0] * r[1] - d[1] * r[0]) / np.linalg.norm(d)


def test_the_rays_meet_at_the_marker_and_the_noisy_ray_misses_it():
    X = np.array([0.3, 1.0, -0.2])
    stage, close = triangulation_figure(marker=X, pixel_error=(6.0, 0.0)).axes
    cams = stage_cameras(2)
    lines = _lines(close)
    for k, cam in enumerate(cams):
        ray = lines[f"camera {k + 1} ray"]
        (x0, _), (z0, _) = _xy(ray)
        np.testing.assert_allclose([x0, z0], cam.center[[0, 2]], atol=1e-12)
        assert _distance_to_line(X, ray) < 1e-9
    assert _distance_to_line(X, lines["pixel off by 6 px"]) > 0.01
    pixels = np.stack([cam.project(X) for cam in cams])
    np.testing.assert_allclose(np.ravel(_xy(lines["triangulated"])), X[[0, 2]], atol=1e-9)
    off = pixels.copy()
    off[1, 0] += 6.0
    noisy = triangulate(cams, off[:, None]).points[0]
    drawn = [line for label, line in lines.items() if label.startswith("from the noisy")]
    np.testing.assert_allclose(np.ravel(_xy(drawn[0])), noisy[[0, 2]], atol=1e-12)
    assert np.linalg.norm(noisy - X) > 0.01
    with pytest.raises(ValueError, match="zoom"):
        triangulation_figure(zoom=0.0)
