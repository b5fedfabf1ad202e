"""The kit every view is built from.

- :mod:`~widgets.base.lab`: the one way a view is built (controls -> recompute -> player or
  figure -> message line); :class:`~widgets.base.lab.ClipView` for a view of one clip.
- :mod:`~widgets.base.viewer`: the 3D preview (a pythreejs scene with grid, axes, lights,
  orbit camera) and its meshes.
- :mod:`~widgets.base.playback`: a precomputed clip played by three.js keyframe tracks.
- :mod:`~widgets.base.timer_player`: a clip stepped by a kernel timer, for what three.js
  tracks cannot animate (morph-target influences of a face).
- :mod:`~widgets.base.flipbook`: precomputed frames shown one at a time.
- :mod:`~widgets.base.blit_canvas`: an ipympl figure that repaints only its moving artists.
- :mod:`~widgets.base.static_figure`: a matplotlib figure shown as a PNG.
- :mod:`~widgets.base.controls`: the one slider factory (bounded, labelled, live).
- :mod:`~widgets.base.style`: the palette; views name colours, they do not write hex codes.
- :mod:`~widgets.base.view_parts`: figures that redraw, labels, point clouds, a head.
- :mod:`~widgets.base.convert`: core arrays to pythreejs values (the only place the
  quaternion order changes).
- :mod:`~widgets.base.messages`: the message line that shows bad input as a sentence.
- :mod:`~widgets.base.throttle`: coalescing of slider storms and drags.
"""
