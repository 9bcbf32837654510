"""Global sensitivity: Sobol' indices of a metric over the uniform axes (SALib).

``design = "saltelli"`` with ``samples = N`` (a power of 2) samples the
``uniform`` axes' ranges with Saltelli's scheme
(``SALib.sample.sobol.sample``, first and total order only: ``N * (D + 2)``
cases for ``D`` varying components; a component with ``low == high`` is
fixed, not an input). Each input is uniform on its range and independent of
the others, so other axis kinds are refused naming their key: a ``normal`` or
``choice`` axis has no range to sample, a grid (``values``) would need one
analysis per grid point. One gain set, simulated (not ``gains_only``).

After the run, ``SALib.analyze.sobol.analyze`` estimates the first-order
(``S1``) and total (``ST``) indices of ``metric`` (default
``worst_error_ratio``) with 95 % bootstrap half-widths. A failed case is not
filled (any fill would bias the indices): the analysis is refused, naming it.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import SweepFileError
from .axes import Axis

if TYPE_CHECKING:
    import pyarrow as pa

    from .cases import Case
    from .spec import SweepSpec

__all__ = [
    "CONFIDENCE",
    "RESAMPLES",
    "check_design",
    "design_settings",
    "saltelli_sample",
    "sobol_indices",
    "sweep_sensitivity",
    "write_sensitivity_csv",
]

#: Confidence level of the indices' bootstrap intervals.
CONFIDENCE = 0.95
#: Bootstrap resamples of the analysis.
RESAMPLES = 1000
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
    """Check a ``saltelli`` sweep; returns its number of cases.

    Raises:
        SweepFileError: Naming the key: another axis kind than ``uniform``,
            no varying component, several gain sets, ``gains_only``, or an
            unknown ``metric``.
    """
    valid = "uniform = [low, high] in a saltelli design (independent uniform inputs)"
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
            "one gain set in a saltelli design (the indices are of one output)",
        )
    if spec.gains_only:
        raise SweepFileError(
            "gains_only",
            True,
            "false in a saltelli design (it analyses a simulated metric)",
        )
    names = numeric_metrics()
    if spec.metric not in names:
        raise SweepFileError(
            "metric",
            spec.metric,
            f"a numeric metric column, one of {names}",
            "unknown metric",
        )
    return spec.samples * (inputs + 2)


def saltelli_sample(
    bounds: Sequence[Sequence[float]], samples: int, seed: int
) -> np.ndarray:
    """Saltelli's sample over ``bounds``: ``samples * (D + 2)`` rows of D inputs."""
    from SALib.sample import sobol  # type: ignore[import-untyped]

    problem = {"num_vars": len(bounds), "bounds": [list(b) for b in bounds]}
    return np.asarray(
        sobol.sample(problem, samples, calc_second_order=False, seed=seed)
    )


def design_settings(spec: SweepSpec) -> Iterator[dict[str, Any]]:
    """Each case's axis values, in the order of Saltelli's sample."""
    components = _components(spec.axes)
    sample = saltelli_sample(_bounds(spec), spec.samples, spec.seed)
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


def sobol_indices(
    names: Sequence[str],
    bounds: Sequence[Sequence[float]],
    outputs: np.ndarray,
    seed: int,
) -> list[dict[str, Any]]:
    """First-order and total Sobol' indices with their confidence half-widths.

    Args:
        names: The inputs.
        bounds: Their ranges (as sampled by :func:`saltelli_sample`).
        outputs: The metric of each sample row, in the sample's order.
        seed: Seed of the bootstrap.

    Returns:
        One entry per input: ``input``, ``S1``, ``S1_conf``, ``ST``,
        ``ST_conf`` (half-widths at :data:`CONFIDENCE`).
    """
    from SALib.analyze import sobol  # type: ignore[import-untyped]

    problem = {"num_vars": len(names), "names": list(names), "bounds": bounds}
    found = sobol.analyze(
        problem,
        np.asarray(outputs, dtype=float),
        calc_second_order=False,
        num_resamples=RESAMPLES,
        conf_level=CONFIDENCE,
        seed=seed,
    )
    keys = ("S1", "S1_conf", "ST", "ST_conf")
    return [
        {"input": name, **{k: float(found[k][j]) for k in keys}}
        for j, name in enumerate(names)
    ]


def _outputs(
    spec: SweepSpec, cases: list[Case] | None, table: pa.Table
) -> tuple[list[float], list[int]]:
    """The metric per sample row, and the rows without one (failed, missing)."""
    rows = table.to_pylist()
    if cases is not None:
        by_id = {r["case_id"]: r for r in rows}
        ordered = [by_id.get(c.id, {}) for c in cases]
    else:  # the stored case numbers are the sample's rows
        by_case = {r["case"]: r for r in rows}
        size = spec.samples * (len(_components(spec.axes)) + 2)
        ordered = [by_case.get(i, {}) for i in range(size)]
    outputs, failed = [], []
    for i, row in enumerate(ordered):
        value = row.get(spec.metric)
        if row.get("error") or value is None:
            failed.append(i)
        outputs.append(math.nan if value is None else float(value))
    return outputs, failed


def sweep_sensitivity(
    spec: SweepSpec, table: pa.Table, cases: list[Case] | None = None
) -> dict[str, Any] | None:
    """The indices of a ``saltelli`` sweep (None for other sweeps).

    Args:
        spec: The sweep.
        table: Its stored rows.
        cases: Its cases, in the sample's order; None: the rows' ``case``
            numbers are the sample's rows.

    Returns:
        ``metric``, ``base_samples``, ``cases``, ``confidence_level`` and
        ``indices`` (:func:`sobol_indices`); or, if some case failed or
        lacks the metric, ``error`` naming them and ``failed_cases``.
    """
    if spec.design == "random":
        return None
    outputs, failed = _outputs(spec, cases, table)
    head = {
        "design": spec.design,
        "metric": spec.metric,
        "base_samples": spec.samples,
        "cases": len(outputs),
        "confidence_level": CONFIDENCE,
    }
    if failed:
        shown = ", ".join(map(str, failed[:NAMED])) + (", ..." * (len(failed) > NAMED))
        reason = (
            f"not analysed: {len(failed)} of {len(outputs)} cases failed or have "
            f"no {spec.metric} (cases {shown}); Sobol' indices need every sample "
            "of the design: narrow the ranges that make them fail and run again"
        )
        return {**head, "error": reason, "failed_cases": failed}
    names = [name for name, _, _ in _components(spec.axes)]
    indices = sobol_indices(names, _bounds(spec), np.array(outputs), spec.seed)
    return {**head, "indices": indices}


def write_sensitivity_csv(result: dict[str, Any], path: str | Path) -> Path:
    """The indices as CSV: ``input,S1,S1_conf,ST,ST_conf`` (one row per input)."""
    path = Path(path)
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, ["input", "S1", "S1_conf", "ST", "ST_conf"])
        writer.writeheader()
        writer.writerows(result["indices"])
    return path
