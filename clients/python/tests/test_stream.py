"""subscribe(): snapshots and events over the WebSocket, sync and async, with reconnect."""

import asyncio
import time

import pytest

from safefall_client import ApiError, Event, SafefallConnectionError, ServerClosedError, Snapshot
from safefall_client.testing import LocalServer


def test_sync_snapshots_and_events(client):
    lazy = client.subscribe(rate_hz=20)
    assert lazy.hello is None  # not connected before the first message / open()
    lazy.close()
    with client.subscribe(rate_hz=20) as sub:
        assert sub.hello.version and sub.hello.backend == "sim"  # connected on entering
        first = sub.next(timeout=10)
        assert isinstance(first, Snapshot) and len(first.com) == 3
        client.reset(seed=2)
        deadline = time.monotonic() + 10
        seen = None
        while time.monotonic() < deadline:
            msg = sub.next(timeout=10)
            if isinstance(msg, Event):
                seen = msg
                break
        assert seen is not None and seen.event == "reset"


def test_events_only_and_ws_requests(client):
    with client.subscribe(rate_hz=0, states=False) as sub:
        result = sub.request("sim", action="pause")
        assert result["paused"] is True
        with pytest.raises(ApiError) as e:
            sub.request("push", heading_deg=0, force_N=-1, duration_s=1)
        assert e.value.code == "bad_request" and e.value.field == "force_N"
        sub.request("reset", pose="stand")
        msg = sub.next(timeout=10)
        assert isinstance(msg, Event) and msg.event == "reset"


def test_bad_rate_is_the_servers_error(client):
    with client.subscribe(rate_hz=500, reconnect=False) as sub:
        with pytest.raises(ApiError) as e:
            for _ in range(100):
                sub.next(timeout=10)
        assert e.value.field == "rate_hz"


def test_async_iteration(client):
    async def collect():
        got = []
        async with client.subscribe(rate_hz=30) as sub:
            async for msg in sub:
                if isinstance(msg, Snapshot):
                    got.append(msg.time_s)
                if len(got) == 3:
                    break
        return got

    times = asyncio.run(asyncio.wait_for(collect(), 20))
    assert len(times) == 3


def test_reconnects_after_a_server_restart():
    first = LocalServer(paused=True)
    first.start()
    port = int(first.url.rsplit(":", 1)[1])
    second = None
    try:
        seen = []
        sub = first.client.subscribe(rate_hz=10, max_retries=50,
                                     on_reconnect=lambda h: seen.append(h.server_id))
        assert isinstance(sub.next(timeout=10), Snapshot)
        old_server = sub.hello.server_id
        assert first.stop() == 0  # SIGTERM: the server closes the WebSocket with 1001
        second = LocalServer(port=port, paused=True).start()
        # Frames the old server sent before it closed may still be queued: read on until
        # the reconnect, then the stream goes on from the new server.
        for _ in range(100):
            msg = sub.next(timeout=30)
            if sub.reconnects:
                break
        msg = sub.next(timeout=30)
        assert isinstance(msg, Snapshot)
        assert sub.reconnects == 1 and seen == [sub.hello.server_id]
        assert sub.hello.server_id != old_server
        sub.close()
    finally:
        first.stop()
        if second:
            second.stop()


def test_without_reconnect_a_closed_socket_raises():
    srv = LocalServer(paused=True).start()
    try:
        sub = srv.client.subscribe(rate_hz=10, reconnect=False)
        assert isinstance(sub.next(timeout=10), Snapshot)
        srv.stop()
        with pytest.raises(ServerClosedError) as e:
            for _ in range(1000):
                sub.next(timeout=10)
        assert e.value.close_code == 1001
        sub.close()
    finally:
        srv.stop()


def test_a_killed_server_drops_the_stream_with_a_clear_error():
    srv = LocalServer(paused=True).start()
    try:
        sub = srv.client.subscribe(rate_hz=10, reconnect=False)
        assert isinstance(sub.next(timeout=10), Snapshot)
        srv.proc.kill()  # no close frame: the TCP connection just ends
        srv.proc.wait()
        with pytest.raises(ServerClosedError, match="closed the WebSocket") as e:
            for _ in range(1000):
                sub.next(timeout=10)
        assert e.value.close_code is None
        sub.close()
        with pytest.raises(SafefallConnectionError, match="connection refused"):
            srv.client.health()
    finally:
        srv.stop()
