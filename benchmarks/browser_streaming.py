"""The naive baseline of ``bench_browser_fps.py``: stream every frame from a kernel timer.

This is how the flock and particle views first played (and what a first version of any
kernel-driven animation does): a kernel ``asyncio`` timer writes the next frame's whole vertex
buffer into a pythreejs geometry every 1/fps seconds, and the browser uploads and draws it.
It is kept here only to be measured against; the chapters use skinning and flipbooks.
"""

from __future__ import annotations

import asyncio

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from sandbox.rotations import matrix_from_quat
from widgets.base.viewer import Viewer3D
from widgets.flock_views import cone_geometry
from widgets.particle_views import color_buffer


class Streamer(ipw.VBox):
    """A viewer, Play and Pause, and a kernel timer that ships ``frames[k]`` into ``target``."""

    def __init__(self, viewer: Viewer3D, write, n_frames: int, fps: float = 30.0) -> None:
        super().__init__()
        self.write, self.n_frames, self.fps = write, n_frames, fps
        self.frame, self.sent, self._task = 0, 0, None
        play = ipw.Button(description="Play")
        play.add_class("anima-play")
        pause = ipw.Button(description="Pause")
        pause.add_class("anima-pause")
        play.on_click(lambda _b: self.play())
        pause.on_click(lambda _b: self.pause())
        self.children = [viewer.widget, ipw.HBox([play, pause])]
        self.add_class("anima-stream")

    def play(self) -> None:
        if self._task is None:
            self._task = asyncio.ensure_future(self._run())

    def pause(self) -> None:
        if self._task is not None:
            self._task.cancel()
            self._task = None

    async def _run(self) -> None:
        loop = asyncio.get_running_loop()
        due = loop.time()
        while True:
            self.frame = (self.frame + 1) % self.n_frames
            self.write(self.frame)
            self.sent += 1
            due += 1.0 / self.fps
            await asyncio.sleep(max(0.0, due - loop.time()))


def stream_flock(clip, viewer_kwargs: dict, cone=(0.6, 0.18)) -> Streamer:
    """Stream posed cone vertices (5 n, 3) float32 per frame into one mesh."""
    viewer = Viewer3D(**viewer_kwargs)
    n = clip.positions.shape[1]
    geometry = cone_geometry(n, *cone)
    local = geometry.attributes["position"].array[:5].astype(float)
    q = clip.quaternions
    R = matrix_from_quat(q.reshape(-1, 4)).reshape(q.shape[:2] + (3, 3))
    posed = clip.positions[:, :, None, :] + np.einsum("mnij,kj->mnki", R, local)
    frames = np.ascontiguousarray(posed.reshape(len(clip.t), 5 * n, 3), dtype=np.float32)
    mesh = viewer.add(p3.Mesh(p3.BufferGeometry(index=geometry.index, attributes={
        "position": p3.BufferAttribute(frames[0])}),
        p3.MeshPhongMaterial(color="#2f5fa0", flatShading=True, side="DoubleSide"),
        name="streamed", frustumCulled=False))

    def write(k):
        mesh.geometry.attributes["position"].array = frames[k]
    return Streamer(viewer, write, len(clip.t))


def stream_particles(clip, viewer_kwargs: dict, size: float = 0.07,
                     fps: float = 30.0) -> Streamer:
    """Stream positions (capacity, 3) float32 and uint8 colours per frame into one cloud."""
    viewer = Viewer3D(**viewer_kwargs)
    parked = np.float32(1e4)
    positions = np.where(clip.alive[..., None], clip.positions, parked).astype(np.float32)
    colors = color_buffer(clip.colors)
    points = viewer.add(p3.Points(p3.BufferGeometry(attributes={
        "position": p3.BufferAttribute(positions[0]),
        "color": p3.BufferAttribute(colors[0], normalized=True)}),
        p3.PointsMaterial(size=size, vertexColors="VertexColors"), name="streamed",
        frustumCulled=False))

    def write(k):
        with points.geometry.hold_sync():
            points.geometry.attributes["position"].array = positions[k]
            points.geometry.attributes["color"].array = colors[k]
    return Streamer(viewer, write, len(clip.t), fps)
