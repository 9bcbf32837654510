"""Bad input is refused before the heavy stack loads (tracker issue 22, item 6).

Each case runs ``mobile_pointer.cli.main`` in a fresh interpreter and lists
the modules it imported: checking the arguments, the scenario file and the
sweep file must not load meshcat, numba, Dask, pyarrow, matplotlib, SciPy's
splines and solvers, or the URDF and mesh readers. Deterministic: what is
imported, not how long it takes. (Pinocchio, ~0.15 s, still loads: the
scenario's choices live beside the dynamics and robots that use it.)
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

# Top-level packages a refusal must not import.
HEAVY = (
    "dask",
    "distributed",
    "matplotlib",
    "meshcat",
    "numba",
    "pyarrow",
    "trimesh",
    "yourdfpy",
)
# SciPy's heavy parts (the splines, the special functions, the solvers).
HEAVY_SCIPY = (
    "scipy.integrate",
    "scipy.interpolate",
    "scipy.optimize",
    "scipy.special",
)

PROGRAM = """
import json, sys
from mobile_pointer.cli import main
try:
    code = main(json.loads(sys.argv[1]))
except SystemExit as exc:
    code = exc.code
heavy = json.loads(sys.argv[2])
scipy_parts = json.loads(sys.argv[3])
loaded = sorted(
    m for m in sys.modules
    if m.split('.')[0] in heavy or '.'.join(m.split('.')[:2]) in scipy_parts
)
print(json.dumps({"code": code, "loaded": loaded}), file=sys.__stdout__)
"""


def _refuse(argv: list[str]) -> tuple[int, list[str], str]:
    """Run ``main(argv)`` in a new interpreter: its exit code, heavy modules, stderr."""
    done = subprocess.run(
        [
            sys.executable,
            "-c",
            PROGRAM,
            json.dumps(argv),
            json.dumps(HEAVY),
            json.dumps(HEAVY_SCIPY),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout.strip().splitlines()[-1])
    return result["code"], result["loaded"], done.stderr


@pytest.fixture
def files(tmp_path):
    """A scenario with a misspelt key, one with a bad value, a bad sweep file."""
    bad_key = tmp_path / "bad_key.toml"
    bad_key.write_text("[simulation]\nduraton = 1\n")
    bad_value = tmp_path / "bad_value.toml"
    bad_value.write_text("[simulation]\nduration = -1\n")
    bad_sweep = tmp_path / "bad_sweep.toml"
    bad_sweep.write_text(
        'gains = "optimal"\n[[axis]]\nkey = "controller.rat"\nvalues = [50.0]\n'
    )
    return {
        "bad_key": str(bad_key),
        "bad_value": str(bad_value),
        "bad_sweep": str(bad_sweep),
        "missing": str(tmp_path / "missing.toml"),
        "out": str(tmp_path / "out"),
    }


SCENARIO_CASES = [
    ("bad_key", "simulation.duraton"),
    ("bad_value", "simulation.duration"),
    ("missing", "--config"),
]


@pytest.mark.parametrize(("config", "named"), SCENARIO_CASES)
@pytest.mark.parametrize("command", ["simulate", "gains", "view"])
def test_bad_scenario_refused_before_the_stack_loads(files, command, config, named):
    argv = [command, "--config", files[config]]
    if command == "simulate":
        argv += ["--out", files["out"]]
    code, loaded, err = _refuse(argv)
    assert code == 2, err
    assert f"mobile-pointer: error: {named}" in err
    assert "Traceback" not in err
    assert loaded == []


@pytest.mark.parametrize(
    ("config", "named"),
    [("bad_sweep", "axis[0].key = 'controller.rat'"), ("missing", "--config")],
)
def test_bad_sweep_file_refused_before_the_stack_loads(files, config, named):
    code, loaded, err = _refuse(
        ["sweep", "--config", files[config], "--out", files["out"]]
    )
    assert code == 2, err
    assert f"mobile-pointer: error: {named}" in err
    assert "Traceback" not in err
    assert loaded == []


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["simulate", "--bogus"], "--bogus"),
        (["check", "--samples", "0"], "--samples"),
    ],
)
def test_argparse_error_refused_before_the_stack_loads(argv, named):
    code, loaded, err = _refuse(argv)
    assert code == 2, err
    assert named in err
    assert loaded == []


@pytest.mark.parametrize("argv", [["--help"], ["simulate", "--help"]])
def test_help_loads_nothing_heavy(argv):
    code, loaded, err = _refuse(argv)
    assert code == 0, err
    assert loaded == []
