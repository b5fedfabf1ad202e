"""Blending 17 FACS action units on faces of growing size: sandbox.face.facs.blend against a
per-vertex Python loop, in the same process.

Usage: python benchmarks/bench_face.py [--plot scaling.png]

The loop adds ``a_k * D_k[i]`` vertex by vertex and AU by AU (the formula written out); it
runs on at most 1,000 vertices and its time is scaled linearly. The 17 AUs are the issue's
list (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 16, 17, 20, 23, 25, 26), both halves of the sided
ones: 30 displacement fields. The one-off costs (building the face, its fields) are
reported separately.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, markdown_table, plot_scaling  # noqa: E402

from sandbox.face import (
    action_unit_displacements,
    blend,
    generic_face,
)
from sandbox.face.facs import component_weights  # noqa: E402

AUS = (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 16, 17, 20, 23, 25, 26)


def naive_blend(vertices, fields, weights, rows):
    """Per-vertex, per-AU Python loop over lists (the baseline)."""
    out = []
    for i in rows:
        x, y, z = vertices[i]
        for key, a in weights:
            dx, dy, dz = fields[key][i]
            x, y, z = x + a * dx, y + a * dy, z + a * dz
        out.append((x, y, z))
    return np.array(out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(0)
    intensities = {n: float(rng.uniform(0.2, 0.6)) for n in AUS}
    halves = component_weights(intensities)
    rows, sizes, fast, slow = [], [], [], []
    for density in (0.5, 0.9, 1.3, 1.8):
        t0 = time.perf_counter()
        face = generic_face(density)
        built = time.perf_counter() - t0
        t0 = time.perf_counter()
        fields = action_unit_displacements(face, sided=True)
        fielded = time.perf_counter() - t0
        n = face.n_vertices
        vlist = face.vertices.tolist()
        flist = {k: fields[k].tolist() for k in halves}
        weights = list(halves.items())
        subset = rng.choice(n, min(n, 1000), replace=False)
        np.testing.assert_allclose(naive_blend(vlist, flist, weights, subset),
                                   blend(face, intensities)[subset], atol=1e-12)
        t_fast = best_time(lambda: blend(face, intensities), repeat=50)
        t_slow = best_time(lambda: naive_blend(vlist, flist, weights, subset), repeat=3) * n / subset.size
        sizes.append(n)
        fast.append(t_fast)
        slow.append(t_slow)
        rows.append((f"{n:,}", t_fast * 1e3, t_slow * 1e3, t_slow / t_fast, built, fielded))
    print(f"blend of {len(AUS)} action units ({len(halves)} fields with the halves); "
          f"loop timed on <= 1,000 vertices and scaled\n")
    print(markdown_table(["vertices", "blend (ms)", "Python loop (ms)", "speed-up",
                          "build face (s)", "build fields (s)"], rows))
    at = int(np.argmin([abs(s - 5000) for s in sizes]))
    print(f"\ntarget: under 1 ms per blend on a 5,000-vertex face; got {fast[at] * 1e3:.3f} ms "
          f"on {sizes[at]:,} vertices ({slow[at] / fast[at]:.0f}x the loop)")
    if args.plot:
        plot_scaling(args.plot, sizes, {"blend (numpy)": fast, "per-vertex loop": slow},
                     "vertices", f"Blending {len(AUS)} action units")


if __name__ == "__main__":
    main()
