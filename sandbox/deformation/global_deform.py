"""Global deformations: taper, twist, bend and non-uniform scale along a chosen axis.

A global deformation moves every point of an object by one function of its position,
p' = f(p, γ), where γ holds parameters a student can key in time (§17.3). Barr (1984)
builds a family of them from a coordinate c along one axis: a taper scales the cross-section
by r(c), a twist turns it by an angle θ(c), a bend wraps a region of the axis round a circle.
Because the parameters are functions of c, each slice of the object gets its own scale or
angle; a scalar gives the simplest such function (see each entry). :func:`compose` applies
several deformers one after another, and the order matters: a twisted bar bent is not a
bent bar twisted. :func:`deformer` binds one of them to its parameters, the form
:func:`compose` takes (``deformer("twist", angle=1.6, axis="y")``).

The seed section names two drawbacks, both visible here: the whole object changes (a twist
turns every slice, there is no "only this part"), and for a shape that is not a taper, a
twist or a bend it is hard to find the function f that makes it.

Conventions: points are rows, shape (n, 3), components x, y, z (right-handed, y up);
angles in radians. ``axis`` is "x", "y" or "z". The two other coordinates of a point, the
cross-section, are taken in cyclic order after the axis (for axis "z": x then y; for "x":
y then z; for "y": z then x), so a positive twist turns the cross-section counter-clockwise
seen from the positive end of the axis (the right-hand rule). Every deformation acts about
the coordinate axis through the origin: move an object into that frame first (subtract its
base point) and back afterwards. Jacobians have shape (n, 3, 3) with ``J[i, r, c] =
∂p'_r / ∂p_c`` at point i.

References
----------
Barr, A. H. (1984). Global and local deformations of solid primitives. Computer Graphics
(SIGGRAPH '84 Proceedings) 18(3), 21-30.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice
from ..vectors import bounded_array, bounded_real, check_points

__all__ = [
    "AXES",
    "DEFORMER_KINDS",
    "bend",
    "compose",
    "deformer",
    "nonuniform_scale",
    "taper",
    "taper_jacobian",
    "twist",
    "twist_jacobian",
]

AXES = ("x", "y", "z")
"""The names an ``axis`` argument accepts, in the order of the point components."""

Profile = Callable[[np.ndarray], npt.ArrayLike]
"""A parameter that varies along the axis: called with the axis coordinates, shape (n,),
it returns one value per point, shape (n,) (or one scalar for all)."""

Deformer = Callable[[np.ndarray], npt.ArrayLike]

DEFORMER_KINDS = ("taper", "twist", "bend", "scale")
"""The kinds :func:`deformer` binds: :func:`taper`, :func:`twist`, :func:`bend` and
:func:`nonuniform_scale` ("scale")."""


def _axes(name: str, axis: str) -> tuple[int, int, int]:
    """Index of ``axis`` and of the two cross-section coordinates after it, in cyclic order."""
    i = AXES.index(check_choice(name, axis, AXES))
    return i, (i + 1) % 3, (i + 2) % 3


def _values_along(name: str, value: float | Profile, c: np.ndarray) -> np.ndarray:
    """A scalar parameter, or a callable one evaluated at the axis coordinates ``c``: shape (n,).

    The callable receives a copy of ``c``, so it cannot change the points.
    """
    if not callable(value):
        return np.full(c.shape, bounded_real(name, value))
    out = bounded_array(f"{name}(c)", value(c.copy()))
    if out.shape not in ((), c.shape):
        raise ValueError(
            f"`{name}` must return a scalar or one value per point, shape {c.shape}; "
            f"got shape {out.shape}"
        )
    return np.broadcast_to(out, c.shape).copy()


def _derivative_along(
    name: str, value: float | Profile, derivative: Profile | None, c: np.ndarray, constant: float
) -> np.ndarray:
    """d(value)/dc at each point: ``constant`` for a scalar parameter, ``derivative(c)`` for a
    callable one (which then must be given)."""
    if not callable(value):
        if derivative is not None:
            raise ValueError(
                f"`derivative` is only used with a callable `{name}`; got a derivative with "
                f"the scalar {name} {value!r}"
            )
        return np.full(c.shape, constant)
    if derivative is None:
        raise ValueError(
            f"`derivative` must be given with a callable `{name}` (the analytic Jacobian "
            f"needs d{name}/dc); got None"
        )
    if not callable(derivative):
        raise ValueError(
            f"`derivative` must be a callable of the axis coordinate; got {derivative!r}"
        )
    return _values_along("derivative", derivative, c)


def taper(points: npt.ArrayLike, scale: float | Profile, axis: str = "z") -> np.ndarray:
    """Taper along ``axis``: scale each cross-section by r(c), c the axis coordinate.

    For axis "z" (Barr's form; the other axes permute cyclically):

    .. math::

        x' = r(z)\\, x, \\qquad y' = r(z)\\, y, \\qquad z' = z

    Parameters
    ----------
    points : array-like, shape (n, 3)
        Points as rows [x, y, z].
    scale : float or callable
        r(c). A float is one factor for every slice (1 leaves the points unchanged); a
        callable ``scale(c)`` receives the axis coordinates, shape (n,), and returns the
        factor of each point, shape (n,), for example ``lambda c: 1 - 0.3 * c`` for a linear
        taper. 0 collapses a slice onto the axis, a negative factor mirrors it through the axis.
    axis : {"x", "y", "z"}
        The axis along which the factor varies and which stays fixed.

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    ValueError
        ``points`` not of shape (n, 3), NaN or infinite values, an unknown ``axis``, a
        ``scale`` that is not a finite number, or a callable that returns NaN or the wrong shape.

    References
    ----------
    Barr, A. H. (1984). Global and local deformations of solid primitives (the taper).

    Examples
    --------
    >>> taper([[1.0, 2.0, 0.5]], lambda c: 1 - c, axis="z")
    array([[0.5, 1. , 0.5]])

    Taught in: chapters/05_deformations.ipynb
    """
    p = check_points("points", points)
    i, j, k = _axes("axis", axis)
    r = _values_along("scale", scale, p[:, i])
    out = p.copy()
    out[:, j] *= r
    out[:, k] *= r
    return out


def taper_jacobian(
    points: npt.ArrayLike,
    scale: float | Profile,
    axis: str = "z",
    derivative: Profile | None = None,
) -> np.ndarray:
    """Analytic Jacobian of :func:`taper` at each point.

    For axis "z", with r' = dr/dz:

    .. math::

        J = \\begin{pmatrix} r & 0 & r' x \\\\ 0 & r & r' y \\\\ 0 & 0 & 1 \\end{pmatrix},
        \\qquad \\det J = r^2

    so a taper changes volume locally by r(z)^2, and the volume of the tapered object is the
    integral of r^2 over the original one.

    Parameters
    ----------
    points, scale, axis
        As in :func:`taper`.
    derivative : callable, optional
        r'(c) for a callable ``scale``, returning shape (n,); required then, and refused with a
        float ``scale`` (whose derivative is 0).

    Returns
    -------
    ndarray, shape (n, 3, 3)
        ``J[i, r, c] = ∂p'_r / ∂p_c`` at point i.

    Raises
    ------
    ValueError
        As :func:`taper`; also a missing, non-callable or unexpected ``derivative``, or one
        that returns NaN or the wrong shape.

    Examples
    --------
    >>> J = taper_jacobian([[1.0, 2.0, 0.5]], lambda c: 1 - c, derivative=lambda c: -1.0)
    >>> J[0]
    array([[ 0.5,  0. , -1. ],
           [ 0. ,  0.5, -2. ],
           [ 0. ,  0. ,  1. ]])

    Taught in: chapters/05_deformations.ipynb
    """
    p = check_points("points", points)
    i, j, k = _axes("axis", axis)
    c = p[:, i]
    r = _values_along("scale", scale, c)
    dr = _derivative_along("scale", scale, derivative, c, 0.0)
    J = np.zeros((p.shape[0], 3, 3))
    J[:, i, i] = 1.0
    J[:, j, j] = r
    J[:, k, k] = r
    J[:, j, i] = dr * p[:, j]
    J[:, k, i] = dr * p[:, k]
    return J


def _twist_angles(angle: float | Profile, c: np.ndarray) -> np.ndarray:
    """θ at each point: angle · c for a float (radians per unit length), angle(c) for a callable."""
    if callable(angle):
        return _values_along("angle", angle, c)
    return bounded_real("angle", angle) * c


def _turned(p: np.ndarray, theta: np.ndarray, j: int, k: int) -> np.ndarray:
    """The points with coordinates (j, k) of each turned by its angle, j towards k."""
    cos, sin = np.cos(theta), np.sin(theta)
    out = p.copy()
    out[:, j] = cos * p[:, j] - sin * p[:, k]
    out[:, k] = sin * p[:, j] + cos * p[:, k]
    return out


def twist(points: npt.ArrayLike, angle: float | Profile, axis: str = "z") -> np.ndarray:
    """Twist about ``axis``: turn each cross-section by an angle θ(c) of its axis coordinate c.

    For axis "z" (Barr's form; the other axes permute cyclically):

    .. math::

        x' = x \\cos\\theta - y \\sin\\theta, \\qquad
        y' = x \\sin\\theta + y \\cos\\theta, \\qquad z' = z, \\qquad \\theta = \\theta(z)

    Each slice turns rigidly, so distances to the axis and volumes are kept.

    Parameters
    ----------
    points : array-like, shape (n, 3)
        Points as rows [x, y, z].
    angle : float or callable
        A float is the twist rate k in radians per unit length, θ(c) = k c (0 leaves the
        points unchanged; the slice at c = 0 stays put). A callable ``angle(c)`` receives the
        axis coordinates, shape (n,), and returns θ itself in radians, shape (n,), for
        example ``lambda c: 2.0 * np.clip(c, 0, 1)`` to twist only 0 <= c <= 1.
    axis : {"x", "y", "z"}
        The axis the slices turn about (counter-clockwise for a positive angle, seen from
        its positive end).

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    ValueError
        ``points`` not of shape (n, 3), NaN or infinite values, an unknown ``axis``, an
        ``angle`` that is not a finite number, or a callable that returns NaN or the wrong
        shape.

    References
    ----------
    Barr, A. H. (1984). Global and local deformations of solid primitives (the twist).

    Examples
    --------
    >>> twist([[1.0, 0.0, 0.5]], np.pi, axis="z").round(12)  # a quarter turn at z = 0.5
    array([[0. , 1. , 0.5]])

    Taught in: chapters/05_deformations.ipynb
    """
    p = check_points("points", points)
    i, j, k = _axes("axis", axis)
    return _turned(p, _twist_angles(angle, p[:, i]), j, k)


def twist_jacobian(
    points: npt.ArrayLike,
    angle: float | Profile,
    axis: str = "z",
    derivative: Profile | None = None,
) -> np.ndarray:
    """Analytic Jacobian of :func:`twist` at each point.

    For axis "z", with θ' = dθ/dz and (x', y') the twisted cross-section coordinates:

    .. math::

        J = \\begin{pmatrix} \\cos\\theta & -\\sin\\theta & -y' \\theta' \\\\
            \\sin\\theta & \\cos\\theta & x' \\theta' \\\\ 0 & 0 & 1 \\end{pmatrix},
        \\qquad \\det J = 1

    Parameters
    ----------
    points, angle, axis
        As in :func:`twist`.
    derivative : callable, optional
        θ'(c) for a callable ``angle``, returning shape (n,); required then, and refused with a
        float ``angle`` (whose derivative is the rate itself).

    Returns
    -------
    ndarray, shape (n, 3, 3)
        ``J[i, r, c] = ∂p'_r / ∂p_c`` at point i.

    Raises
    ------
    ValueError
        As :func:`twist`; also a missing, non-callable or unexpected ``derivative``, or one
        that returns NaN or the wrong shape.

    Examples
    --------
    >>> J = twist_jacobian([[1.0, 1.0, 0.0]], 2.0)  # at z = 0 the slice has not turned
    >>> J[0, :, 2]  # how the point moves as z grows: turning at rate 2 about z
    array([-2.,  2.,  1.])
    >>> np.linalg.det(J)
    array([1.])

    Taught in: chapters/05_deformations.ipynb
    """
    p = check_points("points", points)
    i, j, k = _axes("axis", axis)
    c = p[:, i]
    theta = _twist_angles(angle, c)
    rate = 0.0 if callable(angle) else bounded_real("angle", angle)
    dtheta = _derivative_along("angle", angle, derivative, c, rate)
    cos, sin = np.cos(theta), np.sin(theta)
    turned = _turned(p, theta, j, k)
    J = np.zeros((p.shape[0], 3, 3))
    J[:, i, i] = 1.0
    J[:, j, j] = cos
    J[:, j, k] = -sin
    J[:, k, j] = sin
    J[:, k, k] = cos
    J[:, j, i] = -turned[:, k] * dtheta
    J[:, k, i] = turned[:, j] * dtheta
    return J


def _bend_region(region: Sequence[float]) -> tuple[float, float]:
    """(low, high) of the bent region: two numbers (infinite allowed), low <= high."""
    try:
        if isinstance(region, (str, bytes)):
            raise TypeError
        low_value, high_value = region
    except (TypeError, ValueError):
        raise ValueError(
            f"`region` must be two numbers (low, high) along the axis; got {region!r}"
        ) from None
    low = bounded_real("region", low_value, allow_inf=True)
    high = bounded_real("region", high_value, allow_inf=True)
    if not low <= high:
        raise ValueError(f"`region` must have low <= high; got ({low:g}, {high:g})")
    return low, high


def bend(
    points: npt.ArrayLike,
    rate: float,
    center: float = 0.0,
    region: Sequence[float] = (-np.inf, np.inf),
    axis: str = "y",
    toward: str | None = None,
) -> np.ndarray:
    """Barr's bend: wrap the part of the object between ``region`` round a circle.

    Barr bends along y towards z with a bending rate k (the circle has radius 1/k), centred
    at y = y0 (``center``), over the region y_min <= y <= y_max; beyond it the object goes on
    straight, carried rigidly by the ends of the bent part. With the axis coordinate clamped
    to the region, :math:`\\hat{y} = \\mathrm{clip}(y, y_{min}, y_{max})`, and
    :math:`\\theta = k (\\hat{y} - y_0)`:

    .. math::

        y' &= y_0 - \\sin\\theta\\,(z - 1/k) + \\cos\\theta\\,(y - \\hat{y}) \\\\
        z' &= 1/k + \\cos\\theta\\,(z - 1/k) + \\sin\\theta\\,(y - \\hat{y}) \\\\
        x' &= x

    (the last terms vanish inside the region). Written with
    :math:`\\sin\\theta / k = (\\hat{y} - y_0)\\,\\mathrm{sinc}\\,\\theta` and
    :math:`(1 - \\cos\\theta) / k = (\\hat{y} - y_0)\\,\\sin(\\theta/2)\\,\\mathrm{sinc}(\\theta/2)`
    (sinc θ = sin θ / θ), which is how it is computed, the formula stays exact as k -> 0,
    where it becomes the identity. The points on the axis (z = 0) inside the region land on
    the circle of radius 1/k about (y, z) = (y0, 1/k) at their arc length from y0; below
    y_min (and above y_max) the object moves rigidly, and not at all below y_min when
    y0 = y_min.

    Parameters
    ----------
    points : array-like, shape (n, 3)
        Points as rows [x, y, z].
    rate : float
        The bending rate k (radians per unit length; the curvature of the bent axis). 0 leaves
        the points unchanged; a positive rate curves the axis towards ``+toward``. One
        constant: the circular arc needs a fixed curvature (bend two regions one after the
        other with :func:`compose` for a curvature that changes).
    center : float
        y0, the axis coordinate where the bend starts turning (the centre of the bend).
    region : (float, float)
        (y_min, y_max), the bent part of the axis; ±inf allowed. The default bends the
        whole object.
    axis : {"x", "y", "z"}
        The axis along which the object is bent (Barr's y).
    toward : {"x", "y", "z"}, optional
        The axis the bend curves towards (Barr's z); another axis than ``axis``. By default
        the next one in cyclic order: y -> z, z -> x, x -> y. The third axis is unchanged.

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    ValueError
        ``points`` not of shape (n, 3), NaN or infinite values, an unknown ``axis`` or
        ``toward``, ``toward`` equal to ``axis``, a ``rate`` or ``center`` that is not a finite
        number, or a ``region`` that is not two numbers with low <= high.

    References
    ----------
    Barr, A. H. (1984). Global and local deformations of solid primitives, the global linear
    bend along the y axis.

    Examples
    --------
    >>> bend([[0.0, np.pi / 2, 0.0]], 1.0).round(12)  # a quarter circle of radius 1
    array([[0., 1., 1.]])

    Taught in: chapters/05_deformations.ipynb
    """
    p = check_points("points", points)
    a, b, _ = _axes("axis", axis)
    if toward is not None:
        b = AXES.index(check_choice("toward", toward, AXES))
        if b == a:
            raise ValueError(
                f"`toward` must be an axis other than `axis` ({axis!r}); got {toward!r}"
            )
    k = bounded_real("rate", rate)
    y0 = bounded_real("center", center)
    low, high = _bend_region(region)
    y, z = p[:, a], p[:, b]
    y_hat = np.clip(y, low, high)
    theta = k * (y_hat - y0)
    cos, sin = np.cos(theta), np.sin(theta)
    along = y_hat - y0
    beyond = y - y_hat  # the straight continuation past either end of the region
    out = p.copy()
    out[:, a] = y0 + along * np.sinc(theta / np.pi) - sin * z + cos * beyond
    out[:, b] = along * np.sin(theta / 2) * np.sinc(theta / (2 * np.pi)) + cos * z + sin * beyond
    return out


def nonuniform_scale(
    points: npt.ArrayLike,
    scale: float | Profile,
    axis: str = "y",
    preserve_volume: bool = False,
) -> np.ndarray:
    """Scale along ``axis`` by s, optionally squashing the cross-section to keep the volume.

    The simplest deformation that changes a shape (Barr's scaling; §17.3). For axis "y":

    .. math::

        y' = s\\, y, \\qquad (x', z') = \\sigma\\, (x, z), \\qquad
        \\sigma = 1 \\text{ or, preserving volume, } 1/\\sqrt{s}

    With ``preserve_volume`` it is chapter 01's squash and stretch along a fixed axis: a
    stretch (s > 1) thins the object, a squash (s < 1) widens it, s σ^2 = 1.

    Parameters
    ----------
    points : array-like, shape (n, 3)
        Points as rows [x, y, z], scaled about the origin (put the contact point there to
        squash against a floor).
    scale : float or callable
        s. A float is one factor (1 leaves the points unchanged); a callable ``scale(c)``
        receives the axis coordinates, shape (n,), and returns each point's factor, shape
        (n,), applied to its own coordinate (y' = s(y) y; the volume is then kept only
        slice by slice for a constant s).
    axis : {"x", "y", "z"}
        The axis of the stretch.
    preserve_volume : bool
        Scale the two other coordinates by 1/sqrt(s); ``scale`` must then be positive.

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    ValueError
        ``points`` not of shape (n, 3), NaN or infinite values, an unknown ``axis``, a
        ``scale`` that is not a finite number (or not positive with ``preserve_volume``), a
        callable that returns NaN or the wrong shape, or ``preserve_volume`` not a bool.

    Examples
    --------
    >>> nonuniform_scale([[1.0, 1.0, 1.0]], 4.0, axis="y", preserve_volume=True)
    array([[0.5, 4. , 0.5]])

    Taught in: chapters/05_deformations.ipynb
    """
    p = check_points("points", points)
    i, j, k = _axes("axis", axis)
    if not isinstance(preserve_volume, (bool, np.bool_)):
        raise ValueError(f"`preserve_volume` must be True or False; got {preserve_volume!r}")
    s = _values_along("scale", scale, p[:, i])
    out = p.copy()
    out[:, i] *= s
    if preserve_volume:
        if (s <= 0).any():
            n = int(np.argmax(s <= 0))
            raise ValueError(
                f"`scale` must be positive with preserve_volume=True; got {s[n]:g} at point {n}"
            )
        sigma = 1.0 / np.sqrt(s)
        out[:, j] *= sigma
        out[:, k] *= sigma
    return out


def compose(deformers: Sequence[Deformer]) -> Callable[[npt.ArrayLike], np.ndarray]:
    """One deformer that applies ``deformers`` one after another, the first first.

    ``compose([f, g])(p)`` is g(f(p)): the list reads in the order the deformations happen,
    which is the reverse of the mathematical g ∘ f. Order matters: a bar twisted about its
    axis and then bent is not the bar bent and then twisted (the twist of a bent bar turns
    about the straight axis, not the curved one).

    Parameters
    ----------
    deformers : sequence of callable
        Each takes points, shape (n, 3), and returns the moved points, shape (n, 3): one of
        the core's deformers bound to its parameters by :func:`deformer`, or any such
        callable. An empty sequence gives the identity.

    Returns
    -------
    callable
        ``points (n, 3) -> ndarray (n, 3)``. It checks the points and the result of every
        step, naming the step (``deformers[1]``) that returns the wrong shape or NaN.

    Raises
    ------
    ValueError
        ``deformers`` not a sequence of callables (at once); at call time, bad points or a step
        that returns NaN or the wrong shape.

    Examples
    --------
    >>> taper_z = deformer("taper", scale=lambda c: 1 + c, axis="z")
    >>> stretch_z = deformer("scale", scale=2.0, axis="z")
    >>> compose([taper_z, stretch_z])([[1.0, 0.0, 1.0]])
    array([[2., 0., 2.]])
    >>> compose([stretch_z, taper_z])([[1.0, 0.0, 1.0]])  # tapered at z = 2, not 1
    array([[3., 0., 2.]])

    Taught in: chapters/05_deformations.ipynb
    """
    if not isinstance(deformers, Sequence) or isinstance(deformers, (str, bytes)):
        raise ValueError(
            f"`deformers` must be a sequence (list or tuple) of callables; got {deformers!r}"
        )
    steps = tuple(deformers)
    for n, step in enumerate(steps):
        if not callable(step):
            raise ValueError(f"`deformers[{n}]` must be callable; got {step!r}")

    def composed(points: npt.ArrayLike) -> np.ndarray:
        p = check_points("points", points)
        for n, step in enumerate(steps):
            name = f"deformers[{n}]"
            moved = as_finite_array(name, step(p))
            if moved.shape != p.shape:
                raise ValueError(f"`{name}` must return shape {p.shape}; got shape {moved.shape}")
            p = moved
        return p

    return composed


_KIND_FUNCTIONS: dict[str, Callable[..., np.ndarray]] = {
    "taper": taper,
    "twist": twist,
    "bend": bend,
    "scale": nonuniform_scale,
}


def _parameters_of(kind: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The parameter names of ``kind``'s function after ``points``, and those without a default."""
    signature = inspect.signature(_KIND_FUNCTIONS[kind]).parameters.values()
    names = tuple(p.name for p in signature)[1:]
    required = tuple(p.name for p in signature if p.default is inspect.Parameter.empty)[1:]
    return names, required


def _shown(value: object) -> str:
    """A parameter value as the repr of a bound deformer writes it: a function by its name."""
    if isinstance(value, np.generic):
        value = value.item()
    if inspect.isfunction(value):
        return value.__qualname__
    return repr(value)


class _BoundDeformer:
    """One global deformer with its parameters fixed (what :func:`deformer` returns)."""

    __slots__ = ("_parameters", "kind")

    def __init__(self, kind: str, parameters: dict[str, object]) -> None:
        self.kind = kind
        self._parameters = parameters

    @property
    def parameters(self) -> dict[str, object]:
        """The bound parameters by name (a copy)."""
        return dict(self._parameters)

    def __call__(self, points: npt.ArrayLike) -> np.ndarray:
        return _KIND_FUNCTIONS[self.kind](points, **self._parameters)

    def __repr__(self) -> str:
        names, _ = _parameters_of(self.kind)
        given = ", ".join(
            f"{name}={_shown(self._parameters[name])}" for name in names if name in self._parameters
        )
        return f"{self.kind}({given})"


def deformer(kind: str, **parameters: object) -> Callable[[npt.ArrayLike], np.ndarray]:
    """Bind a global deformer to its parameters: a callable of points for :func:`compose`.

    ``deformer("twist", angle=1.6, axis="y")(p)`` is ``twist(p, angle=1.6, axis="y")``, and
    likewise for the other kinds, "scale" being :func:`nonuniform_scale`. The keywords are
    the parameters of that function after ``points``, with the same meaning and defaults.

    Parameters
    ----------
    kind : {"taper", "twist", "bend", "scale"}
        One of :data:`DEFORMER_KINDS`.
    **parameters
        The function's parameters by name: ``scale`` and ``axis`` for a taper; ``angle``
        and ``axis`` for a twist; ``rate``, ``center``, ``region``, ``axis`` and ``toward``
        for a bend; ``scale``, ``axis`` and ``preserve_volume`` for a scale. The first of
        each (``scale``, ``angle``, ``rate``) has no default and must be given. The names
        are checked here, at once; the values when the deformer is called, by the function
        itself, with its messages.

    Returns
    -------
    callable
        ``points (n, 3) -> ndarray (n, 3)``, with attributes ``kind`` and ``parameters`` (a
        dict of the given keywords) and a repr that reads as the call it makes, the given
        parameters in the function's order, a function by its name:
        ``twist(angle=1.6, axis='y')``.

    Raises
    ------
    ValueError
        An unknown ``kind``, a parameter the kind does not take, or a missing required
        one; the message names it and lists the kind's parameters.

    Examples
    --------
    >>> twisting = deformer("twist", angle=np.pi, axis="z")
    >>> twisting
    twist(angle=3.141592653589793, axis='z')
    >>> twisting([[1.0, 0.0, 0.5]]).round(12)  # a quarter turn at z = 0.5, as twist() gives
    array([[0. , 1. , 0.5]])
    >>> bending = deformer("bend", rate=1.0)
    >>> compose([twisting, bending])([[1.0, 0.0, 0.5]]).round(3)
    array([[0.   , 0.421, 0.73 ]])

    Taught in: chapters/05_deformations.ipynb
    """
    check_choice("kind", kind, DEFORMER_KINDS)
    names, required = _parameters_of(kind)
    expected = ", ".join(names)
    for name in parameters:
        if name not in names:
            raise ValueError(
                f"a {kind} takes the parameters {expected}; got an unknown parameter `{name}`"
            )
    for name in required:
        if name not in parameters:
            raise ValueError(
                f"a {kind} needs the parameter `{name}` (its parameters: {expected}); "
                "it was not given"
            )
    return _BoundDeformer(kind, dict(parameters))
