"""Global sensitivity of a metric over the uniform axes (SALib): Sobol' or Morris.

``design = "saltelli"`` with ``samples = N`` (a power of 2) samples the
``uniform`` axes with Saltelli's scheme (``SALib.sample.sobol``, first and
total order: ``N (D + 2)`` cases for ``D`` varying components; ``low ==
high`` is fixed, not an input); ``SALib.analyze.sobol`` then estimates the
``S1`` and ``ST`` indices of ``metric`` (default ``worst_error_ratio``) with
95 % bootstrap half-widths. ``design = "morris"`` screens the same inputs
with elementary effects (:mod:`.morris`). Inputs are independent uniforms,
so ``normal``, ``choice`` and grid axes are refused naming their key; one
gain set, simulated. A failed case is not filled (any fill would bias the
indices): the analysis is refused, naming it.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import SweepFileError
from .axes import Axis
from .morris import MIN_TRAJECTORIES, morris_indices, morris_sample
from .saltelli import CONFIDENCE, RESAMPLES, saltelli_sample, sobol_indices

if TYPE_CHECKING:
    import pyarrow as pa

    from .spec import SweepSpec

__all__ = [
    "CONFIDENCE",
    "RESAMPLES",
    "check_design",
    "design_sample",
    "design_settings",
    "saltelli_sample",
    "sobol_indices",
    "sweep_sensitivity",
    "write_sensitivity_csv",
]

#: Failed cases named in a refusal.
NAMED = 20
_WHY = {
    "normal": "a normal axis has no range (give it as uniform = [low, high])",
    "choice": "a choice axis has no range (fix the key in base, or sweep outside)",
    "values": "a grid axis needs one analysis per point (fix the key in base)",
}


def _components(axes: tuple[Axis, ...]) -> list[tuple[str, int, int | None]]:
    """``(input column, axis index, component or None)`` of varying components."""
    out: list[tuple[str, int, int | None]] = []
    for i, axis in enumerate(axes):
        lows, highs = axis.data
        if isinstance(lows, list):
            for k, (lo, hi) in enumerate(zip(lows, highs, strict=True)):
                if lo < hi:
                    out.append((f"{axis.key}[{k}]", i, k))
        elif lows < highs:
            out.append((axis.key, i, None))
    return out


def _bounds(spec: SweepSpec) -> list[list[float]]:
    def ends(axis: Axis, k: int | None) -> list[float]:
        lows, highs = axis.data
        return [lows[k], highs[k]] if k is not None else [lows, highs]

    return [ends(spec.axes[i], k) for _, i, k in _components(spec.axes)]


def numeric_metrics() -> list[str]:
    """The metric columns a design may analyse (numbers)."""
    import pyarrow as pa

    from .metrics import METRIC_COLUMNS

    return [n for n, t in METRIC_COLUMNS if pa.types.is_integer(t) or t == pa.float64()]


def check_design(spec: SweepSpec) -> int:
    """Check a ``saltelli`` or ``morris`` sweep; returns its number of cases.

    Raises:
        SweepFileError: Naming the key: another axis kind than ``uniform``,
            no varying component, several gain sets, ``gains_only``, an
            unknown ``metric``; for Morris, fewer than 2 trajectories
            (``samples``) or an odd ``levels``.
    """
    design = spec.design
    valid = f"uniform = [low, high] in a {design} design (independent uniform inputs)"
    for i, axis in enumerate(spec.axes):
        if axis.kind != "uniform":
            data = list(axis.data)
            raise SweepFileError(
                f"axis[{i}].{axis.kind}",
                data,
                valid,
                _WHY.get(axis.kind, f"a {axis.kind} axis is a design of its own"),
            )
    inputs = len(_components(spec.axes))
    if not inputs:
        raise SweepFileError(
            "axis",
            [a.key for a in spec.axes],
            "at least one uniform axis with low < high in some component",
        )
    if len(spec.gains) != 1:
        raise SweepFileError(
            "gains",
            list(spec.gains),
            f"one gain set in a {design} design (the indices are of one output)",
        )
    if spec.gains_only:
        raise SweepFileError(
            "gains_only",
            True,
            f"false in a {design} design (it analyses a simulated metric)",
        )
    names = numeric_metrics()
    if spec.metric not in names:
        raise SweepFileError(
            "metric",
            spec.metric,
            f"a numeric metric column, one of {names}",
            "unknown metric",
        )
    if design == "saltelli":
        return spec.samples * (inputs + 2)
    if spec.samples < MIN_TRAJECTORIES:
        raise SweepFileError(
            "samples",
            spec.samples,
            f"at least {MIN_TRAJECTORIES} trajectories in a morris design",
            "sigma and the confidence interval need two effects per input",
        )
    if spec.levels % 2:
        raise SweepFileError(
            "levels",
            spec.levels,
            "an even number of grid levels in a morris design",
            "odd: the trajectories would not sample the levels evenly",
        )
    return spec.samples * (inputs + 1)


def design_sample(spec: SweepSpec) -> np.ndarray:
    """The design's sample: one row per case, one column per varying component."""
    if spec.design == "morris":
        return morris_sample(_bounds(spec), spec.samples, spec.levels, spec.seed)
    return saltelli_sample(_bounds(spec), spec.samples, spec.seed)


def design_settings(spec: SweepSpec) -> Iterator[dict[str, Any]]:
    """Each case's axis values, in the order of the design's sample."""
    components = _components(spec.axes)
    sample = design_sample(spec)
    for row in sample:
        values = {
            a.key: list(a.data[0]) if isinstance(a.data[0], list) else a.data[0]
            for a in spec.axes
        }
        for x, (_, i, k) in zip(row.tolist(), components, strict=True):
            key = spec.axes[i].key
            if k is None:
                values[key] = x
            else:
                values[key][k] = x
        yield values


def _outputs(
    spec: SweepSpec, ids: list[str] | None, table: pa.Table
) -> tuple[list[float], list[int]]:
    """The metric per sample row, and the rows without one (failed, missing).

    A row is found by its case id: a point two trajectories share (Morris'
    grid) is one case, stored once, and gives both rows their metric.
    """
    if ids is None:
        from .cases import iter_cases

        ids = [c.id for c in iter_cases(spec)]
    errors = table["error"].to_pylist()
    values = table[spec.metric].to_pylist()
    by_id = {
        i: (e, v)
        for i, e, v in zip(table["case_id"].to_pylist(), errors, values, strict=True)
    }
    outputs, failed = [], []
    for i, ident in enumerate(ids):
        error, value = by_id.get(ident, ("missing", None))
        if error or value is None:
            failed.append(i)
        outputs.append(math.nan if value is None else float(value))
    return outputs, failed


def sweep_sensitivity(
    spec: SweepSpec, table: pa.Table, ids: list[str] | None = None
) -> dict[str, Any] | None:
    """The indices of a ``saltelli`` or ``morris`` sweep (None for others).

    Args:
        spec: The sweep.
        table: Its stored rows.
        ids: Its cases' ids, in the sample's order (None: made here).

    Returns:
        ``design``, ``metric``, ``base_samples`` (Morris: trajectories, and
        ``levels``), ``cases``, ``confidence_level`` and ``indices``
        (:func:`sobol_indices` or :func:`~.morris.morris_indices`); or, if
        some case failed or lacks the metric, ``error`` naming them and
        ``failed_cases``.
    """
    if spec.design == "random":
        return None
    outputs, failed = _outputs(spec, ids, table)
    head = {
        "design": spec.design,
        "metric": spec.metric,
        "base_samples": spec.samples,
        "cases": len(outputs),
        "confidence_level": CONFIDENCE,
        **({"levels": spec.levels} if spec.design == "morris" else {}),
    }
    if failed:
        shown = ", ".join(map(str, failed[:NAMED])) + (", ..." * (len(failed) > NAMED))
        reason = (
            f"not analysed: {len(failed)} of {len(outputs)} cases failed or have "
            f"no {spec.metric} (cases {shown}); the indices need every sample "
            "of the design: narrow the ranges that make them fail and run again"
        )
        return {**head, "error": reason, "failed_cases": failed}
    names = [name for name, _, _ in _components(spec.axes)]
    if spec.design == "morris":
        indices = morris_indices(
            names,
            _bounds(spec),
            design_sample(spec),
            np.array(outputs),
            spec.levels,
            spec.seed,
            RESAMPLES,
            CONFIDENCE,
        )
    else:
        indices = sobol_indices(names, _bounds(spec), np.array(outputs), spec.seed)
    return {**head, "indices": indices}


def write_sensitivity_csv(result: dict[str, Any], path: str | Path) -> Path:
    """The indices as CSV, one row per input.

    Columns ``input,S1,S1_conf,ST,ST_conf`` (Saltelli) or
    ``input,mu_star,mu_star_conf,mu,sigma`` (Morris).
    """
    path = Path(path)
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, list(result["indices"][0]))
        writer.writeheader()
        writer.writerows(result["indices"])
    return path
