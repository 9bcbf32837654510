"""``mobile-pointer simulate`` and ``gains``: files, JSON, exit codes."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

REQUIRED_CSV = (
    "t, x, y, heading, speed, yaw_rate, pan, tilt, pan_rate, tilt_rate, "
    "pan_des, tilt_des, pan_rate_des, tilt_rate_des, pan_acc_des, "
    "tilt_acc_des, tau_pan, tau_tilt"
).split(", ")
RUN_KEYS = {
    "gains",
    "tf",
    "error_at_tf",
    "max_abs_error_after_tf",
    "peak_torque",
    "rhs_evaluations",
    "wall_time_s",
}


def _run(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "mobile_pointer", *args],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=cwd,
    )


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sim")
    config = folder / "short.toml"
    config.write_text("[simulation]\nduration = 2.0\noutput_rate = 50\n")
    out = folder / "out"
    result = _run("simulate", "--config", str(config), "--out", str(out), "--json")
    return result, out


def test_simulate_writes_every_output(short_run):
    result, out = short_run
    assert result.returncode == 0, result.stderr
    names = {p.name for p in out.iterdir()}
    assert {
        "summary.json",
        "trajectory_optimal.csv",
        "trajectory_riccati.csv",
        "path.png",
        "states.png",
        "torques.png",
        "errors.png",
        "animation.html",
    } <= names
    assert (out / "animation.html").stat().st_size <= 3 * 1024 * 1024
    assert "MeshCat.Viewer" in (out / "animation.html").read_text()
    assert not any(name.startswith(".partial") for name in names)  # no staging
    manifest = json.loads((out / ".mobile-pointer.json").read_text())
    assert set(manifest["files"]) == names - {".mobile-pointer.json"}
    assert not any(p.name.startswith(".out.partial") for p in out.parent.iterdir())


def test_summary_json_follows_the_contract(short_run):
    result, out = short_run
    summary = json.loads((out / "summary.json").read_text())
    assert json.loads(result.stdout) == summary  # --json: stdout is the document
    assert summary["scenario"]["simulation"]["duration"] == 2.0
    assert summary["scenario"]["target"]["position"] == [100.0, 100.0, 10.0]
    for name in ("optimal", "riccati"):
        run = summary["runs"][name]
        assert RUN_KEYS <= set(run)
        assert set(run["gains"]) == {"pan", "tilt"}
        assert set(run["gains"]["pan"]) == {"kp", "kv"}
    assert summary["runs"]["optimal"]["error_at_tf"]["pan"] <= 0.005
    ratio = summary["comparison"]["initial_torque_ratio_riccati_to_optimal"]["pan"]
    assert ratio > 4


def test_trajectory_csv_parses(short_run):
    _, out = short_run
    with (out / "trajectory_optimal.csv").open() as handle:
        rows = list(csv.reader(handle))
    header, data = rows[0], rows[1:]
    assert set(REQUIRED_CSV) <= set(header)
    assert len(data) == 101  # 2 s at 50 Hz, both ends
    t = [float(r[header.index("t")]) for r in data]
    assert t[0] == 0.0 and t[-1] == pytest.approx(2.0)
    assert all(len(r) == len(header) for r in data)


def test_figures_are_real_pngs(short_run):
    import matplotlib.image

    _, out = short_run
    for name in ("path.png", "states.png", "torques.png", "errors.png"):
        image = matplotlib.image.imread(out / name)
        assert image.shape[0] > 300 and image.shape[1] > 300
        assert image.std() > 0.05  # not a blank canvas


@pytest.mark.parametrize(
    "toml",
    [
        "[target]\nposition = [1, 2]\n",
        "[simulation]\nunknown = 1\n",
        "[gains.pan]\ne_max = nan\n",
    ],
)
def test_bad_scenario_exits_2_and_writes_nothing(tmp_path, toml):
    config = tmp_path / "bad.toml"
    config.write_text(toml)
    out = tmp_path / "out"
    result = _run("simulate", "--config", str(config), "--out", str(out))
    assert result.returncode == 2
    assert "expected" in result.stderr
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["bad.toml"]


def test_bad_scenario_leaves_previous_results_alone(short_run, tmp_path):
    _, out = short_run
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    config = tmp_path / "bad.toml"
    config.write_text("[simulation]\nduration = -3\n")
    result = _run("simulate", "--config", str(config), "--out", str(out))
    assert result.returncode == 2
    assert "simulation.duration" in result.stderr
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_gains_json():
    result = _run("gains", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["optimal"]["pan"]["kp"] == pytest.approx(58.93047120, rel=1e-8)
    assert report["riccati"]["tilt"]["kv"] == pytest.approx(102.7895200, rel=1e-9)
    assumptions = report["assumptions"]
    assert assumptions["horizon"] == 1.0
    assert assumptions["pan"]["e_rate_max"] == 0.01
    assert assumptions["pan"]["Q"] == [[120000.0, 0.0], [0.0, 10000.0]]
    assert len(report["riccati_finite"]["times"]) == len(
        report["riccati_finite"]["pan"]["kp"]
    )


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (["check", "--seed", "-1"], "--seed: -1 is not >= 0"),
        (["check", "--samples", "x"], "--samples: 'x' is not an integer"),
        (["view", "--port", "80"], "--port: 80 is not in 1024..65535"),
    ],
)
def test_bad_arguments_exit_2(args, match):
    result = _run(*args)
    assert result.returncode == 2
    assert match in result.stderr


def test_out_that_is_a_file_exits_2_before_simulating(tmp_path):
    out = tmp_path / "results"
    out.write_text("not a folder")
    result = _run("simulate", "--out", str(out))
    assert result.returncode == 2
    assert "--out" in result.stderr and "is a file" in result.stderr
    assert out.read_text() == "not a folder"


def test_weights_without_an_optimum_name_the_section(tmp_path):
    config = tmp_path / "weights.toml"
    config.write_text(
        "[gains.pan]\nposition_weight = 1e-6\ne_max = 10\n"
        "rate_weight = 1e6\ne_rate_max = 1e-6\n"
    )
    result = _run("gains", "--config", str(config))
    assert result.returncode == 2
    assert "gains.pan" in result.stderr and "interior optimum" in result.stderr


def test_rerun_with_fewer_gain_sets_removes_their_old_trajectories(tmp_path):
    config = tmp_path / "short.toml"
    config.write_text("[simulation]\nduration = 1.0\n")
    out = tmp_path / "out"
    assert _run("simulate", "--config", str(config), "--out", str(out)).returncode == 0
    assert (out / "trajectory_riccati.csv").exists()
    result = _run(
        "simulate", "--config", str(config), "--out", str(out), "--gains", "optimal"
    )
    assert result.returncode == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary["runs"]) == ["optimal"]
    assert sorted(p.name for p in out.glob("trajectory_*.csv")) == [
        "trajectory_optimal.csv"
    ]


def test_torque_over_the_effort_limit_is_warned(short_run):
    result, _ = short_run
    assert "riccati gains: peak pan torque" in result.stderr
    assert "peak pan torque 37.4 N m exceeds the URDF limit 30 N m" in result.stderr


def test_out_under_a_file_exits_2(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = _run("simulate", "--out", str(blocker / "sub"))
    assert result.returncode == 2
    assert "is a file" in result.stderr


def test_result_name_taken_by_a_directory_exits_2_and_moves_nothing(tmp_path):
    config = tmp_path / "short.toml"
    config.write_text("[simulation]\nduration = 1.0\ngains = 'optimal'\n")
    out = tmp_path / "out"
    (out / "summary.json").mkdir(parents=True)
    result = _run("simulate", "--config", str(config), "--out", str(out))
    assert result.returncode == 2
    assert "it holds summary.json and no .mobile-pointer.json" in result.stderr
    assert [p.name for p in out.iterdir()] == ["summary.json"]


def test_arm_starting_on_target_has_no_torque_ratio(tmp_path):
    """Platform at rest, arm already on target: zero initial torques, so the
    Riccati/optimal ratio is undefined (null), not a crash."""
    config = tmp_path / "on_target.toml"
    config.write_text(
        "[target]\nposition = [100.0, 100.0, 0.45]\n"
        "[arm]\ninitial_position = [0.7853981633974483, 0.0]\n"
        "[simulation]\nduration = 1.0\n"
    )
    result = _run(
        "simulate", "--config", str(config), "--out", str(tmp_path / "o"), "--json"
    )
    assert result.returncode == 0, result.stderr
    ratios = json.loads(result.stdout)["comparison"][
        "initial_torque_ratio_riccati_to_optimal"
    ]
    assert ratios["pan"] is None


def test_output_limits_stop_simulate_but_not_gains(tmp_path):
    config = tmp_path / "long.toml"
    config.write_text("[simulation]\nduration = 3600\n")
    assert _run("gains", "--config", str(config)).returncode == 0
    result = _run("simulate", "--config", str(config), "--out", str(tmp_path / "o"))
    assert result.returncode == 2
    assert "animation.frame_rate" in result.stderr and "15000 frames" in result.stderr
    assert not (tmp_path / "o").exists()
