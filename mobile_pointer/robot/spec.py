"""A robot as a small TOML config: which URDF, which joints point, what is held.

Shipped configs live in ``mobile_pointer/robot/configs/`` (``tiago``,
``pr2``); ``paper`` is the package's own URDF. A config names the URDF (a
file, or ``example-robot-data:<path>`` inside that package), the pan and
tilt joints, the pointing frame and its pointing axis, the base link put on
the prescribed planar base, the drive wheels (radius and track read from
their joints and links) or explicit ``wheel_radius`` and ``track``, and the
posture of every other joint.
"""

from __future__ import annotations

import sys
import sysconfig
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import RobotDescriptionError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = [
    "CONFIGS",
    "ERD_PREFIX",
    "RobotSpec",
    "example_robot_data_share",
    "load_spec",
]

#: Folder of the shipped robot configs.
CONFIGS = Path(__file__).resolve().parent / "configs"
#: URDF prefix for a file inside the example-robot-data package.
ERD_PREFIX = "example-robot-data:"
_AXES = {
    "+x": (1.0, 0.0, 0.0),
    "-x": (-1.0, 0.0, 0.0),
    "+y": (0.0, 1.0, 0.0),
    "-y": (0.0, -1.0, 0.0),
    "+z": (0.0, 0.0, 1.0),
    "-z": (0.0, 0.0, -1.0),
}
_KEYS = {
    "name",
    "urdf",
    "pan_joint",
    "tilt_joint",
    "pointing_frame",
    "pointing_axis",
    "base_link",
    "wheels",
    "wheel_radius",
    "track",
    "posture",
}
_MAX_BYTES = 1_000_000


def example_robot_data_share() -> Path:
    """``<purelib>/cmeel.prefix/share``, where example-robot-data installs.

    Raises:
        RobotDescriptionError: If the package is not installed.
    """
    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    if not (share / "example-robot-data" / "robots").is_dir():
        raise RobotDescriptionError(
            "example-robot-data",
            f"not installed (looked in {share}); install it with "
            "`pip install example-robot-data`",
        )
    return share


@dataclass(frozen=True)
class RobotSpec:
    """What the package needs to know about a pan/tilt head on a wheeled base.

    Attributes:
        name: Short name (``tiago``).
        urdf: The URDF file.
        package_dirs: Where ``package://`` meshes resolve.
        pan_joint: Joint turning about the (near) vertical axis.
        tilt_joint: Joint tilting the pointing axis up and down.
        pointing_frame: Frame whose ``pointing_axis`` must hit the target.
        pointing_axis: Unit axis in that frame.
        base_link: Link put on the prescribed planar base (x, y, heading).
        wheels: ``(left, right)`` drive-wheel joints, or empty.
        wheel_radius: R_w [m] if given in the config (else read from the wheels).
        track: b [m] if given in the config (else read from the wheels).
        posture: Value of every held joint that is not at 0 [rad or m].
        source: The config file.
    """

    name: str
    urdf: Path
    package_dirs: tuple[str, ...]
    pan_joint: str
    tilt_joint: str
    pointing_frame: str
    pointing_axis: tuple[float, float, float]
    base_link: str
    wheels: tuple[str, ...] = ()
    wheel_radius: float | None = None
    track: float | None = None
    posture: dict[str, float] = field(default_factory=dict)
    source: str = ""


def _text(data: dict[str, Any], key: str, where: str) -> str:
    value = data.get(key)
    if not isinstance(value, str) or not value:
        raise RobotDescriptionError(f"{where}: {key}", f"{value!r}; expected a name")
    return value


def load_spec(name_or_path: str | Path) -> RobotSpec:
    """Read a robot config: a shipped name (``tiago``, ``pr2``) or a TOML file.

    Raises:
        RobotDescriptionError: Naming the file and key of a missing or bad
            entry, or a URDF that cannot be found.
    """
    path = Path(name_or_path)
    if not path.suffix and (CONFIGS / f"{name_or_path}.toml").is_file():
        path = CONFIGS / f"{name_or_path}.toml"
    where = str(path)
    if not path.is_file():
        shipped = sorted(p.stem for p in CONFIGS.glob("*.toml"))
        raise RobotDescriptionError(
            where,
            f"no such robot config; shipped: {['paper', *shipped]}, or a TOML file",
        )
    if path.stat().st_size > _MAX_BYTES:
        raise RobotDescriptionError(where, f"larger than {_MAX_BYTES} bytes")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise RobotDescriptionError(where, f"not valid TOML: {exc}") from None
    unknown = sorted(set(data) - _KEYS)
    if unknown:
        raise RobotDescriptionError(
            f"{where}: {unknown[0]}", f"unknown key; valid: {sorted(_KEYS)}"
        )
    urdf_text = _text(data, "urdf", where)
    package_dirs: tuple[str, ...] = ()
    if urdf_text.startswith(ERD_PREFIX):
        share = example_robot_data_share()
        urdf = share / "example-robot-data" / "robots" / urdf_text[len(ERD_PREFIX) :]
        package_dirs = (str(share),)
    else:
        urdf = (path.parent / urdf_text).resolve()
        package_dirs = (str(urdf.parent),)
    if not urdf.is_file():
        raise RobotDescriptionError(f"{where}: urdf", f"{urdf} not found")
    axis_text = data.get("pointing_axis", "+z")
    if axis_text not in _AXES:
        raise RobotDescriptionError(
            f"{where}: pointing_axis", f"{axis_text!r}; expected one of {sorted(_AXES)}"
        )
    wheels = data.get("wheels", [])
    if not (
        isinstance(wheels, list)
        and len(wheels) in (0, 2)
        and all(isinstance(w, str) for w in wheels)
    ):
        raise RobotDescriptionError(
            f"{where}: wheels", f"{wheels!r}; expected [left joint, right joint]"
        )
    numbers = {}
    for key in ("wheel_radius", "track"):
        value = data.get(key)
        if value is not None and not (
            isinstance(value, (int, float))
            and not isinstance(value, bool)
            and 0.0 < value < 100.0
        ):
            raise RobotDescriptionError(
                f"{where}: {key}", f"{value!r}; expected a length in (0, 100) m"
            )
        numbers[key] = None if value is None else float(value)
    if not wheels and None in numbers.values():
        raise RobotDescriptionError(
            where, "needs `wheels` or both `wheel_radius` and `track`"
        )
    posture = data.get("posture", {})
    if not isinstance(posture, dict) or not all(
        isinstance(v, (int, float)) and not isinstance(v, bool)
        for v in posture.values()
    ):
        raise RobotDescriptionError(
            f"{where}: posture", "expected a table of joint = number"
        )
    return RobotSpec(
        name=data.get("name", path.stem),
        urdf=urdf,
        package_dirs=package_dirs,
        pan_joint=_text(data, "pan_joint", where),
        tilt_joint=_text(data, "tilt_joint", where),
        pointing_frame=_text(data, "pointing_frame", where),
        pointing_axis=_AXES[axis_text],
        base_link=_text(data, "base_link", where),
        wheels=tuple(wheels),
        wheel_radius=numbers["wheel_radius"],
        track=numbers["track"],
        posture={k: float(v) for k, v in posture.items()},
        source=where,
    )
