"""The sensitivity figure of a design sweep: Sobol' indices or Morris' effects.

One row per input (named with its unit, :mod:`.sweep_labels`). A
``saltelli`` sweep: the first-order index S1 and the total index ST as bars
with their bootstrap confidence half-widths as error bars. A ``morris``
sweep: mu* (the mean absolute elementary effect over the input's range)
as bars with its confidence half-width, and sigma beside it (the spread of
the effects: non-linearity or interactions). From
:func:`~mobile_pointer.sweeps.sensitivity.sweep_sensitivity`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from .sweep_labels import key_label

__all__ = ["sensitivity_figure"]

_BAR = 0.38  # bar height, in rows


def sensitivity_figure(result: dict[str, Any]) -> Figure:
    """Bars per input: S1 and ST, or mu* and sigma; error bars the intervals."""
    if result.get("design") == "morris":
        return _morris_figure(result)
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


def _morris_figure(result: dict[str, Any]) -> Figure:
    """mu* with its confidence half-width, and sigma, per input."""
    indices = result["indices"]
    labels = [key_label(e["input"]).axis for e in indices]
    y = np.arange(len(indices), dtype=float)
    figure = Figure(figsize=(11.0, 1.9 + 0.75 * len(indices)), layout="constrained")
    ax = figure.subplots()
    mu_star = np.array([e["mu_star"] for e in indices])
    errors = np.array([e["mu_star_conf"] for e in indices])
    sigma = np.array([e["sigma"] for e in indices])
    ax.barh(
        y - _BAR / 2,
        mu_star,
        _BAR,
        xerr=errors,
        color="tab:blue",
        label="mu* (mean |elementary effect|)",
        capsize=3,
        error_kw={"lw": 1},
    )
    ax.barh(y + _BAR / 2, sigma, _BAR, color="tab:gray", label="sigma (spread)")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(y, labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel(f"effect on {result['metric']} over each input's range")
    level = f"{result['confidence_level']:.0%}"
    ax.set_title(
        f"Morris screening of {result['metric']}\n{result['base_samples']} "
        f"trajectories, {result['levels']} levels, {result['cases']} cases; "
        f"error bars: {level} bootstrap intervals of mu*",
        fontsize=10,
    )
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=8, loc="best")
    return figure
