"""The final summary of a sweep: counts, where the rows are, the worst cases.

With random axes it also holds the failure probability and its Wilson
interval (:mod:`~mobile_pointer.sweeps.reliability`); with a sensitivity
design, the Sobol' indices or Morris' effects
(:mod:`~mobile_pointer.sweeps.sensitivity`).
"""

from __future__ import annotations

import math
from typing import Any

import pyarrow as pa

from .cases import Case
from .engine import SweepOutcome
from .reliability import failure_probability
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
    estimated = spec.random_axes and spec.design == "random" and not spec.gains_only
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
        "failure_probability": failure_probability(rows) if estimated else None,
        "sensitivity": sweep_sensitivity(spec, table, cases),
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
