"""Surface distances from one seed on a 50,000-vertex mesh: scipy's Dijkstra against a
plain-Python Dijkstra with heapq.

Usage: python benchmarks/bench_surface_distance.py [--vertices 50000] [--naive-limit 20000]
       [--plot scaling.png]

The mesh is a square grid of about ``n`` vertices (two triangles per cell) lifted into a
wavy surface, the seed one vertex near its middle. :func:`surface_distances` is timed with
its input checks and the building of the edge graph from the triangles; so is the baseline,
which builds an adjacency dict from the triangles' sides and runs the textbook heap loop.
The baseline is timed on meshes of up to ``--naive-limit`` vertices and, beyond, scaled by
n log n from the largest of them (marked "scaled"). Both are checked to agree first. The
``local_deform`` column is a whole surface pull (distances, kernel, move) on the same mesh.
"""

from __future__ import annotations

import argparse
import heapq
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, machine_load, markdown_table, plot_scaling  # noqa: E402

from sandbox.deformation.local import local_deform, surface_distances
from sandbox.deformation.meshes import grid_mesh


def wavy_grid(n):
    """A grid of about n vertices over the unit square, lifted by a gentle wave."""
    side = max(2, round(math.sqrt(n)))
    mesh = grid_mesh((side, side), (1.0 / (side - 1), 1.0 / (side - 1)))
    v = mesh.vertices.copy()
    v[:, 2] = 0.1 * np.sin(6 * v[:, 0]) * np.cos(4 * v[:, 1])
    return v, mesh.faces, (side // 2) * side + side // 2


def naive_distances(vertices, faces, seed):
    """Plain-Python Dijkstra: an adjacency dict from the triangles' sides, then heapq."""
    points = vertices.tolist()
    neighbours = [dict() for _ in points]
    for a, b, c in faces.tolist():
        for i, j in ((a, b), (b, c), (c, a)):
            if i != j:
                length = math.dist(points[i], points[j])
                neighbours[i][j] = neighbours[j][i] = length
    dist = [math.inf] * len(points)
    dist[seed] = 0.0
    heap = [(0.0, seed)]
    while heap:
        d, i = heapq.heappop(heap)
        if d > dist[i]:
            continue
        for j, length in neighbours[i].items():
            if d + length < dist[j]:
                dist[j] = d + length
                heapq.heappush(heap, (d + length, j))
    return dist


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=50_000)
    parser.add_argument("--naive-limit", type=int, default=20_000,
                        help="largest mesh the Python loop is timed on")
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    sizes = sorted({s for s in (1_000, 5_000, 20_000, 50_000) if s < args.vertices}
                   | {args.vertices})
    meshes = [wavy_grid(n) for n in sizes]
    v, f, seed = meshes[0]
    np.testing.assert_allclose(surface_distances(v, f, seed), naive_distances(v, f, seed),
                               rtol=1e-12)

    counts, fast, pull, slow, how = [], [], [], [], []
    measured = None  # (vertices, seconds) of the largest mesh the loop ran on
    for mesh in meshes:
        n = len(mesh[0])
        counts.append(n)
        fast.append(best_time(lambda m=mesh: surface_distances(*m), repeat=9))
        pull.append(best_time(lambda m=mesh: local_deform(*m, [0, 0, 0.1], radius=0.3),
                              repeat=9))
        if n <= args.naive_limit or measured is None:
            slow.append(best_time(lambda m=mesh: naive_distances(*m), repeat=3))
            measured = (n, slow[-1])
            how.append("timed")
        else:
            k, t = measured
            slow.append(t * (n * math.log(n)) / (k * math.log(k)))
            how.append("scaled")
    rows = [(f"{n:,}", fast[i] * 1e3, pull[i] * 1e3, slow[i] * 1e3, how[i], slow[i] / fast[i])
            for i, n in enumerate(counts)]
    print(f"surface distances from one seed on a wavy grid; {machine_load()}\n")
    print(markdown_table(["vertices", "surface_distances (ms)", "local_deform (ms)",
                          "Python heapq Dijkstra (ms)", "loop", "speed-up"], rows))
    at = len(counts) - 1
    print(f"\ntarget at 50,000 vertices: under 100 ms; got {fast[at] * 1e3:.1f} ms "
          f"({slow[at] / fast[at]:.0f}x the Python loop) at {counts[at]:,}")
    if args.plot:
        plot_scaling(args.plot, counts, {"surface_distances (scipy dijkstra)": fast,
                                         "local_deform (surface)": pull,
                                         "Python heapq Dijkstra": slow},
                     "vertices", "Surface distances from one seed")


if __name__ == "__main__":
    main()
