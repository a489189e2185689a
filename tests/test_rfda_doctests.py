"""Run the doctest examples of the mocapfda.rfda modules (except _rmode, tested elsewhere)."""

import doctest
import importlib

import pytest

MODULES = [
    "_aliases",
    "_bases",
    "_bifd",
    "_data2fd",
    "_exact",
    "_exact_products",
    "_fdops",
    "_fdpar",
    "_integrals",
    "_lambda",
    "_layout",
    "_lfd",
    "_pca",
    "_smooth",
    "_twofold",
]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(f"mocapfda.rfda.{name}")
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
    if name not in ("_exact", "_integrals"):
        assert result.attempted > 0
