"""Parquet store of a sweep: one file per finished chunk, written atomically.

``OUT/cases/part-NNNN.parquet``: each is written under a temporary name and
renamed (``os.replace``), so a chunk is on disk whole or not at all; a sweep
killed at any moment leaves only whole chunks (and perhaps a temporary file,
removed on the next start).
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from ..errors import OutputFolderError

__all__ = ["ResultStore"]

_PART = re.compile(r"part-(\d+)\.parquet")


class ResultStore:
    """The chunks of one sweep in ``folder / "cases"``.

    Args:
        folder: The output folder (created if missing).
        schema: The rows' schema.

    Raises:
        OutputFolderError: If the folder cannot be created or written.
    """

    def __init__(self, folder: str | Path, schema: pa.Schema) -> None:
        self.folder = Path(folder) / "cases"
        self.schema = schema
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputFolderError(
                "output folder", str(folder), "a writable folder", str(exc)
            ) from None
        for stale in self.folder.glob(".part-*.tmp"):
            stale.unlink()
        numbers = [
            int(m.group(1)) for p in self.parts() if (m := _PART.fullmatch(p.name))
        ]
        self._next = max(numbers, default=-1) + 1

    def parts(self) -> list[Path]:
        """The chunk files, in the order they were written."""
        return sorted(p for p in self.folder.iterdir() if _PART.fullmatch(p.name))

    def done_ids(self) -> set[str]:
        """Ids of the cases stored so far."""
        ids: set[str] = set()
        for part in self.parts():
            ids.update(pq.read_table(part, columns=["case_id"]).column(0).to_pylist())
        return ids

    def write(self, rows: list[dict[str, Any]]) -> Path:
        """Append one chunk; returns its path."""
        table = pa.Table.from_pylist(rows, schema=self.schema)
        path = self.folder / f"part-{self._next:04d}.parquet"
        temporary = self.folder / f".{path.name}.tmp"
        with open(temporary, "wb") as handle:
            pq.write_table(table, handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, path)
        self._next += 1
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
