"""The documentation site builds with ``mkdocs build --strict``, as ``make docs``.

Strict mode turns every warning into a failure: a link to a page that does
not exist, a markdown cross-reference (``[name][mobile_pointer.x.y]``) that
resolves to nothing, a docstring that names a parameter the signature lacks.
The second test shows that strictness is real by breaking a reference.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# Material for MkDocs prints an end-of-life banner unless told not to.
ENV = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}


def mkdocs_build(config: Path, site: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [
            *(sys.executable, "-m", "mkdocs", "build", "--strict"),
            *("--config-file", str(config), "--site-dir", str(site)),
        ],
        cwd=config.parent,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_site_builds_strict_with_every_api_page(tmp_path):
    site = tmp_path / "site"
    done = mkdocs_build(ROOT / "mkdocs.yml", site)
    log = done.stdout + done.stderr
    assert done.returncode == 0, log
    assert "WARNING" not in log, log
    assert (site / "index.html").is_file()
    # Each layer's page holds that layer's objects, rendered from docstrings.
    expected = {
        "api/index.html": "mobile_pointer.load_scenario",
        "api/robot/index.html": "mobile_pointer.robot.HeadRobot",
        "api/simulation/index.html": "mobile_pointer.simulation.PointingSimulation",
        "api/sweeps/index.html": "mobile_pointer.sweeps.run_sweep",
        "api/views/index.html": "mobile_pointer.views.recording_html",
    }
    for page, anchor in expected.items():
        assert f'id="{anchor}"' in (site / page).read_text(), (page, anchor)


def test_a_broken_cross_reference_fails_the_build(tmp_path):
    # The project's mkdocstrings setup on one page whose reference is broken.
    config = (ROOT / "mkdocs.yml").read_text()
    config = config[: config.index("\nnav:")]
    config = config.replace("docs_dir: docs", f"docs_dir: {tmp_path / 'docs'}")
    config = config.replace("paths: [.]", f"paths: [{ROOT}]")
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "index.md").write_text(
        "# Probe\n\nSee [the loader][mobile_pointer.no_such_function].\n\n"
        "::: mobile_pointer.values\n"
    )
    (tmp_path / "mkdocs.yml").write_text(config)
    done = mkdocs_build(tmp_path / "mkdocs.yml", tmp_path / "site")
    log = done.stdout + done.stderr
    assert done.returncode != 0, log
    assert "mobile_pointer.no_such_function" in log, log
    assert "in strict mode" in log, log
