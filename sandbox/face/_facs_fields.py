"""Private: the action-unit displacement fields designed on the generic face.

Each field is built from compact masks (exactly zero outside their support) in the
generic face's reference coordinates and chart; :mod:`sandbox.face.facs` carries them to an
individual through the conformation warp. Amounts are in scene units at full intensity.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..mesh_normals import vertex_normals
from ..rotations.conversions import matrix_from_quat
from ..rotations.quaternion import quat_from_axis_angle
from ..vectors import row_norms
from . import _sculpt as sc
from .head_mesh import Generic


class _Frame(NamedTuple):
    """What the generic field designs need, computed once per generic face."""

    g: Generic
    p: np.ndarray  # reference positions (V, 3)
    n: np.ndarray  # reference normals
    skin: np.ndarray  # surface (not pocket) vertices
    above: np.ndarray  # on or above the lip line (upper side of the mouth slit)
    lip_t: np.ndarray  # continuous lip coordinate: (w - w_line) / lip height


def _frame(g: Generic) -> _Frame:
    u, w = g.chart[:, 0], g.chart[:, 1]
    hu, hl = sc.lip_heights(u)
    above = sc.upper_side(w, g.tag, sc.MOUTH_W)
    floor = 0.3 * sc.UPPER_LIP  # the heights vanish at the corners; keep t finite and smooth there
    t = np.where(
        above, (w - sc.MOUTH_W) / np.maximum(hu, floor), (w - sc.MOUTH_W) / np.maximum(hl, floor)
    )
    return _Frame(
        g, g.vertices, vertex_normals(g.vertices, g.faces), g.kind == sc.SURFACE, above, t
    )


def _folded(f: _Frame, side: float):
    q = f.p.copy()
    q[:, 0] *= side
    return q


def _field(f: _Frame, side: float, region: np.ndarray, *terms):
    """Sum of (amount (V,), direction (3,), mode) terms in folded coordinates (x towards
    the side's outer edge), times the region mask.

    Modes: "slide" moves the skin over the sculpture (its chart point moves by the x, y of
    the direction, then the ray is cast again: the brow skin glides over the bone rather
    than the bone moving); "raw" adds the direction as it is; "normal" pushes along the
    surface normal by the direction's first component. Pocket vertices follow their rim
    on the inner-lip ring and stay put deeper in (the teeth do not move with the lips).
    """
    g = f.g
    d = np.zeros_like(f.p)
    du, dw = np.zeros(f.p.shape[0]), np.zeros(f.p.shape[0])
    for amount, direction, mode in terms:
        a = np.asarray(amount, float) * region
        dx, dy, dz = (float(c) for c in direction)
        if mode == "slide":
            radius = row_norms(f.p)
            du += a * dx * side / (radius * np.cos(g.chart[:, 1]))
            dw += a * dy / radius
        elif mode == "normal":
            d += (a * dx)[:, None] * f.n
        else:
            d += a[:, None] * np.array([dx * side, dy, dz])
    moved = f.skin & ((du != 0) | (dw != 0))
    if moved.any():
        u, w = g.chart[moved, 0] + du[moved], g.chart[moved, 1] + dw[moved]
        d[moved] += sc.surface_points(u, w, g.tag[moved]) - f.p[moved]
    d[~f.skin] = 0.0
    inner = (g.kind == sc.MOUTH) & (g.ring == 1)
    d[inner] = d[g.rim[inner]]
    return d


def _lid_field(f: _Frame, side: float, state: tuple[float, float, float]) -> np.ndarray:
    """Lids moved by changing the slit opening and re-projecting onto the sculpture."""
    g = f.g
    u, w = g.chart[:, 0], g.chart[:, 1]
    name = "left" if side > 0 else "right"
    new = sc.warped_latitude(u, w, g.tag, {name: state})
    old = sc.warped_latitude(u, w, g.tag, {})
    moved = f.skin & (new != old)
    p = g.vertices.copy()
    p[moved] = sc.surface_points(u[moved], w[moved], g.tag[moved], {name: state})
    pocket = g.kind == (sc.EYE_LEFT if side > 0 else sc.EYE_RIGHT)
    center = g.eye_centers[0 if side > 0 else 1]
    p[pocket] = sc.eye_pocket_points(p[g.rim[pocket]], g.ring[pocket], center)
    return p - g.vertices


def _lip_span(x, power=0.7):
    """1 at the mouth centre line falling to 0 at |x| = 0.3 (the corners are at 0.265)."""
    return np.clip(1 - (x / 0.3) ** 2, 0, 1) ** power


def generic_fields(g: Generic) -> dict[str, np.ndarray]:
    """Every AU half ("AU12L", "AU12R", "AU26" ...) on the generic face, shape (V, 3).

    Brows: frontalis raises the inner (AU1) or outer (AU2) brow, corrugator and procerus
    lower and knit it (AU4). Lids (AU5, AU7, AU43, part of AU6) re-open the lid slit and
    project again onto the sculpture, so the margins slide over the eyeball. Mouth AUs move
    the corners (12, 14, 15, 20), one lip (10, 16, 17) or both (18, 22, 23, 24, 25) with
    compact bumps; AU26 turns the jaw region about the hinge axis.
    """
    f = _frame(g)
    out: dict[str, np.ndarray] = {}
    for side, s in ((1.0, "L"), (-1.0, "R")):
        for fields in (_brow_fields, _lid_and_cheek_fields, _nose_fields, _lip_corner_fields):
            out |= {f"AU{n}{s}": d for n, d in fields(f, side).items()}
    out |= _midline_fields(f)
    out["AU26"] = _jaw_field(f)
    return out


def _side(f: _Frame, side: float) -> tuple[np.ndarray, np.ndarray, str]:
    """Positions folded onto the left half (x > 0 on the ``side`` moved) and its name."""
    q = _folded(f, side)
    return q, q[:, 0], "left" if side > 0 else "right"


def _brow_fields(f: _Frame, side: float) -> dict[int, np.ndarray]:
    """AU1 (inner brow raiser), AU2 (outer brow raiser), AU4 (brow lowerer) of one side."""
    q, x, nm = _side(f, side)
    y = q[:, 1]
    # halves share the midline: this weight and its mirror sum to 1, so L + R is smooth
    brow = f.g.regions[f"brow_{nm}"] * sc.ramp(x, -0.1, 0.1)
    forehead = (1 - sc.ramp(y, 0.33, 0.74)) * sc.ramp(y, 0.17, 0.27)
    inner = np.clip(1 - ((x - 0.10) / 0.22) ** 2, 0, 1) ** 2
    outer = np.clip(1 - ((x - 0.42) / 0.24) ** 2, 0, 1) ** 2
    mid = np.clip(1 - ((x - 0.12) / 0.36) ** 2, 0, 1) ** 1.5 * sc.ramp(x, -0.06, 0.02)
    medial = sc.ramp(x, 0.0, 0.12)  # pulls towards the midline vanish on it: no fold
    glabella = sc.bump(q, (0.04, 0.2, 0.85), (0.1, 0.12, 0.3))
    lowering = (1 - sc.ramp(y, 0.33, 0.74)) * sc.ramp(y, 0.13, 0.3)  # gentle over the lid
    return {
        1: _field(
            f,
            side,
            brow,
            (0.085 * inner * forehead, (0, 1, 0), "slide"),
            (0.085 * inner * forehead * medial, (-0.12, 0, 0), "slide"),
        ),
        2: _field(f, side, brow, (0.08 * outer * forehead, (0.15, 1, 0), "slide")),
        4: _field(
            f,
            side,
            brow,
            (mid * lowering, (0, -0.06, 0), "raw"),
            (mid * lowering * medial, (-0.05, 0, 0), "raw"),
            (0.012 * glabella, (1, 0, 0), "normal"),
        ),
    }


def _lid_and_cheek_fields(f: _Frame, side: float) -> dict[int, np.ndarray]:
    """AU5 (upper lid raiser), AU43 (eyes closed), AU7 (lid tightener), AU6 (cheek raiser)."""
    q, _, nm = _side(f, side)
    below_lid = sc.ramp(sc.EYE_W - f.g.chart[:, 1], 0.0, 0.24)
    apple = sc.bump(q, (0.33, -0.14, 0.75), (0.24, 0.24, 0.4)) * below_lid
    crow = sc.bump(q, (0.5, 0.04, 0.55), (0.1, 0.12, 0.3)) * below_lid
    return {
        5: _lid_field(f, side, (0.65, 0.0, 0.0)),
        43: _lid_field(f, side, (0.0, 0.0, 1.0)),
        7: _lid_field(f, side, (-0.2, 0.45, 0.0)),
        6: _lid_field(f, side, (-0.08, 0.6, 0.0))
        + _field(
            f,
            side,
            f.g.regions[f"cheek_{nm}"],
            (0.07 * apple, (0, 1, 0.15), "slide"),
            (0.03 * apple, (1, 0, 0), "normal"),
            (0.025 * crow, (-1, 0.4, 0), "slide"),
        ),
    }


def _nose_fields(f: _Frame, side: float) -> dict[int, np.ndarray]:
    """AU9 (nose wrinkler) and AU10 (upper lip raiser) of one side."""
    q, x, _ = _side(f, side)
    R = f.g.regions
    ala = sc.bump(q, (0.08, -0.28, 0.9), (0.14, 0.2, 0.3))
    root = sc.bump(q, (0.05, 0.12, 0.85), (0.12, 0.14, 0.3))
    lip_up = sc.bump(q, (0.08, -0.55, 0.9), (0.16, 0.12, 0.3)) * f.above
    halfx = sc.ramp(x, -0.03, 0.03)
    upper_lip = sc.bump(q, (0.08, -0.6, 0.9), (0.26, 0.22, 0.4)) * f.above
    fold = sc.bump(q, (0.2, -0.42, 0.8), (0.14, 0.14, 0.3))
    return {
        9: _field(
            f,
            side,
            R["nose"] * halfx,
            (0.05 * ala, (0.25, 1, 0), "raw"),
            (0.03 * root, (0, -1, 0), "raw"),
            (-0.012 * root, (1, 0, 0), "normal"),
        )
        + _field(f, side, R["mouth"] * halfx, (0.035 * lip_up, (0, 1, 0), "raw")),
        10: _field(
            f,
            side,
            R["mouth"] * halfx,
            (0.075 * upper_lip, (0, 1, 0.3), "raw"),
            (0.02 * fold, (0, 1, 0), "raw"),
        ),
    }


def _lip_corner_fields(f: _Frame, side: float) -> dict[int, np.ndarray]:
    """AU12, AU14, AU15, AU16 and AU20: the lip corner and the lower lip of one side."""
    q, x, nm = _side(f, side)
    mouth = f.g.regions["mouth"]
    corner = q[f.g.landmarks[f"lip_corner_{nm}"]]
    pull = sc.bump(q, corner, (0.25, 0.2, 0.35))
    bulge = sc.bump(q, (0.32, -0.4, 0.76), (0.18, 0.18, 0.35))
    tight = sc.bump(q, corner, (0.12, 0.1, 0.3))
    dimple = sc.bump(q, corner + (0.06, 0.0, 0.0), (0.05, 0.05, 0.3))
    down = sc.bump(q, corner + (0.0, -0.03, 0.0), (0.18, 0.2, 0.3))
    lower_lip = sc.bump(q, (0.09, -0.7, 0.9), (0.2, 0.2, 0.4)) * ~f.above
    stretch = sc.bump(q, corner, (0.22, 0.15, 0.3))
    return {
        12: _field(
            f,
            side,
            mouth,
            (0.1 * pull, (0.45, 0.8, -0.3), "raw"),
            (0.025 * bulge, (0, 1, 0), "raw"),
            (0.015 * bulge, (1, 0, 0), "normal"),
        ),
        14: _field(
            f,
            side,
            mouth,
            (0.035 * tight, (0.4, 0.2, -0.9), "raw"),
            (-0.015 * dimple, (1, 0, 0), "normal"),
        ),
        15: _field(f, side, mouth, (0.065 * down, (0.12, -1, 0.05), "raw")),
        16: _field(
            f,
            side,
            mouth * sc.ramp(x, -0.03, 0.03),
            (0.05 * lower_lip, (0.2, -1, 0.25), "raw"),
        ),
        20: _field(f, side, mouth, (0.055 * stretch, (1, -0.2, -0.2), "raw")),
    }


def _midline_fields(f: _Frame) -> dict[str, np.ndarray]:
    """The midline lip and chin actions: AU17, AU18, AU22, AU23, AU24, AU25."""
    p, t, below, mouth = f.p, f.lip_t, ~f.above, f.g.regions["mouth"]
    x = p[:, 0]
    span = _lip_span(x)
    lips_area = sc.plateau(p, (0.0, -0.63, 0.9), (0.4, 0.22, 0.45), 0.5)
    chin = sc.bump(p, (0.0, -0.85, 0.8), (0.26, 0.28, 0.45)) * below
    vermilion_lower = np.clip(1 - np.abs(t + 0.5) / 0.7, 0, 1) * below
    evert = np.clip(1.6 - np.abs(t), 0, 1) * lips_area
    squeeze = np.clip(1 - (np.abs(t) - 1) / 1.5, 0, 1) * lips_area
    height = (f.g.chart[:, 1] - sc.MOUTH_W) * 1.07  # signed distance from the lip line
    ridge = np.clip(1 - np.abs(np.abs(t) - 1.6) / 0.6, 0, 1) * lips_area
    up = np.clip(1 - (t - 1) / 2, 0, 1) * f.above * span
    low = np.clip(1 - (-t - 1) / 2.5, 0, 1) * below * span
    return {
        "AU17": _field(
            f,
            1.0,
            mouth,
            (0.03 * chin, (0, 1, 0.5), "raw"),
            (0.015 * vermilion_lower * span, (0, 0.6, 1), "raw"),
        ),
        "AU18": _field(f, 1.0, mouth, (lips_area, (0, 0, 0.05), "raw"))
        + _field(f, 1.0, mouth, (-0.35 * lips_area * x, (1, 0, 0), "raw")),
        "AU22": _field(
            f,
            1.0,
            mouth,
            (evert * f.above, (0, 0.012, 0.035), "raw"),
            (evert * below, (0, -0.02, 0.035), "raw"),
            (-0.12 * lips_area * x, (1, 0, 0), "raw"),
        ),
        "AU23": _field(
            f,
            1.0,
            mouth,
            (-0.35 * squeeze * height, (0, 1, 0), "raw"),
            (squeeze, (0, 0, -0.008), "raw"),
            (-0.06 * lips_area * x, (1, 0, 0), "raw"),
        ),
        "AU24": _field(
            f,
            1.0,
            mouth,
            (-0.5 * squeeze * height, (0, 1, 0), "raw"),
            (squeeze, (0, 0, -0.025), "raw"),
            (0.01 * ridge, (1, 0, 0), "normal"),
        ),
        "AU25": _field(f, 1.0, mouth, (up, (0, 0.012, 0), "raw"), (low, (0, -0.035, 0.004), "raw")),
    }


JAW_OPENING = 0.2
"""Turn of the jaw about its hinge axis (+x through ``JAW_PIVOT``) at full AU26, radians."""


def _jaw_field(f: _Frame) -> np.ndarray:
    """AU26 (jaw drop): the jaw region turned about the hinge, weighted by its mask."""
    R = matrix_from_quat(quat_from_axis_angle([1.0, 0.0, 0.0], JAW_OPENING))
    rel = f.p - sc.JAW_PIVOT
    return f.g.regions["jaw"][:, None] * (rel @ R.T - rel)
