"""Progress of a sweep on stderr: a bar on a terminal, plain lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """Counts finished and failed cases and reports rate and ETA.

    Args:
        total: Cases to run in this session (an estimate: the last line
            says how many ran).
        stream: Where to write (stderr by default).
        interval: Seconds between plain lines (when not a terminal).
        clock: The time source (for tests).
    """

    def __init__(
        self,
        total: int,
        stream: TextIO | None = None,
        interval: float = 10.0,
        clock: object = time.monotonic,
    ) -> None:
        self.total = total
        self.stream = stream if stream is not None else sys.stderr
        self.interval = interval
        self._clock = clock
        self.start = self._now()
        self._last = self.start
        self.done = 0
        self.failed = 0
        self._said = 0
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def _now(self) -> float:
        return float(self._clock())  # type: ignore[operator]

    def line(self) -> str:
        """``done/total, failed, rate [cases/s], ETA [s]``."""
        elapsed = max(self._now() - self.start, 1e-9)
        rate = self.done / elapsed
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        return (
            f"{self.done}/{self.total} cases, {self.failed} failed, "
            f"{rate:.3g} cases/s, ETA {eta:.0f} s"
        )

    def update(self, done: int, failed: int) -> None:
        """Add ``done`` finished cases, ``failed`` of which failed."""
        self.done += done
        self.failed += failed
        now = self._now()
        if self.tty:
            width = 30
            filled = round(width * self.done / max(self.total, 1))
            bar = "#" * filled + "-" * (width - filled)
            self.stream.write(f"\r[{bar}] {self.line()}  ")
            self.stream.flush()
        elif now - self._last >= self.interval or self.done >= self.total:
            self._last = now
            self._said = self.done
            print(self.line(), file=self.stream, flush=True)

    def close(self) -> None:
        """End the bar's line, or say the last count if no line has."""
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
        elif self._said != self.done:
            self.total = self.done  # the estimate was high (duplicates)
            print(self.line(), file=self.stream, flush=True)
