"""Static figures of chapter 09 (motion capture, §17.4.2): an electromagnetic field bent near
metal, reconstruction error against the number of cameras, the lag a filter costs, gaps
filled by a curve, bone lengths from two kinds of joint centres, foot skating before and
after cleanup, retargeting onto other legs, the pose-distance matrix of two clips, and two
cameras' rays meeting at a marker.

Every number comes from :mod:`sandbox.mocap`; these functions only draw it. Where a figure
needs a motion it makes a short seeded one with :func:`sandbox.mocap.walk` unless one is
given, so each default builds in well under two seconds.

Conventions: metres and seconds as in the core, drawn in millimetres where the errors are
small; y up, the walk along +z, so "seen from above" is the x-z plane.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from matplotlib.patches import Circle

from sandbox.checks import check_int, check_positive
from sandbox.mocap import (
    Camera,
    MotionClip,
    Performance,
    RetargetSweep,
    SkateCleanup,
    Transition,
    best_transition,
    body_capsules,
    bone_lengths,
    clean_foot_skate,
    contact_intervals,
    electromagnetic_readings,
    error_by_cameras,
    fill_gaps,
    filter_effect,
    foot_speed,
    frustum,
    joint_centres_from_pairs,
    joint_centres_from_single,
    pose_distance,
    retarget_errors,
    skin_markers,
    smooth,
    stage_cameras,
    triangulate,
    walk,
)

from .base.static_figure import StaticFigure
from .base.style import (
    BLUE,
    BRICK,
    CHARCOAL,
    GREEN,
    LIGHT_GRAY,
    PALE_YELLOW,
    SAFFRON,
    SILVER_GRAY,
    VERMILION,
)

__all__ = [
    "bone_length_figure",
    "cameras_figure",
    "em_distortion_figure",
    "filter_figure",
    "foot_skate_figure",
    "gap_figure",
    "pose_distance_figure",
    "retarget_figure",
    "triangulation_figure",
]

_AXES = {"x": 0, "y": 1, "z": 2}
_MM = 1000.0  # metres to millimetres, for the small errors


def _marker_track(
    marker: str, axis: str, performance: Performance | None
) -> tuple[Performance, np.ndarray, int, int]:
    """The performance (a default walk if None), its skin markers (F, M, 3), and the index of
    ``marker`` and of ``axis``: the one coordinate a time-series figure follows."""
    perf = walk() if performance is None else performance
    markers, layout = skin_markers(perf)
    if marker not in layout.names:
        raise ValueError(f"`marker` must be one of {', '.join(layout.names)}; got {marker!r}")
    if axis not in _AXES:
        raise ValueError(f"`axis` must be 'x', 'y' or 'z'; got {axis!r}")
    return perf, markers, layout.names.index(marker), _AXES[axis]


def _finish(fig: StaticFigure, axes, legend: bool = True) -> StaticFigure:
    """Small titles, a light grid and (with ``legend``) a legend on every panel; laid out."""
    for ax in axes:
        ax.title.set_fontsize(9)
        ax.grid(True, alpha=0.25)
        if legend:
            ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def em_distortion_figure(
    noise: float = 0.004,
    strength: float = 0.08,
    radius: float = 0.6,
    center: Sequence[float] = (0.3, 1.0, 0.2),
    direction: Sequence[float] = (1.0, 0.0, 0.5),
    cells: int = 13,
    rng: np.random.Generator | int = 0,
    figsize=(5.2, 4.6),
) -> StaticFigure:
    """A horizontal grid of electromagnetic sensors at the height of a distortion centre,
    seen from above: the true places (grey), what the sensors report
    (:func:`sandbox.mocap.electromagnetic_readings`, blue) with an arrow from each true place
    to its reading, and the distorted region outlined (the ball of ``radius`` round
    ``center``, cut by the grid's plane at its widest)."""
    n = check_int("cells", cells, low=2, high=60)
    across = np.linspace(-1.0, 1.0, n)
    gx, gz = np.meshgrid(across, across)
    true = np.stack([gx.ravel(), np.full(gx.size, float(center[1])), gz.ravel()], axis=-1)
    read = electromagnetic_readings(
        true[None], noise, rng, center, radius, strength, direction
    )[0]
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax = fig.subplots()
    ax.add_patch(Circle((center[0], center[2]), radius, fill=False, ls="--", lw=1.2,
                        color=VERMILION, label="distortion region"))
    ax.quiver(true[:, 0], true[:, 2], read[:, 0] - true[:, 0], read[:, 2] - true[:, 2],
              angles="xy", scale_units="xy", scale=1.0, width=0.004, color=CHARCOAL)
    ax.plot(true[:, 0], true[:, 2], "o", ms=3, color=SILVER_GRAY, label="true")
    ax.plot(read[:, 0], read[:, 2], ".", ms=4, color=BLUE, label="measured")
    ax.set(xlabel="x (m)", ylabel="z (m)",
           title=f"noise {noise * _MM:g} mm, distortion {strength * _MM:g} mm at the centre")
    ax.title.set_fontsize(9)
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig


def cameras_figure(
    markers: npt.ArrayLike | None = None,
    occluders: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    step: int = 4,
    pixel_noise: float = 0.5,
    seed: int = 0,
    counts: Sequence[int] = (2, 3, 4, 5, 6, 7, 8),
    figsize=(8.0, 3.0),
) -> StaticFigure:
    """RMS reconstruction error (mm) and the share of marker-frames recovered against the
    number of cameras (:func:`sandbox.mocap.error_by_cameras`), with nothing hiding the
    markers and with the body's capsules hiding them.

    ``markers`` (F, M, 3) and ``occluders`` (segments (F, K, 2, 3) or (K, 2, 3), radii) come
    from a default walk (:func:`~sandbox.mocap.skin_markers`,
    :func:`~sandbox.mocap.body_capsules`) when ``markers`` is None; given markers without
    occluders draw the unhidden curve only. Every ``step``-th frame is used (of the moving
    occluders too), to stay fast."""
    every = check_int("step", step, low=1)
    if markers is None:
        if occluders is not None:
            raise ValueError("`occluders` must come with the `markers` they hide; got no markers")
        perf = walk()
        markers, _ = skin_markers(perf)
        occluders = body_capsules(perf)
    X = np.asarray(markers, dtype=float)[::every]
    cases: list[tuple[str, str, tuple[npt.ArrayLike, npt.ArrayLike] | None]] = [
        ("nothing hides", BLUE, None)
    ]
    if occluders is not None:
        segments = np.asarray(occluders[0], dtype=float)
        moving = segments.ndim == 4
        cases.append(("the body hides", BRICK,
                      (segments[::every] if moving else segments, occluders[1])))
    fig = StaticFigure(figsize=figsize, dpi=100)
    left, right = fig.subplots(1, 2, sharex=True)
    for label, colour, hiding in cases:
        n, rms, recovered = error_by_cameras(X, counts, pixel_noise, seed, hiding)
        left.plot(n, rms * _MM, "o-", color=colour, label=label)
        right.plot(n, recovered * 100.0, "o-", color=colour, label=label)
    left.set(xlabel="cameras", ylabel="RMS error (mm)",
             title=f"pixel noise {pixel_noise:g} px")
    right.set(xlabel="cameras", ylabel="marker-frames recovered (%)", ylim=(0, 105),
              title=f"{X.shape[0]} frames x {X.shape[1]} markers")
    return _finish(fig, (left, right))


def filter_figure(
    performance: Performance | None = None,
    marker: str = "l_ankle_front",
    axis: str = "y",
    noise: float = 0.004,
    cutoffs: Sequence[float] = (1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0),
    shown: float = 4.0,
    order: int = 2,
    rng: np.random.Generator | int = 0,
    figsize=(8.4, 3.2),
) -> StaticFigure:
    """The lag against smoothness trade-off of a low-pass filter.

    One coordinate of a skin marker on a walk, read with Gaussian noise (the electromagnetic
    sensor model without distortion), is filtered by :func:`sandbox.mocap.smooth` at every
    cut-off, forwards only (causal) and forwards and backwards (zero phase). Left: the truth,
    the noisy reading and both filters at the cut-off ``shown`` (Hz) over time. Right: the
    residual noise against the lag (:func:`sandbox.mocap.filter_effect`) of the causal
    filter as the cut-off changes, and the zero-phase filter's points, at zero lag."""
    if shown not in cutoffs:
        raise ValueError(f"`shown` must be one of the cutoffs {list(cutoffs)}; got {shown!r}")
    perf, markers, m, k = _marker_track(marker, axis, performance)
    dt = perf.frame_time
    clean = markers[:, m, k]
    noisy = electromagnetic_readings(markers[:, [m]], noise, rng)[:, 0, k]
    t = perf.times
    fig = StaticFigure(figsize=figsize, dpi=100)
    left, right = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.5, 1.0]})
    left.plot(t, noisy, ".", ms=2, color=SILVER_GRAY, label="measured")
    left.plot(t, clean, color=CHARCOAL, lw=1.0, label="truth")
    for zero_phase, colour, name in ((False, SAFFRON, "causal"), (True, BLUE, "zero phase")):
        effects = []
        for fc in cutoffs:
            out = smooth(noisy, fc, dt, order, zero_phase=zero_phase)
            effects.append(filter_effect(clean, out, dt))
            if fc == shown:
                left.plot(t, out, color=colour, lw=1.4, label=f"{name}, {fc:g} Hz")
        lag = np.array([e.lag for e in effects])
        residual = np.array([e.residual for e in effects])
        right.plot(lag * _MM, residual * _MM, "o-" if not zero_phase else "s", color=colour,
                   label=name)
        if not zero_phase:
            for fc, x, y in zip(cutoffs, lag * _MM, residual * _MM, strict=True):
                right.annotate(f"{fc:g} Hz", (x, y), textcoords="offset points",
                               xytext=(4, 3), fontsize=6, color=colour)
    left.set(xlabel="t (s)", ylabel=f"{marker} {axis} (m)",
             title=f"noise {noise * _MM:g} mm, order {order}")
    right.set(xlabel="lag (ms)", ylabel="residual noise (mm)", title="as the cut-off changes")
    return _finish(fig, (left, right))


def gap_figure(
    performance: Performance | None = None,
    marker: str = "l_toe",
    axis: str = "y",
    gaps: Sequence[tuple[int, int]] = ((20, 32), (60, 66), (95, 115)),
    max_gap: int = 15,
    figsize=(6.8, 2.8),
) -> StaticFigure:
    """One coordinate of a marker with runs of frames hidden (``gaps``: (start, stop)
    frame pairs, stop excluded) and those runs filled by :func:`sandbox.mocap.fill_gaps`
    (chapter 02's Catmull-Rom through the samples kept); the truth in grey. A gap longer
    than ``max_gap`` frames stays empty, as the core leaves it."""
    perf, markers, m, k = _marker_track(marker, axis, performance)
    F = perf.n_frames
    valid = np.ones(markers.shape[:2], dtype=bool)
    for start, stop in gaps:
        if not 0 < start < stop < F:
            raise ValueError(f"`gaps` must be (start, stop) frames with 0 < start < stop < {F}; "
                             f"got {(start, stop)}")
        valid[start:stop, m] = False
    filled = fill_gaps(markers, valid, perf.times, max_gap)
    t = perf.times
    kept = valid[:, m]
    new = filled.valid[:, m] & ~kept
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax = fig.subplots()
    for start, stop in gaps:
        ax.axvspan(t[start], t[stop - 1], color=PALE_YELLOW, lw=0)
    ax.plot(t, markers[:, m, k], color=SILVER_GRAY, lw=3.0, label="truth")
    ax.plot(t[kept], markers[kept, m, k], ".", ms=3, color=CHARCOAL, label="captured")
    ax.plot(t[new], filled.points[new, m, k], ".", ms=4, color=VERMILION, label="filled")
    ax.set(xlabel="t (s)", ylabel=f"{marker} {axis} (m)",
           title=f"gaps of up to {max_gap} frames filled by Catmull-Rom")
    return _finish(fig, (ax,))


def bone_length_figure(
    performance: Performance | None = None,
    bones: Sequence[tuple[str, str]] = (("l_hip", "l_knee"), ("l_knee", "l_ankle"),
                                        ("l_shoulder", "l_elbow")),
    figsize=(8.0, 3.0),
) -> StaticFigure:
    """Bone lengths over time (:func:`sandbox.mocap.bone_lengths`) between joint centres
    estimated two ways from the skin markers of a walk: the midpoints of the pairs across
    each joint (:func:`~sandbox.mocap.joint_centres_from_pairs`: flat, as a rigid bone
    should be) and one marker per joint (:func:`~sandbox.mocap.joint_centres_from_single`:
    the lengths breathe). ``bones`` are (parent, child) joints of the marker set's bones."""
    perf = walk() if performance is None else performance
    markers, layout = skin_markers(perf)
    chosen = []
    for parent, child in bones:
        names = [tuple(layout.centres[i] for i in b) for b in layout.bones.tolist()]
        if (parent, child) not in names:
            raise ValueError(f"`bones` must be (parent, child) bones of the marker set, such as "
                             f"{names[:3]}; got {(parent, child)}")
        chosen.append(names.index((parent, child)))
    pairs = layout.bones[chosen]
    t = perf.times
    fig = StaticFigure(figsize=figsize, dpi=100)
    panels = fig.subplots(1, 2, sharey=True)
    for ax, estimate, title in ((panels[0], joint_centres_from_pairs, "pair midpoints"),
                                (panels[1], joint_centres_from_single, "one marker per joint")):
        lengths = bone_lengths(estimate(markers, layout), pairs)
        for (parent, child), colour, column in zip(bones, (BLUE, GREEN, BRICK, SAFFRON),
                                                   lengths.T, strict=False):
            ax.plot(t, column, color=colour, lw=1.5, label=f"{parent} - {child}")
        ax.set(xlabel="t (s)", title=title)
    panels[0].set_ylabel("bone length (m)")
    panels[0].legend(fontsize=7)
    return _finish(fig, panels, legend=False)


def foot_skate_figure(
    before: Performance | None = None,
    after: SkateCleanup | None = None,
    foot: str = "l_ankle",
    speed_max: float = 0.3,
    figsize=(8.4, 4.4),
) -> StaticFigure:
    """A foot's height and horizontal speed over time, its contact intervals shaded, before
    and after :func:`sandbox.mocap.clean_foot_skate`.

    ``before`` is the skating performance (default ``walk(n_steps=3, skate=0.05)``) and
    ``after`` its cleanup (default: computed here on ``before``, planting ``foot`` only).
    The speed is the central difference of the foot's (x, z) per frame, drawn up to
    ``speed_max`` (m/s) so that a slide shows beside the swing, which leaves the top."""
    top_speed = check_positive("speed_max", speed_max)
    perf = walk(n_steps=3, skate=0.05) if before is None else before
    if not isinstance(perf, Performance):
        raise ValueError(f"`before` must be a Performance; got {type(perf).__name__}")
    cleanup = after
    if cleanup is None:
        cleanup = clean_foot_skate(perf.skeleton, perf.poses, perf.root_positions, feet=(foot,),
                                   frame_time=perf.frame_time)
    if foot not in cleanup.contacts:
        raise ValueError(f"`foot` must be a foot the cleanup planted, one of "
                         f"{list(cleanup.contacts)}; got {foot!r}")
    fixed = Performance(perf.skeleton, cleanup.poses, perf.root_positions, perf.frame_time)
    t, dt = perf.times, perf.frame_time
    intervals = contact_intervals(cleanup.contacts[foot])
    fig = StaticFigure(figsize=figsize, dpi=100)
    grid = fig.subplots(2, 2, sharex=True, sharey="row")
    for column, (name, motion, skate) in enumerate(
        (("before", perf, cleanup.before[foot]), ("after", fixed, cleanup.after[foot]))
    ):
        p = motion.joint_positions([foot])[:, 0]
        speed = foot_speed(p, dt, horizontal=True)
        top, bottom = grid[:, column]
        top.plot(t, p[:, 1], color=BLUE, lw=1.4)
        bottom.plot(t, speed, color=BRICK, lw=1.4)
        for ax in (top, bottom):
            for start, stop in intervals:
                ax.axvspan(t[start], t[stop - 1], color=LIGHT_GRAY, lw=0)
            ax.grid(True, alpha=0.25)
        top.set_title(f"{name}: worst slide {skate.worst * _MM:.1f} mm", fontsize=9)
        bottom.set_xlabel("t (s)")
    grid[1, 0].set_ylim(0.0, top_speed)
    grid[0, 0].set_ylabel(f"{foot} height (m)")
    grid[1, 0].set_ylabel("horizontal speed (m/s)")
    fig.tight_layout()
    return fig


def retarget_figure(sweep: RetargetSweep | None = None, figsize=(8.0, 3.0)) -> StaticFigure:
    """The constraint errors of retargeting a walk onto ever more different legs
    (:func:`sandbox.mocap.retarget_errors`), before (dashed) and after (solid) enforcement,
    against the leg scale; right: the largest joint correction enforcement made.

    ``sweep`` defaults to a small one: a two-step walk at 24 frames per second onto legs
    scaled 0.6 to 1.4 (five scales), which takes about a second; pass a bigger one made
    with :func:`~sandbox.mocap.retarget_errors` for the chapter's full curve."""
    if sweep is None:
        clip = walk(n_steps=2, frame_time=1 / 24).clip()
        sweep = retarget_errors(clip, np.linspace(0.6, 1.4, 5))
    if not isinstance(sweep, RetargetSweep):
        raise ValueError(f"`sweep` must be a RetargetSweep; got {type(sweep).__name__}")
    s = sweep.scales
    fig = StaticFigure(figsize=figsize, dpi=100)
    left, right = fig.subplots(1, 2, sharex=True)
    for field, colour, name in (("foot_height", BLUE, "foot height"),
                                ("foot_slide", BRICK, "foot slide")):
        for errors, style, when in ((sweep.before, "o--", "before"), (sweep.after, "o-", "after")):
            left.plot(s, getattr(errors, field) * _MM, style, color=colour,
                      label=f"{name}, {when}")
    left.set_yscale("symlog", linthresh=1e-3)
    left.set_ylim(-1e-4, 100.0 * max(1.0, float(np.max(sweep.before.foot_height)) * _MM))
    left.axvline(1.0, color=CHARCOAL, ls=":", lw=0.9)
    left.set(xlabel="leg scale", ylabel="worst error (mm)", title="constraints")
    right.plot(s, np.rad2deg(sweep.correction), "o-", color=GREEN)
    right.axvline(1.0, color=CHARCOAL, ls=":", lw=0.9)
    right.set(xlabel="leg scale", ylabel="largest correction (deg)", title="what IK changed")
    left.legend(fontsize=6, ncol=2, loc="upper center")
    return _finish(fig, (left, right), legend=False)


def pose_distance_figure(
    clip_a: MotionClip | None = None,
    clip_b: MotionClip | None = None,
    transition: Transition | None = None,
    blend_frames: int = 10,
    figsize=(5.0, 4.4),
) -> StaticFigure:
    """The pose distance between every frame of ``clip_a`` and every frame of ``clip_b``
    (:func:`sandbox.mocap.pose_distance`) as an image, with the transition chosen by
    :func:`sandbox.mocap.best_transition` marked and its blend drawn along the diagonal.

    The clips default to two walks of one figure at different paces; ``transition``
    defaults to the best one over ``blend_frames`` frames (the length of the blend drawn)."""
    a = walk().clip() if clip_a is None else clip_a
    b = walk(stride=1.2, cadence=2.0).clip() if clip_b is None else clip_b
    D = pose_distance(a, b)
    cut = best_transition(a, b, blend_frames) if transition is None else transition
    if not isinstance(cut, Transition):
        raise ValueError(f"`transition` must be a Transition; got {type(cut).__name__}")
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax = fig.subplots()
    image = ax.imshow(D, origin="lower", aspect="auto", cmap="viridis")
    fig.colorbar(image, ax=ax, label="pose distance (the clips' length unit)")
    n = check_int("blend_frames", blend_frames, low=1)
    ax.plot([cut.frame_b, cut.frame_b + n - 1], [cut.frame_a, cut.frame_a + n - 1], "-",
            color=VERMILION, lw=2.0)
    ax.plot(cut.frame_b, cut.frame_a, "o", mfc="none", mec=VERMILION, ms=9, mew=2,
            label=f"cut: a {cut.frame_a} -> b {cut.frame_b}, mean {cut.distance:.3g}")
    ax.set(xlabel="frame of clip b", ylabel="frame of clip a")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return fig


def triangulation_figure(
    marker: Sequence[float] = (0.3, 1.0, -0.2),
    pixel_error: tuple[float, float] = (6.0, 0.0),
    zoom: float = 0.12,
    figsize=(8.4, 4.0),
) -> StaticFigure:
    """Two cameras of the stage (:func:`sandbox.mocap.stage_cameras`) seen from above (x-z):
    each camera's viewing pyramid and its ray through the marker's pixel (the rays meet at
    the marker), and the ray through a pixel off by ``pixel_error`` (u, v) pixels in the
    second camera, which misses it; the points :func:`sandbox.mocap.triangulate` makes of
    the exact pixels and of the noisy pair. Left: the stage; right: ``zoom`` metres round
    the marker."""
    half = check_positive("zoom", zoom)
    X = np.asarray(marker, dtype=float)
    cams: list[Camera] = stage_cameras(2)
    pixels = np.stack([cam.project(X) for cam in cams])
    off = pixels.copy()
    off[1] = off[1] + np.asarray(pixel_error, dtype=float)
    exact = triangulate(cams, pixels[:, None]).points[0]
    noisy = triangulate(cams, off[:, None]).points[0]
    fig = StaticFigure(figsize=figsize, dpi=100)
    stage, close = fig.subplots(1, 2)
    rays = [(cams[0], pixels[0], BLUE, "-", "camera 1 ray"),
            (cams[1], pixels[1], GREEN, "-", "camera 2 ray"),
            (cams[1], off[1], VERMILION, "--", f"pixel off by {np.hypot(*pixel_error):g} px")]
    for ax in (stage, close):
        for cam, pixel, colour, style, label in rays:
            length = 1.3 * float(np.linalg.norm(X - cam.center))
            ray = cam.center + np.outer([0.0, length], cam.rays(pixel))
            ax.plot(ray[:, 0], ray[:, 2], style, color=colour, lw=1.3, label=label)
        ax.plot(X[0], X[2], "o", color=CHARCOAL, ms=7, label="marker")
        ax.plot(exact[0], exact[2], "+", color=BLUE, ms=12, mew=1.5, label="triangulated")
        ax.plot(noisy[0], noisy[2], "x", color=VERMILION, ms=8, mew=1.5,
                label=f"from the noisy pixel ({np.linalg.norm(noisy - X) * _MM:.0f} mm off)")
        ax.set(xlabel="x (m)", ylabel="z (m)")
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.25)
    for cam, colour in zip(cams, (BLUE, GREEN), strict=True):
        pyramid = frustum(cam, depth=0.6)
        for corner in pyramid[1:]:
            stage.plot([pyramid[0, 0], corner[0]], [pyramid[0, 2], corner[2]],
                       color=SILVER_GRAY, lw=0.7)
        stage.plot(*cam.center[[0, 2]], "s", color=colour, ms=7)
    stage.set_title("the stage, seen from above", fontsize=9)
    close.set(xlim=(X[0] - half, X[0] + half), ylim=(X[2] - half, X[2] + half))
    close.set_title(f"{2 * half:g} m round the marker", fontsize=9)
    close.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig
