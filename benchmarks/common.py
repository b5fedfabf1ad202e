"""Shared helpers for the benchmarks: best-of timing, a markdown table, a log-log plot.

Speed is reported as a ratio against a naive baseline run in the same process, since the
machines are shared and noisy. Nothing here asserts a time.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence


def best_time(fn: Callable[[], object], repeat: int = 5, min_time: float = 0.0) -> float:
    """Best wall time of ``repeat`` calls of ``fn`` (seconds); at least one call."""
    best = float("inf")
    start = time.perf_counter()
    for i in range(max(repeat, 1)):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
        if i >= 1 and time.perf_counter() - start > max(min_time, 0) and time.perf_counter() - start > 5:
            break
    return best


def machine_load() -> str:
    """"load average 1.23, 0.98, 0.87 on 2 cores" (1, 5 and 15 minutes): how busy the shared
    machine was, to read a timing by."""
    try:
        load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = "unknown"
    return f"load average {load} on {os.cpu_count()} cores"


def markdown_table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """Rows as a markdown table (floats shown with 4 significant digits)."""
    def fmt(x):
        return f"{x:.4g}" if isinstance(x, float) else str(x)
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(fmt(x) for x in row) + " |" for row in rows]
    return "\n".join(lines)


def plot_scaling(path: str, sizes: Sequence[float], series: dict[str, Sequence[float]],
                 xlabel: str, title: str) -> None:
    """Draw time against problem size on log-log axes into a PNG at ``path``."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 4), dpi=110)
    ax = fig.add_subplot()
    for label, times in series.items():
        ax.loglog(sizes, times, "o-", label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("time (s)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    print(f"scaling plot written to {path}")
