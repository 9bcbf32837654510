"""Sections of keys: a dataclass per table, resolved from TOML, listed by key."""

from __future__ import annotations

import dataclasses
import json
import re
from collections.abc import Mapping
from dataclasses import field
from typing import Any, TypeVar

from ..errors import InvalidInputError
from .spec import Spec

__all__ = ["key", "key_text", "leaf_keys", "resolve_section"]

S = TypeVar("S")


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
