"""Triangulating 100,000 marker-frames from 4 cameras: the vectorised solve against a loop.

Usage: python benchmarks/bench_triangulate.py [--points 100000] [--loop-points 2000]
       [--cameras 4] [--plot scaling.png]

The markers are random points in a 2 x 2 x 2 capture volume seen by a ring of cameras
(``ring_of_cameras``) with 0.5 pixel noise; every camera sees every point. Timed:
``triangulate`` on all points at once (normal equations of the linear triangulation, solved
for every point together, with the parallax check). The baseline is the textbook loop: for
each point, the 2C x 4 homogeneous DLT system and ``numpy.linalg.svd``, on ``--loop-points``
points, its time scaled per point. Both are checked to agree first.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, machine_load, markdown_table, plot_scaling  # noqa: E402

from sandbox.mocap import ring_of_cameras, triangulate  # noqa: E402


def loop_triangulate(matrices, pixels):
    """Per-point loop (the baseline): homogeneous DLT by SVD, one point at a time."""
    out = np.empty((pixels.shape[1], 3))
    for n in range(pixels.shape[1]):
        rows = []
        for P, (u, v) in zip(matrices, pixels[:, n], strict=True):
            rows.append(u * P[2] - P[0])
            rows.append(v * P[2] - P[1])
        X = np.linalg.svd(np.array(rows))[2][-1]
        out[n] = X[:3] / X[3]
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=100_000)
    parser.add_argument("--loop-points", type=int, default=2_000)
    parser.add_argument("--cameras", type=int, default=4)
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(0)
    cams = ring_of_cameras(args.cameras)
    largest = max(args.points, args.loop_points)
    X = rng.uniform(-1.0, 1.0, (largest, 3)) + [0.0, 1.0, 0.0]
    pixels = np.stack([c.project(X) for c in cams]) + rng.normal(0.0, 0.5, (len(cams), largest, 2))
    matrices = [c.projection_matrix for c in cams]

    k = args.loop_points
    fast_points = triangulate(cams, pixels[:, :k]).points
    np.testing.assert_allclose(loop_triangulate(matrices, pixels[:, :k]), fast_points, atol=5e-3)
    assert np.abs(fast_points - X[:k]).max() < 0.02

    sizes = sorted({s for s in (1_000, 10_000, 100_000, args.points) if s <= largest})
    fast, slow = [], []
    for n in sizes:
        part = pixels[:, :n]
        fast.append(best_time(lambda part=part: triangulate(cams, part), repeat=15))
        m = min(n, k)
        few = pixels[:, :m]
        slow.append(best_time(lambda few=few: loop_triangulate(matrices, few), repeat=3) * n / m)
    rows = [(f"{n:,}", fast[i] * 1e3, slow[i] * 1e3, slow[i] / fast[i])
            for i, n in enumerate(sizes)]
    print(f"triangulation from {len(cams)} cameras, 0.5 px noise; loop timed on {k:,} points "
          f"and scaled; {machine_load()}\n")
    print(markdown_table(["marker-frames", "triangulate (ms)", "per-point SVD loop (ms)",
                          "speed-up"], rows))
    at = sizes.index(100_000) if 100_000 in sizes else len(sizes) - 1
    print(f"\ntarget at 100,000 marker-frames from 4 cameras: under 50 ms and >= 50x; got "
          f"{fast[at] * 1e3:.1f} ms and {slow[at] / fast[at]:.0f}x at {sizes[at]:,} from "
          f"{len(cams)} cameras")
    if args.plot:
        plot_scaling(args.plot, sizes, {"triangulate (all points at once)": fast,
                                        "per-point SVD loop": slow},
                     "marker-frames", f"Triangulation from {len(cams)} cameras")


if __name__ == "__main__":
    main()
