"""The files-to-session-curves benchmark: both sides do the same job (speed itself is for `python -m crosscheck bench`)."""

from __future__ import annotations

from crosscheck.bench_pipeline import markdown, pipeline_record


def test_plain_script_and_mocapfda_give_the_same_session_curves() -> None:
    record = pipeline_record(n_trials=4, repeat=1, seed=1)
    assert record["n_trials"] == 4
    assert record["max_abs_diff_deg"] < 1e-9
    assert record["mocapfda_trials_per_s"] > 0 and record["plain_trials_per_s"] > 0
    assert record["ratio_vs_plain"] == record["plain_s"] / record["mocapfda_s"]
    # --scheduler processes (Dask workers writing the dataset) gives the same session curves
    assert record["processes_max_abs_diff_deg"] < 1e-9
    assert record["processes_vs_one_process"] == record["mocapfda_s"] / record["processes_s"]
    assert len(record["ratio_vs_plain_per_round"]) == 1 and len(record["parallel_ceiling_per_round"]) == 1
    assert record["parallel_ceiling"] > 0
    assert "trials/s" in markdown(record) and "--scheduler processes" in markdown(record)
