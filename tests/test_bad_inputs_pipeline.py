"""Bad input, round three, in the pipeline, the experiments' options and the model names."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from mocapfda.filter import check_n_components
from mocapfda.model import ModelError, load_model
from mocapfda.pipeline import filter_table


@pytest.mark.parametrize(
    ("name", "meant"),
    [("lower-limb", "lower_limb"), ("robot_arm.toml", "robot_arm"), ("Plug_in_gait", "plug_in_gait_lower")],
)
def test_a_mistyped_builtin_model_gets_a_suggestion(name, meant):
    with pytest.raises(ModelError, match=rf"did you mean the built-in '{meant}'"):
        load_model(name)


def test_a_model_name_like_no_builtin_is_only_a_missing_file():
    with pytest.raises(ModelError, match=r"no such model file$"):
        load_model("nothing_like_it")


def test_sessions_sampled_at_different_points_are_named():
    rows = []
    for session, n in (("01", 101), ("02", 51), ("03", 101)):
        pct = np.linspace(0, 100, n)
        rows.append(
            pd.DataFrame(
                {"subject": "S1", "session": session, "trial": "", "cycle": -1, "joint": "knee",
                 "angle": "flexion", "pct": pct, "value": np.sin(pct / 16)}
            )
        )  # fmt: skip
    with pytest.raises(ValueError, match=r"session '02', knee.flexion: 51 points\) against 101"):
        filter_table(pd.concat(rows, ignore_index=True), 1)


def test_zero_components_uncentred_is_refused_with_the_options_that_work():
    with pytest.raises(ValueError, match=r"--components 0 with --uncentred keeps nothing.*drop --uncentred"):
        check_n_components(0, 10, centering=False, n_basis=51)
    check_n_components(0, 10, centering=True, n_basis=51)  # the mean only: valid
    check_n_components(0, 10, centering=False, n_basis=51, keep="minor")  # removes nothing: valid


def test_gait_accepts_zero_components_the_mean_only(tmp_path):
    from mocapfda.cli import main

    rc = main(["gait", "--subjects", "2", "--sessions", "3", "--trials", "2", "--components", "0",
               "--no-figures", "--no-progress", "--out", str(tmp_path / "g")])  # fmt: skip
    assert rc == 0
    import json

    s = json.loads((tmp_path / "g" / "summary.json").read_text())
    assert s["settings"]["n_components"] == 0
    # every session replaced by its subject's mean (plus its own basis-fit residual, which the filter keeps)
    assert all(r["after"] < 0.01 * r["before"] for r in s["rows"])
