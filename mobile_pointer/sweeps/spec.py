"""The sweep file: a base scenario and axes over its dotted keys, checked whole.

Everything is checked before any case runs or any cluster starts: unknown
keys, axes over keys the scenario does not have (one case is resolved per
value or range end, so the scenario's own bounds apply), ranges with
``low > high``, ``samples <= 0`` and a missing base file. The error names the
sweep file's key, e.g. ``axis[1].uniform``.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..control import GAIN_SETS, GainSet
from ..errors import InvalidInputError, ScenarioError, ScenarioFileError, SweepFileError
from ..files import read_toml
from ..keys import Bound, Choices, Flag, Integer, Structured, key, resolve_section
from ..scenario import get_dotted, load_scenario, resolve_scenario, set_dotted

__all__ = [
    "AXIS_KINDS",
    "MAX_CASES",
    "Axis",
    "SweepFile",
    "SweepSpec",
    "load_sweep",
]

#: How an axis gives its values: a grid (``values``) or random draws.
AXIS_KINDS = ("values", "uniform", "normal", "choice")
#: Most cases one sweep may hold.
#: Most cases one sweep may hold: each case is resolved and named before any
#: runs (about 2 ms and 7 kB each here: 100 000 take 3 minutes and 0.7 GB).
MAX_CASES = 100_000


@dataclass(frozen=True)
class Axis:
    """One axis of a sweep.

    Attributes:
        key: The scenario key, dotted (``"controller.rate"``).
        kind: One of ``AXIS_KINDS``.
        data: ``values``/``choice``: the values; ``uniform``: ``(lows,
            highs)``; ``normal``: ``(means, standard deviations)``.
    """

    key: str
    kind: str
    data: tuple[Any, ...]

    random = property(lambda self: self.kind != "values", doc="Drawn at random.")


@dataclass(frozen=True)
class SweepSpec:
    """A checked sweep file.

    Attributes:
        base: The base scenario, resolved and as nested tables.
        source: Where relative paths of the base start (its file), or None.
        axes: The axes, in file order.
        samples: Draws of the random axes per grid point.
        seed: Seed of the draws.
        gains: Gain sets; each case runs one (a grid over them).
        gains_only: Design the gains without simulating.
        batch: Cases per engine task, or None to choose.
        path: The sweep file.
    """

    base: dict[str, Any]
    source: str | None
    axes: tuple[Axis, ...]
    samples: int = 1
    seed: int = 0
    gains: tuple[str, ...] = ("optimal",)
    gains_only: bool = False
    batch: int | None = None
    path: str | None = None

    @property
    def identity(self) -> str:
        """SHA-256 of what decides the cases: base, axes, samples, seed, gains.

        A sweep folder's rows belong to one identity.
        """
        text = json.dumps(
            {
                "base": self.base,
                "axes": [[a.key, a.kind, a.data] for a in self.axes],
                "samples": self.samples,
                "seed": self.seed,
                "gains": self.gains,
                "gains_only": self.gains_only,
            },
            sort_keys=True,
            separators=(",", ":"),
        )
        return hashlib.sha256(text.encode()).hexdigest()

    def description(self) -> dict[str, Any]:
        """What a sweep folder's manifest says of the sweep that owns it."""
        return {
            "sweep file": self.path,
            "axes": [a.key for a in self.axes],
            "samples": self.samples,
            "gains": list(self.gains),
        }

    @property
    def grid_axes(self) -> tuple[Axis, ...]:
        """The axes that multiply (``values``)."""
        return tuple(a for a in self.axes if not a.random)

    @property
    def random_axes(self) -> tuple[Axis, ...]:
        """The axes drawn ``samples`` times per grid point."""
        return tuple(a for a in self.axes if a.random)


@dataclass(frozen=True)
class SweepFile:
    """The top-level keys of a sweep file (``docs/sweeps.md``), each bounded."""

    base: Any = key(
        None,
        Structured("a scenario file (relative to the sweep file) or a table"),
        "the scenario every case starts from (default: the paper's)",
    )
    samples: int = key(1, Integer(Bound(1, MAX_CASES)), "draws per grid point")
    seed: int = key(0, Integer(Bound(0, 2**32 - 1)), "seed of the draws")
    gains: tuple[GainSet, ...] = key(
        ("optimal",), Choices(GAIN_SETS), "gain sets; each case runs one"
    )
    gains_only: bool = key(False, Flag(), "design the gains without simulating")
    batch: int = key(
        0, Integer(Bound(1, 10_000, zero=True)), "cases per engine task (0: choose)"
    )
    axis: Any = key((), Structured("an array of tables [[axis]]"), "the axes")


def _base(data: dict[str, Any], folder: Path) -> tuple[dict[str, Any], str | None]:
    """The base: a file (relative to the sweep file), a table, or the paper's."""
    base = data.get("base")
    try:
        if base is None:
            return load_scenario(None).as_dict(), None
        if isinstance(base, dict):
            return resolve_scenario(base, str(folder / "sweep")).as_dict(), str(
                folder / "sweep"
            )
        if not isinstance(base, str) or not base:
            raise SweepFileError("base", base, "a scenario file or a table of sections")
        path = folder / base
        if not path.is_file():
            raise SweepFileError(
                "base", base, "an existing scenario TOML file", f"{path} not found"
            )
        return load_scenario(path).as_dict(), str(path)
    except SweepFileError:
        raise
    except ScenarioFileError as exc:
        raise SweepFileError("base", exc.value, exc.valid, exc.detail) from None
    except ScenarioError as exc:
        raise SweepFileError(
            f"base.{exc.name}", exc.value, exc.valid, exc.detail
        ) from None


def _check_value(
    base: dict[str, Any], source: str | None, key: str, value: Any, where: str
) -> None:
    """Resolve the base with ``key = value``; a bad value is named by ``where``."""
    try:
        resolve_scenario(set_dotted(base, key, value), source)
    except InvalidInputError as exc:
        raise SweepFileError(
            where, value, exc.valid, f"{exc.name}: {exc.detail}".rstrip(": ")
        ) from None


def _pair(axis: dict[str, Any], kind: str, where: str, shape: Any) -> tuple[Any, Any]:
    """``[lows, highs]`` (uniform) or ``[means, stds]`` (normal), checked."""
    pair = axis[kind]
    names = "low, high" if kind == "uniform" else "mean, std"
    size = len(shape) if isinstance(shape, list) else 0
    want = f"[{names}], each a list of {size} numbers" if size else f"[{names}]"
    parts = [p if size else [p] for p in pair] if isinstance(pair, list) else []
    if len(parts) != 2 or not all(
        isinstance(p, list)
        and len(p) == max(size, 1)
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in p)
        for p in parts
    ):
        raise SweepFileError(where, pair, want)
    lows, highs = parts
    if kind == "uniform" and any(lo > hi for lo, hi in zip(lows, highs, strict=True)):
        raise SweepFileError(where, pair, "low <= high in each component", "low > high")
    if kind == "normal" and any(s < 0 for s in highs):
        raise SweepFileError(where, pair, "standard deviations >= 0")
    return pair[0], pair[1]


def _axis(index: int, axis: Any, base: dict[str, Any]) -> Axis:
    where = f"axis[{index}]"
    if not isinstance(axis, dict):
        raise SweepFileError(
            where, axis, "a table with `key` and one of " + ", ".join(AXIS_KINDS)
        )
    unknown = sorted(set(axis) - {"key", *AXIS_KINDS})
    if unknown:
        raise SweepFileError(
            f"{where}.{unknown[0]}",
            axis[unknown[0]],
            f"a known key; valid here: {['key', *AXIS_KINDS]}",
            "unknown key",
        )
    key = axis.get("key")
    kinds = [k for k in AXIS_KINDS if k in axis]
    if not isinstance(key, str) or not key:
        raise SweepFileError(
            f"{where}.key", key, "a dotted scenario key, e.g. 'controller.rate'"
        )
    if len(kinds) != 1:
        raise SweepFileError(where, sorted(axis), f"exactly one of {list(AXIS_KINDS)}")
    found, shape = get_dotted(base, key)
    if not found or isinstance(shape, dict):
        raise SweepFileError(
            f"{where}.key", key, f"a scenario key (not a table); {shape}", "no such key"
        )
    kind = kinds[0]
    if kind in ("values", "choice"):
        values = axis[kind]
        if not isinstance(values, list) or not values:
            raise SweepFileError(
                f"{where}.{kind}", values, "a non-empty list of values"
            )
        return Axis(key, kind, tuple(values))
    return Axis(key, kind, _pair(axis, kind, f"{where}.{kind}", shape))


def _check_axes(
    axes: tuple[Axis, ...], base: dict[str, Any], source: str | None
) -> None:
    """Resolve one case per value (range ends, mean), the other axes at their first.

    Keys that depend on each other (``controller.latency`` needs
    ``controller.rate > 0``) are so checked together.
    """
    for i, axis in enumerate(axes):
        data = base
        for other in axes[:i] + axes[i + 1 :]:
            data = set_dotted(data, other.key, other.data[0])
        ends = axis.data if axis.kind != "normal" else axis.data[:1]
        for j, value in enumerate(ends):
            _check_value(data, source, axis.key, value, f"axis[{i}].{axis.kind}[{j}]")


def parse_sweep(
    data: dict[str, Any], folder: Path, path: str | None = None
) -> SweepSpec:
    """Check a parsed sweep file; raises :class:`SweepFileError` naming the key."""
    top = resolve_section(SweepFile(), data, "", SweepFileError)
    samples, seed, gains, gains_only = top.samples, top.seed, top.gains, top.gains_only
    batch = top.batch or None
    base, source = _base(data, folder)
    axes_data = list(top.axis) if isinstance(top.axis, tuple) else top.axis
    if not isinstance(axes_data, list):
        raise SweepFileError("axis", axes_data, "an array of tables [[axis]]")
    axes = tuple(_axis(i, a, base) for i, a in enumerate(axes_data))
    _check_axes(axes, base, source)
    keys = [a.key for a in axes]
    for i, name in enumerate(keys):
        if name in keys[:i]:
            raise SweepFileError(f"axis[{i}].key", name, "a key no other axis varies")
    spec = SweepSpec(base, source, axes, samples, seed, gains, gains_only, batch, path)
    count = len(spec.gains) * (samples if spec.random_axes else 1)
    for axis in spec.grid_axes:
        count *= len(axis.data)
    if count > MAX_CASES:
        raise SweepFileError(
            "samples",
            samples,
            f"at most {MAX_CASES} cases in all (each is resolved before any runs: "
            "about 2 ms and 7 kB a case)",
            f"{count} cases",
        )
    return spec


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and check a sweep file (TOML).

    Raises:
        ScenarioFileError: If the file is missing or not TOML.
        SweepFileError: For a bad key or value, naming it.
    """
    path = Path(path)
    data = read_toml(path, "sweep file", error=ScenarioFileError)
    return parse_sweep(data, path.parent, str(path))
