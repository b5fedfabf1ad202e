"""The keyframing lab: a key editor beside a 3D preview of an object following the keys.

Editing a key (mouse or TCB slider) rebuilds the track in the core and sends the new path,
the key marks and, while paused, the ball's position at once: a few small messages, so the
3D view follows a slider drag as fast as the figure. The playback clip (many widget models
to replace) is rebuilt once the edits settle (:data:`CLIP_SETTLE` seconds after the last
one) or when Play is pressed; playback itself runs in the browser
(:class:`widgets.base.playback.ClipPlayer`). The lab is a :class:`~widgets.base.lab.Lab`
whose one control is the key editor.

Taught in: chapters/02_keyframing.ipynb
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from sandbox.keyframing import Track

from .base.convert import float32_array
from .base.lab import Lab
from .base.playback import ClipPlayer
from .base.style import BLUE, RUST
from .base.throttle import Debounce
from .base.viewer import Viewer3D, make_mesh, points_geometry
from .key_editor import KeyEditor

__all__ = ["KeyframeLab", "keyframe_lab"]

PATH_SAMPLES = 241  # fixed, so an edit rewrites the path's buffer in place
#: Quiet time after the last edit before the playback clip is rebuilt (s).
CLIP_SETTLE = 0.25


class KeyframeLab(Lab):
    """Key editor (left) and 3D preview (right) for a position track of shape (n, 3).

    The editor is the lab's control: each edit (its ``track`` trait) samples the new track
    (:meth:`compute`) and writes the path, the key marks and the paused ball (:meth:`show`);
    the playback clip follows once the edits settle (:data:`CLIP_SETTLE`) or on Play.

    Parameters
    ----------
    track : Track
        A vector track with values (n, 3): positions in scene units, y up.
    fps : float
        Samples per second shipped to the browser for playback and the drawn path.
    autoplay : bool
        Start playing when the 3D view appears.
    width, height : int
        Size of the 3D view in pixels.

    Attributes
    ----------
    editor : KeyEditor
    viewer : Viewer3D
    player : ClipPlayer
    path, key_points, ball : pythreejs objects drawn in the scene
    state : dict
        The shown ``track``, its ``path`` (PATH_SAMPLES, 3) and ``keys`` (n, 3) as float32,
        and where the paused ``ball`` is (None while playing).
    message : MessageLine
        Where a failure to draw the edited track shows (refused edits show in the editor's).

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
        self.path = p3.Line(geometry=points_geometry(self._path_points(track)),
                            material=p3.LineBasicMaterial(color=BLUE), name="path")
        self.key_points = p3.Points(geometry=points_geometry(track.keys.values),
                                    material=p3.PointsMaterial(color=RUST, size=0.3), name="keys")
        self.viewer.add(self.path)
        self.viewer.add(self.key_points)
        self.player = ClipPlayer(self.viewer, self.clip_tracks(track), autoplay=autoplay)
        self._rebuild_clip = Debounce(self._ship_clip, CLIP_SETTLE)
        self.player.play_button.on_click(lambda _button: self._rebuild_clip.flush())
        self.editor.observe(lambda _change: self.update(), "track")  # the editor throttles
        # side by side when the notebook is wide enough, stacked otherwise
        self._start([ipw.HBox([self.editor, self.player.widget], layout=ipw.Layout(
            flex_flow="row wrap", align_items="flex-start"))], [], watch=[],
            css_class="anima-keyframe-lab")

    @staticmethod
    def _path_points(track: Track) -> np.ndarray:
        return track(np.linspace(track.start, track.end, PATH_SAMPLES))

    def compute(self) -> dict:
        """The editor's track sampled for the path, its keys, and the paused ball's place
        (where the new clip will put it at the player's time)."""
        track: Track = self.editor.track
        ball = None
        if not self.player.playing:
            t = min(track.start + float(self.player.time_slider.value), track.end)
            ball = tuple(float(x) for x in track(t))
        return dict(track=track,
                    path=float32_array("p", self._path_points(track), ndim=2, last_axis=3),
                    keys=float32_array("keys", track.keys.values, ndim=2, last_axis=3),
                    ball=ball)

    def show(self, state: dict) -> None:
        """Send the path and key marks first (what the eye checks), then the ball; the clip
        is rebuilt once the edits settle."""
        self.path.geometry.attributes["position"].array = state["path"]
        marks = self.key_points.geometry.attributes["position"]
        if marks.array.shape == state["keys"].shape:
            marks.array = state["keys"]
        else:  # a key was added or deleted: a buffer of another size
            self.key_points.geometry = points_geometry(state["keys"])
        if state["ball"] is not None:
            if tuple(self.ball.position) == state["ball"]:
                self.ball.send_state("position")  # the browser's copy may have moved
            else:
                self.ball.position = state["ball"]
        if self.state is not None:  # the player was built with the first state's clip
            self._rebuild_clip(state["track"])

    def clip_tracks(self, track: Track) -> dict:
        """The ball's ClipPlayer track: ``track`` sampled at :attr:`fps`, from time 0."""
        t, p = track.sample(self.fps)
        return {self.ball: {"position": (t - t[0], p)}}

    def _ship_clip(self, track: Track) -> None:
        with self.message.catching():
            self.player.set_tracks(self.clip_tracks(track))


def keyframe_lab(times, positions, **kwargs) -> KeyframeLab:
    """One call: a :class:`KeyframeLab` for position keys ``positions`` (n, 3) at ``times`` (n,)."""
    track_options = {k: kwargs.pop(k) for k in ("interpolation", "tension", "continuity", "bias")
                     if k in kwargs}
    return KeyframeLab(Track(times, positions, **track_options), **kwargs)
