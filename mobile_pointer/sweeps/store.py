"""Parquet store of a sweep: one folder, one sweep, whole chunks only.

``OUT/cases/part-<time>-<pid>-<random>.parquet``: each chunk is written
under a temporary name and renamed (``os.replace``), so a chunk is on disk
whole or not at all, and two writers' names never collide. The folder
belongs to one sweep: its manifest (``results.folder.MANIFEST``, kind
``sweep``) names the sweep by a hash of its file's content, and an
exclusive lock (``OUT/.sweep.lock``, held while the sweep runs, freed by the
system if it is killed) keeps a second sweep out. Both are checked before
any cluster starts; a folder that holds anything else is refused.
"""

from __future__ import annotations

import fcntl
import os
import re
import secrets
import time
from pathlib import Path
from typing import IO, Any

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from ..errors import OutputFolderError
from ..results.folder import check_output_folder, read_manifest, write_manifest

__all__ = ["LOCK", "ResultStore"]

#: The lock file a running sweep holds.
LOCK = ".sweep.lock"
_PART = re.compile(r"part-\d+-\d+-[0-9a-f]+\.parquet")
_TEMPORARY = re.compile(r"\.part-(\d+)-.*\.tmp")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class ResultStore:
    """The chunks of one sweep in ``folder / "cases"``.

    Args:
        folder: The output folder (created if missing).
        schema: The rows' schema.
        sweep: The sweep's identity (``spec.sweep_identity``).
        description: What the manifest says of the sweep (its file, axes).

    Raises:
        OutputFolderError: If the folder cannot be used: it holds anything
            but this sweep's rows, another sweep writes into it, or it
            cannot be created or written. Nothing is created then.
    """

    def __init__(
        self,
        folder: str | Path,
        schema: pa.Schema,
        sweep: str,
        description: dict[str, Any] | None = None,
    ) -> None:
        out = check_output_folder(Path(folder), "sweep")
        manifest = read_manifest(out)
        if manifest is not None and manifest.get("sweep") != sweep:
            owner = manifest.get("description", {}).get("sweep file")
            raise OutputFolderError(
                "output folder",
                str(out),
                "a new or empty folder, or this sweep's own",
                f"it holds the rows of another sweep ({owner}, "
                f"{str(manifest.get('sweep'))[:12]}...); give another --out",
            )
        self.root = out
        self.folder = out / "cases"
        self.schema = schema
        self._sweep = sweep
        self._description = description or {}
        self._lock: IO[str] | None = None
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            self._lock = self._hold_lock()
            self._extra: set[str] = set()
            if manifest is not None:
                self._extra = set(manifest["files"]) - {"cases", LOCK}
            self._write_manifest()
        except OSError as exc:
            self.close()
            raise OutputFolderError(
                "output folder", str(out), "a writable folder", exc.strerror or ""
            ) from None
        for stale in self.folder.iterdir():  # temporary chunks of dead writers
            match = _TEMPORARY.fullmatch(stale.name)
            if match and not _alive(int(match.group(1))):
                stale.unlink()

    def _hold_lock(self) -> IO[str]:
        handle = open(self.root / LOCK, "a+", encoding="utf-8")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            holder = handle.read().strip() or "another process"
            handle.close()
            raise OutputFolderError(
                "output folder",
                str(self.root),
                "a folder no other sweep is writing into",
                f"a sweep is running into it now ({holder})",
            ) from None
        handle.seek(0)
        handle.truncate()
        handle.write(f"pid {os.getpid()}\n")
        handle.flush()
        return handle

    def _write_manifest(self) -> None:
        write_manifest(
            self.root,
            "sweep",
            {"cases", LOCK, *self._extra},
            sweep=self._sweep,
            description=self._description,
        )

    def add_files(self, paths: list[Path]) -> None:
        """Name files written beside the rows (the figures) in the manifest."""
        self._extra |= {Path(p).name for p in paths}
        self._write_manifest()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def close(self) -> None:
        """Free the folder for the next sweep (the system frees it if killed)."""
        if self._lock is not None:
            fcntl.flock(self._lock, fcntl.LOCK_UN)
            self._lock.close()
            self._lock = None

    def parts(self) -> list[Path]:
        """The chunk files, in the order they were written."""
        return sorted(p for p in self.folder.iterdir() if _PART.fullmatch(p.name))

    def done_ids(self) -> set[str]:
        """Ids of the cases stored so far."""
        ids: set[str] = set()
        for part in self.parts():
            ids.update(pq.read_table(part, columns=["case_id"]).column(0).to_pylist())
        return ids

    def write(self, rows: list[dict[str, Any]] | pa.RecordBatch) -> Path:
        """Append one chunk (rows, or a record batch of the schema); its path."""
        if isinstance(rows, pa.RecordBatch):
            table = pa.Table.from_batches([rows]).select(self.schema.names)
            table = table.cast(self.schema)
        else:
            table = pa.Table.from_pylist(rows, schema=self.schema)
        name = f"part-{time.time_ns()}-{os.getpid()}-{secrets.token_hex(4)}.parquet"
        path = self.folder / name
        temporary = self.folder / f".part-{os.getpid()}-{name}.tmp"
        with open(temporary, "wb") as handle:
            pq.write_table(table, handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, path)
        return path

    def read(self, ids: set[str] | None = None) -> pa.Table:
        """Every stored row (only those with ``ids`` if given), sorted by case."""
        parts = self.parts()
        if not parts:
            return self.schema.empty_table()
        table = pa.concat_tables(
            pq.read_table(p).select(self.schema.names) for p in parts
        )
        if ids is not None:
            table = table.filter(pc.is_in(table["case_id"], pa.array(sorted(ids))))
        return table.sort_by("case")
