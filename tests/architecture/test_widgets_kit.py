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


def _view_classes():
    """(module stem, class) of every class defined in a view module of widgets/."""
    import importlib
    import inspect

    for path in sorted((ROOT / "widgets").glob("*.py")):
        module = importlib.import_module(f"widgets.{path.stem}")
        for _name, cls in inspect.getmembers(module, inspect.isclass):
            if cls.__module__ == module.__name__:
                yield path.stem, cls


def _lab_classes():
    """Every Lab subclass defined in widgets/ (the kit's own bases live in widgets/base/)."""
    from widgets.base.lab import Lab

    return [cls for _stem, cls in _view_classes() if issubclass(cls, Lab)]


def test_labs_do_not_shadow_what_a_widget_already_means():
    """A lab is an ipywidgets.VBox: an attribute such as ``keys`` or ``layout`` set on it
    would silently break how the browser receives it."""
    import ast
    import inspect

    import ipywidgets as ipw

    taken = set(dir(ipw.VBox)) | set(ipw.VBox.class_trait_names())
    labs = _lab_classes()
    assert len(labs) >= 10
    clashes = []
    for cls in labs:
        for node in ast.walk(ast.parse(inspect.getsource(cls))):
            targets = node.targets if isinstance(node, ast.Assign) else (
                [node.target] if isinstance(node, ast.AnnAssign | ast.AugAssign) else [])
            for target in targets:
                for leaf in ast.walk(target):
                    if (isinstance(leaf, ast.Attribute) and isinstance(leaf.value, ast.Name)
                            and leaf.value.id == "self" and leaf.attr in taken
                            and leaf.attr not in ("children",)):
                        clashes.append(f"{cls.__name__}.{leaf.attr}")
    assert clashes == []


def test_every_view_is_a_lab():
    """One way to build a view: every widget class of widgets/ is a Lab (or a ClipView)."""
    import ipywidgets as ipw

    from widgets.base.lab import Lab

    others = [f"{stem}.{cls.__name__}" for stem, cls in _view_classes()
              if (issubclass(cls, ipw.Widget) or "_repr_mimebundle_" in vars(cls))  # by hand
              and not issubclass(cls, Lab)]
    assert others == []
