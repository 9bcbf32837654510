"""The sensitivity figure of a ``saltelli`` sweep: Sobol' indices as bars.

One row per input (named with its unit, :mod:`.sweep_labels`): the
first-order index S1 and the total index ST with their bootstrap
confidence half-widths as error bars (from
:func:`~mobile_pointer.sweeps.sensitivity.sweep_sensitivity`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from .sweep_labels import key_label

__all__ = ["sensitivity_figure"]

_BAR = 0.38  # bar height, in rows


def sensitivity_figure(result: dict[str, Any]) -> Figure:
    """Bars of S1 and ST per input, error bars their confidence half-widths."""
    indices = result["indices"]
    labels = [key_label(e["input"]).axis for e in indices]
    y = np.arange(len(indices), dtype=float)
    figure = Figure(figsize=(11.0, 1.9 + 0.75 * len(indices)), layout="constrained")
    ax = figure.subplots()
    for offset, name, colour, title in (
        (-_BAR / 2, "S1", "tab:blue", "first order S1"),
        (_BAR / 2, "ST", "tab:orange", "total ST"),
    ):
        values = np.array([e[name] for e in indices])
        errors = np.array([e[f"{name}_conf"] for e in indices])
        ax.barh(
            y + offset,
            values,
            _BAR,
            xerr=errors,
            color=colour,
            label=title,
            capsize=3,
            error_kw={"lw": 1},
        )
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(y, labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("Sobol' index (share of the variance)")
    level = f"{result['confidence_level']:.0%}"
    ax.set_title(
        f"Sobol' indices of {result['metric']}\n{result['base_samples']} base "
        f"samples, {result['cases']} cases; error bars: {level} bootstrap intervals",
        fontsize=10,
    )
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=8, loc="best")
    return figure
