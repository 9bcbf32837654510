"""Morris screening of a metric over the uniform axes (SALib's elementary effects).

``design = "morris"`` with ``samples = r`` trajectories and ``levels = p``
(even, 4 by default) samples the ``uniform`` axes with Morris' one-at-a-time
design (``SALib.sample.morris``: ``r (D + 1)`` cases for ``D`` components);
each input moves once per trajectory by ``Delta = p / (2 (p - 1))`` of its
range, so a metric ``c x`` of ``x`` in ``[a, b]`` has the elementary effect
``c (b - a)`` exactly. ``SALib.analyze.morris`` gives per input ``mu_star``
(the mean absolute effect, in the metric's unit over the whole range) with
its bootstrap half-width ``mu_star_conf``, ``mu`` (the mean effect) and
``sigma`` (their spread: non-linearity or interactions). It ranks the inputs
for ``D + 1`` cases a trajectory where Saltelli costs ``N (D + 2)``; it takes
and refuses the axes Saltelli does
(:func:`~mobile_pointer.sweeps.sensitivity.check_design`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["FIELDS", "MIN_TRAJECTORIES", "morris_indices", "morris_sample"]

#: The columns of an input's entry (``sweep_sensitivity.csv``).
FIELDS = ("input", "mu_star", "mu_star_conf", "mu", "sigma")
#: Fewest trajectories: ``sigma`` and the bootstrap need two effects per input.
MIN_TRAJECTORIES = 2


def _problem(
    bounds: Sequence[Sequence[float]], names: Sequence[str] | None = None
) -> dict[str, Any]:
    """SALib's problem (its sampler needs names: ``x1``, ``x2``... if none)."""
    return {
        "num_vars": len(bounds),
        "names": list(names or (f"x{k + 1}" for k in range(len(bounds)))),
        "bounds": [list(map(float, b)) for b in bounds],
    }


def morris_sample(
    bounds: Sequence[Sequence[float]], trajectories: int, levels: int, seed: int
) -> np.ndarray:
    """Morris' sample over ``bounds``: ``trajectories * (D + 1)`` rows of D inputs.

    Args:
        bounds: ``[low, high]`` of each input.
        trajectories: r, at least ``MIN_TRAJECTORIES``.
        levels: p, the grid's levels per input (even).
        seed: Seed of the trajectories.
    """
    from SALib.sample import morris  # type: ignore[import-untyped]

    return np.asarray(
        morris.sample(_problem(bounds), trajectories, num_levels=levels, seed=seed)
    )


def morris_indices(
    names: Sequence[str],
    bounds: Sequence[Sequence[float]],
    sample: np.ndarray,
    outputs: np.ndarray,
    levels: int,
    seed: int,
    resamples: int,
    confidence: float,
) -> list[dict[str, Any]]:
    """Each input's ``mu_star`` (with its confidence half-width), ``mu``, ``sigma``.

    Args:
        names: The inputs.
        bounds: Their ranges (as sampled by :func:`morris_sample`).
        sample: The sample (which input moved is read from it).
        outputs: The metric of each sample row, in the sample's order.
        levels: p, as sampled.
        seed: Seed of the bootstrap.
        resamples: Bootstrap resamples.
        confidence: The level of ``mu_star``'s interval (0.95: 95 %).

    Returns:
        One entry per input, keys ``FIELDS``; effects in the metric's unit
        over each input's whole range.
    """
    from SALib.analyze import morris  # type: ignore[import-untyped]

    found = morris.analyze(
        _problem(bounds, names),
        np.asarray(sample, dtype=float),
        np.asarray(outputs, dtype=float),
        num_resamples=resamples,
        conf_level=confidence,
        num_levels=levels,
        seed=seed,
    )
    return [
        {"input": name, **{k: float(found[k][j]) for k in FIELDS[1:]}}
        for j, name in enumerate(names)
    ]
