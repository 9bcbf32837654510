"""``states.png``: the arm's angles and rates against their references (cf. Fig. 5).

Left, each joint's angle with the desired one (Eq. 6, clamped to the joint
range) and the URDF position limits; right, its rate with the desired rate
and the URDF velocity limits; shaded where the joint is held at a stop. A
moving target adds its x, y, z below.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..simulation import Run
from ..values import ARM_JOINTS
from .path_plot import target_panel
from .plot_style import (
    curves,
    figure,
    figure_note,
    finish,
    joint_label,
    limit_lines,
    tf_line,
)

__all__ = ["draw_states"]


def _desired(ax: Any, run: Run, column: str) -> None:
    ax.plot(
        run.columns["t"],
        run.columns[column],
        color="k",
        lw=0.9,
        alpha=0.7,
        label="desired",
    )


def _held(ax: Any, run: Run, joint: str) -> None:
    """Shade where the joint is held at a URDF stop (``docs/derivations.md`` §16)."""
    held = run.columns[f"{joint}_at_stop"] == 1.0
    if held.any():
        ax.fill_between(
            run.columns["t"],
            0.0,
            1.0,
            where=held,
            transform=ax.get_xaxis_transform(),
            color="0.88",
            lw=0,
            label="held at a URDF stop",
        )


def draw_states(runs: Mapping[str, Run], horizon: float, moving: bool) -> Any:
    """The angle and rate panels (axes labelled ``"pan"``, ``"pan rate"``, ...).

    Args:
        runs: Runs by gain-set name (the same path and robot).
        horizon: t_f [s].
        moving: Whether to add the target's panel (``"target"``).

    Returns:
        The figure.
    """
    first = next(iter(runs.values()))
    layout = [[joint, f"{joint} rate"] for joint in ARM_JOINTS]
    if moving:
        layout.append(["target", "target"])
    fig = figure((11.0, 3.0 * len(layout) + 0.8))
    panels = fig.subplot_mosaic(layout, sharex=True)
    for joint in ARM_JOINTS:
        limits = getattr(first.limits, joint)
        angle, rate = panels[joint], panels[f"{joint} rate"]
        angle.set_label(joint)
        rate.set_label(f"{joint} rate")
        curves(angle, runs, joint, lambda r, j: r.columns[j])
        _desired(angle, first, f"{joint}_des")
        limit_lines(angle, limits.lower, limits.upper, "URDF position limit", "rad")
        curves(rate, runs, joint, lambda r, j: r.columns[f"{j}_rate"])
        _desired(rate, first, f"{joint}_rate_des")
        speed = limits.velocity
        limit_lines(rate, -speed, speed, "URDF velocity limit", "rad/s")
        angle.set_ylabel(f"{joint_label(first, joint)} [rad]")
        rate.set_ylabel(f"{joint_label(first, joint)} rate [rad/s]")
        for ax in (angle, rate):
            tf_line(ax, horizon)
            _held(ax, first, joint)
            ax.grid(alpha=0.3)
    if moving:
        target_panel(panels["target"], first)
    last = ARM_JOINTS[-1]
    bottom = [panels["target"]] if moving else [panels[last], panels[f"{last} rate"]]
    for ax in bottom:
        ax.set_xlabel("t [s]")
    for ax in (panels[last], panels[f"{last} rate"]):
        ax.tick_params(labelbottom=True)  # above a target panel too
    joints = [panels[name] for row in layout[:2] for name in row]
    title = "Desired and actual arm angles and rates" + figure_note(first, 5)
    return finish(fig, joints, title)
