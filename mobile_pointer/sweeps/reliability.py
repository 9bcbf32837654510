"""The failure probability of a random sweep, with its Wilson interval.

A case *fails* if it did not run to the end (its ``error`` is set) or if its
error after t_f left the tolerance: ``worst_error_ratio > 1`` (the larger
``max |e| after t_f / e_max`` of the two joints). A case that ran but has
no ratio counts as failed too (nothing shows it met e_max). The estimate
is ``k / n`` over the ``n`` distinct cases stored, with the Wilson score
interval of ``scipy.stats.binomtest(k, n).proportion_ci(method="wilson")``
(95 %). The interval assumes independent draws: for a ``sobol`` or
``latin_hypercube`` design it is conservative (those estimates vary less).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pyarrow as pa

__all__ = [
    "CONFIDENCE",
    "FAILURE",
    "errored_cases",
    "failed_cases",
    "failure_probability",
    "wilson_curve",
    "wilson_interval",
]

#: Confidence level of the interval.
CONFIDENCE = 0.95
#: What a failure is, as the summary says it.
FAILURE = "the case failed, or its worst_error_ratio is over 1 (or missing)"
#: Case counts at which :func:`wilson_curve` evaluates the estimate, at most.
CURVE_POINTS = 200


def failed_cases(rows: pa.Table | Sequence[dict[str, Any]]) -> np.ndarray:
    """Per row (in order): whether the case failed, as :data:`FAILURE` says.

    Args:
        rows: The stored rows, as a table (read column by column) or as dicts.
    """
    table = rows if isinstance(rows, pa.Table) else pa.Table.from_pylist(list(rows))
    if not table.num_rows:
        return np.zeros(0, dtype=bool)
    ratio = (
        table["worst_error_ratio"].to_numpy(zero_copy_only=False).astype(float)
        if "worst_error_ratio" in table.column_names
        else np.full(table.num_rows, np.nan)
    )
    with np.errstate(invalid="ignore"):
        good = np.isfinite(ratio) & (ratio <= 1.0)
    return errored_cases(table) | ~good


def errored_cases(table: pa.Table) -> np.ndarray:
    """Per row (in order): whether the case did not run to the end (``error``)."""
    errored = np.zeros(table.num_rows, dtype=bool)
    if "error" in table.column_names:
        errored[:] = [bool(e) for e in table["error"].to_pylist()]
    return errored


def wilson_interval(
    failures: int, cases: int, level: float = CONFIDENCE
) -> tuple[float, float]:
    """The Wilson score interval of ``failures / cases`` (``scipy.stats``)."""
    from scipy.stats import binomtest

    ci = binomtest(failures, cases).proportion_ci(
        confidence_level=level, method="wilson"
    )
    return float(ci.low), float(ci.high)


def failure_probability(
    rows: pa.Table | Sequence[dict[str, Any]],
) -> dict[str, Any] | None:
    """The summary's entry: failures, cases, estimate and interval (None: no row)."""
    failed = failed_cases(rows)
    if not failed.size:
        return None
    k, n = int(failed.sum()), int(failed.size)
    low, high = wilson_interval(k, n)
    return {
        "definition": FAILURE,
        "failures": k,
        "cases": n,
        "estimate": k / n,
        "confidence_level": CONFIDENCE,
        "method": "wilson",
        "ci_low": low,
        "ci_high": high,
    }


def wilson_curve(failed: np.ndarray) -> dict[str, np.ndarray]:
    """The estimate and its interval after the first ``n`` cases, for some n.

    Args:
        failed: Per case, in the sweep's order: whether it failed.

    Returns:
        ``n``, ``estimate``, ``low`` and ``high``, at up to
        :data:`CURVE_POINTS` counts spaced evenly in log(n), the last all.
    """
    total = failed.size
    counts = np.unique(np.geomspace(1, total, min(CURVE_POINTS, total)).astype(int))
    counts = np.unique(np.append(counts, total))
    running = np.cumsum(failed)
    ends = [wilson_interval(int(running[n - 1]), int(n)) for n in counts]
    return {
        "n": counts,
        "estimate": running[counts - 1] / counts,
        "low": np.array([e[0] for e in ends]),
        "high": np.array([e[1] for e in ends]),
    }
