"""A matplotlib Figure that shows itself as a PNG in a notebook, whatever the backend.

Built without pyplot, so it never touches the interactive (ipympl) figures of a lesson and
needs no ``%matplotlib`` magic: ``display(fig)`` or a figure as a cell's last value shows
the picture.
"""

from __future__ import annotations

import io

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


class StaticFigure(Figure):
    """A :class:`matplotlib.figure.Figure` with a PNG representation for IPython."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        FigureCanvasAgg(self)

    def _repr_png_(self) -> bytes:
        buffer = io.BytesIO()
        self.savefig(buffer, format="png", bbox_inches="tight")
        return buffer.getvalue()

    def __repr__(self) -> str:
        return f"<StaticFigure {self.bbox.width:.0f}x{self.bbox.height:.0f} px, {len(self.axes)} axes>"
