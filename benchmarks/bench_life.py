"""Game of Life on a random board: the bit-packed run() against the plain np.roll version.

Usage: python benchmarks/bench_life.py [--size 4096] [--generations 20] [--plot scaling.png]

Both run Conway's B3/S23 with a dead boundary on the same random board (density 0.3) in
this process, on one core. "cell updates per second" is cells x generations / time.
``run`` is the public call (packs the board, steps, unpacks); "long run" is the same call for
``8 g`` generations, per generation: the packing is then spread over eight times as many
steps, so it shows what stepping costs once a run is long. The baseline is
``sandbox.automata.life.reference_step``: eight ``np.roll`` shifts summed in uint8, then the rule, once per generation.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, markdown_table, plot_scaling  # noqa: E402

from sandbox.automata import reference_step, run  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=4096)
    parser.add_argument("--generations", type=int, default=20)
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(0)
    g = args.generations
    sizes = [s for s in (256, 512, 1024, 2048, 4096, 8192) if s < args.size] + [args.size]
    rows, t_run, t_engine, t_roll = [], [], [], []
    for n in sizes:
        board = rng.random((n, n)) < 0.3
        check = board
        for _ in range(3):
            check = reference_step(check)
        assert np.array_equal(run(board, 3), check), "engines disagree"

        per_run = best_time(lambda: run(board, g), repeat=3) / g
        per_engine = best_time(lambda: run(board, 8 * g), repeat=2) / (8 * g)
        per_roll = best_time(lambda: reference_step(board), repeat=3 if n >= 4096 else 5)
        t_run.append(per_run)
        t_engine.append(per_engine)
        t_roll.append(per_roll)
        cells = n * n
        rows.append((f"{n} x {n}", per_engine * 1e3, per_run * 1e3, per_roll * 1e3,
                     cells / per_engine / 1e9, cells / per_run / 1e9, cells / per_roll / 1e9,
                     per_roll / per_run))

    print(f"Life B3/S23, dead boundary, random board (density 0.3), {g} generations per timing,"
          " one core; times per generation\n")
    print(markdown_table(
        ["board", "long run (ms)", "run (ms)", "np.roll (ms)", "long run Gcell/s", "run Gcell/s",
         "np.roll Gcell/s", "run / np.roll speed-up"], rows))
    n = sizes[-1]
    print(f"\ntarget at {n} x {n}: >= 1e9 cell updates/s and >= 8x np.roll; got "
          f"{n * n / t_run[-1]:.3g} cell updates/s through run() ({n * n / t_engine[-1]:.3g} in a "
          f"long run) and {t_roll[-1] / t_run[-1]:.1f}x")
    if args.plot:
        plot_scaling(args.plot, [s * s for s in sizes],
                     {"run(), 8x the generations": t_engine, "run()": t_run,
                      "np.roll reference": t_roll},
                     "cells on the board", "Life: time per generation")


if __name__ == "__main__":
    main()
