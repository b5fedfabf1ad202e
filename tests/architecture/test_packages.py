"""The shape of the core: one subpackage per chapter theme, each re-exporting its chapter's API.

A package's ``__init__`` holds imports and ``__all__`` only, and its ``__all__`` is exactly
the public names of its public modules (the ``__all__`` of each), so that
``from sandbox.rotations import quat_slerp`` and ``sandbox.rotations.quaternion`` agree.
Limits a teacher may raise (``MAX_*``, ``*_COST``) are not re-exported: setting one on the
package would not reach the module that reads it.
"""

from __future__ import annotations

import ast
import importlib
import json
import pkgutil
import re
from pathlib import Path

import pytest

import sandbox

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = sorted(m.name for m in pkgutil.iter_modules(sandbox.__path__) if m.ispkg)
LIMIT = re.compile(r"^(MAX_\w+|\w+_COST)$")


def public_modules(package: str) -> list[str]:
    path = importlib.import_module(f"sandbox.{package}").__path__
    return [f"sandbox.{package}.{m.name}" for m in pkgutil.iter_modules(path)
            if not m.name.startswith("_")]


def test_every_chapter_theme_is_a_package():
    assert {"principles", "keyframing", "motion", "rotations", "kinematics", "face", "automata",
            "lsystems", "flocking", "particles", "exercises"} <= set(PACKAGES)
    flat = [m.name for m in pkgutil.iter_modules(sandbox.__path__) if not m.ispkg]
    # shared; everything else in a theme
    assert sorted(flat) == ["checks", "mesh_normals", "stepping", "vectors"]


@pytest.mark.parametrize("package", PACKAGES)
def test_a_package_init_only_re_exports(package):
    tree = ast.parse((ROOT / "sandbox" / package / "__init__.py").read_text())
    for node in tree.body:
        is_doc = isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)
        is_all = isinstance(node, ast.Assign) and [t.id for t in node.targets] == ["__all__"]
        is_import = isinstance(node, ast.ImportFrom) and node.level == 1
        assert is_doc or is_all or is_import, f"sandbox/{package}/__init__.py:{node.lineno}"


@pytest.mark.parametrize("package", PACKAGES)
def test_a_package_exports_exactly_the_public_names_of_its_modules(package):
    pkg = importlib.import_module(f"sandbox.{package}")
    expected = {}
    for name in public_modules(package):
        module = importlib.import_module(name)
        for public in module.__all__:
            assert hasattr(module, public), f"{name}.__all__ names missing {public}"
            if not LIMIT.match(public):
                expected.setdefault(public, getattr(module, public))
    assert sorted(pkg.__all__) == sorted(expected), package
    assert len(set(pkg.__all__)) == len(pkg.__all__), f"{package}.__all__ repeats a name"
    for public, obj in expected.items():
        assert getattr(pkg, public) is obj, f"sandbox.{package}.{public}"
    assert not [n for n in pkg.__all__ if LIMIT.match(n)]


def test_a_public_name_has_one_home_in_its_package():
    for package in PACKAGES:
        owners = {}
        for name in public_modules(package):
            module = importlib.import_module(name)
            tree = ast.parse(Path(module.__file__).read_text())
            defined = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
            for public in set(module.__all__) & defined:
                assert public not in owners, f"{public} in {owners.get(public)} and {name}"
                owners[public] = name


def test_no_module_answers_for_names_it_does_not_define():
    # no PEP 562 module __getattr__ re-exports: one import path per name
    for path in sorted((ROOT / "sandbox").rglob("*.py")):
        tree = ast.parse(path.read_text())
        names = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
        assert "__getattr__" not in names, path.relative_to(ROOT)


def _code_cells(path: Path) -> list[str]:
    cells = json.loads(path.read_text())["cells"]
    return ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]


@pytest.mark.parametrize("chapter", sorted(p.name for p in (ROOT / "chapters").glob("*.ipynb")))
def test_a_chapter_imports_the_core_from_its_subpackages(chapter):
    cells = _code_cells(ROOT / "chapters" / chapter)
    used = set()
    for source in cells:
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("sandbox"):
                parts = node.module.split(".")
                assert len(parts) == 2, f"{chapter}: from {node.module} (import the subpackage)"
                used.add(parts[1])
            elif isinstance(node, ast.Import):
                assert not any(a.name.startswith("sandbox") for a in node.names), chapter
    first = next(s for s in cells if "import" in s)
    in_first = {node.module.split(".")[1] for node in ast.walk(ast.parse(first))
                if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("sandbox.")}
    assert 1 <= len(in_first) <= 2, f"{chapter}'s import cell names {sorted(in_first)}"


def test_no_module_is_shadowed_by_a_name_of_its_package():
    # `import sandbox.lsystems.turtle as m` would hand back a function named turtle
    for package in PACKAGES:
        pkg = importlib.import_module(f"sandbox.{package}")
        for module in pkgutil.iter_modules(pkg.__path__):
            assert module.name not in getattr(pkg, "__all__", ()), f"sandbox.{package}.{module.name}"


@pytest.mark.parametrize("chapter", sorted(p.name for p in (ROOT / "chapters").glob("*.ipynb")))
def test_a_chapter_saves_no_widget_state(chapter):
    """Saved widget state is restored by JupyterLab before the kernel has imported ipywidgets
    (the kernel then refuses every comm), and it makes the notebook megabytes long."""
    metadata = json.loads((ROOT / "chapters" / chapter).read_text())["metadata"]
    assert "widgets" not in metadata, f"{chapter} carries saved widget state"
