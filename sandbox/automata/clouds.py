"""A cellular automaton on 3-D grids of floating-point values that grows clouds.

§17.6 notes that richer automata than Life run on several 3-D grids of real numbers and can
model clouds and other gases. This one keeps two grids on the same voxels, water
**vapour** ``v`` and **cloud** (condensed water) ``c``, both ``>= 0``, and applies three
local rules per step, every voxel at once:

1. *Diffusion*: each grid relaxes toward the mean of its 6 face neighbours,
   :math:`v \\leftarrow v + D_v (\\bar v_6 - v)`, and likewise ``c`` with :math:`D_c`.
2. *Buoyancy*: moist air is lighter than its surroundings, so a fraction :math:`b` of a
   voxel's vapour *in excess of its layer's mean* rises into the voxel above (lumps of
   moist air climb as plumes; an even layer stays put). Air only rises into colder air,
   so the climb stops where the saturation level starts to grow again (the inversion).
3. *Phase change* against a saturation level :math:`s` that falls with height (colder air
   holds less vapour): vapour above saturation condenses, a fraction :math:`k_c` of the
   excess per step; cloud in air below saturation evaporates,
   :math:`\\min(c, k_e (s - v))`.

.. math::

    \\Delta = k_c \\max(v - s, 0) - \\min\\big(c,\\; k_e \\max(s - v, 0)\\big), \\qquad
    v \\leftarrow v - \\Delta, \\quad c \\leftarrow c + \\Delta

An optional ``source`` adds vapour each step (moist ground). Without it the total water
:math:`\\sum (v + c)` is conserved exactly: diffusion and buoyancy only move water between
voxels, the phase change only between the two grids. Moist air rising from the ground
therefore condenses where it meets the cold upper layers: clouds form at altitude and
drift and grow there.

Grids have shape ``(nx, ny, nz)`` with **axis 1 the height** (y up, as everywhere in the
project). x and z wrap around (a torus); the floor and the ceiling are closed (no flux).

References
----------
Nagel & Raschke, "Self-organizing criticality in cloud formation?", *Physica A* 182 (1992);
Dobashi et al., "A simple, efficient method for realistic animation of clouds", SIGGRAPH
2000 (boolean cloud automata); here with real-valued grids.

Taught in: chapters/12_cellular_automata.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_in_range, check_int, check_positive, check_rng

__all__ = [
    "MAX_VOXELS",
    "MAX_VOXEL_UPDATES",
    "STEP_COST",
    "cloud_run",
    "cloud_step",
    "diffuse",
    "random_vapour",
    "saturation_profile",
    "voxel_points",
]

MAX_VOXELS = 4_000_000
"""Largest grid accepted (for example 160^3); raise ``sandbox.automata.clouds.MAX_VOXELS`` on
purpose."""
MAX_VOXEL_UPDATES = 10**8
"""Largest number of voxel updates one :func:`cloud_run` (``steps`` times the voxels) or one
:func:`random_vapour` (``smoothing`` times the voxels) does, a step counting at least
:data:`STEP_COST` voxels, so that a typo cannot hang the lesson. Pass ``max_updates=`` to
:func:`cloud_run`, or raise ``sandbox.automata.clouds.MAX_VOXEL_UPDATES`` on purpose."""
STEP_COST = 4096
"""Voxel updates charged for one step at the least: the fixed cost of the numpy calls."""
_SCALE_ABOVE = 2.0**1000  # amounts larger than this are scaled down (exactly) before a step


def _finite(name: str, values: object, ndim: int | None = None) -> np.ndarray:
    """``as_finite_array`` for amounts: also refuses ragged nested lists and booleans."""
    try:
        raw = np.asarray(values)
    except ValueError:
        raise ValueError(
            f"`{name}` must be a rectangular array of numbers; got rows of different lengths"
        ) from None
    if raw.dtype == bool or raw.dtype.kind in "US":
        raise ValueError(f"`{name}` must hold numbers; got {values!r}")
    return as_finite_array(name, raw, ndim=ndim)


def _check_size(name: str, shape: tuple[int, ...]) -> None:
    if min(shape) < 1:
        raise ValueError(
            f"`{name}` must have at least one voxel along each axis; got shape {shape}"
        )
    size = int(np.prod(shape, dtype=object))
    if size > MAX_VOXELS:
        raise ValueError(
            f"`{name}` has {size:,} voxels, more than MAX_VOXELS = {MAX_VOXELS:,}; set "
            "sandbox.automata.clouds.MAX_VOXELS higher on purpose"
        )


def _check_work(name: str, steps: int, voxels: int, limit: float, hint: str) -> None:
    work = float(steps) * max(voxels, STEP_COST)
    if work > limit:
        raise ValueError(
            f"`{name}` = {steps:,} steps of {voxels:,} voxels are {work:.3g} voxel updates (a step "
            f"counts at least {STEP_COST:,}), more than the limit {limit:.3g}; {hint}"
        )


def _check_grid(name: str, grid: npt.ArrayLike, negative: bool = False) -> np.ndarray:
    arr = _finite(name, grid, ndim=3)
    _check_size(name, arr.shape)
    if not negative and (arr < 0).any():
        where = tuple(int(i) for i in np.argwhere(arr < 0)[0])
        raise ValueError(
            f"`{name}` must be >= 0 (an amount of water); got {arr[where]:g} at index {where}"
        )
    return arr


def _real(name: str, value: object) -> float:
    """A real scalar (not a bool, not complex, not an array), finite."""
    if isinstance(value, (float, np.floating)) and not np.isfinite(value):
        raise ValueError(f"`{name}` must be a finite number; got {value!r}")
    return float(_finite(name, value, ndim=0))


def _fraction(name: str, value: float) -> float:
    return float(check_in_range(name, _real(name, value), 0.0, 1.0))


def _scale_for(*arrays: np.ndarray) -> float:
    """A power of two that brings the largest magnitude below 1, or 1 for ordinary values.

    The rules are linear (diffusion, buoyancy) or homogeneous of degree one (the phase
    change), so a step of scaled amounts, scaled back, is the step itself; a power of two
    scales exactly. Only amounts near the top of the floating-point range need it, where
    sums of six neighbours would overflow.
    """
    largest = max(float(np.max(np.abs(a))) for a in arrays)
    if largest <= _SCALE_ABOVE:
        return 1.0
    return 2.0 ** -(np.frexp(largest)[1])


def diffuse(grid: npt.ArrayLike, rate: float) -> np.ndarray:
    """``grid + rate * (mean of the 6 face neighbours - grid)``; x, z periodic, y closed.

    A closed face counts the voxel itself as its neighbour there, so nothing flows out.

    Parameters
    ----------
    grid : array-like, shape (nx, ny, nz)
        Finite values (any sign), axis 1 the height; at most :data:`MAX_VOXELS`. Not modified.
    rate : float in [0, 1]
        How far each voxel moves toward its neighbours' mean.

    Examples
    --------
    >>> g = np.zeros((3, 1, 1)); g[1] = 6.0   # one row along x; y and z: the voxel itself
    >>> diffuse(g, 0.5).ravel().tolist()          # middle: 6 + 0.5 (24 / 6 - 6)
    [0.5, 5.0, 0.5]
    """
    g = _check_grid("grid", grid, negative=True)
    rate = _fraction("rate", rate)
    scale = _scale_for(g)
    if scale == 1.0:
        return _diffuse(g, rate)
    return _diffuse(g * scale, rate) / scale  # a convex combination: it cannot overflow


def _diffuse(grid: np.ndarray, rate: float) -> np.ndarray:
    if rate == 0.0:
        return grid.copy()
    up = np.concatenate([grid[:, 1:], grid[:, -1:]], axis=1)
    down = np.concatenate([grid[:, :1], grid[:, :-1]], axis=1)
    total = (
        np.roll(grid, 1, 0)
        + np.roll(grid, -1, 0)
        + up
        + down
        + np.roll(grid, 1, 2)
        + np.roll(grid, -1, 2)
    )
    return grid + rate * (total / 6.0 - grid)


def saturation_profile(
    ny: int,
    ground: float = 3.0,
    coldest: float = 0.15,
    inversion: float = 0.75,
    top: float = 1.5,
) -> np.ndarray:
    """Saturation level at each height: falling from ``ground`` to ``coldest`` at the
    ``inversion`` (a fraction of the height), then rising to ``top`` at the ceiling.

    Air cools as it rises, so it holds less vapour higher up; above an *inversion* the air
    is warmer and dry again, which caps the clouds (``inversion=1`` means no cap).

    Returns
    -------
    ndarray, shape (1, ny, 1)
        Ready to broadcast over a grid (nx, ny, nz).

    Examples
    --------
    >>> saturation_profile(5, 1.0, 0.2, inversion=0.5, top=0.6).ravel().round(3).tolist()
    [1.0, 0.6, 0.2, 0.4, 0.6]
    """
    ny = check_int(
        "ny",
        ny,
        low=1,
        high=MAX_VOXELS,
        hint="; a grid has at most MAX_VOXELS voxels (sandbox.automata.clouds.MAX_VOXELS)",
    )
    ground = check_positive("ground", ground, strict=False)
    coldest = check_positive("coldest", coldest, strict=False)
    top = check_positive("top", top, strict=False)
    inversion = _fraction("inversion", inversion)
    y = np.linspace(0.0, 1.0, ny)
    # each branch sees only heights on its side of the inversion, so that the branch
    # np.where does not use cannot overflow either
    below, above = np.minimum(y, inversion), np.maximum(y, inversion)
    low = ground + (coldest - ground) * below / max(inversion, 1e-12)
    high = coldest + (top - coldest) * (above - inversion) / max(1.0 - inversion, 1e-12)
    return np.where(y <= inversion, low, high).reshape(1, ny, 1)


def cloud_step(
    vapour: npt.ArrayLike,
    cloud: npt.ArrayLike,
    saturation: npt.ArrayLike,
    *,
    vapour_diffusion: float = 0.1,
    cloud_diffusion: float = 0.02,
    buoyancy: float = 0.5,
    condensation: float = 0.5,
    evaporation: float = 0.1,
    source: npt.ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One step of the cloud automaton (see the module docstring for the rules).

    Parameters
    ----------
    vapour, cloud : array-like, shape (nx, ny, nz)
        Amounts of water vapour and of condensed cloud water per voxel, >= 0; axis 1 is
        the height. Not modified.
    saturation : array-like, broadcastable to (nx, ny, nz)
        Vapour a voxel holds before it condenses, >= 0 (see :func:`saturation_profile`).
    vapour_diffusion, cloud_diffusion : float in [0, 1]
        Relaxation toward the 6-neighbour mean per step.
    buoyancy : float in [0, 1]
        Fraction of a voxel's vapour above its layer's mean that moves one voxel up per step,
        where the voxel above has a saturation level no higher (colder air).
    condensation, evaporation : float in [0, 1]
        Fractions of the excess (deficit) converted per step.
    source : array-like, broadcastable to (nx, ny, nz), optional
        Vapour added per step (>= 0); without it total water is conserved.

    Returns
    -------
    vapour, cloud : ndarray, shape (nx, ny, nz)
        New grids, >= 0.

    Raises
    ------
    ValueError
        Grids that are not 3-D, not finite, negative, of different shapes or larger than
        :data:`MAX_VOXELS`; a saturation or source that does not broadcast to the grid or is
        negative; a rate outside [0, 1]; amounts so large that the result leaves the
        floating-point range.

    Examples
    --------
    >>> v = np.full((4, 3, 4), 0.5); c = np.zeros((4, 3, 4))
    >>> v2, c2 = cloud_step(v, c, saturation_profile(3, 1.0, 0.2, inversion=1.0), buoyancy=0.0)
    >>> round(float(c2[0, 2, 0]), 6), round(float((v2 + c2).sum()), 6)  # top: (0.5 - 0.2) / 2
    (0.15, 24.0)

    Taught in: chapters/12_cellular_automata.ipynb
    """
    v = _check_grid("vapour", vapour)
    c = _check_grid("cloud", cloud)
    if v.shape != c.shape:
        raise ValueError(
            f"`vapour` and `cloud` must have the same shape; got {v.shape} and {c.shape}"
        )
    s, add = _check_fields(v.shape, saturation, source)
    rates = _check_rates(vapour_diffusion, cloud_diffusion, buoyancy, condensation, evaporation)
    return _step(v, c, s, add, rates)


def _check_fields(
    shape: tuple, saturation: npt.ArrayLike, source: npt.ArrayLike | None
) -> tuple[np.ndarray, np.ndarray | None]:
    """The saturation level and the source, checked and broadcast to the grid."""
    out: list[np.ndarray | None] = []
    for name, value, meaning in (
        ("saturation", saturation, "vapour a voxel holds"),
        ("source", source, "vapour added per step"),
    ):
        if value is None and name == "source":
            out.append(None)
            continue
        arr = _finite(name, value)
        try:
            arr = np.broadcast_to(arr, shape)
        except ValueError:
            raise ValueError(
                f"`{name}` must broadcast to the grid {shape}; got shape {arr.shape}"
            ) from None
        if (arr < 0).any():
            raise ValueError(f"`{name}` must be >= 0 ({meaning}); got minimum {arr.min():g}")
        out.append(arr)
    saturation_arr, source_arr = out
    assert saturation_arr is not None  # only the source may be absent
    return saturation_arr, source_arr


def _check_rates(
    vapour_diffusion: float,
    cloud_diffusion: float,
    buoyancy: float,
    condensation: float,
    evaporation: float,
) -> tuple[float, ...]:
    return (
        _fraction("vapour_diffusion", vapour_diffusion),
        _fraction("cloud_diffusion", cloud_diffusion),
        _fraction("buoyancy", buoyancy),
        _fraction("condensation", condensation),
        _fraction("evaporation", evaporation),
    )


def _step(
    v: np.ndarray, c: np.ndarray, s: np.ndarray, add: np.ndarray | None, rates: tuple[float, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """One step of checked grids; amounts near the float limit are scaled by a power of two."""
    scale = _scale_for(v, c, *(() if add is None else (add,)))  # s never overflows a sum
    if scale != 1.0:
        v, c, s = v * scale, c * scale, s * scale
        add = None if add is None else add * scale
    v, c = _rules(v, c, s, add, *rates)
    if scale != 1.0:
        with np.errstate(over="ignore"):
            v, c = v / scale, c / scale
        if not (np.isfinite(v).all() and np.isfinite(c).all()):
            raise ValueError(
                "the water after this step exceeds the floating-point range (about 1.8e308): "
                "`vapour`, `cloud`, `saturation` and `source` are too large; scale them down"
            )
    return v, c


def _rules(
    v: np.ndarray,
    c: np.ndarray,
    s: np.ndarray,
    add: np.ndarray | None,
    dv: float,
    dc: float,
    b: float,
    kc: float,
    ke: float,
) -> tuple[np.ndarray, np.ndarray]:
    v, c = _diffuse(v, dv), _diffuse(c, dc)
    if b and v.shape[1] > 1:
        layer = v[:, :-1].mean(axis=(0, 2), keepdims=True)
        colder_above = s[:, 1:] <= s[:, :-1]  # rising stops at the inversion
        rising = b * np.maximum(v[:, :-1] - layer, 0.0) * colder_above
        v[:, :-1] -= rising
        v[:, 1:] += rising
    excess = v - s
    delta = kc * np.maximum(excess, 0.0) - np.minimum(c, ke * np.maximum(-excess, 0.0))
    v = np.maximum(v - delta, 0.0)  # guards -0.0 and rounding below zero
    c = np.maximum(c + delta, 0.0)
    if add is not None:
        v = v + add
    return v, c


def cloud_run(
    vapour: npt.ArrayLike,
    cloud: npt.ArrayLike,
    saturation: npt.ArrayLike,
    steps: int,
    every: int = 1,
    *,
    max_updates: float | None = None,
    source: npt.ArrayLike | None = None,
    **rates: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Run :func:`cloud_step` ``steps`` times; keep the cloud grid every ``every`` steps.

    Parameters
    ----------
    vapour, cloud, saturation, source
        As for :func:`cloud_step`.
    steps : int
        Number of steps, >= 0.
    every : int, optional
        Keep the cloud grid every ``every`` steps, >= 1.
    max_updates : float, optional
        Largest ``steps * voxels`` allowed, a step counting at least :data:`STEP_COST`
        (default :data:`MAX_VOXEL_UPDATES`); a finite number.
    **rates
        The rates of :func:`cloud_step` (``buoyancy=``, ...).

    Returns
    -------
    frames : ndarray, shape (steps // every + 1, nx, ny, nz)
        Cloud density at steps 0, every, 2 every, ...
    vapour : ndarray, shape (nx, ny, nz)
        The vapour grid after the last step.

    Raises
    ------
    ValueError
        As for :func:`cloud_step` (checked before the first step, even for ``steps=0``);
        more work than ``max_updates``; more than ``4 * MAX_VOXELS`` values kept.
    """
    steps = check_int("steps", steps, low=0)
    every = check_int("every", every, low=1)
    v, c = _check_grid("vapour", vapour), _check_grid("cloud", cloud)
    if v.shape != c.shape:
        raise ValueError(
            f"`vapour` and `cloud` must have the same shape; got {v.shape} and {c.shape}"
        )
    s, add = _check_fields(v.shape, saturation, source)
    unknown = set(rates) - {
        "vapour_diffusion",
        "cloud_diffusion",
        "buoyancy",
        "condensation",
        "evaporation",
    }
    if unknown:
        raise ValueError(
            f"unknown rate(s) {', '.join(sorted(unknown))}; cloud_step takes vapour_diffusion, "
            "cloud_diffusion, buoyancy, condensation and evaporation"
        )
    defaults = {k: v for k, v in (cloud_step.__kwdefaults__ or {}).items() if k != "source"}
    checked = _check_rates(**{**defaults, **rates})
    limit = (
        MAX_VOXEL_UPDATES
        if max_updates is None
        else check_positive("max_updates", max_updates, strict=False)
    )
    _check_work(
        "steps",
        steps,
        c.size,
        limit,
        f"pass max_updates={float(steps) * max(c.size, STEP_COST):.3g} to run it anyway",
    )
    kept = steps // every + 1
    if kept * c.size > 4 * MAX_VOXELS:
        raise ValueError(
            f"keeping {kept} frames of {c.size:,} voxels is more than {4 * MAX_VOXELS:,} "
            "values; keep fewer (a larger `every`)"
        )
    frames = np.empty((kept,) + c.shape)
    frames[0] = c
    for i in range(1, steps + 1):
        v, c = _step(v, c, s, add, checked)
        if i % every == 0:
            frames[i // every] = c
    return frames, v


def random_vapour(
    shape: tuple[int, int, int],
    rng: np.random.Generator,
    mean: float = 0.6,
    smoothing: int = 6,
) -> np.ndarray:
    """Lumpy vapour: uniform noise smoothed by ``smoothing`` diffusion steps, scaled to ``mean``.

    The moist lumps sit near the ground: the amount falls off with height as ``1 - y / ny``.

    Parameters
    ----------
    shape : (int, int, int)
        Grid size (nx, ny, nz), at most :data:`MAX_VOXELS` voxels (checked before allocating).
    rng : numpy.random.Generator or int
        The random generator, or a seed (a non-negative integer).
    mean : float, optional
        Mean amount of vapour, >= 0.
    smoothing : int, optional
        Diffusion steps, >= 0; ``smoothing`` times the voxels is limited to
        :data:`MAX_VOXEL_UPDATES`.

    Examples
    --------
    >>> v = random_vapour((8, 4, 8), rng=0, mean=0.5)
    >>> v.shape, round(float(v.mean()), 12), bool(v.min() >= 0)
    ((8, 4, 8), 0.5, True)
    """
    rng = check_rng("rng", rng)
    if (
        isinstance(shape, (str, bytes))
        or not isinstance(shape, (tuple, list, np.ndarray))
        or len(shape) != 3
    ):
        raise ValueError(f"`shape` must be (nx, ny, nz), three integers; got {shape!r}")
    nx, ny, nz = (check_int(f"shape[{i}]", s, low=1) for i, s in enumerate(shape))
    shape = (nx, ny, nz)
    _check_size("shape", shape)
    mean = check_positive("mean", mean, strict=False)
    smoothing = check_int("smoothing", smoothing, low=0)
    voxels = shape[0] * shape[1] * shape[2]
    _check_work(
        "smoothing",
        smoothing,
        voxels,
        MAX_VOXEL_UPDATES,
        "smooth less, or set sandbox.automata.clouds.MAX_VOXEL_UPDATES higher on purpose",
    )
    noise = rng.random(shape)
    for _ in range(smoothing):
        noise = _diffuse(noise, 1.0)
    spread = float(np.ptp(noise))
    noise = (
        (noise - noise.min()) / spread if spread > 0 else np.ones(shape)
    )  # a one-voxel grid is even
    height = 1.0 - np.arange(shape[1]) / shape[1]
    field = noise**2 * height.reshape(1, -1, 1)
    with np.errstate(over="ignore", invalid="ignore"):
        out = field * (mean / float(field.mean()))
    if not np.isfinite(out).all():
        raise ValueError(
            f"`mean` = {mean:g} makes the densest voxels exceed the floating-point range; "
            "choose a smaller mean"
        )
    return out


def voxel_points(
    grid: npt.ArrayLike,
    threshold: float = 0.05,
    spacing: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Centres and values of the voxels above ``threshold``, for drawing as a point cloud.

    Positions are in scene units, y up: ``x = (i - (nx - 1) / 2) spacing``,
    ``y = (j + 0.5) spacing`` (the floor at y = 0), ``z = (k - (nz - 1) / 2) spacing``.

    Returns
    -------
    p : ndarray, shape (n, 3)
    values : ndarray, shape (n,)

    Examples
    --------
    >>> g = np.zeros((3, 2, 3)); g[1, 1, 2] = 0.8
    >>> p, values = voxel_points(g, 0.5)
    >>> p.tolist(), values.tolist()
    ([[0.0, 1.5, 1.0]], [0.8])
    """
    g = _check_grid("grid", grid, negative=True)
    threshold = _real("threshold", threshold)
    spacing = check_positive("spacing", spacing)
    keep = g > threshold
    index = np.argwhere(keep)
    nx, _, nz = g.shape
    with np.errstate(over="ignore"):
        p = (index + np.array([-(nx - 1) / 2, 0.5, -(nz - 1) / 2])) * spacing
    if not np.isfinite(p).all():
        raise ValueError(
            f"`spacing` = {spacing:g} puts voxel centres beyond the floating-point range; "
            "choose a smaller spacing"
        )
    return p, g[keep]
