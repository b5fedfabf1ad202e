"""Free-form deformation of 100,000 vertices with a 4 x 4 x 4 lattice: bound weights against a loop.

Usage: python benchmarks/bench_ffd.py [--vertices 100000] [--loop-vertices 300] [--plot scaling.png]

"4 x 4 x 4" is read in the chapter's notation L x M x N, the largest indices: 5 x 5 x 5 = 125
control points, Bernstein degree 4 in each direction. The object is a tube of vertices (a
cylinder along y) inside the lattice, whose control points are moved at random. Timed per
deformation, after the weights are set up: ``BoundPoints.deform`` (the weights bound once,
one product with the control points per call). Shown beside it: the one-off cost of binding,
and ``Lattice.deform``, the readable path that recomputes (s, t, u) and the Bernstein weights
every call. The baseline evaluates the chapter's triple sum one vertex at a time in Python,
given the vertex's (s, t, u), on ``--loop-vertices`` vertices; its time is scaled per vertex.
All three are checked to agree first.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, machine_load, markdown_table, plot_scaling  # noqa: E402

from sandbox.deformation.lattice import Lattice  # noqa: E402

SHAPE = (5, 5, 5)


def tube(rng, n):
    """n vertices on a cylinder of radius 0.8 along y, from y = 0.1 to 3.9."""
    angle = rng.uniform(0, 2 * np.pi, n)
    return np.c_[0.8 * np.cos(angle), rng.uniform(0.1, 3.9, n), 0.8 * np.sin(angle)]


def naive_ffd(stu, control_points):
    """Per-vertex loop over the triple Bernstein sum (the baseline), from each (s, t, u)."""
    L, M, N = (n - 1 for n in control_points.shape[:3])
    P = control_points.tolist()
    cL = [math.comb(L, i) for i in range(L + 1)]
    cM = [math.comb(M, j) for j in range(M + 1)]
    cN = [math.comb(N, k) for k in range(N + 1)]
    out = np.empty((len(stu), 3))
    for v, (s, t, u) in enumerate(stu.tolist()):
        x = y = z = 0.0
        for i in range(L + 1):
            bi = cL[i] * (1 - s) ** (L - i) * s**i
            for j in range(M + 1):
                bij = bi * cM[j] * (1 - t) ** (M - j) * t**j
                for k in range(N + 1):
                    w = bij * cN[k] * (1 - u) ** (N - k) * u**k
                    p = P[i][j][k]
                    x += w * p[0]
                    y += w * p[1]
                    z += w * p[2]
        out[v] = x, y, z
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=100_000)
    parser.add_argument("--loop-vertices", type=int, default=300)
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(0)
    lattice = Lattice([-1.0, 0.0, -1.0], np.diag([2.0, 4.0, 2.0]), SHAPE)
    lattice.control_points = lattice.grid + rng.normal(0.0, 0.15, lattice.grid.shape)
    largest = max(args.vertices, args.loop_vertices)
    vertices = tube(rng, largest)

    k = args.loop_vertices
    bound = lattice.bind(vertices[:k])
    reference = lattice.deform(vertices[:k])
    np.testing.assert_allclose(bound.deform(), reference, rtol=0, atol=1e-12)
    stu = lattice.local_coordinates(vertices[:k])
    np.testing.assert_allclose(naive_ffd(stu, lattice.control_points), reference, atol=1e-12)

    sizes = sorted({s for s in (1_000, 10_000, 100_000, args.vertices) if s <= largest})
    setup, fast, readable, slow = [], [], [], []
    for n in sizes:
        v = vertices[:n]
        setup.append(best_time(lambda v=v: lattice.bind(v), repeat=3))
        mesh = lattice.bind(v)
        fast.append(best_time(mesh.deform, repeat=15))
        readable.append(best_time(lambda v=v: lattice.deform(v), repeat=3))
        m = min(n, k)
        part = lattice.local_coordinates(v[:m])
        loop = best_time(lambda part=part: naive_ffd(part, lattice.control_points), repeat=3)
        slow.append(loop * n / m)
    rows = [
        (f"{n:,}", setup[i] * 1e3, fast[i] * 1e3, readable[i] * 1e3, slow[i] * 1e3,
         slow[i] / fast[i])
        for i, n in enumerate(sizes)
    ]
    print(f"free-form deformation of a tube, lattice of {SHAPE[0]} x {SHAPE[1]} x {SHAPE[2]} "
          f"control points (L = M = N = 4); loop timed on {k:,} vertices and scaled; "
          f"{machine_load()}\n")
    print(markdown_table(["vertices", "bind once (ms)", "BoundPoints.deform (ms)",
                          "Lattice.deform (ms)", "Python loop (ms)", "speed-up"], rows))
    at = sizes.index(100_000) if 100_000 in sizes else len(sizes) - 1
    print(f"\ntarget at 100,000 vertices: under 20 ms per deformation and >= 50x; got "
          f"{fast[at] * 1e3:.1f} ms and {slow[at] / fast[at]:.0f}x at {sizes[at]:,}")
    if args.plot:
        plot_scaling(args.plot, sizes, {"BoundPoints.deform (weights bound)": fast,
                                        "Lattice.deform (readable, every call)": readable,
                                        "bind once": setup, "per-vertex loop": slow},
                     "vertices", "Free-form deformation, 5 x 5 x 5 control points")


if __name__ == "__main__":
    main()
