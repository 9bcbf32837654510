"""Specs of words: a choice, names, text, a flag, a structure checked elsewhere."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .spec import Spec

__all__ = ["Choice", "Choices", "Flag", "Names", "Structured", "Text"]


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
    """A string of at most ``most`` characters (a name or a file path).

    Attributes:
        what: What the string is, for messages.
        most: Longest string accepted.
        empty: Whether the empty string is accepted (a path left unset).
    """

    what: str
    most: int = 4096
    empty: bool = True

    def describe(self) -> str:  # noqa: D102
        size = "a non-empty string" if not self.empty else "a string"
        return f"{self.what} ({size} of at most {self.most} characters)"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if not isinstance(value, str):
            return None, "not a string"
        if not value and not self.empty:
            return None, "empty"
        if len(value) > self.most or "\0" in value:
            return None, "too long"
        return value, ""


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
class Choices(Spec):
    """One choice or a non-empty list of them (strings of a fixed set)."""

    options: tuple[str, ...]

    def describe(self) -> str:  # noqa: D102
        return f"one or a list of {', '.join(repr(o) for o in self.options)}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        values = [value] if isinstance(value, str) else value
        if not isinstance(values, list) or not values:
            return None, "not a choice or a list of them"
        if not all(isinstance(v, str) and v in self.options for v in values):
            return None, "unknown choice"
        return tuple(values), ""


@dataclass(frozen=True)
class Structured(Spec):
    """A value whose structure the reader checks itself (it is named here)."""

    what: str

    def describe(self) -> str:  # noqa: D102
        return self.what

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        return value, ""
