"""Lip sync: phonemes mapped to viseme key poses and interpolated with keyframe tracks.

A *viseme* is the visible mouth shape shared by several phonemes (p, b and m all close
the lips). Here the set is the ten mouth shapes of Preston Blair's phoneme chart, the
classic reference of hand-drawn and 3D cartoon lip sync: AI, E, O, U, WQ, L, MBP, FV,
"etc" (the remaining consonants) and rest. Each is a key pose written as FACS action
units (:mod:`sandbox.face.facs`), so a spoken line becomes a weighted blend of AUs, like any
other expression (§17.4.1 treats lip sync as the same key-pose blending, one pose per
phoneme class).

Phonemes are ARPAbet symbols as in the CMU Pronouncing Dictionary (``"AA"``, ``"B"``,
``"CH"`` ...; stress digits such as ``"AH0"`` are ignored; ``"sil"``, ``"sp"`` and
``"pau"`` mean silence). The mapping is this sandbox's reading of Blair's chart; MPEG-4
Face and Body Animation (ISO/IEC 14496-2, its facial animation parameters) defines 14
visemes plus neutral, and real systems also blend neighbouring phonemes
(coarticulation, Cohen & Massaro 1993), which a smooth track only approximates.

References: P. Blair, *Cartoon Animation*, Walter Foster, 1994 (phoneme chart);
CMU Pronouncing Dictionary, http://www.speech.cs.cmu.edu/cgi-bin/cmudict.

Taught in: chapters/08_facial_animation.ipynb
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Sequence
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_positive
from ..keyframing.track import Track
from .facs import component_weights

__all__ = [
    "COMPONENTS",
    "LipSync",
    "MAX_PHONEMES",
    "MAX_TIME",
    "MIN_DURATION",
    "PHONEMES",
    "VISEMES",
    "VISEME_NAMES",
    "Viseme",
    "lip_sync_action_units",
    "lip_sync_track",
    "phoneme_to_viseme",
    "viseme_action_units",
]

MAX_PHONEMES = 20_000  # a long speech; raise it with care (keys and memory grow linearly)
MIN_DURATION = 1e-6
"""Shortest phoneme accepted (s): far below any spoken sound (tens of milliseconds), and
long enough that its keys stay distinct and the track's key spacing stays well resolved."""
MAX_TIME = 1e6
"""Largest phoneme time accepted (s), about eleven days: a microsecond is still resolved
there in double precision, and the track's squared key spacings stay finite."""


class Viseme(NamedTuple):
    """A mouth key pose: name, the ARPAbet phonemes that use it, a note, its AU map."""

    name: str
    phonemes: tuple[str, ...]
    description: str
    action_units: MappingProxyType


def _v(name, phonemes, description, aus):
    return name, Viseme(name, tuple(phonemes.split()), description, MappingProxyType(aus))


#: The Preston Blair visemes, in track column order.
VISEMES = MappingProxyType(
    dict(
        [
            _v("rest", "", "lips together, relaxed", {}),
            _v(
                "AI",
                "AA AE AH AY AW IH",
                "wide open: father, cat, but, bite",
                {"AU25": 1.0, "AU26": 0.75},
            ),
            _v(
                "E",
                "EH ER EY IY",
                "open, stretched: bed, bird, bait, beet",
                {"AU25": 1.0, "AU26": 0.3, "AU20": 0.5, "AU10": 0.3},
            ),
            _v(
                "O",
                "AO OW OY",
                "rounded open: bought, boat, boy",
                {"AU25": 1.0, "AU26": 0.55, "AU22": 0.6, "AU18": 0.55},
            ),
            _v(
                "U",
                "UH UW",
                "small rounded: book, boot",
                {"AU25": 0.6, "AU26": 0.2, "AU18": 0.8, "AU22": 0.3},
            ),
            _v("WQ", "W", "tight pucker: way, quick", {"AU18": 1.0, "AU25": 0.3, "AU26": 0.1}),
            _v("L", "L", "open, tongue up: lay", {"AU25": 1.0, "AU26": 0.45}),
            _v("MBP", "M B P", "lips pressed: map, bob, pop", {"AU24": 0.7, "AU23": 0.2}),
            _v(
                "FV",
                "F V",
                "lower lip under the upper teeth: five, very",
                {"AU10": 0.5, "AU25": 0.3, "AU17": 0.4},
            ),
            _v(
                "etc",
                "CH D DH G HH JH K N NG R S SH T TH Y Z ZH",
                "teeth nearly together: the remaining consonants",
                {"AU25": 0.8, "AU26": 0.2, "AU20": 0.3},
            ),
        ]
    )
)
VISEME_NAMES = tuple(VISEMES)

#: ARPAbet phoneme -> viseme name (silence symbols map to "rest").
PHONEMES = MappingProxyType(
    {p: v.name for v in VISEMES.values() for p in v.phonemes}
    | {"SIL": "rest", "SP": "rest", "PAU": "rest"}
)
_STRESS = re.compile(r"^([A-Z]+)[012]?$")


def phoneme_to_viseme(phoneme: str) -> str:
    """Viseme name of an ARPAbet phoneme (case and stress digit ignored).

    Raises
    ------
    ValueError
        A symbol that is not an ARPAbet phoneme or a silence mark.

    Examples
    --------
    >>> phoneme_to_viseme("m"), phoneme_to_viseme("AH0"), phoneme_to_viseme("sil")
    ('MBP', 'AI', 'rest')

    Taught in: chapters/08_facial_animation.ipynb
    """
    match = _STRESS.match(phoneme.strip().upper()) if isinstance(phoneme, str) else None
    if not match or match[1] not in PHONEMES:
        raise ValueError(
            f"unknown phoneme {phoneme!r}; expected an ARPAbet symbol "
            f"({', '.join(sorted(p for p in PHONEMES if len(p) <= 2))}) or sil/sp/pau"
        )
    return PHONEMES[match[1]]


def viseme_action_units(weights: npt.ArrayLike) -> np.ndarray:
    """AU intensities of viseme weights: ``weights @ M`` with M (n_visemes, n_components).

    Parameters
    ----------
    weights : array-like, shape (..., len(VISEME_NAMES))

    Returns
    -------
    ndarray, shape (..., len(COMPONENTS))
        Columns ordered as :data:`COMPONENTS` (per-half AU keys such as ``"AU25"``,
        ``"AU20L"``).
    """
    w = as_finite_array("weights", weights, last_axis=len(VISEME_NAMES))
    return w @ _MATRIX


def _matrix():
    comps = sorted(
        {c for v in VISEMES.values() for c in component_weights(v.action_units)},
        key=lambda k: (int(re.sub(r"\D", "", k)), k),
    )
    m = np.zeros((len(VISEME_NAMES), len(comps)))
    for i, v in enumerate(VISEMES.values()):
        for c, a in component_weights(v.action_units).items():
            m[i, comps.index(c)] = a
    m.flags.writeable = False
    return tuple(comps), m


COMPONENTS, _MATRIX = _matrix()


class LipSync(NamedTuple):
    """A lip-sync clip: a keyframe track of viseme weights and the keys it was built from.

    ``track`` maps time (s) to weights of shape (len(VISEME_NAMES),); ``times`` (n,) and
    ``visemes`` (n,) are the keys (one apex per phoneme, rest keys at the ends and in
    pauses).
    """

    track: Track
    times: np.ndarray
    visemes: tuple[str, ...]

    def weights(self, t: npt.ArrayLike) -> np.ndarray:
        """Viseme weights at time(s) t: shape (len(VISEME_NAMES),) or (m, ...)."""
        return self.track(as_finite_array("t", t))


def _time(i: int, which: str, value) -> float:
    """One phoneme time in seconds: a real, finite number within ±MAX_TIME."""
    real = isinstance(value, (int, float, np.integer, np.floating)) or (
        isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf"
    )
    if isinstance(value, (bool, np.bool_)) or not real:
        raise ValueError(f"`phonemes[{i}]` must have a real {which} time in seconds; got {value!r}")
    t = float(value)
    if not np.isfinite(t) or abs(t) > MAX_TIME:
        raise ValueError(
            f"`phonemes[{i}]` must have a finite {which} time within ±{MAX_TIME:g} s "
            f"(sandbox.face.visemes.MAX_TIME); got {t:g}"
        )
    return t


def _check_phonemes(phonemes) -> list[tuple[str, float, float]]:
    if isinstance(phonemes, (str, bytes)) or not isinstance(phonemes, Sequence):
        raise ValueError(
            f"`phonemes` must be a sequence of (phoneme, start, end) in seconds; got {phonemes!r}"
        )
    if not phonemes:
        raise ValueError("`phonemes` must hold at least one (phoneme, start, end) entry; got none")
    if len(phonemes) > MAX_PHONEMES:
        raise ValueError(
            f"`phonemes` has {len(phonemes)} entries, more than MAX_PHONEMES = "
            f"{MAX_PHONEMES}; split the line or raise sandbox.face.visemes.MAX_PHONEMES"
        )
    out: list[tuple[str, float, float]] = []
    for i, item in enumerate(phonemes):
        if not isinstance(item, Sequence) or isinstance(item, str) or len(item) != 3:
            raise ValueError(f"`phonemes[{i}]` must be (phoneme, start, end); got {item!r}")
        symbol, start, end = item
        start, end = _time(i, "start", start), _time(i, "end", end)
        if end <= start:
            raise ValueError(
                f"`phonemes[{i}]` ({symbol!r}) must end after it starts; got start "
                f"{start:g} s, end {end:g} s"
            )
        if end - start < MIN_DURATION:
            raise ValueError(
                f"`phonemes[{i}]` ({symbol!r}) must last at least {MIN_DURATION:g} s "
                f"(sandbox.face.visemes.MIN_DURATION); got {end - start:g} s"
            )
        if out and start < out[-1][2]:
            prev_symbol, prev_start, prev_end = phonemes[i - 1]
            what = (
                "starts before the one before it (not in time order)"
                if start < prev_start
                else f"overlaps `phonemes[{i - 1}]`"
            )
            raise ValueError(
                f"`phonemes[{i}]` ({symbol!r}, {start:g}-{end:g} s) {what}: "
                f"`phonemes[{i - 1}]` ({prev_symbol!r}) runs {float(prev_start):g}-"
                f"{float(prev_end):g} s"
            )
        out.append((phoneme_to_viseme(symbol), start, end))
    return out


def lip_sync_track(
    phonemes: Sequence[tuple[str, float, float]],
    rest_gap: float = 0.3,
    interpolation: str = "tcb",
    tension: float = 1.0,
) -> LipSync:
    """Keyframe a phoneme track as viseme weights (§17.4.1, lip sync).

    Each phoneme ``(symbol, start, end)`` puts a key at its midpoint where its viseme has
    weight 1 and the others 0; the mouth rests at the first start, at the last end and
    in every pause longer than ``rest_gap``. Between keys a :class:`~sandbox.keyframing.track.Track`
    interpolates. With the default TCB ``tension=1`` every key has zero slope, so each
    segment is a smoothstep between two key poses: the weights never leave [0, 1] and
    always sum to 1 (a convex blend). ``tension=0`` is Catmull-Rom, smoother but
    overshooting (see :func:`lip_sync_action_units`).

    Parameters
    ----------
    phonemes : sequence of (str, float, float)
        ARPAbet symbol, start and end time in seconds; in time order, not overlapping
        (touching is fine), each with end > start.
    rest_gap : float
        Pauses longer than this (s) close the mouth.
    interpolation : {"tcb", "catmull-rom", "linear", "step"}
    tension : float in [-1, 1]
        TCB tension of every key.

    Returns
    -------
    LipSync

    Raises
    ------
    ValueError
        An unknown phoneme, a phoneme ending before it starts or lasting less than
        :data:`MIN_DURATION`, a time beyond :data:`MAX_TIME`, phonemes out of order or
        overlapping, more than :data:`MAX_PHONEMES`, or bad track parameters.

    Examples
    --------
    >>> clip = lip_sync_track([("HH", 0.0, 0.1), ("AY", 0.1, 0.3)])
    >>> clip.visemes
    ('rest', 'etc', 'AI', 'rest')
    >>> w = clip.weights(0.2)
    >>> float(w[VISEME_NAMES.index("AI")])
    1.0

    Taught in: chapters/08_facial_animation.ipynb
    """
    items = _check_phonemes(phonemes)
    rest_gap = check_positive("rest_gap", rest_gap, strict=False)
    keys = [(items[0][1], "rest")]
    for k, (viseme, start, end) in enumerate(items):
        gap = start - items[k - 1][2] if k else 0.0
        if gap > rest_gap and gap >= MIN_DURATION:  # shorter pauses count as touching
            keys += [(items[k - 1][2], "rest"), (start, "rest")]
        keys.append((0.5 * (start + end), viseme))
    keys.append((items[-1][2], "rest"))
    times = np.array([t for t, _ in keys])
    names = tuple(v for _, v in keys)
    values = np.zeros((times.size, len(VISEME_NAMES)))
    values[np.arange(times.size), [VISEME_NAMES.index(v) for v in names]] = 1.0
    track = Track(times, values, interpolation=interpolation, tension=tension, ends="zero")
    return LipSync(track, times, names)


def lip_sync_action_units(clip: LipSync, t: npt.ArrayLike) -> dict[str, np.ndarray]:
    """AU intensities of a lip-sync clip at time(s) t, ready for :func:`sandbox.face.facs.blend`.

    The viseme weights are mixed through their AU maps (:func:`viseme_action_units`).
    Interpolation that overshoots (Catmull-Rom, tension < 1) can push an intensity
    outside [0, 1]; such values are clipped with a warning naming the overshoot.

    Returns
    -------
    dict of str to ndarray
        Per-half AU key (:data:`COMPONENTS`) -> intensities, shape of ``t``.

    Examples
    --------
    >>> clip = lip_sync_track([("M", 0.0, 0.2), ("AA", 0.2, 0.4)])
    >>> round(float(lip_sync_action_units(clip, 0.3)["AU26"]), 3)
    0.75

    Taught in: chapters/08_facial_animation.ipynb
    """
    if not isinstance(clip, LipSync):
        raise ValueError(f"`clip` must be a LipSync from lip_sync_track; got {type(clip).__name__}")
    a = viseme_action_units(clip.weights(t))
    low, high = float(a.min(initial=0.0)), float(a.max(initial=0.0))
    if low < -1e-12 or high > 1 + 1e-12:
        warnings.warn(
            f"the lip-sync interpolation overshoots: AU intensities reach "
            f"{low:.3g}..{high:.3g}; clipped to [0, 1] (tension=1 avoids this)",
            stacklevel=2,
        )
        a = np.clip(a, 0.0, 1.0)
    return {c: a[..., i] for i, c in enumerate(COMPONENTS)}
