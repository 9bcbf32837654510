"""Values that travel together: one per arm joint.

The bottom of the package, beside :mod:`~mobile_pointer.errors`: every layer
names the pan/tilt pair the same way.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Generic, NamedTuple, TypeVar

__all__ = ["ARM_JOINTS", "Joints", "to_json"]

T = TypeVar("T")


class Joints(NamedTuple, Generic[T]):
    """One value per arm joint (pan = theta_2, tilt = theta_3 of the paper).

    Attributes:
        pan: The pan joint's value.
        tilt: The tilt joint's value.
    """

    pan: T
    tilt: T

    def to_json(self) -> dict[str, Any]:
        """``{"pan": ..., "tilt": ...}``, each value JSON-ready (:func:`to_json`)."""
        return {"pan": to_json(self.pan), "tilt": to_json(self.tilt)}


#: The arm joints' names, in order.
ARM_JOINTS: tuple[str, str] = Joints._fields


def to_json(value: Any) -> Any:
    """A value as JSON data.

    ``to_json()`` if it has one, a dataclass field by field, tuples as
    lists, everything else as it is.
    """
    if hasattr(value, "to_json"):
        return value.to_json()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {
            f.name: to_json(getattr(value, f.name)) for f in dataclasses.fields(value)
        }
    if isinstance(value, (list, tuple)):
        return [to_json(item) for item in value]
    if isinstance(value, dict):
        return {key: to_json(item) for key, item in value.items()}
    return value
