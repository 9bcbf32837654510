"""numba's cache folder is named by the sources the compiled code reads."""

from __future__ import annotations

import ast
from pathlib import Path

from mobile_pointer.simulation.fast import cache, dp5, kernels, motion, rows

PACKAGE = Path(cache.__file__).resolve().parents[2]  # mobile_pointer/


def test_a_changed_source_gets_a_new_folder(tmp_path, monkeypatch):
    sources = [tmp_path / "a.py", tmp_path / "b.py"]
    for path in sources:
        path.write_text("X = 1\n")
    monkeypatch.setattr(cache, "SOURCES", tuple(sources))
    monkeypatch.setattr(cache, "_HERE", tmp_path)
    first = cache.cache_folder()
    assert cache.cache_folder() == first
    sources[1].write_text("X = 2\n")
    second = cache.cache_folder()
    assert second != first
    assert first.parent == second.parent == tmp_path / "__pycache__"


def test_the_compiled_functions_cache_in_that_folder():
    folder = cache.cache_folder()
    for function in (
        kernels.prepare,
        motion.platform_state,
        dp5.integrate,
        rows.sample,
    ):
        assert Path(function._cache._cache_path).is_relative_to(folder)


def test_every_file_the_compiled_modules_import_from_is_hashed():
    """A constant taken from another module is frozen into the compiled
    code: that module's source must be part of the folder's name."""
    hashed = {Path(p).resolve() for p in cache.SOURCES}
    for module in (kernels, motion, dp5, rows):
        tree = ast.parse(Path(module.__file__).read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level > 0:
                base = Path(module.__file__).resolve().parent
                for _ in range(node.level - 1):
                    base = base.parent
                target = base.joinpath(*(node.module or "").split("."))
                candidates = [target.with_suffix(".py"), target / "__init__.py"]
                found = [c for c in candidates if c.exists()]
                assert found, (module.__name__, node.module)
                if found[0].name == "__init__.py":  # a package: its defining module
                    continue
                assert found[0] in hashed, (module.__name__, found[0])
