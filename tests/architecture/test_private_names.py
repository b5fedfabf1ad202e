"""No private name (``_x``) is imported from another module, or reached as an attribute of an
imported module, in the core, the views, the chapters, the benchmarks or the scripts. A package may import its own private modules (``from . import _bitpacked``) and the
public names they define; what several modules share is a public, documented name.
"""

from __future__ import annotations

import ast
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _module_name(path: Path) -> tuple[str, str]:
    """(module, package) of a file of the repository."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        return ".".join(parts), ".".join(parts)
    return ".".join(parts), ".".join(parts[:-1])


def _imports(tree: ast.AST, package: str):
    """(absolute module, imported name) of every ``from ... import`` in ``tree``."""
    for node in ast.walk(tree):
        if not isinstance(node, ast.ImportFrom) or node.module == "__future__":
            continue
        if node.level:
            base = package.split(".")[: len(package.split(".")) - node.level + 1]
            source = ".".join(base + ([node.module] if node.module else []))
        else:
            source = node.module or ""
        for alias in node.names:
            yield source, alias.name


def _is_module(dotted: str) -> bool:
    path = ROOT / dotted.replace(".", "/")
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


def private_imports(source: str, package: str) -> list[str]:
    """What the code ``source`` (living in ``package``) imports that is private to another module."""
    found = []
    for module, name in _imports(ast.parse(source), package):
        if not module.startswith(("sandbox", "widgets")):
            continue
        own_package = module == package or module.rsplit(".", 1)[0] == package
        private_module = any(part.startswith("_") for part in module.split("."))
        if name.startswith("_"):
            if module == package and _is_module(f"{module}.{name}"):
                continue  # a private module of its own package
            found.append(f"{module}.{name}")
        elif private_module and not own_package:
            found.append(f"{module}.{name}")
    return found


def private_attributes(source: str, package: str) -> list[str]:
    """``module._x`` reached through a module of the project imported by ``source``."""
    tree = ast.parse(source)
    modules = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            for module, name in _imports(node, package):
                alias = next(a for a in node.names if a.name == name)
                if module.startswith(("sandbox", "widgets")) and _is_module(f"{module}.{name}"):
                    modules[alias.asname or name] = f"{module}.{name}"
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith(("sandbox", "widgets")) and alias.asname:
                    modules[alias.asname] = alias.name
    return [f"{modules[node.value.id]}.{node.attr}" for node in ast.walk(tree)
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
            and node.value.id in modules and node.attr.startswith("_")
            and not node.attr.startswith("__")]


def test_the_check_finds_what_it_should():
    assert private_imports("from .skeleton import _norms", "sandbox.kinematics") == [
        "sandbox.kinematics.skeleton._norms"]
    assert private_imports("from . import _bitpacked", "sandbox.automata") == []
    assert private_imports("from ._bitpacked import pack_board", "sandbox.automata") == []
    assert private_imports("from ..automata._bitpacked import pack_board", "sandbox.exercises") == [
        "sandbox.automata._bitpacked.pack_board"]
    assert private_imports("from sandbox.face import _sculpt", "widgets") == [
        "sandbox.face._sculpt"]
    patched = "from sandbox.flocking import neighbours as nb\nnb._brute_pairs = None\nnb.MAX_PAIRS"
    assert private_attributes(patched, "benchmarks") == ["sandbox.flocking.neighbours._brute_pairs"]
    assert private_attributes("import sandbox.automata.life as life\nlife._as_cells", "scripts") == [
        "sandbox.automata.life._as_cells"]
    assert private_attributes("from sandbox.flocking import Flock\nFlock._x", "benchmarks") == []


def test_no_private_name_is_imported_from_another_module():
    found = []
    for top in ("sandbox", "widgets", "benchmarks", "scripts"):
        for path in sorted((ROOT / top).rglob("*.py")):
            module, package = _module_name(path)
            source = path.read_text()
            found += [f"{module} <- {name}" for name in private_imports(source, package)]
            if top in ("benchmarks", "scripts"):
                found += [f"{module} <- {name}" for name in private_attributes(source, package)]
    for path in sorted((ROOT / "chapters").glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            if cell["cell_type"] == "code":
                found += [f"{path.name} <- {name}"
                          for name in private_imports("".join(cell["source"]), "chapters")]
    assert found == []
