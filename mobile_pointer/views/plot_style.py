"""What the run figures share: a style per gain set, labels, the layout.

Every figure is a ``matplotlib.figure.Figure`` in constrained layout with one
legend for the whole figure, below the axes (never over a curve or a limit
line). A run whose controller ticks (``Run.controller_rate`` > 0) holds its
torque between ticks, so its torques are drawn as steps.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..robot import PaperRobot
from ..simulation import Run

__all__ = [
    "JOINT_LABELS",
    "Series",
    "curves",
    "figure",
    "figure_note",
    "finish",
    "joint_label",
    "level_note",
    "limit_lines",
    "on_paper_robot",
    "tf_line",
]

_STYLE = {
    "optimal": ("tab:blue", "-"),
    "riccati": ("tab:red", "--"),
    "riccati_finite": ("tab:green", ":"),
}
_LABEL = {
    "optimal": "optimal (critically damped)",
    "riccati": "Riccati, infinite t_f",
    "riccati_finite": "Riccati, finite t_f",
}
#: The paper's names of the arm joints (its θ2 and θ3), on its robot only.
JOINT_LABELS = {"pan": "pan θ2", "tilt": "tilt θ3"}
Series = Callable[[Run, str], np.ndarray]


def on_paper_robot(run: Run) -> bool:
    """Whether ``run`` ran on the paper's robot (its symbols and figures apply).

    A run built by hand (no ``robot``) is judged by its ``robot_name``.
    """
    if run.robot is None:
        return run.robot_name == "paper"
    return isinstance(run.robot, PaperRobot)


def joint_label(run: Run, joint: str) -> str:
    """An arm joint in the robot's own words.

    Args:
        run: A run (its robot names the joints).
        joint: ``"pan"`` or ``"tilt"``.

    Returns:
        ``"pan θ2"`` on the paper's robot; ``"pan (head_1_joint)"``, the
        URDF's joint, on any other; ``"pan"`` if the run names no robot.
    """
    if on_paper_robot(run):
        return JOINT_LABELS[joint]
    if run.robot is None:
        return joint
    return f"{joint} ({getattr(run.robot.arm_joints, joint)})"


def figure_note(run: Run, number: int) -> str:
    """A title's tail: ``" (cf. Fig. 5)"`` on the paper's robot, else ``" (tiago)"``.

    Args:
        run: A run.
        number: The paper's figure that the view redraws.
    """
    if on_paper_robot(run):
        return f" (cf. Fig. {number})"
    return f" ({run.robot_name})"


def style(name: str) -> tuple[str, str]:
    """Colour and line style of a gain set."""
    return _STYLE[name]


def label(name: str) -> str:
    """Legend text of a gain set."""
    return _LABEL[name]


def figure(size: tuple[float, float]) -> Any:
    """An empty figure in constrained layout (room kept for the legend)."""
    from matplotlib.figure import Figure

    return Figure(figsize=size, layout="constrained")


def curves(
    ax: Any,
    runs: Mapping[str, Run],
    joint: str,
    series: Series,
    until: float | None = None,
    steps: bool = False,
) -> None:
    """One curve per run (samples with t <= ``until`` if given).

    ``steps``: a zero-order-held signal of a ticking controller is drawn as
    steps (each sample held until the next), a continuous one as lines.
    """
    for name, run in runs.items():
        t = run.columns["t"]
        kept = slice(None) if until is None else t <= until
        color, line_style = _STYLE[name]
        ax.plot(
            t[kept],
            series(run, joint)[kept],
            color=color,
            ls=line_style,
            lw=1.5,
            label=_LABEL[name],
            drawstyle="steps-post" if steps and run.controller_rate > 0 else "default",
        )


def tf_line(ax: Any, horizon: float) -> None:
    """The vertical line at t_f."""
    ax.axvline(horizon, color="0.4", lw=0.8, ls="-.", label=f"t_f = {horizon:g} s")


def level_note(
    ax: Any, value: float, text: str, color: str = "0.25", below: bool = False
) -> None:
    """A small label at the right end of a horizontal line at ``value``."""
    ax.annotate(
        text,
        xy=(0.995, value),
        xycoords=("axes fraction", "data"),
        ha="right",
        va="top" if below else "bottom",
        fontsize=7,
        color=color,
    )


def limit_lines(ax: Any, low: float, high: float, what: str, unit: str) -> None:
    """A joint limit pair: lines in view, a note at the edge when off scale.

    Limits within one data span of the curves are drawn (the axes grow to
    hold them); farther ones would flatten the curves, so they are named
    above the axes instead. Infinite limits (a continuous joint) are
    neither.

    Args:
        ax: Axes whose curves are drawn already.
        low: Lower limit (may be -inf).
        high: Upper limit (may be inf).
        what: The limit's name, e.g. ``"URDF position limit"``.
        unit: Its unit, e.g. ``"rad"``.
    """
    y_low, y_high = ax.dataLim.intervaly
    span = max(y_high - y_low, 1e-6)
    off_scale: list[str] = []
    for value, edge in ((high, "top"), (low, "bottom")):
        if not np.isfinite(value):
            continue
        if y_low - span <= value <= y_high + span:
            ax.axhline(value, color="k", lw=1, ls=(0, (5, 3)), label=f"{what}s")
            level_note(ax, value, f"{value:.4g} {unit}", below=edge == "bottom")
        else:
            off_scale.append(f"{value:.4g}")
    if off_scale:  # named above the axes, clear of the curves
        ax.set_title(
            f"{what}s {', '.join(off_scale)} {unit}: off scale",
            loc="right",
            fontsize=7,
            color="0.25",
        )


def finish(fig: Any, axes: list[Any], title: str) -> Any:
    """The title, t axis labels on the bottom row, one legend below it all.

    The legend gathers every labelled artist of every axes once (by label),
    outside the axes.
    """
    fig.suptitle(title)
    handles: dict[str, Any] = {}
    for ax in axes:
        for handle, text in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(text, handle)
    if handles:
        fig.legend(
            list(handles.values()),
            list(handles),
            loc="outside lower center",
            ncols=min(3, len(handles)),
            fontsize=8,
            frameon=False,
        )
    return fig
