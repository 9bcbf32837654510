"""Figures of a sweep: metrics against one axis, heat maps over two, distributions.

* One grid axis: each metric against the axis, with the e_max line (gains
  only: K_p and K_v against it).
* Two grid axes: heat maps of the fraction of cases meeting e_max at t_f and
  of the worst error after t_f (gains only: of K_p and K_v on pan).
* Random axes: histogram and empirical CDF of the largest error after t_f,
  e_max marked, the worst cases listed.

Failed cases have no metrics; they count as not meeting e_max and are
crossed out in the heat maps.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
from matplotlib.figure import Figure

from ..sweeps import SweepSpec
from ..sweeps.summary import worst_cases
from ..values import ARM_JOINTS

__all__ = ["save_sweep_figures"]


def _numbers(table: pa.Table, name: str) -> np.ndarray:
    values = table.column(name).to_pylist()
    return np.array([np.nan if v is None else float(v) for v in values])


def _axis_values(table: pa.Table, key: str) -> tuple[np.ndarray, str, list[str]]:
    """A grid axis' values as positions, its label, and tick labels if text."""
    name = key if key in table.column_names else f"{key}[0]"
    values = table.column(name).to_pylist()
    if values and isinstance(values[0], str):
        labels = sorted(set(values))
        return np.array([labels.index(v) for v in values], dtype=float), name, labels
    return np.array(values, dtype=float), name, []


def _one_axis(spec: SweepSpec, table: pa.Table, path: Path) -> Path:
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
    figure = Figure(figsize=(10, 3.2 * ((len(panels) + 1) // 2)), layout="constrained")
    axes = figure.subplots((len(panels) + 1) // 2, 2, squeeze=False).ravel()
    order = np.argsort(x, kind="stable")
    for ax, (metric, title) in zip(axes, panels, strict=False):
        for name in dict.fromkeys(gains):
            keep = order[np.array(gains)[order] == name]
            for joint, style in zip(ARM_JOINTS, ("-o", "--s"), strict=True):
                y = _numbers(table, f"{metric}.{joint}")[keep]
                ax.plot(x[keep], y, style, ms=4, label=f"{name} {joint}")
        if metric.endswith("error_after_tf") or metric == "error_at_tf":
            e_max = np.nanmax(_numbers(table, "e_max.pan"))
            ax.axhline(e_max, color="k", lw=1, ls=":", label="e_max")
            ax.set_yscale("log")
        ax.set_title(title)
        ax.set_xlabel(label)
        if ticks:
            ax.set_xticks(range(len(ticks)), ticks)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    figure.savefig(path, dpi=110)
    return path


def _heat(spec: SweepSpec, table: pa.Table, path: Path) -> Path:
    (xs, xlabel, _), (ys, ylabel, _) = (
        _axis_values(table, a.key) for a in spec.grid_axes[:2]
    )
    ux, uy = np.unique(xs), np.unique(ys)
    if spec.gains_only:
        maps = [
            ("kp.pan", "K_p pan [1/s²]"),
            ("kv.pan", "K_v pan [1/s]"),
        ]
    else:
        maps = [
            ("tolerance_met_at_tf", "fraction meeting e_max at t_f"),
            ("max_error_after_tf", "worst max |e| after t_f [rad]"),
        ]
    met = np.array([bool(v) for v in table.column("tolerance_met_at_tf").to_pylist()])
    figure = Figure(figsize=(11, 4.2), layout="constrained")
    for ax, (metric, title) in zip(figure.subplots(1, 2), maps, strict=True):
        grid = np.full((uy.size, ux.size), np.nan)
        failed = np.zeros_like(grid, dtype=bool)
        values = (
            met.astype(float)
            if metric == "tolerance_met_at_tf"
            else _numbers(table, metric)
        )
        for i, y in enumerate(uy):
            for j, x in enumerate(ux):
                cell = (xs == x) & (ys == y)
                v = values[cell]
                failed[i, j] = bool(np.all(np.isnan(_numbers(table, "kp.pan")[cell])))
                if metric == "tolerance_met_at_tf":
                    grid[i, j] = np.mean(v)
                elif np.any(np.isfinite(v)):
                    grid[i, j] = np.nanmax(v) if not spec.gains_only else np.nanmean(v)
        shown = np.log10(grid) if metric == "max_error_after_tf" else grid
        image = ax.imshow(shown, origin="lower", aspect="auto", cmap="viridis")
        bar = figure.colorbar(image, ax=ax)
        bar.set_label(f"log10 {title}" if metric == "max_error_after_tf" else title)
        for i in range(uy.size):
            for j in range(ux.size):
                text = "failed" if failed[i, j] else f"{grid[i, j]:.2g}"
                light = bool(image.norm(shown[i, j]) > 0.6)  # yellow cells
                ink = "k" if light else "w"
                ax.text(j, i, text, ha="center", va="center", fontsize=7, color=ink)
        ax.set_xticks(range(ux.size), [f"{v:g}" for v in ux])
        ax.set_yticks(range(uy.size), [f"{v:g}" for v in uy])
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
    figure.savefig(path, dpi=110)
    return path


def _distribution(spec: SweepSpec, table: pa.Table, path: Path) -> Path:
    errors = _numbers(table, "max_error_after_tf")
    e_max = float(np.nanmax(_numbers(table, "e_max.pan")))
    ok = errors[np.isfinite(errors)]
    failed = errors.size - ok.size
    figure = Figure(figsize=(12, 4.2), layout="constrained")
    hist, cdf, text = figure.subplots(1, 3, width_ratios=[1, 1, 0.8])
    if ok.size:
        bins = np.logspace(np.log10(ok.min()), np.log10(ok.max()) + 1e-9, 40)
        hist.hist(ok, bins=bins, color="tab:blue")
        hist.set_xscale("log")
        sorted_errors = np.sort(ok)
        cdf.step(sorted_errors, np.arange(1, ok.size + 1) / errors.size, where="post")
        cdf.set_xscale("log")
    for ax in (hist, cdf):
        ax.axvline(e_max, color="k", ls=":", label=f"e_max = {e_max:g} rad")
        ax.set_xlabel("max |e| after t_f, worse joint [rad]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    hist.set_ylabel("cases")
    cdf.set_ylabel(f"fraction of {errors.size} cases (failed: {failed})")
    hist.set_title("histogram")
    cdf.set_title("empirical CDF")
    inputs = [
        c for c in table.column_names if any(c.startswith(a.key) for a in spec.axes)
    ]
    lines = ["worst cases:"]
    for row in worst_cases(table.to_pylist(), inputs, 5):
        what = (
            row["error"][:40]
            if row["error"]
            else f"{row['max_error_after_tf']:.3g} rad"
        )
        lines.append(f"case {row['case']}: {what}")
        lines += [
            f"   {k} = {row[k]:.3g}"
            if isinstance(row[k], float)
            else f"   {k} = {row[k]}"
            for k in inputs
        ]
    text.axis("off")
    text.text(0, 1, "\n".join(lines), va="top", family="monospace", fontsize=7)
    figure.savefig(path, dpi=110)
    return path


def save_sweep_figures(
    spec: SweepSpec, table: pa.Table, folder: str | Path
) -> list[Path]:
    """Write the sweep's figures into ``folder``; returns their paths."""
    folder = Path(folder)
    if table.num_rows == 0:
        return []
    written = []
    grid = spec.grid_axes
    if len(grid) == 1:
        written.append(_one_axis(spec, table, folder / "sweep_axis.png"))
    elif len(grid) >= 2:
        written.append(_heat(spec, table, folder / "sweep_heatmap.png"))
    if spec.random_axes and not spec.gains_only:
        written.append(_distribution(spec, table, folder / "sweep_distribution.png"))
    return written
