"""A generic face built in code, and conformational parameters that morph it into individuals.

The head is one closed triangle mesh in scene units (about 2.2 tall, y up, looking along
+z; the subject's left is +x). It starts as a latitude-longitude grid whose rows and columns
crowd where detail is needed (eyes, mouth, nose). Each grid direction is pushed out to the
surface of a smooth signed-distance sculpture (cranium, jaw, cheeks, brow ridge, nose, eye
sockets with the lids wrapped over the eyeballs, ears, neck), then lips and a thin hair
layer are added along the ray. The grid is cut along one row at the mouth and at each eye:
the two sides of a cut are separate vertices, so the mouth can open and the eyelids can
move apart, and each cut is closed by a pocket (the mouth cavity with teeth, the back of
the eye), so the mesh stays watertight. The eyeballs are separate sphere meshes.

Regions (soft masks, exactly zero outside their support) and landmarks (vertex indices)
are defined once on the generic face in its own *reference* coordinates and carried to
every individual: :func:`conform` moves vertices with a smooth warp of the reference space
(overall scale, eye-to-forehead distance, nose length, jaw width ...), so vertex ``i`` is
the same anatomical point on every face. §17.4.1 of the chapter calls these the
conformational parameters; the expressive ones (action units, head rotation, eye opening)
live in :mod:`sandbox.face.facs`.

Taught in: chapters/08_facial_animation.ipynb
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from ..checks import as_finite_array, check_in_range, check_positive
from ..mesh_normals import vertex_normals
from ..vectors import row_norms
from . import _sculpt as sculpt
from ._sculpt import (
    EYE_CENTER,
    EYE_LEFT,
    EYE_RADIUS,
    EYE_RIGHT,
    EYE_RINGS,
    EYE_U,
    EYE_W,
    JAW_PIVOT,
    LID_FALLOFF,
    MOUTH,
    MOUTH_RING_COLORS,
    MOUTH_RINGS,
    MOUTH_U,
    MOUTH_W,
    NECK_PIVOT,
    SURFACE,
    EyeMesh,
    bump,
    eye_parameter,
    eye_pocket_points,
    hair_mask,
    lip_coordinate,
    lip_heights,
    mesh_report,
    mouth_pocket_points,
    plateau,
    ramp,
    surface_points,
    upper_side,
)

__all__ = [
    "CONFORMATION_RANGES",
    "EyeMesh",
    "Face",
    "PRESETS",
    "conform",
    "generic_face",
    "mesh_report",
]

# -- conformational parameters ---------------------------------------------------------
#: Allowed range of each conformational parameter (1.0 is the generic face). Within these
#: ranges no combination folds the mesh (tests/test_face.py tries the corners); outside,
#: some do, so :func:`conform` refuses them.
CONFORMATION_RANGES = MappingProxyType(
    {
        "scale": (0.5, 2.0),  # overall size
        "eye_to_forehead": (0.75, 1.3),  # height of the head above the brows
        "nose_length": (0.75, 1.22),  # nose scaled along its ridge
        "nose_width": (0.8, 1.2),
        "jaw_width": (0.8, 1.25),  # lower face widened towards the jaw angles
        "chin_length": (0.75, 1.3),  # lower face stretched below the mouth
        "face_width": (0.9, 1.1),  # whole head widened, eyes moved, not stretched
        "eye_spacing": (0.9, 1.1),
        "eye_size": (0.85, 1.15),  # eye regions and eyeballs, grown backwards from the lids
        "mouth_width": (0.8, 1.2),
        "lip_fullness": (0.6, 1.5),  # protrusion of the lips
    }
)

#: Three individuals made from the generic face.
PRESETS = MappingProxyType(
    {
        "child": MappingProxyType(
            {
                "scale": 0.82,
                "eye_size": 1.15,
                "eye_to_forehead": 1.15,
                "nose_length": 0.8,
                "nose_width": 0.9,
                "jaw_width": 0.86,
                "chin_length": 0.8,
                "mouth_width": 0.9,
                "lip_fullness": 1.1,
                "face_width": 1.0,
                "eye_spacing": 1.0,
            }
        ),
        "long_face": MappingProxyType(
            {
                "scale": 1.0,
                "eye_to_forehead": 1.12,
                "nose_length": 1.22,
                "nose_width": 0.9,
                "chin_length": 1.22,
                "jaw_width": 0.9,
                "face_width": 0.92,
                "eye_spacing": 0.95,
                "eye_size": 0.95,
                "mouth_width": 0.95,
                "lip_fullness": 0.8,
            }
        ),
        "broad_face": MappingProxyType(
            {
                "scale": 1.05,
                "face_width": 1.1,
                "jaw_width": 1.2,
                "nose_width": 1.2,
                "nose_length": 0.9,
                "mouth_width": 1.12,
                "eye_spacing": 1.05,
                "chin_length": 0.9,
                "lip_fullness": 1.25,
                "eye_size": 0.95,
                "eye_to_forehead": 0.92,
            }
        ),
    }
)


@dataclass(frozen=True, eq=False)
class Face:
    """A head mesh with named regions and landmarks (immutable; arrays are read-only).

    Attributes
    ----------
    vertices : ndarray, shape (V, 3)
        Neutral vertex positions (scene units, y up, face towards +z, subject's left +x).
    faces : ndarray, shape (F, 3), int
        Triangles, counter-clockwise seen from outside; the mesh is closed.
    normals : ndarray, shape (V, 3)
        Unit vertex normals (area-weighted, outward:
        :func:`sandbox.mesh_normals.vertex_normals`).
    colors : ndarray, shape (V, 3)
        RGB in [0, 1]: skin, lips, brows, hair, mouth cavity, teeth.
    regions : mapping of str to ndarray, shape (V,)
        Soft masks in [0, 1], exactly 0 outside the region (``np.flatnonzero(mask)`` is the
        vertex set). Regions the action units move: ``brow_left``, ``eye_left`` (both
        lids), ``cheek_left`` (and ``_right``), ``nose``, ``mouth``, ``jaw``. Regions for
        colour and teaching: ``lips`` (vermilion), ``eyebrow_left/right``, ``scalp`` (hair),
        ``mouth_cavity`` (teeth and throat), ``eye_pocket`` (behind the lids).
    landmarks : mapping of str to int
        Vertex index of named feature points (``lip_corner_left``, ``brow_inner_left``,
        ``upper_lid_left``, ``nose_tip``, ``chin`` ...).
    anchors : mapping of str to ndarray, shape (3,)
        Points that are not vertices: ``eye_center_left/right``, ``jaw_pivot`` (the jaw
        hinge axis passes through it along x), ``neck_pivot`` (for head rotation).
    eye : EyeMesh
        The eyeball mesh shared by both eyes (local frame), already scaled to this face.
    eye_centers : ndarray, shape (2, 3)
        Eyeball centres, left (+x) then right.
    params : mapping of str to float
        The conformational parameters that made this face (all 1.0 for the generic face).
    reference : ndarray, shape (V, 3)
        Positions of the same vertices on the generic face: the material coordinates in
        which regions and action units are defined.
    generic : Generic
        The generic construction (chart, slits, pockets), shared by every face conformed
        from it; internal to :mod:`sandbox.face.facs`.
    """

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    colors: np.ndarray
    regions: Mapping[str, np.ndarray]
    landmarks: Mapping[str, int]
    anchors: Mapping[str, np.ndarray]
    eye: EyeMesh
    eye_centers: np.ndarray
    params: Mapping[str, float]
    reference: np.ndarray
    generic: Generic  # the generic construction this face was conformed from

    @property
    def n_vertices(self) -> int:
        """Number of head vertices V."""
        return int(self.vertices.shape[0])

    def __repr__(self) -> str:
        changed = {k: v for k, v in self.params.items() if v != 1.0}
        return (
            f"Face({self.n_vertices} vertices, {self.faces.shape[0]} triangles, "
            f"params={changed or 'generic'})"
        )


def _frozen(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr)
    arr.flags.writeable = False
    return arr


# -- assembly ------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Generic:
    """Everything built once per density: mesh, chart, pocket structure, masks."""

    density: float
    vertices: np.ndarray  # (V, 3) generic neutral positions = reference coordinates
    faces: np.ndarray  # (F, 3)
    chart: np.ndarray  # (V, 2) grid azimuth u and latitude w (the rim's for pockets)
    tag: np.ndarray  # (V,) +1 upper side of a slit, -1 lower side, 0 elsewhere
    kind: np.ndarray  # (V,) SURFACE, MOUTH, EYE_LEFT or EYE_RIGHT
    ring: np.ndarray  # (V,) pocket ring (1 next to the rim, 0 for an apex and skin)
    rim: np.ndarray  # (V,) index of the rim vertex a pocket vertex hangs from
    taper: np.ndarray  # (V,) mouth pocket opening profile (0 at the corners)
    colors: np.ndarray
    regions: MappingProxyType
    landmarks: MappingProxyType
    anchors: MappingProxyType
    eye_centers: np.ndarray  # (2, 3)
    eye: EyeMesh
    mouth_apex_z: float


def _ro(a):
    a = np.array(a)
    a.flags.writeable = False
    return a


def _index(values, target):
    i = int(np.argmin(np.abs(values - target)))
    assert abs(values[i] - target) < 1e-12, "a feature line missed the grid"
    return i


class _Slit(NamedTuple):
    """A cut along grid row ``row`` between the corner columns ``first`` and ``last``."""

    kind: int  # MOUTH, EYE_LEFT or EYE_RIGHT: the pocket that closes it
    row: int
    first: int
    last: int


@lru_cache(maxsize=4)
def _build_generic(density: float) -> Generic:
    """The generic face at ``density`` (checked by the caller), built once and cached.

    The latitude-longitude grid is cut along the slits (the two sides of a cut are separate
    vertices, :func:`_cut_grid`), its cells are triangulated (:func:`_grid_triangles`), its
    vertices pushed out to the sculpted skin, and every slit is closed by a pocket
    (:func:`_pockets`); regions, colours and landmarks are then computed once for all the
    faces conformed from it.
    """
    columns, rows = sculpt.grid(density)
    grid_id = 1 + np.arange(rows.size)[:, None] * columns.size + np.arange(columns.size)[None, :]
    r_m, r_e = _index(rows, MOUTH_W), _index(rows, EYE_W)
    slits = [
        _Slit(MOUTH, r_m, _index(columns, -MOUTH_U), _index(columns, MOUTH_U)),
        _Slit(EYE_LEFT, r_e, _index(columns, EYE_U[0]), _index(columns, EYE_U[1])),
        _Slit(EYE_RIGHT, r_e, _index(columns, -EYE_U[1]), _index(columns, -EYE_U[0])),
    ]
    u, w, tag, lower = _cut_grid(columns, rows, grid_id, slits)
    tris = _grid_triangles(grid_id, columns, slits, lower)
    surface = surface_points(u, w, tag)
    mouth_apex_z = float(surface[grid_id[r_m, columns.size // 2], 2] - 0.5)
    kind, ring, rim, pocket_tris = _pockets(surface.shape[0], grid_id, slits, lower)
    chart = np.stack([u[rim], w[rim]], 1)
    tag_all = tag[rim]
    taper = np.sqrt(np.clip(1 - (chart[:, 0] / MOUTH_U) ** 2, 0, 1))
    centers = np.array([EYE_CENTER, EYE_CENTER * (-1, 1, 1)])
    vertices = np.concatenate([surface, np.zeros((rim.size - surface.shape[0], 3))])
    vertices = _pocket_positions(vertices, kind, ring, rim, tag_all, taper, centers, mouth_apex_z)
    faces = np.concatenate(tris + pocket_tris).astype(np.int64)
    ev, ef, ec = sculpt.eye_mesh()
    eye = EyeMesh(_ro(ev), _ro(ef), _ro(vertex_normals(ev, ef)), _ro(ec), EYE_RADIUS)
    geo = dict(vertices=vertices, chart=chart, tag=tag_all, kind=kind, ring=ring, rim=rim)
    return Generic(
        density=density,
        vertices=_ro(vertices),
        faces=_ro(faces),
        chart=_ro(chart),
        tag=_ro(tag_all),
        kind=_ro(kind),
        ring=_ro(ring),
        rim=_ro(rim),
        taper=_ro(taper),
        colors=_ro(_colors(**geo)),
        regions=MappingProxyType({k: _ro(v) for k, v in _regions(**geo).items()}),
        landmarks=MappingProxyType(
            _landmarks(vertices, kind, tag_all, grid_id, slits, lower, columns, rows)
        ),
        anchors=MappingProxyType({"jaw_pivot": _ro(JAW_PIVOT), "neck_pivot": _ro(NECK_PIVOT)}),
        eye_centers=_ro(centers),
        eye=eye,
        mouth_apex_z=mouth_apex_z,
    )


def _cut_grid(
    columns: np.ndarray, rows: np.ndarray, grid_id: np.ndarray, slits: list[_Slit]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[int, int]]:
    """Chart coordinates of the grid vertices (two poles, the grid, the lower copies).

    Returns the azimuth ``u`` and latitude ``w`` of every vertex, its slit side ``tag``
    (+1 upper, -1 the lower copy, 0 elsewhere) and the map from each upper vertex inside a
    slit to its lower copy (the slit's two end vertices are shared by both sides).
    """
    nr, nc = rows.size, columns.size
    n_grid = nr * nc + 2
    u = np.concatenate([[0.0], np.broadcast_to(columns, (nr, nc)).ravel(), [0.0]])
    w = np.concatenate(
        [[-np.pi / 2], np.broadcast_to(rows[:, None], (nr, nc)).ravel(), [np.pi / 2]]
    )
    tag = np.zeros(n_grid, int)
    lower: dict[int, int] = {}  # grid vertex -> its lower copy
    for slit in slits:
        for c in range(slit.first + 1, slit.last):
            lower[int(grid_id[slit.row, c])] = n_grid + len(lower)
            tag[grid_id[slit.row, c]] = 1
    dup = np.array(sorted(lower, key=lambda i: lower[i]), dtype=int)
    u, w = np.concatenate([u, u[dup]]), np.concatenate([w, w[dup]])
    return u, w, np.concatenate([tag, -np.ones(dup.size, int)]), lower


def _grid_triangles(
    grid_id: np.ndarray, columns: np.ndarray, slits: list[_Slit], lower: dict[int, int]
) -> list[np.ndarray]:
    """Two triangles per grid cell (diagonals mirrored about the midline) and the pole fans.

    Cells just below a slit use the lower copies of its vertices, so the slit can open.
    """
    nc = columns.size
    n_grid = grid_id.size + 2
    c0 = np.arange(nc)
    c1 = (c0 + 1) % nc
    right_half = (columns >= 0)[:, None]
    slit_rows = {slit.row for slit in slits}
    tris = []
    for r in range(grid_id.shape[0] - 1):
        a, b, cc, d = grid_id[r, c0], grid_id[r, c1], grid_id[r + 1, c1], grid_id[r + 1, c0]
        if r + 1 in slit_rows:
            cc = np.array([lower.get(int(i), i) for i in cc])
            d = np.array([lower.get(int(i), i) for i in d])
        tris.append(np.where(right_half, np.stack([a, b, cc], 1), np.stack([a, b, d], 1)))
        tris.append(np.where(right_half, np.stack([a, cc, d], 1), np.stack([b, cc, d], 1)))
    tris.append(np.stack([np.zeros(nc, int), grid_id[0, c1], grid_id[0, c0]], 1))
    tris.append(np.stack([grid_id[-1, c0], grid_id[-1, c1], np.full(nc, n_grid - 1)], 1))
    return tris


def _pockets(
    n_surface: int, grid_id: np.ndarray, slits: list[_Slit], lower: dict[int, int]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[np.ndarray]]:
    """Rings of pocket vertices sewn to each slit's loop, closed by an apex.

    Each slit's loop runs along its upper chain forwards and its lower chain back; every
    ring copies the loop (new vertices after the ``n_surface`` skin vertices), the last
    ring is fanned to one apex vertex.

    Returns
    -------
    kind, ring, rim : ndarray of int, shape (V,)
        Per vertex (skin first): SURFACE or the pocket's kind; the ring (1 next to the rim,
        0 for an apex and the skin); the rim vertex it hangs from (itself on the skin).
    tris : list of ndarray, shape (k, 3)
        The pocket's triangles.
    """
    kinds, rings, rims = (
        [np.full(n_surface, SURFACE)],
        [np.zeros(n_surface, int)],
        [np.arange(n_surface)],
    )
    tris = []
    next_id = n_surface
    for slit in slits:
        top = [int(grid_id[slit.row, c]) for c in range(slit.first, slit.last + 1)]
        bottom = [lower[int(grid_id[slit.row, c])] for c in range(slit.last - 1, slit.first, -1)]
        loop = np.array(top + bottom)
        prev = loop
        for k in range(1, (len(MOUTH_RINGS) if slit.kind == MOUTH else len(EYE_RINGS)) + 1):
            ids = next_id + np.arange(loop.size)
            next_id += loop.size
            kinds.append(np.full(loop.size, slit.kind))
            rings.append(np.full(loop.size, k))
            rims.append(loop)
            nxt_prev, nxt_ids = np.roll(prev, -1), np.roll(ids, -1)
            tris += [np.stack([nxt_prev, prev, ids], 1), np.stack([nxt_prev, ids, nxt_ids], 1)]
            prev = ids
        apex = next_id
        next_id += 1
        kinds.append(np.array([slit.kind]))
        rings.append(np.array([0]))
        rims.append(np.array([loop[0]]))
        tris.append(np.stack([np.roll(prev, -1), prev, np.full(loop.size, apex)], 1))
    return np.concatenate(kinds), np.concatenate(rings), np.concatenate(rims), tris


def _pocket_positions(vertices, kind, ring, rim, tag, taper, centers, apex_z):
    """Fill in the pocket vertices of ``vertices`` (copy) from their rim vertices."""
    out = vertices.copy()
    sel = kind == MOUTH
    out[sel] = mouth_pocket_points(out[rim[sel]], tag[sel], taper[sel], ring[sel], apex_z)
    for k, pkind in enumerate((EYE_LEFT, EYE_RIGHT)):
        sel = kind == pkind
        out[sel] = eye_pocket_points(out[rim[sel]], ring[sel], centers[k])
    return out


# -- regions, colours, landmarks --------------------------------------------------
def _jaw_weight(u, w, tag):
    """How much a skin point follows the jaw: 1 below the lip line and the line from the
    mouth corners up towards the ears, 0 above, a widening blend beyond the corners."""
    a = np.abs(u)
    beyond = np.maximum(a - MOUTH_U, 0.0)
    line = MOUTH_W + 0.48 * beyond**2 / (beyond + 0.1)  # rises towards the ears
    half = 0.05 + 0.55 * beyond
    blend = ramp((line - w) / half, -1.3, 0.7)  # the corner itself follows the jaw by 0.65
    inside = a < MOUTH_U
    return np.where(inside, np.where(upper_side(w, tag, MOUTH_W), 0.0, 1.0), blend)


def _eyebrow_mask(p):
    x, y, z = np.abs(p[:, 0]), p[:, 1], p[:, 2]
    s = np.clip((x - 0.07) / 0.43, 0, 1)
    centre = 0.283 + 0.045 * np.sin(np.pi * np.minimum(1.15 * s, 1)) - 0.02 * s**2
    half = 0.024 * (1 - 0.6 * s**1.5)
    return 0.85 * (
        ramp(half - np.abs(y - centre), -0.012, 0.012)
        * ramp(x, 0.06, 0.1)
        * (1 - ramp(x, 0.47, 0.52))
        * ramp(z, 0.35, 0.5)
    )


def _lid_mask(u, w, tag, side):
    s, which = eye_parameter(u)
    across = np.sqrt(np.clip(4 * s * (1 - s), 0, 1)) * (which == side)
    d = w - EYE_W
    fu = np.clip(1 - d / LID_FALLOFF[0], 0, 1) ** 2
    fl = np.clip(1 + d / LID_FALLOFF[1], 0, 1) ** 2
    return across * np.where(upper_side(w, tag, EYE_W), fu, fl)


def _regions(vertices, chart, tag, kind, ring, rim):
    """Soft region masks (V,), each exactly zero outside its support."""
    skin = kind == SURFACE
    p, u, w = vertices, chart[:, 0], chart[:, 1]
    mirror = p * (-1, 1, 1)
    out = {}
    for side, name, q in ((1, "left", p), (-1, "right", mirror)):
        out[f"brow_{name}"] = plateau(q, (0.27, 0.44, 0.78), (0.38, 0.42, 0.5)) * ramp(
            q[:, 1], 0.12, 0.2
        )
        out[f"eye_{name}"] = _lid_mask(u, w, tag, side)
        out[f"cheek_{name}"] = plateau(q, (0.36, -0.2, 0.7), (0.32, 0.32, 0.5))
        out[f"eyebrow_{name}"] = _eyebrow_mask(q) * (q[:, 0] > 0)
    out["nose"] = plateau(p, (0.0, -0.1, 0.95), (0.28, 0.44, 0.5)) * ramp(w - MOUTH_W, 0.0, 0.03)
    out["mouth"] = plateau(p, (0.0, -0.66, 0.8), (0.5, 0.42, 0.65))
    mandible = -0.85 - 0.25 * np.clip((p[:, 2] + 0.1) / 0.7, 0, 1)  # lower jaw border, side view
    out["jaw"] = (
        _jaw_weight(u, w, tag)
        * ramp(p[:, 1] - mandible, -0.22, -0.02)
        * (1 - ramp(np.abs(u), 1.0, 1.7))
    )
    t, inside = lip_coordinate(u, w, tag)
    out["lips"] = np.where(inside, 1 - ramp(np.abs(t), 0.85, 1.0), 0.0)
    out["scalp"] = hair_mask(u, w)
    for name in list(out):  # pockets: computed above from pocket positions; redo from rims
        mask = out[name]
        mask = np.where(skin, mask, mask[rim])
        if name == "mouth":
            mask = np.where((kind == MOUTH) & (ring != 1), 0.0, mask)
        elif name == "jaw":
            mask = np.where((kind == MOUTH) & (ring == 0), 0.5, mask)
        elif not name.startswith("eye_"):
            mask = np.where(skin, mask, 0.0)
        out[name] = mask
    out["eye_left"] = np.where(kind == EYE_RIGHT, 0.0, out["eye_left"])
    out["eye_right"] = np.where(kind == EYE_LEFT, 0.0, out["eye_right"])
    out["mouth_cavity"] = ((kind == MOUTH) & (ring != 1)).astype(float)
    out["eye_pocket"] = ((kind == EYE_LEFT) | (kind == EYE_RIGHT)).astype(float)
    return out


SKIN, LIP, BROW, HAIR_RGB = (
    (0.86, 0.66, 0.54),
    (0.74, 0.40, 0.40),
    (0.30, 0.20, 0.14),
    (0.26, 0.17, 0.11),
)


def _colors(vertices, chart, tag, kind, ring, rim):
    reg = _regions(vertices, chart, tag, kind, ring, rim)
    col = np.tile(SKIN, (vertices.shape[0], 1))
    folded = np.column_stack([np.abs(vertices[:, 0]), vertices[:, 1:]])
    blush = bump(folded, (0.38, -0.25, 0.7), (0.2, 0.16, 0.4))
    col = col + blush[:, None] * (np.array((0.86, 0.58, 0.50)) - SKIN) * 0.4
    for mask, rgb in (
        (reg["lips"], LIP),
        (reg["scalp"], HAIR_RGB),
        (reg["eyebrow_left"] + reg["eyebrow_right"], BROW),
    ):
        col = col * (1 - mask[:, None]) + mask[:, None] * np.array(rgb)
    mouth = kind == MOUTH
    col[mouth & (ring > 0)] = np.array(MOUTH_RING_COLORS)[ring[mouth & (ring > 0)] - 1]
    col[mouth & (ring == 0)] = MOUTH_RING_COLORS[-1]
    eye = (kind == EYE_LEFT) | (kind == EYE_RIGHT)
    col[eye] = np.where((ring[eye] == 1)[:, None], (0.80, 0.50, 0.47), (0.35, 0.12, 0.12))
    return np.clip(col, 0, 1)


def _nearest(vertices, kind, point, front=0.3):
    ok = (kind == SURFACE) & (vertices[:, 2] > front)
    d = row_norms(vertices[:, : len(point)] - point)
    return int(np.argmin(np.where(ok, d, np.inf)))


def _landmarks(vertices, kind, tag, grid_id, slits, lower, columns, rows):
    """Vertex index of every named feature point (see :attr:`Face.landmarks`)."""
    (_, r_m, ma, mb), (_, r_e, la, lb), (_, _, ra, rb) = slits
    mid = columns.size // 2
    marks = {
        "lip_corner_left": grid_id[r_m, mb],
        "lip_corner_right": grid_id[r_m, ma],
        "upper_lip_center": grid_id[r_m, mid],
        "lower_lip_center": lower[grid_id[r_m, mid]],
        "eye_inner_corner_left": grid_id[r_e, la],
        "eye_outer_corner_left": grid_id[r_e, lb],
        "eye_inner_corner_right": grid_id[r_e, rb],
        "eye_outer_corner_right": grid_id[r_e, ra],
    }
    hu, hl = lip_heights(np.array([0.0]))
    marks["upper_lip_top"] = grid_id[int(np.argmin(np.abs(rows - MOUTH_W - hu[0]))), mid]
    marks["lower_lip_bottom"] = grid_id[int(np.argmin(np.abs(rows - MOUTH_W + hl[0]))), mid]
    for name, (a, b) in (("left", (la, lb)), ("right", (ra, rb))):
        c = (a + b) // 2 if name == "left" else (a + b + 1) // 2
        marks[f"upper_lid_{name}"] = grid_id[r_e, c]
        marks[f"lower_lid_{name}"] = lower[grid_id[r_e, c]]
    for name, sign in (("left", 1), ("right", -1)):
        for key, (x, y) in {
            "brow_inner": (0.10, 0.29),
            "brow_mid": (0.27, 0.33),
            "brow_outer": (0.46, 0.29),
            "cheek": (0.40, -0.22),
        }.items():
            marks[f"{key}_{name}"] = _nearest(vertices, kind, np.array([sign * x, y]))
        marks[f"jaw_angle_{name}"] = _nearest(
            vertices, kind, np.array([sign * 0.56, -0.8, -0.1]), -9
        )
    ok = kind == SURFACE
    marks["nose_tip"] = int(np.argmax(np.where(ok, vertices[:, 2], -np.inf)))
    marks["nose_root"] = _nearest(vertices, kind, np.array([0.0, 0.1]))
    marks["forehead"] = _nearest(vertices, kind, np.array([0.0, 0.62]))
    marks["chin"] = _nearest(vertices, kind, np.array([0.0, -1.02]))
    return {k: int(v) for k, v in marks.items()}


# -- construction ----------------------------------------------------------------------
def _make_face(generic: Generic, params: Mapping[str, float]) -> Face:
    vertices = sculpt.conform_warp(generic.vertices, params)
    centers = sculpt.conform_warp(generic.eye_centers, params)
    anchors = {
        name: sculpt.conform_warp(point[None], params)[0] for name, point in generic.anchors.items()
    }
    anchors["eye_center_left"], anchors["eye_center_right"] = centers
    radius = generic.eye.radius * params["scale"] * params["eye_size"]
    k = radius / generic.eye.radius
    eye = EyeMesh(
        _frozen(generic.eye.vertices * k),
        generic.eye.faces,
        generic.eye.normals,
        generic.eye.colors,
        float(radius),
    )
    return Face(
        vertices=_frozen(vertices),
        faces=generic.faces,
        normals=_frozen(vertex_normals(vertices, generic.faces)),
        colors=generic.colors,
        regions=generic.regions,
        landmarks=generic.landmarks,
        anchors=MappingProxyType({k_: _frozen(v) for k_, v in anchors.items()}),
        eye=eye,
        eye_centers=_frozen(centers),
        params=MappingProxyType(dict(params)),
        reference=generic.vertices,
        generic=generic,
    )


def _check_density(density: float) -> float:
    density = check_positive("density", density)
    if not 0.5 <= density <= 2.5:
        raise ValueError(
            f"`density` must lie in [0.5, 2.5] (about 1,700 to 40,000 vertices); got {density:g}"
        )
    return round(density, 3)


def generic_face(density: float = 1.0) -> Face:
    """The generic face: a closed head mesh with eyes, regions and landmarks.

    Parameters
    ----------
    density : float
        Grid density relative to the default; the vertex count grows as its square
        (about 6,500 at 1.0, 5,400 at 0.9). Allowed range [0.5, 2.5]; the construction
        is cached, so a second call with the same density is free.

    Returns
    -------
    Face
        With all conformational parameters at 1.0.

    Raises
    ------
    ValueError
        ``density`` outside [0.5, 2.5].

    Examples
    --------
    >>> face = generic_face()
    >>> face.vertices.shape[1], face.faces.shape[1]
    (3, 3)
    >>> nose, chin = face.landmarks["nose_tip"], face.landmarks["chin"]
    >>> bool(face.vertices[nose, 2] > face.vertices[chin, 2])
    True

    Taught in: chapters/08_facial_animation.ipynb
    """
    generic = _build_generic(_check_density(density))
    return _make_face(generic, {name: 1.0 for name in CONFORMATION_RANGES})


def conform(face: Face, preset: str | None = None, **params: float) -> Face:
    """Morph a face into an individual with conformational parameters (§17.4.1).

    Each parameter is a factor, 1.0 leaving the generic face alone; it acts through a
    smooth warp of the reference space with a compact mask, for example ``nose_length``
    scales points near the nose along the ridge,

    .. math::

        \\mathbf{p}' = \\mathbf{p} + w(\\mathbf{p})\\,(s - 1)\\,
        ((\\mathbf{p} - \\mathbf{c})\\cdot\\mathbf{a})\\,\\mathbf{a},

    with ``w`` 1 on the nose and 0 beyond it, ``c`` the nasal root, ``a`` the ridge
    direction. The warps are composed in a fixed order (nose, mouth, eyes, face width,
    jaw, chin, forehead, scale), each acting on the previous one's output: each is a
    diffeomorphism within its range, so the composition cannot fold the mesh (a plain sum
    of the displacements could). Conforming always starts from the *generic* positions:
    parameters not given are taken from ``face.params``, so
    ``conform(conform(f, nose_length=1.2), jaw_width=1.1)`` equals
    ``conform(f, nose_length=1.2, jaw_width=1.1)``.

    Parameters
    ----------
    face : Face
        Any face; its generic construction is reused.
    preset : {"child", "long_face", "broad_face"}, optional
        Start from one of :data:`PRESETS` instead of ``face.params``.
    **params : float
        Any of :data:`CONFORMATION_RANGES` (``scale``, ``eye_to_forehead``,
        ``nose_length``, ``nose_width``, ``jaw_width``, ``chin_length``, ``face_width``,
        ``eye_spacing``, ``eye_size``, ``mouth_width``, ``lip_fullness``).

    Returns
    -------
    Face
        Same topology, regions and landmarks; new vertices, normals, anchors and eyes.

    Raises
    ------
    ValueError
        An unknown parameter or preset, or a value outside its range (the warps would
        fold the mesh there).

    Examples
    --------
    >>> face = generic_face()
    >>> big = conform(face, scale=1.5)
    >>> bool(np.allclose(big.vertices, 1.5 * face.vertices))
    True
    >>> conform(face, preset="child").params["eye_size"]
    1.15

    Taught in: chapters/08_facial_animation.ipynb
    """
    if not isinstance(face, Face):
        raise ValueError(f"`face` must be a Face (from generic_face); got {type(face).__name__}")
    if preset is None:
        merged = dict(face.params)
    else:
        if not isinstance(preset, str) or preset not in PRESETS:
            raise ValueError(
                f"`preset` must be one of {', '.join(map(repr, PRESETS))}; got {preset!r}"
            )
        merged = {name: 1.0 for name in CONFORMATION_RANGES} | dict(PRESETS[preset])
    for name, value in params.items():
        if name not in CONFORMATION_RANGES:
            raise ValueError(
                f"unknown conformational parameter {name!r}; expected one of "
                f"{', '.join(CONFORMATION_RANGES)}"
            )
        low, high = CONFORMATION_RANGES[name]
        merged[name] = float(check_in_range(name, as_finite_array(name, value, ndim=0), low, high))
    return _make_face(face.generic, merged)
