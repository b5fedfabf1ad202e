"""Play a precomputed clip in the browser: three.js keyframe tracks run by an AnimationMixer.

The core samples the motion (positions, scalar-first quaternions, scales, opacities at
times ``t``); :class:`ClipPlayer` ships those samples to the browser once, as three.js
``VectorKeyframeTrack`` / ``QuaternionKeyframeTrack`` / ``NumberKeyframeTrack`` objects in
one ``AnimationClip``, and three.js interpolates between them at the display's frame rate.
The kernel is involved only when a control is used (one message per press or scrub step),
never per frame.

The player waits for a view of the renderer before it starts, links the scrubber to the
action's time in the browser, and draws a paused frame with one play+pause pair; why, with
what was measured in pythreejs 2.4.2, is in docs/design-notes/widgets-base.md.
"""

from __future__ import annotations

import asyncio
import math
import time as _time
from collections.abc import Mapping
from typing import Any

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.checks import (
    as_finite_array,
    check_choice,
    check_in_range,
    check_positive,
    check_strictly_increasing,
)

from .controls import slider
from .convert import float32_array, threejs_quat_from_quat
from .messages import MessageLine
from .viewer import Viewer3D, check_object_name

__all__ = ["CLIP_INTERPOLATIONS", "PROPERTIES", "ClipPlayer", "keyframe_tracks", "play_clip"]

#: Animatable properties and the length of one sample.
PROPERTIES = {"position": 3, "scale": 3, "quaternion": 4, "opacity": 1}
#: Interpolation names and the three.js modes they map to.
CLIP_INTERPOLATIONS = {"linear": "InterpolateLinear", "step": "InterpolateDiscrete"}
_UNIT_TOLERANCE = 1e-3

Tracks = Mapping[Any, Mapping[str, tuple[npt.ArrayLike, npt.ArrayLike]]]


def _check_sampled(label: str, prop: str, pair: Any) -> tuple[np.ndarray, np.ndarray]:
    """Validate one ``(times, values)`` pair; return float64 arrays (times (m,), values)."""
    if not isinstance(pair, (tuple, list)) or len(pair) != 2:
        raise ValueError(f"`{label}` must be a pair (times, values); got {type(pair).__name__}")
    times = as_finite_array(f"{label} times", pair[0], ndim=1)
    if times.size == 0:
        raise ValueError(f"`{label} times` must hold at least one time; got none")
    check_strictly_increasing(f"{label} times", times)
    if times[0] < 0:
        raise ValueError(f"`{label} times` must be non-negative (seconds); got {times[0]:g} at index 0")
    width = PROPERTIES[prop]
    if width == 1:
        values = as_finite_array(f"{label} values", pair[1], ndim=1)
        check_in_range(f"{label} values", values, 0.0, 1.0)
        shape = f"({times.size},)"
    else:
        values = as_finite_array(f"{label} values", pair[1], ndim=2, last_axis=width)
        shape = f"({times.size}, {width})"
    if values.shape[0] != times.size:
        raise ValueError(
            f"`{label} values` must have one sample per time, shape {shape}; "
            f"got shape {values.shape}"
        )
    if prop == "quaternion":
        norms = np.linalg.norm(values, axis=1)
        bad = np.flatnonzero(np.abs(norms - 1.0) > _UNIT_TOLERANCE)
        if bad.size:
            i = int(bad[0])
            raise ValueError(
                f"`{label} values` must be unit quaternions [s, x, y, z]; "
                f"got norm {norms[i]:g} at index {i}"
            )
    return times, values


def keyframe_tracks(
    viewer: Viewer3D, tracks: Tracks, interpolation: str = "linear"
) -> tuple[list[p3.KeyframeTrack], float]:
    """Validate sampled motion and turn it into pythreejs keyframe tracks.

    Parameters
    ----------
    viewer : Viewer3D
        The scene the tracks animate. Objects given as pythreejs objects that are not in
        it yet are added.
    tracks : mapping
        ``{object_or_name: {property: (times, values)}}``. ``property`` is one of
        ``"position"`` (values shape (m, 3)), ``"scale"`` (m, 3), ``"quaternion"``
        (m, 4), unit quaternions ``[s, x, y, z]`` scalar-first, converted here to three.js
        order) or ``"opacity"`` ((m,) in [0, 1]; meshes only). ``times`` has shape (m,),
        seconds, non-negative and strictly increasing.
    interpolation : {"linear", "step"}, optional
        Between samples: linear (slerp for quaternions) or hold the previous sample.

    Returns
    -------
    tracks : list of pythreejs.KeyframeTrack
        Named ``"<object name>.<property>"`` (``"<name>.material.opacity"``), with float32
        ``times`` (m,) and ``values`` (m, d) or (m,).
    end : float
        The latest key time over all tracks (s).

    Raises
    ------
    ValueError
        On an unknown object, property or interpolation, or malformed samples.
    """
    if not isinstance(viewer, Viewer3D):
        raise ValueError(f"`viewer` must be a widgets.base.viewer.Viewer3D; got {type(viewer).__name__}")
    mode = CLIP_INTERPOLATIONS[check_choice("interpolation", interpolation, tuple(CLIP_INTERPOLATIONS))]
    if not isinstance(tracks, Mapping) or not tracks:
        raise ValueError(
            "`tracks` must be a non-empty mapping {object or name: {property: (times, values)}}; "
            f"got {tracks!r:.80}"
        )
    made: list[p3.KeyframeTrack] = []
    end = 0.0
    for key, props in tracks.items():
        if isinstance(key, str):
            obj = viewer.get(key)
        elif isinstance(key, p3.Object3D):
            check_object_name(key.name)
            obj = key if key in viewer else viewer.add(key)
        else:
            raise ValueError(
                f"`tracks` keys must be pythreejs objects or object names; got {type(key).__name__}"
            )
        if not isinstance(props, Mapping) or not props:
            raise ValueError(
                f"`tracks[{obj.name!r}]` must be a non-empty mapping {{property: (times, values)}}; "
                f"got {props!r:.80}"
            )
        for prop, pair in props.items():
            check_choice(f"tracks[{obj.name!r}] property", prop, tuple(PROPERTIES))
            label = f"tracks[{obj.name!r}][{prop!r}]"
            times, values = _check_sampled(label, prop, pair)
            end = max(end, float(times[-1]))
            t32 = float32_array(label, times)
            if prop == "quaternion":
                v32 = float32_array(label, threejs_quat_from_quat(values))
                made.append(p3.QuaternionKeyframeTrack(
                    name=f"{obj.name}.quaternion", times=t32, values=v32, interpolation=mode))
            elif prop == "opacity":
                material = getattr(obj, "material", None)
                if not isinstance(material, p3.Material):
                    raise ValueError(
                        f"`{label}` needs a mesh with one material; {obj.name!r} is a "
                        f"{type(obj).__name__}"
                    )
                material.transparent = True  # opacity below 1 only shows on transparent ones
                made.append(p3.NumberKeyframeTrack(
                    name=f"{obj.name}.material.opacity", times=t32,
                    values=float32_array(label, values), interpolation=mode))
            else:
                made.append(p3.VectorKeyframeTrack(
                    name=f"{obj.name}.{prop}", times=t32,
                    values=float32_array(label, values), interpolation=mode))
    return made, end


class ClipPlayer:
    """Play sampled motion in the browser with play, pause, loop and a timeline scrubber.

    Parameters
    ----------
    viewer : Viewer3D
        The scene holding the animated objects.
    tracks : mapping
        ``{object_or_name: {property: (times, values)}}``, see :func:`keyframe_tracks`:
        ``"position"``/``"scale"`` (m, 3), ``"quaternion"`` (m, 4) unit ``[s, x, y, z]``,
        ``"opacity"`` (m,); ``times`` (m,) seconds, strictly increasing.
    duration : float, optional
        Clip length in seconds (default: the last key time). Looping wraps at it.
    loop : bool, optional
        Start with looping on (otherwise the clip stops on its last frame).
    autoplay : bool, optional
        Start playing as soon as the browser shows the renderer.
    interpolation : {"linear", "step"}, optional
        How three.js fills in between samples.
    time_step : float, optional
        Step of the scrubber in seconds (default 0.01 s, finer for clips under 0.5 s).

    Attributes
    ----------
    widget : ipywidgets.VBox
        Renderer, controls and message line; the player displays as this.
    play_button, pause_button : ipywidgets.Button
    loop_toggle : ipywidgets.ToggleButton
    time_slider : ipywidgets.FloatSlider
        The scrubber, ``jslink``-ed to ``action.time``.
    message : widgets.base.messages.MessageLine
    mixer : pythreejs.AnimationMixer
    clip : pythreejs.AnimationClip
    action : pythreejs.AnimationAction
    tracks : tuple of pythreejs.KeyframeTrack
        What was shipped (float32 ``times`` and ``values``, quaternions in three.js order).
    duration : float
    interpolation : str
    playing : bool
        Whether the kernel last asked the browser to play.

    Examples
    --------
    >>> import numpy as np
    >>> from widgets.base.viewer import Viewer3D, make_mesh
    >>> viewer = Viewer3D()
    >>> t = np.linspace(0.0, 2.0, 21)
    >>> p = np.stack([np.cos(np.pi * t), 0.3 + 0 * t, np.sin(np.pi * t)], axis=1)
    >>> player = ClipPlayer(viewer, {make_mesh("sphere", "ball"): {"position": (t, p)}})
    >>> player.duration, [track.name for track in player.tracks]
    (2.0, ['ball.position'])
    """

    def __init__(
        self,
        viewer: Viewer3D,
        tracks: Tracks,
        duration: float | None = None,
        *,
        loop: bool = True,
        autoplay: bool = False,
        interpolation: str = "linear",
        time_step: float | None = None,
    ) -> None:
        if not isinstance(viewer, Viewer3D):
            raise ValueError(f"`viewer` must be a widgets.base.viewer.Viewer3D; got {type(viewer).__name__}")
        self._time_step = None if time_step is None else check_positive("time_step", time_step)
        self.interpolation = check_choice("interpolation", interpolation, tuple(CLIP_INTERPOLATIONS))
        self.viewer = viewer
        self.mixer = p3.AnimationMixer(rootObject=viewer.scene)
        self.play_button = ipw.Button(description="Play", icon="play", tooltip="Play the clip",
                                      layout=ipw.Layout(width="auto"))
        self.pause_button = ipw.Button(description="Pause", icon="pause", tooltip="Pause",
                                       layout=ipw.Layout(width="auto"))
        self.loop_toggle = ipw.ToggleButton(value=bool(loop), description="Loop", icon="repeat",
                                            tooltip="Loop the clip", layout=ipw.Layout(width="auto"))
        self.time_slider = slider("t (s)", 0.0, 0.0, 1.0, 0.01, width="340px", label_width="")
        self.play_button.add_class("anima-play")
        self.pause_button.add_class("anima-pause")
        self.loop_toggle.add_class("anima-loop")
        self.time_slider.add_class("anima-scrubber")
        self.message = MessageLine()
        self.controls = ipw.HBox(
            [self.play_button, self.pause_button, self.loop_toggle, self.time_slider]
        )
        self.widget = ipw.VBox([viewer.widget, self.controls, self.message.widget])

        self.clip: p3.AnimationClip | None = None
        self.action: p3.AnimationAction | None = None
        self.tracks: tuple[p3.KeyframeTrack, ...] = ()
        self.duration = 0.0
        self.playing = False
        self._want_play = bool(autoplay)
        self._started = False      # the current action has been started in the browser
        self._updating = False     # set while the kernel rewrites the slider itself
        self._link: ipw.Link | None = None
        self._shown_time = -1.0    # time of the last frame drawn while paused
        self._anchor_time = 0.0    # playhead estimate: time at ...
        self._anchor_clock = 0.0   # ... this monotonic clock reading
        self._finish_handle: asyncio.TimerHandle | None = None
        self.set_tracks(tracks, duration)

        self.play_button.on_click(self.message.guard(lambda _button: self.play()))
        self.pause_button.on_click(self.message.guard(lambda _button: self.pause()))
        self.loop_toggle.observe(self._on_loop, names="value")
        self.time_slider.observe(self._on_scrub, names="value")
        viewer.renderer.observe(self._on_view_count, names="_view_count")

    # -- public ----------------------------------------------------------------------------
    @property
    def loop(self) -> bool:
        """Whether the clip loops (the Loop toggle)."""
        return bool(self.loop_toggle.value)

    @loop.setter
    def loop(self, value: bool) -> None:
        self.loop_toggle.value = bool(value)

    @property
    def time(self) -> float:
        """Best kernel-side estimate of the playhead (s); exact while paused."""
        return self._time_with_loop(self.loop)

    def play(self) -> None:
        """Play from the current time (from the start if a non-looping clip has ended)."""
        self._want_play = True
        if not self._views_exist():
            return  # started when the renderer appears (a play sent now would be lost)
        finished = self._finished()
        if self.playing and not finished:
            return
        start = 0.0 if finished else self.time
        if self.playing:
            self.action.pause()  # unhook the render loop before play() hooks it again
        if finished:
            self._send_time(0.0)  # a non-looping clip that ended plays again from the start
        self._anchor(start)
        self.playing = True
        self.action.timeScale = 1.0  # applied in the browser before the play message
        self.action.play()
        self._started = True
        self._schedule_finish()

    def pause(self) -> None:
        """Pause; the scrubber jumps to where the clip stopped."""
        self._want_play = False
        self._cancel_finish()
        if not self.playing:
            return
        self.playing = False
        self.action.timeScale = 0.0
        self.action.pause()

    def seek(self, t: float) -> None:
        """Show time ``t`` (s), clamped to [0, duration]; keeps playing if playing."""
        t = float(np.clip(check_positive("t", t, strict=False), 0.0, self.duration))
        self.time_slider.value = t

    def set_tracks(
        self, tracks: Tracks, duration: float | None = None, *, interpolation: str | None = None
    ) -> None:
        """Replace the clip (after a key edit, say) without rebuilding the scene.

        The playhead and the play/pause state carry over. Arguments as for the constructor;
        ``interpolation`` defaults to the player's current one.

        Raises
        ------
        ValueError
            On malformed tracks or duration; the current clip then stays.
        """
        interpolation = self.interpolation if interpolation is None else interpolation
        made, end = keyframe_tracks(self.viewer, tracks, interpolation)
        if duration is None:
            if end <= 0:
                raise ValueError(
                    "the clip needs a positive `duration`: give one, or keys after t = 0; "
                    f"got keys at t = {end:g} only"
                )
            duration = end
        duration = check_positive("duration", duration)
        t_now = min(max(self.time, 0.0), duration) if self.action is not None else 0.0

        self._retire_action()
        self.interpolation = interpolation
        self.tracks = tuple(made)
        self.duration = duration
        self.clip = p3.AnimationClip(name="anima-clip", duration=duration, tracks=self.tracks)
        self.action = p3.AnimationAction(
            mixer=self.mixer, clip=self.clip, localRoot=self.viewer.scene,
            loop="LoopRepeat" if self.loop else "LoopOnce", clampWhenFinished=True, time=t_now,
            timeScale=0.0,
        )
        step = self._time_step or (0.01 if duration >= 0.5 else duration / 50.0)
        self._updating = True
        try:
            # one message to the browser, so its slider never clamps the new value to the old max
            with self.time_slider.hold_sync(), self.time_slider.hold_trait_notifications():
                self.time_slider.max = duration
                self.time_slider.step = step
                self.time_slider.value = t_now
        finally:
            self._updating = False
        self._link = ipw.jslink((self.time_slider, "value"), (self.action, "time"))
        self._shown_time = -1.0
        self._anchor(t_now)
        if self._views_exist():
            self._start()

    def close(self) -> None:
        """Stop playback and close the player's widgets (not the viewer)."""
        self._retire_action()
        for w in (self.play_button, self.pause_button, self.loop_toggle, self.time_slider,
                  self.message.widget, self.controls, self.widget, self.mixer):
            w.close()

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def __repr__(self) -> str:
        names = [track.name for track in self.tracks]
        shown = names if len(names) <= 6 else f"[{len(names)} tracks: {names[0]!r}, ...]"
        return f"ClipPlayer(duration={self.duration:g}, tracks={shown}, loop={self.loop})"

    # -- browser state ---------------------------------------------------------------------
    def _views_exist(self) -> bool:
        return (self.viewer.renderer._view_count or 0) > 0

    def _start(self) -> None:
        """Start the current action in the browser: playing, or paused on the current frame."""
        self._started = False
        if self._want_play:
            self.playing = False
            self.play()
        else:
            self.playing = False
            self._draw_paused_frame()

    def _draw_paused_frame(self) -> None:
        # With the mixer stopped, a new time shows only after one mixer update: play() runs
        # one update and hooks the render loop, pause() unhooks it again. timeScale 0 keeps
        # a frame rendered between the two messages from moving the time on.
        self._shown_time = float(self.time_slider.value)
        self.action.timeScale = 0.0
        self.action.play()
        self.action.pause()
        self._started = True

    def _send_time(self, t: float) -> None:
        """Set the browser-side action time even if the kernel's copy is stale."""
        self.action.time = t
        self.action.send_state("time")

    def _anchor(self, t: float) -> None:
        self._anchor_time = float(t)
        self._anchor_clock = _time.monotonic()

    def _finished(self) -> bool:
        return (not self.loop) and self.time >= self.duration - 1e-6

    def _retire_action(self) -> None:
        self._cancel_finish()
        if self._link is not None:
            self._link.close()
            self._link = None
        if self.action is not None:
            if self._started:
                self.action.stop()  # unhook the render loop, restore the rest pose
            self.action.close()
            self.clip.close()
            for track in self.tracks:
                track.close()
        self._started = False

    # A non-looping clip keeps the render loop busy after its end; pause it from the kernel.
    def _schedule_finish(self) -> None:
        self._cancel_finish()
        if self.loop:
            return
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:  # no event loop (plain Python): nothing is rendering anyway
            return
        remaining = max(self.duration - self.time, 0.0) + 0.1
        self._finish_handle = loop.call_later(remaining, self._finish_if_done)

    def _cancel_finish(self) -> None:
        if self._finish_handle is not None:
            self._finish_handle.cancel()
            self._finish_handle = None

    def _finish_if_done(self) -> None:
        self._finish_handle = None
        if self.playing and self._finished():
            self.pause()

    # -- control callbacks -----------------------------------------------------------------
    def _on_view_count(self, change: dict) -> None:
        if (change["new"] or 0) > 0 and not self._started:
            self._start()

    def _on_loop(self, change: dict) -> None:
        playhead = self._time_with_loop(bool(change["old"]))
        self.action.loop = "LoopRepeat" if change["new"] else "LoopOnce"
        if self.playing:
            self._anchor(playhead)
            self._schedule_finish()

    def _time_with_loop(self, loop: bool) -> float:
        """Playhead estimate (s) with looping on or off; exact while paused."""
        if not self.playing:
            return float(self.time_slider.value)
        elapsed = self._anchor_time + (_time.monotonic() - self._anchor_clock)
        return math.fmod(elapsed, self.duration) if loop else min(elapsed, self.duration)

    def _on_scrub(self, change: dict) -> None:
        if self._updating or self.action is None:
            return
        t = float(change["new"])
        if self.playing:  # the running mixer already jumped there (jslink)
            self._anchor(t)
            self._schedule_finish()
            return
        if not self._started or not self._views_exist():
            return  # the frame is drawn when the renderer appears
        tolerance = min(1e-3, 0.25 * float(self.time_slider.step))
        if abs(t - self._shown_time) <= tolerance:
            return  # the browser echoing the time we just drew
        self._draw_paused_frame()


def play_clip(
    tracks: Tracks,
    duration: float | None = None,
    *,
    viewer: Viewer3D | None = None,
    **player_options: Any,
) -> ClipPlayer:
    """One call: a viewer with the animated objects and a :class:`ClipPlayer` for them.

    Parameters
    ----------
    tracks : mapping
        ``{object: {property: (times, values)}}`` as for :class:`ClipPlayer`; objects not
        yet in a viewer are added.
    duration : float, optional
        Clip length (s); default the last key time.
    viewer : Viewer3D, optional
        Reuse a viewer (default: a new one).
    **player_options
        ``loop``, ``autoplay``, ``interpolation``, ``time_step``.

    Returns
    -------
    ClipPlayer
        Shows itself when it is the last expression of a cell.
    """
    return ClipPlayer(viewer if viewer is not None else Viewer3D(), tracks, duration,
                      **player_options)
