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

import sysconfig
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import RobotConfigError, RobotDescriptionError
from ..files import read_toml
from ..keys import (
    Bound,
    Choice,
    Names,
    NumberTable,
    OptionalReal,
    Text,
    key,
    resolve_section,
)

__all__ = [
    "CONFIGS",
    "ERD_PREFIX",
    "RobotConfigFile",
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
_LENGTH = Bound(1e-4, 100.0, "m")
_NAME = "a joint, link or frame name of the URDF"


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
class RobotConfigFile:
    """The keys of a robot config file (``docs/robots.md``), each with its bound.

    The keys without a default (an empty name) must be given.
    """

    name: str = key("", Text("a short name"), "the robot's name (default: the file's)")
    urdf: str = key(
        "", Text(f"a URDF file, or {ERD_PREFIX}<path> inside that package"), "required"
    )
    pan_joint: str = key("", Text(_NAME), "joint turning about the near vertical")
    tilt_joint: str = key("", Text(_NAME), "joint tilting the pointing axis")
    pointing_frame: str = key("", Text(_NAME), "frame whose axis points")
    pointing_axis: str = key("+z", Choice(tuple(_AXES)), "that axis, in the frame")
    base_link: str = key("", Text(_NAME), "the link put on the planar base")
    wheels: tuple[str, ...] = key(
        (), Names("joint names, [left, right]", (0, 2)), "the drive wheels"
    )
    wheel_radius: float | None = key(
        None, OptionalReal(_LENGTH, "read from the wheels"), "R_w [m]"
    )
    track: float | None = key(
        None, OptionalReal(_LENGTH, "read from the wheels"), "b [m]"
    )
    posture: tuple[tuple[str, float], ...] = key(
        (),
        NumberTable("joint", Bound(0.0, 1000.0, "rad or m", magnitude=True)),
        "the held joints not at 0",
    )


#: Keys a robot config must give.
REQUIRED = ("urdf", "pan_joint", "tilt_joint", "pointing_frame", "base_link")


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


def load_spec(name_or_path: str | Path) -> RobotSpec:
    """Read a robot config: a shipped name (``tiago``, ``pr2``) or a TOML file.

    Raises:
        RobotConfigError: Naming the file and the key of a missing or bad
            entry (the file itself: missing, too large, not TOML).
        RobotDescriptionError: If the URDF cannot be found.
    """
    path = Path(name_or_path)
    bare = not path.suffix and str(path) == path.name  # a name, not a path
    if bare and (CONFIGS / f"{path.name}.toml").is_file():
        path = CONFIGS / f"{path.name}.toml"
    where = str(path)
    if not path.exists():
        shipped = sorted(p.stem for p in CONFIGS.glob("*.toml"))
        raise RobotConfigError(
            "robot config",
            where,
            f"a shipped robot ({['paper', *shipped]}) or a robot config TOML file",
            "no such file",
        )
    data = read_toml(path, "robot config", error=RobotConfigError)
    config = resolve_section(RobotConfigFile(), data, f"{where}: ", RobotConfigError)
    for name in REQUIRED:
        if not getattr(config, name):
            spec = RobotConfigFile.__dataclass_fields__[name].metadata["spec"]
            raise RobotConfigError(f"{where}: {name}", "", spec.describe(), "missing")
    if not config.wheels and None in (config.wheel_radius, config.track):
        raise RobotConfigError(
            f"{where}: wheels",
            [],
            "two wheel joints [left, right], or both wheel_radius and track",
        )
    package_dirs: tuple[str, ...] = ()
    if config.urdf.startswith(ERD_PREFIX):
        share = example_robot_data_share()
        urdf = share / "example-robot-data" / "robots" / config.urdf[len(ERD_PREFIX) :]
        package_dirs = (str(share),)
    else:
        urdf = (path.parent / config.urdf).resolve()
        package_dirs = (str(urdf.parent),)
    if not urdf.is_file():
        raise RobotConfigError(
            f"{where}: urdf", config.urdf, "an existing URDF file", f"{urdf} not found"
        )
    return RobotSpec(
        name=config.name or path.stem,
        urdf=urdf,
        package_dirs=package_dirs,
        pan_joint=config.pan_joint,
        tilt_joint=config.tilt_joint,
        pointing_frame=config.pointing_frame,
        pointing_axis=_AXES[config.pointing_axis],
        base_link=config.base_link,
        wheels=config.wheels,
        wheel_radius=config.wheel_radius,
        track=config.track,
        posture=dict(config.posture),
        source=where,
    )
