"""The output folder: checked before a run, replaced as a whole after it.

Design (Linux): the new set is built in a sibling staging folder
``.<name>.partial-<pid>-XXXX`` and exchanged with the output folder by one
``renameat2(RENAME_EXCHANGE)`` (through ctypes on libc); the staging path
then holds the old set, which is removed. A new output folder is a plain
``rename``. Where the exchange is unsupported (another OS, or a file system
without it) the old folder is first renamed aside and the new one renamed
in: a reader may then find no folder for an instant, but never a mix.
Staging folders of runs that were killed (their process is gone) are
removed by the next run into the same folder.

Because the folder is replaced, an existing one may only hold results of an
earlier run (``RESULT_PATTERNS``); anything else is refused before the run.
"""

from __future__ import annotations

import ctypes
import errno
import fnmatch
import os
import shutil
import signal
import stat
import tempfile
from pathlib import Path

from ..errors import OutputFolderError

__all__ = [
    "FAULT_ENV",
    "FAULT_STEPS",
    "RESULT_PATTERNS",
    "check_output_folder",
    "inject_fault",
    "new_staging",
    "swap_into_place",
]

#: Names an existing output folder may hold (all replaced by the next run).
RESULT_PATTERNS = ("summary.json", "animation.html", "trajectory_*.csv", "*.png")
#: Test hook: the writer kills itself (SIGKILL) at the step this names.
FAULT_ENV = "MOBILE_POINTER_KILL_AT"
#: The steps: a file written, all staged, folders swapped.
FAULT_STEPS = ("writing", "staged", "swapped")
#: Longest result file name, for the path-length check.
_LONGEST_FILE = "trajectory_riccati_finite.csv"
#: Characters the staging name adds to the folder's name.
_STAGING_EXTRA = len("..partial-4194304-") + 8
_VALID = "a new, empty or earlier results folder under a writable directory"
_AT_FDCWD, _RENAME_EXCHANGE = -100, 2


def inject_fault(step: str) -> None:
    """Kill this process at ``step`` if ``$MOBILE_POINTER_KILL_AT`` names it."""
    if os.environ.get(FAULT_ENV) == step:
        os.kill(os.getpid(), signal.SIGKILL)


def _refuse(out: Path, detail: str, valid: str = _VALID) -> OutputFolderError:
    return OutputFolderError("output folder", str(out), valid, detail)


def _check_lengths(out: Path) -> None:
    """Every name and the longest path fit the OS limits (ENAMETOOLONG)."""
    anchor = next(p for p in out.parents if os.path.exists(p))
    name_max = os.pathconf(anchor, "PC_NAME_MAX")
    path_max = os.pathconf(anchor, "PC_PATH_MAX")
    for part in out.parts[1:]:
        size = len(os.fsencode(part))
        limit = name_max - _STAGING_EXTRA if part == out.name else name_max
        if size > limit:
            raise _refuse(
                out,
                f"a name of {size} bytes",
                f"a path whose folder names are at most {name_max} bytes "
                f"(the last at most {name_max - _STAGING_EXTRA})",
            )
    longest = len(os.fsencode(out)) + _STAGING_EXTRA + 1 + len(_LONGEST_FILE)
    if longest >= path_max:
        raise _refuse(
            out,
            f"{len(os.fsencode(out))} bytes",
            f"a path of at most {path_max - 2 - _STAGING_EXTRA - len(_LONGEST_FILE)}"
            " bytes",
        )


def _check_links(out: Path) -> Path:
    """``out`` with symbolic links resolved; refuse dangling links and loops."""
    for path in (out, *out.parents):
        if path.is_symlink() and not path.exists():
            raise _refuse(out, f"{path} is a dangling symbolic link or a loop")
    return Path(os.path.realpath(out))


def _check_contents(out: Path) -> None:
    """An existing folder may hold only results (it is replaced as a whole)."""
    for entry in sorted(out.iterdir()):
        if entry.is_dir() and ".partial-" in entry.name and entry.name[0] == ".":
            continue  # a staging folder of an earlier version
        if entry.is_dir():
            raise _refuse(out, f"{entry} is a directory")
        known = any(fnmatch.fnmatchcase(entry.name, p) for p in RESULT_PATTERNS)
        if entry.is_symlink() or not entry.is_file() or not known:
            raise _refuse(
                out,
                f"{entry} is not a result file, and the folder is replaced as a whole",
            )


def check_output_folder(out_dir: Path) -> Path:
    """Fail early, before any work, if results could not be written.

    ``out_dir`` must be new (under a writable directory), empty, or hold only
    the results of an earlier run; its parent must be writable (the new set
    is staged beside it). Nothing is left behind here.

    Returns:
        The absolute output folder, symbolic links resolved.

    Raises:
        OutputFolderError: Saying what is wrong.
    """
    out = Path(os.path.abspath(out_dir))
    _check_lengths(out)
    out = _check_links(out)
    existing = out
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise _refuse(out, f"{existing} is a file")
    if existing == out:
        _check_contents(out)
        existing = out.parent
    try:  # the only sure test of writability: write (and remove) something
        shutil.rmtree(tempfile.mkdtemp(prefix=".probe-", dir=existing))
    except OSError as exc:
        raise _refuse(out, f"cannot write in {existing}: {exc.strerror}") from None
    return out


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def _remove_stale(out: Path) -> None:
    """Remove staging folders of ``out`` whose process is gone."""
    prefix = f".{out.name}.partial-"
    for entry in out.parent.iterdir():
        if not entry.name.startswith(prefix) or entry.is_symlink():
            continue
        pid_text = entry.name[len(prefix) :].split("-", 1)[0]
        pid = int(pid_text) if pid_text.isdigit() else None
        if pid is None or (pid != os.getpid() and not _alive(pid)):
            shutil.rmtree(entry, ignore_errors=True)


def new_staging(out: Path) -> Path:
    """A fresh staging folder beside ``out`` (stale ones removed first)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale(out)
    staging = Path(
        tempfile.mkdtemp(prefix=f".{out.name}.partial-{os.getpid()}-", dir=out.parent)
    )
    if out.is_dir():  # keep the folder's permissions
        mode = stat.S_IMODE(out.stat().st_mode)
    else:
        umask = os.umask(0o022)
        os.umask(umask)
        mode = 0o777 & ~umask
    os.chmod(staging, mode)
    return staging


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically; False if the system cannot."""
    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (AttributeError, OSError):
        return False
    renameat2.argtypes = [
        ctypes.c_int,
        ctypes.c_char_p,
        ctypes.c_int,
        ctypes.c_char_p,
        ctypes.c_uint,
    ]
    code = renameat2(
        _AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE
    )
    if code == 0:
        return True
    error = ctypes.get_errno()
    if error in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
        return False
    raise OSError(error, os.strerror(error), str(b))


def swap_into_place(staging: Path, out: Path) -> None:
    """Put the complete ``staging`` at ``out``; the old set ends at ``staging``.

    Raises:
        OSError: If the rename fails (``out`` is then unchanged).
    """
    inject_fault("staged")
    if not out.exists():
        os.rename(staging, out)
        staging.mkdir()  # the caller removes it
    elif not _exchange(staging, out):
        aside = Path(tempfile.mkdtemp(prefix=staging.name + "-", dir=out.parent))
        os.rename(out, aside / "old")
        os.rename(staging, out)
        os.rename(aside, staging)
    inject_fault("swapped")
