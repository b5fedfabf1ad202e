"""BVH of 10,000 frames x 30 joints: reading against numpy.loadtxt, world positions against a loop.

Usage: python benchmarks/bench_bvh.py [--frames 10000] [--joints 30] [--loop-frames 200]
                                      [--plot scaling.png]

The file is synthesised in a temporary folder: a tree of ``--joints`` joints (a spine, then
limbs of three joints branching off it; a root with 6 channels, every joint 3 rotation
channels in ZXY order, End Sites at the tips), seeded random angles within +-60 degrees,
written by ``write_bvh`` with 6 decimals. Timed: ``read_bvh`` of the whole file (parse and
checks) against a plain ``numpy.loadtxt`` of its motion block alone, in the same run; and
``BVH.world_positions`` of all joints at all frames against a per-frame loop (one frame at a
time, one joint at a time, with 3 x 3 matrices from scipy's Euler angles), timed on
``--loop-frames`` frames and scaled. Both are checked to agree first.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, machine_load, markdown_table, plot_scaling  # noqa: E402

from sandbox.mocap import BVH, read_bvh, write_bvh  # noqa: E402


def synthetic_bvh(rng, n_frames, n_joints):
    """A spine of a third of the joints, limbs of three joints hanging off it."""
    spine = max(n_joints // 3, 1)
    parents = [-1] + list(range(spine - 1))
    while len(parents) < n_joints:
        parents.append(
            int(rng.integers(0, spine)) if len(parents) % 3 == spine % 3 else len(parents) - 1
        )
    # list the tree depth first, as a file nests it
    children = [[] for _ in parents]
    for j, p in enumerate(parents[1:], 1):
        children[p].append(j)
    order, stack = [], [0]
    while stack:
        j = stack.pop()
        order.append(j)
        stack.extend(children[j][::-1])
    where = {old: new for new, old in enumerate(order)}
    parents = [-1] + [where[parents[j]] for j in order[1:]]
    offsets = rng.uniform(-10, 10, (n_joints, 3))
    turns = ("Zrotation", "Xrotation", "Yrotation")
    channels = [("Xposition", "Yposition", "Zposition", *turns)] + [turns] * (n_joints - 1)
    motion = rng.uniform(-60, 60, (n_frames, 3 * n_joints + 3))
    motion[:, :3] = rng.normal(0, 50, (n_frames, 3))
    leaves = {j for j in range(n_joints)} - set(parents)
    sites = [
        rng.uniform(-5, 5, (1, 3)) if j in leaves else np.empty((0, 3)) for j in range(n_joints)
    ]
    return BVH(
        [f"joint{j}" for j in range(n_joints)], parents, offsets, channels, 1 / 120, motion, sites
    )


def loop_world_positions(bvh):
    """One frame and one joint at a time, with matrices (the baseline)."""
    out = np.empty((bvh.n_frames, bvh.n_joints, 3))
    starts = np.cumsum([0] + [len(c) for c in bvh.channels])
    for f in range(bvh.n_frames):
        R, x = [None] * bvh.n_joints, [None] * bvh.n_joints
        for j in range(bvh.n_joints):
            chans = bvh.channels[j]
            row = bvh.motion[f, starts[j] : starts[j + 1]]
            order = "".join(c[0] for c in chans if c.endswith("rotation"))
            local = Rotation.from_euler(order, row[-3:], degrees=True).as_matrix()
            p = bvh.parents[j]
            if p < 0:
                R[j], x[j] = local, row[:3]
            else:
                R[j], x[j] = R[p] @ local, x[p] + R[p] @ bvh.offsets[j]
            out[f, j] = x[j]
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=10_000)
    parser.add_argument("--joints", type=int, default=30)
    parser.add_argument("--loop-frames", type=int, default=200)
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(0)
    sizes = sorted({s for s in (100, 1_000, 10_000, args.frames) if s <= args.frames})
    read, plain, fk, loop = [], [], [], []
    with tempfile.TemporaryDirectory() as folder:
        for n in sizes:
            path = Path(folder) / f"synthetic_{n}.bvh"
            write_bvh(synthetic_bvh(rng, n, args.joints), path)
            header = path.read_text().split("\nFrame Time:")[0].count("\n") + 2
            bvh = read_bvh(path)
            block = np.loadtxt(path, skiprows=header)
            np.testing.assert_array_equal(bvh.motion, block.reshape(bvh.motion.shape))
            m = min(n, args.loop_frames)
            part = BVH(
                bvh.joints, bvh.parents, bvh.offsets, bvh.channels, bvh.frame_time, bvh.motion[:m]
            )
            np.testing.assert_allclose(
                part.world_positions(), loop_world_positions(part), atol=1e-9
            )
            read.append(best_time(lambda path=path: read_bvh(path), repeat=5))
            plain.append(
                best_time(lambda path=path, h=header: np.loadtxt(path, skiprows=h), repeat=5)
            )
            fk.append(best_time(bvh.world_positions, repeat=7))
            loop.append(best_time(lambda part=part: loop_world_positions(part), repeat=3) * n / m)
    rows = [
        (
            f"{n:,}",
            read[i] * 1e3,
            plain[i] * 1e3,
            read[i] / plain[i],
            fk[i] * 1e3,
            loop[i] * 1e3,
            loop[i] / fk[i],
        )
        for i, n in enumerate(sizes)
    ]
    print(
        f"BVH of {args.joints} joints ({3 * args.joints + 3} channels), synthesised and "
        f"written to a temporary folder; loop timed on {args.loop_frames:,} frames and "
        f"scaled; {machine_load()}\n"
    )
    print(
        markdown_table(
            [
                "frames",
                "read_bvh (ms)",
                "np.loadtxt of the motion (ms)",
                "read / loadtxt",
                "world_positions (ms)",
                "per-frame loop (ms)",
                "speed-up",
            ],
            rows,
        )
    )
    at = sizes.index(10_000) if 10_000 in sizes else len(sizes) - 1
    print(
        f"\ntarget at 10,000 frames x 30 joints: read under 500 ms and within 2x loadtxt, "
        f"world positions under 100 ms; got {read[at] * 1e3:.0f} ms, "
        f"{read[at] / plain[at]:.2f}x loadtxt and {fk[at] * 1e3:.1f} ms "
        f"({loop[at] / fk[at]:.0f}x the loop) at {sizes[at]:,} frames x {args.joints} joints"
    )
    if args.plot:
        plot_scaling(
            args.plot,
            sizes,
            {
                "read_bvh": read,
                "np.loadtxt (motion only)": plain,
                "world_positions": fk,
                "per-frame loop": loop,
            },
            "frames",
            f"BVH of {args.joints} joints: reading and world positions",
        )


if __name__ == "__main__":
    main()
