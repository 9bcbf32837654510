"""The axes of a sweep file (``[[axis]]``): a grid, random or quasi-random draws.

An axis gives one scenario key its values: a grid (``values``), pseudo-random
draws (``uniform``, ``normal``, ``choice``) or a quasi-random design
(``sobol``, ``latin_hypercube``: ``[low, high]`` like ``uniform``, the points
of one :mod:`scipy.stats.qmc` design shared by every quasi-random axis of the
sweep, see :mod:`~mobile_pointer.sweeps.sampling`). Each axis is checked
here, naming the sweep file's key (``axis[1].uniform``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..errors import InvalidInputError, SweepFileError
from ..keys import Bound, Integer, Spec
from ..scenario import get_dotted, resolve_scenario, set_dotted

__all__ = [
    "AXIS_KINDS",
    "MAX_CASES",
    "QMC_KINDS",
    "SAMPLES",
    "SOBOL_SAMPLES",
    "Axis",
    "PowerOfTwo",
    "check_axes",
    "parse_axis",
]

#: Quasi-random axes: ``[low, high]``, one joint design (``sampling``).
QMC_KINDS = ("sobol", "latin_hypercube")
#: How an axis gives its values: a grid (``values``) or draws.
AXIS_KINDS = ("values", "uniform", "normal", "choice", *QMC_KINDS)
#: Axes given as ranges ``[lows, highs]``.
RANGE_KINDS = ("uniform", *QMC_KINDS)
#: Most cases one sweep may hold: each case is resolved and named before any
#: runs (about 2 ms and 7 kB each here: 100 000 take 3 minutes and 0.7 GB).
MAX_CASES = 100_000


@dataclass(frozen=True)
class PowerOfTwo(Spec):
    """A whole number of :attr:`integer` that is a power of 2 (Sobol' points).

    A Sobol' sequence is balanced only over ``2**m`` points: its first
    ``2**m`` points put exactly one in each of ``2**m`` elementary boxes;
    other counts lose that and SciPy warns.
    """

    integer: Integer

    def describe(self) -> str:  # noqa: D102
        text = self.integer.describe().replace("an integer", "a power of 2")
        return f"{text} (a Sobol' sequence is balanced at 2**m points)"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        converted, reason = self.integer.convert(value)
        if reason:
            return None, reason
        if converted & (converted - 1):
            return None, f"not a power of 2 (try {1 << (converted.bit_length() - 1)})"
        return converted, ""


#: ``samples``: draws per grid point (a sensitivity design: base samples).
SAMPLES = Integer(Bound(1, MAX_CASES))
#: ``samples`` with a ``sobol`` axis or a ``saltelli`` design.
SOBOL_SAMPLES = PowerOfTwo(SAMPLES)


@dataclass(frozen=True)
class Axis:
    """One axis of a sweep.

    Attributes:
        key: The scenario key, dotted (``"controller.rate"``).
        kind: One of ``AXIS_KINDS``.
        data: ``values``/``choice``: the values; ``uniform``, ``sobol``,
            ``latin_hypercube``: ``(lows, highs)``; ``normal``: ``(means,
            standard deviations)``.
    """

    key: str
    kind: str
    data: tuple[Any, ...]

    random = property(lambda self: self.kind != "values", doc="Drawn per sample.")
    quasi = property(lambda self: self.kind in QMC_KINDS, doc="Of the qmc design.")


def _pair(axis: dict[str, Any], kind: str, where: str, shape: Any) -> tuple[Any, Any]:
    """``[lows, highs]`` (a range) or ``[means, stds]`` (normal), checked."""
    pair = axis[kind]
    names = "low, high" if kind in RANGE_KINDS else "mean, std"
    size = len(shape) if isinstance(shape, list) else 0
    want = f"[{names}], each a list of {size} numbers" if size else f"[{names}]"
    parts = [p if size else [p] for p in pair] if isinstance(pair, list) else []
    if len(parts) != 2 or not all(
        isinstance(p, list)
        and len(p) == max(size, 1)
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in p)
        for p in parts
    ):
        raise SweepFileError(where, pair, want)
    lows, highs = parts
    if kind in RANGE_KINDS and any(lo > hi for lo, hi in zip(lows, highs, strict=True)):
        raise SweepFileError(where, pair, "low <= high in each component", "low > high")
    if kind == "normal" and any(s < 0 for s in highs):
        raise SweepFileError(where, pair, "standard deviations >= 0")
    return pair[0], pair[1]


def parse_axis(index: int, axis: Any, base: dict[str, Any]) -> Axis:
    """The ``index``-th ``[[axis]]`` table, checked against the base scenario."""
    where = f"axis[{index}]"
    if not isinstance(axis, dict):
        raise SweepFileError(
            where, axis, "a table with `key` and one of " + ", ".join(AXIS_KINDS)
        )
    unknown = sorted(set(axis) - {"key", *AXIS_KINDS})
    if unknown:
        raise SweepFileError(
            f"{where}.{unknown[0]}",
            axis[unknown[0]],
            f"a known key; valid here: {['key', *AXIS_KINDS]}",
            "unknown key",
        )
    key = axis.get("key")
    kinds = [k for k in AXIS_KINDS if k in axis]
    if not isinstance(key, str) or not key:
        raise SweepFileError(
            f"{where}.key", key, "a dotted scenario key, e.g. 'controller.rate'"
        )
    if len(kinds) != 1:
        raise SweepFileError(where, sorted(axis), f"exactly one of {list(AXIS_KINDS)}")
    found, shape = get_dotted(base, key)
    if not found or isinstance(shape, dict):
        raise SweepFileError(
            f"{where}.key", key, f"a scenario key (not a table); {shape}", "no such key"
        )
    kind = kinds[0]
    if kind in ("values", "choice"):
        values = axis[kind]
        if not isinstance(values, list) or not values:
            raise SweepFileError(
                f"{where}.{kind}", values, "a non-empty list of values"
            )
        return Axis(key, kind, tuple(values))
    return Axis(key, kind, _pair(axis, kind, f"{where}.{kind}", shape))


def _check_value(
    base: dict[str, Any], source: str | None, key: str, value: Any, where: str
) -> None:
    """Resolve the base with ``key = value``; a bad value is named by ``where``."""
    try:
        resolve_scenario(set_dotted(base, key, value), source)
    except InvalidInputError as exc:
        raise SweepFileError(
            where, value, exc.valid, f"{exc.name}: {exc.detail}".rstrip(": ")
        ) from None


def check_axes(
    axes: tuple[Axis, ...], base: dict[str, Any], source: str | None
) -> None:
    """Resolve one case per value (range ends, mean), the other axes at their first.

    Keys that depend on each other (``controller.latency`` needs
    ``controller.rate > 0``) are so checked together. Every quasi-random
    axis must be of one kind (they form one design).
    """
    quasi = [(i, a) for i, a in enumerate(axes) if a.quasi]
    for i, axis in quasi[1:]:
        first, other = quasi[0]
        if axis.kind != other.kind:
            raise SweepFileError(
                f"axis[{i}].{axis.kind}",
                list(axis.data),
                f"a {other.kind} range like axis[{first}] (every quasi-random "
                "axis of a sweep is a dimension of one design)",
                f"{other.kind} and {axis.kind} axes in one sweep",
            )
    for i, axis in enumerate(axes):
        data = base
        for other in axes[:i] + axes[i + 1 :]:
            data = set_dotted(data, other.key, other.data[0])
        ends = axis.data if axis.kind != "normal" else axis.data[:1]
        for j, value in enumerate(ends):
            _check_value(data, source, axis.key, value, f"axis[{i}].{axis.kind}[{j}]")
    keys = [a.key for a in axes]
    for i, name in enumerate(keys):
        if name in keys[:i]:
            raise SweepFileError(f"axis[{i}].key", name, "a key no other axis varies")
