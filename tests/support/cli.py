"""What the command-line tests share: a refusal checked (``no_run``: conftest)."""

from __future__ import annotations

from mobile_pointer.cli import main

HUGE = "1" + "0" * 400  # an integer beyond the float range


def refusal(capsys, *argv):
    """Run the command line; it must exit 2 with one short message, no trace."""
    code = main(list(argv))
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith("mobile-pointer: error: ")
    assert "Traceback" not in err
    assert len(err) < 1500  # nothing of a huge input is echoed
    return err
