"""WebSocket subscription (docs/api.md, *WebSocket*): snapshots and events as an iterator or
an async iterator, with reconnect.

    for msg in client.subscribe(rate_hz=10):          # or: async for msg in ...
        if isinstance(msg, Event) and msg.event == "fallen":
            break
        print(msg.time_s, msg.lean_deg)               # a Snapshot

After a dropped connection (server restart, network, 1001/1008 close) the subscription
reconnects with backoff (up to `max_retries` attempts per outage, None = forever), sends the
subscribe again and goes on; frames in between are lost (the stream is latest-only anyway).
`reconnects` counts the reconnects, `hello` is the latest hello (its `server_id` changes when
the server restarted), `on_reconnect(hello)` is called after each one.

The connection opens on entering the `with` / `async with` block (or `open()`), else at the
first message: open it before acting when you need the events that action causes.
"""

import asyncio
import collections
import json

from .errors import ApiError, ProtocolError, SafefallConnectionError, ServerClosedError
from .record import check_value
from .schemas import Event, Hello, Snapshot

try:
    import websockets
    import websockets.exceptions as wse
except ImportError as _e:  # pragma: no cover - only without Debian's python3-websockets
    websockets = None
    _import_error = _e

# Close codes after which reconnecting cannot help.
_FINAL_CLOSE = {1002: "protocol error", 1003: "unsupported data", 1009: "message too big"}


class Subscription:
    def __init__(self, transport, rate_hz=30, *, states=True, events=True, reconnect=True,
                 max_retries=5, open_timeout=5.0, on_reconnect=None):
        if websockets is None:
            raise ImportError("subscribe() needs the websockets package (Debian: "
                              "apt-get install python3-websockets)") from _import_error
        check_value("subscribe: rate_hz", float, rate_hz)
        check_value("subscribe: states", bool, states)
        check_value("subscribe: events", bool, events)
        check_value("subscribe: reconnect", bool, reconnect)
        if max_retries is not None:
            check_value("subscribe: max_retries", int, max_retries)
        check_value("subscribe: open_timeout", float, open_timeout)
        self._t = transport
        self.rate_hz = rate_hz
        self.states, self.events = states, events
        self.reconnect, self.max_retries = reconnect, max_retries
        self.open_timeout = float(open_timeout)
        self.on_reconnect = on_reconnect
        self.hello = None
        self.reconnects = 0
        self._ws = None
        self._closed = False
        self._next_id = 1
        self._subscribe_id = None
        self._buffer = collections.deque()
        self._loop = None  # own event loop, only for the synchronous interface

    # --- connection ------------------------------------------------------------------------
    async def _open_once(self):
        url = self._t.ws_url()
        try:
            ws = await websockets.connect(url, extra_headers=self._t.auth_headers(),
                                          open_timeout=self.open_timeout, max_size=None,
                                          close_timeout=2)
        except wse.InvalidStatusCode as e:
            code = {400: "bad_request", 401: "unauthorized", 403: "forbidden",
                    404: "not_found", 503: "backend_unavailable"}.get(e.status_code)
            if code is None:
                raise ProtocolError(f"subscribe: {url} did not answer as a WebSocket server "
                                    f"(HTTP {e.status_code})") from e
            raise ApiError(code, f"WebSocket handshake refused with HTTP {e.status_code}"
                           + (" (the server needs the token)" if e.status_code == 401 else ""),
                           status=e.status_code, operation="subscribe") from e
        except (wse.InvalidHandshake, wse.InvalidMessage, EOFError) as e:
            raise ProtocolError(f"subscribe: {url} did not answer as a WebSocket server "
                                f"({e})") from e
        except asyncio.TimeoutError as e:
            raise SafefallConnectionError(f"subscribe: {url}: no WebSocket handshake within "
                                          f"{self.open_timeout:g} s") from e
        except wse.ConnectionClosed as e:
            raise ServerClosedError(f"subscribe: {url} closed during the handshake",
                                    *_close_info(e)) from e
        except OSError as e:
            raise SafefallConnectionError(f"subscribe: cannot reach {url}: {e}") from e
        try:
            first = await asyncio.wait_for(ws.recv(), self.open_timeout)
            hello = json.loads(first)
            if not isinstance(hello, dict) or hello.get("type") != "hello":
                raise ProtocolError(f"subscribe: expected a hello first, got {first[:120]!r}")
            self._subscribe_id = self._take_id()
            await ws.send(json.dumps({"id": self._subscribe_id, "op": "subscribe",
                                      "rate_hz": self.rate_hz}))
        except BaseException as e:
            await ws.close()
            if isinstance(e, wse.ConnectionClosed):
                raise ServerClosedError(f"subscribe: {url} closed before the hello",
                                        *_close_info(e)) from e
            if isinstance(e, asyncio.TimeoutError):
                raise SafefallConnectionError(f"subscribe: no hello within "
                                              f"{self.open_timeout:g} s") from e
            if isinstance(e, ValueError):
                raise ProtocolError(f"subscribe: hello is not JSON: {first[:120]!r}") from e
            raise
        self._ws = ws
        self.hello = Hello.from_dict({k: v for k, v in hello.items() if k != "type"})

    async def _open(self, after_drop):
        """Connect, retrying with backoff when reconnect is on. Raises the last error."""
        attempt, delay = 0, 0.2
        while True:
            try:
                await self._open_once()
                break
            except ApiError:
                raise  # the server answered and refused: retrying cannot help
            except SafefallConnectionError:
                attempt += 1
                if not self.reconnect or (self.max_retries is not None
                                          and attempt > self.max_retries):
                    raise
                await asyncio.sleep(delay)
                delay = min(delay * 2, 2.0)
        if after_drop:
            self.reconnects += 1
            if self.on_reconnect is not None:
                self.on_reconnect(self.hello)

    def _take_id(self):
        self._next_id += 1
        return self._next_id - 1

    # --- messages --------------------------------------------------------------------------
    async def _recv(self):
        """The next decoded message (dict); reconnects on a dropped connection."""
        while True:
            if self._closed:
                raise StopAsyncIteration
            if self._ws is None:
                await self._open(after_drop=self.hello is not None)
            try:
                raw = await self._ws.recv()
            except wse.ConnectionClosed as e:
                code, reason = _close_info(e)
                self._ws = None
                if self._closed:
                    raise StopAsyncIteration from None
                if not self.reconnect or code in _FINAL_CLOSE:
                    what = f"close {code} {reason}".strip() if code else "connection dropped"
                    raise ServerClosedError(f"subscribe: the server closed the WebSocket "
                                            f"({what})", code, reason) from e
                continue
            if isinstance(raw, bytes):
                raise ProtocolError("subscribe: the server sent a binary frame")
            try:
                msg = json.loads(raw)
            except ValueError as e:
                raise ProtocolError(f"subscribe: message is not JSON: {raw[:120]!r}") from e
            if not isinstance(msg, dict):
                raise ProtocolError(f"subscribe: message is not an object: {raw[:120]!r}")
            if msg.get("type") == "reply" and msg.get("id") == self._subscribe_id:
                if not msg.get("ok"):
                    raise _reply_error("subscribe", msg)
                continue
            return msg

    def _decode(self, msg):
        kind = msg.get("type")
        body = {k: v for k, v in msg.items() if k != "type"}
        if kind == "state" and self.states:
            return Snapshot.from_dict(body)
        if kind == "event" and self.events:
            return Event.from_dict(body)
        if kind == "hello":
            self.hello = Hello.from_dict(body)
        return None  # other replies, unknown types from a newer server, filtered kinds

    async def __anext__(self):
        while True:
            msg = self._buffer.popleft() if self._buffer else await self._recv()
            out = self._decode(msg)
            if out is not None:
                return out

    def __aiter__(self):
        return self

    async def arequest(self, op, **fields):
        """Send one WebSocket op (reset, push, controller, objects, sim, profile, trial) and
        return its reply's result (dict); raises ApiError for an error reply. Stream
        messages that arrive meanwhile are kept for the iterator."""
        check_value("request: op", str, op)
        if self._ws is None:
            await self._open(after_drop=self.hello is not None)
        rid = self._take_id()
        try:
            await self._ws.send(json.dumps({"id": rid, "op": op, **fields}, allow_nan=False))
        except wse.ConnectionClosed as e:
            self._ws = None
            raise ServerClosedError(f"{op}: the server closed the WebSocket", *_close_info(e))
        while True:
            msg = await self._recv()
            if msg.get("type") == "reply" and msg.get("id") == rid:
                if not msg.get("ok"):
                    raise _reply_error(op, msg)
                return msg.get("result")
            self._buffer.append(msg)

    async def aclose(self):
        self._closed = True
        if self._ws is not None:
            ws, self._ws = self._ws, None
            await ws.close()

    async def aopen(self):
        """Connect now (rather than at the first message): after this, every event is seen."""
        if self._ws is None and not self._closed:
            await self._open(after_drop=self.hello is not None)
        return self

    async def __aenter__(self):
        return await self.aopen()

    async def __aexit__(self, *exc):
        await self.aclose()

    # --- synchronous interface -------------------------------------------------------------
    def _run(self, coro):
        if self._loop is None:
            self._loop = asyncio.new_event_loop()
        return self._loop.run_until_complete(coro)

    def __iter__(self):
        return self

    def __next__(self):
        try:
            return self._run(self.__anext__())
        except StopAsyncIteration:
            raise StopIteration from None

    def next(self, timeout=None):
        """The next message, or raise TimeoutError after `timeout` seconds (sync only)."""
        try:
            return self._run(asyncio.wait_for(self.__anext__(), timeout))
        except asyncio.TimeoutError:
            raise TimeoutError(f"subscribe: nothing within {timeout:g} s") from None
        except StopAsyncIteration:
            raise StopIteration from None

    def request(self, op, **fields):
        """Synchronous arequest()."""
        return self._run(self.arequest(op, **fields))

    def close(self):
        if self._loop is not None:
            self._run(self.aclose())
            self._loop.close()
            self._loop = None
        else:
            self._closed = True

    def open(self):
        """Synchronous aopen()."""
        return self._run(self.aopen())

    def __enter__(self):
        return self.open()

    def __exit__(self, *exc):
        self.close()


def _close_info(e):
    rcvd = getattr(e, "rcvd", None)
    if rcvd is not None:
        return rcvd.code, rcvd.reason
    return None, None


def _reply_error(op, msg):
    err = msg.get("error") or {}
    return ApiError(err.get("code"), err.get("message", ""), err.get("field"), operation=op)
