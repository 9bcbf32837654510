"""The README's Python quick start runs as written."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

README = Path(__file__).resolve().parents[1] / "README.md"


def test_quick_start_runs(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.DOTALL)
    assert blocks
    monkeypatch.chdir(tmp_path)  # a user's folder, with the examples in it
    (tmp_path / "examples").symlink_to(README.parent / "examples")
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    saved = json.loads((tmp_path / "results-tiago" / "summary.json").read_text())
    assert saved["scenario"]["robot"]["config"] == "tiago"
    for name, tiago in namespace["runs"].items():
        assert tiago.robot_name == "tiago"
        assert set(namespace["figures"]) == {
            "path.png",
            "states.png",
            "torques.png",
            "errors.png",
        }
        assert saved["runs"][name]["error_at_tf"]["pan"] == abs(tiago.error_at_tf.pan)
    run = namespace["run"]
    assert max(abs(e) for e in run.error_at_tf) <= 0.005
    assert all(type(e) is float for e in run.error_at_tf)
    assert namespace["M"].shape == (2, 2) and namespace["h"].shape == (2,)
    # The two models of Eq. 14 agree at the quick start's state.
    np.testing.assert_allclose(
        namespace["hand"].mass_matrix, namespace["M"], atol=1e-15
    )
    np.testing.assert_allclose(namespace["hand"].bias, namespace["h"], atol=1e-13)


def test_readme_gives_the_two_commands_first():
    text = README.read_text()
    first_block = re.search(r"```sh\n(.*?)```", text, re.DOTALL).group(1)
    commands = [line.split("#")[0].strip() for line in first_block.splitlines()]
    assert commands == ["make run", "make test"]
