"""Checkers for the motion capture chapter's exercises: a marker triangulated from two views,
a joint centre from the two markers across a joint, the frames where a foot is planted, and
the slerp blend of two poses that a crossfade makes frame by frame (§17.4.2).

Each checker runs hand-picked cases first, then seeded random ones, compares the student's
answer with the core (:mod:`sandbox.mocap`, :func:`sandbox.rotations.quat_slerp`), and
explains the first case that differs, with a hint when the answer matches a common slip
(K where K^-1 belongs, u and v swapped, the midpoint of the two cameras; one marker instead
of the pair's midpoint, or their sum; a speed not divided by the frame time, "or" where both
tests must hold; a linear mix left unnormalised, the long way round). A function that raises,
returns ``None``, the wrong shape, NaN or infinity gets a failing result that says so.

Conventions: metres and seconds, world y up; pixels (u, v) with u to the right and v down;
cameras as :class:`sandbox.mocap.Camera` (X_cam = R X + t, centre -R^T t); quaternions
scalar-first [s, x, y, z].

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterator

import numpy as np

from ..mocap.cameras import Camera, look_at_camera, triangulate
from ..mocap.footskate import foot_contacts
from ..mocap.joint_centres import joint_centres_from_pairs
from ..mocap.performer import skin_markers, walk
from ..rotations.interpolation import quat_nlerp, quat_slerp
from ..rotations.quaternion import quat_from_axis_angle, random_quat
from ..vectors import row_norms
from .checking import CheckResult, call_student, check_arguments

__all__ = [
    "check_crossfade",
    "check_foot_contacts",
    "check_joint_centre",
    "check_triangulation",
]

_ATOL = 1e-9
"""Absolute tolerance of a matching answer where the core's answer is exact (metres)."""

_PIXEL_NOISE = 0.5
"""Standard deviation (px) of the noise on the noisy triangulation cases."""

_REPROJECTION_SLACK = 0.1
"""How much worse (RMS px) than the core's a noisy case's reprojection error may be: every
sound two-view method (the core's, the midpoint of the rays, a DLT in pixels) stays within a
few hundredths of a pixel of it for the cameras drawn here."""


def _fmt(values: object) -> str:
    """A vector or a number, rounded for a message: (0.5, 1, 0.25)."""
    flat = np.atleast_1d(np.asarray(values, dtype=float)).ravel() + 0.0  # no "-0"
    text = ", ".join(f"{x:.4g}" for x in flat)
    return text if flat.size == 1 else f"({text})"


def _returned(
    fn: Callable, args: tuple, shape: tuple[int, ...], what: str
) -> np.ndarray | CheckResult:
    """The student's ``fn(*args)`` as a float array of ``shape``, or the failure to report."""
    try:
        out = fn(*args)
    except Exception as exc:  # a student's bug must not end the lesson
        return CheckResult(False, f"your function raised {type(exc).__name__}: {exc}")
    if out is None:
        return CheckResult(
            False, f"your function returned None; it must return {what} (a `return` missing?)"
        )
    got, failure = call_student(lambda: out)
    if failure is not None:
        return failure
    if got.shape != shape:
        return CheckResult(
            False, f"your function must return {what}, shape {shape}; got shape {got.shape}"
        )
    if not np.isfinite(got).all():
        return CheckResult(False, f"your function returned NaN or infinity; it must return {what}")
    return got


def _cases(fixed: list, count: int, draw: Callable[[], object]) -> Iterator:
    """The hand-picked cases, then ``count`` drawn ones."""
    yield from fixed
    for _ in range(count):
        yield draw()


# -- two-view triangulation ------------------------------------------------------------------------
def _ray_midpoint(origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """The midpoint of the shortest segment between two lines o_i + s_i d_i."""
    a = np.stack([directions[0], -directions[1]], axis=1)
    s = np.linalg.lstsq(a, origins[1] - origins[0], rcond=None)[0]
    return 0.5 * (origins[0] + s[0] * directions[0] + origins[1] + s[1] * directions[1])


def _slip_rays(cameras: list[Camera], pixels: np.ndarray, slip: str) -> np.ndarray:
    """A slip's point, found as the midpoint of its two (wrong) viewing rays."""
    origins, directions = [], []
    for cam, (u, v) in zip(cameras, pixels, strict=True):
        x = [v, u, 1.0] if slip == "uv" else [u, v, 1.0]
        local = cam.K @ x if slip == "K" else np.linalg.solve(cam.K, x)
        directions.append(cam.R @ local if slip == "R" else cam.R.T @ local)
        origins.append(cam.t if slip == "t" else cam.center)
    return _ray_midpoint(np.array(origins), np.array(directions))


def _slip_linear(cameras: list[Camera], pixels: np.ndarray, slip: str) -> np.ndarray | None:
    """A slip's point from the core's linear equations (None where they have no answer)."""
    if slip == "K":  # K [u, v, 1] in place of K^-1 [u, v, 1]: a camera whose K^-1 is K
        cameras = [Camera(np.linalg.inv(c.K), c.R, c.t) for c in cameras]
    elif slip == "uv":
        pixels = pixels[:, ::-1]
    else:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            found = triangulate(cameras, pixels)
        except ValueError:
            return None
    return found.points if bool(found.valid) else None


_TRIANGULATION_SLIPS = (
    (
        "K",
        " You used K where K^-1 belongs: K maps camera coordinates to pixels, so the ray "
        "through a pixel is K^-1 [u, v, 1] (np.linalg.solve(camera.K, [u, v, 1])).",
    ),
    (
        "uv",
        " u and v are swapped: a pixel is (u, v) = (column, row), u to the right, and "
        "K^-1 [u, v, 1] takes them in that order.",
    ),
    (
        "R",
        " The ray is in camera coordinates until you turn it into the world with R^T "
        "(camera.R.T @ ray): R maps world to camera.",
    ),
    (
        "t",
        " The rays start at the camera's centre, -R^T t (camera.center), not at t.",
    ),
)


def _triangulation_hint(got: np.ndarray, cameras: list[Camera], pixels: np.ndarray) -> str:
    expected = triangulate(cameras, pixels).points
    if np.allclose(got, 0.5 * (cameras[0].center + cameras[1].center), rtol=0, atol=1e-6):
        return (
            " That is the midpoint of the two cameras' centres: the marker is where the two "
            "viewing rays (nearly) meet, out in front of the cameras."
        )
    for slip, hint in _TRIANGULATION_SLIPS:
        for candidate in (_slip_rays(cameras, pixels, slip), _slip_linear(cameras, pixels, slip)):
            if candidate is None:
                continue
            gap = np.linalg.norm(candidate - expected)
            if np.linalg.norm(got - candidate) <= 1e-6 + 0.05 * gap:
                return hint
    return ""


def _reprojection(cameras: list[Camera], pixels: np.ndarray, point: np.ndarray) -> float:
    """RMS distance (px) between the pixels and the point's projections."""
    seen = np.stack([cam.project(point) for cam in cameras])
    return float(np.sqrt(np.mean((seen - pixels) ** 2)))


def _pinhole_pair(rng: np.random.Generator) -> list[Camera]:
    """Two cameras round the capture volume, 60 to 120 degrees apart, with random focal
    lengths, principal points and a little skew (so that u, v and K all matter)."""
    first = rng.uniform(0.0, 2.0 * np.pi)
    cameras = []
    for angle in (first, first + rng.uniform(np.pi / 3, 2 * np.pi / 3)):
        dist, height = rng.uniform(3.0, 5.0), rng.uniform(0.5, 3.0)
        cam = look_at_camera([dist * np.sin(angle), height, dist * np.cos(angle)], [0.0, 1.0, 0.0])
        fx, fy = rng.uniform(500.0, 1200.0, 2)
        K = [[fx, rng.uniform(-2.0, 2.0), rng.uniform(280, 360)], [0, fy, rng.uniform(200, 280)]]
        cameras.append(Camera(np.vstack([K, [0.0, 0.0, 1.0]]), cam.R, cam.t))
    return cameras


def _triangulation_cases() -> list[tuple[list[Camera], np.ndarray, bool]]:
    """Hand-picked (cameras, point, noisy): a front and a side camera with unlike intrinsics,
    the marker off the image centre; the same pair on a marker near the floor; a noisy view."""
    front = look_at_camera([0.0, 1.2, 4.0], [0.0, 1.0, 0.0], focal=800.0)
    side = look_at_camera([3.5, 1.8, 0.5], [0.0, 1.0, 0.0], focal=650.0)
    skewed = Camera([[700.0, 1.0, 300.0], [0.0, 760.0, 250.0], [0.0, 0.0, 1.0]], side.R, side.t)
    return [
        ([front, side], np.array([0.3, 1.4, -0.2]), False),
        ([front, skewed], np.array([-0.25, 0.08, 0.35]), False),
        ([skewed, front], np.array([0.1, 1.1, 0.05]), True),
    ]


def check_triangulation(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(camera_a, camera_b, pixel_a, pixel_b) -> point`` with two-view
    triangulation.

    ``camera_a`` and ``camera_b`` are :class:`sandbox.mocap.Camera` (``K``, ``R``, ``t``,
    ``center``, ``project``); ``pixel_a`` and ``pixel_b`` have shape (2,): where each camera
    sees the marker, (u, v) in pixels. ``fn`` returns the marker's world position, shape
    (3,). Each pixel defines a viewing ray from the camera's centre c = -R^T t along

    .. math::

        d = R^T K^{-1} [u, v, 1]^T,

    and the marker is where the two rays meet; with noisy pixels they miss each other and
    the answer is the point nearest both (the midpoint of the shortest segment between them,
    or a least-squares solve such as :func:`sandbox.mocap.triangulate`'s).

    Noise-free cases must give the point of :func:`sandbox.mocap.triangulate` to 1e-9 m
    (they give the marker itself). Noisy cases (pixel noise of 0.5 px) accept any point in
    front of both cameras whose reprojection error is at most 0.1 px (RMS) worse than the
    core's: two-view methods differ there by far less than the noise. Three hand-picked
    cases come first (cameras with unlike focal lengths, skew and principal points), then
    ``cases`` seeded random pairs of cameras 60 to 120 degrees apart, noise-free and noisy
    in turn.

    Examples
    --------
    >>> def my_triangulate(camera_a, camera_b, pixel_a, pixel_b):
    ...     centres, rays = [], []
    ...     for cam, (u, v) in ((camera_a, pixel_a), (camera_b, pixel_b)):
    ...         centres.append(cam.center)
    ...         rays.append(cam.R.T @ np.linalg.solve(cam.K, [u, v, 1.0]))
    ...     (c1, c2), (d1, d2) = centres, rays
    ...     s1, s2 = np.linalg.lstsq(np.c_[d1, -d2], c2 - c1, rcond=None)[0]
    ...     return (c1 + s1 * d1 + c2 + s2 * d2) / 2
    >>> check_triangulation(my_triangulate)
    PASSED: your triangulation matches the core on 23 markers (11 of them with noisy pixels).

    Taught in: chapters/09_motion_capture.ipynb
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = _triangulation_cases()
    drawn = 0

    def draw() -> tuple[list[Camera], np.ndarray, bool]:
        nonlocal drawn
        drawn += 1
        point = rng.uniform([-0.8, 0.05, -0.8], [0.8, 1.9, 0.8])
        return _pinhole_pair(rng), point, drawn % 2 == 0

    noisy_count = 0
    for cameras, point, noisy in _cases(fixed, cases, draw):
        pixels = np.stack([cam.project(point) for cam in cameras])
        if noisy:
            noisy_count += 1
            pixels = pixels + rng.normal(0.0, _PIXEL_NOISE, pixels.shape)
        expected = triangulate(cameras, pixels).points
        got = _returned(
            fn, (*cameras, pixels[0].copy(), pixels[1].copy()), (3,), "one point (x, y, z)"
        )
        if isinstance(got, CheckResult):
            if "shape (4,)" in got.message:
                return CheckResult(
                    False, got.message + "; divide a homogeneous (x, y, z, w) by w and drop it"
                )
            return got
        where = (
            f"for cameras at {_fmt(cameras[0].center)} and {_fmt(cameras[1].center)} seeing the "
            f"marker at pixels {_fmt(pixels[0])} and {_fmt(pixels[1])}"
        )
        if not noisy:
            if np.allclose(got, expected, rtol=0, atol=_ATOL):
                continue
            return CheckResult(
                False,
                f"{where} the marker is at {_fmt(expected)}; yours gave {_fmt(got)}."
                + _triangulation_hint(got, cameras, pixels),
            )
        if not all(cam.in_front(got) for cam in cameras):
            return CheckResult(
                False,
                f"{where} (noisy, {_PIXEL_NOISE} px) the marker is near {_fmt(expected)}; yours "
                f"gave {_fmt(got)}, behind a camera.",
            )
        best, yours = _reprojection(cameras, pixels, expected), _reprojection(cameras, pixels, got)
        if yours > best + _REPROJECTION_SLACK:
            return CheckResult(
                False,
                f"{where} (noisy, {_PIXEL_NOISE} px) the core's point {_fmt(expected)} reprojects "
                f"{best:.3g} px (RMS) from the pixels; yours, {_fmt(got)}, {yours:.3g} px. With "
                "noise the rays miss each other: return the point nearest both.",
            )
    total = len(fixed) + cases
    return CheckResult(
        True,
        f"your triangulation matches the core on {total} markers ({noisy_count} of them with "
        "noisy pixels).",
    )


# -- a joint centre from two markers ---------------------------------------------------------------
def _joint_centre_cases() -> list[tuple[np.ndarray, np.ndarray, np.ndarray, str]]:
    """Hand-picked (front, back, centre, what): two frames by hand, then every joint of a walk
    (its markers' midpoint by :func:`~sandbox.mocap.joint_centres_from_pairs`)."""
    front = np.array([[0.1, 1.0, 0.05], [0.3, 0.9, 0.45]])
    back = np.array([[0.1, 1.0, -0.05], [0.2, 0.8, 0.35]])
    cases = [(front, back, 0.5 * (front + back), "two frames by hand")]
    markers, layout = skin_markers(walk(n_steps=2, frame_time=1 / 30))
    centres = joint_centres_from_pairs(markers, layout)
    for k, joint in enumerate(layout.centres):
        a, b = layout.pairs[k]
        cases.append((markers[:, a], markers[:, b], centres[:, k], f"the {joint} of a walk"))
    return cases


def check_joint_centre(fn: Callable, cases: int = 10, seed: int = 0) -> CheckResult:
    """Compare ``fn(front, back) -> centres`` with the joint centre of a marker pair.

    ``front`` and ``back`` have shape (F, 3): the world positions, frame by frame, of the two
    skin markers on opposite sides of one joint (the elbow, the knee ...). ``fn`` returns the
    joint centre per frame, shape (F, 3), their midpoint

    .. math::

        c(t) = \\tfrac{1}{2} \\left( x_{front}(t) + x_{back}(t) \\right),

    as :func:`sandbox.mocap.joint_centres_from_pairs` computes it. Two frames by hand come
    first, then every one of the 15 joints of a walk's markers
    (:func:`sandbox.mocap.skin_markers`), then ``cases`` seeded random walks, with other
    strides, speeds, marker thicknesses and millimetres of marker noise, at a random joint.

    Examples
    --------
    >>> def my_joint_centre(front, back):
    ...     return (front + back) / 2
    >>> check_joint_centre(my_joint_centre)
    PASSED: your joint centres match the core on 26 marker pairs.

    Taught in: chapters/09_motion_capture.ipynb
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = _joint_centre_cases()

    def draw() -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
        perf = walk(
            n_steps=int(rng.integers(1, 4)),
            stride=float(rng.uniform(0.7, 1.3)),
            cadence=float(rng.uniform(1.4, 2.2)),
            frame_time=float(rng.choice([1 / 30, 1 / 60])),
        )
        markers, layout = skin_markers(perf, thickness=float(rng.uniform(0.6, 1.6)))
        markers = markers + rng.normal(0.0, 0.003, markers.shape)
        k = int(rng.integers(len(layout.centres)))
        a, b = layout.pairs[k]
        centre = joint_centres_from_pairs(markers, layout)[:, k]
        return markers[:, a], markers[:, b], centre, f"the {layout.centres[k]} of a noisy walk"

    for front, back, expected, what in _cases(fixed, cases, draw):
        got = _returned(
            fn, (front.copy(), back.copy()), front.shape, "one centre (x, y, z) a frame"
        )
        if isinstance(got, CheckResult):
            return got
        bad = ~np.isclose(got, expected, rtol=0, atol=_ATOL).all(axis=1)
        if not bad.any():
            continue
        f = int(np.argmax(bad))
        hint = ""
        if np.allclose(got, front, rtol=0, atol=_ATOL) or np.allclose(
            got, back, rtol=0, atol=_ATOL
        ):
            hint = (
                " That is one marker: it sits on the skin, a few centimetres off the bone, and "
                "its offset turns with the joint (the naive one-marker version, "
                "sandbox.mocap.joint_centres_from_single). Average the two across the joint."
            )
        elif np.allclose(got, front + back, rtol=0, atol=_ATOL):
            hint = " That is the sum of the two markers: the midpoint is half of it."
        elif any(np.allclose(got, s * (front - back) / 2, rtol=0, atol=_ATOL) for s in (1, -1)):
            hint = (
                " That is half the difference (a marker's offset from the centre): the centre "
                "is (front + back) / 2."
            )
        return CheckResult(
            False,
            f"for {what}, at frame {f} (markers at {_fmt(front[f])} and {_fmt(back[f])}) the "
            f"centre is {_fmt(expected[f])}; yours gave {_fmt(got[f])}.{hint}",
        )
    return CheckResult(
        True, f"your joint centres match the core on {len(fixed) + cases} marker pairs."
    )


# -- foot contacts ---------------------------------------------------------------------------------
def _still_foot(frames: int, height: float) -> np.ndarray:
    return np.tile([0.2, height, 0.4], (frames, 1))


_ContactCase = tuple[np.ndarray, float, float, float, str]
"""A foot-contact case: positions (F, 3), frame_time, height_tol, speed_tol, what it is."""


def _contact_cases() -> list[_ContactCase]:
    """Hand-picked (positions, frame_time, height_tol, speed_tol, what): a foot that rests
    then lifts; one that slides fast along the floor; one held still in the air; one exactly
    at the height tolerance; a slow slide at 120 frames a second; then both ankles of a walk
    that skates a little."""
    lift = np.array([[0, 0.05, 0]] * 4 + [[0, 0.2, 0.1], [0, 0.3, 0.3]], dtype=float)
    slide = np.column_stack([np.linspace(0.0, 1.2, 8), np.full(8, 0.04), np.zeros(8)])
    hover = _still_foot(6, 0.4)
    at_tol = _still_foot(5, 0.05)
    creep = np.column_stack([np.zeros(9), np.full(9, 0.03), np.linspace(0.0, 0.008, 9)])
    cases = [
        (lift, 0.1, 0.07, 0.15, "a foot that rests, then lifts"),
        (slide, 0.1, 0.07, 0.15, "a foot sliding fast along the floor"),
        (hover, 0.1, 0.07, 0.15, "a foot held still in the air"),
        (at_tol, 0.1, 0.05, 0.15, "a still foot exactly at the height tolerance"),
        (creep, 1 / 120, 0.07, 0.15, "a foot creeping forward at 120 frames per second"),
    ]
    perf = walk(n_steps=3, frame_time=1 / 60, skate=0.15)
    for side in ("left", "right"):
        ankle = perf.joint_positions([f"{side[0]}_ankle"])[:, 0]
        cases.append((ankle, perf.frame_time, 0.07, 0.15, f"the {side} ankle of a walk"))
    return cases


def _speed(p: np.ndarray, frame_time: float) -> np.ndarray:
    return row_norms(np.gradient(p, frame_time, axis=0))


def _one_sided(p: np.ndarray, frame_time: float, forward: bool, fill: bool) -> np.ndarray:
    """Speeds by forward (or backward) differences, the frame without one padded with its
    neighbour's speed (``fill``) or 0."""
    step = row_norms(np.diff(p, axis=0)) / frame_time
    pad = step[-1 if forward else 0] if fill else 0.0
    return np.append(step, pad) if forward else np.insert(step, 0, pad)


def _one_sided_slip(
    forward: bool, fill: bool
) -> Callable[[np.ndarray, float, float, float], np.ndarray]:
    return lambda p, dt, h, v: (p[:, 1] <= h) & (_one_sided(p, dt, forward, fill) <= v)


_CENTRAL_HINT = (
    " The velocity is by central differences, (x[f+1] - x[f-1]) / (2 frame_time), one-sided "
    "at the ends: np.gradient(positions, frame_time, axis=0)."
)

_CONTACT_SLIPS: tuple[tuple[Callable[[np.ndarray, float, float, float], np.ndarray], str], ...] = (
    (
        lambda p, dt, h, v: foot_contacts(p, 1.0, h, v),
        " The speed is per frame: divide the change in position by frame_time to get metres "
        "per second (np.gradient(positions, frame_time, axis=0)).",
    ),
    (
        lambda p, dt, h, v: (p[:, 1] <= h) | (_speed(p, dt) <= v),
        " A planted foot is near the ground AND nearly still: join the two tests with & (a "
        "foot sliding along the floor, or held still in the air, is not planted).",
    ),
    (
        lambda p, dt, h, v: p[:, 1] <= h,
        " A foot near the ground can still be sliding: test its speed as well.",
    ),
    (
        lambda p, dt, h, v: _speed(p, dt) <= v,
        " A still foot can be in the air: test its height as well.",
    ),
    (
        lambda p, dt, h, v: (p[:, 1] <= h) & (_speed(p[:, [0, 2]], dt) <= v),
        " The speed is that of the full 3D velocity, y included: a foot that lifts is moving.",
    ),
    (
        lambda p, dt, h, v: (p[:, 1] < h) & (_speed(p, dt) < v),
        " A foot exactly at a tolerance counts as planted: test with <=, not <.",
    ),
    *(
        (_one_sided_slip(forward, fill), _CENTRAL_HINT)
        for forward in (True, False)
        for fill in (True, False)
    ),
)
"""Common slips of foot-contact detection: the mask each gives (positions, frame_time,
height_tol, speed_tol), and its hint."""


def _contact_hint(fn: Callable, failing: _ContactCase, later: list[_ContactCase]) -> str:
    """The hint of the slip that explains the failing case and, where several do, of the one
    that also explains the student's answers on the ``later`` hand-built cases."""
    p, dt, h, v, _ = failing
    got = np.asarray(fn(p.copy(), dt, h, v)).astype(bool)
    left = [(slip, hint) for slip, hint in _CONTACT_SLIPS if np.array_equal(got, slip(p, dt, h, v))]
    for p, dt, h, v, _ in later:
        if len(left) < 2:
            break
        try:
            got = np.asarray(fn(p.copy(), dt, h, v)).astype(bool)
        except Exception:  # a student's bug on a later case: keep the candidates
            break
        left = [(s, hint) for s, hint in left if np.array_equal(got, s(p, dt, h, v))] or left
    return left[0][1] if left else ""


def check_foot_contacts(fn: Callable, cases: int = 10, seed: int = 0) -> CheckResult:
    """Compare ``fn(positions, frame_time, height_tol, speed_tol) -> contacts`` with
    foot-contact detection.

    ``positions`` has shape (F, 3): one foot joint's world position per frame (metres, y up,
    the floor at y = 0), F >= 3; ``frame_time`` is the seconds between frames. ``fn``
    returns booleans, shape (F,): True where the foot is planted, near the ground and
    nearly still,

    .. math::

        c(t) = [\\, y(t) \\le h_{tol} \\,] \\wedge
               [\\, \\lVert \\dot x(t) \\rVert \\le v_{tol} \\,],

    with the velocity (m/s) by central differences, one-sided at the first and last frame
    (``np.gradient(positions, frame_time, axis=0)``), as :func:`sandbox.mocap.foot_contacts`
    computes it. Five hand-built feet come first (resting then lifting, sliding fast on the
    floor, still in the air, exactly at the height tolerance, creeping at 120 frames per
    second), then both ankles of a walk that skates, then ``cases`` seeded random walks with
    other strides, speeds, frame rates, skating, noise and tolerances, at an ankle or a toe.

    Examples
    --------
    >>> def my_foot_contacts(positions, frame_time, height_tol, speed_tol):
    ...     velocity = np.gradient(positions, frame_time, axis=0)
    ...     speed = np.linalg.norm(velocity, axis=1)
    ...     return (positions[:, 1] <= height_tol) & (speed <= speed_tol)
    >>> check_foot_contacts(my_foot_contacts)
    PASSED: your contacts match the core on 17 feet.

    Taught in: chapters/09_motion_capture.ipynb
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = _contact_cases()

    def draw() -> _ContactCase:
        perf = walk(
            n_steps=int(rng.integers(1, 4)),
            stride=float(rng.uniform(0.7, 1.3)),
            cadence=float(rng.uniform(1.4, 2.2)),
            frame_time=float(rng.choice([1 / 30, 1 / 60, 1 / 120])),
            skate=float(rng.uniform(0.0, 0.3)),
        )
        joint = str(rng.choice(["l_ankle", "r_ankle", "l_toe", "r_toe"]))
        foot = perf.joint_positions([joint])[:, 0] + rng.normal(0.0, 0.002, (perf.n_frames, 3))
        tols = rng.uniform([0.05, 0.08], [0.1, 0.3])
        return foot, perf.frame_time, float(tols[0]), float(tols[1]), f"the {joint} of a walk"

    for case in _cases(fixed, cases, draw):
        p, frame_time, height_tol, speed_tol, what = case
        expected = foot_contacts(p, frame_time, height_tol, speed_tol)
        n = p.shape[0]
        got = _returned(
            fn, (p.copy(), frame_time, height_tol, speed_tol), (n,), "one boolean a frame"
        )
        if isinstance(got, CheckResult):
            return got
        if not np.isin(got, (0.0, 1.0)).all():
            return CheckResult(
                False,
                f"your function must return booleans (True where the foot is planted); got "
                f"values such as {_fmt(got[~np.isin(got, (0.0, 1.0))][:3])}",
            )
        mine = got.astype(bool)
        if np.array_equal(mine, expected):
            continue
        f = int(np.argmax(mine != expected))
        speed = _speed(p, frame_time)[f]
        hint = _contact_hint(fn, case, [c for c in fixed if c is not case])
        return CheckResult(
            False,
            f"for {what} (frame_time {frame_time:.4g} s, height_tol {height_tol:.3g} m, "
            f"speed_tol {speed_tol:.3g} m/s), frame {f} at height {p[f, 1]:.4g} m moving at "
            f"{speed:.4g} m/s is {'planted' if expected[f] else 'not planted'}; yours says "
            f"{'planted' if mine[f] else 'not planted'}.{hint}",
        )
    return CheckResult(True, f"your contacts match the core on {len(fixed) + cases} feet.")


# -- the blend of a crossfade ----------------------------------------------------------------------
def _crossfade_cases() -> list[tuple[np.ndarray, np.ndarray, float, str]]:
    """Hand-picked (q_a, q_b, w, kind): a turn about z from the identity; a pose with joints
    whose keys have a negative dot product (the short way needs -q_b); a pose blended with
    itself (sin theta = 0)."""
    identity = np.array([[1.0, 0.0, 0.0, 0.0]])
    turn = quat_from_axis_angle([0, 0, 1], 120, degrees=True)[None]
    q_a = random_quat(3, 4)
    q_b = random_quat(4, 4)
    q_b *= np.where(np.sum(q_a * q_b, axis=1) > 0, -1.0, 1.0)[:, None]
    return [
        (identity, turn, 0.25, "axis"),
        (q_a, q_b, 0.5, "opposite"),
        (q_a, q_b, 0.2, "opposite"),
        (q_a, q_a.copy(), 0.3, "same"),
    ]


def _same_rotations(got: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Per row: equal up to the sign (q and -q are one rotation)."""
    plus = np.isclose(got, expected, rtol=0, atol=1e-7).all(axis=-1)
    return plus | np.isclose(got, -expected, rtol=0, atol=1e-7).all(axis=-1)


def _blend_hint(got: np.ndarray, q_a: np.ndarray, q_b: np.ndarray, w: float) -> str:
    flip = np.where(q_a @ q_b < 0, -1.0, 1.0)
    if not np.isclose(np.linalg.norm(got), 1.0, atol=1e-6):
        linear = (1 - w) * q_a + w * q_b
        if np.allclose(got, linear, atol=1e-9) or np.allclose(
            got, (1 - w) * q_a + w * flip * q_b, atol=1e-9
        ):
            return (
                " That is a plain linear mix: (1 - w) q_a + w q_b is not a unit quaternion, so it "
                "is no rotation. Slerp weights the two by sin((1 - w)θ)/sin θ and sin(wθ)/sin θ."
            )
        return " Your quaternion is not of unit length, so it is no rotation."
    if flip < 0 and _same_rotations(got, quat_slerp(q_a, q_b, w, shortest=False)):
        return (
            " Your blend takes the long way round: when q_a · q_b < 0, use -q_b (the same "
            "rotation) so that the joint turns the short way."
        )
    if _same_rotations(got, quat_nlerp(q_a, q_b, w)):
        return (
            " That is nlerp: the right arc but the wrong timing. Slerp weights q_a and q_b by "
            "sin((1 - w)θ)/sin θ and sin(wθ)/sin θ."
        )
    if _same_rotations(got, quat_slerp(q_a, q_b, 1.0 - w)):
        return " w is the weight of the second pose: w = 0 gives q_a, w = 1 gives q_b."
    return ""


_SAME_KEY_HINT = (
    " Where the two poses agree, θ = 0 and sin θ = 0: clip q_a · q_b to [-1, 1] before arccos "
    "and, where sin θ is tiny, return q_a (a crossfade of a clip with itself is the clip)."
)


def check_crossfade(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(q_a, q_b, w) -> q`` with the slerp blend of two poses.

    ``q_a`` and ``q_b`` have shape (J, 4): the local rotations of J joints in two poses, unit
    quaternions [s, x, y, z]; ``w`` is the blend weight in [0, 1] (0 gives pose a, 1 pose b).
    ``fn`` returns the blended pose, shape (J, 4): joint by joint the slerp on the short arc,

    .. math::

        q_j = \\frac{\\sin((1-w)\\theta_j)}{\\sin\\theta_j} q_{a,j}
            + \\frac{\\sin(w\\theta_j)}{\\sin\\theta_j} q'_{b,j}, \\qquad
        \\cos\\theta_j = q_{a,j} \\cdot q'_{b,j},

    with :math:`q'_{b,j} = -q_{b,j}` where :math:`q_{a,j} \\cdot q_{b,j} < 0`, as
    :func:`sandbox.rotations.quat_slerp` computes it and :func:`sandbox.mocap.crossfade`
    uses it at every blended frame. Answers equal up to each row's sign count as right (q
    and -q are the same rotation). Four hand-picked cases come first (a turn about z, a pose
    whose keys need the short way, twice, and a pose blended with itself), then ``cases``
    seeded random poses of 1 to 22 joints, some keys flipped to -q.

    Examples
    --------
    >>> def my_blend(q_a, q_b, w):
    ...     dot = np.sum(q_a * q_b, axis=1, keepdims=True)
    ...     q_b = np.where(dot < 0, -q_b, q_b)
    ...     theta = np.arccos(np.clip(np.abs(dot), 0.0, 1.0))
    ...     sin = np.sin(theta)
    ...     tiny = sin < 1e-9
    ...     safe = np.where(tiny, 1.0, sin)
    ...     a = np.where(tiny, 1 - w, np.sin((1 - w) * theta) / safe)
    ...     b = np.where(tiny, w, np.sin(w * theta) / safe)
    ...     return a * q_a + b * q_b
    >>> check_crossfade(my_blend)
    PASSED: your blend matches slerp on 24 poses, the short way round.

    Taught in: chapters/09_motion_capture.ipynb
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = _crossfade_cases()

    def draw() -> tuple[np.ndarray, np.ndarray, float, str]:
        J = int(rng.integers(1, 23))
        q_a, q_b = random_quat(rng, J), random_quat(rng, J)
        q_b *= np.where(rng.uniform(size=J) < 0.3, -1.0, 1.0)[:, None]
        return q_a, q_b, float(rng.uniform(0.05, 0.95)), "random"

    for q_a, q_b, w, kind in _cases(fixed, cases, draw):
        expected = quat_slerp(q_a, q_b, w)
        J = q_a.shape[0]
        got = _returned(fn, (q_a.copy(), q_b.copy(), w), (J, 4), "one quaternion a joint")
        if isinstance(got, CheckResult):
            return CheckResult(False, got.message + (_SAME_KEY_HINT if kind == "same" else ""))
        bad = ~_same_rotations(got, expected)
        if not bad.any():
            continue
        j = int(np.argmax(bad))
        hint = _blend_hint(got[j], q_a[j], q_b[j], w)
        if not hint and kind == "same":
            hint = _SAME_KEY_HINT
        return CheckResult(
            False,
            f"for w = {w:.4g}, joint {j} of {J} (q_a = {_fmt(q_a[j])}, q_b = {_fmt(q_b[j])}, "
            f"q_a · q_b = {q_a[j] @ q_b[j]:.3g}) the blend is {_fmt(expected[j])}; yours gave "
            f"{_fmt(got[j])}.{hint}",
        )
    return CheckResult(
        True, f"your blend matches slerp on {len(fixed) + cases} poses, the short way round."
    )
