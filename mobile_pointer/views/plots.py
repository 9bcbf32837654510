"""Figures of a simulation (the paper's Figs. 4-6, plus the errors).

Figures are drawn on ``matplotlib.figure.Figure`` objects directly, never
through pyplot: no window, no display, a user's backend left alone.
:func:`draw_figures` returns them (for inspection), :func:`save_figures`
writes them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..simulation import Run
from ..values import ARM_JOINTS
from .path_plot import draw_path, target_moves, target_panel

__all__ = ["EARLY", "FIGURES", "draw_figures", "save_figures"]

#: File names written by :func:`save_figures`.
FIGURES = ("path.png", "states.png", "torques.png", "errors.png")
#: Length of the start-up window shown magnified in ``torques.png`` [s]: the
#: Riccati gains' torque peak (Fig. 6) lies in it.
EARLY = 0.3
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
Series = Callable[[Run, str], np.ndarray]


def _figure(rows: int, columns: int = 1, **kwargs: Any) -> tuple[Any, Any]:
    from matplotlib.figure import Figure

    figure = Figure(figsize=kwargs.pop("figsize"))
    return figure, figure.subplots(rows, columns, squeeze=False, **kwargs)


def _curves(
    ax: Any,
    runs: Mapping[str, Run],
    joint: str,
    series: Series,
    until: float | None = None,
) -> None:
    """One curve per run (samples with t <= ``until`` if given)."""
    for name, run in runs.items():
        t = run.columns["t"]
        kept = slice(None) if until is None else t <= until
        color, style = _STYLE[name]
        ax.plot(
            t[kept],
            series(run, joint)[kept],
            color=color,
            ls=style,
            lw=1.5,
            label=_LABEL[name],
        )


def _finish(fig: Any, axes: Any, title: str) -> Any:
    axes[0, 0].set_title(title)
    axes[0, 0].legend(fontsize=8, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    return fig


def _per_joint(
    runs: Mapping[str, Run],
    title: str,
    unit: str,
    series: Series,
    horizon: float,
    band: Mapping[str, float] | None = None,
    desired: bool = False,
    noise_floor: bool = False,
    target: Run | None = None,
) -> Any:
    rows = 2 if target is None else 3
    fig, axes = _figure(rows, figsize=(7.5, 3.0 * rows), sharex=True)
    if target is not None:
        target_panel(axes[2, 0], target)
    for ax, joint in zip(axes[:2, 0], ARM_JOINTS, strict=True):
        ax.set_label(joint)
        _curves(ax, runs, joint, series)
        if noise_floor:
            _noise_floors(ax, runs, joint)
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
            ax.axhspan(1e-16, band[joint], color="tab:purple", alpha=0.07)
            floors = [getattr(r.integration_tolerance, joint) for r in runs.values()]
            if floors:  # below it the error is the integrator's, not control's
                floor = max(floors)
                ax.axhspan(1e-16, floor, color="0.5", alpha=0.15)
                ax.axhline(
                    floor,
                    color="0.4",
                    lw=0.8,
                    ls=":",
                    label=f"integration tolerance ({floor:.1g} rad)",
                )
            ax.set_yscale("log")
        ax.axvline(horizon, color="0.4", lw=0.8, ls="-.", label=f"t_f = {horizon:g} s")
        ax.set_ylabel(f"{_JOINT_LABELS[joint]} {unit}")
        ax.grid(alpha=0.3, which="both")
    return _finish(fig, axes, title)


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
            color=_STYLE[name][0],
            lw=0.8,
            alpha=0.6,
            label=f"{_LABEL[name]}: applied",
        )


def _noise_floors(ax: Any, runs: Mapping[str, Run], joint: str) -> None:
    """With imperfect sensors: the std of measured minus true angle."""
    for name, run in runs.items():
        c = run.columns
        floor = float(np.std(c[f"{joint}_measured"] - c[joint]))
        if floor > 0.0:
            ax.axhline(
                floor,
                color=_STYLE[name][0],
                lw=1.0,
                ls=(0, (1, 2)),
                label=f"{_LABEL[name]}: sensor noise floor {floor:.2g} rad",
            )


def _torque(run: Run, joint: str) -> np.ndarray:
    return run.columns[f"tau_{joint}"]


def _torques(runs: Mapping[str, Run], horizon: float) -> Any:
    """Torques with the URDF effort limits; beside them the start-up, magnified.

    The right-hand panels show the first ``EARLY`` seconds only.
    """
    limits = next(iter(runs.values())).limits
    fig, axes = _figure(2, 2, figsize=(10.5, 6.0), width_ratios=(2.0, 1.0))
    for (whole, early), joint in zip(axes, ARM_JOINTS, strict=True):
        whole.set_label(joint)
        early.set_label(f"{joint}, first {EARLY:g} s")
        _curves(whole, runs, joint, _torque)
        _curves(early, runs, joint, _torque, until=EARLY)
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
                    label=f"URDF effort limit ±{effort:g} N m" if sign > 0 else None,
                )
        early.set_ylim(low - pad, high + pad)  # the limits show if they are near
        early.set_xlim(0.0, EARLY)
        whole.axvline(
            horizon, color="0.4", lw=0.8, ls="-.", label=f"t_f = {horizon:g} s"
        )
        whole.set_ylabel(f"{_JOINT_LABELS[joint]} torque [N m]")
        early.set_ylabel("torque [N m]")
        early.set_title(f"first {EARLY:g} s", fontsize=9)
        for ax in (whole, early):
            ax.set_xlabel("t [s]")
            ax.grid(alpha=0.3)
    return _finish(fig, axes, "Arm torques (cf. Fig. 6)")


def draw_figures(runs: Mapping[str, Run], target: tuple[float, ...]) -> dict[str, Any]:
    """The four figures, by file name (``FIGURES``).

    Args:
        runs: Runs by gain-set name (the same platform path).
        target: Target position [m] (the runs' own target, if they carry
            one, wins).

    Returns:
        ``matplotlib.figure.Figure`` objects; each axes is labelled with its
        joint (``Axes.get_label()``: ``"pan"``, ``"tilt"``, and for the
        torques' start-up panels ``"pan, first 0.3 s"``); a moving target
        adds the ``"target"`` panel to ``states.png``.
    """
    first = next(iter(runs.values()))
    horizon = first.horizon
    return {
        "path.png": draw_path(first, target),
        "states.png": _per_joint(
            runs,
            "Desired and actual arm angles (cf. Fig. 5)",
            "[rad]",
            lambda r, j: r.columns[j],
            horizon,
            desired=True,
            target=first if target_moves(first) else None,
        ),
        "torques.png": _torques(runs, horizon),
        "errors.png": _per_joint(
            runs,
            "Tracking error",
            "|error| [rad]",
            lambda r, j: np.maximum(np.abs(r.columns[f"{j}_error"]), 1e-16),
            horizon,
            band=first.e_max._asdict(),
            noise_floor=True,
        ),
    }


def save_figures(
    runs: Mapping[str, Run],
    target: tuple[float, ...],
    out_dir: Path,
) -> list[Path]:
    """Write the four figures of :func:`draw_figures` into ``out_dir``.

    Args:
        runs: Runs by gain-set name (the same platform path).
        target: Target position [m].
        out_dir: Existing directory.

    Returns:
        The paths written, in ``FIGURES`` order.
    """
    figures = draw_figures(runs, target)
    paths = [out_dir / name for name in FIGURES]
    for name, path in zip(FIGURES, paths, strict=True):
        figures[name].savefig(path, dpi=110)
    return paths
