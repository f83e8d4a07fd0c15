"""Shared fixtures: the package on sys.path, and a live `safefall serve` per test module
(`server`, paused with an empty floor) started on a free loopback port and stopped after."""

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "examples"))

from safefall_client.testing import LocalServer  # noqa: E402

REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
OPENAPI = os.path.join(REPO, "server", "api", "openapi.json")


@pytest.fixture(scope="module")
def server():
    with LocalServer(paused=True) as srv:
        yield srv
        status = srv.stop()  # SIGTERM: a clean shutdown exits 0 within the stop timeout
        assert status == 0, f"safefall serve exited {status}:\n" + "\n".join(srv.output[-20:])


@pytest.fixture
def client(server):
    return server.client
