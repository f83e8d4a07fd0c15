"""HTTP transport: one request per call over Python's http.client (no dependency), JSON in and
out, every failure mapped to the package's exceptions (errors.py)."""

import http.client
import json
import socket
import urllib.parse

from .errors import ApiError, ProtocolError, SafefallConnectionError, ServerClosedError

API_PREFIX = "/api/v1"


def parse_base_url(url):
    """(scheme, host, port, base_path) of a server URL such as ``http://127.0.0.1:8080``;
    a trailing ``/api/v1`` is accepted and dropped."""
    if not isinstance(url, str):
        raise TypeError(f"url must be a str such as 'http://127.0.0.1:8080', got "
                        f"{type(url).__name__} {url!r}")
    parts = urllib.parse.urlsplit(url)
    if parts.scheme not in ("http", "https") or not parts.hostname:
        raise ValueError(f"url must look like 'http://HOST:PORT', got {url!r}")
    try:
        port = parts.port or (443 if parts.scheme == "https" else 80)
    except ValueError as e:
        raise ValueError(f"url has a bad port: {url!r}") from e
    path = parts.path.rstrip("/")
    if path.endswith(API_PREFIX):
        path = path[: -len(API_PREFIX)]
    return parts.scheme, parts.hostname, port, path


class Transport:
    def __init__(self, url, token=None, timeout=10.0):
        self.scheme, self.host, self.port, self.base_path = parse_base_url(url)
        if token is not None and not isinstance(token, str):
            raise TypeError(f"token must be a str or None, got {type(token).__name__}")
        if not isinstance(timeout, (int, float)) or isinstance(timeout, bool) or timeout <= 0:
            raise TypeError(f"timeout must be a positive number of seconds, got {timeout!r}")
        self.token = token
        self.timeout = float(timeout)

    @property
    def base_url(self):
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{self.scheme}://{host}:{self.port}{self.base_path}"

    def ws_url(self):
        scheme = "wss" if self.scheme == "https" else "ws"
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{scheme}://{host}:{self.port}{self.base_path}{API_PREFIX}/ws"

    def auth_headers(self):
        return {"Authorization": f"Bearer {self.token}"} if self.token else {}

    def request(self, method, path, body=None, query=None, timeout=None, operation=None):
        """Send one request to API_PREFIX + path; return the decoded JSON reply. Raises
        ApiError for an API error reply, SafefallConnectionError for everything else."""
        target = self.base_path + API_PREFIX + path
        if query:
            target += "?" + urllib.parse.urlencode(query)
        headers = {"Accept": "application/json"}
        data = None
        if body is not None:
            data = json.dumps(body, allow_nan=False).encode()
            headers["Content-Type"] = "application/json"
        if method in ("POST", "PUT"):
            headers.update(self.auth_headers())
        cls = http.client.HTTPSConnection if self.scheme == "https" else http.client.HTTPConnection
        conn = cls(self.host, self.port, timeout=timeout or self.timeout)
        what = f"{method} {self.base_url}{API_PREFIX}{path}"
        try:
            conn.request(method, target, body=data, headers=headers)
            resp = conn.getresponse()
            raw = resp.read()
            status = resp.status
        except socket.timeout as e:
            raise SafefallConnectionError(
                f"{what}: no reply within {timeout or self.timeout:g} s") from e
        except (http.client.RemoteDisconnected, http.client.IncompleteRead,
                ConnectionResetError, BrokenPipeError) as e:
            raise ServerClosedError(
                f"{what}: the server closed the connection before replying ({e})") from e
        except ConnectionRefusedError as e:
            raise SafefallConnectionError(
                f"{what}: cannot reach the safefall server (connection refused; is "
                f"`safefall serve` running on {self.host}:{self.port}?)") from e
        except (OSError, http.client.HTTPException) as e:
            raise SafefallConnectionError(f"{what}: {e}") from e
        finally:
            conn.close()
        try:
            reply = json.loads(raw) if raw else None
        except ValueError as e:
            raise ProtocolError(f"{what}: HTTP {status} reply is not JSON: "
                                f"{raw[:120]!r}") from e
        if status >= 400:
            err = reply.get("error") if isinstance(reply, dict) else None
            if not isinstance(err, dict) or "code" not in err:
                raise ProtocolError(f"{what}: HTTP {status} without the API's error shape: "
                                    f"{raw[:120]!r}")
            raise ApiError(err.get("code"), err.get("message", ""), err.get("field"),
                           status=status, operation=operation)
        return reply
