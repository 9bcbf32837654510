"""Real-world conditions (issue 11): scenario keys and the defaults."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import mobile_pointer as mp

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
SECTIONS = ("actuators", "controller", "sensors", "model_error", "disturbance")


def test_paper_toml_documents_the_condition_defaults():
    """examples/paper.toml's new sections are exactly the code's defaults."""
    data = tomllib.loads((ROOT / "examples" / "paper.toml").read_text())
    written = {name: data[name] for name in SECTIONS}
    defaults = mp.Scenario().as_dict()
    assert written == {name: defaults[name] for name in SECTIONS}
    assert mp.load_scenario(written) == mp.Scenario()


def test_explicit_ideal_conditions_run_bit_for_bit_the_paper(robot, paper_run):
    """Every default written out gives the paper run, to the last bit."""
    data = tomllib.loads((ROOT / "examples" / "paper.toml").read_text())
    run = mp.simulate(robot, mp.load_scenario({n: data[n] for n in SECTIONS}))
    for column, values in paper_run.columns.items():
        np.testing.assert_array_equal(run.columns[column], values, err_msg=column)
    assert run.summary()["error_at_tf"] == paper_run.summary()["error_at_tf"]


#: The paper run's numbers from main before the conditions existed (the
#: ``summary.json`` of ``mobile-pointer simulate``, optimal gains).
BEFORE = {
    "error_at_tf": {"pan": 0.0031588390982207892, "tilt": 0.0009240142145195418},
    "peak_torque": {"pan": 6.364034026768676, "tilt": 6.204536469041114},
    "rhs_evaluations": 1904,
}


@pytest.fixture(scope="module")
def paper_run(robot):
    return mp.simulate(robot, mp.Scenario())


def test_default_run_keeps_the_numbers_from_before(paper_run):
    summary = paper_run.summary()
    for name, value in BEFORE.items():
        assert summary[name] == value, name


def test_unreachable_target_is_clamped_and_timed(robot):
    """Target on the ground beside the start: out of the tilt range for a while.

    Independent: the elevation atan2(-h, rho) of the target seen from the
    pivot, from the logged platform position, against the URDF lower limit.
    """
    target = (0.3, 0.3, 0.0)
    scenario = mp.load_scenario(
        {"target": {"position": list(target)}, "simulation": {"duration": 4.0}}
    )
    run = mp.simulate(robot, scenario)
    c = run.columns
    h = robot.parameters.pivot_height
    lower = robot.arm_limits["tilt"].lower
    rho = np.hypot(target[0] - c["x"], target[1] - c["y"])
    elevation = np.arctan2(target[2] - h, rho)
    outside = elevation < lower
    assert outside.sum() > 10
    expected = outside.sum() / scenario.simulation.output_rate
    assert run.summary()["unreachable_time"] == pytest.approx(expected, abs=1e-12)
    np.testing.assert_array_equal(c["tilt_des"][outside], lower)
    np.testing.assert_allclose(c["tilt_des"][~outside], elevation[~outside], atol=1e-12)
    # The arm is held at the limit (within the tracking error) meanwhile.
    assert np.min(c["tilt"]) > lower - 0.02
