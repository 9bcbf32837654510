"""examples/stabilisation.py runs (``--quick``) and says what the doc says.

The quick mode is study 1's fixed target on the ship's deck (three runs):
the full feedforward holds the line of sight within e_max from 2 t_f on,
leaving the deck's rotation out of the feedforward ("none") or using the
PD law is at least 100 times worse (docs/stabilisation.md), and no torque
demanded passes the URDF's effort limits (read here from the robot, not
from the run's summary).
"""

from __future__ import annotations

import json
import re

import pytest
from support.scripts import quick_tables

from mobile_pointer.robot import load_robot

E_MAX = 0.005  # the paper's e_max [rad], the doc's tolerance


@pytest.mark.slow
def test_stabilisation_quick(tmp_path):
    lines, stdout = quick_tables("stabilisation.py", tmp_path)
    header = [cell.strip() for cell in lines[0].strip("|").split("|")]
    assert header[:5] == [
        "target",
        "feedforward / law",
        "max LOS after t_f [rad]",
        "max LOS from 2 t_f [rad]",
        "rms LOS from 2 t_f [rad]",
    ]
    printed = [
        [cell.strip() for cell in line.strip("|").split("|")] for line in lines[2:]
    ]
    assert [row[1] for row in printed] == ["full", "none", "pd_gravity"]
    full, none, pd = (float(row[3]) for row in printed)
    assert full < E_MAX
    assert none / full > 100.0 and pd / full > 100.0
    assert none > E_MAX and pd > E_MAX  # neither holds the target

    document = json.loads((tmp_path / "stabilisation.json").read_text())
    assert document["quick"] is True and document["e_max"] == E_MAX
    runs = document["ship"]
    assert [run["variant"] for run in runs] == ["full", "none", "pd_gravity"]
    # The printed table is the JSON's numbers (3 significant digits).
    for run, row in zip(runs, printed, strict=True):
        assert float(row[3]) == pytest.approx(run["max_after_2tf"], rel=5e-3)
        assert run["rms_after_2tf"] <= run["max_after_2tf"]
        assert run["max_after_2tf"] <= run["max_after_tf"]
    limits = load_robot("paper").arm_limits
    for run in runs:
        assert run["peak_tau_pan"] < limits.pan.effort
        assert run["peak_tau_tilt"] < limits.tilt.effort
        assert run["method"] == "RK45"  # a rolling base runs on the reference path
    assert re.search(r"^studies in \d+ s", stdout, re.M)
