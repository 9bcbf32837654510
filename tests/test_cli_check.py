"""``mobile-pointer check``: the user's dynamics cross-check."""

from __future__ import annotations

import json
import subprocess
import sys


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
        assert report["analytic_vs_pinocchio"][key]["max_rel"] < 1e-10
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
