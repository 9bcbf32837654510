"""Where numba keeps the fast path's compiled code, and how a process loads it.

numba checks a cached function against its own file only, so the cache
folder is named by a hash of every source the compiled code reads
(``SOURCES``) and of numba's version: any change compiles afresh (about 30 s
of CPU, once). The folder is the package's ``__pycache__`` if writable, else
``$NUMBA_CACHE_DIR``, ``~/.cache/mobile-pointer`` or the temporary folder.

A function's cached code loads at its first call: :func:`load_once` pays it
in a warm-up run, timed apart. numba would set up its whole compiler first
(0.5-0.6 s of a 0.7-0.9 s load on 2026-12-18, ``benchmarks/load.py``), which
compiled code does not use: the fast path's functions load as
:class:`LoadingCache`, starting only numba's runtime (0.3-0.4 s in all).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import logging
import os
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numba
from numba.core import config as numba_config
from numba.core.caching import FunctionCache
from numba.core.registry import CPUDispatcher
from numba.core.runtime import rtsys

__all__ = [
    "SOURCES",
    "LoadingCache",
    "cache_folder",
    "compile_notice",
    "compiled_here",
    "is_cold",
    "is_loaded",
    "load_lightly",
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


class LoadingCache(FunctionCache):
    """numba's cache of one function, loaded without setting up the compiler.

    numba's ``Cache.load_overload`` refreshes the target context first (its
    lowering registries, for a compile); a load needs only the runtime
    (NRT), which the refresh would start. A miss returns None, and numba
    compiles as ever (refreshing the context then).
    """

    def load_overload(self, sig: Any, target_context: Any) -> Any:
        """The cached code of signature ``sig``, or None (numba compiles)."""
        try:  # numba's private steps of a load (checked in test_load.py)
            guard = self._guard_against_spurious_io_errors
            load = self._load_overload
        except AttributeError:  # another numba: its own load, compiler and all
            return super().load_overload(sig, target_context)
        rtsys.initialize(target_context)  # what the refresh did for the load
        with guard():
            return load(sig, target_context)


def load_lightly(package: str) -> int:
    """Make the package's cached numba functions load as :class:`LoadingCache`.

    Each function keeps its cache (its folder, its index): only the class
    changes, which adds no state (making new caches would cost 13 ms).

    Returns:
        How many functions it changed.
    """
    count = 0
    for name, module in tuple(sys.modules.items()):
        if not name.startswith(f"{package}."):
            continue
        for value in vars(module).values():
            function_cache = getattr(value, "_cache", None)
            if (
                isinstance(value, CPUDispatcher)
                and type(function_cache) is FunctionCache  # numba's own, enabled
                and value.py_func.__module__ == name
            ):
                function_cache.__class__ = LoadingCache
                count += 1
    return count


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
            numba's cache (about 0.3 s), or compile on a cold one.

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
