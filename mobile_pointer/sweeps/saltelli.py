"""Saltelli's sample and the Sobol' indices it estimates (SALib), first and total.

``saltelli_sample`` draws ``N (D + 2)`` points (``SALib.sample.sobol``,
no second order); ``sobol_indices`` estimates each input's first-order
index S1 (the share of the metric's variance it explains alone) and total
index ST (alone and with the others) with bootstrap half-widths at
``CONFIDENCE``. The sweep's design around them is
:mod:`~mobile_pointer.sweeps.sensitivity`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["CONFIDENCE", "RESAMPLES", "saltelli_sample", "sobol_indices"]

#: Confidence level of the indices' bootstrap intervals.
CONFIDENCE = 0.95
#: Bootstrap resamples of the analysis.
RESAMPLES = 1000


def saltelli_sample(
    bounds: Sequence[Sequence[float]], samples: int, seed: int
) -> np.ndarray:
    """Saltelli's sample over ``bounds``: ``samples * (D + 2)`` rows of D inputs."""
    from SALib.sample import sobol  # type: ignore[import-untyped]

    problem = {"num_vars": len(bounds), "bounds": [list(b) for b in bounds]}
    return np.asarray(
        sobol.sample(problem, samples, calc_second_order=False, seed=seed)
    )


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
