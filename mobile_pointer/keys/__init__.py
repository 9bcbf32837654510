"""Keys of a configuration file: one bound per key, which checks and explains.

A section of a scenario, a robot config or a sweep file is a frozen
dataclass whose fields carry a :class:`Spec` in their metadata (:func:`key`).
The spec converts the TOML value, checks it, and writes the "expected ..."
part of the error message from the same numbers, so a range is written
once. :func:`resolve_section` puts a parsed table into a section, naming the
dotted key of the first bad value; :func:`leaf_keys` lists every key of a
section tree with its spec and default.
"""

from .names import Choice, Choices, Flag, Names, Structured, Text
from .numbers import Integer, NumberTable, OptionalReal, Real, Reals, Rows
from .sections import key, key_text, leaf_keys, resolve_section
from .spec import Bound, Spec

__all__ = [
    "Bound",
    "Choice",
    "Choices",
    "Flag",
    "Integer",
    "Names",
    "NumberTable",
    "OptionalReal",
    "Real",
    "Reals",
    "Rows",
    "Spec",
    "Structured",
    "Text",
    "key",
    "key_text",
    "leaf_keys",
    "resolve_section",
]
