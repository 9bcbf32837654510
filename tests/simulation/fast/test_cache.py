"""numba's cache folder is named by the sources the compiled code reads."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

from mobile_pointer.simulation.fast import (
    cache,
    dp5,
    jit,
    kernels,
    layout,
    motion,
    rows,
)

PACKAGE = Path(cache.__file__).resolve().parents[2]  # mobile_pointer/


def test_a_changed_source_gets_a_new_folder(tmp_path, monkeypatch):
    sources = [tmp_path / "a.py", tmp_path / "b.py"]
    for path in sources:
        path.write_text("X = 1\n")
    monkeypatch.setattr(cache, "SOURCES", tuple(sources))
    monkeypatch.setattr(cache, "_HERE", tmp_path)
    # The folder is found once per process; a new process (here: a cleared
    # cache) sees the edited source.
    cache.cache_folder.cache_clear()
    try:
        first = cache.cache_folder()
        assert cache.cache_folder() == first
        sources[1].write_text("X = 2\n")
        cache.cache_folder.cache_clear()
        second = cache.cache_folder()
    finally:
        cache.cache_folder.cache_clear()  # the real sources again, after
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


def _defining_file(module_path: Path, name: str) -> Path:
    """The file that defines ``name`` imported from a module or a package.

    A package's ``__init__`` re-exports: follow its ``from .x import name``
    to the module that assigns or defines it.
    """
    if module_path.name != "__init__.py":
        return module_path
    tree = ast.parse(module_path.read_text())
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if name in {alias.name for alias in node.names}:
                target = module_path.parent.joinpath(*(node.module or "").split("."))
                found = target.with_suffix(".py")
                if not found.exists():
                    found = target / "__init__.py"
                return _defining_file(found, name)
    return module_path


def test_every_file_the_compiled_modules_import_from_is_hashed():
    """A function or constant taken from another module is compiled or frozen
    into the compiled code: that module's source must be part of the folder's
    name, re-exports followed to where the name is defined."""
    hashed = {Path(p).resolve() for p in cache.SOURCES}
    checked = 0
    for module in (kernels, motion, dp5, rows, layout, jit):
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
                for alias in node.names:
                    defining = _defining_file(found[0], alias.name)
                    if defining.name == "__init__.py":
                        continue  # a module imported whole, e.g. `formulas`
                    assert defining in hashed, (module.__name__, alias.name)
                    checked += 1
    assert checked > 30
    for formulas in jit.FORMULAS:
        assert Path(formulas.__file__).resolve() in hashed, formulas.__name__


def test_every_module_with_compiled_functions_is_hashed():
    from numba.core.registry import CPUDispatcher

    from mobile_pointer.simulation import fast

    hashed = {Path(p).resolve() for p in cache.SOURCES}
    for path in Path(fast.__file__).parent.glob("*.py"):
        module = importlib.import_module(f"mobile_pointer.simulation.fast.{path.stem}")
        compiled = [v for v in vars(module).values() if isinstance(v, CPUDispatcher)]
        if any(f.py_func.__module__ == module.__name__ for f in compiled):
            assert path.resolve() in hashed, path.name
