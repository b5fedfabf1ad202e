"""Evaluating a 100-key TCB track: vectorised Track against a per-sample Python loop.

Usage: python benchmarks/bench_keyframes.py [--samples 1000000] [--plot scaling.png]

The loop evaluates the same Kochanek-Bartels formula one sample at a time (bisect for the
segment, then the Hermite basis); it runs on a subset and its time is scaled linearly.
"""

from __future__ import annotations

import argparse
import bisect
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, markdown_table, plot_scaling  # noqa: E402

from sandbox.keyframing import Track  # noqa: E402


def naive_evaluate(times, values, incoming, outgoing, samples):
    """Per-sample loop over the cubic Hermite formula (the baseline)."""
    times = times.tolist()
    out = []
    for t in samples.tolist():
        k = min(max(bisect.bisect_right(times, t) - 1, 0), len(times) - 2)
        h = times[k + 1] - times[k]
        x = (t - times[k]) / h
        h00 = 2 * x**3 - 3 * x**2 + 1
        h10 = x**3 - 2 * x**2 + x
        h01 = -2 * x**3 + 3 * x**2
        h11 = x**3 - x**2
        out.append(h00 * values[k] + h10 * h * outgoing[k] + h01 * values[k + 1] + h11 * h * incoming[k + 1])
    return np.array(out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(0)
    n = 100
    times = np.cumsum(rng.uniform(0.1, 1.0, n))
    values = rng.normal(size=n)
    tcb = [rng.uniform(-0.5, 0.5, n) for _ in range(3)]
    track = Track(times, values, "tcb", *tcb)
    incoming, outgoing = track.tangents
    vals, tin, tout = values.tolist(), incoming.tolist(), outgoing.tolist()

    subset = rng.uniform(times[0], times[-1], 20_000)
    np.testing.assert_allclose(naive_evaluate(times, vals, tin, tout, subset), track(subset), atol=1e-10)

    sizes = [10**3, 10**4, 10**5, args.samples]
    fast, slow = [], []
    for m in sizes:
        samples = rng.uniform(times[0], times[-1], m)
        fast.append(best_time(lambda: track(samples), repeat=7))
        k = min(m, 20_000)
        part = samples[:k]
        slow.append(best_time(lambda: naive_evaluate(times, vals, tin, tout, part), repeat=3) * m / k)
    rows = [(f"{m:,}", fast[i] * 1e3, slow[i] * 1e3, slow[i] / fast[i]) for i, m in enumerate(sizes)]
    print(f"100-key TCB track, {args.samples:,} samples at most (loop timed on <= 20,000 and scaled)\n")
    print(markdown_table(["samples", "Track (ms)", "Python loop (ms)", "speed-up"], rows))
    print(f"\ntarget: speed-up >= 50 and Track under 50 ms at 10^6 samples; "
          f"got {slow[-1] / fast[-1]:.0f}x and {fast[-1] * 1e3:.1f} ms")
    if args.plot:
        plot_scaling(args.plot, sizes, {"Track (numpy)": fast, "per-sample loop": slow},
                     "samples", "Evaluating a 100-key TCB track")


if __name__ == "__main__":
    main()
