"""L-system views headless: the derivation figure, plant objects from a drawing, and the
PlantLab editor (edits rebuild through the core, malformed grammars become messages)."""

import numpy as np
import pytest

from sandbox.lsystems import CHAPTER_CHOICES, EXAMPLES, example, turtle
from widgets.base.lab import Lab
from widgets.lsystem_views import PlantLab, derivation_figure, plant_objects


def test_derivation_figure_draws_every_step_with_labels():
    steps = example("chapter 17.6").derivation(choices=CHAPTER_CHOICES)
    fig = derivation_figure(steps, 60)
    assert len(fig.axes) == 6
    last = fig.axes[-1]
    assert len(last.collections[0].get_segments()) == 7 and len(last.lines[0].get_xdata()) == 3
    labels = [t.get_text() for t in fig.axes[3].texts]
    assert sorted(labels) == ["A", "B", "B"]  # [+fB]f[+B]fA: where the non-terminals wait
    assert fig.axes[0].get_xlim() == fig.axes[-1].get_xlim()  # one scale: younger looks smaller
    assert "[+ff@]f[+ff@]ff@" in last.get_title()
    titled = derivation_figure(["F", "FF"], 30, titles=["one", "two"])
    assert [ax.get_title() for ax in titled.axes] == ["one", "two"]


def test_plant_objects_carry_the_drawing():
    d = turtle("F[&F@]F[^F@(2)]", 30, degrees=True)
    branches, leaves = plant_objects(d, "p", scale=0.5)
    positions = branches.geometry.attributes["position"].array
    np.testing.assert_allclose(positions.reshape(-1, 2, 3), d.segments * 0.5, atol=1e-6)
    colours = branches.geometry.attributes["color"].array
    assert colours.shape == (8, 3) and not np.allclose(colours[0], colours[2])  # trunk vs branch
    tri = leaves.geometry.attributes["position"].array
    assert tri.shape == (12, 3)  # two leaves, two triangles each
    np.testing.assert_allclose(tri[0], d.leaves[0] * 0.5, atol=1e-6)
    tip = d.leaves[1] + 2 * 0.7 * d.leaf_frames[1][:, 0]  # @(2): twice as long, along H
    np.testing.assert_allclose(tri[8], tip * 0.5, atol=1e-6)
    normals = leaves.geometry.attributes["normal"].array
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)
    empty_branches, empty_leaves = plant_objects(turtle("A", 30), "e")
    assert empty_branches.geometry.attributes["position"].array.shape == (2, 3)


@pytest.fixture(scope="module")
def lab():
    return PlantLab("3D bush", seed=1)


def test_lab_shows_every_step_as_a_younger_plant(lab):
    spec = EXAMPLES["3D bush"]
    assert lab.strings == example("3D bush").derivation(spec["steps"])
    assert len(lab.drawings) == spec["steps"] + 1
    tracks = {t.name: t for t in lab.player.tracks}
    assert len(tracks) == 2 * (spec["steps"] + 1)  # branches and leaves of every step
    v = lab._version
    step0 = tracks[f"plant{v}-step0-branches.scale"]  # the axiom "A" draws nothing: skipped
    assert (step0.values == 1e-4).all()
    step1, last = tracks[f"plant{v}-step1-branches.scale"], tracks[f"plant{v}-step{spec['steps']}-leaves.scale"]
    assert step1.values[0, 0] == pytest.approx(0.88) and step1.values[-1, 0] == pytest.approx(1e-4)
    assert last.values[0, 0] == pytest.approx(1e-4) and last.values[-1, 0] == pytest.approx(1.0)
    assert lab.player.duration == pytest.approx(spec["steps"])  # one second per drawn step
    assert lab.player.time_slider.value > 0.99 * lab.player.duration  # the grown plant first
    assert lab._objects[0][0].scale == (1e-4,) * 3 and lab._objects[-1][0].scale == (1.0, 1.0, 1.0)
    assert "1,284 branches" in lab.info.value


def test_lab_edits_rebuild_and_bad_grammars_become_messages(lab):
    before = lab.drawings[-1].segments.copy()
    lab.angle.value = 40.0
    assert lab.message.text == ""
    assert not np.allclose(lab.drawings[-1].segments, before)
    np.testing.assert_allclose(lab.drawings[-1].segments,
                               turtle(lab.strings[-1], 40.0, degrees=True).segments)
    lab.steps.value = 3
    assert len(lab.strings) == 4 and lab.player.duration == pytest.approx(3.0)
    kept = lab.strings
    lab.productions.value = "A => B"
    assert "exactly one '->'" in lab.message.text and lab.strings is kept
    lab.productions.value = "A -> F[+A]F[-A]A : 0.5\nA -> FA : 0.4"
    assert "must sum to 1" in lab.message.text
    lab.productions.value = "A -> F[&A]F[^A]A : 0.5\nA -> F@ : 0.5"
    assert lab.message.text == ""
    first = lab.strings[-1]
    lab.seed.value = 2
    assert lab.strings[-1] != first  # another seed, another plant
    lab.seed.value = 1
    assert lab.strings[-1] == first
    lab.steps.value = 10
    lab.productions.value = "A -> AAAAAAAAA"
    assert "more than max_length = 2,000,000" in lab.message.text


def test_lab_examples_and_stages():
    lab = PlantLab("young and old")
    assert "from step 3:" in lab.productions.value
    assert lab.strings == example("young and old").derivation(EXAMPLES["young and old"]["steps"])
    lab.examples.value = "parametric tree"
    assert lab.message.text == "" and lab.drawings[-1].leaves.shape[0] > 10
    with pytest.raises(ValueError, match="must be one of"):
        PlantLab("oak")


def test_lab_is_a_lab_and_an_example_rebuilds_once(lab):
    assert isinstance(lab, Lab)
    assert lab.children[0] is lab.player.widget and lab.children[-1] is lab.message.widget
    version = lab._version
    lab.examples.value = "parametric tree"  # four boxes change: one rebuild
    assert lab._version == version + 1 and lab.state[0] is lab.strings
