"""Tests for sandbox.lsystems.examples: the gallery builds, the chapter's stochastic grammar
reproduces the printed derivation (and its misprint), and unknown names are refused."""

import pytest

from sandbox.lsystems import CHAPTER_CHOICES, CHAPTER_PRINTED, example, EXAMPLES, LSystem


def test_the_chapters_derivation_reproduced_and_its_misprint():
    chapter = example("chapter 17.6")
    steps = chapter.derivation(choices=CHAPTER_CHOICES)  # runs until only terminals remain
    assert steps[:5] == CHAPTER_PRINTED[:5]
    assert steps[5] == "[+ff@]f[+ff@]ff@" and chapter.is_terminal(steps[5])
    printed = CHAPTER_PRINTED[5]
    assert printed != steps[5] and printed.count("f") == steps[5].count("f") + 1
    assert printed.replace("fff@", "ff@") == steps[5]
    # no sequence of choices gives the printed string: the last "fB" becomes "ffB" or "ff@"
    finals = {chapter.rewrite(steps[4], choices=c) for c in ([0, 0], [0, 1], [1, 0], [1, 1])}
    assert printed not in finals and steps[5] in finals
    assert finals == {"[+ff@]f[+ffB]ffB", "[+ff@]f[+ffB]ff@", "[+ff@]f[+ff@]ffB", "[+ff@]f[+ff@]ff@"}


def test_examples_build_and_are_listed():
    for name, spec in EXAMPLES.items():
        ls = example(name)
        assert isinstance(ls, LSystem) and spec["dims"] in (2, 3) and spec["note"]
    with pytest.raises(ValueError, match="must be one of 'chapter 17.6'"):
        example("tree")


def test_every_example_is_a_fresh_system():
    for name in EXAMPLES:
        assert example(name) is not example(name)  # changing one leaves the gallery alone


def test_an_unknown_example_is_refused_naming_it():
    with pytest.raises(ValueError, match="`name`"):
        example(["algae"])
    with pytest.raises(ValueError, match="must be one of 'chapter 17.6'"):
        example("tree")
