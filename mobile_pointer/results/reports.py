"""Plain-text tables the command line prints (``--json`` prints the data)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from ..scenario import GainReport
from ..values import ARM_JOINTS
from .summary import RunSummary

__all__ = ["gains_text", "simulate_text"]


def simulate_text(summaries: Mapping[str, RunSummary], out: Path) -> str:
    """Errors at t_f, peak torques and integrator of each run, and the files."""
    lines = [
        f"{'gains':16s} {'|e(t_f)| pan':>13s} {'tilt':>10s} "
        f"{'peak tau pan':>13s} {'tilt':>8s}  {'method':9s}  [rad, N m]"
    ]
    chosen = {}
    for name, summary in summaries.items():
        e, tau = summary.error_at_tf, summary.peak_torque
        lines.append(
            f"{name:16s} {e.pan:13.3e} {e.tilt:10.3e} {tau.pan:13.2f} {tau.tilt:8.2f}"
            f"  {summary.method_run}"
        )
        if summary.method != summary.method_run:
            chosen[summary.method_run] = summary.method_reason
    lines += [f"{summary.method} -> {run}: {why}" for run, why in chosen.items()]
    lines.append(
        f"Results and figures in {out}/ (open {out}/animation.html in a browser)"
        if (out / "animation.html").exists()
        else f"Results and figures in {out}/"
    )
    return "\n".join(lines)


def gains_text(report: GainReport) -> str:
    """Table 3, computed: optimal, Riccati and finite-horizon gains."""
    finite = report.riccati_finite
    lines = [
        "Gains (cf. Table 3)",
        f"{'':6s} {'':3s} {'optimal':>16s} {'Riccati':>16s} {'Riccati, t_f':>16s}",
        f"{'':6s} {'':3s} {'':>16s} {'(t_f = inf)':>16s} {'(at t = 0)':>16s}",
    ]
    for joint in ARM_JOINTS:
        for gain in ("kp", "kv"):
            optimal = getattr(getattr(report.optimal, joint), gain)
            riccati = getattr(getattr(report.riccati, joint), gain)
            at_start = getattr(getattr(finite, joint), gain)[0]
            lines.append(
                f"{joint:6s} {gain:3s} {optimal:16.10g} {riccati:16.10g} "
                f"{at_start:16.10g}"
            )
    assumptions = report.assumptions
    pan = assumptions.pan
    lines.append(
        f"Assumptions: t_f = {assumptions.horizon:g} s, e_max = {pan.e_max:g} rad, "
        f"e_rate_max = {pan.e_rate_max:g} rad/s, design initial error "
        f"{pan.design_initial_error:.6g} rad at rate "
        f"{pan.design_initial_error_rate:g} rad/s (pan; --json for all)"
    )
    return "\n".join(lines)
