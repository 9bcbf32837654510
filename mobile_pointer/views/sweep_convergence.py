"""The convergence figure of a random sweep: the failure probability against n.

The estimate ``k_n / n`` after the first ``n`` cases (in the sweep's order)
and its 95 % Wilson interval
(:func:`~mobile_pointer.sweeps.reliability.wilson_curve`), on a log axis of
n, the final estimate dotted; a failure is what
:data:`~mobile_pointer.sweeps.reliability.FAILURE` says.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa
from matplotlib.figure import Figure

from ..sweeps.reliability import CONFIDENCE, FAILURE, failed_cases, wilson_curve

__all__ = ["convergence_figure"]


def convergence_figure(table: pa.Table) -> Figure:
    """The failure-probability estimate and its interval against the cases run."""
    curve = wilson_curve(failed_cases(table.sort_by("case")))
    n, estimate = curve["n"], curve["estimate"]
    figure = Figure(figsize=(8.0, 4.6), layout="constrained")
    ax = figure.subplots()
    band = f"{CONFIDENCE:.0%} Wilson interval"
    ax.fill_between(
        n, curve["low"], curve["high"], color="tab:blue", alpha=0.25, lw=0, label=band
    )
    ax.plot(n, estimate, color="tab:blue", lw=1.5, label="estimate k/n")
    final, low, high = estimate[-1], curve["low"][-1], curve["high"][-1]
    ax.axhline(
        final,
        color="k",
        ls=":",
        lw=1,
        label=f"final: {final:.5g} [{low:.5g}, {high:.5g}], n = {n[-1]}",
    )
    ax.set_xscale("log")
    ax.set_xlim(1, max(2, int(n[-1])))
    ax.set_ylim(0.0, 1.02 if np.max(curve["high"]) > 0.5 else None)
    ax.set_xlabel("cases n (in the sweep's order)")
    ax.set_ylabel("failure probability")
    ax.set_title(f"failure probability against cases\nfailure: {FAILURE}", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="best")
    return figure
