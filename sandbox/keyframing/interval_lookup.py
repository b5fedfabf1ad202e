"""Finding which interval of a sorted table holds each of many values, fast.

Keyframe tracks look up the segment of every sample time; arc-length tables look up the
table interval of every arc length. Both are "which [x_k, x_{k+1}] holds this value" for
up to millions of values against a fixed table, which :class:`IntervalLookup` answers with
two array gathers per value instead of a binary search.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_int

__all__ = ["IntervalLookup", "search_interval"]

MAX_BUCKETS = 1 << 20


def _check_nodes(nodes: npt.ArrayLike) -> np.ndarray:
    nodes = as_finite_array("nodes", nodes, ndim=1)
    if nodes.shape[0] < 2:
        raise ValueError(f"`nodes` must hold at least 2 values; got {nodes.shape[0]}")
    down = np.flatnonzero(np.diff(nodes) < 0)
    if down.size:
        i = int(down[0]) + 1
        raise ValueError(
            f"`nodes` must be non-decreasing; got {nodes[i - 1]:g}, {nodes[i]:g} at index {i}"
        )
    return nodes


def search_interval(nodes: npt.ArrayLike, values: npt.ArrayLike) -> np.ndarray:
    """Index k of the interval [nodes[k], nodes[k+1]) holding each value, clipped to [0, n-2],
    by binary search (the slow obvious way; also the fallback of :class:`IntervalLookup`).

    ``nodes`` is a non-decreasing table (n,), n >= 2; ``values`` any shape, finite.
    Raises ValueError otherwise.

    Examples
    --------
    >>> search_interval([0.0, 1.0, 3.0], [-1.0, 0.5, 1.0, 9.0]).tolist()
    [0, 0, 1, 1]
    """
    nodes = _check_nodes(nodes)
    values = as_finite_array("values", values)
    return _search(nodes, values)


def _search(nodes: np.ndarray, values: np.ndarray) -> np.ndarray:
    return np.clip(np.searchsorted(nodes, values, side="right") - 1, 0, nodes.shape[0] - 2)


class IntervalLookup:
    """:func:`search_interval` for a fixed table of nodes, by equal-width buckets.

    The buckets are fine enough to hold at most one node each. A value's interval is the
    number of nodes in earlier buckets, plus one if it lies at or past the node of its own
    bucket. Nodes and values go through the same floating-point expression, so the order
    of a node and a value is never misjudged. Tables with ties, or too uneven for
    ``MAX_BUCKETS`` buckets, fall back to the binary search.

    Parameters
    ----------
    nodes : ndarray, shape (n,)
        Non-decreasing table, n >= 2.

    Notes
    -----
    Values must lie in [nodes[0], nodes[-1]] (clamp them first); the result is then in
    [0, n-2], with nodes[-1] itself in the last interval.

    Examples
    --------
    >>> lookup = IntervalLookup(np.array([0.0, 1.0, 3.0]))
    >>> lookup(np.array([0.0, 0.5, 1.0, 2.9, 3.0])).tolist()
    [0, 0, 1, 1, 1]
    """

    def __init__(self, nodes: npt.ArrayLike, max_buckets: int = MAX_BUCKETS) -> None:
        nodes = _check_nodes(nodes)
        max_buckets = check_int("max_buckets", max_buckets, low=1)
        self.nodes = nodes
        self._before = None
        with np.errstate(over="ignore", divide="ignore"):
            gaps, span = np.diff(nodes), nodes[-1] - nodes[0]
            ratio = 4 * span / gaps.min()  # buckets for one node each at the smallest gap
        if gaps.min() <= 0 or not np.isfinite(span) or not np.isfinite(ratio):
            return
        n = nodes.shape[0]
        buckets = int(min(max(4 * n, ratio), 64 * n, max_buckets))
        self._scale = buckets / span
        self._shift = nodes[0] * self._scale
        size = buckets + 2  # room for rounding at the last node, so values need no clipping
        node_bucket = self._bucket(nodes)
        counts = np.bincount(node_bucket, minlength=size)
        if counts.max() > 1 or counts.shape[0] > size:
            return
        self._before = (np.cumsum(counts) - counts - 1).astype(np.intp)
        self._split = np.full(size, np.inf)
        self._split[node_bucket[:-1]] = nodes[:-1]  # the last node closes the last interval

    @property
    def uses_buckets(self) -> bool:
        """False when the table fell back to binary search."""
        return self._before is not None

    def _bucket(self, x: np.ndarray) -> np.ndarray:
        scaled = x * self._scale
        scaled -= self._shift
        return scaled.astype(np.intp)

    def __call__(self, values: npt.ArrayLike) -> np.ndarray:
        """Interval index of each value, shape like ``values`` (int).

        Raises ValueError for values outside [nodes[0], nodes[-1]] (NaN included).
        """
        values = _as_values(values)
        if values.ndim == 0:
            return self(values[None])[0]
        if values.size:  # one min and one max: also catches NaN, which compares False
            low, high = values.min(), values.max()
            if not (low >= self.nodes[0] and high <= self.nodes[-1]):
                bad = ~((values >= self.nodes[0]) & (values <= self.nodes[-1]))
                shown = float(values[tuple(np.argwhere(bad)[0])] if values.ndim else values)
                raise ValueError(
                    f"`values` must lie in [{self.nodes[0]:g}, {self.nodes[-1]:g}] "
                    f"(clamp them first); got {shown:g}"
                )
        if self._before is None:
            return _search(self.nodes, values)
        bucket = self._bucket(values)
        np.clip(bucket, 0, self._before.shape[0] - 1, out=bucket)  # guards rounding only
        index = self._before[bucket]
        index += values >= self._split[bucket]
        return index


def _as_values(values: npt.ArrayLike) -> np.ndarray:
    """``values`` as a float array, without a copy when it is one already."""
    try:
        arr = None if isinstance(values, (str, bytes)) else np.asarray(values)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.dtype.kind not in "fiu":
        return as_finite_array("values", values)  # refuses complex, text and objects by name
    return arr.astype(float, copy=False)
