"""Small parts shared by the principle and motion-control views: a figure shown as a PNG that
can be redrawn, captions, 3D labels, point clouds, polylines, a head and simple meshes.

Nothing here computes motion; these helpers only build controls and scene objects and move
arrays into them. Conventions as everywhere in ``widgets``: y up, scene units, quaternions
scalar-first ``[s, x, y, z]`` until :mod:`widgets.base.convert` turns them into three.js order.

Taught in: chapters/01_principles.ipynb, chapters/03_motion_control.ipynb
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.rotations import quat_from_axis_angle

from .convert import float32_array, threejs_quat_tuple, vector_tuple
from .static_figure import StaticFigure
from .style import BLUE, NEAR_BLACK, SKIN, TERRACOTTA
from .viewer import label_sprite, points_geometry

__all__ = [
    "FigureImage", "caption", "colored_mesh", "figure_png",
    "head_group", "label_sprite", "points_object", "polyline_object", "sample_times",
    "set_points",
]


def figure_png(fig: StaticFigure) -> bytes:
    """The figure as PNG bytes at its own size (no tight bounding box, so redraws keep
    the same pixel size and a slider change never makes the picture jump)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=fig.dpi)
    return buffer.getvalue()


class FigureImage:
    """A :class:`StaticFigure` shown in an ``ipywidgets.Image`` that :meth:`refresh` redraws.

    The widget owning it changes the figure's artists (``line.set_data``...) and calls
    ``refresh()``; the browser then receives one PNG. Used where a plot follows sliders.

    Attributes
    ----------
    figure : StaticFigure
    widget : ipywidgets.Image
    """

    def __init__(self, figure: StaticFigure, css_class: str | None = None) -> None:
        self.figure = figure
        width = int(round(figure.get_figwidth() * figure.dpi))
        self.widget = ipw.Image(format="png", layout=ipw.Layout(width=f"{width}px"))
        if css_class:
            self.widget.add_class(css_class)
        self.refresh()

    def refresh(self) -> None:
        """Send the figure as it is now."""
        self.widget.value = figure_png(self.figure)


def points_object(name: str, p: npt.ArrayLike, color: str = NEAR_BLACK,
                  size: float = 0.08) -> p3.Points:
    """Square dots of ``size`` scene units at the points ``p`` (m, 3) (ticks, key marks)."""
    return p3.Points(geometry=points_geometry(p), name=name,
                     material=p3.PointsMaterial(color=color, size=size, sizeAttenuation=True))


def polyline_object(name: str, p: npt.ArrayLike, color: str = BLUE) -> p3.Line:
    """A polyline through the points ``p`` (m, 3)."""
    return p3.Line(geometry=points_geometry(p), material=p3.LineBasicMaterial(color=color,
                                                                        linewidth=2), name=name)


def set_points(obj: p3.Points | p3.Line, p: npt.ArrayLike) -> None:
    """Move a point cloud or polyline to ``p`` (m, 3): in place when the count is the same,
    with a new buffer otherwise."""
    data = float32_array("p", p, ndim=2, last_axis=3)
    attribute = obj.geometry.attributes["position"]
    if attribute.array.shape == data.shape:
        attribute.array = data
    else:
        obj.geometry = points_geometry(data)



def head_group(name: str, position: npt.ArrayLike, radius: float = 0.3,
               skin: str = SKIN, eyes: str = NEAR_BLACK, nose: str = TERRACOTTA) -> p3.Group:
    """A head facing +z: a sphere with two eyes and a nose, so a turn about y is visible.

    Animate the returned group's ``quaternion`` (about its centre) or ``position``.
    """
    r = float(radius)
    head = p3.Mesh(p3.SphereBufferGeometry(radius=r, widthSegments=32, heightSegments=20),
                   p3.MeshStandardMaterial(color=skin, roughness=0.7), name=f"{name}-skull")
    eye_material = p3.MeshStandardMaterial(color=eyes, roughness=0.4)
    eye_geometry = p3.SphereBufferGeometry(radius=0.13 * r, widthSegments=12, heightSegments=8)
    parts = [head]
    for side, letter in ((-1.0, "R"), (1.0, "L")):
        parts.append(p3.Mesh(eye_geometry, eye_material, name=f"{name}-eye{letter}",
                             position=(0.36 * r * side, 0.25 * r, 0.86 * r)))
    parts.append(p3.Mesh(p3.CylinderBufferGeometry(radiusTop=0.0, radiusBottom=0.14 * r,
                                                     height=0.42 * r, radialSegments=12),
                         p3.MeshStandardMaterial(color=nose), name=f"{name}-nose",
                         position=(0.0, -0.05 * r, 1.05 * r),  # the cone's +y turned onto +z
                         quaternion=threejs_quat_tuple(quat_from_axis_angle([1, 0, 0],
                                                                            np.pi / 2))))
    return p3.Group(children=parts, name=name, position=vector_tuple("position", position))


def colored_mesh(kind: str, name: str, size: float | Sequence[float], color: str,
                 position: npt.ArrayLike = (0.0, 0.0, 0.0), segments: int = 24) -> p3.Mesh:
    """A sphere (radius ``size``), box (``(w, h, d)``) or y-axis cylinder
    (``(radius, height)``), with a matte standard material."""
    material = p3.MeshStandardMaterial(color=color, roughness=0.6)
    if kind == "sphere":
        geometry = p3.SphereBufferGeometry(radius=float(size), widthSegments=segments,
                                           heightSegments=max(segments * 2 // 3, 8))
    elif kind == "box":
        w, h, d = (float(v) for v in size)
        geometry = p3.BoxBufferGeometry(width=w, height=h, depth=d)
    elif kind == "cylinder":
        radius, height = (float(v) for v in size)
        geometry = p3.CylinderBufferGeometry(radiusTop=radius, radiusBottom=radius, height=height,
                                             radialSegments=12)
    else:
        raise ValueError(f"`kind` must be 'sphere', 'box' or 'cylinder'; got {kind!r}")
    return p3.Mesh(geometry, material, name=name, position=vector_tuple("position", position))


def caption(html: str, css_class: str | None = None) -> ipw.HTML:
    """A short line of explanation under a view."""
    widget = ipw.HTML(value=f'<div style="font-size:13px;color:#333;max-width:860px">{html}</div>')
    if css_class:
        widget.add_class(css_class)
    return widget


def sample_times(duration: float, fps: float) -> np.ndarray:
    """Frame times 0, 1/fps, ... covering [0, duration] with both ends included."""
    count = max(int(np.ceil(duration * fps - 1e-9)) + 1, 2)
    return np.linspace(0.0, duration, count)
