"""The final summary of a sweep: counts, where the rows are, the worst cases."""

from __future__ import annotations

import math
from typing import Any

import pyarrow as pa

from .cases import Case
from .engine import SweepOutcome
from .spec import SweepSpec

__all__ = ["WORST_SHOWN", "sweep_summary", "sweep_text", "worst_cases"]

#: Worst cases listed in the summary.
WORST_SHOWN = 5


def worst_cases(rows: list[dict[str, Any]], inputs: list[str], count: int) -> list:
    """Failed cases first, then by ``max |e| after t_f / e_max``, largest first."""

    def badness(row: dict[str, Any]) -> float:
        if row.get("error"):
            return math.inf
        ratio = row.get("worst_error_ratio")
        return -math.inf if ratio is None else ratio

    ranked = sorted(rows, key=lambda r: (-badness(r), r["case"]))[:count]
    keep = ("case", "case_id", "gains", *inputs, "worst_error_ratio")
    out = []
    for row in ranked:
        entry = {k: row.get(k) for k in keep}
        entry["max_error_after_tf"] = row.get("max_error_after_tf")
        entry["error"] = row.get("error")
        out.append(entry)
    return out


def sweep_summary(
    spec: SweepSpec, cases: list[Case], outcome: SweepOutcome, table: pa.Table
) -> dict[str, Any]:
    """The summary document (``--json`` prints it)."""
    index = {c.id: c.index for c in reversed(cases)}
    rows = table.to_pylist()
    for row in rows:  # this sweep's numbering, whatever run stored the row
        row["case"] = index[row["case_id"]]
    inputs = list(cases[0].inputs) if cases else []
    failed = sum(1 for r in rows if r["error"])
    met = sum(1 for r in rows if r["tolerance_met_at_tf"])
    met_after = sum(1 for r in rows if r["tolerance_met"])
    return {
        "sweep": spec.path,
        "cases": len(index),
        "duplicates": len(cases) - len(index),
        "stored": len(rows),
        "stored_before": outcome.already,
        "ran": outcome.ran,
        "failed": failed,
        "gains_only": spec.gains_only,
        "tolerance_met_at_tf": None if spec.gains_only else met,
        "fraction_tolerance_met_at_tf": (
            None if spec.gains_only or not rows else met / len(rows)
        ),
        "tolerance_met_after_tf": None if spec.gains_only else met_after,
        "results": str(outcome.store.folder),
        "workers": outcome.workers,
        "scheduler": outcome.scheduler,
        "dashboard": outcome.dashboard,
        "wall_time_s": outcome.wall_time_s,
        "worst": [] if spec.gains_only else worst_cases(rows, inputs, WORST_SHOWN),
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
    for entry in document["worst"]:
        what = (
            entry["error"]
            or f"max |e|/e_max after t_f = {entry['worst_error_ratio']:.3g}"
        )
        lines.append(f"  worst: case {entry['case']} ({entry['gains']}): {what}")
    lines += [f"wrote {path}" for path in document["figures"]]
    return "\n".join(lines)
