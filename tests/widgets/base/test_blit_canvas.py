"""BlitCanvas headless: the faster-compressed frames carry exactly the pixels matplotlib's own
encoder would send (whole frames and difference frames)."""

import io

import numpy as np
from matplotlib.backends.backend_webagg_core import FigureCanvasWebAggCore
from matplotlib.figure import Figure
from PIL import Image

from widgets.base.blit_canvas import make_canvas


def _pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def test_frames_match_matplotlibs_encoder_pixel_for_pixel():
    fig = Figure(figsize=(3, 2), dpi=80)
    ax = fig.add_subplot()
    line, = ax.plot([0, 1, 2], [0, 1, 0])
    canvas = make_canvas(fig)
    reference_state = {}
    for step, y in enumerate(([0, 1, 0], [1, 0, 1], [1, 0, 1])):
        line.set_ydata(y)
        canvas.draw()
        canvas._png_is_old = True
        if step == 0:
            canvas._force_full = True
        # matplotlib's encoder on the same canvas state, then ours
        saved = {k: getattr(canvas, k) for k in ("_png_is_old", "_force_full", "_last_buff")}
        reference = FigureCanvasWebAggCore.get_diff_image(canvas)
        reference_state = dict(mode=canvas._current_image_mode)
        for k, v in saved.items():
            setattr(canvas, k, v)
        ours = canvas.get_diff_image()
        assert canvas._current_image_mode == reference_state["mode"]
        np.testing.assert_array_equal(_pixels(ours), _pixels(reference))
    assert reference_state["mode"] == "diff"
    assert canvas.get_diff_image() is None  # nothing new to send
