"""Figures of a sweep: metrics against one axis, heat maps over two, distributions.

* One grid axis: each metric against the axis, with the e_max line.
* Two grid axes: heat maps of the fraction meeting e_max at t_f and of the
  worst error after t_f; cells where some case exceeds its e_max hatched.
* Random axes: histogram and CDF of the largest error after t_f with the
  worst cases (:mod:`.sweep_distribution`), and the failure probability
  against the number of cases (:mod:`.sweep_convergence`).
* A ``saltelli`` or ``morris`` design: the Sobol' indices or Morris'
  effects as bars and CSV (:mod:`.sweep_sensitivity`).

Swept axes are labelled with the key's name and unit
(:mod:`~mobile_pointer.views.sweep_labels`). Failed cases have no metrics;
they count as not meeting e_max and their cells read "failed".
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
from matplotlib.axes import Axes
from matplotlib.colorbar import Colorbar
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure
from matplotlib.patches import Patch, Rectangle

from ..sweeps import SweepSpec
from ..sweeps.sensitivity import sweep_sensitivity, write_sensitivity_csv
from ..values import ARM_JOINTS
from .sweep_convergence import convergence_figure
from .sweep_distribution import distribution_figure, e_max_text, numbers
from .sweep_labels import key_label
from .sweep_sensitivity import sensitivity_figure

__all__ = ["OVER_E_MAX", "heat_figure", "one_axis_figure", "save_sweep_figures"]

#: ``gid`` of the outline drawn on a heat-map cell over e_max.
OVER_E_MAX = "over_e_max"


def _axis_values(table: pa.Table, key: str) -> tuple[np.ndarray, str, list[str]]:
    """A grid axis' values as positions, its label, and tick labels if text."""
    name = key if key in table.column_names else f"{key}[0]"
    values = table.column(name).to_pylist()
    label = key_label(name).axis
    if values and isinstance(values[0], str):
        labels = sorted(set(values))
        return np.array([labels.index(v) for v in values], dtype=float), label, labels
    return np.array(values, dtype=float), label, []


def one_axis_figure(spec: SweepSpec, table: pa.Table) -> Figure:
    """Each metric (gains only: K_p, K_v) against the one grid axis."""
    x, label, ticks = _axis_values(table, spec.grid_axes[0].key)
    gains = table.column("gains").to_pylist()
    if spec.gains_only:
        panels = [("kp", "K_p [1/s²]"), ("kv", "K_v [1/s]")]
    else:
        panels = [
            ("max_error_after_tf", "max |e| after t_f [rad]"),
            ("error_at_tf", "|e| at t_f [rad]"),
            ("rms_error_after_tf", "RMS e after t_f [rad]"),
            ("applied_peak_torque", "peak applied torque [N m]"),
        ]
    figure = Figure(figsize=(10, 3.4 * ((len(panels) + 1) // 2)), layout="constrained")
    axes = figure.subplots((len(panels) + 1) // 2, 2, squeeze=False).ravel()
    order = np.argsort(x, kind="stable")
    for ax, (metric, title) in zip(axes, panels, strict=False):
        for name in dict.fromkeys(gains):
            keep = order[np.array(gains)[order] == name]
            for joint, style in zip(ARM_JOINTS, ("-o", "--s"), strict=True):
                y = numbers(table, f"{metric}.{joint}")[keep]
                ax.plot(x[keep], y, style, ms=4, label=f"{name} {joint}")
        if metric.endswith("error_after_tf") or metric == "error_at_tf":
            e_max = np.nanmax(numbers(table, "e_max.pan"))
            ax.axhline(e_max, color="k", lw=1, ls=":", label="e_max")
            ax.set_yscale("log")
        ax.set_title(title)
        ax.set_xlabel(label)
        if ticks:
            ax.set_xticks(range(len(ticks)), ticks)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    return figure


def over_e_max(table: pa.Table) -> np.ndarray:
    """Per case: its max |e| after t_f exceeds its e_max on some joint."""
    ratio = numbers(table, "worst_error_ratio")
    return np.isfinite(ratio) & (ratio > 1.0)


def heat_figure(spec: SweepSpec, table: pa.Table) -> Figure:
    """Heat maps over the first two grid axes (rows: the second axis)."""
    (xs, xlabel, _), (ys, ylabel, _) = (
        _axis_values(table, a.key) for a in spec.grid_axes[:2]
    )
    ux, uy = np.unique(xs), np.unique(ys)
    if spec.gains_only:
        maps = [("kp.pan", "K_p pan [1/s²]"), ("kv.pan", "K_v pan [1/s]")]
    else:
        maps = [
            ("tolerance_met_at_tf", "fraction meeting e_max at t_f"),
            ("max_error_after_tf", "worst max |e| after t_f [rad]"),
        ]
    met = np.array([bool(v) for v in table.column("tolerance_met_at_tf").to_pylist()])
    over = over_e_max(table)
    ran = np.isfinite(numbers(table, "kp.pan"))  # a failed case has no gains
    figure = Figure(figsize=(11, 4.8), layout="constrained")
    for ax, (metric, title) in zip(figure.subplots(1, 2), maps, strict=True):
        values = (
            met.astype(float) if metric.startswith("tol") else numbers(table, metric)
        )
        grid = np.full((uy.size, ux.size), np.nan)
        failed = np.zeros_like(grid, dtype=bool)
        marked = np.zeros_like(grid, dtype=bool)
        for i, y in enumerate(uy):
            for j, x in enumerate(ux):
                cell = (xs == x) & (ys == y)
                v = values[cell]
                failed[i, j] = not np.any(ran[cell])
                marked[i, j] = bool(np.any(over[cell]))
                if metric.startswith("tol"):
                    grid[i, j] = np.mean(v)
                elif np.any(np.isfinite(v)):
                    grid[i, j] = np.nanmax(v) if not spec.gains_only else np.nanmean(v)
        error_map = metric == "max_error_after_tf"
        finite = grid[np.isfinite(grid) & (grid > 0)]
        norm = None
        if error_map and finite.size and finite.min() < finite.max():
            norm = LogNorm(finite.min(), finite.max())
        image = ax.imshow(
            grid, origin="lower", aspect="auto", cmap="viridis", norm=norm
        )
        bar = figure.colorbar(image, ax=ax)
        bar.set_label(title)
        for i in range(uy.size):
            for j in range(ux.size):
                if failed[i, j]:  # grey, whatever the map shows
                    ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, color="0.8"))
                light = failed[i, j] or bool(image.norm(grid[i, j]) > 0.6)
                text = "failed" if failed[i, j] else f"{grid[i, j]:.2g}"
                ink = "k" if light else "w"  # on yellow and grey cells: black
                ax.text(j, i, text, ha="center", va="center", fontsize=7, color=ink)
        if error_map:
            _mark_over(figure, ax, bar, marked, table)
        ax.set_xticks(range(ux.size), [f"{v:g}" for v in ux])
        ax.set_yticks(range(uy.size), [f"{v:g}" for v in uy])
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
    return figure


def _mark_over(
    figure: Figure, ax: Axes, bar: Colorbar, marked: np.ndarray, table: pa.Table
) -> None:
    """Outline and hatch the cells over e_max; e_max on the colour bar; a legend."""
    style: dict[str, Any] = {
        "edgecolor": "tab:red",
        "hatch": "//",
        "fill": False,
        "lw": 1.5,
    }
    for i, j in zip(*np.nonzero(marked), strict=True):
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, gid=OVER_E_MAX, **style))
    limit = e_max_text(table)
    limits = np.concatenate([numbers(table, f"e_max.{j}") for j in ARM_JOINTS])
    e_max = float(np.min(limits[np.isfinite(limits)], initial=np.inf))
    low, high = bar.ax.get_ylim()
    if np.isfinite(e_max) and low <= e_max <= high:
        bar.ax.axhline(e_max, color="tab:red", lw=2)
    note = f"max |e| after t_f > e_max in some case ({limit}; red line on the bar)"
    figure.legend(
        handles=[Patch(label=note, **style)], loc="outside lower right", fontsize=8
    )


def save_sweep_figures(
    spec: SweepSpec, table: pa.Table, folder: str | Path
) -> list[Path]:
    """Write the sweep's figures into ``folder``; returns their paths.

    A ``saltelli`` or ``morris`` sweep also writes ``sweep_sensitivity.csv``
    (its indices), listed with the figures; not if the analysis was refused.
    """
    folder = Path(folder)
    if table.num_rows == 0:
        return []
    figures = []
    grid = spec.grid_axes
    if len(grid) == 1:
        figures.append((one_axis_figure(spec, table), "sweep_axis.png"))
    elif len(grid) >= 2:
        figures.append((heat_figure(spec, table), "sweep_heatmap.png"))
    if spec.random_axes and not spec.gains_only:
        figures.append((distribution_figure(spec, table), "sweep_distribution.png"))
        if spec.design == "random":
            figures.append((convergence_figure(table), "sweep_convergence.png"))
    written = []
    result = sweep_sensitivity(spec, table)
    if result is not None and "indices" in result:
        figures.append((sensitivity_figure(result), "sweep_sensitivity.png"))
        written.append(write_sensitivity_csv(result, folder / "sweep_sensitivity.csv"))
    for figure, name in figures:
        figure.savefig(folder / name, dpi=110)
        written.append(folder / name)
    return written
