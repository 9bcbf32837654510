"""The final summary of a sweep: counts, where the rows are, the worst cases.

With random axes it also holds the failure probability and its Wilson
interval (:mod:`~mobile_pointer.sweeps.reliability`); with a sensitivity
design, the Sobol' indices or Morris' effects
(:mod:`~mobile_pointer.sweeps.sensitivity`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from .cases import CaseLedger
from .engine import SweepOutcome
from .reliability import errored_cases, failure_probability
from .sensitivity import sweep_sensitivity
from .spec import SweepSpec

__all__ = [
    "WORST_SHOWN",
    "sensitivity_lines",
    "sweep_summary",
    "sweep_text",
    "worst_cases",
]

#: Worst cases listed in the summary.
WORST_SHOWN = 5


def worst_cases(table: pa.Table, inputs: list[str], count: int) -> list:
    """Failed cases first, then by ``max |e| after t_f / e_max``, largest first.

    Args:
        table: The stored rows.
        inputs: The input columns to show.
        count: How many cases.
    """
    if not table.num_rows:
        return []
    ratio = table["worst_error_ratio"].to_numpy(zero_copy_only=False).astype(float)
    badness = np.where(np.isnan(ratio), -np.inf, ratio)
    badness[errored_cases(table)] = np.inf
    case = table["case"].to_numpy()
    order = np.lexsort((case, -badness))[:count]
    keep = ("case", "case_id", "gains", *inputs, "worst_error_ratio")
    out = []
    for row in table.take(order).to_pylist():
        entry = {k: row.get(k) for k in keep}
        entry["max_error_after_tf"] = row.get("max_error_after_tf")
        entry["error"] = row.get("error")
        out.append(entry)
    return out


def _numbered(table: pa.Table, ledger: CaseLedger) -> pa.Table:
    """The rows with this sweep's numbering, whatever run stored them."""
    index = ledger.index
    numbers = pa.array([index[i] for i in table["case_id"].to_pylist()], pa.int64())
    column = table.schema.get_field_index("case")
    return table.set_column(
        column, "case", numbers.cast(table.schema.field(column).type)
    )


def _count(table: pa.Table, name: str) -> int:
    """Rows whose boolean column ``name`` is true."""
    return int(pc.sum(table[name].fill_null(False)).as_py() or 0)


def sweep_summary(
    spec: SweepSpec, outcome: SweepOutcome, table: pa.Table
) -> dict[str, Any]:
    """The summary document (``--json`` prints it).

    Args:
        spec: The sweep.
        outcome: What the engine did, with the ids of every case.
        table: The sweep's stored rows.
    """
    ledger = outcome.cases
    table = _numbered(table, ledger)
    stored = table.num_rows
    failed = int(errored_cases(table).sum())
    met = _count(table, "tolerance_met_at_tf")
    met_after = _count(table, "tolerance_met")
    estimated = spec.random_axes and spec.design == "random" and not spec.gains_only
    return {
        "sweep": spec.path,
        "cases": len(ledger.index),
        "duplicates": ledger.duplicates,
        "stored": stored,
        "stored_before": outcome.already,
        "ran": outcome.ran,
        "failed": failed,
        "gains_only": spec.gains_only,
        "tolerance_met_at_tf": None if spec.gains_only else met,
        "fraction_tolerance_met_at_tf": (
            None if spec.gains_only or not stored else met / stored
        ),
        "tolerance_met_after_tf": None if spec.gains_only else met_after,
        "failure_probability": failure_probability(table) if estimated else None,
        "sensitivity": sweep_sensitivity(spec, table, ledger.ids),
        "results": str(outcome.store.folder),
        "workers": outcome.workers,
        "scheduler": outcome.scheduler,
        "dashboard": outcome.dashboard,
        "wall_time_s": outcome.wall_time_s,
        "worst": (
            [] if spec.gains_only else worst_cases(table, ledger.inputs, WORST_SHOWN)
        ),
        "figures": [],
    }


def sweep_text(document: dict[str, Any]) -> str:
    """The summary for a person."""
    lines = [
        f"{document['cases']} cases ({document['stored_before']} stored before, "
        f"{document['ran']} run now), {document['failed']} failed; "
        f"rows in {document['results']}",
    ]
    if document["fraction_tolerance_met_at_tf"] is not None:
        lines.append(
            f"tolerance met at t_f: {document['tolerance_met_at_tf']} of "
            f"{document['stored']} ({document['fraction_tolerance_met_at_tf']:.1%})"
        )
    chance = document.get("failure_probability")
    if chance:
        lines.append(
            f"failure probability {chance['estimate']:.5g} "
            f"({chance['failures']} of {chance['cases']}; "
            f"{chance['confidence_level']:.0%} Wilson interval "
            f"[{chance['ci_low']:.5g}, {chance['ci_high']:.5g}])"
        )
    lines += sensitivity_lines(document.get("sensitivity"))
    for entry in document["worst"]:
        what = (
            entry["error"]
            or f"max |e|/e_max after t_f = {entry['worst_error_ratio']:.3g}"
        )
        lines.append(f"  worst: case {entry['case']} ({entry['gains']}): {what}")
    lines += [f"wrote {path}" for path in document["figures"]]
    return "\n".join(lines)


def sensitivity_lines(result: dict[str, Any] | None) -> list[str]:
    """The Sobol' indices or Morris effects for a person (or why not estimated)."""
    if not result:
        return []
    if "error" in result:
        return [f"sensitivity of {result['metric']}: {result['error']}"]
    level = f"{result['confidence_level']:.0%}"
    if result.get("design") == "morris":
        lines = [
            f"Morris elementary effects of {result['metric']} over each input's "
            f"range ({result['base_samples']} trajectories, {result['levels']} "
            f"levels; +- {level} half-width of mu*):"
        ]
        return lines + [
            f"  {e['input']}: mu* = {e['mu_star']:.3g} +- {e['mu_star_conf']:.2g}, "
            f"mu = {e['mu']:.3g}, sigma = {e['sigma']:.3g}"
            for e in result["indices"]
        ]
    lines = [f"Sobol' indices of {result['metric']} (+- {level} half-widths):"]
    lines += [
        f"  {e['input']}: S1 = {e['S1']:.3f} +- {e['S1_conf']:.3f}, "
        f"ST = {e['ST']:.3f} +- {e['ST_conf']:.3f}"
        for e in result["indices"]
    ]
    return lines
