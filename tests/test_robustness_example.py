"""examples/robustness.py runs (quick mode) and its tables hold together."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from mobile_pointer.robot import load_robot

SCRIPT = Path(__file__).resolve().parents[1] / "examples" / "robustness.py"


@pytest.mark.slow
def test_robustness_studies_quick(tmp_path):
    result = subprocess.run(
        [sys.executable, str(SCRIPT), str(tmp_path), "--quick"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    out = result.stdout
    effort = load_robot().arm_limits.pan.effort
    peaks = dict(re.findall(r"^\| (optimal|riccati) \| (\S+) \|", out, re.M))
    assert float(peaks["optimal"]) < effort < float(peaks["riccati"])
    ratio = float(re.search(r"estimate.*ratio (\S+)\)", out).group(1))
    assert 0.8 < ratio < 1.25
    fixed = re.search(
        r"^\| computed_torque_fixed_platform \| \S+ \| (\S+) \|", out, re.M
    )
    assert float(fixed.group(1)) > 10.0
    # The 1 and 2 Hz rates are below the sampled-PD stability limit (7.7 Hz).
    assert re.search(r"^\| 1 \| inf \|", out, re.M)
    assert (tmp_path / "error_vs_rate.png").stat().st_size > 10_000
