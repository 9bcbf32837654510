"""examples/perception.py runs (``--quick``) and its table holds together."""

from __future__ import annotations

import json
import re

from support.scripts import quick_tables

COLUMNS = (
    "case",
    "estimator",
    "rate [Hz]",
    "latency [ms]",
    "variant",
    "in view [%]",
    "lost [s]",
    "reacq.",
    "px rms after t_f",
    "px max after t_f",
    "px rms in view after t_f",
    "left the image at [s]",
    "out of reach [s]",
    "at a stop [s]",
    "est. pos. rms [m]",
    "est. vel. rms [m/s]",
)


def test_perception_studies_quick(tmp_path):
    lines, stdout = quick_tables("perception.py", tmp_path)
    header = [cell.strip() for cell in lines[0].strip("|").split("|")]
    assert tuple(header) == COLUMNS
    rows = [[cell.strip() for cell in line.strip("|").split("|")] for line in lines[2:]]
    assert [row[1] for row in rows] == ["oracle", "CV", "CA"]
    assert all(len(row) == len(COLUMNS) for row in rows)
    document = json.loads((tmp_path / "perception_studies.json").read_text())
    assert document["quick"] is True
    runs = document["runs"]
    assert len(runs) == 3 and set(COLUMNS) <= set(runs[0])
    for run in runs:  # the walker never leaves the image
        assert run["in view [%]"] == 100.0 and run["left the image at [s]"] is None
        assert run["px max after t_f"] < 10.0
    assert runs[0]["lost [s]"] == 0.0  # the oracle never loses it
    assert runs[0]["est. pos. rms [m]"] == 0.0
    assert re.search(r"^3 runs in \d+ s", stdout.split("\n\n")[-1], re.M)
