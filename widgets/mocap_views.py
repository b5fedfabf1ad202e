"""Views of motion capture: clips played side by side as skeletons, with their markers.

:class:`ClipsView` plays one or more :class:`sandbox.mocap.MotionClip` in one scene and one
player, so they stay in step: a captured walk beside its cleaned copy, a walk beside the
same walk retargeted to a taller figure, a real BVH capture. Each clip is drawn as joint
spheres and bone cylinders (:class:`widgets.ik_views.SkeletonDrawing`) whose positions are
the core's forward kinematics of every frame (:meth:`sandbox.mocap.MotionClip.world_positions`),
shipped once as keyframe tracks and played by the browser.

Every position comes from the core; this module only scales, places side by side and draws.
Conventions: y up; a clip's length unit is scaled to metres for the view (a BVH file in
centimetres is scaled by its figure's height); the clips stand in a row along x.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Any

import ipywidgets as ipw
import numpy as np

from sandbox.checks import check_in_range, check_positive
from sandbox.kinematics import Skeleton
from sandbox.mocap import MotionClip

from .base.lab import ClipView
from .base.style import BRICK, CHARCOAL_GRAY, DARK_GRAY, STEEL_BLUE
from .base.viewer import Viewer3D, label_sprite
from .ik_views import SkeletonDrawing

__all__ = ["CLIP_COLOURS", "ClipsView", "show_clips"]

#: Bone colours of the clips, in order.
CLIP_COLOURS = (DARK_GRAY, STEEL_BLUE, BRICK, CHARCOAL_GRAY)
_FIGURE_HEIGHT = 1.7  # metres: a clip whose unit is unknown is scaled to this height
_TRACK_SYNTAX = re.compile(r"[\[\]\.:/]")  # characters a three.js track name cannot hold


def _drawable(clip: MotionClip) -> Skeleton:
    """The clip's skeleton with names a keyframe track can address (a Mixamo rig's
    ``mixamorig:Hips`` becomes ``mixamorig_Hips``)."""
    rest = clip.skeleton()
    names = [_TRACK_SYNTAX.sub("_", name) for name in rest.names]
    if len(set(names)) != len(names):
        names = [f"{k}_{name}" for k, name in enumerate(names)]
    parents = [None if p < 0 else int(p) for p in rest.parents]
    return Skeleton(names, parents, rest.offsets, joint_types="ball")


def _named_clips(clips: Any) -> list[tuple[str, MotionClip]]:
    """``clips`` as (label, clip) pairs: a clip, a mapping or a sequence of pairs or clips."""
    if isinstance(clips, MotionClip):
        return [("clip", clips)]
    if isinstance(clips, (str, bytes)) or not isinstance(clips, (Mapping, Sequence)):
        raise ValueError(f"`clips` must be a MotionClip, a mapping or a sequence of clips; "
                         f"got {type(clips).__name__}")
    items = list(clips.items()) if isinstance(clips, Mapping) else list(clips)
    named = []
    for k, item in enumerate(items):
        pair = isinstance(item, tuple) and len(item) == 2
        label, clip = item if pair else (f"clip {k + 1}", item)
        if not isinstance(clip, MotionClip):
            raise ValueError(
                f"`clips[{k}]` must be a MotionClip or a (label, MotionClip) pair; "
                f"got {type(clip).__name__}"
            )
        named.append((str(label), clip))
    if not 1 <= len(named) <= len(CLIP_COLOURS):
        raise ValueError(f"`clips` must hold 1 to {len(CLIP_COLOURS)} clips; got {len(named)}")
    return named


class ClipsView(ClipView):
    """Motion clips side by side as skeletons, played in step by one player.

    Parameters
    ----------
    clips : MotionClip, mapping of label to MotionClip, or sequence of them or of pairs
        Up to four clips. Their frames are sampled at the view's ``fps`` (the nearest frame
        of each), over the longest clip; a shorter clip holds its last frame.
    scale : float, optional
        Scene metres per clip unit, for every clip; default: each clip scaled so that its
        figure at the first frame is about 1.7 m tall if it is much taller or smaller (a
        file in centimetres), else 1.
    spacing : float, optional
        Distance between two clips along x (m); default 1.3 times the widest figure, at
        least 1 m.
    fps : float
        Frames per second of the tracks (5 to 60).
    autoplay : bool
    width, height : int
    css_class : str
        One more CSS class (beside ``anima-clips``), for a page to tell two views apart.

    Attributes
    ----------
    clips : list of (str, MotionClip)
    viewer : Viewer3D
    drawings : list of SkeletonDrawing
    player : ClipPlayer
    readout : ipywidgets.HTML
        CSS class ``anima-clips-readout``.
    state : dict
        ``"times"`` (m,), ``"positions"`` list of (m, J, 3) scene positions per clip,
        ``"duration"``.

    Taught in: chapters/09_motion_capture.ipynb
    """

    def __init__(self, clips: Any, scale: float | None = None, spacing: float | None = None,
                 fps: float = 30.0, autoplay: bool = False, width: int = 720,
                 height: int = 400, css_class: str = "") -> None:
        super().__init__()
        self.clips = _named_clips(clips)
        self.fps = check_in_range("fps", fps, 5.0, 60.0).item()
        self._scale = None if scale is None else check_positive("scale", scale)
        self._placed = self._scene_positions()  # scaled, not yet spread along x
        figure_width = max(float(np.ptp(P[0][:, [0, 2]], axis=0).max()) for P in self._placed)
        self._spacing = (max(1.3 * figure_width, 1.0) if spacing is None
                         else check_positive("spacing", spacing))
        self._placed = self._scene_positions()
        low = np.min([P.reshape(-1, 3).min(axis=0) for P in self._placed], axis=0)
        high = np.max([P.reshape(-1, 3).max(axis=0) for P in self._placed], axis=0)
        centre = 0.5 * (low + high)
        size = float(max((high - low).max(), 1.0))
        self.viewer = Viewer3D(width=width, height=height, target=centre,
                               camera_position=centre + size * np.array([0.9, 0.45, 1.5]),
                               grid_size=max(4.0, round(2 * size)), axes_size=0.3)
        self.drawings = []
        for k, (label, clip) in enumerate(self.clips):
            drawing = SkeletonDrawing(self.viewer, _drawable(clip), f"clip{k}",
                                      joint_radius=0.025, bone_radius=0.013,
                                      colour=CLIP_COLOURS[k])
            drawing.set_positions(self._placed[k][0])
            self.drawings.append(drawing)
            top = self._placed[k][0]
            lift = 0.2 + 0.18 * (k % 2)  # every other label higher: long labels do not overlap
            self.viewer.add(label_sprite(f"clip{k}-label", label,
                                         (float(top[:, 0].mean()), float(high[1]) + lift,
                                          float(top[:, 2].mean())), height=0.11))
        self.readout = ipw.HTML()
        self.readout.add_class("anima-clips-readout")
        self._start_clip(self.viewer, [], autoplay=autoplay, below=[self.readout],
                         css_class="anima-clips")
        if css_class:
            self.add_class(css_class)

    def _unit(self, clip: MotionClip) -> float:
        """Scene metres per unit of ``clip``."""
        if self._scale is not None:
            return self._scale
        tall = float(np.ptp(clip.world_positions()[0][:, 1]))
        return 1.0 if 0.5 < tall < 3.0 or tall == 0.0 else _FIGURE_HEIGHT / tall

    def _scene_positions(self) -> list[np.ndarray]:
        """Every clip's joint positions in the scene (F, J, 3): scaled, its first-frame root
        over the ground at its place in the row, its feet on the floor."""
        spacing = getattr(self, "_spacing", 0.0)
        placed = []
        n = len(self.clips)
        for k, (_, clip) in enumerate(self.clips):
            unit = self._unit(clip)
            P = clip.world_positions() * unit
            shift = np.array([(k - 0.5 * (n - 1)) * spacing - P[0, 0, 0], -P[..., 1].min(),
                              -P[0, 0, 2]])
            placed.append(P + shift)
        return placed

    def compute(self) -> dict[str, Any]:
        """Every clip sampled at the view's rate (see ``state``)."""
        longest = max(clip.duration for _, clip in self.clips)
        times = np.arange(0.0, longest + 0.5 / self.fps, 1.0 / self.fps)
        positions = []
        for (_, clip), P in zip(self.clips, self._placed, strict=True):
            frame = np.minimum(np.rint(times / clip.frame_time).astype(int), clip.n_frames - 1)
            positions.append(P[frame])
        return {"times": times, "positions": positions,
                "duration": float(times[-1] + 1.0 / self.fps)}

    def tracks(self, state: dict[str, Any]) -> dict:
        """Joint and bone tracks of every drawing."""
        out: dict = {}
        for drawing, P in zip(self.drawings, state["positions"], strict=True):
            out.update(drawing.tracks(state["times"], P))
        return out

    def redraw(self, state: dict[str, Any]) -> None:
        """The readout: what each clip is."""
        rows = "".join(
            f"<li><b>{label}</b>: {clip.n_joints} joints, {clip.n_frames} frames at "
            f"{1.0 / clip.frame_time:.0f} fps ({clip.duration:.2f} s)</li>"
            for label, clip in self.clips)
        self.readout.value = f"<ul style='font-size:12px;margin:2px 0'>{rows}</ul>"


def show_clips(clips: Any, **options) -> ClipsView:
    """One call: a :class:`ClipsView` (see its parameters)."""
    return ClipsView(clips, **options)

