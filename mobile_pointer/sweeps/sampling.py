"""Draws of a sweep's random axes: pseudo-random per axis, or one qmc design.

``uniform``, ``normal`` and ``choice`` axes draw from one NumPy generator
seeded with ``seed``, axis after axis, sample after sample (so a sweep file
without quasi-random axes draws what it always drew).

``sobol`` and ``latin_hypercube`` axes are the dimensions of one design (a
Sobol' sequence's balance is a property of the whole point set): together
they form one :mod:`scipy.stats.qmc` design of ``d`` = their component
count, in file order, ``qmc.Sobol(d, scramble=True, seed=seed)`` (``samples``
a power of 2, refused otherwise) or ``qmc.LatinHypercube(d, seed=seed)``,
each unit coordinate ``u`` mapped to ``low + u * (high - low)``. Every grid
point uses the same points.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .axes import Axis

__all__ = ["draw", "qmc_design", "unit_design"]


def draw(axis: Axis, rng: np.random.Generator) -> Any:
    """One pseudo-random value of a ``uniform``, ``normal`` or ``choice`` axis."""
    if axis.kind == "choice":
        return axis.data[int(rng.integers(len(axis.data)))]
    first, second = (np.asarray(v, dtype=float) for v in axis.data)
    if axis.kind == "uniform":
        value = rng.uniform(first, second)
    else:
        value = rng.normal(first, second)
    return np.asarray(value).tolist()


def _ranges(axes: tuple[Axis, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Lows and highs of every component of the axes, in order."""
    lows = np.concatenate([np.atleast_1d(np.asarray(a.data[0], float)) for a in axes])
    highs = np.concatenate([np.atleast_1d(np.asarray(a.data[1], float)) for a in axes])
    return lows, highs


def unit_design(kind: str, dimensions: int, samples: int, seed: int) -> np.ndarray:
    """The design's points in the unit cube, ``(samples, dimensions)``.

    Args:
        kind: ``"sobol"`` (scrambled, ``samples`` a power of 2) or
            ``"latin_hypercube"``.
        dimensions: Components of every quasi-random axis together.
        samples: Points.
        seed: The sweep's seed.
    """
    from scipy.stats import qmc

    engine: qmc.QMCEngine
    if kind == "sobol":
        engine = qmc.Sobol(d=dimensions, scramble=True, seed=seed)
    else:
        engine = qmc.LatinHypercube(d=dimensions, seed=seed)
    return np.asarray(engine.random(samples))


def qmc_design(axes: tuple[Axis, ...], samples: int, seed: int) -> list[dict[str, Any]]:
    """Each sample's values of the quasi-random axes (one joint design).

    Args:
        axes: The quasi-random axes (all of one kind), in file order.
        samples: Points of the design.
        seed: The sweep's seed.

    Returns:
        ``samples`` mappings key -> value (a list for a vector key).
    """
    if not axes:
        return [{} for _ in range(samples)]
    lows, highs = _ranges(axes)
    points = lows + unit_design(axes[0].kind, lows.size, samples, seed) * (highs - lows)
    out: list[dict[str, Any]] = []
    for row in points:
        values: dict[str, Any] = {}
        start = 0
        for axis in axes:
            vector = isinstance(axis.data[0], list)
            size = len(axis.data[0]) if vector else 1
            part = row[start : start + size].tolist()
            values[axis.key] = part if vector else part[0]
            start += size
        out.append(values)
    return out
