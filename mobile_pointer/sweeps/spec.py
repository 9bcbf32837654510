"""The sweep file: a base scenario and axes over its dotted keys, checked whole.

Everything is checked before any case runs or any cluster starts: unknown
keys, axes over keys the scenario does not have (one case is resolved per
value or range end, so the scenario's own bounds apply), ranges with
``low > high``, ``samples <= 0`` (not a power of 2 with a ``sobol`` axis or
a ``saltelli`` design), a design over what it cannot analyse
(:func:`~mobile_pointer.sweeps.sensitivity.check_design`) and a missing base
file. The error names the sweep file's key, e.g. ``axis[1].uniform``. The
axes themselves are parsed in :mod:`~mobile_pointer.sweeps.axes`.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..control import GAIN_SETS, GainSet
from ..errors import ScenarioError, ScenarioFileError, SweepFileError
from ..files import read_toml
from ..keys import (
    Bound,
    Choice,
    Choices,
    Flag,
    Integer,
    Structured,
    Text,
    key,
    resolve_section,
)
from ..scenario import load_scenario, resolve_scenario
from .axes import (
    AXIS_KINDS,
    MAX_CASES,
    SAMPLES,
    SOBOL_SAMPLES,
    Axis,
    check_axes,
    parse_axis,
)

__all__ = [
    "AXIS_KINDS",
    "DESIGNS",
    "MAX_CASES",
    "Axis",
    "SweepFile",
    "SweepSpec",
    "load_sweep",
]

#: How the random axes are sampled: each by its kind, or a sensitivity design.
DESIGNS = ("random", "saltelli", "morris")
#: Grid levels of a Morris design (``levels``).
LEVELS = Integer(Bound(2, 100))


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
        design: ``"random"`` (each random axis drawn by its kind),
            ``"saltelli"`` (Saltelli's sample for Sobol' indices) or
            ``"morris"`` (Morris' trajectories for elementary effects), see
            :mod:`~mobile_pointer.sweeps.sensitivity`.
        metric: The metric column whose indices a design estimates.
        levels: Grid levels of a Morris design (even).
        count: Cases in all, duplicates counted (set when the file is read).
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
    design: str = "random"
    metric: str = "worst_error_ratio"
    levels: int = 4
    count: int = 0

    @property
    def identity(self) -> str:
        """SHA-256 of what decides the cases: base, axes, samples, seed, gains.

        A sweep folder's rows belong to one identity.
        """
        extra: dict[str, Any] = {}
        if self.design != "random":
            extra["design"] = self.design
        if self.design == "morris":
            extra["levels"] = self.levels
        text = json.dumps(
            {
                **extra,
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
            "design": self.design,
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
    samples: int = key(1, SAMPLES, "draws per grid point (a design: base samples)")
    seed: int = key(0, Integer(Bound(0, 2**32 - 1)), "seed of the draws")
    gains: tuple[GainSet, ...] = key(
        ("optimal",), Choices(GAIN_SETS), "gain sets; each case runs one"
    )
    gains_only: bool = key(False, Flag(), "design the gains without simulating")
    batch: int = key(
        0, Integer(Bound(1, 10_000, zero=True)), "cases per engine task (0: choose)"
    )
    axis: Any = key((), Structured("an array of tables [[axis]]"), "the axes")
    design: str = key(
        "random",
        Choice(DESIGNS),
        "'saltelli': Sobol' indices of `metric`; 'morris': its elementary effects",
    )
    metric: str = key(
        "worst_error_ratio",
        Text("a numeric metric column", 100, empty=False),
        "the output a sensitivity design analyses",
    )
    levels: int = key(4, LEVELS, "grid levels of a morris design (even)")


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
    axes = tuple(parse_axis(i, a, base) for i, a in enumerate(axes_data))
    check_axes(axes, base, source)
    spec = SweepSpec(
        base,
        source,
        axes,
        samples,
        seed,
        gains,
        gains_only,
        batch,
        path,
        top.design,
        top.metric,
        top.levels,
    )
    if spec.design == "saltelli" or any(a.kind == "sobol" for a in axes):
        _, reason = SOBOL_SAMPLES.convert(samples)
        if reason:
            raise SweepFileError("samples", samples, SOBOL_SAMPLES.describe(), reason)
    if spec.design != "random":
        from .sensitivity import check_design  # SALib loads when cases expand

        count = check_design(spec)
    else:
        count = len(spec.gains) * (samples if spec.random_axes else 1)
        for axis in spec.grid_axes:
            count *= len(axis.data)
    if count > MAX_CASES:
        raise SweepFileError(
            "samples",
            samples,
            f"at most {MAX_CASES} cases in all (each is resolved on the client "
            "as it is dispatched: about 2 ms a case)",
            f"{count} cases",
        )
    return replace(spec, count=count)


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and check a sweep file (TOML).

    Raises:
        ScenarioFileError: If the file is missing or not TOML.
        SweepFileError: For a bad key or value, naming it.
    """
    path = Path(path)
    data = read_toml(path, "sweep file", error=ScenarioFileError)
    return parse_sweep(data, path.parent, str(path))
