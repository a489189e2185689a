"""The README's "What the simulations show" tables are the seeds.md output of the commands it names.

Re-running those commands (20 + 10 seeds) takes minutes, too long for the suite, so this checks what is
cheap: the commands are named, and the tables have exactly the headers, readings and rows that the
commands' markdown writer produces (a change to the writer or the readings shows up here).
"""

from __future__ import annotations

from pathlib import Path

from mocapfda.experiments import _report
from mocapfda.experiments import gait as gait_experiment
from mocapfda.experiments import robot_arm as robot_experiment

README = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
SECTION = README.split("## What the simulations show", 1)[1].split("\n## ", 1)[0]


def _table_rows(header: str) -> list[list[str]]:
    lines = SECTION.splitlines()
    i = lines.index(header)
    rows = []
    for line in lines[i + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip("|").split("|")])
    return rows


def _header(markdown: str) -> str:
    return markdown.splitlines()[0]


def _fake_rows(by: dict[str, object]) -> list[dict[str, object]]:
    iv = _report.interval_95([1.0, 2.0])
    return [
        {
            **by,
            "reading": r.label,
            "paper": r.is_paper,
            "variable": "mean",
            **{k: iv for k in set(robot_experiment.SEED_VALUES) | set(gait_experiment.SEED_VALUES)},
        }
        for r in _report.readings(1)
    ]


def test_readme_names_the_commands_and_the_eq17_reading():
    assert "mocapfda robot-arm --seeds 20 --out" in SECTION
    assert "mocapfda gait --seeds 10" in SECTION
    assert "equation 17" in SECTION and "x^(filtered)" in SECTION


def test_robot_arm_table_is_the_writers_table():
    header = _header(robot_experiment.format_seeds_table(_fake_rows({"radius_cm": 1.0}), markdown=True))
    rows = _table_rows(header)
    labels = [r.label for r in _report.readings(1)]
    assert [(row[0], row[1]) for row in rows] == [(rad, lab) for rad in ("1 cm", "2 cm") for lab in labels]
    assert "(`mocapfda robot-arm --seeds 20`)" in SECTION
    for row in rows:  # every figure is "mean [low, high]" with low <= mean <= high
        for cell in row[2:5] + row[6:]:
            mean, rest = cell.split(" [")
            low, high = (float(v) for v in rest.rstrip("]").split(", "))
            assert low <= float(mean) <= high


def test_gait_table_is_the_writers_table():
    header = _header(gait_experiment.format_seeds_table(_fake_rows({}), markdown=True))
    rows = _table_rows(header)
    assert [row[0] for row in rows] == [r.label for r in _report.readings(1)]
    assert all(row[4] == "95.76" for row in rows)  # the paper's mean reduction beside each reading
