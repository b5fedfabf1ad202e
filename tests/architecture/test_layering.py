"""The core must import with the UI packages unavailable: data flows sandbox <- widgets <- chapters."""

import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

BLOCKER = textwrap.dedent(
    """
    import importlib.abc, importlib.util, pkgutil, sys
    BLOCKED = {"ipywidgets", "pythreejs", "matplotlib", "IPython", "ipympl", "widgets", "traitlets"}

    class Block(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in BLOCKED:
                raise ImportError(f"sandbox must not import {name}")
            return None

    sys.meta_path.insert(0, Block())
    import sandbox
    names = [m.name for m in pkgutil.walk_packages(sandbox.__path__, "sandbox.")]
    for name in names:
        importlib.import_module(name)
    print(len(names))
    """
)


def test_every_sandbox_module_imports_without_ui_packages():
    result = subprocess.run(
        [sys.executable, "-c", BLOCKER], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0, result.stderr
    assert int(result.stdout.strip()) >= 2  # the blocker really walked the package


def test_the_blocker_catches_a_ui_import():
    probe = BLOCKER.replace("import sandbox\n", "import sandbox\nimport matplotlib\n", 1)
    result = subprocess.run(
        [sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert result.returncode != 0 and "must not import matplotlib" in result.stderr
