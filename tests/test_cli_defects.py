"""Command-line defects a new user met (issue 9): version, one-sentence errors."""

from __future__ import annotations

import subprocess
import sys

import mobile_pointer as mp


def _cli(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mobile_pointer", *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=cwd,
    )


def test_version_is_the_package_version():
    from importlib.metadata import version

    result = _cli("--version")
    assert result.returncode == 0
    assert result.stdout.strip() == f"mobile-pointer {mp.__version__}"
    assert mp.__version__ == version("mobile-pointer")


def test_overhead_target_exits_2_with_one_sentence(tmp_path):
    config = tmp_path / "overhead.toml"
    config.write_text("[target]\nposition = [0.0, 0.0, 20.0]\n")
    result = _cli("simulate", "--config", str(config), "--out", str(tmp_path / "o"))
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr
    assert lines[0].count("expected") == 1
    assert "target.position" in lines[0] and "pan is undefined" in lines[0]
    assert not (tmp_path / "o").exists()


def test_file_errors_name_the_option(tmp_path):
    result = _cli("gains", "--config", str(tmp_path / "missing.toml"))
    assert result.returncode == 2
    assert "--config" in result.stderr and "missing.toml" in result.stderr
