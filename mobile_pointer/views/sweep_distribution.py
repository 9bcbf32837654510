"""The distribution figure of a sweep with random axes, and shared helpers.

Histogram and empirical CDF of the larger error after t_f, e_max marked;
below them, the worst cases as a table (one column per case, one row per
input, each input named with its unit). The figure's height grows with the
table, so every text lies inside the figure and the plots keep their height.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..sweeps import SweepSpec
from ..sweeps.summary import worst_cases
from ..values import ARM_JOINTS
from .sweep_labels import key_label

__all__ = ["WORST_LISTED", "distribution_figure", "e_max_text", "numbers"]

#: Worst cases listed under the distribution.
WORST_LISTED = 5
_WIDTH = 12.0  # figure width [in]
_PLOTS = 3.8  # height of the plots' row [in]
_FONT = 8.0  # the table's largest font size [pt]
_LINE = 1.25  # line spacing of the table, in font sizes
_CHAR = 0.62  # width of a monospace character, in font sizes (DejaVu: 0.602)
_CELL = 11  # characters per case column


def numbers(table: pa.Table, name: str) -> np.ndarray:
    """A column as floats, null as NaN."""
    values = table.column(name).to_pylist()
    return np.array([np.nan if v is None else float(v) for v in values])


def e_max_text(table: pa.Table) -> str:
    """The tolerance in words: ``e_max = 0.005 rad`` (per joint if they differ)."""
    limits = {j: np.unique(numbers(table, f"e_max.{j}")) for j in ARM_JOINTS}
    limits = {j: v[np.isfinite(v)] for j, v in limits.items()}
    every = np.unique(np.concatenate(list(limits.values())))
    if every.size == 0:  # every case failed
        return "e_max unknown"
    if every.size == 1:
        return f"e_max = {every[0]:g} rad"
    parts = [f"{j} {'/'.join(f'{v:g}' for v in vs)}" for j, vs in limits.items()]
    return f"e_max: {', '.join(parts)} rad"


def _cell(value: object) -> str:
    text = f"{value:.3g}" if isinstance(value, float) else str(value)
    return text if len(text) < _CELL else f"{text[: _CELL - 2]}…"


def worst_lines(spec: SweepSpec, table: pa.Table) -> list[str]:
    """The worst cases as text lines: a header, one row per input, errors."""
    inputs = [
        c for c in table.column_names if any(c.startswith(a.key) for a in spec.axes)
    ]
    worst = worst_cases(table, inputs, WORST_LISTED)
    rows: list[tuple[str, list[str]]] = [
        ("case", [str(r["case"]) for r in worst]),
        (
            "max |e| after t_f, worse joint [rad]",
            ["failed" if r["error"] else _cell(r["max_error_after_tf"]) for r in worst],
        ),
        (
            "max |e| after t_f / e_max",
            ["-" if r["error"] else _cell(r["worst_error_ratio"]) for r in worst],
        ),
    ]
    if len(spec.gains) > 1:
        rows.append(("gains", [_cell(r["gains"]) for r in worst]))
    rows += [(key_label(k).short, [_cell(r[k]) for r in worst]) for k in inputs]
    width = max(len(name) for name, _ in rows)
    lines = [f"worst {len(worst)} cases (largest max |e| / e_max after t_f first):"]
    lines += [
        f"{name:<{width}}" + "".join(f"{v:>{_CELL}}" for v in vs) for name, vs in rows
    ]
    lines += [f"case {r['case']}: {r['error'][:100]}" for r in worst if r["error"]]
    return lines


def distribution_figure(spec: SweepSpec, table: pa.Table) -> Figure:
    """Histogram and CDF of the larger error after t_f; the worst cases below."""
    errors = numbers(table, "max_error_after_tf")
    e_max = float(np.nanmax(numbers(table, "e_max.pan")))
    ok = errors[np.isfinite(errors)]
    failed = errors.size - ok.size
    lines = worst_lines(spec, table)
    longest = max(len(line) for line in lines)
    font = min(_FONT, 0.95 * _WIDTH * 72.0 / (_CHAR * longest))
    text_height = (len(lines) + 1) * _LINE * font / 72.0 + 0.2
    figure = Figure(figsize=(_WIDTH, _PLOTS + text_height), layout="constrained")
    grid = figure.add_gridspec(2, 2, height_ratios=[_PLOTS, text_height])
    hist, cdf = figure.add_subplot(grid[0, 0]), figure.add_subplot(grid[0, 1])
    text = figure.add_subplot(grid[1, :])
    if ok.size:
        # Edges just outside the extremes: 10**log10(x) may round above x.
        bins = np.geomspace(ok.min() * (1 - 1e-9), ok.max() * (1 + 1e-9), 41)
        hist.hist(ok, bins=bins.tolist(), color="tab:blue")
        hist.set_xscale("log")
        sorted_errors = np.sort(ok)
        cdf.step(sorted_errors, np.arange(1, ok.size + 1) / errors.size, where="post")
        cdf.set_xscale("log")
    for ax in (hist, cdf):
        ax.axvline(e_max, color="k", ls=":", label=e_max_text(table))
        ax.set_xlabel("max |e| after t_f, worse joint [rad]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    hist.set_ylabel("cases")
    hist.yaxis.set_major_locator(MaxNLocator(integer=True))
    cdf.set_ylabel(f"fraction of {errors.size} cases\n(failed: {failed})")
    hist.set_title("histogram")
    cdf.set_title("empirical CDF")
    text.axis("off")
    text.text(
        0, 1, "\n".join(lines), va="top", family="monospace", fontsize=font,
        linespacing=_LINE, transform=text.transAxes,
    )  # fmt: skip
    return figure
