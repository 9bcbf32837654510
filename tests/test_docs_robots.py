"""docs/robots.md's walkthrough "Adding your own robot", run as written.

Every fenced block of the section, in order, in one temporary folder that
holds a copy of ``examples/mast/`` and ``examples/mast_scenario.toml`` (so
the paths of the text resolve, and the output folders land there): each
``sh`` line runs in bash (``mobile-pointer view`` as a server, whose page is
fetched before SIGTERM stops it), each ``python`` block in this Python and
its output must be the ``text`` block after it, and the ``toml`` block must
be the config file itself.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import textwrap
import time
import urllib.request
from pathlib import Path

import pyarrow.parquet as pq
import pytest

ROOT = Path(__file__).resolve().parents[1]
HEADING = "## Adding your own robot"
BIN = Path(sys.executable).parent
FENCE = re.compile(r"^( *)```(\w+)\n(.*?)^\1```", re.M | re.S)


def _section() -> str:
    text = (ROOT / "docs" / "robots.md").read_text()
    start = text.index(HEADING)
    end = text.find("\n## ", start + len(HEADING))
    return text[start : end if end > 0 else None]


def _blocks() -> list[tuple[str, str]]:
    """``(language, text)`` of every fenced block, dedented, in order."""
    return [(m[2], textwrap.dedent(m[3])) for m in FENCE.finditer(_section())]


def _environment() -> dict[str, str]:
    env = dict(os.environ, MPLBACKEND="Agg")
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    return env


def _view(command: str, cwd: Path) -> None:
    """Start the live view, fetch the page it prints, stop it with SIGTERM."""
    with subprocess.Popen(
        ["bash", "-c", f"exec {command}"],
        cwd=cwd,
        env=_environment(),
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    ) as process:
        try:
            url = None
            deadline = time.monotonic() + 300
            while url is None and time.monotonic() < deadline:
                line = process.stdout.readline()
                assert line or process.poll() is None, "the view ended"
                found = re.search(r"open (http://127\.0\.0\.1:\d+/\S*) in a", line)
                url = found and found.group(1)
            assert url, "the view printed no address"
            with urllib.request.urlopen(url, timeout=30) as page:
                assert page.status == 200
                assert b"meshcat" in page.read().lower()
            process.send_signal(signal.SIGTERM)
            assert process.wait(timeout=60) == 0
        finally:
            if process.poll() is None:
                process.kill()


def _shell(block: str, cwd: Path) -> None:
    for line in block.splitlines():
        command = line.strip()
        if not command or command.startswith("#"):
            continue
        if command.startswith("mobile-pointer view"):
            _view(command, cwd)
            continue
        done = subprocess.run(
            ["bash", "-c", command],
            cwd=cwd,
            env=_environment(),
            capture_output=True,
            text=True,
            timeout=900,
        )
        assert done.returncode == 0, (command, done.stderr)


def _python(block: str, cwd: Path) -> str:
    done = subprocess.run(
        [sys.executable, "-c", block],
        cwd=cwd,
        env=_environment(),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, (block, done.stderr)
    return done.stdout


@pytest.fixture
def workspace(tmp_path: Path) -> Path:
    """A folder laid out like the repository's root, as far as the text goes."""
    examples = tmp_path / "examples"
    shutil.copytree(ROOT / "examples" / "mast", examples / "mast")
    shutil.copy(ROOT / "examples" / "mast_scenario.toml", examples)
    return tmp_path


def test_the_walkthrough_has_every_step():
    languages = [language for language, _ in _blocks()]
    assert languages.count("sh") == 4 and languages.count("python") == 3
    assert languages.count("toml") == 1
    commands = " ".join(text for language, text in _blocks() if language == "sh")
    for command in ("simulate --robot", "view --robot", "sweep --config"):
        assert f"mobile-pointer {command} examples/mast/" in commands, command


@pytest.mark.slow
def test_every_block_of_the_walkthrough_runs_as_written(workspace):
    blocks = _blocks()
    printed: str | None = None
    for (language, text), after in zip(blocks, [*blocks[1:], ("", "")], strict=True):
        if language == "toml":
            assert text == (ROOT / "examples" / "mast" / "mast.toml").read_text()
        elif language == "sh":
            _shell(text, workspace)
        elif language == "python":
            printed = _python(text, workspace)
            assert after[0] == "text", "a Python block without its output"
            assert printed == after[1], printed
        else:
            assert language == "text" and printed is not None, language
            printed = None
    assert (workspace / "results-mast" / "animation.html").stat().st_size > 10_000
    figures = sorted(p.name for p in (workspace / "results-mast").glob("*.png"))
    assert figures == ["errors.png", "path.png", "states.png", "torques.png"]
    cases = pq.read_table(workspace / "results-mast-sweep" / "cases")
    assert cases.num_rows == 4
