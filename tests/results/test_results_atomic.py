"""The result folder is replaced as a whole, even by a run killed mid-way."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from mobile_pointer.results.folder import FAULT_ENV, FAULT_STEPS

from mobile_pointer.results import write_results
from mobile_pointer.results import folder

# A writer whose file names and contents depend on its tag, so a mix of two
# sets shows: "old" writes trajectory_riccati.csv, "new" trajectory_optimal.csv.
WRITER = """
import sys
from pathlib import Path
from mobile_pointer.results import write_results

out, tag = Path(sys.argv[1]), sys.argv[2]
names = {
    "old": ["trajectory_riccati.csv", "a.png"],
    "new": ["trajectory_optimal.csv", "b.png"],
}

def files(folder):
    for name in names[tag]:
        (folder / name).write_text(tag)
    (folder / "animation.html").write_text(tag)

write_results(out, {"tag": tag}, {}, [files])
"""
OLD = {"summary.json", "trajectory_riccati.csv", "a.png", "animation.html"}
NEW = {"summary.json", "trajectory_optimal.csv", "b.png", "animation.html"}


def _write(out: Path, tag: str, kill_at: str | None = None) -> int:
    env = dict(os.environ)
    env.pop(FAULT_ENV, None)
    if kill_at:
        env[FAULT_ENV] = kill_at
    return subprocess.run(
        [sys.executable, "-c", WRITER, str(out), tag], env=env, timeout=60
    ).returncode


def _set(out: Path) -> str:
    """Which whole set ``out`` holds: "old" or "new" (fails on a mix)."""
    names = {p.name for p in out.iterdir()}
    tag = json.loads((out / "summary.json").read_text())["tag"]
    assert names == (OLD if tag == "old" else NEW), names
    for name in names - {"summary.json"}:
        assert (out / name).read_text() == tag, name
    return tag


def _staging(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if ".partial-" in p.name)


@pytest.mark.parametrize(
    ("step", "seen"), [("writing", "old"), ("staged", "old"), ("swapped", "new")]
)
def test_killed_run_leaves_a_whole_set_and_the_next_run_cleans_up(tmp_path, step, seen):
    assert step in FAULT_STEPS
    out = tmp_path / "out"
    assert _write(out, "old") == 0 and _set(out) == "old"
    assert _write(out, "new", kill_at=step) == -signal.SIGKILL
    assert _set(out) == seen
    assert len(_staging(tmp_path)) == 1  # the killed run's, left behind
    assert _write(out, "new") == 0
    assert _set(out) == "new"
    assert _staging(tmp_path) == []  # cleaned by the next run
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_killed_first_run_leaves_no_folder(tmp_path):
    out = tmp_path / "out"
    assert _write(out, "new", kill_at="staged") == -signal.SIGKILL
    assert not out.exists()
    assert _write(out, "new") == 0 and _set(out) == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_live_writers_staging_is_kept(tmp_path):
    out = tmp_path / "out"
    live = tmp_path / f".out.partial-{os.getppid()}-abcdefgh"  # a live process
    live.mkdir()
    dead_pid = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
    ).stdout.strip()
    dead = tmp_path / f".out.partial-{dead_pid}-abcdefgh"
    dead.mkdir()
    write_results(out, {"tag": "new"}, {})
    assert live.exists() and not dead.exists()


def test_old_versions_staging_inside_the_folder_goes_with_the_old_set(tmp_path):
    out = tmp_path / "out"
    (out / ".out.partial-x1y2z3").mkdir(parents=True)  # left by a killed run
    (out / "summary.json").write_text("{}")
    write_results(out, {"tag": "new"}, {})
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]


def test_without_exchange_the_fallback_also_replaces_the_whole_set(
    tmp_path, monkeypatch
):
    out = tmp_path / "out"
    out.mkdir()
    (out / "trajectory_riccati.csv").write_text("old")
    monkeypatch.setattr(folder, "_exchange", lambda a, b: False)
    write_results(out, {"tag": "new"}, {})
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_symlink_to_a_folder_stays_and_its_target_is_replaced(tmp_path):
    real = tmp_path / "real"
    real.mkdir()
    (real / "a.png").write_text("old")
    link = tmp_path / "link"
    link.symlink_to(real)
    write_results(link, {"tag": "new"}, {})
    assert link.is_symlink()
    assert sorted(p.name for p in real.iterdir()) == ["summary.json"]


def test_folder_permissions_are_kept(tmp_path):
    out = tmp_path / "out"
    out.mkdir(mode=0o750)
    os.chmod(out, 0o750)
    write_results(out, {"tag": "new"}, {})
    assert out.stat().st_mode & 0o777 == 0o750
