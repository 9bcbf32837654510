"""Keys of a configuration file: one bound per key, which checks and explains.

A section of a scenario, a robot config or a sweep file is a frozen
dataclass whose fields carry a :class:`Spec` in their metadata (:func:`key`).
The spec converts the TOML value, checks it, and writes the "expected ..."
part of the error message from the same numbers, so a range is written
once. :func:`resolve_section` puts a parsed table into a section, naming the
dotted key of the first bad value; :func:`leaf_keys` lists every key of a
section tree with its spec and default.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

from .errors import InvalidInputError, abbreviate

__all__ = [
    "Bound",
    "Choice",
    "Flag",
    "Integer",
    "Names",
    "NumberTable",
    "OptionalReal",
    "Real",
    "Reals",
    "Rows",
    "Spec",
    "Text",
    "key",
    "key_text",
    "leaf_keys",
    "resolve_section",
]

S = TypeVar("S")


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


@dataclass(frozen=True)
class Integer(Spec):
    """One whole number within a :class:`Bound` (a TOML integer)."""

    bound: Bound

    def describe(self) -> str:  # noqa: D102
        return f"an integer {self.bound.describe()}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if isinstance(value, bool) or not isinstance(value, int):
            return None, "not an integer" if _number(value) is not None else (
                "not a number"
            )
        if not self.bound.holds(float(value)):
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
class Flag(Spec):
    """``true`` or ``false``."""

    def describe(self) -> str:  # noqa: D102
        return "true or false"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if not isinstance(value, bool):
            return None, "not true or false"
        return value, ""


@dataclass(frozen=True)
class Names(Spec):
    """A list of names (strings), of one of the allowed counts."""

    what: str
    counts: tuple[int, ...]

    def describe(self) -> str:  # noqa: D102
        counts = " or ".join(str(c) for c in self.counts)
        return f"a list of {counts} {self.what}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if not isinstance(value, Sequence) or isinstance(value, str):
            return None, "not a list"
        if len(value) not in self.counts:
            return None, f"{len(value)} names"
        if not all(isinstance(v, str) and v for v in value):
            return None, "not all non-empty strings"
        return tuple(value), ""


@dataclass(frozen=True)
class NumberTable(Spec):
    """A table of names, each with a number within a :class:`Bound`."""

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
        return dict(sorted(out.items())), ""


def key(default: Any, spec: Spec, doc: str = "") -> Any:
    """A dataclass field that is a key of a configuration file.

    Args:
        default: The paper's value (immutable: tuples for lists).
        spec: How a given value is converted and checked.
        doc: One line for the reference (unit and meaning).

    Returns:
        The ``dataclasses.field``.
    """
    return field(default=default, metadata={"spec": spec, "doc": doc})


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def key_text(name: str) -> str:
    """A key as TOML writes it: quoted unless bare (``"gains.pan"`` is one key)."""
    if _BARE_KEY.fullmatch(name):
        return name
    text = json.dumps(name)
    return text if len(text) <= 60 else f'{text[:40]}..." ({len(name)} characters)'


def _section_fields(section: Any) -> dict[str, dataclasses.Field[Any]]:
    return {
        f.name: f for f in dataclasses.fields(section) if f.init and f.name != "source"
    }


def resolve_section(
    default: S,
    table: Mapping[str, Any],
    prefix: str = "",
    error: type[InvalidInputError] = InvalidInputError,
) -> S:
    """``default`` (a section dataclass) with the keys of ``table`` put in.

    Args:
        default: The section with every default.
        table: Parsed keys and values (sub-tables for sub-sections).
        prefix: The dotted name of the section, for messages (``"gains."``).
        error: The error to raise.

    Raises:
        InvalidInputError: Of type ``error``, for an unknown key, a wrong type
            or a bad value, naming the dotted key and the valid values.
    """
    known = _section_fields(default)
    changes: dict[str, Any] = {}
    for name, value in table.items():
        dotted = f"{prefix}{key_text(name)}"
        spec_field = known.get(name)
        if spec_field is None:
            raise error(
                dotted,
                value,
                f"a known key; valid here: {sorted(known)}",
                "unknown key",
            )
        spec: Spec | None = spec_field.metadata.get("spec")
        if spec is None:  # a sub-section
            if not isinstance(value, Mapping):
                keys = sorted(_section_fields(getattr(default, name)))
                raise error(dotted, value, f"a table of keys {keys}")
            changes[name] = resolve_section(
                getattr(default, name), value, f"{dotted}.", error
            )
            continue
        converted, reason = spec.convert(value)
        if reason:
            raise error(dotted, value, spec.describe(), reason)
        changes[name] = converted
    return dataclasses.replace(default, **changes)  # type: ignore[type-var]


def leaf_keys(section: Any, prefix: str = "") -> dict[str, tuple[Spec, Any]]:
    """Every key of a section tree: dotted name -> (spec, default value)."""
    out: dict[str, tuple[Spec, Any]] = {}
    for name, spec_field in _section_fields(section).items():
        spec = spec_field.metadata.get("spec")
        value = getattr(section, name)
        if spec is None:
            out.update(leaf_keys(value, f"{prefix}{name}."))
        else:
            out[f"{prefix}{name}"] = (spec, value)
    return out
