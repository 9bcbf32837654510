"""Reading a numeric CSV table (recorded routes, target tracks) strictly.

Every problem names the file, the row (the header is row 1) and the column:
a missing file or column, a cell too long to be a number, a value that is
not a finite number or is out of range, too few rows, and times that do not
increase by at least ``MIN_TIME_STEP``.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path

from ..errors import InvalidInputError

__all__ = ["MAX_COORDINATE", "MAX_TABLE_BYTES", "MIN_TIME_STEP", "read_table"]

#: Largest table read [bytes] (about a day of 100 Hz odometry).
MAX_TABLE_BYTES = 64 * 2**20
#: Largest |value| of a coordinate or time [m, rad, s]: the scenario's own
#: bound on distances (1000 km), far beyond any run, and far below where the
#: smoothing and the pointing's arithmetic lose their numbers.
MAX_COORDINATE = 1e6
#: Least time between two rows [s] (a megahertz record).
MIN_TIME_STEP = 1e-6
#: Longest cell read [characters] (a number needs a few tens).
_MAX_CELL = 100


def read_table(
    path: str | Path,
    columns: Sequence[str],
    min_rows: int = 2,
    time_column: str = "t",
) -> dict[str, list[float]]:
    """The named columns of a CSV file with a header line, as floats.

    Args:
        path: The file.
        columns: Column names that must be present (others are ignored).
        min_rows: Fewest data rows accepted.
        time_column: A column that must strictly increase (empty: none).

    Returns:
        ``{column: values}`` in file order.

    Raises:
        InvalidInputError: Naming the file, and the row and column at fault.
    """
    path = Path(path)
    name = str(path)
    if not path.is_file():
        raise InvalidInputError(name, name, "an existing regular CSV file")
    size = path.stat().st_size
    if size > MAX_TABLE_BYTES:
        raise InvalidInputError(
            name, f"{size} bytes", f"a file of at most {MAX_TABLE_BYTES} bytes"
        )
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidInputError(
            name, name, "a readable UTF-8 CSV file", str(exc)
        ) from None
    except csv.Error as exc:  # e.g. a quoted cell of megabytes
        raise InvalidInputError(
            name, name, "a CSV file of numbers", f"the CSV reader stopped: {exc}"
        ) from None
    if not rows:
        raise InvalidInputError(name, "empty", f"a header line naming {list(columns)}")
    header = [cell.strip() for cell in rows[0]]
    missing = [c for c in columns if c not in header]
    if missing:
        raise InvalidInputError(
            name,
            header,
            f"a header with the columns {list(columns)}",
            f"row 1: missing column(s) {missing}",
        )
    index = {c: header.index(c) for c in columns}
    data: dict[str, list[float]] = {c: [] for c in columns}
    for number, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue  # a blank line
        for column, k in index.items():
            cell = row[k].strip() if k < len(row) else ""
            try:
                value = float(cell) if len(cell) <= _MAX_CELL else math.nan
            except ValueError:
                value = math.nan
            if not math.isfinite(value) or abs(value) > MAX_COORDINATE:
                raise InvalidInputError(
                    name,
                    cell,
                    f"numbers within +-{MAX_COORDINATE:g} in every cell",
                    f"row {number}, column {column!r}",
                )
            data[column].append(value)
        if time_column and len(data[time_column]) > 1:
            times = data[time_column]
            if not times[-1] >= times[-2] + MIN_TIME_STEP:
                raise InvalidInputError(
                    name,
                    times[-1],
                    f"times increasing by at least {MIN_TIME_STEP:g} s",
                    f"row {number}, column {time_column!r}: after {times[-2]:.17g}",
                )
    count = len(data[columns[0]])
    if count < min_rows:
        raise InvalidInputError(
            name, f"{count} data rows", f"at least {min_rows} data rows"
        )
    return data
