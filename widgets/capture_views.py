"""The optical capture stage a student can break: noise, a body that hides markers, too few
cameras.

:class:`CaptureStageLab` shows the synthetic performer (:func:`sandbox.mocap.walk`) at one
frame with its skin markers (:func:`sandbox.mocap.skin_markers`), the cameras' viewing
pyramids (:func:`sandbox.mocap.stage.frustum`) and the markers the cameras recovered
(:func:`sandbox.mocap.capture`: noisy pixels, occlusion by the body's capsules,
triangulation). Sliders set the number of cameras (2 to 8), the pixel noise and the frame; a
check box lets the body hide markers. The readout scores the take against the ground truth:
the RMS error and the share of markers recovered, at the frame shown and over the take.

Every number comes from the core; this module only draws. Conventions: metres, y up; true
markers grey, recovered markers red (a marker no pair of cameras saw is not drawn red).

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from typing import Any

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from sandbox.checks import check_in_range, check_int
from sandbox.mocap import Performance, body_capsules, capture, frustum, skin_markers, walk

from .base.controls import slider
from .base.flipbook import PARKED
from .base.lab import Lab
from .base.style import GRAY, RED, STEEL_BLUE
from .base.viewer import Viewer3D, points_geometry
from .ik_views import SkeletonDrawing

__all__ = ["CaptureStageLab", "show_capture_stage"]

_TAKE_STEP = 4  # the whole-take score uses every 4th frame (a slider change stays quick)
_FRUSTUM_EDGES = np.array([[0, 1], [0, 2], [0, 3], [0, 4], [1, 2], [2, 3], [3, 4], [4, 1]])


class CaptureStageLab(Lab):
    """Cameras film a walking performer's markers; the student breaks the capture.

    Parameters
    ----------
    performance : Performance, optional
        What is filmed; default a four-step :func:`sandbox.mocap.walk`.
    cameras : int
        Cameras first (2 to 8).
    pixel_noise : float
        Pixel noise first (0 to 5 px).
    occlusion : bool
        Whether the body hides markers at first.
    frame : int, optional
        The frame shown first (default the middle).
    seed : int
        Seed of the pixel noise.
    width, height : int

    Attributes
    ----------
    performance : Performance
    markers : ndarray, shape (F, M, 3)
        The true skin markers.
    viewer : Viewer3D
    drawing : SkeletonDrawing
    true_points, seen_points : pythreejs.Points
        True markers (grey) and recovered markers (red; the unrecovered ones parked away).
    frusta : pythreejs.LineSegments
    cameras_slider, noise_slider, frame_slider : ipywidgets slider
        CSS classes ``anima-stage-cameras``, ``anima-stage-noise``, ``anima-stage-frame``.
    occlusion_box : ipywidgets.Checkbox
        CSS class ``anima-stage-occlusion``.
    readout : ipywidgets.HTML
        CSS class ``anima-stage-readout``.
    message : MessageLine
    state : dict
        ``"frame"``, ``"shown"`` (the frame's Capture), ``"take"`` (the take's Capture at
        every fourth frame), ``"cameras"`` (list of Camera).

    Taught in: chapters/09_motion_capture.ipynb
    """

    def __init__(self, performance: Performance | None = None, cameras: int = 4,
                 pixel_noise: float = 0.5, occlusion: bool = True, frame: int | None = None,
                 seed: int = 0, width: int = 720, height: int = 440) -> None:
        super().__init__()
        self.performance = walk() if performance is None else performance
        if not isinstance(self.performance, Performance):
            raise ValueError(
                f"`performance` must be a Performance; got {type(self.performance).__name__}")
        self.markers, self.marker_set = skin_markers(self.performance)
        self._occluders = body_capsules(self.performance)
        self._joints = self.performance.joint_positions()
        F = self.performance.n_frames
        first = F // 2 if frame is None else check_int("frame", frame, low=0, high=F - 1)
        self.seed = check_int("seed", seed, low=0)
        centre = self.markers.reshape(-1, 3).mean(axis=0)
        self.viewer = Viewer3D(width=width, height=height, target=centre,
                               camera_position=centre + np.array([3.6, 2.6, 4.6]),
                               grid_size=12.0, axes_size=0.4)
        self.drawing = SkeletonDrawing(self.viewer, self.performance.skeleton, "performer",
                                       joint_radius=0.03, bone_radius=0.015)
        M = self.markers.shape[1]
        self.true_points = self.viewer.add(p3.Points(
            points_geometry(self.markers[first]),
            p3.PointsMaterial(color=GRAY, size=0.06), name="markers-true"))
        self.seen_points = self.viewer.add(p3.Points(
            points_geometry(np.zeros((M, 3))),
            p3.PointsMaterial(color=RED, size=0.09), name="markers-seen"))
        self.frusta = self.viewer.add(p3.LineSegments(
            points_geometry(np.zeros((2, 3))), p3.LineBasicMaterial(color=STEEL_BLUE),
            name="camera-frusta"))
        self.cameras_slider = slider("cameras", check_int("cameras", cameras, low=2, high=8),
                                     2, 8, 1, "anima-stage-cameras", width="300px")
        noise = check_in_range("pixel_noise", pixel_noise, 0.0, 5.0).item()
        self.noise_slider = slider("pixel noise (px)", noise, 0.0, 5.0, 0.1,
                                   "anima-stage-noise", width="300px")
        self.frame_slider = slider("frame", first, 0, F - 1, 1, "anima-stage-frame",
                                   width="300px")
        self.occlusion_box = ipw.Checkbox(value=bool(occlusion), indent=False,
                                          description="the body hides markers")
        self.occlusion_box.add_class("anima-stage-occlusion")
        self.readout = ipw.HTML()
        self.readout.add_class("anima-stage-readout")
        self._start([self.viewer.widget],
                    [self.cameras_slider, self.noise_slider, self.frame_slider,
                     self.occlusion_box], throttle=0.1, below=[self.readout],
                    css_class="anima-capture-stage")

    # -- the core call and the view ------------------------------------------------------------
    def compute(self) -> dict[str, Any]:
        """The frame shown and the take (every fourth frame), filmed and triangulated."""
        f = int(self.frame_slider.value)
        n, noise = int(self.cameras_slider.value), float(self.noise_slider.value)
        segments, radii = self._occluders
        hide = bool(self.occlusion_box.value)
        shown = capture(self.markers[f:f + 1], n, noise, np.random.default_rng(self.seed + f),
                        (segments[f:f + 1], radii) if hide else None)
        cams = shown.cameras
        take = capture(self.markers[::_TAKE_STEP], n, noise, np.random.default_rng(self.seed),
                       (segments[::_TAKE_STEP], radii) if hide else None, cameras=cams)
        return {"frame": f, "shown": shown, "take": take, "cameras": cams}

    def show(self, state: dict[str, Any]) -> None:
        f, shown = state["frame"], state["shown"]
        self.drawing.set_positions(self._joints[f])
        self.true_points.geometry.attributes["position"].array = np.asarray(
            self.markers[f], dtype=np.float32)
        seen = np.where(shown.valid[0][:, None], shown.points[0], PARKED)
        self.seen_points.geometry.attributes["position"].array = seen.astype(np.float32)
        corners = [frustum(c, 0.8) for c in state["cameras"]]
        lines = np.concatenate([c[_FRUSTUM_EDGES].reshape(-1, 3) for c in corners])
        self.frusta.geometry = points_geometry(lines)
        self.readout.value = self._readout(state)

    def _readout(self, state: dict[str, Any]) -> str:
        shown, take = state["shown"], state["take"]
        M = shown.valid.shape[1]
        lost = M - int(shown.valid[0].sum())
        return (f"<div style='font-size:12px'>frame {state['frame']}: <b>{M - lost}</b> of {M} "
                f"markers recovered ({lost} seen by fewer than two cameras), RMS error "
                f"<b>{1000 * shown.rms:.1f} mm</b>. Whole take ({len(state['cameras'])} cameras, "
                f"every {_TAKE_STEP}th frame): {100 * take.recovered:.1f} % of marker-frames "
                f"recovered, RMS error <b>{1000 * take.rms:.1f} mm</b>.</div>")


def show_capture_stage(**options) -> CaptureStageLab:
    """One call: a :class:`CaptureStageLab` (see its parameters)."""
    return CaptureStageLab(**options)
