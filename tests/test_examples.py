"""The example scripts run, and say what the paper says."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _run(script, *args):
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_kinematics_demo_prints_parameters_and_angles():
    out = _run("kinematics_demo.py")
    assert re.search(r"arm_mass\s+4 kg", out)
    assert re.search(r"track\s+0\.3 m", out)
    # At t = 0 the platform is at the origin, heading 0: pan = atan2(100, 100).
    first = re.search(r"^\s+0\.00\s+0\.000\s+0\.000\s+0\.0000\s+(\S+)", out, re.M)
    assert float(first.group(1)) == pytest.approx(0.78540, abs=1e-5)


def test_reproduce_paper_prints_table_3_and_writes_the_figures(tmp_path):
    out = _run("reproduce_paper.py", str(tmp_path))
    printed = dict(
        re.findall(r"(pan\s+kp|pan\s+kv|tilt kp|tilt kv): optimal (\S+)", out)
    )
    table_3 = {
        "pan  kp": 58.93047120,
        "pan  kv": 15.35323695,
        "tilt kp": 39.36845645,
        "tilt kv": 12.54885755,
    }
    for key, value in table_3.items():
        assert float(printed[key]) == pytest.approx(value, rel=5e-9), key
    for name in ("path.png", "states.png", "torques.png", "errors.png"):
        assert (tmp_path / name).stat().st_size > 10_000
