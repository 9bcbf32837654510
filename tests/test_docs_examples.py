"""The README's examples and docs/robots.md quote what the code computes.

The expected values come from elsewhere than the summary under test: joint
limits straight from the URDF (yourdfpy), peaks from the sampled columns,
wheel speeds from the platform's speed and yaw rate.
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

import mobile_pointer as mp
from mobile_pointer.robot.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
ROBOTS = (ROOT / "docs" / "robots.md").read_text()
MINUS = "\u2212"
NUMBER = r"[\u2212-]?\d+(?:\.\d+)?(?:e[\u2212-]?\d+)?"


def _numbers(cell: str) -> list[str]:
    return re.findall(NUMBER, cell)


def _value(text: str) -> float:
    return float(text.replace(MINUS, "-"))


def _half_last_digit(text: str) -> float:
    """Half a unit in the last printed digit, exponent included."""
    mantissa, _, exponent = text.replace(MINUS, "-").partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (int(exponent or 0) - decimals)


def _close(text: str, expected: float) -> bool:
    return abs(_value(text) - expected) <= _half_last_digit(text) * (1 + 1e-9)


def _table(heading: str) -> dict[str, list[str]]:
    """Rows of the first table after a heading: first cell -> other cells."""
    section = ROBOTS[ROBOTS.index(heading) :]
    rows = re.findall(r"^\|(.*)\|$", section.split("\n## ")[0], re.M)
    cells = [[c.strip() for c in row.split("|")] for row in rows[2:]]
    return {row[0]: row[1:] for row in cells}


def _urdf(name: str) -> tuple[yourdfpy.URDF, object]:
    spec = load_spec(name)
    urdf = yourdfpy.URDF.load(
        str(spec.urdf), build_scene_graph=False, load_meshes=False
    )
    return urdf, spec


def _wheels(name: str) -> tuple[float, float, float | None]:
    """R_w, b and the wheel speed limit: from the URDF, else the config."""
    urdf, spec = _urdf(name)
    if not spec.wheels:
        config = tomllib.loads(
            (ROOT / f"mobile_pointer/robot/configs/{name}.toml").read_text()
        )
        return config["wheel_radius"], config["track"], None
    left, right = (urdf.joint_map[j] for j in spec.wheels)
    link = urdf.link_map[left.child]
    radius = next(
        v.geometry.cylinder.radius
        for v in link.collisions + link.visuals
        if v.geometry.cylinder
    )
    track = abs(left.origin[1, 3] - right.origin[1, 3])
    return radius, track, min(left.limit.velocity, right.limit.velocity)


def test_robot_limits_are_the_urdfs():
    table = _table("## TIAGo and PR2 as their URDFs have them")
    for column, name in enumerate(("tiago", "pr2")):
        urdf, spec = _urdf(name)
        for joint, key in (("pan", spec.pan_joint), ("tilt", spec.tilt_joint)):
            limit = urdf.joint_map[key].limit
            low, high = _numbers(table[f"{joint} range [rad]"][column])
            assert _close(low, limit.lower) and _close(high, limit.upper), key
            (effort,) = _numbers(table[f"{joint} effort [N·m]"][column])
            (velocity,) = _numbers(table[f"{joint} velocity [rad/s]"][column])
            assert _close(effort, limit.effort) and _close(velocity, limit.velocity)
        radius, track, wheel_limit = _wheels(name)
        assert _close(table["wheel radius R_w [m]"][column], radius)
        assert _close(table["track b [m]"][column], track)
        quoted = table["wheel speed limit [rad/s]"][column]
        assert (
            (quoted == "none") if wheel_limit is None else _close(quoted, wheel_limit)
        )


@pytest.fixture(scope="module")
def head_runs():
    runs = {}
    for name in ("tiago", "pr2"):
        scenario = mp.load_scenario(ROOT / "examples" / f"{name}.toml")
        robot = mp.load_robot(scenario.robot.config)
        runs[name] = mp.simulate(robot, scenario, gains="optimal")
    return runs


def test_example_peaks_in_robots_md_are_recomputed(head_runs):
    table = _table("## The example scenarios against those limits")
    limits = _table("## TIAGo and PR2 as their URDFs have them")
    for column, name in enumerate(("tiago", "pr2")):
        c = head_runs[name].columns
        radius, track, _ = _wheels(name)
        wheel = (
            np.maximum(
                np.abs(c["speed"] + 0.5 * track * c["yaw_rate"]),
                np.abs(c["speed"] - 0.5 * track * c["yaw_rate"]),
            )
            / radius
        )
        at_tf = int(np.argmin(np.abs(c["t"] - 1.0)))
        expected = {
            "peak pan torque [N·m]": np.abs(c["tau_pan"]).max(),
            "peak tilt torque [N·m]": np.abs(c["tau_tilt"]).max(),
            "peak pan rate [rad/s]": np.abs(c["pan_rate"]).max(),
            "peak tilt rate [rad/s]": np.abs(c["tilt_rate"]).max(),
            "peak wheel speed [rad/s]": wheel.max(),
            "peak platform speed [m/s]": np.abs(c["speed"]).max(),
            "pan error at t_f [rad]": abs(c["pan_error"][at_tf]),
            "tilt error at t_f [rad]": abs(c["tilt_error"][at_tf]),
        }
        for row, value in expected.items():
            quoted, limit = table[row][2 * column : 2 * column + 2]
            assert _close(quoted, value), (name, row, quoted, value)
            if "error" in row:
                assert _close(limit, 0.005) and value <= 0.005
            elif limit:
                joint = row.split()[1]
                kind = "effort [N·m]" if "torque" in row else "velocity [rad/s]"
                key = "wheel speed limit [rad/s]" if joint == "wheel" else None
                key = key or f"{joint} {kind}"
                assert limit == limits[key][column], (name, row)
                assert limit == "none" or value < _value(limit)
    share = np.abs(head_runs["tiago"].columns["pan_rate"]).max() / 3.0
    assert f"{100 * share:.0f} % of its limit" in ROBOTS


def test_every_example_scenario_is_in_the_readme_and_loads():
    examples = sorted((ROOT / "examples").glob("*.toml"))
    assert len(examples) >= 6
    table = README[README.index("## Examples") :].split("\n## ")[0]
    for path in examples:
        assert f"`examples/{path.name}`" in table, path.name
        assert f"--config examples/{path.name}" in table, path.name
        if path.name.startswith("sweep_"):
            from mobile_pointer.sweeps import load_sweep

            assert load_sweep(path).samples >= 1
            continue
        scenario = mp.load_scenario(path)
        assert scenario.robot.config in ("paper", "tiago", "pr2", "mast/mast.toml")
    for script in sorted((ROOT / "examples").glob("*.py")):
        assert f"examples/{script.name}" in README, script.name


def test_drone_example_as_the_readme_tells_it():
    scenario = mp.load_scenario(ROOT / "examples" / "drone_overhead.toml")
    robot = mp.load_robot(scenario.robot.config)
    run = mp.simulate(robot, scenario, gains="optimal")
    c = run.columns
    urdf, spec = _urdf("tiago")
    pan_max = urdf.joint_map[spec.pan_joint].limit.upper
    tilt_max = urdf.joint_map[spec.tilt_joint].limit.upper
    tilt_bound = c["t"][np.abs(c["tilt_des"] - tilt_max) < 1e-9]
    pan_bound = c["t"][np.abs(c["pan_des"] - pan_max) < 1e-9]
    step = scenario.simulation.duration / c["t"].size  # time per sample
    either = np.abs(c["tilt_des"] - tilt_max) < 1e-9
    either |= np.abs(c["pan_des"] - pan_max) < 1e-9
    after = c["t"] >= run.horizon
    text = " ".join(README[README.index("**The drone**") :].split())
    impacts = [e for e in run.stops.events if e.kind == "impact"]
    (release,) = [e for e in run.stops.events if e.kind == "release" and e.joint]
    assert [e.joint for e in impacts] == [1, 0]
    assert run.stops.time_at_stop.tilt == pytest.approx(release.time - impacts[0].time)
    told = re.findall(rf"hits its stop at t = ({NUMBER}) s at ({NUMBER}) rad/s", text)
    assert len(told) == 2
    for (at, speed), impact in zip(told, impacts, strict=True):
        assert _close(at, impact.time) and _close(speed, impact.speed), impact
    assert "one impact each" in text and run.stops.stop_impacts == (1, 1)
    free = mp.simulate(
        robot,
        dataclasses.replace(
            scenario, arm=dataclasses.replace(scenario.arm, joint_stops=False)
        ),
        gains="optimal",
    )
    quoted = {
        "tilt limit binds from t = ": tilt_bound.min(),
        "released at t = ": tilt_bound.max(),
        "pan limit from t = ": pan_bound.min(),
        "`unreachable_time` = ": either.sum() * step,
        "never passes ": c["pan"].max(),
        "nor the tilt ": c["tilt"].max(),
        "would have to pull, at t = ": release.time,
        "`time_at_stop` ": run.stops.time_at_stop.pan,
        "s pan, ": run.stops.time_at_stop.tilt,
        "overshot to ": free.columns["pan"].max(),
        "and the tilt to ": free.columns["tilt"].max(),
        "from t_f on it reaches ": c["line_of_sight_error"][after].max(),
        "rad (RMS ": np.sqrt(np.mean(c["line_of_sight_error"][after] ** 2)),
    }
    for phrase, value in quoted.items():
        number = re.search(re.escape(phrase) + f"({NUMBER})", text)
        assert number, phrase
        assert _close(number.group(1), value), (phrase, value)
    assert _close(re.search(rf"({NUMBER}) rad \(75", text).group(1), pan_max)
    assert math.isclose(
        mp.summarize(run).to_json()["unreachable_time"], either.sum() * step
    )


def _section(title: str) -> str:
    return README[README.index(title) :].split("\n## ")[0]


def test_readme_scenarios_name_every_section_and_kind():
    from mobile_pointer.scenario.motion import PLATFORM_KINDS, TARGET_KINDS

    paper = tomllib.loads((ROOT / "examples" / "paper.toml").read_text())
    table = _section("## Scenarios")
    for name, value in paper.items():
        assert f"`[{name}]`" in table, name
        for sub, inner in value.items():
            if isinstance(inner, dict):
                assert f"`[{name}.{sub}]`" in table, sub
    for kind in TARGET_KINDS + PLATFORM_KINDS:
        assert f'"{kind}"' in table, kind
    for law in ("computed_torque", "computed_torque_fixed_platform", "pd_gravity"):
        assert f'"{law}"' in table


def test_readme_names_every_summary_key_csv_column_and_flag(robot):
    from mobile_pointer.cli_parser import build_parser
    from mobile_pointer.simulation import CSV_COLUMNS

    scenario = mp.load_scenario({"simulation": {"duration": 1.5}})
    summary = mp.summarize(mp.simulate(robot, scenario, gains="optimal")).to_json()
    keys = set(summary) - {"gains"} | set(summary["platform"])
    outputs = _section("## Command line")
    for key in sorted(keys | set(CSV_COLUMNS)):
        assert f"`{key}`" in outputs, key
    block = re.search(r"```sh\n(mobile-pointer simulate.*?)```", outputs, re.S)
    lines = {line.split()[1]: line for line in block.group(1).splitlines()}
    names = ("simulate", "view", "gains", "check", "sweep")
    parser = build_parser(dict.fromkeys(names, lambda args: 0))
    commands = parser._subparsers._group_actions[0].choices
    assert set(lines) == set(commands)
    for name, sub in commands.items():
        for action in sub._actions:
            flag = max(action.option_strings, key=len)
            if flag not in ("--help", "--urdf"):
                assert f"[{flag}" in lines[name], (name, flag)
            for choice in action.choices or ():
                assert f"`{choice}`" in outputs, (name, flag, choice)
        if any("--urdf" in a.option_strings for a in sub._actions):
            assert name in outputs[outputs.index("`--urdf FILE`") :].split(".")[0]


def test_robots_md_compares_with_the_paper_robots_urdf():
    urdf = yourdfpy.URDF.load(
        str(ROOT / "robot_description" / "mobile_pointer.urdf"),
        build_scene_graph=False,
        load_meshes=False,
    )
    pan, tilt = (urdf.joint_map[j] for j in ("pan", "tilt"))
    text = " ".join(ROBOTS.split())
    assert pan.type == "continuous" and "paper robot's pan is continuous" in text
    low = re.search(rf"its tilt runs from ({NUMBER}) to π/2 rad", text).group(1)
    assert _close(low, tilt.limit.lower)
    assert tilt.limit.upper == pytest.approx(math.pi / 2, abs=1e-12)
    effort, velocity = re.search(
        rf"allow ({NUMBER}) N·m and ({NUMBER}) rad/s", text
    ).groups()
    for joint in (pan, tilt):
        assert _close(effort, joint.limit.effort) and _close(
            velocity, joint.limit.velocity
        )


def test_summary_top_level_and_sweep_columns_are_documented(robot):
    """Every top-level key of summary.json in the README, every Parquet column
    of a sweep row in docs/sweeps.md (per-joint ones as ``name.*``)."""
    from mobile_pointer.results import summary_document
    from mobile_pointer.sweeps.metrics import BASE_COLUMNS, METRIC_COLUMNS

    runs = mp.simulate(robot, {"simulation": {"duration": 1.0}}, gains="both")
    document = summary_document(
        runs["optimal"].scenario.as_dict(),
        {name: mp.summarize(run) for name, run in runs.items()},
    )
    outputs = _section("## Command line")
    for key in [*document, "view_errors"]:
        assert f"`{key}`" in outputs, key
    for key in document["comparison"]:
        assert f"`{key}`" in outputs, key
    sweeps = " ".join((ROOT / "docs" / "sweeps.md").read_text().split())
    for name, _ in (*BASE_COLUMNS, *METRIC_COLUMNS):
        shown = f"`{name.split('.')[0]}.*`" if "." in name else f"`{name}`"
        assert shown in sweeps, name
