"""FACS action units as displacement fields, emotions as action-unit maps, and expressive poses.

The Facial Action Coding System (Ekman & Friesen 1978; revised by Ekman, Friesen & Hager
2002) splits every visible facial movement into *action units* (AUs), each produced by one
muscle or a small group. Here each AU is a displacement field ``D_k`` of shape (V, 3) on a
:class:`~sandbox.face.head_mesh.Face`: the motion of every vertex at full intensity. An
expression is the weighted sum (§17.4.1)

.. math::

    \\mathbf{p}_i(a) = \\mathbf{p}_i + \\sum_k a_k\\, \\mathbf{D}_{k,i}, \\qquad a_k \\in [0, 1],

which is exactly what a three.js mesh computes from morph targets. The fields are designed
once on the generic face (brows and cheeks slide along the skin, lids slide over the
eyeball, the jaw turns about its hinge) and carried to an individual by the conformation
warp ``W`` of :func:`sandbox.face.head_mesh.conform`: ``D_k = W(p_ref + D_k^ref) - W(p_ref)``. Each
field is zero outside its region's mask.

Intensities outside [0, 1] are *refused* (ValueError), not clipped: the blend is linear and
a student testing ``blend(a + b) == blend(a) + blend(b) - neutral`` must not be fooled by a
silent clip; a slider never produces such values, so an out-of-range number is a mistake.
Mixing emotions (:func:`mix_emotions`) and :func:`pose` may add AU maps whose sum passes 1;
those sums saturate at 1 (a muscle cannot contract more than fully), as documented there.

Keys: ``12``, ``"12"`` or ``"AU12"`` mean both halves of AU12; ``"AU12L"`` / ``"L12"`` the
subject's left half (+x), ``"AU12R"`` / ``"R12"`` the right. FACS lets a coder score an
AU on one side only when it shows there (Ekman, Friesen & Hager 2002, the L/R prefixes);
here the AUs of paired muscles have halves, and the midline actions (17, 18, 22, 23, 24,
25, 26: one chin, one sphincter, one jaw) do not.

For a browser view, :func:`action_unit_basis` gives the fields as morph targets. Note that
three.js r97 blends at most 8 morph targets at once (4 with morph normals), so export the
bilateral fields (one target per AU) and the halves only where needed.

Taught in: chapters/08_facial_animation.ipynb
"""

from __future__ import annotations

import re
import weakref
from collections.abc import Iterable, Mapping
from functools import lru_cache
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_in_range, check_positive
from ..rotations.conversions import matrix_from_quat
from ..rotations.euler import quat_from_euler
from ..rotations.quaternion import check_quat, quat_identity, quat_multiply
from . import _sculpt as sc
from ._facs_fields import generic_fields
from .head_mesh import Face, Generic

__all__ = [
    "ACTION_UNITS",
    "ActionUnit",
    "EMOTIONS",
    "EMOTION_CODES",
    "INTENSITY_LETTERS",
    "Pose",
    "action_unit_basis",
    "action_unit_displacements",
    "blend",
    "canonical_key",
    "feature_weights",
    "head_transform",
    "mix_emotions",
    "parse_facs",
    "pose",
]


class ActionUnit(NamedTuple):
    """One FACS action unit: number, FACS name, muscular basis, regions it moves, sided."""

    number: int
    name: str
    muscles: str
    regions: tuple[str, ...]
    sided: bool


_AU_TABLE = (
    (1, "Inner Brow Raiser", "frontalis, pars medialis", ("brow",), True),
    (2, "Outer Brow Raiser", "frontalis, pars lateralis", ("brow",), True),
    (4, "Brow Lowerer", "corrugator supercilii, depressor supercilii, procerus", ("brow",), True),
    (5, "Upper Lid Raiser", "levator palpebrae superioris", ("eye",), True),
    (6, "Cheek Raiser", "orbicularis oculi, pars orbitalis", ("cheek", "eye"), True),
    (7, "Lid Tightener", "orbicularis oculi, pars palpebralis", ("eye",), True),
    (9, "Nose Wrinkler", "levator labii superioris alaeque nasi", ("nose", "mouth"), True),
    (10, "Upper Lip Raiser", "levator labii superioris", ("mouth",), True),
    (12, "Lip Corner Puller", "zygomaticus major", ("mouth",), True),
    (14, "Dimpler", "buccinator", ("mouth",), True),
    (15, "Lip Corner Depressor", "depressor anguli oris (triangularis)", ("mouth",), True),
    (16, "Lower Lip Depressor", "depressor labii inferioris", ("mouth",), True),
    (17, "Chin Raiser", "mentalis", ("mouth",), False),
    (18, "Lip Pucker", "incisivii labii superioris and inferioris", ("mouth",), False),
    (20, "Lip Stretcher", "risorius with platysma", ("mouth",), True),
    (22, "Lip Funneler", "orbicularis oris", ("mouth",), False),
    (23, "Lip Tightener", "orbicularis oris", ("mouth",), False),
    (24, "Lip Pressor", "orbicularis oris", ("mouth",), False),
    (
        25,
        "Lips Part",
        "depressor labii inferioris, or relaxation of mentalis or orbicularis oris",
        ("mouth",),
        False,
    ),
    (26, "Jaw Drop", "masseter, relaxed temporalis and internal pterygoid", ("jaw",), False),
    (43, "Eyes Closed", "relaxation of levator palpebrae superioris", ("eye",), True),
)

#: The action units by number. ``regions`` name :attr:`Face.regions` entries (with
#: ``_left`` / ``_right`` appended for the halves of a sided AU).
ACTION_UNITS = MappingProxyType({row[0]: ActionUnit(*row) for row in _AU_TABLE})

#: FACS intensity letters A (trace) to E (maximum) read as intensities in [0, 1]; the
#: equal steps are this sandbox's convention (FACS itself defines ordinal levels only).
INTENSITY_LETTERS = MappingProxyType({"A": 0.2, "B": 0.4, "C": 0.6, "D": 0.8, "E": 1.0})

_KEY = re.compile(r"^(?:AU)?\s*([LR])?\s*(\d+)\s*([LR])?([A-E])?$")


def _sides(number: int) -> tuple[str, ...]:
    return ("L", "R") if ACTION_UNITS[number].sided else ("",)


def _components() -> tuple[str, ...]:
    return tuple(f"AU{n}{s}" for n in ACTION_UNITS for s in _sides(n))


_INDEX = {k: i for i, k in enumerate(_components())}


def canonical_key(key: int | str) -> tuple[int, tuple[str, ...]]:
    """Parse an AU key into its number and the halves it names.

    ``12``, ``"12"``, ``"AU12"`` -> (12, ("L", "R")); ``"AU12L"`` or ``"L12"`` ->
    (12, ("L",)); a midline AU gives (26, ("",)).

    Raises
    ------
    ValueError
        An unknown number, a malformed key, or a side on a midline AU.

    Examples
    --------
    >>> canonical_key("L12"), canonical_key(26)
    ((12, ('L',)), (26, ('',)))

    Taught in: chapters/08_facial_animation.ipynb
    """
    return _canonical_key(key, "key")


def _canonical_key(key, param: str) -> tuple[int, tuple[str, ...]]:
    """:func:`canonical_key`, with messages that name the public parameter ``param``."""
    if isinstance(key, (int, np.integer)) and not isinstance(key, bool):
        number, side = int(key), None
    elif isinstance(key, str) and (match := _KEY.match(key.strip().upper())) and not match[4]:
        if match[1] and match[3]:
            raise ValueError(f"`{param}`: AU key {key!r} names a side twice")
        number, side = int(match[2]), match[1] or match[3]
    else:
        raise ValueError(
            f"`{param}`: an AU key must be a number or a string like 'AU12', "
            f"'AU12L', 'L12'; got {key!r}"
        )
    if number not in ACTION_UNITS:
        raise ValueError(
            f"`{param}` names an unknown action unit {number}; this face has AUs "
            f"{', '.join(map(str, ACTION_UNITS))}"
        )
    if side and not ACTION_UNITS[number].sided:
        raise ValueError(
            f"`{param}`: AU{number} ({ACTION_UNITS[number].name}) is a midline "
            f"action with no left/right halves; got {key!r}"
        )
    return number, (side,) if side else _sides(number)


@lru_cache(maxsize=512)
def _cached_key(key):
    return _canonical_key(key, "key")


def _parsed_key(key, param: str):
    # cache only exact str / int keys: True == 1 and 12.0 == 12 must not hit the cache
    if type(key) in (str, int):
        try:
            return _cached_key(key)
        except ValueError:
            pass  # not cached; raised again below with the caller's parameter name
    return _canonical_key(key, param)


def _intensity(name: str, value, low: float, high: float) -> float:
    """One real number in [low, high], refusing arrays, complex numbers, NaN and bools."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"`{name}` must be a number in [{low:g}, {high:g}]; got {value!r}")
    arr = as_finite_array(name, value)
    if arr.ndim:
        raise ValueError(
            f"`{name}` must be one number in [{low:g}, {high:g}]; got shape {arr.shape}"
        )
    return float(check_in_range(name, arr, low, high))


def component_weights(intensities: Mapping, name: str = "au_intensities") -> dict[str, float]:
    """Sum a user AU map into per-half intensities, validating keys and the [0, 1] range."""
    if not isinstance(intensities, Mapping):
        raise ValueError(
            f"`{name}` must be a mapping of AU keys to intensities; got "
            f"{type(intensities).__name__}"
        )
    out: dict[str, float] = {}
    for key, value in intensities.items():
        number, sides = _parsed_key(key, name)
        if isinstance(value, (int, float)) and not isinstance(value, bool) and 0.0 <= value <= 1.0:
            a = float(value)  # the common case, without building an array
        else:
            a = _intensity(f"{name}[{key!r}]", value, 0.0, 1.0)
        for s in sides:
            out[f"AU{number}{s}"] = out.get(f"AU{number}{s}", 0.0) + a
    for comp, a in out.items():
        if a > 1.0 + 1e-12:
            raise ValueError(
                f"`{name}` gives {comp} a total intensity of {a:g} (keys for both "
                f"halves and one half add up); it must lie in [0, 1]"
            )
    return out


def parse_facs(code: str) -> dict[str, float]:
    """Read a FACS code such as ``"1+2+5B+26"`` or ``"R12A+R14A"`` into an AU map.

    A letter A-E sets the intensity (:data:`INTENSITY_LETTERS`); no letter means full
    intensity 1.0. ``L``/``R`` before the number pick the subject's left or right half.

    Examples
    --------
    >>> parse_facs("1+2+5B+26")
    {'AU1': 1.0, 'AU2': 1.0, 'AU5': 0.4, 'AU26': 1.0}
    >>> parse_facs("R12A+R14A")
    {'AU12R': 0.2, 'AU14R': 0.2}

    Taught in: chapters/08_facial_animation.ipynb
    """
    if not isinstance(code, str):
        raise ValueError(f"`code` must be a string like '6+12'; got {code!r}")
    out: dict[str, float] = {}
    for part in filter(None, (p.strip().upper() for p in code.split("+"))):
        match = _KEY.match(part)
        if not match:
            raise ValueError(
                f"cannot read {part!r} in FACS code {code!r}; expected items "
                f"like '12', '5B', 'L12', 'R14A'"
            )
        side = match[1] or match[3] or ""
        number, _ = _canonical_key(f"AU{match[2]}{side}", "code")
        out[f"AU{number}{side}"] = INTENSITY_LETTERS[match[4]] if match[4] else 1.0
    return out


#: Prototype codes of the basic emotions. Happiness to disgust are the EMFACS prototypes
#: (Friesen & Ekman 1983, EMFACS-7, an unpublished manual) in the form most secondary
#: sources tabulate them; contempt is the unilateral R12A+R14A. Variants exist: some
#: tabulations drop AU7 from fear (1+2+4+5+20+26) or part the lips with AU25 instead of
#: dropping the jaw; the FACS Investigator's Guide (Ekman, Friesen & Hager 2002) lists
#: several prototypes and variants per emotion; Du, Tao & Martinez (2014, PNAS 111, E1454)
#: measured, for example, happiness as 12+25, fear as 1+4+20+25 and anger as 4+7+24.
EMOTION_CODES = MappingProxyType(
    {
        "neutral": "",
        "happiness": "6+12",
        "sadness": "1+4+15",
        "surprise": "1+2+5B+26",
        "fear": "1+2+4+5+7+20+26",
        "anger": "4+5+7+23",
        "disgust": "9+15+16",
        "contempt": "R12A+R14A",
    }
)

#: Emotions as AU intensity maps (from :data:`EMOTION_CODES` via :func:`parse_facs`).
EMOTIONS = MappingProxyType(
    {name: MappingProxyType(parse_facs(code)) for name, code in EMOTION_CODES.items()}
)


def mix_emotions(weights: Mapping[str, float]) -> dict[str, float]:
    """Blend emotion key poses: the weighted sum of their AU maps, saturating at 1.

    .. math::

        a_k = \\min\\Big(1, \\sum_e w_e\\, a_{e,k}\\Big)

    "Slightly sad" is ``{"sadness": 0.3}``; "angrily surprised" ``{"surprise": 1,
    "anger": 0.5}``. The sum is linear as long as no AU passes 1; beyond, it saturates
    (an AU shared by two emotions cannot contract more than fully). Returned per half.

    Raises
    ------
    ValueError
        An unknown emotion name, or a weight outside [0, 1].

    Examples
    --------
    >>> mix_emotions({"sadness": 0.5})["AU15L"]
    0.5

    Taught in: chapters/08_facial_animation.ipynb
    """
    return _mix_emotions(weights, "weights")


def _mix_emotions(weights, param: str) -> dict[str, float]:
    if not isinstance(weights, Mapping):
        raise ValueError(f"`{param}` must map emotion names to weights; got {weights!r}")
    out: dict[str, float] = {}
    for name, wgt in weights.items():
        if not isinstance(name, str) or name not in EMOTIONS:
            raise ValueError(
                f"`{param}` names an unknown emotion {name!r}; expected one of "
                f"{', '.join(EMOTIONS)}"
            )
        wgt = _intensity(f"{param}[{name!r}]", wgt, 0.0, 1.0)
        for comp, a in component_weights(EMOTIONS[name]).items():
            out[comp] = min(1.0, out.get(comp, 0.0) + wgt * a)
    return out


_GENERIC_FIELDS: "weakref.WeakKeyDictionary[Generic, dict]" = weakref.WeakKeyDictionary()
_FACE_BASIS: "weakref.WeakKeyDictionary[Face, tuple]" = weakref.WeakKeyDictionary()


def _basis(face: Face) -> tuple[tuple[str, ...], np.ndarray]:
    """Per-half fields of a face stacked as (K, V, 3), computed once and cached."""
    _check_face(face)
    cached = _FACE_BASIS.get(face)
    if cached is None:
        generic = _GENERIC_FIELDS.get(face.generic)
        if generic is None:
            generic = _GENERIC_FIELDS[face.generic] = generic_fields(face.generic)
        keys = _components()
        ref = face.reference
        warped = [sc.conform_warp(ref + generic[k], face.params) - face.vertices for k in keys]
        stack = np.stack(warped)
        stack.flags.writeable = False
        cached = _FACE_BASIS[face] = (keys, stack)
    return cached


# -- public blending -------------------------------------------------------------------
def action_unit_displacements(face: Face, sided: bool = False) -> dict[str, np.ndarray]:
    """The displacement field of every action unit on ``face`` at full intensity.

    Parameters
    ----------
    face : Face
    sided : bool
        False: one field per AU (``"AU12"`` = left + right halves), the natural morph
        targets. True: the halves separately (``"AU12L"``, ``"AU12R"``) and the midline
        AUs once (``"AU26"``).

    Returns
    -------
    dict of str to ndarray, shape (V, 3)
        Fresh arrays; zero outside the AU's regions; fields sum linearly.

    Examples
    --------
    >>> from sandbox.face import generic_face
    >>> d = action_unit_displacements(generic_face())
    >>> d["AU12"].shape == generic_face().vertices.shape
    True

    Taught in: chapters/08_facial_animation.ipynb
    """
    keys, stack = _basis(face)
    if not isinstance(sided, (bool, np.bool_)):
        raise ValueError(f"`sided` must be True or False; got {sided!r}")
    fields = dict(zip(keys, stack, strict=True))
    if sided:
        return {k: v.copy() for k, v in fields.items()}
    return {
        f"AU{number}": np.sum([fields[f"AU{number}{s}"] for s in _sides(number)], axis=0)
        for number in ACTION_UNITS
    }


def action_unit_basis(face: Face, keys=None) -> tuple[tuple[str, ...], np.ndarray]:
    """Fields stacked for export as morph targets: (keys, array (K, V, 3)).

    ``keys`` lists AU keys (default: every AU, both halves together); a key naming both
    halves gives their sum, so ``("AU1", "AU12L", "AU12R")`` is three targets. A target
    may be named once (so at most one per AU and half: the stack stays small).

    Raises
    ------
    ValueError
        Not a Face, ``keys`` not a sequence of AU keys, an unknown or malformed key, or a
        target named twice.

    Taught in: chapters/08_facial_animation.ipynb
    """
    fields = dict(zip(*_basis(face), strict=True))
    if keys is None:
        keys = tuple(f"AU{n}" for n in ACTION_UNITS)
    elif isinstance(keys, (str, bytes, int, np.integer)) or not isinstance(keys, Iterable):
        raise ValueError(
            f"`keys` must be a sequence of AU keys such as ('AU1', 'AU12L'); got {keys!r}"
        )
    names: list[str] = []
    out: list[np.ndarray] = []
    for i, key in enumerate(keys):
        number, sides = _canonical_key(key, f"keys[{i}]")
        target = f"AU{number}{sides[0] if len(sides) == 1 else ''}"
        if target in names:
            raise ValueError(
                f"`keys` must name each target once; got {target} twice "
                f"(at index {names.index(target)} and {i})"
            )
        names.append(target)
        out.append(np.sum([fields[f"AU{number}{s}"] for s in sides], axis=0))
    return tuple(names), np.stack(out) if out else np.zeros((0,) + face.vertices.shape)


def blend(face: Face, au_intensities: Mapping) -> np.ndarray:
    """Vertex positions of an expression: neutral plus the weighted AU displacement fields.

    .. math::

        \\mathbf{p}(a) = \\mathbf{p}_0 + \\sum_k a_k \\mathbf{D}_k

    Parameters
    ----------
    face : Face
    au_intensities : mapping of AU key to float in [0, 1]
        For example ``{6: 1.0, 12: 1.0}`` or ``{"AU12L": 0.5}``; see the module notes
        for keys. An empty mapping gives the neutral face.

    Returns
    -------
    ndarray, shape (V, 3)

    Raises
    ------
    ValueError
        An unknown AU or malformed key, an intensity outside [0, 1] (refused rather than
        clipped so that the blend stays exactly linear), or halves summing past 1.

    Examples
    --------
    >>> from sandbox.face import generic_face
    >>> face = generic_face()
    >>> bool(np.array_equal(blend(face, {}), face.vertices))
    True
    >>> smile = blend(face, {6: 1.0, 12: 1.0})
    >>> corner = face.landmarks["lip_corner_left"]
    >>> bool(smile[corner, 1] > face.vertices[corner, 1])
    True

    Taught in: chapters/08_facial_animation.ipynb
    """
    keys, stack = _basis(face)
    weights = component_weights(au_intensities)
    w = np.zeros(len(keys))
    for k, a in weights.items():
        w[_INDEX[k]] = a
    if not w.any():
        return face.vertices.copy()
    flat = stack.reshape(len(keys), -1)  # (K, 3V): one matrix-vector product, no copies
    return face.vertices + (w @ flat).reshape(face.vertices.shape)


# -- expressive parameters -------------------------------------------------------------
GAZE_LIMITS = (0.6, 0.45)  # |yaw|, |pitch| in radians an eye can turn in its socket


class Pose(NamedTuple):
    """A posed head: everything a viewer needs, in the head's parent frame.

    ``vertices`` (V, 3) head mesh; ``eye_vertices`` (2, Ve, 3) both eyeballs placed and
    turned; ``eye_centers`` (2, 3); ``eye_quats`` (2, 4) world orientation of each eye
    (scalar-first); ``head_quat`` (4,) the head rotation about ``anchors["neck_pivot"]``;
    ``action_units`` the per-half intensities used.
    """

    vertices: np.ndarray
    eye_vertices: np.ndarray
    eye_centers: np.ndarray
    eye_quats: np.ndarray
    head_quat: np.ndarray
    action_units: dict


FEATURE_RADIUS = 0.15  # reach of a feature-point move on the generic face (scene units)


def feature_weights(face: Face, landmark: str, radius: float = FEATURE_RADIUS) -> np.ndarray:
    """How much each vertex follows a moved feature point: a compact bump, 1 at the point.

    .. math::

        w_i = \\big(1 - |\\mathbf{r}_i - \\mathbf{r}_0|^2 / \\rho^2\\big)_+^2

    in reference coordinates (so the same skin follows on every individual), with
    :math:`\\rho` = ``radius``; skin vertices only (and the inner lip).

    Raises
    ------
    ValueError
        Not a Face, an unknown landmark or a non-positive radius (a tiny one moves only
        the landmark itself).

    Examples
    --------
    >>> from sandbox.face import generic_face
    >>> face = generic_face()
    >>> w = feature_weights(face, "nose_tip")
    >>> float(w[face.landmarks["nose_tip"]]), float(w[face.landmarks["chin"]])
    (1.0, 0.0)

    Taught in: chapters/08_facial_animation.ipynb
    """
    _check_face(face)
    return _feature_weights(face, landmark, radius, "landmark")


def _feature_weights(face: Face, landmark, radius, param: str) -> np.ndarray:
    if not isinstance(landmark, str) or landmark not in face.landmarks:
        raise ValueError(
            f"`{param}` names an unknown landmark {landmark!r}; expected one of "
            f"{', '.join(sorted(face.landmarks))}"
        )
    rho = check_positive("radius", radius)
    ref = face.reference
    w = sc.bump(ref, ref[face.landmarks[landmark]], rho)
    g = face.generic
    inner = (g.kind == sc.MOUTH) & (g.ring == 1)
    w = np.where(g.kind == sc.SURFACE, w, 0.0)
    w[inner] = w[g.rim[inner]]
    return w


def _check_move(face: Face, name: str, move) -> np.ndarray:
    v = as_finite_array(f"feature_moves[{name!r}]", move, ndim=1, last_axis=3)
    limit = 0.5 * FEATURE_RADIUS * face.params["scale"]
    length = float(np.hypot.reduce(v))  # no squares: a huge move cannot overflow
    if length > limit * (1 + 1e-9):
        raise ValueError(
            f"`feature_moves[{name!r}]` must be at most {limit:g} long (half the "
            f"reach of the move; further and the skin folds); got {length:g}"
        )
    return v


def _pair(name, value, low, high):
    arr = as_finite_array(name, value, ndim=(0, 1))
    arr = np.broadcast_to(arr, (2,)) if arr.ndim == 0 else arr
    if arr.shape != (2,):
        raise ValueError(
            f"`{name}` must be a number or a (left, right) pair; got shape {arr.shape}"
        )
    return check_in_range(name, arr, low, high)


def pose(
    face: Face,
    action_units: Mapping | None = None,
    *,
    emotions: Mapping[str, float] | None = None,
    eye_opening: npt.ArrayLike = 0.0,
    gaze: npt.ArrayLike = (0.0, 0.0),
    head_rotation: npt.ArrayLike | None = None,
    feature_moves: Mapping[str, npt.ArrayLike] | None = None,
) -> Pose:
    """Pose a face with expressive parameters (§17.4.1): AUs, emotions, eyes and head.

    The AU map is the sum of ``action_units``, the :func:`mix_emotions` of ``emotions``
    and the eye opening (``+e`` adds AU5 at ``e``, ``-e`` adds AU43 at ``e``), saturated at
    1 per half; it is then blended with :func:`blend`. The eyes turn by ``gaze`` about
    their centres, then head and eyes turn together by ``head_rotation`` about the neck
    pivot. Each of these parameters can be keyframed like any other.

    Parameters
    ----------
    face : Face
    action_units : mapping of AU key to float in [0, 1], optional
    emotions : mapping of emotion name to weight in [0, 1], optional
    eye_opening : float or (left, right), in [-1, 1]
        0 the face's rest opening, 1 wide open (AU5), -1 closed (AU43).
    gaze : (yaw, pitch) radians
        Yaw turns the eyes towards the subject's left (+x), pitch up; |yaw| <= 0.6,
        |pitch| <= 0.45 (further and the iris would leave the eye opening).
    head_rotation : array-like, shape (4,), optional
        Unit quaternion [s, x, y, z] of the head in its parent frame.
    feature_moves : mapping of landmark name to array-like, shape (3,), optional
        Move feature points from their static position (scene units, head frame); the
        skin around follows with :func:`feature_weights`. Added after the AUs.

    Returns
    -------
    Pose

    Raises
    ------
    ValueError
        Not a Face; bad AU keys or intensities (complex, arrays, outside [0, 1]); unknown
        emotions; an eye opening outside [-1, 1]; a gaze beyond its limits; a zero
        quaternion (huge and tiny ones are normalised exactly); ``feature_moves`` not a
        mapping, an unknown landmark or a feature move longer than half its radius (the
        skin would fold).

    Examples
    --------
    >>> from sandbox.face import generic_face
    >>> from sandbox.rotations import quat_from_axis_angle
    >>> face = generic_face()
    >>> turned = pose(face, emotions={"happiness": 0.5},
    ...               head_rotation=quat_from_axis_angle([0, 1, 0], 0.3))
    >>> turned.vertices.shape == face.vertices.shape
    True

    Taught in: chapters/08_facial_animation.ipynb
    """
    _check_face(face)
    weights = _pose_weights(action_units, emotions, eye_opening)
    yaw, pitch = as_finite_array("gaze", gaze, ndim=1, last_axis=2)
    if abs(yaw) > GAZE_LIMITS[0] or abs(pitch) > GAZE_LIMITS[1]:
        raise ValueError(
            f"`gaze` must have |yaw| <= {GAZE_LIMITS[0]} and |pitch| <= "
            f"{GAZE_LIMITS[1]} radians; got ({yaw:g}, {pitch:g})"
        )
    moves = _feature_moves(face, feature_moves)
    q_head = quat_identity() if head_rotation is None else _head_quat(head_rotation)
    vertices = blend(face, weights)
    for w, move in moves:
        vertices += w[:, None] * move
    q_eye = quat_from_euler([yaw, -pitch, 0.0], "YXZ")  # +pitch looks up: about -x
    centers = np.array(face.eye_centers)
    if head_rotation is not None:  # about the neck pivot (skipped when absent: exact)
        pivot = face.anchors["neck_pivot"]
        R = matrix_from_quat(q_head)
        vertices = (vertices - pivot) @ R.T + pivot
        centers = (centers - pivot) @ R.T + pivot
    q_world = quat_multiply(q_head, q_eye)
    local = face.eye.vertices @ matrix_from_quat(q_world).T
    eyes = np.stack([local + c for c in centers])
    return Pose(vertices, eyes, centers, np.stack([q_world, q_world]), q_head, weights)


def _check_face(face: object) -> None:
    if not isinstance(face, Face):
        raise ValueError(
            f"`face` must be a Face (from sandbox.face.generic_face); got {type(face).__name__}"
        )


def _pose_weights(
    action_units: Mapping | None, emotions: Mapping | None, eye_opening: npt.ArrayLike
) -> dict[str, float]:
    """The per-half AU map of :func:`pose`: AUs, emotions and eye opening, saturated at 1."""
    weights = component_weights({} if action_units is None else action_units, "action_units")
    for comp, a in _mix_emotions({} if emotions is None else emotions, "emotions").items():
        weights[comp] = min(1.0, weights.get(comp, 0.0) + a)
    opening = _pair("eye_opening", eye_opening, -1.0, 1.0)
    for value, side in zip(opening, "LR", strict=True):
        comp = f"AU5{side}" if value > 0 else f"AU43{side}"
        if value != 0:
            weights[comp] = min(1.0, weights.get(comp, 0.0) + abs(float(value)))
    return weights


def _feature_moves(face: Face, feature_moves: Mapping | None) -> list:
    """(weights (V,), move (3,)) of each checked feature-point move of :func:`pose`."""
    if feature_moves is not None and not isinstance(feature_moves, Mapping):
        raise ValueError(
            f"`feature_moves` must map landmark names to moves (3,); got {feature_moves!r}"
        )
    return [
        (
            _feature_weights(face, name, FEATURE_RADIUS, "feature_moves"),
            _check_move(face, name, move),
        )
        for name, move in (feature_moves or {}).items()
    ]


def _head_quat(head_rotation: npt.ArrayLike) -> np.ndarray:
    """The unit head quaternion, scaled by its largest entry first so that |q|^2 can neither
    overflow nor vanish (an entry below the smallest normal float leaves no direction)."""
    q = as_finite_array("head_rotation", head_rotation, ndim=1, last_axis=4)
    big = float(np.abs(q).max())
    q = q / big if big >= np.finfo(float).tiny else np.zeros(4)
    return check_quat("head_rotation", q, normalize=True)


def head_transform(
    face: Face, yaw: float, pitch: float = 0.0, roll: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and translation of a head turned about its neck pivot by yaw, pitch and roll.

    The angles are intrinsic Y-X-Z Euler angles (:func:`sandbox.rotations.quat_from_euler`
    with order ``"YXZ"``): turn about +y, then about the turned x, then the twice-turned z,

    .. math::

        q = q_y(\\text{yaw})\\, q_x(\\text{pitch})\\, q_z(\\text{roll}), \\qquad
        \\mathbf{t} = \\mathbf{c} - R(q)\\,\\mathbf{c},

    with :math:`\\mathbf{c}` the neck pivot (``face.anchors["neck_pivot"]``), so a point
    :math:`\\mathbf{p}` of the head lands at :math:`R\\mathbf{p} + \\mathbf{t} =
    R(\\mathbf{p} - \\mathbf{c}) + \\mathbf{c}`: the same motion as :func:`pose` with
    ``head_rotation=q``. A view gives ``q`` and ``t`` to the group holding the head.

    Parameters
    ----------
    face : Face
        Its neck pivot is the centre of the turn.
    yaw : float
        Radians about +y: positive turns the face towards the subject's left (+x).
    pitch : float, optional
        Radians about the turned +x: positive nods the face down.
    roll : float, optional
        Radians about the twice-turned +z (the line of sight): positive tilts the head
        towards the subject's right shoulder (-x).

    Returns
    -------
    q : ndarray, shape (4,)
        Unit quaternion [s, x, y, z] of the head (active rotation of column vectors).
    t : ndarray, shape (3,)
        Translation of the head group, scene units.

    Raises
    ------
    ValueError
        Not a Face, or an angle that is not a finite real number.

    Examples
    --------
    >>> from sandbox.face import generic_face
    >>> face = generic_face()
    >>> q, t = head_transform(face, np.pi / 2)
    >>> np.round(q, 6) + 0.0
    array([0.707107, 0.      , 0.707107, 0.      ])
    >>> pivot = face.anchors["neck_pivot"]
    >>> bool(np.allclose(matrix_from_quat(q) @ pivot + t, pivot))
    True

    Taught in: chapters/08_facial_animation.ipynb
    """
    _check_face(face)
    angles = [
        float(as_finite_array(name, value, ndim=0))
        for name, value in (("yaw", yaw), ("pitch", pitch), ("roll", roll))
    ]
    q = quat_from_euler(angles, "YXZ")
    pivot = np.asarray(face.anchors["neck_pivot"], dtype=float)
    return q, pivot - matrix_from_quat(q) @ pivot
