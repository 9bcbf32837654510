"""Where numba keeps the fast path's compiled code: a folder per version.

numba checks a cached function against its own file only, not against the
compiled functions and constants it takes from other files, so an edit to
:mod:`.motion` would leave :mod:`.dp5`'s cached code stale. The cache folder
is therefore named by a hash of every source the compiled code reads
(``SOURCES``) and of numba's version: any change there compiles afresh
(about 30 s of CPU, once). The folder is the package's ``__pycache__`` if writable, else
``$NUMBA_CACHE_DIR``, ``~/.cache/mobile-pointer`` or the temporary folder.

numba loads a function's cached code (or compiles it) at its first call, so
the first run of a process would pay it inside its integration time:
:func:`load_once` pays it in a warm-up run instead, timed apart.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import logging
import os
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numba
from numba.core import config as numba_config

__all__ = [
    "SOURCES",
    "cache_folder",
    "compile_notice",
    "compiled_here",
    "is_cold",
    "is_loaded",
    "load_once",
]

_HERE = Path(__file__).resolve().parent
_PACKAGE = _HERE.parents[1]
#: The files whose code or constants the compiled functions use: the compiled
#: modules of this folder, the formulas modules numba compiles
#: (``jit.FORMULAS``) and the modules constants are frozen from. (The driver
#: and the path run in Python: an edit there compiles nothing.)
SOURCES = (
    *(
        _HERE / f"{name}.py"
        for name in (
            "jit",
            "tables",
            "layout",
            "motion",
            "kernels",
            "events",
            "dp5",
            "rows",
        )
    ),
    *(
        _PACKAGE / layer / "formulas.py"
        for layer in ("robot", "motion", "pointing", "control")
    ),
    _PACKAGE / "motion" / "curve_formulas.py",
    _PACKAGE / "pointing" / "head_chain_formulas.py",
    _PACKAGE / "pointing" / "head_formulas.py",
    _HERE.parent / "samples.py",  # COLUMN
    _HERE.parent / "piecewise.py",  # DIVERGED_RATE
    _HERE.parent / "stops.py",  # IMPACT_SPEED, RELEASE_TOLERANCE
    _PACKAGE / "dynamics" / "stop_formulas.py",
)


@functools.cache
def cache_folder() -> Path:
    """The first writable folder for this version of the sources (found once)."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in SOURCES:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    name = f"numba-{digest.hexdigest()[:16]}"
    user = os.environ.get("NUMBA_CACHE_DIR")
    bases = [
        _HERE / "__pycache__",
        *([Path(user)] if user else []),
        Path.home() / ".cache" / "mobile-pointer",
        Path(tempfile.gettempdir()) / f"mobile-pointer-{os.getuid()}",
    ]
    for base in bases:
        folder = base / name
        with contextlib.suppress(OSError):
            folder.mkdir(parents=True, exist_ok=True)
            if os.access(folder, os.W_OK):
                return folder
    return Path(tempfile.mkdtemp(prefix="mobile-pointer-numba-"))


@contextlib.contextmanager
def compiled_here() -> Iterator[Path]:
    """Numba's cache folder set while the compiled modules are imported.

    numba picks a function's cache folder when it is decorated; the setting
    is restored afterwards, so other numba code in the process is not moved.
    """
    folder = cache_folder()
    previous = numba_config.CACHE_DIR  # type: ignore[attr-defined]
    numba_config.CACHE_DIR = str(folder)  # type: ignore[attr-defined]
    try:
        yield folder
    finally:
        numba_config.CACHE_DIR = previous  # type: ignore[attr-defined]


#: The measured cold compile on this project's 2-core machines [s of CPU].
COMPILE_SECONDS = 35
#: Seconds between the "still compiling" lines.
TICK_SECONDS = 10.0
_announced = False
_loaded = False


def is_cold(folder: Path) -> bool:
    """Whether numba has cached nothing in ``folder`` yet (a first run)."""
    return not any(folder.rglob("*.nbi"))  # numba nests them a level down


@contextlib.contextmanager
def compile_notice(folder: Path) -> Iterator[None]:
    """Say on stderr (the ``mobile_pointer`` log) that a cold compile runs.

    Once per process, only when the cache is cold: a line before, one every
    ``TICK_SECONDS`` while it lasts, and one with the time it took.
    """
    global _announced
    if _announced or not is_cold(folder):
        yield
        return
    _announced = True
    log = logging.getLogger("mobile_pointer")
    log.warning(
        "compiling the fast path once (about %d s; later runs load it from %s) ...",
        COMPILE_SECONDS,
        folder,
    )
    start = time.monotonic()
    done = threading.Event()

    def tick() -> None:
        while not done.wait(TICK_SECONDS):
            log.warning("... still compiling (%.0f s)", time.monotonic() - start)

    ticker = threading.Thread(target=tick, name="compile-notice", daemon=True)
    ticker.start()
    try:
        yield
    finally:
        done.set()
        ticker.join()
        log.warning("compiled the fast path in %.0f s", time.monotonic() - start)


def is_loaded() -> bool:
    """Whether this process has loaded (or compiled) the compiled code."""
    return _loaded


def load_once(warm_up: Callable[[], object]) -> float:
    """Load the compiled code in this process, before a run is timed.

    Args:
        warm_up: A tiny run of the compiled path: its first calls load
            numba's cache (about 0.5 s), or compile on a cold one.

    Returns:
        The seconds it took [s]; 0 once the process has loaded it.
    """
    global _loaded
    if _loaded:
        return 0.0
    start = time.perf_counter()
    warm_up()
    _loaded = True
    return time.perf_counter() - start
