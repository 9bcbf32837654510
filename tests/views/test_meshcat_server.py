"""Port selection of the loopback meshcat server (no browser needed)."""

from __future__ import annotations

import socket

import pytest

import mobile_pointer as mp
from mobile_pointer.views.server import LOOPBACK, free_port


def test_free_port_skips_a_taken_port():
    with socket.socket() as taken:
        taken.bind((LOOPBACK, 0))
        taken.listen()
        port = taken.getsockname()[1]
        found = free_port(port)
        assert found > port
        with socket.socket() as probe:
            probe.bind((LOOPBACK, found))  # really free


def test_no_free_port_is_a_clear_error():
    with socket.socket() as taken:
        taken.bind((LOOPBACK, 0))
        port = taken.getsockname()[1]
        with pytest.raises(mp.InvalidInputError, match=f"{port}..{port} on 127.0.0.1"):
            free_port(port, attempts=1)


def test_search_stops_at_the_last_port():
    with socket.socket() as taken:
        try:
            taken.bind((LOOPBACK, 65535))
        except OSError:  # someone else has it: the search must still stop there
            pass
        with pytest.raises(mp.InvalidInputError, match="65535..65535"):
            free_port(65535, attempts=100)
