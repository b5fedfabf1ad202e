"""The keyframing lab: a key editor beside a 3D preview of an object following the keys.

Editing a key (mouse or TCB slider) rebuilds the track in the core and sends the new path,
the key marks and, while paused, the ball's position at once: a few small messages, so the
3D view follows a slider drag as fast as the figure. The playback clip (many widget models
to replace) is rebuilt once the edits settle (:data:`CLIP_SETTLE` seconds after the last
one) or when Play is pressed; playback itself runs in the browser
(:class:`widgets.base.playback.ClipPlayer`).
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from sandbox.keyframing import Track

from .base.convert import float32_array
from .base.playback import ClipPlayer
from .base.style import BLUE, RUST
from .base.throttle import Debounce
from .base.viewer import Viewer3D, make_mesh, points_geometry
from .key_editor import KeyEditor

__all__ = ["KeyframeLab", "keyframe_lab"]

PATH_SAMPLES = 241  # fixed, so an edit rewrites the path's buffer in place
#: Quiet time after the last edit before the playback clip is rebuilt (s).
CLIP_SETTLE = 0.25


class KeyframeLab(ipw.VBox):
    """Key editor (left) and 3D preview (right) for a position track of shape (n, 3).

    Parameters
    ----------
    track : Track
        A vector track with values (n, 3): positions in scene units, y up.
    fps : float
        Samples per second shipped to the browser for playback and the drawn path.
    autoplay : bool
        Start playing when the 3D view appears.

    Attributes
    ----------
    editor : KeyEditor
    viewer : Viewer3D
    player : ClipPlayer
    path, key_points : pythreejs objects drawn in the scene

    Taught in: chapters/02_keyframing.ipynb
    """

    def __init__(self, track: Track, fps: float = 60.0, autoplay: bool = False,
                 width: int = 480, height: int = 380) -> None:
        if not isinstance(track, Track) or track.dim != 3:
            got = type(track).__name__ if not isinstance(track, Track) else f"dim={track.dim}"
            raise ValueError(f"`track` must be a Track with values of shape (n, 3); got {got}")
        super().__init__()
        self.fps = float(fps)
        self.editor = KeyEditor(track, figsize=(5.6, 4.4))
        self.editor.component.value = 1  # height reads best on a curve
        self.viewer = Viewer3D(width=width, height=height, camera_position=(4.5, 3.5, 6.0),
                               target=(0.0, 0.8, 0.0))
        self.ball = self.viewer.add(make_mesh("sphere", "ball", size=0.22))
        t, p = track.sample(self.fps)
        self.path = p3.Line(geometry=points_geometry(self._path_points(track)),
                            material=p3.LineBasicMaterial(color=BLUE), name="path")
        self.key_points = p3.Points(geometry=points_geometry(track.keys.values),
                                    material=p3.PointsMaterial(color=RUST, size=0.3), name="keys")
        self.viewer.add(self.path)
        self.viewer.add(self.key_points)
        self.player = ClipPlayer(self.viewer, {self.ball: {"position": (t - t[0], p)}},
                                 autoplay=autoplay)
        self._rebuild_clip = Debounce(self._ship_clip, CLIP_SETTLE)
        self.editor.observe(self._on_track, "track")
        self.player.play_button.on_click(lambda _button: self._rebuild_clip.flush())
        # side by side when the notebook is wide enough, stacked otherwise
        self.children = [ipw.HBox([self.editor, self.player.widget],
                                  layout=ipw.Layout(flex_flow="row wrap", align_items="flex-start"))]
        self.add_class("anima-keyframe-lab")

    @staticmethod
    def _path_points(track: Track) -> np.ndarray:
        return track(np.linspace(track.start, track.end, PATH_SAMPLES))

    def _on_track(self, change) -> None:
        """Send the edited path and key marks first (what the eye checks), then the clip."""
        track: Track = change["new"]
        with self.editor.message.catching():
            path = self.path.geometry.attributes["position"]
            path.array = float32_array("p", self._path_points(track), ndim=2, last_axis=3)
            keys = float32_array("keys", track.keys.values, ndim=2, last_axis=3)
            marks = self.key_points.geometry.attributes["position"]
            if marks.array.shape == keys.shape:
                marks.array = keys
            else:  # a key was added or deleted: a buffer of another size
                self.key_points.geometry = points_geometry(keys)
            if not self.player.playing:  # the paused ball, where the new clip will put it
                t = min(track.start + float(self.player.time_slider.value), track.end)
                where = tuple(float(x) for x in track(t))
                if tuple(self.ball.position) == where:
                    self.ball.send_state("position")  # the browser's copy may have moved
                else:
                    self.ball.position = where
            self._rebuild_clip(track)

    def _ship_clip(self, track: Track) -> None:
        with self.editor.message.catching():
            t, p = track.sample(self.fps)
            self.player.set_tracks({self.ball: {"position": (t - t[0], p)}})


def keyframe_lab(times, positions, **kwargs) -> KeyframeLab:
    """One call: a :class:`KeyframeLab` for position keys ``positions`` (n, 3) at ``times`` (n,)."""
    track_options = {k: kwargs.pop(k) for k in ("interpolation", "tension", "continuity", "bias")
                     if k in kwargs}
    return KeyframeLab(Track(times, positions, **track_options), **kwargs)
