"""``path.png``: the platform's path (cf. Fig. 4) and, when it moves, the target's.

Also the target panel of ``states.png``: the target's x, y, z against time.
Both read the run's CSV columns (``target_x``, ``target_y``, ``target_z``).
On a rolling base (``[platform.attitude]``: the ``roll``, ``pitch`` and
``heave`` columns) ``path.png`` gains a panel below the path, labelled
``"attitude"``: roll and pitch [deg] and, on its right axis (labelled
``"heave"``), heave [m] against time, one legend for the three.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..simulation import Run
from .plot_style import figure_note

__all__ = ["SMALL", "attitude_panel", "draw_path", "target_moves", "target_panel"]

#: A platform path smaller than this share of the axes gets a magnified inset.
SMALL = 0.08
_AXES = (("x", "tab:blue", "-"), ("y", "tab:orange", "--"), ("z", "tab:green", ":"))


def _target(run: Run, fallback: tuple[float, ...]) -> np.ndarray:
    """The target's samples, shape (N, 3) [m]: the run's columns, or ``fallback``."""
    c = run.columns
    if "target_x" not in c:
        return np.array([fallback], dtype=float)
    return np.column_stack([c["target_x"], c["target_y"], c["target_z"]])


def target_moves(run: Run) -> bool:
    """Whether the run's target moves (its CSV columns are not constant)."""
    return "target_x" in run.columns and bool(np.ptp(_target(run, ()), axis=0).max())


def draw_path(run: Run, target: tuple[float, ...]) -> Any:
    """The platform's path and heading, and the direction to the target.

    When the target moves: its path too, start and end marked, and the
    arrow shows the direction at t = 0.
    """
    from matplotlib.figure import Figure

    c = run.columns
    rolling = "roll" in c
    if rolling:  # the path above, the base's attitude below
        fig = Figure(figsize=(6.0, 7.0))
        ax, below = fig.subplots(2, 1, height_ratios=(5.0, 2.0))
    else:
        fig = Figure(figsize=(6.0, 5.0))
        ax = fig.subplots()
    ax.plot(c["x"], c["y"], color="0.2", lw=1.8, label="platform reference point")
    ax.plot(c["x"][0], c["y"][0], "o", color="tab:green", label="start")
    ax.plot(c["x"][-1], c["y"][-1], "s", color="tab:red", label="end")
    step = max(1, len(c["t"]) // 12)
    ax.quiver(
        c["x"][::step],
        c["y"][::step],
        np.cos(c["heading"][::step]),
        np.sin(c["heading"][::step]),
        color="0.5",
        width=0.004,
        scale=25,
        label="heading",
    )
    points = _target(run, target)
    moving = target_moves(run)
    if moving:  # (``target`` is where a fixed target stands)
        target = tuple(float(v) for v in points[0])
        ax.plot(points[:, 0], points[:, 1], color="m", lw=1.4, label="target path")
        ax.plot(*points[0, :2], "o", mfc="none", mec="m", ms=8, label="target start")
        ax.plot(*points[-1, :2], "s", mfc="none", mec="m", ms=8, label="target end")
    start = np.array([c["x"][0], c["y"][0]])
    direction = np.array(target[:2]) - start
    if np.linalg.norm(direction) > 0.0:  # (a target straight above: no arrow)
        span = max(np.ptp(c["x"]), np.ptp(c["y"]), 1.0)
        tip = start + 0.35 * span * direction / np.linalg.norm(direction)
        # A plotted shaft (part of the data limits, so the axes always hold
        # it), with an arrowhead on top that is never clipped away.
        where = ", ".join(f"{v:g}" for v in target)
        ax.plot(
            [start[0], tip[0]],
            [start[1], tip[1]],
            color="tab:orange",
            lw=2,
            label=f"towards the target{' at t = 0' if moving else ''} ({where}) m",
        )
        ax.annotate(
            "",
            xy=tuple(tip),
            xytext=tuple(start),
            arrowprops={"arrowstyle": "->", "color": "tab:orange", "lw": 2},
            annotation_clip=False,
        )
    _magnify(fig, ax, c)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    title = "Platform path" + (" and target path" if moving else "")
    ax.set_title(title + figure_note(run, 4))
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    if rolling:
        attitude_panel(below, run)
    fig.tight_layout()
    return fig


def attitude_panel(ax: Any, run: Run) -> None:
    """The base's roll and pitch [deg] and heave [m, right axis] against t."""
    c = run.columns
    ax.set_label("attitude")
    ax.plot(c["t"], np.degrees(c["roll"]), color="tab:blue", lw=1.5, label="roll")
    ax.plot(
        c["t"], np.degrees(c["pitch"]), color="tab:red", ls="--", lw=1.5, label="pitch"
    )
    ax.set_xlabel("t [s]")
    ax.set_ylabel("roll, pitch [deg]")
    ax.grid(alpha=0.3)
    right = ax.twinx()
    right.set_label("heave")
    right.plot(c["t"], c["heave"], color="tab:green", ls=":", lw=1.8, label="heave")
    right.set_ylabel("heave [m]")
    ax.set_title("Base attitude", fontsize=9, loc="left")
    handles = [*ax.get_lines(), *right.get_lines()]
    ax.legend(  # above the axes, clear of the curves (they fill the panel)
        handles,
        [h.get_label() for h in handles],
        fontsize=8,
        ncols=3,
        loc="lower right",
        bbox_to_anchor=(1.0, 1.0),
        frameon=False,
        borderaxespad=0.1,
    )


def _magnify(fig: Any, ax: Any, c: dict[str, np.ndarray]) -> None:
    """An inset with the platform's path when it is small in the main axes.

    A far target (the drone, 100 m away) sets the axes' scale; a path under
    ``SMALL`` of it would be a dot, so it is drawn again, magnified.
    """
    fig.canvas.draw()  # the axes' final limits (equal aspect applied)
    (x_low, x_high), (y_low, y_high) = ax.get_xlim(), ax.get_ylim()
    extent = max(np.ptp(c["x"]), np.ptp(c["y"]))
    if extent >= SMALL * max(x_high - x_low, y_high - y_low):
        return
    inset = ax.inset_axes((0.58, 0.04, 0.4, 0.4))
    inset.set_label("platform path, magnified")
    inset.plot(c["x"], c["y"], color="0.2", lw=1.8)
    inset.plot(c["x"][0], c["y"][0], "o", color="tab:green")
    inset.plot(c["x"][-1], c["y"][-1], "s", color="tab:red")
    pad = 0.15 * max(extent, 0.1)
    inset.set_xlim(c["x"].min() - pad, c["x"].max() + pad)
    inset.set_ylim(c["y"].min() - pad, c["y"].max() + pad)
    inset.set_aspect("equal", adjustable="datalim")
    inset.set_title("platform path, magnified: x, y [m]", fontsize=7)
    inset.tick_params(labelsize=6)
    inset.grid(alpha=0.3)
    ax.indicate_inset_zoom(inset, edgecolor="0.4")


def target_panel(ax: Any, run: Run) -> None:
    """The target's x, y and z against t (one run: the target is the same)."""
    ax.set_label("target")
    c = run.columns
    for axis, color, style in _AXES:
        ax.plot(c["t"], c[f"target_{axis}"], color=color, ls=style, lw=1.5, label=axis)
    ax.set_ylabel("target position [m]")
    ax.legend(fontsize=8, loc="best", ncols=3)
    ax.grid(alpha=0.3)
