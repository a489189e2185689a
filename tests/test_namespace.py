"""The namespace rule (mocapfda/__init__.py): the pipeline and the filters at the top, R's functions in rfda."""

from __future__ import annotations

import pytest

import mocapfda
from mocapfda import rfda


def test_every_top_level_name_resolves_and_none_is_an_r_function():
    for name in mocapfda.__all__:
        assert getattr(mocapfda, name) is not None, name
    assert not set(mocapfda.__all__) & set(rfda.__all__), "R's functions live in mocapfda.rfda only"


def test_an_r_function_asked_of_the_top_level_says_where_it_lives():
    with pytest.raises(AttributeError, match=r"mocapfda.rfda.smooth_basis"):
        mocapfda.smooth_basis  # noqa: B018 - the attribute access is the test
    with pytest.raises(AttributeError, match=r"has no attribute 'no_such_thing'$"):
        mocapfda.no_such_thing  # noqa: B018


def test_the_pipeline_steps_are_at_the_top_and_subpackages_are_attributes():
    for step in ("read_c3d", "load_model", "process_file", "session_curves", "FPCAFilter", "filter_table"):
        assert step in mocapfda.__all__
    assert mocapfda.rfda is rfda
    assert mocapfda.rfda.pca_fd is rfda.pca_fd
