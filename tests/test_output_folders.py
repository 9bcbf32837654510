"""Every output folder the docs create: beside the others, and git-ignored.

A documented command writing inside another's folder (``results/drone``
inside ``results/``) made that folder one the next ``make run`` refuses.
"""

from __future__ import annotations

import argparse
import re
import subprocess
from pathlib import Path

import pytest

from mobile_pointer.cli_parser import build_parser

ROOT = Path(__file__).resolve().parents[1]
PLACEHOLDERS = {"DIR", "OUT", "FILE", "PATH", "FOLDER"}


def _documented() -> dict[str, str]:
    """``{folder: where it is documented}`` for every output folder."""
    found: dict[str, str] = {}
    texts = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    texts += sorted((ROOT / "examples").glob("*.toml"))
    texts += sorted((ROOT / "examples").glob("*.py"))
    for path in texts:
        text = path.read_text()
        for folder in re.findall(r"--out[ =]([\w./-]+)", text):
            # an absolute folder (a cluster's shared one) is not in the clone
            if folder.strip("]`") not in PLACEHOLDERS and not folder.startswith("/"):
                found.setdefault(folder.rstrip("/`"), path.name)
        # a script's own default: ``Path(... else "results-x")``
        for folder in re.findall(r'else (?:Path\()?"(results[\w./-]*)"', text):
            found.setdefault(folder, path.name)
    parser = build_parser(
        {name: print for name in ("simulate", "view", "gains", "check", "sweep")}
    )
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                for option in sub._actions:
                    if "--out" in option.option_strings:
                        found.setdefault(option.default, f"{name} --out default")
    return found


FOLDERS = _documented()


def test_the_documented_folders_are_found():
    assert {"results", "results-sweep", "results-drone", "results-paper"} <= set(
        FOLDERS
    ), FOLDERS


@pytest.mark.parametrize("folder", sorted(FOLDERS))
def test_no_output_folder_lies_in_another(folder):
    for other in FOLDERS:
        assert not Path(folder).is_relative_to(other) or folder == other, (
            f"{folder} ({FOLDERS[folder]}) is inside {other} ({FOLDERS[other]})"
        )


@pytest.mark.parametrize("folder", sorted(FOLDERS))
def test_every_output_folder_is_git_ignored(folder):
    checked = subprocess.run(
        ["git", "check-ignore", "--no-index", "-q", f"{folder}/summary.json"],
        cwd=ROOT,
        capture_output=True,
    )
    assert checked.returncode == 0, f"{folder} ({FOLDERS[folder]}) is not ignored"
