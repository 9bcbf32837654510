"""Scenario keys: one bound per key, which both checks and explains a value.

A section of a scenario is a frozen dataclass whose fields carry a
:class:`Spec` in their metadata (:func:`key`). The spec converts the TOML
value, checks it, and writes the "expected ..." part of the error message
from the same numbers, so a range is written once.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import abbreviate

__all__ = ["Bound", "Choice", "Real", "Reals", "Rows", "Spec", "Text", "key"]


@dataclass(frozen=True)
class Bound:
    """A closed range ``[low, high]`` for one number, with its unit.

    Attributes:
        low: Smallest value (of the magnitude, if ``magnitude``).
        high: Largest value (likewise).
        unit: SI unit, for messages (``"m"``, ``"rad/s"``; may be empty).
        magnitude: Bound ``|x|`` instead of ``x``.
        zero: Also accept exactly 0 (with ``magnitude``: ``0 or low <= |x|``).
    """

    low: float
    high: float
    unit: str = ""
    magnitude: bool = False
    zero: bool = False

    def holds(self, x: float) -> bool:
        """Whether x is inside the range (NaN never is)."""
        if self.zero and x == 0.0:
            return True
        y = abs(x) if self.magnitude else x
        return self.low <= y <= self.high

    def describe(self) -> str:
        """The range in words, e.g. ``in [0.01, 3600] s``."""
        unit = f" {self.unit}" if self.unit else ""
        if self.magnitude and self.low == 0.0:
            return f"within +-{self.high:g}{unit}"
        if self.magnitude:
            text = f"{self.low:g} <= |value| <= {self.high:g}{unit}"
        else:
            text = f"in [{self.low:g}, {self.high:g}]{unit}"
        return f"0 or {text}" if self.zero else text


def _number(value: Any) -> float | None:
    """A TOML number as a float, or None if it is not one (or overflows)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        return float(value)
    except OverflowError:  # an integer beyond the float range
        return math.inf if value > 0 else -math.inf


class Spec:
    """How one key's value is converted, checked and described."""

    def describe(self) -> str:
        """The valid values in words (the error message's "expected ...")."""
        raise NotImplementedError

    def convert(self, value: Any) -> tuple[Any, str]:
        """``(converted value, "")``, or ``(None, reason)`` if it is invalid."""
        raise NotImplementedError


@dataclass(frozen=True)
class Real(Spec):
    """One number within a :class:`Bound`."""

    bound: Bound

    def describe(self) -> str:  # noqa: D102
        return f"a number {self.bound.describe()}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        number = _number(value)
        if number is None:
            return None, "not a number"
        if not self.bound.holds(number):
            return None, "out of range"
        return number, ""


@dataclass(frozen=True)
class Reals(Spec):
    """A list of numbers: a fixed count with named components, or any count.

    Attributes:
        bounds: One bound for every element, or one per component.
        names: Component names (fixes the count), e.g. ``("pan", "tilt")``.
        at_least: Fewest elements when the count is free.
        rule: What else the list must satisfy, for messages (may be empty).
    """

    bounds: Bound | tuple[Bound, ...]
    names: tuple[str, ...] = ()
    at_least: int = 0
    rule: str = ""

    def _bound(self, k: int) -> Bound:
        return self.bounds[k] if isinstance(self.bounds, tuple) else self.bounds

    def describe(self) -> str:  # noqa: D102
        if not self.names:
            text = f"a list of at least {self.at_least} numbers, each " + (
                self._bound(0).describe()
            )
            return f"{text}, {self.rule}" if self.rule else text
        count = f"{len(self.names)} numbers ({', '.join(self.names)})"
        if isinstance(self.bounds, tuple):
            parts = [
                f"{n} {b.describe()}"
                for n, b in zip(self.names, self.bounds, strict=True)
            ]
            return f"{count}: {', '.join(parts)}"
        return f"{count}, each {self.bounds.describe()}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if not isinstance(value, Sequence) or isinstance(value, str):
            return None, "not a list"
        if self.names and len(value) != len(self.names):
            return None, f"{len(value)} numbers"
        if len(value) < self.at_least:
            return None, f"{len(value)} numbers"
        out = []
        for k, item in enumerate(value):
            number = _number(item)
            if number is None:
                return None, f"element {k} is not a number"
            if not self._bound(k).holds(number):
                name = self.names[k] if self.names else f"element {k}"
                return None, f"{name} = {abbreviate(item, 40)} is out of range"
            out.append(number)
        return tuple(out), ""


@dataclass(frozen=True)
class Choice(Spec):
    """One of a fixed set of strings."""

    options: tuple[str, ...]

    def describe(self) -> str:  # noqa: D102
        return f"one of {', '.join(repr(o) for o in self.options)}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if not isinstance(value, str):
            return None, "not a string"
        if value not in self.options:
            return None, "unknown choice"
        return value, ""


@dataclass(frozen=True)
class Text(Spec):
    """A string of at most ``most`` characters (a name or a file path)."""

    what: str
    most: int = 4096

    def describe(self) -> str:  # noqa: D102
        return f"{self.what} (a string of at most {self.most} characters)"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if not isinstance(value, str):
            return None, "not a string"
        if len(value) > self.most or "\0" in value:
            return None, "too long"
        return value, ""


@dataclass(frozen=True)
class Rows(Spec):
    """A list of rows of named numbers, e.g. waypoints ``[[t, x, y, z], ...]``.

    Attributes:
        names: The columns of a row.
        bounds: One bound per column.
        at_most: Most rows accepted.
        rule: What else the rows must satisfy, for messages (may be empty).
    """

    names: tuple[str, ...]
    bounds: tuple[Bound, ...]
    at_most: int = 10_000
    rule: str = ""

    def describe(self) -> str:  # noqa: D102
        columns = ", ".join(
            f"{n} {b.describe()}" for n, b in zip(self.names, self.bounds, strict=True)
        )
        header = ", ".join(self.names)
        text = f"a list of at most {self.at_most} rows [{header}]: {columns}"
        return f"{text}; {self.rule}" if self.rule else text

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if not isinstance(value, Sequence) or isinstance(value, str):
            return None, "not a list"
        if len(value) > self.at_most:
            return None, f"{len(value)} rows"
        row_spec = Reals(self.bounds, self.names)
        rows = []
        for k, row in enumerate(value):
            converted, reason = row_spec.convert(row)
            if reason:
                return None, f"row {k}: {reason}"
            rows.append(converted)
        return tuple(rows), ""


def key(default: Any, spec: Spec, doc: str = "") -> Any:
    """A dataclass field that is a scenario key.

    Args:
        default: The paper's value (immutable: tuples for lists).
        spec: How a given value is converted and checked.
        doc: One line for the reference (unit and meaning).

    Returns:
        The ``dataclasses.field``.
    """
    return field(default=default, metadata={"spec": spec, "doc": doc})
