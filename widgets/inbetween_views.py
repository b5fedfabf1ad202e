"""How the in-between frames are made (§17.1.3): along arcs or straight lines, and pose to
pose (keys, then interpolation) or straight ahead (each frame from the one before).

:class:`ArcsView` moves two heads between the same two poses, one on a straight line and
one dipping on an arc, both timed by the same ease-in/ease-out along their own arc length
(:func:`sandbox.motion.distance_time.reparameterize`). :class:`PoseToPoseView` sends one ball
through key poses by interpolation (:class:`sandbox.keyframing.track.Track`) and another frame
after frame, a damped spring chasing the next pose
(:func:`sandbox.principles.follow_through.spring_chain` with one mass): lively, but it reaches
the poses late and overshoots them.

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np

from sandbox.keyframing import Track
from sandbox.motion import ArcLengthTable, EaseInOut, reparameterize
from sandbox.principles import spring_chain
from sandbox.rotations import quat_from_axis_angle

from .base.controls import slider
from .base.lab import ClipView
from .base.style import BLUE, INK, SLATE, VERMILION
from .base.view_parts import (
    caption,
    colored_mesh,
    head_group,
    label_sprite,
    points_object,
    polyline_object,
    sample_times,
    set_points,
)
from .base.viewer import Viewer3D
from .principles_views import FPS, Y_AXIS

__all__ = ["ArcsView", "PoseToPoseView"]


class ArcsView(ClipView):
    """The same head move on a straight line (top) and on a dipping arc (bottom).

    Both heads go from the left pose to the right one and back, turning to face where they
    go, with the same ease-in/ease-out (raised-cosine speed ramps over 40 % of the move at
    each end) along their own path. The arc is a Catmull-Rom curve through the two poses
    and a middle point ``dip`` lower; with ``dip`` = 0 both paths are the same line.

    Attributes
    ----------
    dip, move_time : ipywidgets.FloatSlider
    heads, paths : dict
        ``"straight"`` and ``"arc"``: the head groups and the drawn paths.
    state : dict
        ``t`` (m,), ``p`` {"straight", "arc"} (m, 3), ``yaw`` (m,), ``length`` {...},
        ``duration``.

    Taught in: chapters/01_principles.ipynb
    """

    ROWS = {"straight": 2.15, "arc": 0.95}
    X0, X1, TURN = -1.7, 1.7, np.deg2rad(50.0)
    HOLD = 0.45

    def __init__(self, dip: float = 0.45, move_time: float = 1.2, autoplay: bool = False,
                 width: int = 720, height: int = 380) -> None:
        super().__init__()
        self.dip = slider("arc dip (m)", dip, 0.0, 0.6, 0.01, "anima-arcs-dip")
        self.move_time = slider("move time (s)", move_time, 0.4, 3.0, 0.05,
                                      "anima-arcs-time")
        viewer = Viewer3D(width, height, camera_position=(0.0, 1.55, 4.5), target=(0.0, 1.35, 0.0),
                          grid_size=6.0, grid_divisions=12, axes_size=0.0)
        self.heads, self.paths = {}, {}
        for name, color, text in (("straight", SLATE, "straight line"),
                                  ("arc", VERMILION, "arc")):
            y = self.ROWS[name]
            self.heads[name] = viewer.add(head_group(f"arcs-head-{name}", (self.X0, y, 0.0), 0.3))
            self.paths[name] = viewer.add(polyline_object(f"arcs-path-{name}", np.zeros((2, 3)),
                                                          color))
            viewer.add(label_sprite(f"arcs-label-{name}", text, (0.0, y + 0.45, 0.0), color,
                                    height=0.17))
        self._start_clip(viewer, [self.dip, self.move_time], autoplay=autoplay,
                    css_class="anima-arcs-view", below=[caption(
                        "Same poses, same timing: natural moves follow arcs (a head dips as it "
                        "turns); the straight line reads as mechanical.")])

    def path(self, name: str) -> Track:
        """The path of row ``name`` as a Track in its own parameter u in [0, 2]."""
        y = self.ROWS[name]
        a, b = [self.X0, y, 0.0], [self.X1, y, 0.0]
        if name == "straight":
            return Track([0.0, 2.0], [a, b], interpolation="linear")
        middle = [0.5 * (self.X0 + self.X1), y - self.dip.value, 0.0]
        return Track([0.0, 1.0, 2.0], [a, middle, b], interpolation="catmull-rom")

    def compute(self) -> dict:
        move = self.move_time.value
        total = 2 * (self.HOLD + move)
        t = sample_times(total, FPS)
        back = self.HOLD + move + self.HOLD
        p, length, progress = {}, {}, None
        for name in self.ROWS:
            curve = self.path(name)
            table = ArcLengthTable(curve, 0.0, 2.0, samples=400)
            go = EaseInOut(table.length, move, 0.4, 0.4, profile="sine", start=self.HOLD)
            come = EaseInOut(table.length, move, 0.4, 0.4, profile="sine", start=back)
            # there and back: the distance covered going, minus the distance covered returning
            motion = reparameterize(curve, lambda t, go=go, come=come:
                                    go(t) - come(t), table)
            p[name], length[name] = motion(t), table.length
            progress = (go(t) - come(t)) / table.length
        yaw = -self.TURN + 2 * self.TURN * progress  # face where the move is going
        return {"t": t, "p": p, "yaw": yaw, "length": length, "duration": total}

    def tracks(self, state: dict) -> dict:
        t = state["t"]
        Q = quat_from_axis_angle(Y_AXIS, state["yaw"])  # turning about +y
        return {self.heads[name]: {"position": (t, state["p"][name]), "quaternion": (t, Q)}
                for name in self.heads}

    def redraw(self, state: dict) -> None:
        for name in self.paths:
            curve = self.path(name)
            set_points(self.paths[name], curve(np.linspace(0.0, 2.0, 81)))


class PoseToPoseView(ClipView):
    """Pose to pose against straight ahead, through the same five key poses.

    Bottom: pose to pose, a Catmull-Rom :class:`~sandbox.keyframing.track.Track` through the poses:
    the ball is on each pose at its key time. Top: straight ahead, each frame computed
    from the previous one by a damped spring pulling the ball toward the next pose (one
    mass of :func:`sandbox.principles.follow_through.spring_chain`, driven by the poses held in
    turn). It
    moves freely but reaches each pose late, if at all. Dots: the poses; rings of small
    dots: where each ball is at the key times.

    Attributes
    ----------
    stiffness, damping_ratio : ipywidgets.FloatSlider
    state : dict
        ``t`` (m,), ``p`` {"pose", "straight"} (m, 3), ``misses`` {...} (5,) distances from
        the poses at the key times, ``duration``.

    Taught in: chapters/01_principles.ipynb
    """

    KEY_TIMES = 0.3 + np.arange(5.0)          # s
    POSES = np.array([[-2.0, 0.3, 0.0], [-1.0, 1.3, 0.0], [0.0, 0.3, 0.0], [1.0, 1.3, 0.0],
                      [2.0, 0.3, 0.0]])
    ROWS = {"pose": 0.0, "straight": 1.55}    # vertical offsets of the two rows
    TAIL, MASS = 1.2, 1.0

    def __init__(self, stiffness: float = 12.0, damping_ratio: float = 0.4,
                 autoplay: bool = False, width: int = 720, height: int = 420) -> None:
        super().__init__()
        self.stiffness = slider("straight ahead: spring k (N/m)", stiffness, 4.0, 80.0, 1.0,
                                      "anima-pose-stiffness", readout_format=".0f")
        self.damping_ratio = slider("damping ratio", damping_ratio, 0.1, 1.5, 0.05,
                                          "anima-pose-damping")
        viewer = Viewer3D(width, height, camera_position=(0.0, 1.7, 6.0), target=(0.0, 1.6, 0.0),
                          grid_size=6.0, grid_divisions=12, axes_size=0.0)
        self.balls, self.paths, self.at_keys = {}, {}, {}
        for name, color, text in (("pose", BLUE, "pose to pose"),
                                  ("straight", VERMILION, "straight ahead")):
            dy = np.array([0.0, self.ROWS[name], 0.0])
            self.balls[name] = viewer.add(colored_mesh("sphere", f"pose-{name}-ball", 0.15, color))
            self.paths[name] = viewer.add(polyline_object(f"pose-{name}-path", np.zeros((2, 3)),
                                                          color))
            viewer.add(points_object(f"pose-{name}-keys", self.POSES + dy, INK, 0.16))
            self.at_keys[name] = viewer.add(points_object(f"pose-{name}-at-keys",
                                                          self.POSES + dy, color, 0.1))
            viewer.add(label_sprite(f"pose-{name}-label", text, (-2.95, 0.65 + dy[1], 0.0), color,
                                    height=0.17))
        self.readout = ipw.HTML()
        self.readout.add_class("anima-pose-readout")
        self._start_clip(viewer, [self.stiffness, self.damping_ratio], autoplay=autoplay,
                    css_class="anima-pose-view", below=[self.readout])

    def compute(self) -> dict:
        total = self.KEY_TIMES[-1] + self.TAIL
        t = sample_times(total, FPS)
        pose = Track(self.KEY_TIMES, self.POSES, interpolation="catmull-rom")
        # the pose the straight-ahead animator is heading for: the next one, held in turn
        heading = Track(np.concatenate([[0.0], self.KEY_TIMES]),
                        np.concatenate([self.POSES[:1], self.POSES[1:], self.POSES[-1:]]),
                        interpolation="step")
        sub = 4
        t_sim = np.arange((t.shape[0] - 1) * sub + 1) * (1 / FPS / sub)
        k = self.stiffness.value
        c = self.damping_ratio.value * 2 * np.sqrt(k * self.MASS)
        # as air drag -c v the damping acts in every direction (a spring's own damping acts
        # only along it, and the ball would orbit the pose): an oscillator damped at the ratio
        # c / (2 sqrt(k m))
        chased = spring_chain(heading(t_sim), 1 / FPS / sub, n_masses=1, rest_length=1e-6,
                              stiffness=k, damping=0.0, mass=self.MASS, drag=c,
                              gravity=(0.0, 0.0, 0.0), direction=(1.0, 0.0, 0.0))[::sub, 1]
        p = {"pose": pose(t), "straight": chased}
        key_frames = np.rint(self.KEY_TIMES * FPS).astype(int)
        misses = {name: np.linalg.norm(p[name][key_frames] - self.POSES, axis=1) for name in p}
        # the first pose is where both start: the spring sits on it until the first key
        return {"t": t, "p": p, "misses": misses, "key_frames": key_frames, "duration": total}

    def tracks(self, state: dict) -> dict:
        t = state["t"]
        return {self.balls[name]: {"position": (t, state["p"][name] + [0.0, self.ROWS[name], 0.0])}
                for name in self.balls}

    def redraw(self, state: dict) -> None:
        for name in self.balls:
            shifted = state["p"][name] + [0.0, self.ROWS[name], 0.0]
            set_points(self.paths[name], shifted)
            set_points(self.at_keys[name], shifted[state["key_frames"]])
        miss = state["misses"]
        self.readout.value = (
            "<span style='font-size:13px'>distance from the poses at the key times: pose to pose "
            f"<b>{miss['pose'].max():.3f}</b> m at most; straight ahead up to "
            f"<b>{miss['straight'].max():.2f}</b> m</span>")
