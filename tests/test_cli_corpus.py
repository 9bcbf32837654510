"""The hostile corpus of issue 21 at the command line: each an exit 2 naming
the key or option at fault, before any run, nothing written.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from support.cli import HUGE, refusal

from mobile_pointer.cli import main
from mobile_pointer.robot.spec import CONFIGS

_error = refusal

ROOT = Path(__file__).resolve().parents[1]


def _simulate_error(capsys, tmp_path, text):
    config = tmp_path / "s.toml"
    config.write_text(text)
    out = tmp_path / "o"
    err = _error(capsys, "simulate", "--config", str(config), "--out", str(out))
    assert not out.exists()
    return err


def test_out_at_the_root_exits_2(capsys, no_run):
    err = _error(capsys, "simulate", "--out", "/")
    assert "--out / is invalid" in err


@pytest.mark.parametrize("key", ["seed", "encoder_counts"])
def test_sensor_integers_beyond_any_range_exit_2(tmp_path, capsys, no_run, key):
    err = _simulate_error(capsys, tmp_path, f"[sensors]\n{key} = {HUGE}\n")
    assert f"sensors.{key} = " in err and "expected" in err


def _target_csv(tmp_path, rows: list[str]) -> str:
    (tmp_path / "track.csv").write_text("t,x,y,z\n" + "\n".join(rows) + "\n")
    return "[target]\nkind = 'csv'\ncsv = 'track.csv'\n"


def test_a_quoted_cell_of_200_kb_exits_2(tmp_path, capsys, no_run):
    text = _target_csv(tmp_path, ["0,1,2,3", '1,"' + "9" * 200_000 + '",2,3'])
    err = _simulate_error(capsys, tmp_path, text)
    assert "target.csv = " in err and "track.csv" in err


def test_a_target_row_at_1e308_exits_2(tmp_path, capsys, no_run):
    text = _target_csv(tmp_path, ["0,1,2,3", "1,1e308,2,3", "2,1,2,3"])
    err = _simulate_error(capsys, tmp_path, text)
    assert "target.csv = " in err and "row 3, column 'x'" in err
    assert "within +-1e+06" in err


def test_a_csv_target_through_the_pivot_names_the_csv_key(tmp_path, capsys):
    # the paper's pivot is 0.3 m above the platform centre, which starts at 0
    text = _target_csv(tmp_path, ["0,0,0,0.3", "1,0,0,0.3", "2,0,0,0.3"])
    err = _simulate_error(capsys, tmp_path, text)
    assert "target.csv" in err and "target.position" not in err


def _route_csv(tmp_path, rows: list[str]) -> str:
    (tmp_path / "route.csv").write_text("t,x,y,heading\n" + "\n".join(rows) + "\n")
    return "[platform]\nkind = 'csv'\ncsv = 'route.csv'\n"


@pytest.mark.parametrize(
    ("rows", "detail"),
    [
        (["0,0,0,0", "1,1e301,0,0", "2,2e301,0,0"], "within +-1e+06"),
        (["0,0,0,0", "1e-300,0,0,0", "2e-300,0,0,0"], "increasing by at least"),
    ],
)
def test_route_values_scipy_cannot_smooth_exit_2(
    tmp_path, capsys, no_run, rows, detail
):
    err = _simulate_error(capsys, tmp_path, _route_csv(tmp_path, rows))
    assert "platform.csv = " in err and detail in err


@pytest.mark.parametrize("content", [b"root:x:0:0:root:/root:/bin/bash\n", bytes(256)])
def test_a_robot_whose_urdf_is_not_xml_exits_2(tmp_path, capsys, no_run, content):
    (tmp_path / "bad.urdf").write_bytes(content)
    text = (CONFIGS / "tiago.toml").read_text()
    lines = [
        'urdf = "bad.urdf"' if line.startswith("urdf = ") else line
        for line in text.splitlines()
    ]
    (tmp_path / "robot.toml").write_text("\n".join(lines) + "\n")
    err = _error(
        capsys,
        "simulate",
        "--robot",
        str(tmp_path / "robot.toml"),
        "--out",
        str(tmp_path / "o"),
    )
    assert "not a URDF" in err and "bad.urdf" in err


def test_urdf_without_the_suffix_is_read_as_a_urdf(tmp_path, capsys):
    from mobile_pointer.robot.model import default_urdf_path

    urdf = tmp_path / "arm.xml"
    shutil.copy(default_urdf_path(), urdf)
    config = tmp_path / "short.toml"
    config.write_text("[simulation]\nduration = 1.0\ngains = 'optimal'\n")
    out = tmp_path / "o"
    argv = ["simulate", "--urdf", str(urdf), "--config", str(config)]
    code = main([*argv, "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    assert (out / "summary.json").is_file()


@pytest.mark.parametrize("name", ["tiagoo", ""])
def test_a_bad_robot_config_names_the_key(tmp_path, capsys, no_run, name):
    err = _simulate_error(capsys, tmp_path, f"[robot]\nconfig = '{name}'\n")
    assert "robot.config = " in err
    assert str(tmp_path) + "'" not in err  # not the scenario's folder


def test_a_scenario_given_as_robot_hints_at_config(tmp_path):
    """``--robot examples/tiago.toml`` is a mistake a user makes: say which flag."""
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "mobile_pointer",
            "simulate",
            "--robot",
            str(ROOT / "examples" / "tiago.toml"),
            "--out",
            str(tmp_path / "out"),
        ],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2, result.stderr
    assert "--robot" in result.stderr and "pass it as --config" in result.stderr
    assert not (tmp_path / "out").exists()


def test_a_mistyped_robot_never_reads_the_scenario_as_its_config(tmp_path):
    """``config = "tiagoo"`` in ``tiagoo.toml``: the name is not a file beside it."""
    scenario = tmp_path / "tiagoo.toml"
    scenario.write_text('[robot]\nconfig = "tiagoo"\n')
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "mobile_pointer",
            "simulate",
            "--config",
            str(scenario),
            "--out",
            str(tmp_path / "out"),
        ],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("robot.config = 'tiagoo'") == 1, result.stderr
    assert "no such file" in result.stderr and "unknown key" not in result.stderr
