"""The result folder is replaced as a whole, even by a run killed mid-way."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import mobile_pointer as mp
from mobile_pointer.results import folder, write_results
from mobile_pointer.results.folder import FAULT_ENV, FAULT_STEPS, MANIFEST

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

write_results(out, {"tag": tag}, {}, {"files": files})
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
    """Which whole set ``out`` holds: "old" or "new" (fails on a mix); its
    manifest lists exactly that set."""
    names = {p.name for p in out.iterdir()} - {MANIFEST}
    tag = json.loads((out / "summary.json").read_text())["tag"]
    assert names == (OLD if tag == "old" else NEW), names
    for name in names - {"summary.json"}:
        assert (out / name).read_text() == tag, name
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["kind"] == "results" and set(manifest["files"]) == names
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


def _names(folder_path: Path) -> list[str]:
    return sorted(p.name for p in folder_path.iterdir())


@pytest.mark.parametrize(
    "files",
    [
        ["holiday.png", "screenshot.png", "summary.json"],  # only look like results
        ["summary.json", ".out.partial-x1y2z3"],  # an old version's set
        ["notes.txt"],
    ],
)
def test_a_folder_without_the_manifest_is_refused_and_left_alone(tmp_path, files):
    out = tmp_path / "out"
    out.mkdir()
    for name in files:
        (out / name).write_text("mine")
    with pytest.raises(mp.OutputFolderError, match="no .mobile-pointer.json"):
        write_results(out, {"tag": "new"}, {})
    assert _names(out) == sorted(files)
    assert _names(tmp_path) == ["out"]


def test_a_file_the_manifest_does_not_list_is_refused(tmp_path):
    out = tmp_path / "out"
    assert _write(out, "old") == 0
    (out / "holiday.png").write_text("mine")
    with pytest.raises(mp.OutputFolderError, match="holiday.png is not one of"):
        write_results(out, {"tag": "new"}, {})
    assert (out / "holiday.png").read_text() == "mine"


def test_without_exchange_the_fallback_also_replaces_the_whole_set(
    tmp_path, monkeypatch
):
    out = tmp_path / "out"
    assert _write(out, "old") == 0
    monkeypatch.setattr(folder, "_renameat2", lambda a, b, flags: False)
    write_results(out, {"tag": "new"}, {})
    assert _names(out) == sorted([MANIFEST, "summary.json"])
    assert _names(tmp_path) == ["out"]


def test_a_symlink_to_a_folder_stays_and_its_target_is_replaced(tmp_path):
    real = tmp_path / "real"
    assert _write(real, "old") == 0
    link = tmp_path / "link"
    link.symlink_to(real)
    write_results(link, {"tag": "new"}, {})
    assert link.is_symlink()
    assert _names(real) == sorted([MANIFEST, "summary.json"])


def test_the_root_folder_is_refused():
    with pytest.raises(mp.OutputFolderError, match="root folder"):
        folder.check_output_folder(Path("/"))


def test_a_read_only_folder_is_replaced_and_stays_read_only(tmp_path):
    """The staging folder is writable while the set is written; it takes the
    read-only mode at the swap (it used to copy it first: PermissionError)."""
    out = tmp_path / "out"
    assert _write(out, "old") == 0
    os.chmod(out, 0o555)
    staging = folder.new_staging(out)
    assert staging.stat().st_mode & 0o700 == 0o700  # writable while written
    staging.rmdir()
    write_results(out, {"tag": "new"}, {})
    assert out.stat().st_mode & 0o777 == 0o555
    assert json.loads((out / "summary.json").read_text()) == {"tag": "new"}


def test_an_immutable_folder_is_refused_and_nothing_is_lost(tmp_path):
    out = tmp_path / "out"
    assert _write(out, "old") == 0
    made = subprocess.run(["chattr", "+i", str(out)], capture_output=True)
    if made.returncode != 0 and not os.environ.get("CI"):
        pytest.skip(f"chattr is not available here: {made.stderr!r}")
    assert made.returncode == 0, made.stderr
    try:
        with pytest.raises(mp.OutputFolderError, match="cannot replace it"):
            write_results(out, {"tag": "new"}, {})
        assert _set(out) == "old"
        assert _names(tmp_path) == ["out"]
    finally:
        subprocess.run(["chattr", "-i", str(out)], check=True)


def test_two_runs_into_one_new_folder_both_land(tmp_path, monkeypatch):
    """The second run finds the folder made by the first after its check:
    it exchanges with that whole set instead of failing (Directory not empty)."""
    out = tmp_path / "out"
    first = folder.new_staging(out)
    (first / "summary.json").write_text('{"tag": "first"}')
    folder.write_manifest(first, "results", ["summary.json"])
    second = folder.new_staging(out)
    (second / "summary.json").write_text('{"tag": "second"}')
    folder.write_manifest(second, "results", ["summary.json"])
    folder.swap_into_place(first, out)  # both checked while out did not exist
    folder.swap_into_place(second, out)
    assert json.loads((out / "summary.json").read_text()) == {"tag": "second"}
    assert json.loads((second / "summary.json").read_text()) == {"tag": "first"}


def test_folder_permissions_are_kept(tmp_path):
    out = tmp_path / "out"
    out.mkdir(mode=0o750)
    os.chmod(out, 0o750)
    write_results(out, {"tag": "new"}, {})
    assert out.stat().st_mode & 0o777 == 0o750


def test_a_view_that_fails_leaves_the_numbers_and_says_why(tmp_path):
    """A figure that runs out of memory: the CSVs and the summary are written,
    the summary names the view and the error."""
    out = tmp_path / "out"

    def figures(folder):
        raise MemoryError("Unable to allocate 8.9 GiB")

    def recording(folder):
        (folder / "animation.html").write_text("ok")

    paths, failed = write_results(
        out, {"tag": "new"}, {}, {"figures": figures, "animation.html": recording}
    )
    assert failed == {"figures": "MemoryError: Unable to allocate 8.9 GiB"}
    summary = json.loads((out / "summary.json").read_text())
    assert summary["view_errors"] == failed
    assert {p.name for p in paths} == {"summary.json", "animation.html"}
