"""Tests for widgets.local_deform_views: the buffers hold the core's pull and the colours its
weights, a double-click picks the nearest corner, the straight-line metric drags the far sheet
of the folded strip and the surface metric does not, the spike moves one vertex, a core error
keeps what is shown, and no slider value raises.

Headless; the chapter's browser test pulls the mesh in a real browser.
"""

from unittest.mock import Mock

import numpy as np
import pytest
from matplotlib.colors import to_rgb

import sandbox.deformation.local as local
from sandbox.deformation import (
    SheetMesh,
    attenuation,
    folded_strip,
    grid_mesh,
    local_deform,
    local_weights,
    surface_distances,
)
from widgets.base.style import CRIMSON, PALE_SILVER
from widgets.local_deform_views import (
    ANCHOR,
    SPIKE_RADIUS,
    LocalDeformLab,
    chapter_meshes,
    default_seed,
    weight_colours,
)

ATOL = 1e-6  # the buffers are float32, the meshes about 2 units across


@pytest.fixture
def lab():
    return LocalDeformLab()


def buffer(lab, name="position"):
    return np.asarray(lab.surface.geometry.attributes[name].array)


def core_pull(lab):
    """The core's answer for the lab's controls, called directly."""
    s = lab.state
    m = lab.meshes[s["mesh"]]
    return local_deform(m.vertices, m.faces, s["seed"], s["displacement"], s["radius"],
                        s["kernel"], s["metric"])


def test_the_buffer_holds_the_core_pull_and_the_seed_moves_along_its_normal(lab):
    grid = grid_mesh((21, 21), (0.1, 0.1))
    assert lab.state["mesh"] == "flat grid" and lab.state["seed"] == 220  # the centre
    lab.amount_slider.value = 0.3
    expected = local_deform(grid.vertices, grid.faces, 220, [0.0, 0.0, 0.3], 0.5)
    assert buffer(lab).dtype == np.float32
    np.testing.assert_allclose(buffer(lab), expected, atol=ATOL)
    np.testing.assert_allclose(lab.state["displacement"], [0.0, 0.0, 0.3])  # grid normal +z
    centre = np.asarray(ANCHOR)
    np.testing.assert_allclose(lab.offset, centre - [1.0, 1.0, 0.0])  # the grid's box centre
    np.testing.assert_allclose(lab.seed_marker.position, centre + [0.0, 0.0, 0.3], atol=ATOL)
    line = np.asarray(lab.pull_line.geometry.attributes["position"].array)
    np.testing.assert_allclose(line, [[1.0, 1.0, 0.0], [1.0, 1.0, 0.3]], atol=ATOL)


def test_the_colours_are_the_core_weights_on_the_ramp(lab):
    lab.kernel_menu.value = "linear"
    lab.radius_slider.value = 0.45
    m, seed = lab.mesh, lab.state["seed"]
    weights = attenuation(surface_distances(m.vertices, m.faces, seed), 0.45, "linear")
    np.testing.assert_allclose(lab.state["weights"], weights)
    np.testing.assert_allclose(buffer(lab, "color"), weight_colours(weights), atol=ATOL)
    np.testing.assert_allclose(buffer(lab, "color")[seed], to_rgb(CRIMSON), atol=ATOL)
    still = weights == 0
    assert still.sum() > 300
    np.testing.assert_allclose(buffer(lab, "color")[still],
                               np.tile(to_rgb(PALE_SILVER), (still.sum(), 1)), atol=ATOL)
    # along a grid line the surface distance is the straight one: 0.2 from the seed -> 1 - 0.2/0.45
    assert lab.state["weights"][seed + 2] == pytest.approx(1 - 0.2 / 0.45)


def test_one_update_searches_the_mesh_once_for_the_positions_and_the_colours(lab, monkeypatch):
    search = Mock(wraps=local.dijkstra)
    monkeypatch.setattr(local, "dijkstra", search)
    lab.radius_slider.value = 0.6
    assert search.call_count == 1
    m, seed = lab.mesh, lab.state["seed"]
    np.testing.assert_allclose(buffer(lab), core_pull(lab), atol=ATOL)
    np.testing.assert_array_equal(lab.state["weights"],
                                  local_weights(m.vertices, m.faces, seed, 0.6))


def test_the_pull_by_dx_dy_dz_and_every_kernel_match_the_core(lab):
    lab.pull_toggle.value = "xyz"
    for s, v in zip(lab.offset_sliders, (0.1, -0.25, 0.2), strict=True):
        s.value = v
    assert lab.amount_slider.disabled and not lab.offset_sliders[0].disabled
    for kernel in ("linear", "smoothstep", "gaussian"):
        lab.kernel_menu.value = kernel
        np.testing.assert_allclose(lab.state["displacement"], [0.1, -0.25, 0.2])
        np.testing.assert_allclose(buffer(lab), core_pull(lab), atol=ATOL)
        np.testing.assert_allclose(buffer(lab)[220] - lab.mesh.vertices[220], [0.1, -0.25, 0.2],
                                   atol=ATOL)


def test_on_the_folded_strip_only_the_euclidean_falloff_drags_the_far_sheet(lab):
    strip = folded_strip(length=2.0, width=0.6, gap=0.2, cells=40)
    lab.mesh_menu.value = "folded strip"
    seed = lab.state["seed"]
    assert strip.sheet[seed] == 0 and lab.seed_slider.max == strip.vertices.shape[0] - 1
    assert lab.seed_slider.value == seed
    np.testing.assert_allclose(lab.state["displacement"], [0.0, -0.4, 0.0])  # lower sheet: -y
    far = strip.sheet == 1
    np.testing.assert_allclose(buffer(lab), core_pull(lab), atol=ATOL)
    np.testing.assert_allclose(buffer(lab)[far], strip.vertices[far], atol=ATOL)
    assert "far sheet stays in place" in lab.readout.value
    lab.metric_menu.value = "euclidean"
    np.testing.assert_allclose(buffer(lab), core_pull(lab), atol=ATOL)
    dropped = strip.vertices[far, 1] - buffer(lab)[far, 1]
    # the vertex straight above the seed is 0.2 away in a line: it follows by a(0.2 / 0.5)
    above = np.argmin(np.linalg.norm(strip.vertices - strip.vertices[seed] - [0, 0.2, 0], axis=1))
    expected = 0.4 * attenuation([0.2], 0.5)[0]
    assert dropped.max() == pytest.approx(expected, abs=ATOL)
    assert strip.vertices[above, 1] - buffer(lab)[above, 1] == pytest.approx(expected, abs=ATOL)
    assert "far sheet is dragged" in lab.readout.value


def test_the_spike_moves_the_seed_alone(lab):
    lab.spike_toggle.value = True
    assert lab.state["radius"] == SPIKE_RADIUS and lab.radius_slider.disabled
    moved = np.flatnonzero(np.any(lab.state["vertices"] != lab.mesh.vertices, axis=1))
    assert moved.tolist() == [lab.state["seed"]]
    np.testing.assert_allclose(buffer(lab), core_pull(lab), atol=ATOL)
    assert np.count_nonzero(lab.state["weights"]) == 1
    assert "spike" in lab.readout.value and "1 of 441 vertices move" in lab.readout.value
    lab.spike_toggle.value = False
    assert not lab.radius_slider.disabled and np.count_nonzero(lab.state["weights"]) > 1


def test_a_double_click_picks_the_nearest_corner_of_the_clicked_triangle(lab):
    m = lab.mesh
    a, b, c = (int(i) for i in m.faces[100])
    near_b = lab.offset + 0.8 * buffer(lab)[b] + 0.1 * buffer(lab)[a] + 0.1 * buffer(lab)[c]
    with lab.picker.hold_trait_notifications():  # as the browser sends it: all traits at once
        lab.picker.object, lab.picker.distance = lab.surface, 3.0
        lab.picker.face = (float(a), float(b), float(c))
        lab.picker.point = tuple(near_b)
    assert lab.state["seed"] == b and lab.seed_slider.value == b
    np.testing.assert_allclose(buffer(lab), core_pull(lab), atol=ATOL)
    with lab.picker.hold_trait_notifications():  # a miss: nothing happens
        lab.picker.object, lab.picker.distance = None, None
        lab.picker.face, lab.picker.point = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    assert lab.state["seed"] == b and lab.message.text == ""


def test_seed_at_refuses_a_face_of_another_mesh(lab):
    with pytest.raises(ValueError, match="`face`"):
        lab.seed_at((0.0, 1.0, 0.0), (0, 1, 10_000))


def test_each_mesh_keeps_its_own_seed(lab):
    lab.set_seed(5)
    lab.mesh_menu.value = "closed lips"
    lips = lab.mesh
    assert lab.state["seed"] == default_seed(lips, (0.0, 0.0, 0.15))
    assert lips.sheet[lab.state["seed"]] == 0
    assert buffer(lab).shape == lips.vertices.shape
    assert np.asarray(lab.surface.geometry.index.array).max() == lips.vertices.shape[0] - 1
    assert lab.wire.geometry is lab.surface.geometry
    lab.mesh_menu.value = "flat grid"
    assert lab.state["seed"] == 5 and lab.seed_slider.value == 5 and lab.seed_slider.max == 440


def test_a_core_error_becomes_a_message_and_the_view_keeps_what_it_showed():
    good = grid_mesh((5, 5), (0.5, 0.5))
    bad = SheetMesh(good.vertices, np.array([[0, 1, 99]]), good.sheet)  # a vertex that is not
    lab = LocalDeformLab(mesh="good", meshes={"good": good, "bad": bad})
    shown, drawn = lab.state, buffer(lab).copy()
    lab.mesh_menu.value = "bad"
    assert lab.message.level == "error" and "`faces`" in lab.message.text
    assert lab.state is shown
    np.testing.assert_array_equal(buffer(lab), drawn)
    lab.mesh_menu.value = "good"
    lab.amount_slider.value = 0.1
    assert lab.message.text == "" and lab.state is not shown
    np.testing.assert_allclose(buffer(lab), core_pull(lab), atol=ATOL)


def test_extreme_slider_values_never_raise(lab):
    sliders = (lab.amount_slider, lab.radius_slider, lab.seed_slider, *lab.offset_sliders)
    for name in ("flat grid", "folded strip", "closed lips"):
        lab.mesh_menu.value = name
        for metric in ("surface", "euclidean"):
            lab.metric_menu.value = metric
            for pull in ("normal", "xyz"):
                lab.pull_toggle.value = pull
                for s in sliders:
                    for value in (s.min, s.max):
                        s.value = value
                        assert lab.message.level != "error"
                        assert np.isfinite(buffer(lab)).all()
        np.testing.assert_allclose(buffer(lab), core_pull(lab), atol=10 * ATOL)


def test_weight_colours_run_from_the_first_to_the_last_colour():
    colours = weight_colours([0.0, 1.0, 2.0, -1.0])
    np.testing.assert_allclose(colours, [to_rgb(PALE_SILVER), to_rgb(CRIMSON),
                                         to_rgb(CRIMSON), to_rgb(PALE_SILVER)])


def test_the_chapter_meshes_and_their_default_seeds():
    meshes = chapter_meshes()
    assert list(meshes) == ["flat grid", "folded strip", "closed lips"]
    grid = meshes["flat grid"]
    assert default_seed(grid) == 220  # the centre of a 21 x 21 grid
    lips = meshes["closed lips"]
    seed = default_seed(lips, (0.0, 0.0, 0.15))
    assert lips.sheet[seed] == 0 and abs(lips.vertices[seed, 0]) < 1e-12  # the lower lip's middle


def test_the_lab_layout_and_css_classes(lab):
    assert lab.children[0] is lab.viewer.widget
    assert lab.children[-3:] == (lab.message.widget, lab.legend, lab.readout)
    placed = [w for row in lab.children[1:-3] for w in row.children]
    assert placed == [lab.mesh_menu, lab.metric_menu, lab.kernel_menu, lab.radius_slider,
                      lab.pull_toggle, lab.amount_slider, *lab.offset_sliders, lab.seed_slider,
                      lab.spike_toggle]
    assert "anima-local" in lab._dom_classes
    classes = {c for w in placed for c in w._dom_classes}
    assert {f"anima-local-{k}" for k in ("mesh", "metric", "kernel", "radius", "pull", "amount",
                                         "dx", "dy", "dz", "seed", "spike")} <= classes
    assert lab.picker in lab.viewer.renderer.controls and lab.picker.event == "dblclick"


def test_bad_options_are_refused():
    with pytest.raises(ValueError, match="`mesh`"):
        LocalDeformLab(mesh="torus")
    with pytest.raises(ValueError, match="radius"):
        LocalDeformLab(radius=0.0)
    with pytest.raises(ValueError, match="`kernel`"):
        LocalDeformLab(kernel="box")
    with pytest.raises(ValueError, match="`metric`"):
        LocalDeformLab(metric="manhattan")
    with pytest.raises(ValueError, match="`displacement`"):
        LocalDeformLab(displacement=(0.0, 1.0))
    with pytest.raises(ValueError, match="`meshes`"):
        LocalDeformLab(meshes={})
