"""``perception.png`` (camera on): the target in the image, and its estimate.

Top: the true target's distance from the image centre [px] (through the
true camera pose) for each gain set, the image's half-width and half-height
as lines (past them the target leaves the image along u or v), the times the
estimator had lost the target shaded. Below: the estimate against the truth,
position and velocity components, for the first gain set.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..simulation import Run
from .plot_style import curves, figure, finish, label, level_note, style, tf_line

__all__ = ["PIXEL_FLOOR", "draw_perception"]

#: Smallest pixel error drawn [px]: the log axis cannot show 0.
PIXEL_FLOOR = 1e-3

_AXES = (("x", "tab:purple"), ("y", "tab:brown"), ("z", "tab:olive"))


def _shade(ax: Any, t: np.ndarray, flags: np.ndarray, color: str, text: str) -> None:
    """Shade the rows where ``flags`` is set (each row until the next)."""
    edges = np.diff(np.concatenate([[0], flags.astype(int), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    step = float(t[1] - t[0]) if t.size > 1 else 0.0
    for k, (a, b) in enumerate(zip(starts, ends, strict=True)):
        end = float(t[b]) if b < t.size else float(t[-1]) + step
        ax.axvspan(
            float(t[a]), end, color=color, alpha=0.15, label=text if k == 0 else None
        )


def _pixel_panel(ax: Any, runs: Mapping[str, Run]) -> None:
    first = next(iter(runs.values()))
    assert first.perception is not None
    width, height = first.perception.camera.image_size
    curves(
        ax,
        runs,
        "pixel_error",
        lambda r, c: np.maximum(np.nan_to_num(r.columns[c], nan=np.inf), PIXEL_FLOOR),
    )
    for value, text, below in (
        (width / 2, "half-width", False),
        (height / 2, "half-height", True),
    ):
        ax.axhline(value, color="k", lw=1, ls=(0, (5, 3)))
        level_note(ax, value, f"image {text} {value:g} px", below=below)
    for name, run in runs.items():
        lost = run.columns["target_lost"] == 1.0
        if lost.any():
            _shade(ax, run.columns["t"], lost, style(name)[0], f"{label(name)}: lost")
    ax.set_yscale("log")
    ax.set_ylabel("target from image centre [px]")
    ax.set_title("the true target's image, through the true camera pose", fontsize=9)


def _estimate_panel(ax: Any, run: Run, velocity: bool) -> None:
    c, t = run.columns, run.columns["t"]
    prefix = "v" if velocity else ""
    if velocity and run.scenario is not None:
        target = run.scenario.target_trajectory()
        truth = np.array([target.at(float(s))[3:6] for s in t]).reshape(-1, 3)
    elif velocity:  # a run built by hand: the positions' difference
        truth = np.gradient(
            np.column_stack([c[f"target_{a}"] for a, _ in _AXES]), t, axis=0
        )
    for k, (axis, color) in enumerate(_AXES):
        exact = truth[:, k] if velocity else c[f"target_{axis}"]
        ax.plot(t, exact, color=color, lw=1.5, label=f"true {axis}")
        ax.plot(
            t,
            c[f"target_est_{prefix}{axis}"],
            color=color,
            lw=1.0,
            ls="--",
            label=f"estimated {axis}",
        )
    unit = "m/s" if velocity else "m"
    ax.set_ylabel(f"target {'velocity' if velocity else 'position'} [{unit}]")


def draw_perception(runs: Mapping[str, Run], horizon: float) -> Any:
    """The pixel error and the estimate against the truth.

    Args:
        runs: Runs by gain-set name, each with the camera on.
        horizon: t_f [s].

    Returns:
        The figure; its axes are labelled ``"pixel error"``,
        ``"position"`` and ``"velocity"``.
    """
    first = next(iter(runs.values()))
    fig = figure((7.5, 9.8))
    axes = list(fig.subplots(3, 1, sharex=True))
    for ax, name in zip(axes, ("pixel error", "position", "velocity"), strict=True):
        ax.set_label(name)
    _pixel_panel(axes[0], runs)
    _estimate_panel(axes[1], first, velocity=False)
    _estimate_panel(axes[2], first, velocity=True)
    axes[1].set_title(
        f"estimate (dashed) against the truth, {label(first.name)} gains",
        fontsize=9,
    )
    for ax in axes:
        tf_line(ax, horizon)
        ax.grid(alpha=0.3, which="both")
    axes[-1].set_xlabel("t [s]")
    return finish(fig, axes, "Perception: the target in the image, its estimate")
