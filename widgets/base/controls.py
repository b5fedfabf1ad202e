"""The one slider factory of the views: bounded, labelled, live sliders built the same way.

A slider's bounds are the values the core accepts, so a student can drag anywhere without
breaking the lesson; the readout and the label width are the house's, so the labs line up.
"""

from __future__ import annotations

import numbers

import ipywidgets as ipw

__all__ = ["slider"]


def slider(
    description: str,
    value: float,
    low: float,
    high: float,
    step: float,
    css_class: str | None = None,
    *,
    readout_format: str | None = None,
    width: str = "380px",
    label_width: str = "initial",
    continuous: bool = True,
) -> ipw.FloatSlider | ipw.IntSlider:
    """A slider over [low, high], an IntSlider when every number given is an integer.

    Parameters
    ----------
    description : str
        The label shown before the slider.
    value, low, high, step : float or int
        Start value, bounds and step (``low <= value <= high``, ``step > 0``).
    readout_format : str, optional
        Format of the readout; default ``"d"`` for integers, ``".2f"`` otherwise.
    width, label_width : str
        CSS widths of the whole slider and of its label.
    css_class : str, optional
        A class added to the slider, for the browser tests to find it.
    continuous : bool
        Whether the value updates while dragging (the default) or on release.

    Raises
    ------
    ValueError
        If the bounds are not ordered, the value lies outside them or the step is not positive.
    """
    numbers_given = {"value": value, "low": low, "high": high, "step": step}
    for name, number in numbers_given.items():
        if isinstance(number, bool) or not isinstance(number, numbers.Real):
            raise ValueError(f"`{name}` of slider {description!r} must be a number; got {number!r}")
    if not low <= value <= high:
        raise ValueError(
            f"slider {description!r} needs low <= value <= high; got {low!r}, {value!r}, {high!r}"
        )
    if not step > 0:
        raise ValueError(f"`step` of slider {description!r} must be > 0; got {step!r}")
    integer = all(isinstance(n, numbers.Integral) for n in numbers_given.values())
    kind = ipw.IntSlider if integer else ipw.FloatSlider
    widget = kind(
        value=value,
        min=low,
        max=high,
        step=step,
        description=description,
        continuous_update=continuous,
        readout_format=readout_format or ("d" if integer else ".2f"),
        style={"description_width": label_width},
        layout=ipw.Layout(width=width),
    )
    if css_class:
        widget.add_class(css_class)
    return widget
