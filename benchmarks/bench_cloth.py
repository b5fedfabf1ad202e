"""A 64 x 64 mass-spring cloth over a sphere: one vectorised step against a per-spring loop.

Usage: python benchmarks/bench_cloth.py [--size 64] [--sizes 16 32 64 128] [--loop-max 64]
[--plot scaling.png]

The cloth (structural, shear and bend springs, 6 per particle) has fallen onto a sphere
for a while before the clock starts, so that springs are stretched, compressed and in
contact. Timed per step, on that state: ``Cloth.step(dt)`` (semi-implicit Euler, all springs
at once) and ``Cloth.step(dt, "implicit")`` (Baraff & Witkin's linearised backward Euler:
the sparse 3 x 3-block matrix assembled from the springs in a few array passes, then one
conjugate-gradient solve). The baselines do the same work with a Python loop over the
springs (forces; for the implicit step the matrix entries and the right-hand side, then the
same conjugate-gradient solve) and over the particles (update, collisions). Both are
checked to agree first. Sizes above ``--loop-max`` time the loop at ``--loop-max`` and scale
it by the number of springs.
"""

from __future__ import annotations

import argparse
import copy
import math
import sys
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, cg

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, machine_load, markdown_table, plot_scaling  # noqa: E402

from sandbox.particles import SphereCollider  # noqa: E402
from sandbox.physics import Cloth  # noqa: E402

SEMI_DT = 1e-3
IMPLICIT_DT = 1e-2
WIDTH = 1.2  # metres across


def draped(n):
    """An n x n cloth that has fallen onto a sphere for 0.25 s (implicit steps)."""
    sphere = SphereCollider((0.0, 0.5, 0.0), 0.5, restitution=0.0)
    cloth = Cloth((n, n), WIDTH / (n - 1), origin=(-WIDTH / 2, 1.05, -WIDTH / 2),
                  colliders=[sphere])
    cloth.run(0.25, IMPLICIT_DT, "implicit")
    return cloth


def loop_forces(cloth, x, v):
    """Spring, gravity and damping forces, one spring at a time (lists of floats)."""
    m, c = cloth.mass, cloth.damping
    g = cloth.gravity.tolist()
    f = [[m * g[0] - c * p[0], m * g[1] - c * p[1], m * g[2] - c * p[2]] for p in v]
    for (i, j), k, rest in zip(cloth.springs.tolist(), cloth.spring_stiffness.tolist(),
                               cloth.rest_lengths.tolist(), strict=True):
        xi, xj = x[i], x[j]
        d0, d1, d2 = xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]
        length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        s = k * (length - rest) / length
        fi, fj = f[i], f[j]
        fi[0] += s * d0
        fi[1] += s * d1
        fi[2] += s * d2
        fj[0] -= s * d0
        fj[1] -= s * d1
        fj[2] -= s * d2
    return f


def loop_collide(cloth, x, v):
    """Push particles out of each sphere collider, one particle at a time."""
    for sphere in cloth.colliders:
        cx, cy, cz = sphere.center.tolist()
        r = sphere.radius
        for p, u in zip(x, v, strict=True):
            d0, d1, d2 = p[0] - cx, p[1] - cy, p[2] - cz
            length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            if length >= r:
                continue
            n0, n1, n2 = d0 / length, d1 / length, d2 / length
            p[0], p[1], p[2] = cx + r * n0, cy + r * n1, cz + r * n2
            vn = u[0] * n0 + u[1] * n1 + u[2] * n2
            if vn < 0:
                u[0] -= vn * n0
                u[1] -= vn * n1
                u[2] -= vn * n2


def loop_semi_step(cloth, dt):
    """One semi-implicit Euler step with loops; returns positions and velocities (n, 3)."""
    x, v = cloth.positions.tolist(), cloth.velocities.tolist()
    f = loop_forces(cloth, x, v)
    pinned = set(cloth.pinned.tolist())
    s = dt / cloth.mass
    for i, (p, u, fi) in enumerate(zip(x, v, f, strict=True)):
        if i in pinned:
            u[0] = u[1] = u[2] = 0.0
            continue
        u[0] += s * fi[0]
        u[1] += s * fi[1]
        u[2] += s * fi[2]
        p[0] += dt * u[0]
        p[1] += dt * u[1]
        p[2] += dt * u[2]
    loop_collide(cloth, x, v)
    return np.array(x), np.array(v)


def loop_implicit_step(cloth, dt):
    """One linearised backward Euler step: matrix entries and right-hand side by a loop over
    the springs, then the same Jacobi-preconditioned conjugate gradients."""
    x, v = cloth.positions.tolist(), cloth.velocities.tolist()
    n, h = cloth.n, dt
    f = loop_forces(cloth, x, v)
    free = cloth.free.tolist()
    rows, cols, vals = [], [], []
    diag = cloth.mass + h * cloth.damping
    for i in range(n):
        for a in range(3):
            rows.append(3 * i + a)
            cols.append(3 * i + a)
            vals.append(diag if free[i] else 1.0)
    jv = [[0.0, 0.0, 0.0] for _ in range(n)]
    for (i, j), k, rest in zip(cloth.springs.tolist(), cloth.spring_stiffness.tolist(),
                               cloth.rest_lengths.tolist(), strict=True):
        xi, xj = x[i], x[j]
        d = (xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2])
        length = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        u = (d[0] / length, d[1] / length, d[2] / length)
        alpha = max(0.0, 1.0 - rest / length)
        dv = (v[j][0] - v[i][0], v[j][1] - v[i][1], v[j][2] - v[i][2])
        for a in range(3):
            for b in range(3):
                kab = k * ((1.0 - alpha) * u[a] * u[b] + (alpha if a == b else 0.0))
                jv[i][a] += kab * dv[b]
                jv[j][a] -= kab * dv[b]
                for p, q, sign in ((i, i, 1.0), (j, j, 1.0), (i, j, -1.0), (j, i, -1.0)):
                    if free[p] and free[q]:
                        rows.append(3 * p + a)
                        cols.append(3 * q + b)
                        vals.append(sign * h * h * kab)
    A = sp.csr_matrix((vals, (rows, cols)), shape=(3 * n, 3 * n))
    b = np.array([[h * (fi[a] + h * ji[a]) for a in range(3)] if free[i] else [0.0] * 3
                  for i, (fi, ji) in enumerate(zip(f, jv, strict=True))]).ravel()
    inverse = 1.0 / A.diagonal()
    jacobi = LinearOperator(A.shape, matvec=lambda r: inverse * r.ravel(), dtype=float)
    step, _ = cg(A, b, rtol=cloth.cg_rtol, atol=0.0, M=jacobi, maxiter=n)
    step = step.reshape(n, 3)
    xs, vs = [], []
    for i in range(n):
        u = [v[i][a] + step[i, a] for a in range(3)] if free[i] else [0.0, 0.0, 0.0]
        vs.append(u)
        xs.append([x[i][a] + h * u[a] for a in range(3)])
    loop_collide(cloth, xs, vs)
    return np.array(xs), np.array(vs)


def check_agreement(n):
    """The loops and the vectorised steps give the same state."""
    cloth = draped(n)
    cloth.cg_rtol = 1e-12  # both solves converged, whatever their starting guess
    for method, dt, loop, tol in (("semi-implicit", SEMI_DT, loop_semi_step, 1e-12),
                                  ("implicit", IMPLICIT_DT, loop_implicit_step, 1e-9)):
        fast = copy.deepcopy(cloth)
        fast.step(dt, method)
        x, v = loop(cloth, dt)
        scale = np.abs(cloth.velocities).max() + 1.0
        np.testing.assert_allclose(fast.velocities, v, rtol=0, atol=tol * scale)
        np.testing.assert_allclose(fast.positions, x, rtol=0, atol=tol * scale)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=64, help="the target's cloth (n x n)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[16, 32, 64, 128])
    parser.add_argument("--loop-max", type=int, default=64,
                        help="largest cloth the loops are timed on (larger ones are scaled)")
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    sizes = sorted(set(args.sizes) | {args.size})
    check_agreement(min(sizes[0], args.loop_max, 12))
    semi, implicit, loop_semi, loop_implicit, springs = [], [], [], [], []
    for n in sizes:
        cloth = draped(n)
        springs.append(len(cloth.springs))
        semi.append(best_time(lambda c=cloth: c.step(SEMI_DT), repeat=20))
        implicit.append(best_time(lambda c=cloth: c.step(IMPLICIT_DT, "implicit"), repeat=7))
        m = min(n, args.loop_max)
        small = draped(m) if m < n else cloth
        per_spring = len(cloth.springs) / len(small.springs)
        loop_semi.append(best_time(lambda s=small: loop_semi_step(s, SEMI_DT), repeat=3)
                         * per_spring)
        loop_implicit.append(best_time(lambda s=small: loop_implicit_step(s, IMPLICIT_DT),
                                       repeat=2) * per_spring)
    rows = [
        (f"{n} x {n}", f"{s:,}", semi[k] * 1e3, loop_semi[k] * 1e3, loop_semi[k] / semi[k],
         implicit[k] * 1e3, loop_implicit[k] * 1e3, loop_implicit[k] / implicit[k])
        for k, (n, s) in enumerate(zip(sizes, springs, strict=True))
    ]
    print(f"mass-spring cloth draped over a sphere; semi-implicit dt = {SEMI_DT:g} s, implicit "
          f"dt = {IMPLICIT_DT:g} s; loops timed up to {args.loop_max} x {args.loop_max} and "
          f"scaled by springs above; {machine_load()}\n")
    print(markdown_table(["cloth", "springs", "semi-implicit (ms)", "loop (ms)", "speed-up",
                          "implicit (ms)", "loop (ms)", "speed-up"], rows))
    growth = [f"{semi[k] / semi[0]:.3g}x / {implicit[k] / implicit[0]:.3g}x"
              for k in range(len(sizes))]
    print(f"\nstep time against {sizes[0]} x {sizes[0]} (semi-implicit / implicit): "
          + ", ".join(f"{n} x {n}: {g}" for n, g in zip(sizes, growth, strict=True)))
    at = sizes.index(args.size)
    print(f"\ntarget at {args.size} x {args.size}: semi-implicit step under 3 ms and implicit "
          f"step under 30 ms, each >= 20x the per-spring loop; got "
          f"{semi[at] * 1e3:.2f} ms ({loop_semi[at] / semi[at]:.0f}x) and "
          f"{implicit[at] * 1e3:.1f} ms ({loop_implicit[at] / implicit[at]:.0f}x)")
    if args.plot:
        particles = [n * n for n in sizes]
        plot_scaling(args.plot, particles, {"semi-implicit step": semi,
                                            "implicit step (one CG solve)": implicit,
                                            "semi-implicit, per-spring loop": loop_semi,
                                            "implicit, per-spring loop": loop_implicit},
                     "particles", "Mass-spring cloth, one step")


if __name__ == "__main__":
    main()
