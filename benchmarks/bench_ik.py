"""Damped least squares IK on a 20-joint chain: time per solve and success rate.

Usage: python benchmarks/bench_ik.py [--targets 200] [--joints 20] [--contrast] [--plot ik.png]

Targets are FK of seeded random poses (each angle uniform in ±45°), so every one is
reachable. Each solve runs to 1e-4 (in units of the chain's 1 m reach) with at most 200
iterations; success means the report says converged, checked again here by an independent
FK call. Two starts: the straight rest pose (a singular pose, the hardest case for the
Jacobian) and a random pose. ``--contrast`` adds pinv, transpose and CCD from the rest pose.
``--plot`` draws the median time against the number of joints.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import markdown_table, plot_scaling  # noqa: E402

from sandbox.kinematics import (  # noqa: E402
    forward_kinematics,
    joint_positions,
    planar_chain,
    solve,
)

TOL = 1e-4


def run(chain, targets, starts, method, max_iter=200, damping=0.1):
    """Time each solve; return times (s), converged flags and iteration counts."""
    times, ok, iterations = [], [], []
    for target, start in zip(targets, starts):
        t0 = time.perf_counter()
        pose, report = solve(chain, start, {"tip": target}, method=method, tol=TOL,
                             max_iter=max_iter, damping=damping)
        times.append(time.perf_counter() - t0)
        reached = np.linalg.norm(forward_kinematics(chain, pose)[-1, :3, 3] - target) <= TOL
        if report.converged != reached:
            raise AssertionError(f"report and FK disagree: {report.summary()}")
        ok.append(report.converged)
        iterations.append(report.iterations)
    return np.array(times), np.array(ok), np.array(iterations)


def row(label, times, ok, iterations):
    return (label, float(np.median(times) * 1e3), float(np.percentile(times, 95) * 1e3),
            f"{100 * ok.mean():.1f} %", int(np.median(iterations)), int(iterations.max()),
            float(np.sum(times) / max(iterations.sum(), 1) * 1e6))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--targets", type=int, default=200)
    parser.add_argument("--joints", type=int, default=20)
    parser.add_argument("--contrast", action="store_true", help="also time pinv, transpose, CCD")
    parser.add_argument("--plot", help="write median time against chain length to this PNG")
    args = parser.parse_args(argv)

    n = args.joints
    chain = planar_chain(n, 1.0 / n)
    rng = np.random.default_rng(0)
    truths = rng.uniform(-np.pi / 4, np.pi / 4, (args.targets, n))
    targets = joint_positions(chain, truths)[:, -1]
    distance = np.linalg.norm(targets, axis=1)
    rest = np.zeros((args.targets, n))
    random_starts = rng.uniform(-np.pi / 4, np.pi / 4, (args.targets, n))
    solve(chain, rest[0], {"tip": targets[0]})  # warm-up

    rows = [row("dls, from the straight rest pose", *run(chain, targets, rest, "dls")),
            row("dls, from a random pose", *run(chain, targets, random_starts, "dls"))]
    if args.contrast:
        for method in ("pinv", "transpose", "ccd"):
            rows.append(row(f"{method}, from the rest pose (<= 500 iterations)",
                            *run(chain, targets, rest, method, max_iter=500)))
    print(f"{n}-joint planar chain (reach 1), {args.targets} seeded reachable targets at "
          f"distance {distance.min():.2f}-{distance.max():.2f} (median {np.median(distance):.2f}); "
          f"tol {TOL:g}, damping 0.1\n")
    print(markdown_table(["solver and start", "median (ms)", "p95 (ms)", "converged",
                          "median iter.", "max iter.", "per iteration incl. set-up (us)"], rows))
    print(f"\ntarget: median < 2 ms and >= 95 % converged; got {rows[0][1]:.2f} ms and "
          f"{rows[0][3]} (from rest), {rows[1][1]:.2f} ms and {rows[1][3]} (from random poses)")

    if args.plot:
        sizes = [5, 10, 20, 40, 80]
        medians = []
        for m in sizes:
            c = planar_chain(m, 1.0 / m)
            t = joint_positions(c, rng.uniform(-np.pi / 4, np.pi / 4, (50, m)))[:, -1]
            medians.append(float(np.median(run(c, t, np.zeros((50, m)), "dls")[0])))
        plot_scaling(args.plot, sizes, {"DLS median per solve": medians}, "joints",
                     "Damped least squares IK to 1e-4")


if __name__ == "__main__":
    main()
