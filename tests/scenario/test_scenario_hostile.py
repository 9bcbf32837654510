"""Hostile scenario files: every one refused with a short message naming it."""

from __future__ import annotations

import dataclasses
import os

import numpy as np
import pytest

from mobile_pointer.errors import ScenarioError, ScenarioFileError
from mobile_pointer.files import MAX_CONFIG_BYTES as MAX_SCENARIO_BYTES
from mobile_pointer.scenario import load_scenario, resolve_scenario

HUGE = "1" + "0" * 400  # an integer beyond the float range (about 1.8e308)


def _load(tmp_path, text):
    path = tmp_path / "s.toml"
    path.write_text(text)
    return load_scenario(path)


@pytest.mark.parametrize(
    ("text", "name", "valid"),
    [
        (f"[simulation]\nduration = {HUGE}\n", "simulation.duration", "[0.01, 3600] s"),
        (f"[target]\nposition = [{HUGE}, 0, 0]\n", "target.position", "+-1e+06 m"),
        (f"[gains.pan]\ne_max = -{HUGE}\n", "gains.pan.e_max", "[1e-06, 10] rad"),
        (f"[platform]\nknot_times = [0, {HUGE}]\n", "platform.knot_times", "3600"),
    ],
)
def test_integer_beyond_float_range_names_key_and_range(tmp_path, text, name, valid):
    with pytest.raises(ScenarioError) as info:
        _load(tmp_path, text)
    message = str(info.value)
    assert message.startswith(f"{name} = ")
    assert valid in message
    assert len(message) < 600  # the 401-digit value is abbreviated


@pytest.mark.parametrize(
    "text",
    [
        "x = " + "[" * 100_000 + "]" * 100_000 + "\n",
        "x = " + "{a = " * 100_000 + "1" + "}" * 100_000 + "\n",
    ],
)
def test_deep_nesting_is_a_short_file_error(tmp_path, text):
    with pytest.raises(ScenarioFileError) as info:
        _load(tmp_path, text)
    assert "nested too deeply" in str(info.value)
    assert len(str(info.value)) < 300


def test_dotted_key_with_20000_parts_is_a_short_unknown_key(tmp_path):
    with pytest.raises(ScenarioError) as info:
        _load(tmp_path, ".".join(["a"] * 20_000) + " = 1\n")
    assert str(info.value).startswith("a = ")
    assert "unknown key" in str(info.value)
    assert len(str(info.value)) < 300


def test_deep_unknown_key_inside_a_known_section(tmp_path):
    with pytest.raises(ScenarioError) as info:
        _load(tmp_path, "gains.pan." + ".".join(["b"] * 3_000) + " = 1\n")
    assert str(info.value).startswith("gains.pan.b = ")
    assert len(str(info.value)) < 400


def test_quoted_dotted_key_is_unknown(tmp_path):
    with pytest.raises(ScenarioError) as info:
        _load(tmp_path, '"gains.pan" = {e_max = 0.004}\n')
    assert str(info.value).startswith('"gains.pan" = ')
    assert "unknown key" in str(info.value)


def test_quoted_dotted_table_does_not_override_the_real_one(tmp_path):
    text = '[gains.pan]\ne_max = 0.005\n["gains.pan"]\ne_max = 0.002\n'
    with pytest.raises(ScenarioError, match=r'^"gains\.pan" = .*unknown key'):
        _load(tmp_path, text)


def test_empty_knot_times_names_knot_times_and_the_rule(tmp_path):
    with pytest.raises(ScenarioError) as info:
        _load(tmp_path, "[platform]\nknot_times = []\n")
    message = str(info.value)
    assert message.startswith("platform.knot_times = []")
    for rule in ("at least 1", "strictly increasing", "as many as each wheel-speed"):
        assert rule in message


def test_huge_list_value_is_abbreviated(tmp_path):
    values = ", ".join(["1.0"] * 100_000)
    with pytest.raises(ScenarioError) as info:
        _load(tmp_path, f"[target]\nposition = [{values}]\n")
    message = str(info.value)
    assert message.startswith("target.position = [1.0, 1.0, 1.0, ...]")
    assert "100000 elements" in message
    assert len(message) < 400


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_device_is_refused_before_reading(device):
    with pytest.raises(ScenarioFileError, match="regular TOML file"):
        load_scenario(device)


def test_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)  # no writer: open() would block for ever
    with pytest.raises(ScenarioFileError, match="not a regular file"):
        load_scenario(fifo)


def test_directory_is_refused(tmp_path):
    with pytest.raises(ScenarioFileError, match="a directory"):
        load_scenario(tmp_path)


def test_file_over_the_size_limit_is_refused(tmp_path):
    path = tmp_path / "big.toml"
    path.write_text("#" * MAX_SCENARIO_BYTES + "\n")
    with pytest.raises(ScenarioFileError) as info:
        load_scenario(path)
    assert f"at most {MAX_SCENARIO_BYTES} bytes" in str(info.value)
    assert f"({MAX_SCENARIO_BYTES + 1} bytes)" in str(info.value)


def test_file_at_the_size_limit_is_read(tmp_path):
    path = tmp_path / "full.toml"
    text = "[simulation]\nduration = 2.0\n"
    path.write_text(text + "#" * (MAX_SCENARIO_BYTES - len(text)))
    assert load_scenario(path).simulation.duration == 2.0


def _gain_ends():
    """Every [gains.<joint>] key at both ends of its schema range."""
    from mobile_pointer.scenario.schema import JointGainsConfig

    for joint in ("pan", "tilt"):
        for f in dataclasses.fields(JointGainsConfig):
            bound = f.metadata["spec"].bound
            for value in (bound.low, bound.high):
                yield joint, f.name, value


@pytest.mark.parametrize("horizon", [0.01, 1.0, 3600.0])
def test_every_documented_gain_range_end_has_optimal_gains(horizon):
    """Issue 10, item 6: e_rate_max = 1e-6 and e_max = 10 were refused."""
    from mobile_pointer.control import critically_damped_cost
    from mobile_pointer.scenario import design_gains, gain_weights

    for joint, name, value in _gain_ends():
        scenario = resolve_scenario(
            {
                "gains": {"horizon": horizon, joint: {name: value}},
                "simulation": {"duration": 3600.0},
            }
        )
        gains = getattr(design_gains(scenario, "optimal"), joint)
        lam = gains.kv / 2.0
        assert gains.kp == pytest.approx(lam * lam, rel=1e-12)  # critically damped
        # lam minimises J: no point of a fine grid around it is lower.
        w = gain_weights(scenario, joint)
        k = ("pan", "tilt").index(joint)
        e0 = scenario.gains.design_initial_error[k]
        cost = critically_damped_cost(lam, w, horizon, e0)
        near = np.geomspace(lam / 1.2, lam * 1.2, 41)
        others = [critically_damped_cost(x, w, horizon, e0) for x in near]
        assert cost <= min(others) * (1 + 1e-14), (joint, name, value)


def test_rk45_cost_estimate_matches_a_stiff_run(robot):
    """The estimate from the fastest pole against the integrator's count."""
    import mobile_pointer as mp
    from mobile_pointer.control import riccati_gains
    from mobile_pointer.scenario import design_gains, gain_weights
    from mobile_pointer.simulation.runner import rk45_estimate

    scenario = resolve_scenario(
        {
            "gains": {"pan": {"rate_weight": 1e3}},
            "simulation": {"duration": 1.0, "gains": "riccati", "output_rate": 10},
        }
    )
    pole, estimate = rk45_estimate(design_gains(scenario, "riccati"), 1.0)
    # Independent: the closed form K_v of the LQR, and its fast root.
    w = gain_weights(scenario, "pan")
    kv = riccati_gains(w).kv
    kp = riccati_gains(w).kp
    assert pole == pytest.approx((kv + (kv * kv - 4 * kp) ** 0.5) / 2, rel=1e-12)
    measured = mp.simulate(robot, scenario, "riccati").rhs_evaluations
    assert 0.7 * estimate < measured < 2.0 * estimate


@pytest.mark.parametrize("method", ["Radau", "LSODA"])
def test_stiff_methods_agree_with_rk45(robot, method):
    import mobile_pointer as mp

    data = {"simulation": {"duration": 1.0, "gains": "riccati", "output_rate": 50}}
    reference = mp.simulate(robot, resolve_scenario(data), "riccati")
    data["simulation"]["method"] = method
    data["simulation"]["rtol"] = 1e-9
    data["simulation"]["atol"] = 1e-11
    run = mp.simulate(robot, resolve_scenario(data), "riccati")
    for column in ("pan", "tilt", "pan_error", "tilt_error"):
        difference = np.abs(run.columns[column] - reference.columns[column]).max()
        assert difference < 1e-5, column  # RK45's own error at rtol 1e-7


def test_a_stiff_loop_runs_fast_with_radau(robot):
    import mobile_pointer as mp

    scenario = resolve_scenario(
        {
            "gains": {"pan": {"rate_weight": 1e6}},
            "simulation": {"duration": 2.0, "method": "Radau", "gains": "riccati"},
        }
    )
    run = mp.simulate(robot, scenario, "riccati")
    assert run.rhs_evaluations < 20_000  # RK45: 423 038 (22.7 s)
    assert abs(run.columns["tilt_error"][-1]) < scenario.gains.tilt.e_max
