"""The sweep figures and the robustness study's figure and tables (issue 22.11).

Each figure is read back through matplotlib (its artists, their rendered
extents) and compared with quantities computed here from the table or from
the scenario's key specs, never with values the plotting code produced.
"""

from __future__ import annotations

import importlib.util
import math
import re
import sys
import tomllib
import warnings
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pyarrow as pa
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.text import Text

from mobile_pointer.scenario.conditions import ControllerConfig
from mobile_pointer.scenario.schema import JointGainsConfig
from mobile_pointer.sweeps.cases import expand_cases
from mobile_pointer.sweeps.engine import row_schema
from mobile_pointer.sweeps.spec import parse_sweep
from mobile_pointer.views.sweep_plots import save_sweep_figures

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
E_MAX = 0.005  # the paper's e_max on both joints [rad]


def _sweep(name: str, **changes):
    """An example sweep file, with top-level keys changed."""
    data = tomllib.loads((EXAMPLES / name).read_text()) if name else {}
    return parse_sweep({**data, **changes}, EXAMPLES, str(EXAMPLES / name))


def _table(spec, error_of, failed=lambda inputs: False) -> pa.Table:
    """Rows of the sweep's cases with made-up metrics (the store's schema).

    ``error_of(inputs)`` gives the (pan, tilt) max |e| after t_f of a case.
    """
    cases = expand_cases(spec)
    rows = []
    for case in cases:
        row = {"case": case.index, "case_id": case.id, "gains": case.gains}
        row.update(case.inputs)
        if failed(case.inputs):
            row["error"] = "UnstableLoopError: pan rate over 1000 rad/s"
            rows.append(row)
            continue
        pan, tilt = error_of(case.inputs)
        for joint, late in (("pan", pan), ("tilt", tilt)):
            row[f"max_error_after_tf.{joint}"] = late
            row[f"error_at_tf.{joint}"] = 0.6 * late
            row[f"rms_error_after_tf.{joint}"] = 0.3 * late
            row[f"applied_peak_torque.{joint}"] = 6.0
            row[f"e_max.{joint}"] = E_MAX
            row[f"kp.{joint}"] = 39.4
            row[f"kv.{joint}"] = 12.55
        row["max_error_after_tf"] = max(pan, tilt)
        row["worst_error_ratio"] = max(pan, tilt) / E_MAX
        row["tolerance_met_at_tf"] = 0.6 * max(pan, tilt) <= E_MAX
        row["tolerance_met"] = max(pan, tilt) <= E_MAX
        rows.append(row)
    return pa.Table.from_pylist(rows, schema=row_schema(cases[0]))


@pytest.fixture
def drawn(monkeypatch):
    """Every figure saved while the test runs, drawn on an Agg canvas."""
    figures: list[Figure] = []
    save = Figure.savefig

    def keep(self, *args, **kwargs):
        figures.append(self)
        return save(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", keep)
    return figures


def _render(figure: Figure):
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    return canvas.get_renderer()


def _drawn_texts(figure: Figure, monkeypatch) -> list[tuple[str, object]]:
    """The texts a draw of the figure paints, with their rendered extents."""
    painted = []
    draw = Text.draw

    def record(self, renderer):
        if self.get_visible() and self.get_text().strip():
            painted.append((self.get_text(), self.get_window_extent(renderer)))
        return draw(self, renderer)

    with monkeypatch.context() as patch:
        patch.setattr(Text, "draw", record)
        FigureCanvasAgg(figure).draw()
    return painted


def _only(figures: list[Figure]) -> Figure:
    assert len(figures) == 1
    return figures[0]


def _distribution(figures: list[Figure]) -> Figure:
    """A random sweep's first figure (the convergence figure follows it)."""
    assert len(figures) == 2
    return figures[0]


def _unit(spec_field) -> str:
    return spec_field.metadata["spec"].bound.unit


# 1. The Monte Carlo figure: every text inside, the plots use the height.


def _monte_carlo_table():
    spec = _sweep("sweep_monte_carlo.toml", samples=200)

    def error(inputs):
        mass = inputs["model_error.payload_mass"]
        return 0.003 + 0.05 * mass, 0.003 + 0.4 * mass

    return spec, _table(spec, error, lambda i: i["arm.initial_position[0]"] > 3.1)


@pytest.mark.filterwarnings("ignore:constrained_layout not applied")  # see `caught`
def test_monte_carlo_texts_inside_and_axes_use_the_height(tmp_path, drawn, monkeypatch):
    spec, table = _monte_carlo_table()
    with warnings.catch_warnings(record=True) as caught:  # checked last
        warnings.simplefilter("always")
        save_sweep_figures(spec, table, tmp_path)
    figure = _distribution(drawn)
    texts = _drawn_texts(figure, monkeypatch)
    renderer = _render(figure)
    page = figure.bbox
    assert any("case" in text for text, _ in texts)  # the worst cases are listed
    for text, box in texts:
        assert box.x0 >= page.x0 - 1 and box.x1 <= page.x1 + 1, text[:60]
        assert box.y0 >= page.y0 - 1 and box.y1 <= page.y1 + 1, text[:60]
    plots = [ax for ax in figure.axes if ax.axison]
    assert len(plots) == 2
    for ax in plots:  # each plot takes at least half of the figure's height
        assert ax.get_window_extent(renderer).height >= 0.5 * page.height
    # No empty band: the plots, their labels and the texts cover the height.
    spans = sorted(
        [(b.y0, b.y1) for b in (ax.get_tightbbox(renderer) for ax in plots)]
        + [(b.y0, b.y1) for _, b in texts]
    )
    covered, top = 0.0, page.y0
    for low, high in spans:
        low, high = max(low, top), min(high, page.y1)
        covered += max(0.0, high - low)
        top = max(top, high)
    assert covered >= 0.9 * page.height
    assert not [str(w.message) for w in caught]  # e.g. a layout that collapsed


def test_histogram_counts_every_case(tmp_path, drawn):
    # The smallest error of a real 8-case run: 10**log10(x) rounds above it,
    # and bins starting there left that case out of the histogram.
    smallest = 0.017145992863763636
    assert 10 ** np.log10(smallest) > smallest
    errors = iter([smallest, 0.127, 0.176, 0.205, 0.281, 0.314, 0.502, 0.559])
    spec = _sweep("sweep_monte_carlo.toml", samples=8)
    table = _table(spec, lambda inputs: (0.001, next(errors)))
    save_sweep_figures(spec, table, tmp_path)
    figure = _distribution(drawn)
    histogram = next(ax for ax in figure.axes if ax.get_ylabel() == "cases")
    assert sum(p.get_height() for p in histogram.patches) == table.num_rows


# 2. Swept axes: a readable name and the unit of the key's spec.


def test_one_axis_label_has_the_unit_of_the_key(tmp_path, drawn):
    spec = _sweep(
        "",
        gains_only=True,
        axis=[{"key": "gains.pan.e_rate_max", "values": [0.005, 0.01, 0.02]}],
    )
    table = _table(spec, lambda inputs: (0.003, 0.003))
    save_sweep_figures(spec, table, tmp_path)
    unit = _unit(JointGainsConfig.__dataclass_fields__["e_rate_max"])
    assert unit == "rad/s"
    labels = [ax.get_xlabel() for ax in _only(drawn).axes if ax.get_xlabel()]
    assert labels
    for label in labels:
        assert f"[{unit}]" in label
        assert label.splitlines()[0] != "gains.pan.e_rate_max"  # a readable name


def _rate_latency_table():
    spec = _sweep("sweep_rate_latency.toml")

    def error(inputs):
        rate, latency = inputs["controller.rate"], inputs["controller.latency"]
        pan = 0.0031 + 0.05 * latency + (0.02 if rate < 100 and latency > 0.03 else 0)
        tilt = 0.0030 + (0.0025 if rate == 200.0 and latency == 0.02 else 0.0)
        return pan, tilt

    def failed(inputs):
        return inputs["controller.rate"] == 1000.0 and inputs["controller.latency"] > 0

    return spec, _table(spec, error, failed)


def test_heat_map_labels_have_the_units_of_the_keys(tmp_path, drawn):
    spec, table = _rate_latency_table()
    save_sweep_figures(spec, table, tmp_path)
    fields = ControllerConfig.__dataclass_fields__
    rate, latency = _unit(fields["rate"]), _unit(fields["latency"])
    assert (rate, latency) == ("Hz", "s")
    maps = [ax for ax in _only(drawn).axes if ax.get_xlabel()]
    assert len(maps) == 2
    for ax in maps:
        assert f"[{rate}]" in ax.get_xlabel()
        assert f"[{latency}]" in ax.get_ylabel()


# 3. The heat map marks exactly the cells over e_max.


def test_heat_map_marks_exactly_the_cells_over_e_max(tmp_path, drawn):
    spec, table = _rate_latency_table()
    save_sweep_figures(spec, table, tmp_path)
    rows = table.to_pylist()
    over = set()
    for row in rows:
        late = [row[f"max_error_after_tf.{j}"] for j in ("pan", "tilt")]
        limits = [row[f"e_max.{j}"] for j in ("pan", "tilt")]
        if all(v is not None for v in late) and any(
            e > m for e, m in zip(late, limits, strict=True)
        ):
            over.add((row["controller.rate"], row["controller.latency"]))
    assert 0 < len(over) < 25  # some cells over, some not (a real check)
    rates = sorted({r["controller.rate"] for r in rows})
    latencies = sorted({r["controller.latency"] for r in rows})
    figure = _only(drawn)
    error_map = next(ax for ax in figure.axes if "after t_f" in ax.get_title())
    marked = set()
    for patch in error_map.patches:
        if patch.get_hatch():
            x, y = patch.get_x() + patch.get_width() / 2, patch.get_y() + 0.5
            marked.add((rates[round(x)], latencies[round(y)]))
    assert marked == over
    notes = [t.get_text() for legend in figure.legends for t in legend.get_texts()]
    notes += (
        [t.get_text() for t in error_map.get_legend().get_texts()]
        if (error_map.get_legend())
        else []
    )
    assert any("e_max" in note for note in notes)


# 4. error_vs_rate.png shows every rate tried, the unstable ones too.


def _robustness(monkeypatch):
    """examples/robustness.py as a module, its runs replaced by a table."""
    monkeypatch.setattr(sys, "argv", ["robustness.py"])
    spec = importlib.util.spec_from_file_location(
        "robustness_example", EXAMPLES / "robustness.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)

    def run(gains="optimal", **sections):
        controller = sections.get("controller", {})
        rate = controller.get("rate", 0.0)
        latency = controller.get("latency", 0.0)
        if (0 < rate < 8) or latency >= 0.1:
            return None  # unstable
        late = 0.003 + 0.04 * latency + (0.045 if rate == 8 else 0.0)
        steady = 0.05 / rate if rate else 0.0
        return SimpleNamespace(late=late, steady=steady, columns={"t": [0.0, 10.0]})

    monkeypatch.setattr(module, "run", run)
    monkeypatch.setattr(module, "late_error", lambda r: r.late if r else math.inf)
    monkeypatch.setattr(module, "late_pan", lambda r: r.late if r else math.inf)
    monkeypatch.setattr(module, "steady_error", lambda r: r.steady if r else math.inf)
    monkeypatch.setattr(module, "holds", lambda r: r is not None and r.late < E_MAX)
    monkeypatch.setattr(module, "coupling_estimate", lambda r: 1.05 * r.late)
    return module


def _unstable(rate: float) -> bool:
    return rate < 8


def test_error_vs_rate_shows_every_rate(tmp_path, monkeypatch, drawn, capsys):
    module = _robustness(monkeypatch)
    module.rate_and_latency(tmp_path)
    out = capsys.readouterr().out
    tried = {
        int(r) for r in re.findall(r"^\| (\d+) \| ", out.split("| latency")[0], re.M)
    }
    assert len(tried) > 5 and any(_unstable(r) for r in tried)
    figure = _only(drawn)
    assert (tmp_path / "error_vs_rate.png").is_file()
    (ax,) = figure.axes
    shown = {round(x) for line in ax.get_lines() for x in line.get_xdata()}
    assert tried <= shown
    flagged = [line for line in ax.get_lines() if "unstable" in line.get_label()]
    assert len(flagged) == 1
    assert {round(x) for x in flagged[0].get_xdata()} == {
        r for r in tried if _unstable(r)
    }
    # On the top edge: at the top of the axes, whatever the y scale.
    renderer = _render(figure)
    top = ax.get_window_extent(renderer).y1
    points = (
        flagged[0]
        .get_transform()
        .transform(np.column_stack([flagged[0].get_xdata(), flagged[0].get_ydata()]))
    )
    assert np.allclose(points[:, 1], top, atol=2.0)


# 5. Markdown tables: the same number of columns on every row.


def _cells(line: str) -> int:
    """Columns of a Markdown table row: ``|`` separates, ``\\|`` does not."""
    body = line.strip().removeprefix("|").removesuffix("|")
    return len(re.split(r"(?<!\\)\|", body))


_DELIMITER = re.compile(r"\|(\s*:?-+:?\s*\|)+")


def _tables(text: str) -> list[list[str]]:
    """Markdown tables: a ``|`` line, a delimiter row, the ``|`` lines after."""
    lines = [line.strip() for line in text.splitlines()]
    tables = []
    for k, line in enumerate(lines[:-1]):
        if line.startswith("|") and _DELIMITER.fullmatch(lines[k + 1]):
            end = k + 1
            while end < len(lines) and lines[end].startswith("|"):
                end += 1
            tables.append(lines[k:end])
    return tables


def _check_tables(text: str, at_least: int) -> None:
    tables = _tables(text)
    assert len(tables) >= at_least
    for table in tables:
        counts = [_cells(line) for line in table]
        assert len(set(counts)) == 1, f"{table[0]!r}: columns {counts}"


@pytest.mark.parametrize("doc", ["robustness.md", "sweeps.md"])
def test_doc_tables_have_one_column_count(doc):
    _check_tables((ROOT / "docs" / doc).read_text(), 1)


def test_robustness_writer_escapes_bars(monkeypatch, capsys, tmp_path):
    module = _robustness(monkeypatch)

    def summary(r):
        pair = SimpleNamespace(pan=r.late, tilt=r.late)
        return SimpleNamespace(
            peak_torque=pair,
            saturated_fraction=(0.0, 0.0),
            error_at_tf=pair,
            tolerance_met_at_tf=True,
        )

    monkeypatch.setattr(module.mp, "summarize", summary)
    module.torque_limits()
    module.feedforward()
    module.rate_and_latency(tmp_path)
    module.sensors()
    module.payload()
    out = capsys.readouterr().out
    assert "\\|e\\|" in out
    _check_tables(out, 6)
