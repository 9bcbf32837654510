"""Cases of a sweep: the base scenario with each axis' dotted key set.

A case is named by the SHA-256 of the canonical JSON of its *resolved*
scenario (every default filled, numbers as the scenario stores them) and its
gain set, so ``rate = 100`` and ``rate = 100.0`` are one case, and a restarted
sweep recognises the cases it has already stored.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..scenario import get_dotted, resolve_scenario, set_many
from .sampling import draw, qmc_design
from .spec import Axis, SweepSpec

__all__ = ["PROGRESS_CASES", "Case", "case_id", "expand_cases", "flat_inputs"]

#: How often :func:`expand_cases` reports its progress [cases].
PROGRESS_CASES = 5000


def case_id(resolved: dict[str, Any], gains: str, gains_only: bool) -> str:
    """SHA-256 (hex) of the canonical JSON of a resolved scenario and gain set."""
    text = json.dumps(
        {"scenario": resolved, "gains": gains, "gains_only": gains_only},
        sort_keys=True,
        separators=(",", ":"),
    )
    return hashlib.sha256(text.encode()).hexdigest()


def flat_inputs(axes: tuple[Axis, ...], scenario: dict[str, Any]) -> dict[str, Any]:
    """The axes' values in a scenario, one column per component (``key[k]``)."""
    out: dict[str, Any] = {}
    for axis in axes:
        value = get_dotted(scenario, axis.key)[1]
        if isinstance(value, list):
            out.update({f"{axis.key}[{k}]": v for k, v in enumerate(value)})
        else:
            out[axis.key] = value
    return out


@dataclass(frozen=True)
class Case:
    """One case.

    Attributes:
        index: Its place in the sweep (0-based).
        id: :func:`case_id`.
        gains: The gain set.
        scenario: The resolved scenario as nested tables, or the unresolved
            mapping if it does not resolve (then ``error`` says why).
        inputs: The axes' values (:func:`flat_inputs`).
        error: Why the case cannot run (a random draw out of range), or "".
    """

    index: int
    id: str
    gains: str
    scenario: dict[str, Any]
    inputs: dict[str, Any]
    error: str = ""


def _settings(spec: SweepSpec) -> Iterator[dict[str, Any]]:
    """Each case's axis values: grid points in order, ``samples`` draws each.

    A sensitivity design gives its own sample (no grid axes).
    """
    if spec.design != "random":
        from .sensitivity import design_settings

        yield from design_settings(spec)
        return
    rng = np.random.default_rng(spec.seed)
    grid = spec.grid_axes
    pseudo = tuple(a for a in spec.random_axes if not a.quasi)
    count = spec.samples if spec.random_axes else 1
    design = qmc_design(tuple(a for a in spec.axes if a.quasi), count, spec.seed)
    for point in itertools.product(*(a.data for a in grid)):
        values = dict(zip((a.key for a in grid), point, strict=True))
        for sample in range(count):
            drawn = {a.key: draw(a, rng) for a in pseudo}
            yield {**values, **drawn, **design[sample]}


def expand_cases(
    spec: SweepSpec, progress: Callable[[int], None] | None = None
) -> list[Case]:
    """Every case of a sweep, in a reproducible order (the seed fixes the draws).

    Gain sets vary fastest: each gain set runs on the same draws.

    Args:
        spec: The sweep.
        progress: Called with the number of cases expanded so far, every
            ``PROGRESS_CASES`` cases.
    """
    cases: list[Case] = []
    for settings in _settings(spec):
        if progress is not None and cases and len(cases) % PROGRESS_CASES == 0:
            progress(len(cases))
        data = set_many(spec.base, settings)
        error = ""
        try:
            data = resolve_scenario(data, spec.source).as_dict()
        except InvalidInputError as exc:
            error = f"{type(exc).__name__}: {exc}"
        inputs = flat_inputs(spec.axes, data)
        for gains in spec.gains:
            ident = case_id(data, gains, spec.gains_only)
            cases.append(Case(len(cases), ident, gains, data, inputs, error))
    return cases
