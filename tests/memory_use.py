"""Memory held by a call, for tests that guard against inputs which would blow memory up.

tracemalloc sees numpy's buffers as well as Python objects, so the peak it reports is what
the call really held at once.
"""

from __future__ import annotations

import tracemalloc
from collections.abc import Callable
from typing import Any

import pytest


def peak_bytes(function: Callable[..., Any], *args: Any, **kwargs: Any) -> tuple[Any, int]:
    """Result of ``function(*args, **kwargs)`` and the most memory it held at once (bytes)."""
    tracemalloc.start()
    try:
        result = function(*args, **kwargs)
        return result, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def refusal_peak(function: Callable[..., Any], *args: Any, **kwargs: Any) -> tuple[int, Any]:
    """Peak memory (bytes) of a call that must raise ValueError, and the raised error's info."""
    def refused():
        with pytest.raises(ValueError) as info:
            function(*args, **kwargs)
        return info

    info, peak = peak_bytes(refused)
    return peak, info
