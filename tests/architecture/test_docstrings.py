"""Every example in the core's docstrings runs and prints what it says (doctest), so a
student who copies one gets the value shown."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import numpy as np
import pytest

import sandbox

MODULES = sorted(m.name for m in pkgutil.walk_packages(sandbox.__path__, "sandbox."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, extraglobs={"np": np}, report=True,
                             optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples in {name} failed"


def test_the_core_has_examples():
    finder = doctest.DocTestFinder()
    examples = sum(len(test.examples) for name in MODULES
                   for test in finder.find(importlib.import_module(name)))
    assert examples >= 200, f"only {examples} docstring examples in sandbox"
