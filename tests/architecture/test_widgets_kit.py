"""Views are built from one kit: colours come from widgets/base/style.py and sliders from the
one factory in widgets/base/controls.py."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
VIEWS = sorted((ROOT / "widgets").rglob("*.py"))
HEX = re.compile(r"""["']#[0-9a-fA-F]{6}["']""")
SLIDER = re.compile(r"\b(?:ipw|widgets)\.(?:Float|Int)Slider\(")  # a log slider is its own kind


def test_colours_are_named_in_the_palette_only():
    found = [f"{p.relative_to(ROOT)}: {m.group(0)}" for p in VIEWS if p.name != "style.py"
             for m in HEX.finditer(p.read_text())]
    assert found == []


def test_sliders_come_from_the_factory_only():
    found = [f"{p.relative_to(ROOT)}: {m.group(0)}" for p in VIEWS if p.name != "controls.py"
             for m in SLIDER.finditer(p.read_text())]
    assert found == []
