"""Speed of the quaternion core: vectorised slerp and quaternion -> matrix against a
per-sample Python loop and against scipy.spatial.transform, all in one process.

Usage::

    python benchmarks/bench_quaternion.py                  # markdown table, n = 10^6
    python benchmarks/bench_quaternion.py --plot out.png   # also time vs n, log-log

Two per-sample baselines, each run on a subset and scaled linearly to n (the table says
so): a loop of plain-Python float arithmetic (``--loop-n``, default 10^4 samples), the
fastest thing a student could write without numpy; and a loop calling the sandbox
function once per sample (``--call-n``, default 2*10^3), the cost of not batching.
All times are the best of ``--repeat`` rounds with garbage collection paused; within a
round the five contenders run one after the other, so that on a shared, noisy machine all
of them sample the same load (a ratio of bests taken minutes apart can be off by 2x). The
scipy slerp row evaluates ``Slerp(times, rotations)`` over a chain of n + 1 keys at one
time per interval, which interpolates exactly the same n pairs (key k to key k + 1);
its construction is included, as the sandbox call does all its work per call too.
A fifth column, the "write floor", is the time to allocate and fill an array the size of
the result (n x 4 or n x 3 x 3 float64) and nothing else: no numpy code producing that
result can be faster, so loop / floor bounds the ratio any vectorised version can reach.
Figures are ratios on this machine, not promises: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import gc
import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import machine_load  # noqa: E402

from sandbox.rotations import (
    matrix_from_quat,
    quat_slerp,
    random_quat,
)


def naive_slerp(q0: list, q1: list, t: float) -> list:
    """Slerp of one pair in plain Python, as a student would first write it."""
    dot = sum(a * b for a, b in zip(q0, q1))
    if dot < 0:
        q1, dot = [-b for b in q1], -dot
    theta = math.acos(min(1.0, dot))
    if theta < 1e-9:
        return list(q0)
    s = math.sin(theta)
    w0, w1 = math.sin((1 - t) * theta) / s, math.sin(t * theta) / s
    return [w0 * a + w1 * b for a, b in zip(q0, q1)]


def naive_matrix(q: list) -> list:
    s, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - s * z), 2 * (x * z + s * y)],
            [2 * (x * y + s * z), 1 - 2 * (x * x + z * z), 2 * (y * z - s * x)],
            [2 * (x * z - s * y), 2 * (y * z + s * x), 1 - 2 * (x * x + y * y)]]


def interleaved_best(funcs: dict, repeat: int) -> dict:
    """Best wall time of each function over ``repeat`` rounds; each round runs every function
    once, in turn, so that they all sample the same machine load. GC paused throughout."""
    best = {name: math.inf for name in funcs}
    enabled = gc.isenabled()
    gc.disable()
    try:
        for _ in range(repeat):
            for name, func in funcs.items():
                start = time.perf_counter()
                func()
                best[name] = min(best[name], time.perf_counter() - start)
    finally:
        if enabled:
            gc.enable()
    return best


def to_scipy(q: np.ndarray) -> np.ndarray:
    return np.roll(q, -1, axis=-1)


def measure(n: int, loop_n: int, call_n: int, repeat: int, rng: np.random.Generator) -> dict:
    """Seconds for n samples of each operation: sandbox, scipy, and both loops scaled to n."""
    keys = random_quat(rng, n + 1)
    q0, q1, t = keys[:-1], keys[1:], rng.uniform(0, 1, n)
    m = min(loop_n, n)
    q0_list, q1_list, t_list = q0[:m].tolist(), q1[:m].tolist(), t[:m].tolist()
    chain = Rotation.from_quat(to_scipy(keys))
    at = np.arange(n) + t

    ours = quat_slerp(q0, q1, t)
    theirs = np.roll(Slerp(np.arange(n + 1.0), chain)(at).as_quat(), 1, axis=-1)
    agree = np.minimum(np.abs(ours - theirs).max(-1), np.abs(ours + theirs).max(-1)).max()
    agree_m = np.abs(matrix_from_quat(q0) - Rotation.from_quat(to_scipy(q0)).as_matrix()).max()
    assert agree < 1e-9 and agree_m < 1e-12, "sandbox and scipy disagree"  # values, not speed

    c = min(call_n, n)
    scale, call_scale = n / m, n / c
    results = {}
    for name, contenders in {
        "slerp": {
            "sandbox": lambda: quat_slerp(q0, q1, t),
            "scipy": lambda: Slerp(np.arange(n + 1.0), chain)(at),
            "loop": lambda: [naive_slerp(a, b, u) for a, b, u in zip(q0_list, q1_list, t_list)],
            "calls": lambda: [quat_slerp(q0[i], q1[i], t[i]) for i in range(c)],
            "floor": lambda: np.empty((n, 4)).fill(0.0),
        },
        "matrix_from_quat": {
            "sandbox": lambda: matrix_from_quat(q0),
            "scipy": lambda: Rotation.from_quat(to_scipy(q0)).as_matrix(),
            "loop": lambda: [naive_matrix(a) for a in q0_list],
            "calls": lambda: [matrix_from_quat(q0[i]) for i in range(c)],
            "floor": lambda: np.empty((n, 3, 3)).fill(0.0),
        },
    }.items():
        best = interleaved_best(contenders, repeat)
        results[name] = (best["sandbox"], best["scipy"], scale * best["loop"],
                         call_scale * best["calls"], best["floor"])
    return results


def table(results: dict, n: int, loop_n: int, call_n: int) -> str:
    lines = [
        f"| operation (n = {n:,}) | sandbox (s) | scipy (s) | plain-Python loop (s)* "
        "| loop of sandbox calls (s)** | write floor (s)*** | plain loop / sandbox "
        "| call loop / sandbox | sandbox / scipy | plain loop / floor |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, (ours, scipy_time, loop, calls, floor) in results.items():
        lines.append(f"| {name} | {ours:.4f} | {scipy_time:.4f} | {loop:.2f} | {calls:.1f} | "
                     f"{floor:.4f} | {loop / ours:.0f}x | {calls / ours:.0f}x | "
                     f"{ours / scipy_time:.2f} | {loop / floor:.0f}x |")
    lines += [
        "",
        f"\\* plain-Python float loop timed on the first {min(loop_n, n):,} samples, scaled "
        f"linearly to {n:,}.",
        f"\\** one sandbox call per sample, timed on the first {min(call_n, n):,} samples, "
        f"scaled linearly to {n:,}.",
        "\\*** allocating and filling an array the size of the result, nothing else: the",
        "fastest any numpy version can be, so plain loop / floor caps the reachable ratio.",
        "All columns: best of the repeats, garbage collection paused, same data, same process,",
        "the five contenders interleaved within each round.",
        "",
        "Targets of issue 4 (within 2x of scipy; at least 50x faster than the plain loop):",
    ]
    for name, (ours, scipy_time, loop, _, _) in results.items():
        lines.append(f"- {name}: {ours / scipy_time:.2f}x scipy's time "
                     f"({'met' if ours <= 2 * scipy_time else 'NOT met'}), "
                     f"{loop / ours:.0f}x faster than the loop "
                     f"({'met' if loop >= 50 * ours else 'NOT met'})")
    lines.append(f"(numpy {np.__version__}, {machine_load()})")
    return "\n".join(lines)


def plot(path: str, loop_n: int, call_n: int, repeat: int, seed: int, n_max: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sizes = [10**k for k in range(2, int(round(math.log10(n_max))) + 1)]
    rows = [measure(size, loop_n, call_n, repeat, np.random.default_rng(seed))
            for size in sizes]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, name in zip(axes, ("slerp", "matrix_from_quat")):
        ours, scipy_times, loops, calls, floors = (np.array([r[name][k] for r in rows])
                                                   for k in range(5))
        ax.loglog(sizes, ours, "o-", label="sandbox (vectorised)")
        ax.loglog(sizes, floors, "k:", label="write floor (allocate + fill the result)")
        ax.loglog(sizes, scipy_times, "s-", label="scipy.spatial.transform")
        for times, limit, marker, color, label in (
            (loops, loop_n, "^", "C2", "plain-Python loop"),
            (calls, call_n, "v", "C3", "loop of sandbox calls"),
        ):
            measured = np.array(sizes) <= limit
            ax.loglog(np.array(sizes)[measured], times[measured], marker + "-", color=color,
                      label=label)
            if (~measured).any():  # dashed: scaled linearly from the largest measured subset
                edge = np.flatnonzero(measured)[-1:] if measured.any() else []
                shown = np.concatenate([edge, np.flatnonzero(~measured)]).astype(int)
                ax.loglog(np.array(sizes)[shown], times[shown], marker + "--", color=color,
                          label=f"{label} (scaled from {limit:,})")
        ax.set_title(name)
        ax.set_xlabel("n (samples)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("time (s), best of repeats")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"\nwrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=10**6, help="samples (default 10^6)")
    parser.add_argument("--loop-n", type=int, default=10**4, help="samples, plain loop")
    parser.add_argument("--call-n", type=int, default=2 * 10**3, help="samples, call loop")
    parser.add_argument("--repeat", type=int, default=5, help="interleaved rounds per timing")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--plot", metavar="PNG", help="also draw time vs n to this file")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    results = measure(args.n, args.loop_n, args.call_n, args.repeat, rng)
    print(table(results, args.n, args.loop_n, args.call_n))
    if args.plot:
        plot(args.plot, args.loop_n, args.call_n, args.repeat, args.seed, args.n)


if __name__ == "__main__":
    main()
