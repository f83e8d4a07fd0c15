"""Bad peers give clear exceptions: nothing listening, a server that closes the socket,
one that answers something other than the API, one that never answers. Real loopback
sockets; the misbehaving peers are a few lines of socket code in this file."""

import socket
import threading

import pytest

from safefall_client import (Client, ProtocolError, SafefallConnectionError,
                            ServerClosedError)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Peer:
    """A TCP listener on 127.0.0.1 that does `behaviour(conn)` with each connection."""

    def __init__(self, behaviour):
        self.sock = socket.socket()
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(8)
        self.port = self.sock.getsockname()[1]
        self.behaviour = behaviour
        self.conns = []
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.conns.append(conn)
            threading.Thread(target=self.behaviour, args=(conn,), daemon=True).start()

    def close(self):
        self.sock.close()
        for c in self.conns:
            c.close()


def read_request(conn):
    data = b""
    conn.settimeout(5)
    while b"\r\n\r\n" not in data:
        chunk = conn.recv(4096)
        if not chunk:
            break
        data += chunk
    return data


def closes_at_once(conn):
    read_request(conn)
    conn.close()


def answers_html(conn):
    read_request(conn)
    body = b"<html>not safefall</html>"
    conn.sendall(b"HTTP/1.1 200 OK\r\nContent-Type: text/html\r\nContent-Length: "
                 + str(len(body)).encode() + b"\r\nConnection: close\r\n\r\n" + body)
    conn.close()


def answers_foreign_error(conn):
    read_request(conn)
    body = b'{"detail": "nope"}'
    conn.sendall(b"HTTP/1.1 500 Internal Server Error\r\nContent-Length: "
                 + str(len(body)).encode() + b"\r\nConnection: close\r\n\r\n" + body)
    conn.close()


def never_answers(conn):
    read_request(conn)  # then keep the socket open, silent


@pytest.fixture
def peer(request):
    p = Peer(request.param)
    yield p
    p.close()


def test_unreachable_server():
    c = Client(f"http://127.0.0.1:{free_port()}")
    with pytest.raises(SafefallConnectionError, match="connection refused"):
        c.health()


@pytest.mark.parametrize("peer", [closes_at_once], indirect=True)
def test_server_closes_the_socket(peer):
    with pytest.raises(ServerClosedError, match="closed the connection"):
        Client(f"http://127.0.0.1:{peer.port}").state()


@pytest.mark.parametrize("peer", [answers_html], indirect=True)
def test_reply_not_json(peer):
    with pytest.raises(ProtocolError, match="not JSON"):
        Client(f"http://127.0.0.1:{peer.port}").health()


@pytest.mark.parametrize("peer", [answers_foreign_error], indirect=True)
def test_error_without_the_api_shape(peer):
    with pytest.raises(ProtocolError, match="HTTP 500 without the API's error shape"):
        Client(f"http://127.0.0.1:{peer.port}").reset()


@pytest.mark.parametrize("peer", [never_answers], indirect=True)
def test_silent_server_times_out(peer):
    with pytest.raises(SafefallConnectionError, match="no reply within 0.3 s"):
        Client(f"http://127.0.0.1:{peer.port}", timeout=0.3).health()


@pytest.mark.parametrize("peer", [closes_at_once], indirect=True)
def test_websocket_peer_closes_during_handshake(peer):
    c = Client(f"http://127.0.0.1:{peer.port}")
    with pytest.raises(SafefallConnectionError) as e:
        next(iter(c.subscribe(reconnect=False)))
    assert "subscribe" in str(e.value)


@pytest.mark.parametrize("peer", [answers_html], indirect=True)
def test_websocket_peer_is_not_a_websocket_server(peer):
    c = Client(f"http://127.0.0.1:{peer.port}")
    with pytest.raises(SafefallConnectionError, match="subscribe"):
        next(iter(c.subscribe(reconnect=False)))


def test_websocket_unreachable_gives_up_after_retries():
    c = Client(f"http://127.0.0.1:{free_port()}")
    sub = c.subscribe(reconnect=True, max_retries=2)
    with pytest.raises(SafefallConnectionError, match="cannot reach"):
        sub.next(timeout=10)
    sub.close()
