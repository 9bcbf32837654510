"""Real-world conditions (docs/robustness.md): scenario keys and the defaults."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.errors import ScenarioError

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
    assert (
        mp.summarize(run).to_json()["error_at_tf"]
        == mp.summarize(paper_run).to_json()["error_at_tf"]
    )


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
    """Stored on one machine, computed on this one: equal to rounding.

    The same steps (the same evaluations): last-bit differences of libm,
    BLAS and CPU flags, carried along about 300 steps, stay near 1e-13
    relative (3e-14 between two machines of this kind). Were a step to move,
    the two would differ by the integrator's error (7e-8 rad at these
    tolerances, benchmarks/README.md).
    """
    summary = mp.summarize(paper_run).to_json()
    same_steps = summary["rhs_evaluations"] == BEFORE["rhs_evaluations"]
    if not same_steps:
        assert summary["rhs_evaluations"] == pytest.approx(1904, rel=0.05)
    tolerance = {"rel": 1e-10} if same_steps else {"abs": 1e-6}
    for name in ("error_at_tf", "peak_torque"):
        for joint, value in BEFORE[name].items():
            assert summary[name][joint] == pytest.approx(value, **tolerance), name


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
    lower = robot.arm_limits.tilt.lower
    rho = np.hypot(target[0] - c["x"], target[1] - c["y"])
    elevation = np.arctan2(target[2] - h, rho)
    outside = elevation < lower
    assert outside.sum() > 10
    # The share of the output samples out of reach, times the run's length.
    expected = scenario.simulation.duration * outside.sum() / c["t"].size
    assert mp.summarize(run).to_json()["unreachable_time"] == pytest.approx(
        expected, abs=1e-12
    )
    np.testing.assert_array_equal(c["tilt_des"][outside], lower)
    np.testing.assert_allclose(c["tilt_des"][~outside], elevation[~outside], atol=1e-12)
    # The arm is held at the limit (within the tracking error) meanwhile.
    assert np.min(c["tilt"]) > lower - 0.02


# ---- every new key: bad values give exit 2, name the key and the range ----

BAD_VALUES = {
    "actuators.limits": ["x", 1, "nan"],
    "controller.law": ["lqr", 2.0],
    "controller.rate": ["fast", math.nan, math.inf, 0.5, -1.0, 1e6],
    "controller.latency": ["x", math.nan, math.inf, -0.1, 2.0],
    "sensors.seed": [1.5, "x", -1, math.nan, 10**10],
    "sensors.encoder_counts": [1024.0, "x", 8, -4, 2**31, math.inf],
    "sensors.angle_noise": ["x", math.nan, math.inf, -1e-3, 2.0],
    "sensors.rate_noise": ["x", math.nan, math.inf, -1e-3, 20.0],
    "sensors.platform_noise": ["x", math.nan, math.inf, -0.1, 1.5],
    "model_error.mass_scale": [1.0, [1.0], [1.0, math.nan], [1.0, 0.0], [20.0, 1]],
    "model_error.inertia_scale": ["x", [1.0, math.inf], [0.01, 1.0]],
    "model_error.payload_mass": ["x", math.nan, math.inf, -1.0, 50.0],
    "model_error.payload_distance": ["x", math.nan, -0.1, 3.0],
    "disturbance.yaw_acceleration": ["x", math.nan, math.inf, -1.0, 1e3],
    "disturbance.yaw_frequency": ["x", math.nan, math.inf, -1.0, 1e3],
}


def _nested(dotted, value):
    section, name = dotted.split(".")
    return {section: {name: value}}


@pytest.mark.parametrize("dotted", sorted(BAD_VALUES))
def test_every_bad_value_names_the_key_and_its_range(dotted):
    section, name = dotted.split(".")
    spec = dataclasses_field(section, name).metadata["spec"]
    for value in BAD_VALUES[dotted]:
        with pytest.raises(ScenarioError) as caught:
            mp.load_scenario(_nested(dotted, value))
        text = str(caught.value)
        assert dotted in text, (value, text)
        assert spec.describe() in text, (value, text)


def dataclasses_field(section, name):
    import dataclasses

    section_type = type(getattr(mp.Scenario(), section))
    return {f.name: f for f in dataclasses.fields(section_type)}[name]


@pytest.mark.parametrize("section", SECTIONS)
def test_unknown_key_in_each_section_is_refused(section):
    with pytest.raises(ScenarioError, match=rf"{section}\.bogus.*valid here"):
        mp.load_scenario({section: {"bogus": 1}})


@pytest.mark.parametrize(
    ("data", "named"),
    [
        ({"controller": {"latency": 0.01}}, "controller.latency"),
        ({"sensors": {"angle_noise": 1e-3}}, "sensors.angle_noise"),
        ({"sensors": {"encoder_counts": 4096}}, "sensors.encoder_counts"),
        ({"disturbance": {"yaw_acceleration": 1.0}}, "disturbance.yaw_frequency"),
        (
            {
                "arm": {"controller_model": "analytic"},
                "model_error": {"mass_scale": [1.0, 1.1]},
            },
            "arm.controller_model",
        ),
    ],
)
def test_keys_that_need_another_key(data, named):
    with pytest.raises(ScenarioError, match=named):
        mp.load_scenario(data)


def test_cli_bad_condition_is_exit_2_and_writes_nothing(tmp_path, capsys):
    from mobile_pointer.cli import main

    config = tmp_path / "bad.toml"
    config.write_text("[controller]\nrate = nan\n")
    out = tmp_path / "out"
    code = main(["simulate", "--config", str(config), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert "controller.rate" in err and "0 or in [1, 100000] Hz" in err
    assert not out.exists()
