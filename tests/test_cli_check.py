"""``mobile-pointer check``: the user's dynamics cross-check."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

from mobile_pointer.dynamics import hand_derived_terms
from mobile_pointer.motion import PathState
from mobile_pointer.paper.printed import printed_arm_terms
from mobile_pointer.robot import to_pinocchio


def _run(*args):
    return subprocess.run(
        [sys.executable, "-m", "mobile_pointer", *args],
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_check_json_reports_agreement_and_the_errata():
    result = _run("check", "--samples", "300", "--seed", "4", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)  # stdout is only the JSON document
    assert report["samples"] == 300
    for key in ("M", "h"):
        assert report["analytic_vs_pinocchio"][key]["max_rel"] < 1e-13  # 1e-14 seen
    assert report["printed_vs_pinocchio"]["h"]["max_abs"] > 1.0
    errors = {row["term"]: row for row in report["printed_terms"]}
    for misprint in (
        "h_pan.path_acceleration",
        "h_pan.centripetal",
        "h_tilt.speed_tilt_rate",
    ):
        assert errors[misprint]["max_abs_error"] > 1.0
    for right in ("m22", "m12", "h_tilt.path_acceleration", "h_tilt.gravity"):
        assert errors[right]["max_abs_error"] < 1e-12


def _recompute(robot, samples, seed):
    """The check's statistics, recomputed here: the documented sampling
    (``mobile-pointer check --help`` ranges, in the report), the world state
    written out by hand, Pinocchio's CRBA and RNEA called directly."""
    ranges = {
        "speed": 5.0,
        "yaw_rate": 3.0,
        "arm_rate": 5.0,
        "acceleration": 5.0,
        "yaw_acceleration": 5.0,
        "pan_acceleration": 20.0,
    }
    rng = np.random.default_rng(seed)
    worst = {
        key: [0.0, 0.0]
        for key in ("analytic M", "analytic h", "printed M", "printed h")
    }
    term_max: dict[str, float] = {}
    data = robot.model.createData()
    for _ in range(samples):
        state = PathState(
            heading=rng.uniform(-math.pi, math.pi),
            pan=rng.uniform(-math.pi, math.pi),
            tilt=rng.uniform(-0.5, 0.5 * math.pi),
            speed=rng.uniform(-5.0, 5.0),
            yaw_rate=rng.uniform(-3.0, 3.0),
            pan_rate=rng.uniform(-5.0, 5.0),
            tilt_rate=rng.uniform(-5.0, 5.0),
            acceleration=rng.uniform(-5.0, 5.0),
            yaw_acceleration=rng.uniform(-5.0, 5.0),
        )
        pan_acc = rng.uniform(-20.0, 20.0)
        x, y = rng.uniform(-100.0, 100.0, 2)
        c, s = math.cos(state.heading), math.sin(state.heading)
        lateral = state.speed * state.yaw_rate
        q = np.array([x, y, state.heading, state.pan, state.tilt])
        v = np.array(
            [
                state.speed * c,
                state.speed * s,
                state.yaw_rate,
                state.pan_rate,
                state.tilt_rate,
            ]
        )
        a = np.array(
            [
                state.acceleration * c - lateral * s,
                state.acceleration * s + lateral * c,
                state.yaw_acceleration,
                0.0,
                0.0,
            ]
        )
        qp = to_pinocchio(q)
        m_ref = pin.crba(robot.model, data, qp)[3:, 3:].copy()
        h_ref = pin.rnea(robot.model, data, qp, v, a)[3:].copy()
        correct = hand_derived_terms(robot.parameters, state)
        printed = printed_arm_terms(robot.parameters, state, pan_acc)
        for name, terms in (("analytic", correct), ("printed", printed)):
            m = np.array([[terms.m11, terms.m12], [terms.m12, terms.m22]])
            h = np.array([sum(terms.h_pan.values()), sum(terms.h_tilt.values())])
            for key, got, ref in (("M", m, m_ref), ("h", h, h_ref)):
                entry = worst[f"{name} {key}"]
                diff = np.abs(got - ref).max()
                entry[0] = max(entry[0], diff)
                entry[1] = max(entry[1], diff / np.abs(ref).max())
        for entry in ("m11", "m22", "m12"):
            error = abs(getattr(printed, entry) - getattr(correct, entry))
            term_max[entry] = max(term_max.get(entry, 0.0), error)
        for row in ("h_pan", "h_tilt"):
            for term, value in getattr(correct, row).items():
                error = abs(getattr(printed, row)[term] - value)
                term_max[f"{row}.{term}"] = max(
                    term_max.get(f"{row}.{term}", 0.0), error
                )
    return worst, term_max, ranges


def test_check_json_numbers_match_an_in_process_recomputation(robot):
    result = _run("check", "--samples", "200", "--seed", "11", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    worst, term_max, ranges = _recompute(robot, 200, 11)
    assert (report["samples"], report["seed"], report["ranges"]) == (200, 11, ranges)
    for key in ("M", "h"):
        # Rounding-level agreement: both sides tiny (measured ~1e-15).
        mine = worst[f"analytic {key}"]
        theirs = report["analytic_vs_pinocchio"][key]
        assert max(mine[1], theirs["max_rel"]) < 1e-13
        assert max(mine[0], theirs["max_abs"]) < 1e-12
        # The misprints: large, and the same numbers.
        mine = worst[f"printed {key}"]
        theirs = report["printed_vs_pinocchio"][key]
        assert theirs["max_abs"] == pytest.approx(mine[0], rel=1e-12)
        assert theirs["max_rel"] == pytest.approx(mine[1], rel=1e-12)
    assert worst["printed h"][0] > 1.0
    rows = {row["term"]: row for row in report["printed_terms"]}
    assert set(rows) == set(term_max)
    for term, error in term_max.items():
        assert rows[term]["max_abs_error"] == pytest.approx(error, rel=1e-12, abs=1e-13)
    # The h_tilt speed-tilt-rate term is spurious (the correct one is 0), so
    # its error is the printed term itself, at the typical state too.
    typical = PathState(
        **{k: v for k, v in report["typical_state"].items() if k != "pan_acceleration"}
    )
    printed = printed_arm_terms(
        robot.parameters, typical, report["typical_state"]["pan_acceleration"]
    )
    assert rows["h_tilt.speed_tilt_rate"]["typical_error"] == pytest.approx(
        printed.h_tilt["speed_tilt_rate"], rel=1e-15
    )
    assert abs(rows["h_tilt.speed_tilt_rate"]["typical_error"]) > 0.1


def test_check_text_table():
    result = _run("check", "--samples", "20")
    assert result.returncode == 0, result.stderr
    assert "analytic vs pinocchio h" in result.stdout
    assert "h_tilt.speed_tilt_rate" in result.stdout


def test_check_rejects_bad_arguments_with_exit_2():
    result = _run("check", "--samples", "0")
    assert result.returncode == 2
    assert "--samples" in result.stderr and "not in 1..100000" in result.stderr
    result = _run("check", "--urdf", "/no/such/robot.urdf")
    assert result.returncode == 2
    assert "/no/such/robot.urdf" in result.stderr
