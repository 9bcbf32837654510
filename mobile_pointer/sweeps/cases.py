"""Cases of a sweep: the base scenario with each axis' dotted key set.

A case is named by the SHA-256 of the canonical JSON of its *resolved*
scenario (every default filled, numbers as the scenario stores them) and its
gain set, so ``rate = 100`` and ``rate = 100.0`` are one case, and a restarted
sweep recognises the cases it has already stored.

Cases are made lazily (:func:`iter_cases`), one at a time as the engine
dispatches them: a resolved case is about 7 kB, so a sweep keeps of each
case only what its summary needs, its id and place (:class:`CaseLedger`,
about 0.2 kB a case).
"""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..scenario import get_dotted, resolve_scenario, set_many
from .sampling import draw, qmc_design
from .spec import Axis, SweepSpec

__all__ = [
    "PROGRESS_CASES",
    "Case",
    "CaseLedger",
    "case_id",
    "case_scenario",
    "case_settings",
    "expand_cases",
    "flat_inputs",
    "iter_cases",
]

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


@dataclass
class CaseLedger:
    """What a sweep keeps of its cases once they are made: ids and places.

    Attributes:
        ids: Each case's id, in the sweep's order (a repeated id is a
            duplicate case: the same resolved scenario and gain set).
        index: Each distinct id's first place in the sweep.
        inputs: The input columns (:func:`flat_inputs`) of the first case.
    """

    ids: list[str] = field(default_factory=list)
    index: dict[str, int] = field(default_factory=dict)
    inputs: list[str] = field(default_factory=list)

    def record(self, case: Case) -> bool:
        """Note a case; whether it is the first of its id."""
        if not self.ids:
            self.inputs = list(case.inputs)
        self.ids.append(case.id)
        if case.id in self.index:
            return False
        self.index[case.id] = case.index
        return True

    @classmethod
    def of(cls, cases: Iterable[Case]) -> CaseLedger:
        """The ledger of cases already made (a list of them)."""
        ledger = cls()
        for case in cases:
            ledger.record(case)
        return ledger

    @property
    def duplicates(self) -> int:
        """Cases whose id an earlier case has."""
        return len(self.ids) - len(self.index)


def case_settings(spec: SweepSpec) -> Iterator[dict[str, Any]]:
    """Each case's axis values: grid points in order, ``samples`` draws each.

    A sensitivity design gives its own sample (no grid axes). The values are
    the same each time (the seed fixes the draws).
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


def case_scenario(
    spec: SweepSpec, settings: dict[str, Any]
) -> tuple[dict[str, Any], str]:
    """The base with the settings put in, resolved; and why not, if it fails.

    Returns:
        The resolved scenario as nested tables and "", or the unresolved
        mapping and the error (a random draw out of range).
    """
    data = set_many(spec.base, settings)
    try:
        return resolve_scenario(data, spec.source).as_dict(), ""
    except InvalidInputError as exc:
        return data, f"{type(exc).__name__}: {exc}"


def iter_cases(
    spec: SweepSpec, progress: Callable[[int], None] | None = None
) -> Iterator[Case]:
    """Each case of a sweep, made when asked for, in a reproducible order.

    Gain sets vary fastest: each gain set runs on the same draws. A case
    whose values do not resolve carries the reason in ``error``.

    Args:
        spec: The sweep.
        progress: Called with the number of cases made so far, every
            ``PROGRESS_CASES`` cases.
    """
    made = 0
    for settings in case_settings(spec):
        data, error = case_scenario(spec, settings)
        inputs = flat_inputs(spec.axes, data)
        for gains in spec.gains:
            if progress is not None and made and made % PROGRESS_CASES == 0:
                progress(made)
            yield Case(
                made, case_id(data, gains, spec.gains_only), gains, data, inputs, error
            )
            made += 1


def expand_cases(
    spec: SweepSpec, progress: Callable[[int], None] | None = None
) -> list[Case]:
    """Every case of a sweep at once, as :func:`iter_cases` makes them.

    For studies small enough to hold (the tests, a sensitivity analysis);
    the engine takes the lazy :func:`iter_cases`.
    """
    return list(iter_cases(spec, progress))
