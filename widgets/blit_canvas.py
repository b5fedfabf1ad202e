"""An interactive matplotlib figure (ipympl) that repaints only its moving artists.

A full draw paints the axes, ticks and labels, which are kept as a background; an update
then restores that background and repaints just the "animated" artists (blitting), which
is several times cheaper than drawing the figure again. Built without pyplot, so it never
touches pyplot's global figures or the notebook's backend.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from matplotlib.artist import Artist
from matplotlib.figure import Figure

from .throttle import Debounce


def make_canvas(fig: Figure):
    """An ipympl canvas widget for ``fig`` without header, footer, toolbar or resize handle."""
    from ipympl.backend_nbagg import Canvas, FigureManager

    canvas = Canvas(fig)
    FigureManager(canvas, 0)
    canvas.header_visible = False
    canvas.footer_visible = False
    canvas.toolbar_visible = False
    canvas.resizable = False
    return canvas


class BlitCanvas:
    """Keeps the background of ``fig`` and repaints ``animated()`` artists over it.

    Parameters
    ----------
    fig : Figure
        The figure; its moving artists must be created with ``animated=True``.
    animated : callable returning a sequence of Artist
        The artists to repaint on every update (called each time, so it may change).

    Attributes
    ----------
    canvas : ipympl Canvas
        The widget to put in a layout.
    """

    def __init__(self, fig: Figure, animated: Callable[[], Sequence[Artist]],
                 settle: float = 0.3) -> None:
        self.figure = fig
        self.animated = animated
        self.settle = float(settle)
        self.canvas = make_canvas(fig)
        self._background = None
        # no event loop (plain Python): nothing is displayed, so no whole frame either
        self._whole_frame_later = Debounce(self._send_whole_frame, self.settle,
                                           without_loop="skip")
        self.canvas.mpl_connect("draw_event", self._on_full_draw)

    @property
    def has_background(self) -> bool:
        """Whether a full frame has been drawn since the last :meth:`full_redraw`."""
        return self._background is not None

    def full_redraw(self) -> None:
        """Ask for a whole new frame (after limits or labels change).

        The browser answers with a draw request once its view is ready; the draw_event of
        that frame stores the background and paints the animated artists. (Drawing from the
        kernel before the view exists leaves ipympl with a broken first image.)
        """
        self._background = None
        self.canvas.draw_idle()

    def update(self, diff: bool = True) -> None:
        """Repaint the animated artists over the background (or redraw fully if none yet).

        With ``diff`` the browser gets only the changed pixels (small and fast, for
        interaction), and ``settle`` seconds after the last update one whole frame: the
        browser drops an image that arrives while the previous one is still loading, and a
        lost difference would otherwise leave stale pixels on the resting picture. Without
        ``diff`` every frame is whole (for continuous playback).
        """
        if self._background is None:
            self.full_redraw()
            return
        self.canvas.restore_region(self._background)
        for artist in self.animated():
            self.figure.draw_artist(artist)
        if not diff:
            self.canvas._force_full = True
        self.canvas.blit(self.figure.bbox)
        if diff:
            self._whole_frame_later()

    def _send_whole_frame(self) -> None:
        """Resend the current picture as one whole frame (no redraw needed)."""
        self.canvas._force_full = True
        self.canvas._png_is_old = True
        self.canvas.manager.refresh_all()

    def _on_full_draw(self, _event) -> None:
        self._background = self.canvas.copy_from_bbox(self.figure.bbox)
        for artist in self.animated():
            self.figure.draw_artist(artist)
