"""The core passes its linter and its type checker with no finding: ruff (pyflakes, pycodestyle,
import order, bugbear; and the formatter) and mypy, configured in pyproject.toml. The views,
tests, benchmarks and scripts pass pyflakes (no unused import, no undefined name)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

CHECKS = {
    "ruff check": [sys.executable, "-m", "ruff", "check", "--no-cache", "sandbox"],
    "ruff format": [sys.executable, "-m", "ruff", "format", "--no-cache", "--check", "sandbox"],
    "pyflakes elsewhere": [sys.executable, "-m", "ruff", "check", "--no-cache", "--select", "F",
                           "widgets", "tests", "benchmarks", "scripts"],
    "mypy": [sys.executable, "-m", "mypy", "--no-incremental", "--cache-dir", "/dev/null"],
}


@pytest.mark.parametrize("name", sorted(CHECKS))
def test_the_core_has_no_finding(name):
    done = subprocess.run(CHECKS[name], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, f"{name}:\n{done.stdout[-4000:]}\n{done.stderr[-2000:]}"
