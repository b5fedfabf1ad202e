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

#: zlib level of the PNG frames sent to the browser. matplotlib's default (6) spent about
#: 12 ms of a 19 ms slider update compressing one difference frame here; level 1 takes about
#: 4 ms for a frame some 15% larger, which the local websocket carries in well under 1 ms.
PNG_COMPRESS_LEVEL = 1


def _fast_png_canvas_class():
    """ipympl's Canvas with :meth:`get_diff_image` encoding at :data:`PNG_COMPRESS_LEVEL`."""
    from io import BytesIO

    import numpy as np
    from ipympl.backend_nbagg import Canvas
    from PIL import Image

    class FastPngCanvas(Canvas):
        # The same frames as matplotlib's FigureCanvasWebAggCore.get_diff_image (whole or
        # difference against the last frame sent), only compressed at a faster level.
        def get_diff_image(self):
            if not self._png_is_old:
                return None
            pixels = np.asarray(self.get_renderer().buffer_rgba())
            buff = pixels.view(np.uint32).squeeze(2)
            if (self._force_full or buff.shape != self._last_buff.shape
                    or (pixels[:, :, 3] != 255).any()):
                self.set_image_mode("full")
                output = buff
            else:
                self.set_image_mode("diff")
                output = np.where(buff != self._last_buff, buff, 0)
            self._last_buff = buff.copy()
            self._force_full = False
            self._png_is_old = False
            data = output.view(dtype=np.uint8).reshape((*output.shape, 4))
            with BytesIO() as png:
                Image.fromarray(data).save(png, format="png", compress_level=PNG_COMPRESS_LEVEL)
                return png.getvalue()

    return FastPngCanvas


_CANVAS_CLASS = None


def make_canvas(fig: Figure):
    """An ipympl canvas widget for ``fig`` without header, footer, toolbar or resize handle."""
    global _CANVAS_CLASS
    from ipympl.backend_nbagg import FigureManager

    if _CANVAS_CLASS is None:
        _CANVAS_CLASS = _fast_png_canvas_class()
    canvas = _CANVAS_CLASS(fig)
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
