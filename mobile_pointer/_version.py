"""The package's version, from the installed metadata (one source: pyproject)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("mobile-pointer")
except PackageNotFoundError:  # pragma: no cover - a bare source tree
    __version__ = "0+unknown"
