"""Specs of numbers: one, a list, rows of them, a table of named ones."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import abbreviate
from .spec import Bound, Spec, number

__all__ = ["Integer", "NumberTable", "OptionalReal", "Real", "Reals", "Rows"]


@dataclass(frozen=True)
class Real(Spec):
    """One number within a :class:`Bound`."""

    bound: Bound

    def describe(self) -> str:  # noqa: D102
        return f"a number {self.bound.describe()}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        converted = number(value)
        if converted is None:
            return None, "not a number"
        if not self.bound.holds(converted):
            return None, "out of range"
        return converted, ""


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
            converted = number(item)
            if converted is None:
                return None, f"element {k} is not a number"
            if not self._bound(k).holds(converted):
                name = self.names[k] if self.names else f"element {k}"
                return None, f"{name} = {abbreviate(item, 40)} is out of range"
            out.append(converted)
        return tuple(out), ""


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


@dataclass(frozen=True)
class Integer(Spec):
    """One whole number within a :class:`Bound` (a TOML integer)."""

    bound: Bound

    def describe(self) -> str:  # noqa: D102
        return f"an integer {self.bound.describe()}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if isinstance(value, bool) or not isinstance(value, int):
            return None, "not an integer" if number(value) is not None else (
                "not a number"
            )
        converted = number(value)  # a 400-digit integer is an infinite float
        if converted is None or not self.bound.holds(converted):
            return None, "out of range"
        return value, ""


@dataclass(frozen=True)
class OptionalReal(Spec):
    """A number within a :class:`Bound`, or nothing (the key left out)."""

    bound: Bound
    unset: str

    def describe(self) -> str:  # noqa: D102
        return f"a number {self.bound.describe()} (left out: {self.unset})"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        return Real(self.bound).convert(value)


@dataclass(frozen=True)
class NumberTable(Spec):
    """A table of names, each with a number within a :class:`Bound`.

    Kept as sorted ``(name, number)`` pairs (immutable, like every key).
    """

    what: str
    bound: Bound

    def describe(self) -> str:  # noqa: D102
        return f"a table of {self.what} = number {self.bound.describe()}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if not isinstance(value, Mapping):
            return None, "not a table"
        out = {}
        for name, item in value.items():
            converted, reason = Real(self.bound).convert(item)
            if reason:
                return None, f"{name} = {abbreviate(item, 40)}: {reason}"
            out[str(name)] = converted
        return tuple(sorted(out.items())), ""
