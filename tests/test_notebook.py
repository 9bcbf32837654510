"""examples/tutorial.ipynb runs top to bottom and shows what the package computes.

The notebook is executed with nbclient in a kernel of this interpreter (a
kernel spec written for the test, so no other ``python3`` spec is picked up),
from a temporary working folder. Its printed pan error at t_f is compared with
a run made here, and the sweep's row for the scenario's own horizon with it.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

import mobile_pointer as mp

nbclient = pytest.importorskip("nbclient")
nbformat = pytest.importorskip("nbformat")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "examples" / "tutorial.ipynb"
KERNEL = "mobile-pointer-test"
FLOAT = r"([-+0-9.e]+)"


def test_the_committed_notebook_has_no_outputs():
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(notebook)
    code = [c for c in notebook.cells if c.cell_type == "code"]
    assert code
    assert all(c.outputs == [] and c.execution_count is None for c in code)


def _kernel_spec(folder: Path) -> None:
    spec = folder / "kernels" / KERNEL
    spec.mkdir(parents=True)
    argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    spec.joinpath("kernel.json").write_text(
        json.dumps({"argv": argv, "display_name": KERNEL, "language": "python"})
    )


def _text(cell) -> str:
    return "".join(o.get("text", "") for o in cell.outputs if o.output_type == "stream")


@pytest.mark.slow
def test_the_tutorial_runs_and_prints_the_package_numbers(tmp_path, monkeypatch):
    jupyter = tmp_path / "jupyter"
    _kernel_spec(jupyter)
    monkeypatch.setenv("JUPYTER_PATH", str(jupyter))
    monkeypatch.setenv("JUPYTER_PLATFORM_DIRS", "1")  # no migration warning
    work = tmp_path / "work"
    work.mkdir()
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        notebook,
        kernel_name=KERNEL,
        timeout=300,
        resources={"metadata": {"path": str(work)}},
    )
    client.execute()

    code = [c for c in notebook.cells if c.cell_type == "code"]
    for cell in code:
        assert not [o for o in cell.outputs if o.output_type == "error"], cell.source
    printed = "\n".join(_text(c) for c in code)

    # The summary's number, as a run here computes it.
    scenario = mp.load_scenario(ROOT / "examples" / "paper.toml")
    here = mp.summarize(mp.simulate(mp.robot_for(scenario), scenario, "optimal"))
    pan = here.to_json()["error_at_tf"]["pan"]
    match = re.search(rf"pan error at t_f: {FLOAT} rad", printed)
    assert match, printed
    assert float(match.group(1)) == pytest.approx(pan, rel=1e-12)

    # Four figures inline, and the recording in an iframe of its own.
    images = [o for c in code for o in c.outputs if "image/png" in o.get("data", {})]
    assert len(images) == 4
    frames = [
        o["data"]["text/html"]
        for c in code
        for o in c.outputs
        if "text/html" in o.get("data", {})
    ]
    assert len(frames) == 1 and frames[0].startswith("<div><iframe srcdoc=")
    assert len(frames[0]) > 100_000  # the meshes and the animation inlined

    # Five sweep rows; the one at the scenario's horizon is the run above.
    rows = re.findall(rf"t_f = {FLOAT} s: \|e_pan\(t_f\)\| = {FLOAT} rad", printed)
    assert [float(h) for h, _ in rows] == [0.5, 1.0, 1.5, 2.0, 3.0], printed
    assert float(dict(rows)["1.0"]) == pytest.approx(pan, rel=1e-12)
    # What the closing cell says of them: only t_f = 0.5 s misses e_max at
    # t_f, and the error left at t_f falls as the horizon grows.
    errors = [float(e) for _, e in rows]
    e_max = scenario.gains.pan.e_max
    assert errors[0] > e_max > max(errors[1:])
    assert errors == sorted(errors, reverse=True)
    assert "5 cases on 1 worker at tcp://127.0.0.1:" in printed
    # Nothing written into the working folder (the sweep's is temporary).
    assert list(work.iterdir()) == []
