"""The browser tests fail, not skip, without a browser (unless told to skip)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]


def _collect_browser_tests(**env: str) -> subprocess.CompletedProcess:
    environment = {
        key: value
        for key, value in os.environ.items()
        if key not in ("CI", "MOBILE_POINTER_ALLOW_SKIP")
    }
    environment.update(MOBILE_POINTER_CHROMIUM="/nonexistent/chromium", **env)
    return subprocess.run(
        [
            *(sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"),
            str(TESTS / "views" / "test_browser.py"),
        ],
        capture_output=True,
        text=True,
        env=environment,
        cwd=TESTS.parent,
        timeout=120,
    )


def test_a_missing_browser_is_an_error_even_outside_ci():
    result = _collect_browser_tests()  # CI unset
    assert result.returncode not in (0, 5), result.stdout
    assert "/nonexistent/chromium not found" in result.stdout
    assert "MOBILE_POINTER_ALLOW_SKIP=1" in result.stdout


def test_a_missing_browser_skips_when_allowed():
    result = _collect_browser_tests(MOBILE_POINTER_ALLOW_SKIP="1")
    assert result.returncode in (0, 5), result.stdout  # 5: nothing left to run
    assert "browser tests skipped: /nonexistent/chromium not found" in result.stdout
    assert "1 skipped" in result.stdout and "error" not in result.stdout
