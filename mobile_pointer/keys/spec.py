"""A key's spec: converts a value, checks it, says what is valid; a range."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

__all__ = ["Bound", "Spec", "number"]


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


def number(value: Any) -> float | None:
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
