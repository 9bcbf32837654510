"""Reading an input file safely: a regular file, of bounded size, never blocking.

Scenarios, robot configs and sweep files are all read here. The type and size
are checked before anything is read, so a device (``/dev/zero``) or a FIFO is
refused instead of read without end or waited on, and a file that grows
while it is read is refused too.
"""

from __future__ import annotations

import os
import stat
import tomllib
from pathlib import Path
from typing import Any

from .errors import InvalidInputError

__all__ = ["MAX_CONFIG_BYTES", "read_text", "read_toml"]

#: Largest configuration file read [bytes] (the paper's scenario is under 4 kB).
MAX_CONFIG_BYTES = 1_000_000


def read_text(
    path: str | Path,
    what: str,
    limit: int = MAX_CONFIG_BYTES,
    error: type[InvalidInputError] = InvalidInputError,
    kind: str = "text",
) -> str:
    """The UTF-8 text of a regular file of at most ``limit`` bytes.

    Args:
        path: The file.
        what: What the file is, for messages (``"scenario file"``).
        limit: Largest size accepted [bytes].
        error: The error raised (its name is ``what``, its value the path).
        kind: The file's format, for messages (``"TOML"``).

    Raises:
        InvalidInputError: Of type ``error``: missing, a directory, a device
            or FIFO, too large, unreadable or not UTF-8.
    """
    name = str(path)
    valid = f"a regular {kind} file of at most {limit} bytes"
    try:
        info = os.stat(path)  # follows symlinks; never blocks, unlike open()
    except FileNotFoundError:
        raise error(what, name, f"an existing {kind} file") from None
    except (OSError, ValueError) as exc:
        raise error(what, name, valid, str(exc)) from None
    if not stat.S_ISREG(info.st_mode):
        kind = "a directory" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        raise error(what, name, valid, kind)
    if info.st_size > limit:
        raise error(what, name, valid, f"{info.st_size} bytes")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as handle:
            if not stat.S_ISREG(os.fstat(handle.fileno()).st_mode):  # replaced
                raise error(what, name, valid, "not a file")
            raw = handle.read(limit + 1)
    except OSError as exc:
        raise error(what, name, "a readable file", exc.strerror or str(exc)) from None
    if len(raw) > limit:  # grew since the check
        raise error(what, name, valid, "too large")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(what, name, "a UTF-8 text file", str(exc)) from None


def read_toml(
    path: str | Path,
    what: str,
    limit: int = MAX_CONFIG_BYTES,
    error: type[InvalidInputError] = InvalidInputError,
) -> dict[str, Any]:
    """A TOML file's tables, read by :func:`read_text`.

    Raises:
        InvalidInputError: Of type ``error``, as :func:`read_text`, or for
            invalid TOML (with the parser's line and column).
    """
    text = read_text(path, what, limit, error, "TOML")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(what, str(path), "valid TOML", str(exc)) from None
    except RecursionError:  # arrays or inline tables nested thousands deep
        raise error(
            what,
            str(path),
            "valid TOML of reasonable depth",
            "arrays or tables nested too deeply to parse",
        ) from None
