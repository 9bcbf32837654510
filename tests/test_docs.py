"""The documentation says what the code does: paths, numbers, formulas, columns."""

from __future__ import annotations

import ast
import csv
import math
import re
from pathlib import Path

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.control.optimal import (
    GainWeights,
    critically_damped_cost,
    critically_damped_gains,
)
from mobile_pointer.control.riccati import riccati_gains
from mobile_pointer.paper.check import cross_check
from mobile_pointer.results.files import write_csv

ROOT = Path(__file__).resolve().parents[1]
DOCS = [
    ROOT / "docs" / "errata.md",
    ROOT / "docs" / "derivations.md",
    ROOT / "docs" / "robots.md",
    ROOT / "docs" / "motion.md",
    ROOT / "robot_description" / "README.md",
    ROOT / "README.md",
]
MINUS = "\u2212"  # the docs write negative numbers with a true minus sign
ERRATA = (ROOT / "docs" / "errata.md").read_text()
DERIVATIONS = (ROOT / "docs" / "derivations.md").read_text()
# The paper's weights (Eq. 28): q1 = a / e_max^2, q2 = 1 / e_rate_max^2, r = 1.
PAPER_WEIGHTS = {
    "pan": GainWeights(3.0 / 0.005**2, 1.0 / 0.01**2, 1.0),
    "tilt": GainWeights(2.0 / 0.005**2, 1.0 / 0.01**2, 1.0),
}


def _number(text: str) -> float:
    return float(text.replace(MINUS, "-"))


def _half_last_digit(text: str) -> float:
    """Half a unit in the last printed digit: the rounding of a quoted number."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0**-decimals


def _test_names() -> dict[str, set[str]]:
    """Test function names per test file (relative path)."""
    names = {}
    for path in (ROOT / "tests").rglob("test_*.py"):
        tree = ast.parse(path.read_text())
        names[path.relative_to(ROOT).as_posix()] = {
            node.name for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)
        }
    return names


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_cited_files_and_tests_exist(doc):
    text = doc.read_text()
    tests = _test_names()
    every_test = set().union(*tests.values())
    cited = re.findall(r"`((?:mobile_pointer|tests|tools|examples)/[\w/.]+)`", text)
    qualified = re.findall(r"`(tests/[\w/]+\.py)::(\w+)`", text)
    bare = re.findall(r"`(test_\w+)`", text)
    assert cited or qualified or bare
    for path in cited:
        assert (ROOT / path).exists(), path
    for path, name in qualified:
        assert name in tests.get(path, set()), f"{path}::{name}"
    for name in bare:
        assert name in every_test, name


def _module_docstrings() -> dict[str, str]:
    out = {}
    for path in (ROOT / "mobile_pointer").rglob("*.py"):
        doc = ast.get_docstring(ast.parse(path.read_text())) or ""
        out[path.relative_to(ROOT).as_posix()] = doc
    return out


def test_module_docstrings_are_short_and_carry_no_derivation():
    """Derivations live in docs/derivations.md; the scene's docstring keeps
    its table of node names, which users and tests look up there."""
    for path, doc in _module_docstrings().items():
        assert "::\n" not in doc + "\n", f"{path}: a literal formula block"
        if path != "mobile_pointer/views/scene.py":
            assert len(doc.splitlines()) <= 15, path


def test_every_derivation_names_a_module_that_points_back():
    docstrings = _module_docstrings()
    sections = re.split(r"\n## ", DERIVATIONS)[1:]
    assert len(sections) >= 10
    for section in sections:
        implemented = re.search(
            r"\*(?:Implemented|Written) (?:in|by) (.*?)\*", section, re.S
        )
        assert implemented, section.splitlines()[0]
        modules = re.findall(r"`(mobile_pointer/[\w/]+\.py)`", implemented.group(1))
        assert modules, section.splitlines()[0]
        assert all(m in docstrings for m in modules), modules
    # The modules whose long docstrings moved to docs/derivations.md say so.
    for module in (
        "motion/platform.py",
        "pointing/ik.py",
        "dynamics/arm.py",
        "dynamics/plant.py",
        "dynamics/reactions.py",
        "control/controller.py",
        "control/optimal.py",
        "control/riccati.py",
        "simulation/closed_loop.py",
        "simulation/fast/kernels.py",
        "simulation/fast/dp5.py",
        "paper/dh.py",
    ):
        assert "docs/derivations.md" in docstrings[f"mobile_pointer/{module}"], module


def _errata_row(number: str) -> list[str]:
    row = next(line for line in ERRATA.splitlines() if line.startswith(f"| {number} |"))
    return [cell.strip() for cell in row.strip("|").split("|")]


@pytest.fixture(scope="module")
def report(robot):
    return cross_check(robot, samples=1000, seed=0)


@pytest.mark.parametrize(
    "number, term",
    [
        ("E11", "h_pan.path_acceleration"),
        ("E12", "h_pan.centripetal"),
        ("E13", "h_tilt.speed_tilt_rate"),
    ],
)
def test_errata_sizes_are_those_mobile_pointer_check_measures(report, number, term):
    """The typical and largest errors quoted, to their last printed digit."""
    measured = next(t for t in report["printed_terms"] if t["term"] == term)
    typical, largest = (
        re.fullmatch(rf"([{MINUS}\d.]+) N·m", cell).group(1)
        for cell in _errata_row(number)[-2:]
    )
    assert abs(_number(typical) - measured["typical_error"]) <= _half_last_digit(
        typical
    )
    assert abs(_number(largest) - measured["max_abs_error"]) <= _half_last_digit(
        largest
    )


def test_quoted_slow_riccati_pole_is_the_root_of_the_closed_loop():
    """s^2 + K_v s + K_p = 0 with Table 3's Riccati pan gains (E23, D31)."""
    gains = riccati_gains(PAPER_WEIGHTS["pan"])
    slow = max(np.roots([1.0, gains.kv, gains.kp]).real)
    (quoted,) = set(re.findall(rf"slow pole at {MINUS}(\d+\.\d+) rad/s", ERRATA))
    assert abs(-_number(quoted) - slow) <= _half_last_digit(quoted)
    assert f"{MINUS}{quoted} rad/s (pan)" in DERIVATIONS


@pytest.mark.parametrize("joint", ["pan", "tilt"])
def test_long_horizon_cost_and_its_optimum(joint):
    """(D29) is J for t_f -> oo; (D30)'s K_p is the t_f = 1 s optimum up to the
    neglected moment tails, of order exp(-2 lam t_f) (2 lam t_f)^3 / 3!."""
    w = PAPER_WEIGHTS[joint]
    q1, q2, r = w.q_position, w.q_rate, w.r_input
    for lam in (2.0, 7.0, 30.0):
        long = 5 * q1 / (4 * lam) + q2 * lam / 4 + r * lam**3 / 4
        assert critically_damped_cost(lam, w, 100.0, 1.0) == pytest.approx(
            long, rel=1e-12
        )
    kp_long = (math.sqrt(q2 * q2 + 60 * r * q1) - q2) / (6 * r)
    exact = critically_damped_gains(w, 1.0, math.pi)
    x = exact.kv  # 2 lam t_f
    tail = math.exp(-x) * x**3 / 6
    assert kp_long / exact.kp - 1 == pytest.approx(0.0, abs=5 * tail)


def test_csv_angle_columns_mean_what_the_docs_say(robot, tmp_path):
    """The platform spins on the spot for 1.5 turns: the pan must unwind past
    -pi. pan stays continuous, pan_des follows it within pi and still points
    at the target, pan_error is pan - pan_des wrapped."""
    omega = math.pi * robot.parameters.track / (2 * robot.parameters.wheel_radius)
    scenario = mp.load_scenario(
        {
            "platform": {
                "knot_times": [0.0, 1.0],
                "right_wheel_speeds": [0.0, omega],  # yaw rate pi rad/s from 1 s
                "left_wheel_speeds": [0.0, -omega],
            },
            "target": {"position": [20.0, 0.0, 5.0]},
            "simulation": {"duration": 4.0, "gains": "optimal"},
        }
    )
    path = tmp_path / "trajectory.csv"
    write_csv(mp.simulate(robot, scenario, gains="optimal"), path)
    with path.open() as handle:
        rows = list(csv.DictReader(handle))
    col = {key: np.array([float(row[key]) for row in rows]) for key in rows[0]}
    step = np.diff(col["t"])[0]

    assert col["heading"][-1] > 2 * math.pi  # the platform went round
    assert col["pan"].min() < -2 * math.pi  # and the pan was never wrapped
    for name, rate in (("pan", "pan_rate"), ("heading", "yaw_rate")):
        jump = np.abs(np.diff(col[name])) - step * np.abs(col[rate][1:])
        assert jump.max() < 0.05, name  # continuous: no 2 pi jumps
    assert np.all(np.abs(col["pan"] - col["pan_des"]) <= math.pi)
    azimuth = np.arctan2(-col["y"], 20.0 - col["x"])
    off = np.angle(np.exp(1j * (col["pan_des"] - (azimuth - col["heading"]))))
    np.testing.assert_allclose(off, 0.0, atol=1e-9)
    assert np.all((col["pan_error"] > -math.pi) & (col["pan_error"] <= math.pi))
    np.testing.assert_allclose(
        col["pan_error"], col["pan"] - col["pan_des"], rtol=0, atol=1e-12
    )


def test_readme_layout_names_every_subpackage():
    text = (ROOT / "README.md").read_text()
    layout = text[text.index("## Layout") :]
    layout = layout[: layout.find("\n## ", 5) if "\n## " in layout[5:] else None]
    named = set(re.findall(r"^\| `(\w+)/` \|", layout, re.M))
    packages = {p.parent.name for p in (ROOT / "mobile_pointer").glob("*/__init__.py")}
    assert named == packages
    for top in ("cli.py", "errors.py", "values.py", "files.py"):
        assert f"`{top}`" in layout and (ROOT / "mobile_pointer" / top).exists()
