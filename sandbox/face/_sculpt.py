"""Private geometry of the generic face, used by :mod:`sandbox.face.head_mesh` and
:mod:`sandbox.face.facs`.

The head is sculpted as a smooth signed-distance field (ellipsoids and round cones blended
with a polynomial smooth minimum, after Quilez) and sampled along rays from the origin
through a latitude-longitude grid: every grid direction (azimuth ``u``, latitude ``w``) is
pushed out to the outermost zero of the field. The head is star-shaped from the origin, so
each ray meets the skin once. Here live the sculpture, the grid, the chart functions of
lids, lips and hair, the pocket rings, the eyeball mesh, the mesh report (re-exported by
``sandbox.face.head_mesh``) and the conformation warp. Vertex normals are the shared
:func:`sandbox.mesh_normals.vertex_normals`.

Design units: the head is about 2.2 tall, the eyes at y = 0.05, the lip line at y = -0.63.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array
from ..mesh_normals import check_faces, mesh_scale
from ..principles.easing import smoothstep
from ..vectors import row_norms, unit_rows

# -- the sculpture ---------------------------------------------------------------------
EYE_CENTER = np.array([0.29, 0.05, 0.60])  # left eyeball centre (mirror for the right)
LID_RADIUS = 0.16  # skin of the lids wraps this sphere
EYE_RADIUS = 0.152  # the eyeball mesh, just inside the lids
JAW_PIVOT = np.array([0.0, -0.12, -0.14])  # the jaw hinge axis runs along x through it
NECK_PIVOT = np.array([0.0, -1.05, -0.15])
MOUTH_W = -0.62  # latitude of the lip line (rad)
UPPER_LIP, LOWER_LIP = 0.060, 0.078  # vermilion heights at the centre (rad)
LIP_BULGE = (0.04, 0.05)  # radial bulge of the upper and lower lip
EYE_OPEN = (0.060, 0.046)  # upper / lower lid opening at the widest (rad)
LID_FALLOFF = (0.20, 0.14)  # how far up / down the lid skin follows
HAIR = 0.035


def _ellipsoid(p, c, r):
    q = (p - c) / r
    k0 = np.linalg.norm(q, axis=-1)
    k1 = np.maximum(np.linalg.norm(q / r, axis=-1), 1e-9)
    return k0 * (k0 - 1.0) / k1


def _cone(p, a, b, ra, rb):
    a, b = np.asarray(a, float), np.asarray(b, float)
    ba = b - a
    t = np.clip(((p - a) @ ba) / (ba @ ba), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ba), axis=-1) - (ra + t * (rb - ra))


def _smin(a, b, k):
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
    return b + (a - b) * h - k * h * (1.0 - h)


def _smax(a, b, k):
    return -_smin(-a, -b, k)


def head_sdf(p: np.ndarray) -> np.ndarray:
    """Approximate signed distance to the sculpted head (negative inside), p (n, 3)."""
    m = p.copy()
    m[:, 0] = np.abs(m[:, 0])  # left-right symmetric
    d = _ellipsoid(p, (0.0, 0.22, -0.12), (0.73, 0.9, 0.94))  # cranium
    d = _smin(d, _ellipsoid(p, (0.0, -0.2, 0.14), (0.6, 0.6, 0.64)), 0.25)  # midface
    jaw = _ellipsoid(p, (0.0, -0.66, 0.14), (0.47, 0.38, 0.54))  # lower face
    jaw = _smin(jaw, _ellipsoid(p, (0.0, -0.93, 0.67), (0.24, 0.16, 0.16)), 0.2)  # chin
    d = _smin(d, jaw, 0.2)
    d = _smin(d, _ellipsoid(p, (0.0, -0.58, 0.41), (0.32, 0.27, 0.44)), 0.15)  # muzzle
    d = _smin(d, _ellipsoid(m, (0.43, -0.1, 0.46), (0.2, 0.13, 0.22)), 0.15)  # cheekbone
    d = _smin(d, _ellipsoid(m, (0.33, -0.38, 0.45), (0.2, 0.2, 0.26)), 0.18)  # cheek
    d = _smin(d, _ellipsoid(m, (0.26, 0.27, 0.7), (0.25, 0.085, 0.15)), 0.1)  # brow ridge
    nose = _cone(p, (0.0, 0.12, 0.78), (0.0, -0.25, 0.96), 0.055, 0.06)
    nose = _smin(nose, np.linalg.norm(p - (0.0, -0.29, 0.965), axis=-1) - 0.075, 0.05)
    nose = _smin(nose, _ellipsoid(m, (0.075, -0.34, 0.9), (0.06, 0.055, 0.07)), 0.06)
    d = _smin(d, nose, 0.09)
    d = _smax(d, -_ellipsoid(m, (0.29, 0.07, 0.78), (0.18, 0.13, 0.16)), 0.06)  # sockets
    d = _smin(d, np.linalg.norm(m - EYE_CENTER, axis=-1) - LID_RADIUS, 0.025)  # lids
    d = _smin(d, _ellipsoid(m, (0.75, -0.02, -0.13), (0.09, 0.21, 0.12)), 0.05)  # ears
    q = np.stack([p[:, 0] / 0.42, (p[:, 2] + 0.2) / 0.40], axis=-1)
    neck = np.maximum(
        (np.linalg.norm(q, axis=-1) - 1.0) * 0.4, np.maximum(-2.0 - p[:, 1], p[:, 1] + 0.2)
    )
    return _smin(d, neck, 0.14)


def _direction(u, w):
    cw = np.cos(w)
    return np.stack([cw * np.sin(u), np.sin(w), cw * np.cos(u)], axis=-1)


def ray_cast(directions: np.ndarray, start: float = 3.2) -> np.ndarray:
    """Distance along each unit ray from the origin to the outermost zero of the field."""
    r = np.full(directions.shape[0], start)
    active = np.arange(directions.shape[0])
    for _ in range(400):  # sphere tracing inwards, with a safety factor for the bound
        d = head_sdf(r[active, None] * directions[active])
        r[active] -= 0.6 * d
        active = active[np.abs(d) > 1e-8]
        if active.size == 0:
            break
    lo, hi = r - 1e-3, r + 1e-3  # polish by bisection on a bracket around the trace
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        inside = head_sdf(mid[:, None] * directions) < 0
        lo, hi = np.where(inside, mid, lo), np.where(inside, hi, mid)
    return 0.5 * (lo + hi)


# -- smooth helpers shared with the action units -------------------------------------
def ramp(x, a, b):
    """Smoothstep from ``a`` to ``b`` (a < b): 0 for x <= a, 1 for x >= b, C1 in between.

    The cubic itself is :func:`sandbox.principles.easing.smoothstep`, of ``(x - a) / (b - a)``.
    """
    return smoothstep((np.asarray(x, float) - a) / (b - a))


def bump(p, c, r):
    """Compact C1 bump (1 - q)^2 with q = |(p - c) / r|^2, exactly 0 where q >= 1."""
    with np.errstate(over="ignore"):  # a tiny r: q overflows to inf, far outside the bump
        q = np.sum(((np.asarray(p) - c) / r) ** 2, axis=-1)
    return np.where(q < 1.0, (1.0 - np.minimum(q, 1.0)) ** 2, 0.0)


def plateau(p, c, r, inner=0.45):
    """1 where q <= inner, falling smoothly to exactly 0 at q = 1."""
    q = np.sum(((np.asarray(p) - c) / r) ** 2, axis=-1)
    return 1.0 - ramp(q, inner, 1.0)


def _soft_plus(t, eps):
    """C1 ramp integral: 0 for t <= 0, t^2 / (2 eps) up to eps, then t - eps / 2."""
    t = np.asarray(t, float)
    return np.where(t <= 0, 0.0, np.where(t < eps, t * t / (2 * eps), t - eps / 2))


# -- the grid --------------------------------------------------------------------------
def _gauss(x, s):
    return np.exp(-0.5 * (x / s) ** 2)


def _nodes(density_fn, a, b, features):
    """Nodes on [a, b] spaced by 1 / density, passing exactly through ``features``."""
    x = np.linspace(a, b, 8001)
    rho = density_fn(x)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(x))])
    n = max(int(round(cdf[-1])), len(features) + 1)
    marks = [a, *features, b]
    idx = [0] + [int(round(np.interp(f, x, cdf))) for f in features] + [n]
    for i in range(1, len(idx)):  # keep the feature nodes distinct
        idx[i] = max(idx[i], idx[i - 1] + 1)
    out = []
    for k in range(len(marks) - 1):
        c0, c1 = np.interp(marks[k], x, cdf), np.interp(marks[k + 1], x, cdf)
        targets = np.linspace(c0, c1, idx[k + 1] - idx[k] + 1)
        out.append(
            np.interp(targets, cdf, x)[:-1] if k < len(marks) - 2 else np.interp(targets, cdf, x)
        )
        out[-1][0] = marks[k]
    out[-1][-1] = b
    return np.concatenate(out)


def _canthus_azimuths():
    c = EYE_CENTER
    inner = c + LID_RADIUS * np.array([-0.80, -0.03, 0.60]) / np.linalg.norm([-0.80, -0.03, 0.60])
    outer = c + LID_RADIUS * np.array([0.86, 0.06, 0.50]) / np.linalg.norm([0.86, 0.06, 0.50])
    return float(np.arctan2(inner[0], inner[2])), float(np.arctan2(outer[0], outer[2]))


EYE_W = float(np.arctan2(EYE_CENTER[1], np.hypot(EYE_CENTER[0], EYE_CENTER[2])))
EYE_U = _canthus_azimuths()  # inner and outer corner azimuth of the left eye
MOUTH_U = float(np.arctan2(0.265, 0.86))  # mouth corner azimuth


def grid(density):
    def rho_u(u):
        u = np.abs(u)
        return density * (
            5
            + 18 * (1 - ramp(u, 1.05, 1.4))
            + 10 * _gauss(u - 0.42, 0.15)
            + 8 * _gauss(u, 0.15)
            + 8 * _gauss(u - 1.5, 0.14)
        )

    def rho_w(w):
        face = ramp(w, -1.25, -1.0) * (1 - ramp(w, 0.85, 1.05))
        return density * (
            5
            + 16 * face
            + 30 * _gauss(w - EYE_W, 0.1)
            + 40 * _gauss(w - MOUTH_W, 0.09)
            + 12 * _gauss(w + 0.33, 0.1)
        )

    half = _nodes(rho_u, 0.0, np.pi, sorted([MOUTH_U, *EYE_U]))
    columns = np.concatenate([-half[:0:-1], half[:-1]])  # -pi .. pi (exclusive), symmetric
    rows = _nodes(rho_w, -np.pi / 2, np.pi / 2, sorted([MOUTH_W, EYE_W]))[1:-1]
    return columns, rows


# -- lids, lips and hair as functions of the grid chart -----------------------------
def _beta(s, p, q):
    s = np.clip(s, 0.0, 1.0)
    peak = p / (p + q)
    return s**p * (1 - s) ** q / (peak**p * (1 - peak) ** q)


def eye_parameter(u):
    """Position s in [0, 1] across the eye (0 at the inner corner) and which eye (+1 left)."""
    side = np.where(u >= 0, 1.0, -1.0)
    s = (np.abs(u) - EYE_U[0]) / (EYE_U[1] - EYE_U[0])
    inside = (s > 0) & (s < 1)
    return np.where(inside, s, 0.0), np.where(inside, side, 0.0)


def lid_offsets(u, state):
    """Latitude offsets of the upper (up, > 0) and lower (down, < 0) lid margin.

    ``state`` maps "left"/"right" to (raise_upper, raise_lower, close): the upper margin
    sits at o_u (1 + raise_upper) - close (o_u + 0.8 o_l), the lower at
    -o_l (1 - raise_lower) + 0.2 close o_l, so close = 1 brings both to -0.8 o_l.
    """
    s, side = eye_parameter(u)
    ou = EYE_OPEN[0] * _beta(s, 0.55, 0.75) * (side != 0)
    ol = EYE_OPEN[1] * _beta(s, 0.8, 0.6) * (side != 0)
    up, low = ou.copy(), -ol
    for name, sign in (("left", 1.0), ("right", -1.0)):
        a_up, a_low, close = state.get(name, (0.0, 0.0, 0.0))
        sel = side == sign
        up[sel] = ou[sel] * (1 + a_up) - close * (ou[sel] + 0.8 * ol[sel])
        low[sel] = -ol[sel] * (1 - a_low) + 0.2 * close * ol[sel]
    return up, low


def warped_latitude(u, w, tag, state):
    """Latitude after opening the eyelid slits: the lid skin is pushed apart."""
    up, low = lid_offsets(u, state)
    d = w - EYE_W
    upper = (d > 0) | ((d == 0) & (tag > 0))
    lower = (d < 0) | ((d == 0) & (tag < 0))
    fu = np.clip(1 - d / LID_FALLOFF[0], 0, 1) ** 2
    fl = np.clip(1 + d / LID_FALLOFF[1], 0, 1) ** 2
    return w + np.where(upper, up * fu, 0.0) + np.where(lower, low * fl, 0.0)


def upper_side(w, tag, line):
    return (w > line) | ((w == line) & (tag > 0))


def lip_heights(u):
    a = np.clip(np.abs(u) / MOUTH_U, 0, 1)
    bow = 1 + 0.18 * _gauss(a - 0.22, 0.085) - 0.10 * _gauss(a, 0.06)
    return (UPPER_LIP * np.sqrt(1 - a**2) * bow, LOWER_LIP * (1 - a**2) ** 0.55)


def lip_coordinate(u, w, tag):
    """Signed position across the lips: t in [0, 1] on the upper lip, [-1, 0] on the lower."""
    hu, hl = lip_heights(u)
    d = w - MOUTH_W
    upper = (d > 0) | ((d == 0) & (tag > 0))
    t = np.where(upper, d / np.maximum(hu, 1e-9), d / np.maximum(hl, 1e-9))
    inside = (np.abs(u) < MOUTH_U) & (np.abs(t) <= 1) & ~((d == 0) & (tag == 0))
    return np.where(inside, t, np.where(upper, 2.0, -2.0)), inside


def _surface_offset(u, w, tag):
    t, inside = lip_coordinate(u, w, tag)
    a = np.clip(np.abs(u) / MOUTH_U, 0, 1)
    amp = np.where(t >= 0, LIP_BULGE[0], LIP_BULGE[1]) * (1 - a**2) ** 0.4
    lips = np.where(inside, amp * np.sin(np.pi * np.clip(np.abs(t), 0, 1)) ** 0.9, 0.0)
    return lips + HAIR * hair_mask(u, w)


def hair_mask(u, w):
    line = 0.78 - 0.69 * (1 - np.cos(u))
    return ramp(w - line, 0.0, 0.1)


def surface_points(u, w, tag, state=MappingProxyType({})):
    """Skin positions of grid chart points (u, w) with slit side ``tag`` and lid ``state``."""
    directions = _direction(u, warped_latitude(u, w, tag, state))
    r = ray_cast(directions) + _surface_offset(u, w, tag)
    return r[:, None] * directions


SURFACE, MOUTH, EYE_LEFT, EYE_RIGHT = 0, 1, 2, 3  # vertex kinds


# -- pockets: the mouth cavity and the back of each eye -------------------------------
# Mouth cavity rings behind the lip rim, as (dy, dz, x factor, width-tapered?) per ring:
# inner lip, gum, teeth front, incisal edge (front, back), palate, throat.
MOUTH_RINGS = (
    (0.012, -0.03, 1.0),
    (0.045, -0.05, 0.97),
    (0.04, -0.056, 0.95),
    (0.003, -0.06, 0.94),
    (0.003, -0.072, 0.92),
    (0.08, -0.2, 0.8),
    (0.04, -0.4, 0.5),
)
MOUTH_RING_COLORS = (
    (0.70, 0.36, 0.36),
    (0.62, 0.25, 0.27),
    (0.93, 0.91, 0.84),
    (0.93, 0.91, 0.84),
    (0.88, 0.86, 0.80),
    (0.25, 0.05, 0.06),
    (0.12, 0.02, 0.03),
)
EYE_RINGS = (EYE_RADIUS - 0.012, 0.45)  # first ring at a radius, then a scale factor


def mouth_pocket_points(rim, side, taper, ring, apex_z):
    """Cavity vertices from their rim (lip edge) positions; ring 0 is the apex."""
    out = np.empty_like(rim)
    k = ring - 1
    table = np.array(MOUTH_RINGS)
    dy, dz, fx = table[k, 0], table[k, 1], table[k, 2]
    tapered = np.where(np.isin(k, (3, 4)), 1.0, taper)  # incisal edges reach the corners
    out[:, 0] = rim[:, 0] * fx
    out[:, 1] = rim[:, 1] + side * dy * tapered
    out[:, 2] = rim[:, 2] + dz
    apex = ring == 0
    out[apex] = (0.0, rim[apex, 1].mean() if apex.any() else 0.0, apex_z)
    return out


def eye_pocket_points(rim, ring, center):
    """Back-of-the-eye vertices: the lid rim pulled inside the eyeball (ring 0: the centre)."""
    v = rim - center
    out = np.where(
        ring[:, None] == 1, center + EYE_RINGS[0] * unit_rows(v), center + v * EYE_RINGS[1]
    )
    out[ring == 0] = center
    return out


class EyeMesh(NamedTuple):
    """One eyeball mesh in its own frame: centred at the origin, cornea towards +z.

    Place it at ``Face.eye_centers[k]`` and rotate it about its centre for gaze.
    ``vertices`` (Ve, 3), ``faces`` (Fe, 3) int, ``normals`` (Ve, 3), ``colors`` (Ve, 3)
    RGB in [0, 1] (sclera, iris, pupil), ``radius`` the eyeball radius.
    """

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    colors: np.ndarray
    radius: float


def eye_mesh(rows=18, cols=32):
    theta = np.linspace(0, np.pi, rows + 1)[1:-1]  # angle from the +z axis (cornea)
    phi = np.linspace(-np.pi, np.pi, cols, endpoint=False)
    t, f = np.meshgrid(theta, phi, indexing="ij")
    bulge = 1 + 0.05 * ramp(0.55 - t, 0, 0.3)  # a slight cornea
    dirs = np.stack([np.sin(t) * np.cos(f), np.sin(t) * np.sin(f), np.cos(t)], -1).reshape(-1, 3)
    v = np.concatenate([[[0, 0, 1.05]], dirs * bulge.reshape(-1, 1), [[0, 0, -1]]]) * EYE_RADIUS
    idx = 1 + np.arange(rows - 1)[:, None] * cols + np.arange(cols)[None, :]
    nxt = np.roll(idx, -1, axis=1)
    tris = [np.stack([np.zeros(cols, int), idx[0], nxt[0]], 1)]
    a, b, c, d = idx[:-1], nxt[:-1], nxt[1:], idx[1:]
    tris += [np.stack([a, d, c], -1).reshape(-1, 3), np.stack([a, c, b], -1).reshape(-1, 3)]
    last = v.shape[0] - 1
    tris.append(np.stack([np.full(cols, last), nxt[-1], idx[-1]], 1))
    faces = np.concatenate(tris)
    angle = np.arccos(np.clip(v[:, 2] / row_norms(v), -1, 1))
    sclera, iris, pupil = np.array([0.95, 0.94, 0.90]), np.array([0.32, 0.45, 0.55]), np.zeros(3)
    iris_w = 1 - ramp(angle, 0.38, 0.42)
    ring = ramp(angle, 0.30, 0.40) * iris_w * 0.5
    colors = (sclera * (1 - iris_w)[:, None] + iris * iris_w[:, None]) * (1 - ring[:, None])
    pupil_w = 1 - ramp(angle, 0.12, 0.15)
    colors = colors * (1 - pupil_w[:, None]) + pupil * pupil_w[:, None]
    return v, faces, colors


# -- the mesh report (re-exported by sandbox.face.head_mesh) ---------------------------------
def mesh_report(vertices: npt.ArrayLike, faces: npt.ArrayLike) -> dict:
    """Topology and quality of a triangle mesh, for checking a generated surface.

    Returns
    -------
    dict with
        ``boundary_edges`` (edges used by one triangle), ``nonmanifold_edges`` (used by
        more than two), ``misoriented_edges`` (shared edges traversed the same way by both
        triangles: inconsistent winding), ``euler`` (V - E + F; 2 for a closed surface
        with no handles), ``min_area`` and ``degenerate`` (triangles with area below
        1e-12 times the mean), ``volume`` (signed; positive when normals point outwards).
        Computed in units of the largest coordinate and scaled back.

    Raises
    ------
    ValueError
        Wrong shapes, NaN or complex coordinates, faces that are not integer indices of
        the vertices, or coordinates above 1e100 (the volume would overflow).

    Examples
    --------
    >>> v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> r = mesh_report(v, [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    >>> r["boundary_edges"], r["misoriented_edges"], r["euler"], round(r["volume"], 6)
    (0, 0, 2, 0.166667)

    Taught in: chapters/08_facial_animation.ipynb
    """
    p = as_finite_array("vertices", vertices, ndim=2, last_axis=3)
    tri = check_faces(faces, p.shape[0])
    scale = mesh_scale(p)
    if scale > 1e100:
        raise ValueError(
            f"`vertices` must have coordinates of at most 1e100 in size: the "
            f"volume (their cube) would overflow; got {scale:g}"
        )
    p = p / scale  # computed in units of the largest coordinate, then scaled back
    directed = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    undirected = np.sort(directed, axis=1)
    _, counts = np.unique(undirected, axis=0, return_counts=True)
    _, dcounts = np.unique(directed, axis=0, return_counts=True)
    a, b, c = p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]]
    area = 0.5 * row_norms(np.cross(b - a, c - a))
    used = np.unique(tri).size
    volume = float(np.sum(np.einsum("ij,ij->i", a, np.cross(b, c))) / 6.0)
    return {
        "boundary_edges": int(np.sum(counts == 1)),
        "nonmanifold_edges": int(np.sum(counts > 2)),
        "misoriented_edges": int(np.sum(dcounts > 1)),
        "euler": int(used - counts.size + tri.shape[0]),
        "min_area": float(area.min()) * scale * scale if area.size else 0.0,
        "degenerate": int(np.sum(area < 1e-12 * max(area.mean(), 1e-300))) if area.size else 0,
        "volume": volume * scale**3,
    }


# -- the conformation warp ------------------------------------------------------------
NASAL_ROOT = np.array([0.0, 0.1, 0.82])
NOSE_AXIS = np.array([0.0, -0.4, 0.22]) / np.linalg.norm([0.0, -0.4, 0.22])


def conform_warp(points: np.ndarray, params) -> np.ndarray:
    """Map reference (generic) points to an individual: a composition of small warps.

    Each parameter is one warp p <- p + w(p) (s - 1) (...) with a compact mask w, applied in
    a fixed order (nose, lips and mouth, eyes, face width, jaw, chin, forehead, scale),
    each to the output of the previous one. Each warp is a diffeomorphism for parameters in
    range (its Jacobian stays positive), so their composition is one too and cannot fold
    the mesh, which a plain sum of the displacements could. A parameter at 1.0 is skipped.
    """
    p = np.array(points, dtype=float)
    g = {k: float(v) - 1.0 for k, v in params.items()}
    if g.get("nose_width"):
        p[:, 0] += (
            plateau(p, (0.0, -0.13, 0.93), (0.22, 0.36, 0.34), 0.5) * g["nose_width"] * p[:, 0]
        )
    if g.get("nose_length"):
        w = plateau(p, (0.0, -0.13, 0.93), (0.22, 0.36, 0.34), 0.5)
        p += (w * g["nose_length"] * ((p - NASAL_ROOT) @ NOSE_AXIS))[:, None] * NOSE_AXIS
    if g.get("lip_fullness"):
        w = plateau(p[:, :2], (0.0, -0.62), (0.30, 0.15), 0.5)
        p[:, 2] += w * g["lip_fullness"] * _soft_plus(p[:, 2] - 0.8, 0.03)
    if g.get("mouth_width"):
        w = plateau(p, (0.0, -0.63, 0.8), (0.42, 0.22, 0.6), 0.5)
        p[:, 0] += w * g["mouth_width"] * p[:, 0]
    centers = [EYE_CENTER * (sign, 1, 1) for sign in (1.0, -1.0)]
    for key in ("eye_spacing", "eye_size", "face_width"):
        if not g.get(key):
            continue
        moved = []
        for c in centers:
            w = plateau(p, c, (0.27, 0.22, 0.45), 0.45) * (np.sign(c[0]) * p[:, 0] > 0)
            if key == "eye_spacing":
                p[:, 0] += w * g[key] * c[0]
                c = c + (g[key] * c[0], 0.0, 0.0)
            elif key == "eye_size":  # about the front of the lids: the eye grows backwards
                front = c + (0.0, 0.0, LID_RADIUS)  # into the head, the face keeps its relief
                p += (w * g[key])[:, None] * (p - front)
                c = front + (1 + g[key]) * (c - front)
            else:  # eyes travel with the widening face but keep their shape: after the
                # x-scaling below, w = 1 points end up translated by g c_x, not stretched
                p[:, 0] += w * g[key] / (1 + g[key]) * (c[0] - p[:, 0])
                c = c * (1 + g[key], 1, 1)
            moved.append(c)
        centers = moved
        if key == "face_width":
            p[:, 0] += g[key] * p[:, 0]
    if g.get("jaw_width"):
        y = p[:, 1]
        w = ramp(-y, 0.35, 0.75) * (1 - ramp(-y, 1.25, 1.55)) * ramp(np.abs(p[:, 0]), 0.05, 0.4)
        p[:, 0] += w * g["jaw_width"] * p[:, 0]
    if g.get("chin_length"):
        p[:, 1] -= g["chin_length"] * _soft_plus(-0.72 - p[:, 1], 0.15)
    if g.get("eye_to_forehead"):
        p[:, 1] += g["eye_to_forehead"] * _soft_plus(p[:, 1] - 0.24, 0.15)
    return (1.0 + g.get("scale", 0.0)) * p
