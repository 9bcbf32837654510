"""``torques.png``: the arm torques with the URDF effort limits (cf. Fig. 6).

Left, the whole run; right, the first ``EARLY`` seconds magnified (the
Riccati gains' peak lies there). A ticking controller's torques are drawn as
steps (held between ticks); with saturating actuators the applied torque is
drawn thin beside the commanded one.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..simulation import Run
from ..values import ARM_JOINTS
from .plot_style import (
    curves,
    figure,
    figure_note,
    finish,
    joint_label,
    label,
    level_note,
    style,
    tf_line,
)

__all__ = ["EARLY", "draw_torques"]

#: Length of the start-up window shown magnified [s]: the Riccati gains'
#: torque peak (Fig. 6) lies in it.
EARLY = 0.3


def _applied(
    ax: Any, runs: Mapping[str, Run], joint: str, until: float | None = None
) -> None:
    """With saturating actuators: the torque the plant received, thin."""
    for name, run in runs.items():
        if not run.torque_limited:
            continue
        t = run.columns["t"]
        kept = slice(None) if until is None else t <= until
        ax.plot(
            t[kept],
            run.columns[f"tau_{joint}_applied"][kept],
            color=style(name)[0],
            lw=0.8,
            alpha=0.6,
            label=f"{label(name)}: applied",
            drawstyle="steps-post" if run.controller_rate > 0 else "default",
        )


def draw_torques(runs: Mapping[str, Run], horizon: float) -> Any:
    """Torque panels (axes ``"pan"``, ``"pan, first 0.3 s"``, ...).

    Args:
        runs: Runs by gain-set name (the same path and robot).
        horizon: t_f [s].

    Returns:
        The figure.
    """
    first = next(iter(runs.values()))
    limits = first.limits
    fig = figure((10.5, 6.8))
    axes = fig.subplots(2, 2, width_ratios=(2.0, 1.0))
    for (whole, early), joint in zip(axes, ARM_JOINTS, strict=True):
        whole.set_label(joint)
        early.set_label(f"{joint}, first {EARLY:g} s")

        def torque(run: Run, j: str) -> Any:
            return run.columns[f"tau_{j}"]

        curves(whole, runs, joint, torque, steps=True)
        curves(early, runs, joint, torque, until=EARLY, steps=True)
        _applied(whole, runs, joint)
        _applied(early, runs, joint, until=EARLY)
        low, high = early.dataLim.intervaly
        pad = 0.08 * max(high - low, 1e-3)
        effort = getattr(limits, joint).effort
        for ax in (whole, early):
            for sign in (1.0, -1.0):
                ax.axhline(
                    sign * effort,
                    color="k",
                    lw=1,
                    ls=(0, (5, 3)),
                    label="URDF effort limits",
                )
        level_note(whole, effort, f"±{effort:g} N m")
        early.set_ylim(low - pad, high + pad)  # the limits show if they are near
        early.set_xlim(0.0, EARLY)
        tf_line(whole, horizon)
        whole.set_ylabel(f"{joint_label(first, joint)} torque [N m]")
        early.set_ylabel("torque [N m]")
        early.set_title(f"first {EARLY:g} s", fontsize=9)
        for ax in (whole, early):
            ax.set_xlabel("t [s]")
            ax.grid(alpha=0.3)
    return finish(fig, list(axes.flat), "Arm torques" + figure_note(first, 6))
