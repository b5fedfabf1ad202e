"""Every CPU benchmark runs from a clean clone: at small sizes, it prints its table and its
target line, and draws its scaling curve. (Speed itself is never asserted: figures are
ratios read by people, see benchmarks/.)"""

from __future__ import annotations

import pytest
from benchmark_runs import BENCHMARKS, BROWSER_BENCHMARKS, run_benchmark

SMALL_RUNS = {
    "bench_arclength.py": ["--samples", "3000", "--newton-samples", "2000"],
    "bench_boids.py": ["--sizes", "200", "400", "--brute-limit", "400"],
    "bench_bvh.py": ["--frames", "1000", "--loop-frames", "20"],
    "bench_cloth.py": ["--size", "16", "--sizes", "8", "16", "--loop-max", "16"],
    "bench_face.py": [],
    "bench_heat.py": ["--cells", "20000", "--loop-cells", "2000"],
    "bench_ffd.py": ["--vertices", "2000", "--loop-vertices", "100"],
    "bench_ik.py": ["--targets", "5", "--joints", "5"],
    "bench_keyframes.py": ["--samples", "20000"],
    "bench_life.py": ["--size", "256", "--generations", "2"],
    "bench_lsystem.py": [],
    "bench_particles.py": ["--counts", "2000", "5000"],
    "bench_quaternion.py": ["--n", "3000", "--loop-n", "1000", "--call-n", "300", "--repeat", "1"],
    "bench_skinning.py": ["--vertices", "2000"],
    "bench_surface_distance.py": ["--vertices", "3000", "--naive-limit", "1000"],
    "bench_triangulate.py": ["--points", "5000", "--loop-points", "300"],
}


def test_every_benchmark_is_run_somewhere():
    scripts = {p.name for p in BENCHMARKS.glob("bench_*.py")}
    assert scripts == set(SMALL_RUNS) | BROWSER_BENCHMARKS


@pytest.mark.parametrize("name", sorted(SMALL_RUNS))
def test_benchmark_prints_its_table_and_draws_its_curve(name, tmp_path):
    plot = tmp_path / "scaling.png"
    out = run_benchmark(name, SMALL_RUNS[name] + ["--plot", str(plot)], tmp_path, timeout=300)
    assert "|---" in out, f"{name} printed no table:\n{out}"
    assert "target" in out.lower(), f"{name} printed no target line:\n{out}"
    assert plot.stat().st_size > 5000, f"{name} drew no scaling curve"
