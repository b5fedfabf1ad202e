"""Stepping a particle system: time per step against live particles, and the copy floor.

Usage: python benchmarks/bench_particles.py [--counts 20000 100000 1000000] [--plot scaling.png]

Every particle is alive (one burst at t = 0, long lifetimes) and feels gravity, a wind box
covering half the volume, drag, and a ground plane with restitution; the births and deaths
of a steady emitter are timed separately (a fountain in steady state). The floor is a bare
numpy copy of the state arrays a step must read and write (position and velocity, in place
into preallocated arrays): no step can be faster than moving that memory once. Both float64
(the default) and float32 are timed. The naive baseline is a per-particle Python loop doing
the same physics, timed on 2,000 particles and scaled linearly.

The cloud starts 5 to 15 m up, so in the timed steps nobody reaches the ground and the
collider only tests (the common case: a block with no particle below the plane skips the
fix-up). A second case puts the cloud on the ground (centre at y = 1), so that a share of
the particles bounce in every timed step, and reports the bounces per step.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, markdown_table, plot_scaling  # noqa: E402

from sandbox.particles import (
    Drag,
    Gravity,
    ParticleSystem,
    PlaneCollider,
    SphereEmitter,
    Wind,
    fountain,
)

DT = 1 / 60


def make_system(n, dtype=np.float64, height=10.0):
    cloud = SphereEmitter(center=(0.0, height, 0.0), radius=5.0, spread=1.0, burst=n, speed=3.0,
                          speed_sd=1.0, lifetime=1e6)
    forces = [Gravity(), Wind((4.0, 0.0, 0.0), box_min=(0, -100, -100), box_max=(100, 100, 100),
                              k=1.0), Drag(0.2)]
    ps = ParticleSystem([cloud], forces, [PlaneCollider(restitution=0.5)], n, 0, dtype=dtype)
    ps.step(DT)
    assert ps.n_alive == n
    return ps


def python_step(p, v, dt):
    """Per-particle loop with the same physics (gravity, wind in x > 0, drag, ground)."""
    for k in range(len(p)):
        x, y, z = p[k]
        vx, vy, vz = v[k]
        ax, ay, az = -0.2 * vx, -9.81 - 0.2 * vy, -0.2 * vz
        if x >= 0:
            ax += 4.0 - vx
            ay -= vy
            az -= vz
        x, y, z = x + vx * dt + 0.5 * ax * dt * dt, y + vy * dt + 0.5 * ay * dt * dt, \
            z + vz * dt + 0.5 * az * dt * dt
        vx, vy, vz = vx + ax * dt, vy + ay * dt, vz + az * dt
        if y < 0:
            y, vy = -0.5 * y, (-0.5 * vy if vy < 0 else vy)
        p[k] = (x, y, z)
        v[k] = (vx, vy, vz)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", type=int, nargs="+", default=[20_000, 100_000, 1_000_000])
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    small = make_system(2000)
    p, v = small.positions.tolist(), small.velocities.tolist()
    t_loop = best_time(lambda: python_step(p, v, DT), repeat=3) / 2000
    rows, series = time_steps(args.counts, t_loop)
    contact = time_on_the_ground() if 1_000_000 in args.counts else {}
    steady, t_steady = time_steady_fountain()
    report(args.counts, rows, series, contact, steady, t_steady)
    if args.plot:
        plot_scaling(args.plot, args.counts, series, "live particles",
                     "Time per particle-system step")


def time_steps(counts, t_loop):
    """Rows of the table, and the series to plot: steps in both precisions against the floor."""
    rows, series = [], {"float64 step": [], "float32 step": [], "copy floor (float64)": []}
    for n in counts:
        times = {}
        for dtype in (np.float64, np.float32):
            ps = make_system(n, dtype)
            times[dtype] = best_time(lambda ps=ps: ps.step(DT), repeat=9 if n < 500_000 else 5)
        ps = make_system(n)
        dst_p, dst_v = np.empty_like(ps.positions), np.empty_like(ps.velocities)

        def copy(ps=ps, dst_p=dst_p, dst_v=dst_v):
            np.copyto(dst_p, ps.positions)
            np.copyto(dst_v, ps.velocities)

        floor = best_time(copy, repeat=9)
        series["float64 step"].append(times[np.float64])
        series["float32 step"].append(times[np.float32])
        series["copy floor (float64)"].append(floor)
        rows.append((f"{n:,}", times[np.float64] * 1e3, times[np.float32] * 1e3, floor * 1e3,
                     times[np.float64] / floor, t_loop * n * 1e3, t_loop * n / times[np.float64]))
    return rows, series


def time_on_the_ground(n=1_000_000, repeat=5):
    """Steps of n particles resting on the ground, and the bounces per step, in each precision."""
    contact = {}
    for dtype in (np.float64, np.float32):
        ps = make_system(n, dtype, height=1.0)
        before = ps.collisions
        contact[dtype] = best_time(lambda ps=ps: ps.step(DT), repeat=repeat)
        contact["bounces"] = (ps.collisions - before) / repeat
    return contact


def time_steady_fountain():
    """A fountain in steady state (births and deaths every step) and its time per step."""
    steady = fountain(0, capacity=20_000, rate=5000.0)
    for _ in range(200):
        steady.step(DT)
    return steady, best_time(lambda: steady.step(DT), repeat=9)


def report(counts, rows, series, contact, steady, t_steady):
    """The table, the steady fountain, the particles on the ground, and the target line."""
    print("Particle step: gravity, wind box, drag, ground plane; every particle alive\n")
    print(markdown_table(["live particles", "float64 step (ms)", "float32 step (ms)",
                          "copy floor (ms)", "step / floor", "Python loop (ms, scaled)",
                          "speed-up vs loop"], rows))
    print(f"\nfountain in steady state (capacity 20,000, {steady.n_alive:,} alive, about "
          f"{5000 * DT:.0f} births and deaths per step): {t_steady * 1e3:.2f} ms per step")
    if contact:
        print(f"\n10^6 live particles resting on the ground (about {contact['bounces']:,.0f} "
              f"bounces per step): {contact[np.float64] * 1e3:.1f} ms (float64), "
              f"{contact[np.float32] * 1e3:.1f} ms (float32) per step")
    if 1_000_000 in counts:
        k = counts.index(1_000_000)
        print(f"\ntarget: 10^6 live particles under 16 ms per step; got "
              f"{series['float64 step'][k] * 1e3:.1f} ms (float64), "
              f"{series['float32 step'][k] * 1e3:.1f} ms (float32); copy floor "
              f"{series['copy floor (float64)'][k] * 1e3:.1f} ms")
    else:
        print("\ntarget: 10^6 live particles under 16 ms per step; not run (add 1000000 "
              "to --counts)")


if __name__ == "__main__":
    main()
