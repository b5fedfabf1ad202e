"""Stepping a flock: k-d tree neighbour search against all-pairs (N^2) searches.

Usage: python benchmarks/bench_boids.py [--sizes 1000 2000 10000 100000] [--plot scaling.png]

Every flock has the same density (about 12 visible neighbours per boid within the
perception radius 2, field of view 270 degrees), migrates along +x above a ground plane and
feels separation, alignment, cohesion, avoidance, migration and wander, negotiated by
acceleration allocation. Two N^2 baselines replace only the neighbour search, measured in the
same run: the obvious vectorised numpy version (broadcast every difference p_j - p_i, in
blocks of rows), and scipy's ``cdist`` (C loops; the strongest all-pairs version at hand,
``find_neighbours(method="brute")``). All three give the same step (checked). One step at
100,000 boids is timed once (about a second); the N^2 steps are timed up to 5,000 boids.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, markdown_table  # noqa: E402

from sandbox.flocking import Flock, FlockParams, MigrationGoal, PlaneObstacle, find_neighbours

RADIUS = 2.0
NEIGHBOURS = 15.0  # boids per perception ball before the field of view cuts it


def numpy_pairs(p, radius):
    """The obvious vectorised N^2 search: every difference by broadcasting, blocks of rows."""
    n = p.shape[0]
    block = max(1, 2_000_000 // n)
    rows, cols = [], []
    for start in range(0, n, block):
        d = p[None, :, :] - p[start:start + block, None, :]
        a, b = np.nonzero(np.einsum("abi,abi->ab", d, d) <= radius * radius)
        keep = b > a + start
        rows.append(a[keep] + start)
        cols.append(b[keep])
    return np.concatenate(rows), np.concatenate(cols)


def numpy_neighbours(p, radius, v, fov, max_neighbours=None):
    """find_neighbours with :func:`numpy_pairs` as its pair search."""
    return find_neighbours(p, radius, v, fov, max_neighbours, method=numpy_pairs)


class CdistFlock(Flock):
    """The same flock with the all-pairs search by scipy's cdist."""

    def neighbours(self):
        pr = self.params
        return find_neighbours(self.positions, pr.radius, self.velocities, pr.fov,
                               pr.max_neighbours, method="brute")


class NumpyFlock(Flock):
    """The same flock with the all-pairs search by numpy broadcasting."""

    def neighbours(self):
        pr = self.params
        return numpy_neighbours(self.positions, pr.radius, self.velocities, pr.fov,
                                pr.max_neighbours)


def make_flock(n, seed=0, cls=Flock):
    rng = np.random.default_rng(seed)
    params = FlockParams(radius=RADIUS, fov=270.0, separation_radius=1.0,
                         migration=MigrationGoal((1.0, 0.0, 0.0)),
                         obstacles=(PlaneObstacle((0.0, -1.0, 0.0), (0.0, 1.0, 0.0)),),
                         weights={"wander": 0.2})
    side = (n * (4 / 3 * np.pi * RADIUS**3) / NEIGHBOURS) ** (1 / 3)
    p = rng.uniform(0.0, side, (n, 3))
    v = params.cruise_speed * (np.array([1.0, 0.0, 0.0]) + 0.5 * rng.standard_normal((n, 3)))
    return cls(p, v, params, rng)


def time_step(n, cls=Flock, repeat=5):
    flock = make_flock(n, cls=cls)
    flock.step(1 / 30)                                   # warm up
    return best_time(lambda: flock.step(1 / 30), repeat=repeat)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 2000, 10_000, 100_000])
    parser.add_argument("--brute-limit", type=int, default=5000,
                        help="largest flock stepped with the N^2 search")
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    check_the_searches_agree()
    sizes = sorted(set(args.sizes) | {2000})
    fast, slow_sizes, slow = time_steps(sizes, args.brute_limit)
    search = time_search_alone(2000)
    report(sizes, fast, slow_sizes, slow, search)
    if args.plot:
        _plot(args.plot, sizes, fast, slow_sizes, slow)
        print(f"scaling plot written to {args.plot}")


def check_the_searches_agree(n=1500, steps=3):
    """The three searches give the same step."""
    flocks = [make_flock(n, cls=cls) for cls in (Flock, CdistFlock, NumpyFlock)]
    for _ in range(steps):
        for flock in flocks:
            flock.step(1 / 30)
    for other in flocks[1:]:
        np.testing.assert_allclose(flocks[0].positions, other.positions, atol=1e-9)


def time_steps(sizes, brute_limit):
    """Time per step of the k-d tree flock at every size, and of the N^2 ones up to the limit."""
    # all k-d tree steps first: the N^2 baselines churn through large temporaries, which
    # slows the allocations of whatever runs next
    fast = [time_step(n, repeat=1 if n >= 50_000 else 25) for n in sizes]
    slow, slow_sizes = {"cdist": [], "numpy": []}, [n for n in sizes if n <= brute_limit]
    for n in slow_sizes:
        for name, cls in (("cdist", CdistFlock), ("numpy", NumpyFlock)):
            slow[name].append(time_step(n, cls, repeat=7))
    return fast, slow_sizes, slow


def time_search_alone(n):
    """The neighbour search alone, by each method, at n boids."""
    flock = make_flock(n)
    p, v = flock.positions.copy(), flock.velocities.copy()
    return {
        "k-d tree": best_time(lambda: find_neighbours(p, RADIUS, v, 270.0), repeat=25),
        "cdist N^2": best_time(lambda: find_neighbours(p, RADIUS, v, 270.0, method="brute"),
                               repeat=5),
        "numpy N^2": best_time(lambda: numpy_neighbours(p, RADIUS, v, 270.0), repeat=5),
    }


def report(sizes, fast, slow_sizes, slow, search):
    """The table, the search alone, and the target line."""
    rows = []
    for k, n in enumerate(sizes):
        flock = make_flock(n)
        pairs = find_neighbours(flock.positions, RADIUS, flock.velocities, 270.0).i.size / n
        row = [f"{n:,}", f"{pairs:.1f}", fast[k] * 1e3]
        if n in slow_sizes:
            b = slow_sizes.index(n)
            row += [slow["cdist"][b] * 1e3, slow["cdist"][b] / fast[k],
                    slow["numpy"][b] * 1e3, slow["numpy"][b] / fast[k]]
        else:
            row += ["-"] * 4
        rows.append(row)
    print("Flock step (allocation, 6 urges, field of view 270 deg): best of several runs; "
          "100,000 boids: one step\n")
    print(markdown_table(["boids", "visible neighbours", "k-d tree step (ms)",
                          "cdist N^2 step (ms)", "speed-up", "numpy N^2 step (ms)",
                          "speed-up"], rows))
    print("\nneighbour search alone at 2,000 boids: " + ", ".join(
        f"{k} {t * 1e3:.2f} ms" for k, t in search.items())
        + f"; speed-up {search['cdist N^2'] / search['k-d tree']:.0f}x (cdist), "
        f"{search['numpy N^2'] / search['k-d tree']:.0f}x (numpy)")
    at10k = f"{fast[sizes.index(10_000)] * 1e3:.1f} ms" if 10_000 in sizes else "not run"
    if 2000 in slow_sizes:
        k2, f2 = slow_sizes.index(2000), fast[sizes.index(2000)]
        at2k = (f"{slow['numpy'][k2] / f2:.0f}x against numpy broadcasting, "
                f"{slow['cdist'][k2] / f2:.0f}x against cdist")
    else:
        at2k = "not run"
    print(f"\ntargets: 10,000 boids under 33 ms per step (got {at10k}); at 2,000 boids >= 20x "
          f"the N^2 step (got {at2k})")


def _plot(path, sizes, fast, slow_sizes, slow):
    """Like common.plot_scaling, with the baselines on their own sizes and an N log N guide."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.2), dpi=110)
    ax = fig.add_subplot()
    ax.loglog(sizes, fast, "o-", label="k-d tree step")
    ax.loglog(slow_sizes, slow["cdist"], "s-", label="all pairs by cdist (N$^2$)")
    ax.loglog(slow_sizes, slow["numpy"], "^-", label="all pairs by numpy (N$^2$)")
    ref = np.array(sizes, dtype=float)
    ax.loglog(ref, fast[0] * ref * np.log(ref) / (ref[0] * np.log(ref[0])), ":", color="0.5",
              label="N log N through the first point")
    ax.axhline(1 / 30, color="tab:red", lw=0.8, ls="--", label="33 ms")
    ax.set_xlabel("boids")
    ax.set_ylabel("time per step (s)")
    ax.set_title("Time per flock step")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)


if __name__ == "__main__":
    main()
