"""A one-line message area, so a widget shows bad input as a sentence, never a traceback.

A widget owns a :class:`MessageLine`, puts ``line.widget`` under its controls, and runs
each call into the core inside ``with line.catching():`` (or decorates a callback with
``@line.guard``). A ``ValueError`` from the core becomes a short red line; a warning (a
near-singular case the core reports with ``warnings.warn``) becomes an amber line; a call
that succeeds clears the line.
"""

from __future__ import annotations

import functools
import html
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager, nullcontext
from typing import Any, TypeVar

import ipywidgets as ipw

from .style import ERROR_RED, NOTE_GRAY, WARNING_BROWN

__all__ = ["MessageLine"]

F = TypeVar("F", bound=Callable[..., Any])

_STYLES = {
    "error": (ERROR_RED, "\u26a0"),    # warning sign
    "warning": (WARNING_BROWN, "\u26a0"),
    "info": (NOTE_GRAY, "\u2139"),     # information source
}


class MessageLine:
    """A short message shown inside a widget layout (an ``ipywidgets.HTML`` line).

    Parameters
    ----------
    max_length : int, optional
        Longer messages are cut with an ellipsis, so one line stays one line.

    Attributes
    ----------
    widget : ipywidgets.HTML
        The line to place in a layout; it carries the CSS class ``anima-message``.
    text : str
        The message shown now ("" when clear).
    level : str
        ``"error"``, ``"warning"``, ``"info"`` or ``""`` when clear.

    Examples
    --------
    >>> line = MessageLine()
    >>> with line.catching():
    ...     raise ValueError("`tension` must lie in [-1, 1]; got 3")
    >>> line.text
    '`tension` must lie in [-1, 1]; got 3'
    >>> with line.catching():
    ...     pass
    >>> line.text
    ''
    """

    def __init__(self, max_length: int = 300) -> None:
        self.max_length = int(max_length)
        self.widget = ipw.HTML(value="")
        self.widget.add_class("anima-message")
        self.text = ""
        self.level = ""

    def show(self, text: str, level: str = "error") -> None:
        """Show ``text`` (plain text, escaped) at ``level`` "error", "warning" or "info"."""
        if level not in _STYLES:
            raise ValueError(f"`level` must be one of {', '.join(map(repr, _STYLES))}; got {level!r}")
        text = " ".join(str(text).split())  # one line
        if len(text) > self.max_length:
            text = text[: self.max_length - 1] + "\u2026"
        colour, icon = _STYLES[level]
        self.text, self.level = text, level
        self.widget.value = (
            f'<span style="color:{colour}">{icon} {html.escape(text)}</span>'
        )

    def clear(self) -> None:
        """Remove the message."""
        self.text, self.level = "", ""
        self.widget.value = ""

    @contextmanager
    def catching(
        self,
        exceptions: type[BaseException] | tuple[type[BaseException], ...] = ValueError,
        warn: bool = True,
    ) -> Iterator[None]:
        """Run a block; show an exception or warning from it, clear the line on success.

        Parameters
        ----------
        exceptions : exception type or tuple of types, optional
            What to catch and show (``ValueError`` by default: the core's bad-input error).
            Anything else propagates: a bug should still give a traceback.
        warn : bool, optional
            Also record warnings raised in the block and show the last one.

        Notes
        -----
        A caught exception ends the block, as an exception would; the code after the
        ``with`` statement runs.
        """
        recorder = warnings.catch_warnings(record=True) if warn else nullcontext()
        with recorder as caught:
            if warn:
                warnings.simplefilter("always")
            try:
                yield
            except exceptions as exc:  # shown, not raised: the student sees a sentence
                self.show(str(exc) or type(exc).__name__, "error")
                return
        if warn and caught:
            self.show(str(caught[-1].message), "warning")
        else:
            self.clear()

    def guard(self, func: F) -> F:
        """Decorate a callback so that it runs inside :meth:`catching` (returns None on error)."""

        @functools.wraps(func)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            result = None
            with self.catching():
                result = func(*args, **kwargs)
            return result

        return wrapper  # type: ignore[return-value]
