"""Axis labels of sweep figures: a scenario key's name and unit, from its spec.

A sweep's inputs are dotted scenario keys, one column per component
(``arm.initial_position[0]``). The unit is the one of the key's
:class:`~mobile_pointer.keys.Bound` and the name comes from the key's doc
line (both in :mod:`mobile_pointer.scenario.schema` and
:mod:`~mobile_pointer.scenario.conditions`), so no second table of units is
kept here.
"""

from __future__ import annotations

import dataclasses
import re
from typing import Any

from ..keys import Bound, Integer, NumberTable, OptionalReal, Real, Reals, Spec
from ..scenario import Scenario
from ..values import ARM_JOINTS

__all__ = ["KeyLabel", "key_label"]

_COMPONENT = re.compile(r"^(?P<key>.+)\[(?P<index>\d+)\]$")
_BRACKETS = re.compile(r"\s*\[[^\]]*\]")


@dataclasses.dataclass(frozen=True)
class KeyLabel:
    """How a figure names one input column.

    Attributes:
        column: The column (the dotted key, ``[k]`` for a component).
        name: Readable name (``"pan admissible error rate"``).
        unit: SI unit from the key's bound (may be empty: a ratio, a choice).
    """

    column: str
    name: str
    unit: str

    @property
    def short(self) -> str:
        """Name and unit: ``pan admissible error rate [rad/s]``."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    @property
    def axis(self) -> str:
        """An axis label: :attr:`short`, then the column on a second line."""
        return (
            self.short if self.short == self.column else f"{self.short}\n{self.column}"
        )


def _field(key: str) -> dataclasses.Field[Any] | None:
    """The dataclass field of a dotted scenario key, or None if there is none."""
    node: Any = Scenario()
    found: dataclasses.Field[Any] | None = None
    for part in key.split("."):
        if found is not None or not dataclasses.is_dataclass(node):
            return None  # a part below a key, or below a non-section
        fields = {f.name: f for f in dataclasses.fields(node)}
        if part not in fields:
            return None
        if "spec" in fields[part].metadata:
            found = fields[part]
        else:
            node = getattr(node, part)
    return found


def _bound(spec: Spec, index: int | None) -> Bound | None:
    if isinstance(spec, (Real, Integer, OptionalReal, NumberTable)):
        return spec.bound
    if isinstance(spec, Reals):
        if isinstance(spec.bounds, tuple):
            k = index or 0
            return spec.bounds[k] if k < len(spec.bounds) else None
        return spec.bounds
    return None


def key_label(column: str) -> KeyLabel:
    """The readable name and unit of an input column of a sweep table.

    Args:
        column: A dotted scenario key, with ``[k]`` for component k of a
            vector key (``"arm.initial_position[1]"``).

    Returns:
        The label; a column that is no scenario key keeps its text as name.
    """
    match = _COMPONENT.match(column)
    key, index = (match["key"], int(match["index"])) if match else (column, None)
    field = _field(key)
    if field is None:
        return KeyLabel(column, column, "")
    spec: Spec = field.metadata["spec"]
    doc = str(field.metadata.get("doc", ""))
    name = _BRACKETS.sub("", doc.split(";")[0]).strip()
    words = field.name.replace("_", " ")
    if len(name.split()) < 2:  # "std", "r", "t_f": say which key
        name = words if name in words.split() else f"{words} {name}".strip()
    elif not any(len(w) > 2 and w in name for w in words.split()):
        name = f"{words}: {name}"  # "latency: measurement to applied torque"
    parent = key.split(".")[-2] if "." in key else ""
    if parent in ARM_JOINTS:
        name = f"{parent} {name}"
    names = spec.names if isinstance(spec, Reals) else ()
    if index is not None and index < len(names):
        joined = " and ".join(names)
        if joined in name:
            name = name.replace(joined, names[index])
        else:
            name = f"{name} ({names[index]})"
    bound = _bound(spec, index)
    return KeyLabel(column, name, bound.unit if bound is not None else "")
