"""Results: a run's summary, its files, the results folder, the text reports.

Above the simulation (it summarises runs), below the sweeps (which store
summaries) and the views. The folder is replaced as a whole, never half
written (``docs/`` and the README's "Command line" section).
"""

from .files import check_output_folder, write_csv, write_results
from .reports import gains_text, simulate_text
from .summary import RunSummary, summarize, summary_document, warnings

__all__ = [
    "RunSummary",
    "check_output_folder",
    "gains_text",
    "simulate_text",
    "summarize",
    "summary_document",
    "warnings",
    "write_csv",
    "write_results",
]
