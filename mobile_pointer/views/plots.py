"""Figures of a simulation (the paper's Figs. 4-6, plus the errors).

Figures are drawn on ``matplotlib.figure.Figure`` objects directly, never
through pyplot: no window, no display needed, and a user's interactive
backend is left alone.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..robot import ARM_JOINTS
from ..simulation import Run

__all__ = ["FIGURES", "save_figures"]

#: File names written by :func:`save_figures`.
FIGURES = ("path.png", "states.png", "torques.png", "errors.png")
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
_JOINT_LABELS = {"pan": "pan θ2", "tilt": "tilt θ3"}


def _figure(rows: int = 1, **kwargs: Any) -> tuple[Any, Any]:
    from matplotlib.figure import Figure

    figure = Figure(figsize=kwargs.pop("figsize"))
    return figure, figure.subplots(rows, 1, **kwargs)


def _path(run: Run, target: tuple[float, ...], out: Path) -> None:
    c = run.columns
    fig, ax = _figure(figsize=(6.0, 5.0))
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
    direction = np.array(target[:2]) - [c["x"][0], c["y"][0]]
    span = max(np.ptp(c["x"]), np.ptp(c["y"]), 1.0)
    arrow = 0.35 * span * direction / np.linalg.norm(direction)
    ax.annotate(
        "",
        xy=(c["x"][0] + arrow[0], c["y"][0] + arrow[1]),
        xytext=(c["x"][0], c["y"][0]),
        arrowprops={"arrowstyle": "->", "color": "tab:orange", "lw": 2},
    )
    ax.plot(
        [],
        [],
        color="tab:orange",
        lw=2,
        label=f"towards the target ({target[0]:g}, {target[1]:g}, {target[2]:g}) m",
    )
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Platform path (cf. Fig. 4)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def _per_joint(
    runs: Mapping[str, Run],
    out: Path,
    title: str,
    ylabel: str,
    series: Callable[[Run, str], np.ndarray],
    horizon: float,
    band: Mapping[str, float] | None = None,
    log: bool = False,
    desired: bool = False,
    extra: Callable[[Any, Run, str, str], None] | None = None,
) -> None:
    fig, axes = _figure(2, figsize=(7.5, 6.0), sharex=True)
    for ax, joint in zip(axes, ARM_JOINTS, strict=True):
        label = _JOINT_LABELS[joint]
        for name, run in runs.items():
            color, style = _STYLE[name]
            ax.plot(
                run.columns["t"],
                series(run, joint),
                color=color,
                ls=style,
                lw=1.5,
                label=_LABEL[name],
            )
            if extra is not None:
                extra(ax, run, joint, color)
        if desired:
            first = next(iter(runs.values()))
            ax.plot(
                first.columns["t"],
                first.columns[f"{joint}_des"],
                color="k",
                lw=0.9,
                alpha=0.7,
                label="desired",
            )
        if band is not None:
            ax.axhline(
                band[joint],
                color="tab:purple",
                lw=1,
                label=f"admissible {band[joint]:g} rad",
            )
            ax.axhspan(
                1e-16 if log else 0.0, band[joint], color="tab:purple", alpha=0.07
            )
        ax.axvline(horizon, color="0.4", lw=0.8, ls="-.", label=f"t_f = {horizon:g} s")
        if log:
            ax.set_yscale("log")
        ax.set_ylabel(f"{label} {ylabel}")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_title(title)
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def _applied_torque(ax: Any, run: Run, joint: str, color: str) -> None:
    """With saturating actuators: the applied torque and the limits."""
    if not run.torque_limited:
        return
    c = run.columns
    ax.plot(
        c["t"],
        c[f"tau_{joint}_applied"],
        color=color,
        lw=0.8,
        alpha=0.6,
        label=f"{_LABEL[run.name]}: applied",
    )
    effort = run.limits[joint].effort
    if any(line.get_label().startswith("limit") for line in ax.lines):
        return  # drawn for an earlier run
    for sign in (1.0, -1.0):
        ax.axhline(sign * effort, color="0.3", lw=0.8, ls=":")
    ax.plot([], [], color="0.3", lw=0.8, ls=":", label=f"limit ±{effort:g} N m")


def _noise_floor(ax: Any, run: Run, joint: str, color: str) -> None:
    """With imperfect sensors: std of measured minus true angle."""
    c = run.columns
    floor = float(np.std(c[f"{joint}_measured"] - c[joint]))
    if floor > 0.0:
        ax.axhline(
            floor,
            color=color,
            lw=1.0,
            ls=(0, (1, 2)),
            label=f"{_LABEL[run.name]}: sensor noise floor {floor:.2g} rad",
        )


def save_figures(
    runs: Mapping[str, Run],
    target: tuple[float, ...],
    out_dir: Path,
) -> list[Path]:
    """Write the four figures into ``out_dir``.

    Args:
        runs: Runs by gain-set name (the same platform path).
        target: Target position [m].
        out_dir: Existing directory.

    Returns:
        The paths written, in ``FIGURES`` order.
    """
    first = next(iter(runs.values()))
    horizon = first.horizon
    paths = [out_dir / name for name in FIGURES]
    _path(first, target, paths[0])
    _per_joint(
        runs,
        paths[1],
        "Desired and actual arm angles (cf. Fig. 5)",
        "[rad]",
        lambda r, j: r.columns[j],
        horizon,
        desired=True,
    )
    _per_joint(
        runs,
        paths[2],
        "Arm torques (cf. Fig. 6)",
        "torque [N m]",
        lambda r, j: r.columns[f"tau_{j}"],
        horizon,
        extra=_applied_torque,
    )
    _per_joint(
        runs,
        paths[3],
        "Tracking error",
        "|error| [rad]",
        lambda r, j: np.maximum(np.abs(r.columns[f"{j}_error"]), 1e-16),
        horizon,
        band=first.e_max._asdict(),
        log=True,
        extra=_noise_floor,
    )
    return paths
