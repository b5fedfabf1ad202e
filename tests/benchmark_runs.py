"""Running a benchmark script as a student would, for the smoke tests of benchmarks/."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"

#: Benchmarks that drive JupyterLab in Chromium (run by tests/browser/test_benchmarks_browser.py).
BROWSER_BENCHMARKS = {"bench_browser_fps.py", "bench_slider_latency.py"}


def run_benchmark(name: str, args: list[str], cwd: Path, timeout: float) -> str:
    """Run ``benchmarks/name`` with ``args`` in ``cwd``; its stdout (fails with its stderr)."""
    done = subprocess.run([sys.executable, str(BENCHMARKS / name), *args], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, f"{name} failed:\n{done.stderr[-3000:]}"
    return done.stdout
