"""L-system derivation to 10^7 symbols and turtle interpretation of 10^6 symbols.

Usage: python benchmarks/bench_lsystem.py [--plot scaling.png]

Derivation: Lindenmayer's algae (A -> AB, B -> A) and the 2D fractal plant of ABOP Fig. 1.24f
(X -> F-[[X]+X]+F[+FX]-X, F -> FF), each derived until the string first passes 10^7 symbols,
every step included; against a per-symbol Python join (``"".join(rules.get(c, c) for c in s)``)
in the same process. Stochastic: the 3-way stochastic plant (ABOP Fig. 1.27), 10 steps. Turtle: 10^6 symbols of the 3D bush, against
a turtle that keeps its frame as a numpy matrix and multiplies by a rotation per turn (run on
10^5 symbols and scaled).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, markdown_table, plot_scaling  # noqa: E402

from sandbox.lsystems import (
    LSystem,
    example,
    turtle,
)


def naive_derive(axiom, rules, n):
    s = axiom
    for _ in range(n):
        s = "".join(rules.get(ch, ch) for ch in s)
    return s


def naive_turtle(string, angle):
    """Frame as a 3x3 matrix (columns H, L, U), one matrix product per turn."""
    c, s = math.cos(angle), math.sin(angle)
    yaw = {"+": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]), "-": np.array([[c, s, 0], [-s, c, 0], [0, 0, 1.0]])}
    pitch = {"&": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]), "^": np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])}
    roll = {"\\": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), "/": np.array([[1, 0, 0], [0, c, s], [0, -s, c]])}
    turns = {**yaw, **pitch, **roll}
    frame = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    p = np.zeros(3)
    stack, segments = [], []
    for ch in string:
        if ch in "Ff":
            q = p + frame[:, 0]
            segments.append((p, q))
            p = q
        elif ch in turns:
            frame = frame @ turns[ch]
        elif ch == "[":
            stack.append((p, frame))
        elif ch == "]":
            p, frame = stack.pop()
    return segments


def steps_to(ls, target):
    n, length = 0, 1
    while length < target:
        n += 1
        length = len(ls.derive(n, max_length=10 * target))
    return n, length


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", help="write the turtle scaling curve to this PNG")
    args = parser.parse_args(argv)
    rows = []
    systems = [("algae", LSystem("A", {"A": "AB", "B": "A"}), {"A": "AB", "B": "A"}),
               ("fractal plant", example("fractal plant"), {"X": "F-[[X]+X]+F[+FX]-X", "F": "FF"})]
    for name, ls, rules in systems:
        n, length = steps_to(ls, 10**7)
        t_fast = best_time(lambda: ls.derive(n, max_length=2 * length), repeat=3)
        t_naive = best_time(lambda: naive_derive(ls.axiom, rules, n), repeat=1)
        rows.append((f"derive {name}, {n} steps", f"{length:,}", t_fast, t_naive, t_naive / t_fast))
    plant = example("stochastic plant")
    rng_seed = 0
    n = 10
    length = len(plant.derive(n, rng=np.random.default_rng(rng_seed)))
    t_fast = best_time(lambda: plant.derive(n, rng=np.random.default_rng(rng_seed)), repeat=3)
    rows.append((f"derive stochastic plant, {n} steps", f"{length:,}", t_fast, float("nan"), float("nan")))

    bush = example("3D bush").derive(10)
    sizes = [10**4, 10**5, 10**6]
    fast, slow = [], []
    for m in sizes:
        s = bush[:m]
        s = s + "]" * (s.count("[") - s.count("]"))
        fast.append(best_time(lambda: turtle(s, 22.5, degrees=True), repeat=3))
        k = min(m, 10**5)
        part = s[:k]
        part = part + "]" * (part.count("[") - part.count("]"))
        slow.append(best_time(lambda: naive_turtle(part, math.radians(22.5)), repeat=2) * m / k)
        rows.append((f"turtle 3D bush, {m:,} symbols", f"{m:,}", fast[-1], slow[-1], slow[-1] / fast[-1]))

    print("L-systems: derivation (every step included) and turtle interpretation, one core\n")
    print(markdown_table(["task", "symbols", "sandbox (s)", "naive (s)", "speed-up"], rows))
    print(f"\ntargets: derivation to 10^7 symbols < 1 s (got {rows[0][2]:.2f} s and {rows[1][2]:.2f} s); "
          f"turtle of 10^6 symbols < 2 s (got {fast[-1]:.2f} s)")
    if args.plot:
        plot_scaling(args.plot, sizes, {"turtle (scalar floats)": fast, "turtle (numpy matrix per turn)": slow},
                     "symbols", "Turtle interpretation of the 3D bush")


if __name__ == "__main__":
    main()
