"""``mobile-pointer simulate``: the numbers in its files, not just their shape.

The CSV must hold the run's own arrays to the last bit (``repr`` round trip),
and every metric of ``summary.json`` must follow from the CSV by a
recomputation written here. The scenario starts the pan past the target, so
the pan torques are negative first: a peak taken as ``max`` instead of
``max(abs)`` shows.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.robot import default_urdf_path
from mobile_pointer.simulation import PointingSimulation

SCENARIO = (
    "[arm]\ninitial_position = [1.5, 0.3]\n"
    "[simulation]\nduration = 2.0\noutput_rate = 50\n"
)
HEADER = (
    "t x y heading speed yaw_rate pan tilt pan_rate tilt_rate pan_des tilt_des "
    "pan_rate_des tilt_rate_des pan_acc_des tilt_acc_des tau_pan tau_tilt "
    "pan_error tilt_error pan_acc tilt_acc pan_measured tilt_measured "
    "tau_pan_applied tau_tilt_applied target_x target_y target_z "
    "tau_pan_decided tau_tilt_decided pan_at_stop tilt_at_stop line_of_sight_error"
).split()
# Table 3 (K_p, K_v), as printed.
TABLE_3 = {
    "optimal": {"pan": (58.93047120, 15.35323695), "tilt": (39.36845645, 12.54885755)},
    "riccati": {"pan": (346.4101615, 103.4060942), "tilt": (282.8427125, 102.7895200)},
}
JOINTS = ("pan", "tilt")


@pytest.fixture(scope="module")
def results(tmp_path_factory, robot):
    """The CLI's files and, in this process, the same scenario's runs."""
    folder = tmp_path_factory.mktemp("values")
    config = folder / "scenario.toml"
    config.write_text(SCENARIO)
    out = folder / "out"
    done = subprocess.run(
        [
            *(sys.executable, "-m", "mobile_pointer", "simulate"),
            *("--config", str(config), "--out", str(out), "--json"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    tables = {}
    for name in ("optimal", "riccati"):
        with (out / f"trajectory_{name}.csv").open(newline="") as handle:
            rows = list(csv.reader(handle))
        assert rows[0] == HEADER
        values = np.array([[float(v) for v in row] for row in rows[1:]])
        tables[name] = {key: values[:, k] for k, key in enumerate(HEADER)}
    # "auto" may pick another integrator here (a process that has loaded the
    # compiled path takes it): rerun the one the CLI's summary says it ran.
    (method,) = {summary["runs"][name]["method_run"] for name in tables}
    scenario = mp.load_scenario(config)
    scenario = dataclasses.replace(
        scenario, simulation=dataclasses.replace(scenario.simulation, method=method)
    )
    simulation = PointingSimulation(robot, scenario)
    runs = {name: simulation.run(name) for name in ("optimal", "riccati")}
    return summary, tables, runs


def _urdf_limits():
    joints = {
        j.get("name"): j.find("limit")
        for j in ET.parse(default_urdf_path()).iter("joint")
    }
    return {
        j: (float(joints[j].get("effort")), float(joints[j].get("velocity")))
        for j in JOINTS
    }


@pytest.mark.parametrize("name", ["optimal", "riccati"])
def test_csv_holds_the_runs_arrays_bit_for_bit(results, name):
    _, tables, runs = results
    table, run = tables[name], runs[name]
    assert len(table["t"]) == 101  # 2 s at 50 Hz, both ends
    for column in HEADER:
        expected = run.columns[column]
        assert table[column].tolist() == expected.tolist(), column
    # The columns are distinct signals (a swap would not go unseen).
    assert np.max(np.abs(table["tau_pan"] - table["tau_tilt"])) > 1.0


@pytest.mark.parametrize("name", ["optimal", "riccati"])
def test_summary_metrics_follow_from_the_csv(results, name):
    summary, tables, _ = results
    c, s = tables[name], summary["runs"][name]
    limits = _urdf_limits()
    tf = 1.0  # the paper's horizon, the scenario's default
    assert s["tf"] == tf
    at_tf = np.flatnonzero(c["t"] == tf)
    assert at_tf.size == 1  # t_f is a sample of the 50 Hz grid
    after = c["t"] >= tf
    for j in JOINTS:
        tau, rate, error = c[f"tau_{j}"], c[f"{j}_rate"], c[f"{j}_error"]
        assert s["peak_torque"][j] == max(abs(float(x)) for x in tau)
        assert s["initial_torque"][j] == tau[0]
        assert s["peak_rate"][j] == max(abs(float(x)) for x in rate)
        assert s["max_abs_error_after_tf"][j] == max(
            abs(float(x)) for x in error[after]
        )
        assert s["error_at_tf"][j] == pytest.approx(abs(error[at_tf[0]]), rel=1e-14)
        assert s["e_max"][j] == 0.005  # Table 2
        effort, velocity = limits[j]
        assert s["effort_limit"][j] == effort and s["velocity_limit"][j] == velocity
        assert s["over_effort_limit"][j] == (max(abs(tau)) > effort)
        assert s["over_velocity_limit"][j] == (max(abs(rate)) > velocity)
        kp, kv = TABLE_3[name][j]
        assert s["gains"][j]["kp"] == pytest.approx(kp, rel=1e-8)
        assert s["gains"][j]["kv"] == pytest.approx(kv, rel=1e-8)
    met = all(abs(c[f"{j}_error"][at_tf[0]]) <= 0.005 for j in JOINTS)
    assert s["tolerance_met_at_tf"] is met
    # The real-world-condition metrics (ideal actuators and sensors here).
    for j in JOINTS:
        error = np.abs(c[f"{j}_error"])
        assert s["applied_peak_torque"][j] == max(abs(c[f"tau_{j}_applied"]))
        assert c[f"tau_{j}_applied"].tolist() == c[f"tau_{j}"].tolist()
        assert c[f"{j}_measured"].tolist() == c[j].tolist()
        assert s["saturated_fraction"][j] == 0.0
        assert s["rms_error_after_tf"][j] == pytest.approx(
            math.sqrt(sum(float(e) ** 2 for e in error[after]) / after.sum()),
            rel=1e-12,
        )
        outside = [float(t) for t, e in zip(c["t"], error, strict=True) if e > 0.005]
        assert s["settling_time"][j] == (outside[-1] if outside else 0.0)
    assert s["tolerance_met"] is all(
        max(abs(c[f"{j}_error"][after])) <= 0.005 for j in JOINTS
    )
    assert s["unreachable_time"] == 0.0
    for axis, value in zip("xyz", (100.0, 100.0, 10.0), strict=True):
        assert set(c[f"target_{axis}"].tolist()) == {value}  # the paper's fixed target
    assert met is (name == "optimal")  # Riccati misses it on pan (Section 5)
    # The recomputation has power: the pan peak is a negative torque, and the
    # error after t_f is not zero.
    assert -min(c["tau_pan"]) > max(c["tau_pan"])
    assert min(s["max_abs_error_after_tf"].values()) > 1e-4


def test_summary_counts_and_ratios(results):
    summary, tables, runs = results
    for name, run in runs.items():
        # Deterministic integration: the CLI's run took the same steps.
        assert summary["runs"][name]["rhs_evaluations"] == run.rhs_evaluations
    ratios = summary["comparison"]
    optimal, riccati = tables["optimal"], tables["riccati"]
    for j in JOINTS:
        tau_o, tau_r = optimal[f"tau_{j}"], riccati[f"tau_{j}"]
        assert ratios["initial_torque_ratio_riccati_to_optimal"][j] == pytest.approx(
            abs(tau_r[0] / tau_o[0]), rel=1e-15
        )
        assert ratios["peak_torque_ratio_riccati_to_optimal"][j] == pytest.approx(
            max(abs(tau_r)) / max(abs(tau_o)), rel=1e-15
        )
    warned = [w for w in summary["runs"]["riccati"]["warnings"] if "torque" in w]
    over = [j for j in JOINTS if max(abs(riccati[f"tau_{j}"])) > _urdf_limits()[j][0]]
    assert len(warned) == len(over) >= 1
    assert all(f"peak {j} torque" in w for j, w in zip(over, warned, strict=True))
    assert math.isfinite(summary["runs"]["optimal"]["wall_time_s"])
