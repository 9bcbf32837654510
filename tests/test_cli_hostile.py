"""Hostile command lines: each an exit 2 naming the option, before any run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest
from support.cli import HUGE, refusal

from mobile_pointer.cli import main

_error = refusal


@pytest.mark.parametrize("command", ["simulate", "gains"])
@pytest.mark.parametrize(
    ("text", "name"),
    [
        (f"[simulation]\nduration = {HUGE}\n", "simulation.duration = "),
        (f"[arm]\ninitial_velocity = [0, {HUGE}]\n", "arm.initial_velocity = "),
    ],
)
def test_integer_beyond_float_range_exits_2(
    tmp_path, capsys, no_run, command, text, name
):
    config = tmp_path / "s.toml"
    config.write_text(text)
    out = ["--out", str(tmp_path / "o")] if command == "simulate" else []
    err = _error(capsys, command, "--config", str(config), *out)
    assert name in err and "expected" in err
    assert not (tmp_path / "o").exists()


def test_deep_nesting_exits_2(tmp_path, capsys):
    config = tmp_path / "deep.toml"
    config.write_text("x = " + "[" * 100_000 + "]" * 100_000 + "\n")
    err = _error(capsys, "gains", "--config", str(config))
    assert f"--config {config} is invalid" in err and len(err) < 300


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_device_as_config_exits_2(capsys, device):
    err = _error(capsys, "gains", "--config", device)
    assert f"--config {device} is invalid" in err and "regular TOML file" in err


def test_fifo_as_config_exits_2_without_hanging(tmp_path):
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    result = subprocess.run(
        [sys.executable, "-m", "mobile_pointer", "gains", "--config", str(fifo)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 2
    assert f"--config {fifo} is invalid" in result.stderr


@pytest.mark.parametrize("kind", ["dangling", "loop", "under dangling"])
def test_out_at_a_bad_symlink_exits_2_before_the_run(tmp_path, capsys, no_run, kind):
    link = tmp_path / "link"
    if kind == "loop":
        (tmp_path / "other").symlink_to(link)
        link.symlink_to(tmp_path / "other")
    else:
        link.symlink_to(tmp_path / "missing")
    out = link / "sub" if kind == "under dangling" else link
    err = _error(capsys, "simulate", "--out", str(out))
    assert f"--out {out} is invalid" in err
    assert "dangling symbolic link or a loop" in err
    assert not (tmp_path / "missing").exists()


def test_out_with_a_name_over_255_bytes_exits_2(tmp_path, capsys, no_run):
    out = tmp_path / ("a" * 256)
    err = _error(capsys, "simulate", "--out", str(out))
    assert "--out" in err and "a name of 256 bytes" in err
    assert "at most 255 bytes" in err
    assert len(err) < 500  # the path is abbreviated


def test_out_name_that_leaves_no_room_for_staging_exits_2(tmp_path, capsys, no_run):
    out = tmp_path / ("a" * 250)  # fits alone, not with the staging suffix
    err = _error(capsys, "simulate", "--out", str(out))
    assert "--out" in err and "a name of 250 bytes" in err


def test_out_path_over_the_os_limit_exits_2(tmp_path, capsys, no_run):
    out = tmp_path.joinpath(*["d" * 200] * 21)  # over 4096 bytes
    err = _error(capsys, "simulate", "--out", str(out))
    assert "--out" in err and "a path of at most" in err
    assert len(err) < 600
    assert list(tmp_path.iterdir()) == []


def test_out_holding_other_files_is_refused_and_left_alone(tmp_path, capsys, no_run):
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text("{}")
    (out / "notes.txt").write_text("mine")
    err = _error(capsys, "simulate", "--out", str(out))
    assert "no .mobile-pointer.json" in err and "--out" in err
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "summary.json"]


def test_samples_over_the_documented_maximum_exits_2(capsys):
    from mobile_pointer.paper.check import MAX_SAMPLES

    assert MAX_SAMPLES <= 100_000  # was 1000000: minutes
    with pytest.raises(SystemExit) as info:  # argparse
        main(["check", "--samples", str(MAX_SAMPLES + 1)])
    assert info.value.code == 2
    assert f"is not in 1..{MAX_SAMPLES}" in capsys.readouterr().err


@pytest.mark.parametrize(
    "text",
    [
        "[gains.pan]\ne_rate_max = 1e-6\n",
        "[gains.tilt]\ne_rate_max = 1e-6\n",
        "[gains.tilt]\ne_max = 10\n",
    ],
)
def test_documented_gain_range_ends_work(tmp_path, capsys, text):
    config = tmp_path / "g.toml"
    config.write_text(text)
    assert main(["gains", "--config", str(config), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    for name in ("optimal", "riccati"):
        for joint in ("pan", "tilt"):
            assert report[name][joint]["kp"] > 0 and report[name][joint]["kv"] > 0


def test_weights_without_a_resolvable_optimum_name_the_keys_and_reason(
    tmp_path, capsys
):
    config = tmp_path / "g.toml"
    config.write_text(
        "[gains.pan]\nposition_weight = 1e-6\ne_max = 10\n"
        "rate_weight = 1e6\ne_rate_max = 1e-6\n"
    )
    err = _error(capsys, "gains", "--config", str(config))
    assert "gains.pan = " in err and "interior optimum" in err
    assert "1e-07 < lam t_f < 1e+07" in err
    assert "rate_weight / e_rate_max^2" in err and "dominate" in err


@pytest.mark.parametrize(
    "gains",
    [
        "[gains.pan]\nrate_weight = 1e6\n",
        "[gains.pan]\ne_max = 1e-6\nposition_weight = 1e6\ninput_weight = 1e-6\n",
    ],
)
def test_stiff_loop_is_refused_up_front_naming_the_method(tmp_path, capsys, gains):
    """These took 40-60 s with RK45; now refused before any run (the default,
    "auto", runs them on Radau: tests/simulation/test_auto_method.py)."""
    config = tmp_path / "stiff.toml"
    config.write_text(
        gains + "[simulation]\nduration = 2.0\ngains = 'all'\nmethod = 'RK45'\n"
    )
    out = tmp_path / "o"
    start = time.perf_counter()
    err = _error(capsys, "simulate", "--config", str(config), "--out", str(out))
    assert time.perf_counter() - start < 10.0
    assert "simulation.method = 'RK45'" in err and "'Radau' or 'LSODA'" in err
    assert "fastest pole" in err and "200000 right-hand sides" in err
    assert not out.exists()
