"""The output folder: checked before a run, replaced as a whole after it.

Design (Linux): the new set is built in a sibling staging folder
``.<name>.partial-<pid>-XXXX`` and exchanged with the output folder by one
``renameat2(RENAME_EXCHANGE)`` (ctypes on libc), then removed; a new
folder is a ``renameat2(RENAME_NOREPLACE)``, so two runs into one new folder
never lose a set. Without the exchange (another OS or file system) the old
folder is renamed aside first: a reader may find none for an instant, never
a mix. Staging folders of killed runs are removed by the next run.

An existing folder must prove it holds only what this tool wrote: the
manifest (``MANIFEST``) the writer leaves names its kind (results or a
sweep) and every file; a folder without it, or with a file it does not
list, is refused before any work.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import json
import os
import shutil
import signal
import stat
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import Any, Literal

from ..errors import OutputFolderError

__all__ = [
    "FAULT_ENV",
    "FAULT_STEPS",
    "MANIFEST",
    "FolderKind",
    "check_output_folder",
    "inject_fault",
    "new_staging",
    "read_manifest",
    "swap_into_place",
    "write_manifest",
]

#: The file a writer leaves in its folder: its kind and every file it wrote.
MANIFEST = ".mobile-pointer.json"
#: What a folder holds: a simulation's results, or a sweep's rows.
FolderKind = Literal["results", "sweep"]
#: Test hook: the writer kills itself (SIGKILL) at the step this names.
FAULT_ENV = "MOBILE_POINTER_KILL_AT"
#: The steps: a file written, all staged, folders swapped.
FAULT_STEPS = ("writing", "staged", "swapped")
#: Longest result file name, for the path-length check.
_LONGEST_FILE = "trajectory_riccati_finite.csv"
#: Characters the staging name adds to the folder's name.
_STAGING_EXTRA = len("..partial-4194304-") + 8
_VALID = {
    "results": "a new or empty folder, or one that holds results written by "
    "mobile-pointer (its manifest lists them), under a writable folder",
    "sweep": "a new or empty folder, or this sweep's own folder (its manifest "
    "names the sweep), under a writable folder",
}
_AT_FDCWD, _RENAME_NOREPLACE, _RENAME_EXCHANGE = -100, 1, 2


def inject_fault(step: str) -> None:
    """Kill this process at ``step`` if ``$MOBILE_POINTER_KILL_AT`` names it."""
    if os.environ.get(FAULT_ENV) == step:
        os.kill(os.getpid(), signal.SIGKILL)


def _refuse(
    out: Path, detail: str, kind: FolderKind = "results", valid: str = ""
) -> OutputFolderError:
    return OutputFolderError("output folder", str(out), valid or _VALID[kind], detail)


def read_manifest(folder: Path) -> dict[str, Any] | None:
    """A folder's manifest, or None if it has none (or an unreadable one)."""
    path = folder / MANIFEST
    try:
        if path.is_symlink() or not path.is_file() or path.stat().st_size > 1 << 20:
            return None
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or not isinstance(data.get("files"), list):
        return None
    return data


def write_manifest(
    folder: Path, kind: FolderKind, files: Iterable[str], **extra: Any
) -> None:
    """Leave the manifest: the folder's kind, every file, and ``extra``."""
    from .._version import __version__

    document = {
        "kind": kind,
        "written_by": f"mobile-pointer {__version__}",
        "files": sorted(set(files) - {MANIFEST}),
        **extra,
    }
    temporary = folder / f"{MANIFEST}.tmp"
    temporary.write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")
    os.replace(temporary, folder / MANIFEST)


def _check_lengths(out: Path, kind: FolderKind) -> None:
    """Every name and the longest path fit the OS limits (ENAMETOOLONG)."""
    anchor = next((p for p in out.parents if os.path.exists(p)), Path("/"))
    name_max = os.pathconf(anchor, "PC_NAME_MAX")
    path_max = os.pathconf(anchor, "PC_PATH_MAX")
    for part in out.parts[1:]:
        size = len(os.fsencode(part))
        limit = name_max - _STAGING_EXTRA if part == out.name else name_max
        if size > limit:
            raise _refuse(
                out,
                f"a name of {size} bytes",
                kind,
                f"a path whose folder names are at most {name_max} bytes "
                f"(the last at most {name_max - _STAGING_EXTRA})",
            )
    longest = len(os.fsencode(out)) + _STAGING_EXTRA + 1 + len(_LONGEST_FILE)
    if longest >= path_max:
        raise _refuse(
            out,
            f"{len(os.fsencode(out))} bytes",
            kind,
            f"a path of at most {path_max - 2 - _STAGING_EXTRA - len(_LONGEST_FILE)}"
            " bytes",
        )


def _check_links(out: Path, kind: FolderKind) -> Path:
    """``out`` with symbolic links resolved; refuse dangling links and loops."""
    for path in (out, *out.parents):
        if path.is_symlink() and not path.exists():
            raise _refuse(out, f"{path} is a dangling symbolic link or a loop", kind)
    return Path(os.path.realpath(out))


def _check_contents(out: Path, kind: FolderKind) -> None:
    """An existing folder may hold only what its manifest lists."""
    entries = sorted(out.iterdir())
    if not entries:
        return
    manifest = read_manifest(out)
    if manifest is None:
        raise _refuse(
            out,
            f"it holds {entries[0].name} and no {MANIFEST}: it is no folder "
            "mobile-pointer wrote, and it would be replaced as a whole",
            kind,
        )
    if manifest.get("kind") != kind:
        raise _refuse(
            out, f"it holds a mobile-pointer {manifest.get('kind')}, not {kind}", kind
        )
    listed = {*manifest["files"], MANIFEST}
    for entry in entries:
        if entry.name not in listed:
            raise _refuse(
                out,
                f"{entry.name} is not one of the files mobile-pointer wrote there",
                kind,
            )
        if entry.is_symlink():
            raise _refuse(out, f"{entry.name} is a symbolic link", kind)


def check_output_folder(out_dir: Path, kind: FolderKind = "results") -> Path:
    """Fail early, before any work, if results could not be written.

    ``out_dir`` must be new (under a writable directory), empty, or hold
    what mobile-pointer wrote there before (its manifest of the same kind
    lists every file); its parent must be writable (the new set is staged
    beside it). Nothing is created here.

    Returns:
        The absolute output folder, symbolic links resolved.

    Raises:
        OutputFolderError: Saying what is wrong.
    """
    out = Path(os.path.abspath(out_dir))
    if out.parent == out:
        raise _refuse(out, "the root folder has no parent to stage beside", kind)
    _check_lengths(out, kind)
    out = _check_links(out, kind)
    if out.parent == out:
        raise _refuse(out, "the root folder has no parent to stage beside", kind)
    existing = out
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise _refuse(out, f"{existing} is a file", kind)
    if existing == out:
        try:
            _check_contents(out, kind)
        except PermissionError as exc:
            raise _refuse(out, f"cannot read it: {exc.strerror}", kind) from None
        existing = out.parent
    try:  # the only sure test of writability: write (and remove) something
        shutil.rmtree(tempfile.mkdtemp(prefix=".probe-", dir=existing))
    except OSError as exc:
        raise _refuse(
            out, f"cannot write in {existing}: {exc.strerror}", kind
        ) from None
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
    """A fresh staging folder beside ``out`` (stale ones removed first).

    It is private and writable while the set is written; :func:`swap_into_place`
    gives it the output folder's permissions.
    """
    out.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale(out)
    return Path(
        tempfile.mkdtemp(prefix=f".{out.name}.partial-{os.getpid()}-", dir=out.parent)
    )


def _mode(out: Path) -> int:
    """The permissions the output folder keeps (a new one: the umask's)."""
    with contextlib.suppress(OSError):
        return stat.S_IMODE(out.stat().st_mode)
    umask = os.umask(0o022)
    os.umask(umask)
    return 0o777 & ~umask


def _renameat2(a: Path, b: Path, flags: int) -> bool:
    """``renameat2(a, b, flags)``; False if the system cannot."""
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
    code = renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), flags)
    if code == 0:
        return True
    error = ctypes.get_errno()
    if error in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
        return False
    raise OSError(error, os.strerror(error), str(b))


def swap_into_place(staging: Path, out: Path) -> None:
    """Put the complete ``staging`` at ``out``; the old set ends at ``staging``.

    Raises:
        OutputFolderError: If the folders cannot be renamed (``out`` is then
            unchanged).
    """
    os.chmod(staging, _mode(out))
    inject_fault("staged")
    try:
        _swap(staging, out)
    except OSError as exc:
        raise _refuse(out, f"cannot replace it: {exc.strerror}") from None
    inject_fault("swapped")


def _swap(staging: Path, out: Path) -> None:
    if not out.exists():
        try:  # a new folder; another run may have made it since the check
            if not _renameat2(staging, out, _RENAME_NOREPLACE):
                os.rename(staging, out)
            staging.mkdir()  # the caller removes it
            return
        except OSError as exc:
            if exc.errno not in (errno.EEXIST, errno.ENOTEMPTY):
                raise
        _check_contents(out, "results")  # the other run's: replace it whole
    if not _renameat2(staging, out, _RENAME_EXCHANGE):
        aside = Path(tempfile.mkdtemp(prefix=staging.name + "-", dir=out.parent))
        os.rename(out, aside / "old")
        os.rename(staging, out)
        os.rename(aside, staging)
