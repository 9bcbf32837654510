"""Dotted scenario keys (``"gains.pan.e_max"``) in nested tables."""

from __future__ import annotations

import copy
from typing import Any

__all__ = ["get_dotted", "set_dotted", "set_many"]


def get_dotted(data: dict[str, Any], key: str) -> tuple[bool, Any]:
    """``(True, value)`` at a dotted key, or ``(False, what is valid there)``."""
    node: Any = data
    for depth, part in enumerate(key.split(".")):
        if not isinstance(node, dict) or part not in node:
            where = ".".join(key.split(".")[:depth]) or "the scenario"
            valid = sorted(node) if isinstance(node, dict) else []
            return False, f"valid in {where}: {valid}"
        node = node[part]
    return True, node


def set_dotted(data: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    """A deep copy of ``data`` with the dotted key set to ``value``."""
    return set_many(data, {key: value})


def set_many(data: dict[str, Any], values: dict[str, Any]) -> dict[str, Any]:
    """A deep copy of ``data`` (one) with each dotted key set to its value."""
    out = copy.deepcopy(data)
    for key, value in values.items():
        node = out
        *parents, last = key.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[last] = value
    return out
