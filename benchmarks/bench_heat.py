"""Implicit heat equation on 10^6 cells (1D): one backward-Euler step against a Python loop.

Usage: python benchmarks/bench_heat.py [--cells 1000000] [--loop-cells 20000] [--plot scaling.png]

Timed per step, after set-up: ``HeatGrid.step`` with ``method="implicit"`` (the tridiagonal
system of the interior cells built once and solved by ``scipy.linalg.solve_banded`` every
step, Dirichlet edges), and beside it the explicit FTCS step on the same grid. The baseline
solves the same tridiagonal system with the Thomas algorithm written cell by cell in Python,
on ``--loop-cells`` cells; its time is scaled per cell. The two are checked to agree first.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, machine_load, markdown_table, plot_scaling  # noqa: E402

from sandbox.physics.heat import HeatGrid  # noqa: E402

ALPHA = 1.0


def naive_implicit_step(u, r):
    """Backward Euler step by the Thomas algorithm, one cell at a time (the baseline)."""
    values = u.tolist()
    m = len(values) - 2
    b = 1 + 2 * r
    rhs = values[1:-1]
    rhs[0] += r * values[0]
    rhs[-1] += r * values[-1]
    c_prime = [0.0] * m
    d_prime = [0.0] * m
    c_prime[0] = -r / b
    d_prime[0] = rhs[0] / b
    for i in range(1, m):
        denom = b + r * c_prime[i - 1]
        c_prime[i] = -r / denom
        d_prime[i] = (rhs[i] + r * d_prime[i - 1]) / denom
    for i in range(m - 2, -1, -1):
        d_prime[i] -= c_prime[i] * d_prime[i + 1]
    return np.array([values[0], *d_prime, values[-1]])


def grid_for(n):
    """A grid of n cells on [0, 1] with a step 50 times the FTCS limit, and its start values."""
    dx = 1.0 / (n - 1)
    dt = 50 * 0.5 * dx**2 / ALPHA
    x = np.linspace(0.0, 1.0, n)
    u0 = np.sin(np.pi * x) + 0.1 * np.sin(17 * np.pi * x) + 0.5 * x  # boundaries 0 and 0.5
    return HeatGrid((n,), ALPHA, dx, dt, "implicit"), u0, dx


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=1_000_000)
    parser.add_argument("--loop-cells", type=int, default=20_000)
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    k = args.loop_cells
    grid, u0, _ = grid_for(k)
    np.testing.assert_allclose(naive_implicit_step(u0, float(grid.r[0])), grid.step(u0),
                               rtol=0, atol=1e-12)

    sizes = sorted({s for s in (10_000, 100_000, 1_000_000, args.cells) if s <= args.cells})
    implicit, explicit, slow = [], [], []
    for n in sizes:
        grid, u0, dx = grid_for(n)
        implicit.append(best_time(lambda g=grid, u=u0: g.step(u), repeat=10))
        ftcs = HeatGrid((n,), ALPHA, dx, 0.4 * dx**2 / ALPHA, "ftcs")
        explicit.append(best_time(lambda g=ftcs, u=u0: g.step(u), repeat=10))
        m = min(n, k)
        small, small_u0, _ = grid_for(m)
        r = float(small.r[0])
        loop = best_time(lambda u=small_u0, r=r: naive_implicit_step(u, r), repeat=3)
        slow.append(loop * n / m)
    rows = [
        (f"{n:,}", implicit[i] * 1e3, explicit[i] * 1e3, slow[i] * 1e3, slow[i] / implicit[i])
        for i, n in enumerate(sizes)
    ]
    print(f"1D heat equation, one step with Dirichlet edges, dt = 50 x the FTCS limit for the "
          f"implicit step; Thomas loop timed on {k:,} cells and scaled; {machine_load()}\n")
    print(markdown_table(["cells", "implicit step (ms)", "FTCS step (ms)",
                          "Python Thomas loop (ms)", "speed-up"], rows))
    at = sizes.index(1_000_000) if 1_000_000 in sizes else len(sizes) - 1
    print(f"\ntarget at 1,000,000 cells: an implicit step under 50 ms; got "
          f"{implicit[at] * 1e3:.1f} ms ({slow[at] / implicit[at]:.0f}x the loop) at "
          f"{sizes[at]:,} cells")
    if args.plot:
        plot_scaling(args.plot, sizes, {"HeatGrid.step, implicit (solve_banded)": implicit,
                                        "HeatGrid.step, FTCS": explicit,
                                        "per-cell Thomas loop": slow},
                     "cells", "1D heat equation, one time step")


if __name__ == "__main__":
    main()
