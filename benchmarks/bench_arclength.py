"""u(s) on an arc-length table: vectorised search against per-sample bisection in Python,
and the accuracy of Newton-refined u(s).

Usage: python benchmarks/bench_arclength.py [--samples 1000000] [--plot scaling.png]

Part 1 times ``ArcLengthTable.u(s)`` (np.searchsorted plus linear interpolation) for up
to 10^6 values of s on a 1000-entry table, against a plain-Python loop that bisects the
same table one value at a time and interpolates. Both run in this process; the loop is
timed on at most 20,000 values and its time scaled linearly (it is O(m log n) with a
constant per value), and the two answers are compared on that subset.

Part 2 refines u(s) by Newton-Raphson (tol 1e-12 of the length, max_iter 4) on the
test curves and reports the largest number of iterations used and the largest error in
arc length relative to the length, judged by closed forms where the curve has one and by
scipy.integrate.quad otherwise, for both starting points (quadratic and linear).
Nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np
from scipy import integrate

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, markdown_table, plot_scaling  # noqa: E402

from sandbox.keyframing import Track  # noqa: E402
from sandbox.motion import ArcLengthTable, CircleArc, ConvergenceWarning, CubicBezier, Helix  # noqa: E402  # noqa: E402


class Bezier(CubicBezier):
    """Control points (0,0),(0,1),(1,1),(1,0): length exactly 2."""

    def s(self, u):
        return 1.5 * u + (1 - (1 - 2 * u) ** 3) / 4


def keyframe_path() -> tuple[Track, np.ndarray]:
    """A 3-D Catmull-Rom track through 8 keys with zero end tangents (starts and stops at rest)."""
    rng = np.random.default_rng(1)
    times = np.cumsum(rng.uniform(0.5, 1.5, 8)) - 0.5
    keys = np.cumsum(rng.normal(size=(8, 3)), axis=0)
    return Track(times, keys, interpolation="catmull-rom", ends="zero"), times


def bisection_u(u_nodes: list, s_nodes: list, s_values: list) -> list:
    """The baseline: bisect the table for each value, then interpolate linearly."""
    out = []
    last = len(s_nodes) - 1
    for target in s_values:
        lo, hi = 0, last
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if s_nodes[mid] <= target:
                lo = mid
            else:
                hi = mid
        frac = (target - s_nodes[lo]) / (s_nodes[hi] - s_nodes[lo])
        out.append(u_nodes[lo] + frac * (u_nodes[hi] - u_nodes[lo]))
    return out


def quad_s(curve, u0: float, u: float, points=None) -> float:
    speed = lambda x: float(np.linalg.norm(curve.derivative(np.array([x]))))  # noqa: E731
    inside = None if points is None else [p for p in points if u0 < p < u] or None
    return integrate.quad(speed, u0, u, points=inside, epsabs=0, epsrel=1e-13, limit=200)[0]


def newton_rows(m: int, rng: np.random.Generator) -> list[tuple]:
    track, keys = keyframe_path()
    cases = [
        ("helix", Helix(), 0.0, 4 * np.pi, None),
        ("circle arc (speed 0 at u0)", CircleArc(), 0.0, 1.0, None),
        ("cubic Bezier (length 2)", Bezier(), 0.0, 1.0, None),
        ("keyframe Track (8 keys, zero ends)", track, float(keys[0]), float(keys[-1]), keys),
    ]
    rows = []
    for name, curve, u0, u1, points in cases:
        table = ArcLengthTable(curve, u0, u1, 1000, breakpoints=points)
        s = rng.uniform(0, table.length, m)
        for start in ("quadratic", "linear"):
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", ConvergenceWarning)
                seconds = best_time(lambda: table.u(s, newton=True, start=start), repeat=3)
                u, iterations = table.u(s, newton=True, start=start, return_iterations=True)
            if hasattr(curve, "s"):
                error = np.abs(curve.s(u) - s).max() / table.length
                judge = "closed form"
            else:  # quad on a subset, including the values that needed the most iterations
                pick = np.unique(np.concatenate([np.argsort(iterations)[-100:], np.arange(200)]))
                error = max(abs(quad_s(curve, u0, float(u[i]), points) - s[i]) for i in pick) / table.length
                judge = f"quad ({pick.size} values)"
            rows.append((name, start, int(iterations.max()), float(iterations.mean()),
                         float(error), judge, seconds * 1e3, "yes" if caught else "no"))
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--newton-samples", type=int, default=100_000)
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(0)
    table = ArcLengthTable(Bezier(), 0.0, 1.0, 1000)
    u_nodes, s_nodes = table.u_nodes.tolist(), table.s_nodes.tolist()
    check = rng.uniform(0, table.length, 20_000)
    np.testing.assert_allclose(bisection_u(u_nodes, s_nodes, check.tolist()), table.u(check), atol=1e-13)

    sizes = sorted({m for m in (10**3, 10**4, 10**5) if m < args.samples} | {args.samples})
    fast, slow = [], []
    for m in sizes:
        s = rng.uniform(0, table.length, m)
        fast.append(best_time(lambda: table.u(s), repeat=7))
        k = min(m, 20_000)
        part = s[:k].tolist()
        slow.append(best_time(lambda: bisection_u(u_nodes, s_nodes, part), repeat=3) * m / k)
    rows = [(f"{m:,}", fast[i] * 1e3, slow[i] * 1e3, slow[i] / fast[i]) for i, m in enumerate(sizes)]
    print(f"u(s) on a 1000-entry table (cubic Bezier), up to {args.samples:,} values of s "
          "(Python bisection timed on <= 20,000 values and scaled linearly)\n")
    print(markdown_table(["values of s", "table.u (ms)", "Python bisection (ms)", "speed-up"], rows))
    print(f"\ntarget: speed-up >= 20 at 10^6 values; got {slow[-1] / fast[-1]:.0f}x")

    print(f"\nNewton-refined u(s), tol = 1e-12 of the length, max_iter = 4, 1000-entry table, "
          f"{args.newton_samples:,} random values of s per curve\n")
    newton = newton_rows(args.newton_samples, rng)
    print(markdown_table(["curve", "start", "max iterations", "mean iterations",
                          "max |s(u) - s| / length", "judged by", "time (ms)", "warned"], newton))
    worst = max(r[4] for r in newton if r[1] == "quadratic")
    most = max(r[2] for r in newton if r[1] == "quadratic")
    print(f"\ntarget: error <= 1e-9 with <= 4 iterations (default quadratic start); got "
          f"{worst:.2g} with at most {most}")
    if args.plot:
        plot_scaling(args.plot, sizes, {"ArcLengthTable.u (numpy)": fast, "per-sample bisection": slow},
                     "values of s", "u(s) on a 1000-entry arc-length table")


if __name__ == "__main__":
    main()
