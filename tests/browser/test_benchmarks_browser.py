"""The two browser benchmarks (and the lattice-drag case of the latency one) run from a clean
clone: a few slider changes and a short frame count each, printing their tables and drawing
their figures (no rate is asserted)."""

from __future__ import annotations

import pytest
from benchmark_runs import BROWSER_BENCHMARKS, run_benchmark

SMALL_RUNS = {
    "bench_slider_latency.py": ["--changes", "3"],
    "bench_browser_fps.py": ["--boids", "60", "--particles", "2000", "--seconds", "0.5"],
}


def test_the_list_of_browser_benchmarks_is_complete():
    assert set(SMALL_RUNS) == BROWSER_BENCHMARKS


@pytest.mark.parametrize("name", sorted(SMALL_RUNS))
def test_browser_benchmark_prints_its_table_and_draws_its_figure(name, browser, tmp_path):
    # `browser` only for its check that Chromium is there (skip, or fail in CI, if not):
    # the benchmark starts its own JupyterLab and Chromium.
    plot = tmp_path / "figure.png"
    out = run_benchmark(name, SMALL_RUNS[name] + ["--plot", str(plot)], tmp_path, timeout=600)
    assert "|---" in out, f"{name} printed no table:\n{out}"
    assert plot.stat().st_size > 5000, f"{name} drew no figure"


def test_lattice_drag_case_prints_its_table_and_target(browser, tmp_path):
    """The drag case shares the lattice case's lab and cell; it adds the press and the
    mouse moves (the slider path is the TCB case's)."""
    plot = tmp_path / "figure.png"
    out = run_benchmark("bench_slider_latency.py",
                        ["--case", "drag", "--changes", "3", "--plot", str(plot)], tmp_path,
                        timeout=600)
    assert "mouse move dragging a lattice point" in out, out
    assert "| lattice scene, 20,000 vertices (pythreejs) |" in out, out
    assert "(0 without a redraw within 3 s)" in out, f"the lab's scene did not follow:\n{out}"
    assert "target: interactive = median under 100 ms" in out, out
    assert plot.stat().st_size > 5000, "the drag case drew no figure"
