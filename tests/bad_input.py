"""Shared steps of the tests that spoil one argument of a working call and expect a clear error.

An entry is ``(function, kwargs, name)``: ``function(**kwargs)`` works, and spoiling
``kwargs[name]`` must raise a ValueError whose message names `name`.
"""

from __future__ import annotations

import numpy as np
import pytest


def entry_label(entry) -> str:
    """Test id of an entry: the function's qualified name and the spoiled parameter."""
    fn, _, name = entry
    return f"{getattr(fn, '__qualname__', fn)}-{name}"


def spoiled(kwargs: dict, name: str, change) -> dict:
    """``kwargs`` with ``kwargs[name]`` (as a float array) replaced by ``change(array)``."""
    return {**kwargs, name: change(np.asarray(kwargs[name], dtype=float))}


def assert_complex_refused(entry) -> None:
    """The unspoiled call works; a complex array, and a Python complex, are refused by name."""
    fn, kwargs, name = entry
    fn(**kwargs)
    with pytest.raises(ValueError, match=f"`{name}` must be (a )?real"):
        fn(**spoiled(kwargs, name, lambda a: a + 1j))
    with pytest.raises(ValueError, match=f"`{name}` must be (a )?real"):
        fn(**spoiled(kwargs, name, lambda a: complex(a.ravel()[0]) if a.ndim == 0 else a + 0j))


def assert_nan_and_text_refused(entry) -> None:
    """A NaN array, and a string, in place of the argument are refused by name."""
    fn, kwargs, name = entry
    with pytest.raises(ValueError, match=f"`{name}`"):
        fn(**spoiled(kwargs, name, lambda a: np.full(a.shape, np.nan)))
    with pytest.raises(ValueError, match=f"`{name}`"):
        fn(**{**kwargs, name: "abc"})
