"""``errors.png``: the joint errors against e_max, and the line-of-sight error.

The joint errors (pan, tilt) measure how well the arm follows its reference;
the reference is clamped to the joint ranges, so a target out of reach leaves
them small. The bottom panel is what the camera or antenna misses by: the
angle between the pointing axis and the line to the target
(``line_of_sight_error``), which no clamp hides.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..simulation import Run
from ..values import ARM_JOINTS
from .plot_style import (
    curves,
    figure,
    finish,
    joint_label,
    label,
    level_note,
    style,
    tf_line,
)

__all__ = ["FLOOR", "draw_errors"]

#: Smallest |error| drawn [rad]: the log axes cannot show 0.
FLOOR = 1e-16


def _noise_floors(ax: Any, runs: Mapping[str, Run], joint: str) -> None:
    """With imperfect sensors: the std of measured minus true angle."""
    for name, run in runs.items():
        c = run.columns
        floor = float(np.std(c[f"{joint}_measured"] - c[joint]))
        if floor > 0.0:
            ax.axhline(
                floor,
                color=style(name)[0],
                lw=1.0,
                ls=(0, (1, 2)),
                label=f"{label(name)}: sensor noise floor {floor:.2g} rad",
            )


def _band(ax: Any, runs: Mapping[str, Run], joint: str, e_max: float) -> None:
    """The admissible band (|e| <= e_max) and the integrator's floor."""
    ax.axhline(e_max, color="tab:purple", lw=1, label="admissible e_max")
    level_note(ax, e_max, f"e_max {e_max:g} rad", color="tab:purple")
    ax.axhspan(FLOOR, e_max, color="tab:purple", alpha=0.07)
    floor = max(getattr(r.integration_tolerance, joint) for r in runs.values())
    # Below it the error is the integrator's, not the controller's.
    ax.axhspan(FLOOR, floor, color="0.5", alpha=0.15)
    ax.axhline(floor, color="0.4", lw=0.8, ls=":", label="integration tolerance")


def draw_errors(runs: Mapping[str, Run], horizon: float) -> Any:
    """Joint errors and the line-of-sight error on log axes.

    Args:
        runs: Runs by gain-set name (the same path and robot).
        horizon: t_f [s].

    Returns:
        The figure; its axes are labelled ``"pan"``, ``"tilt"`` and
        ``"line of sight"``.
    """
    first = next(iter(runs.values()))
    fig = figure((7.5, 9.8))
    axes = list(fig.subplots(3, 1, sharex=True))
    for ax, joint in zip(axes[:2], ARM_JOINTS, strict=True):
        ax.set_label(joint)
        curves(
            ax,
            runs,
            joint,
            lambda r, j: np.maximum(np.abs(r.columns[f"{j}_error"]), FLOOR),
        )
        _noise_floors(ax, runs, joint)
        _band(ax, runs, joint, getattr(first.e_max, joint))
        ax.set_ylabel(f"{joint_label(first, joint)} |error| [rad]")
    sight = axes[2]
    sight.set_label("line of sight")
    curves(
        sight,
        runs,
        "line_of_sight_error",
        lambda r, column: np.maximum(r.columns[column], FLOOR),
    )
    sight.set_ylabel("line of sight error [rad]")
    sight.set_title(
        "angle between the pointing axis and the line to the target", fontsize=9
    )
    for ax in axes:
        tf_line(ax, horizon)
        ax.set_yscale("log")
        drawn = [line.get_ydata() for line in ax.get_lines()[: len(runs)]]
        smallest = min(float(np.min(y)) for y in drawn)
        ax.set_ylim(bottom=max(FLOOR, 0.1 * smallest))
        ax.grid(alpha=0.3, which="both")
    axes[-1].set_xlabel("t [s]")
    return finish(fig, axes, "Tracking error and line-of-sight error")
