"""Exceptions raised by the client.

Every error the server answers (HTTP or WebSocket) becomes one `ApiError` carrying the API's
`code`, `message` and `field` (docs/api.md, *Errors*). Failures to talk to the server at all
(refused, timed out, a socket the server closed, a reply that is not the API's JSON) are
`SafefallConnectionError` and its subclasses. Wrong argument types raise the built-in
`TypeError` / `ValueError` before anything is sent.
"""


class SafefallError(Exception):
    """Base class of every exception this package raises on purpose."""


class ApiError(SafefallError):
    """The server rejected a request; nothing was changed (docs/api.md, *Errors*).

    Attributes: `code` (e.g. ``"bad_request"``), `message` (the server's sentence), `field`
    (path of the offending field relative to the body, e.g. ``"push.force_N"``, or None),
    `status` (HTTP status, or None for a WebSocket reply), `operation` (client method name).
    """

    def __init__(self, code, message, field=None, status=None, operation=None):
        self.code = code
        self.message = message
        self.field = field
        self.status = status
        self.operation = operation
        where = f" (field {field})" if field else ""
        prefix = f"{operation}: " if operation else ""
        http = f"HTTP {status} " if status is not None else ""
        super().__init__(f"{prefix}{http}{code}: {message}{where}")


class SafefallConnectionError(SafefallError, ConnectionError):
    """The server could not be reached or the connection broke."""


class ServerClosedError(SafefallConnectionError):
    """The server closed the connection (HTTP mid-reply, or a WebSocket close).

    For a WebSocket close, `close_code` and `close_reason` are what the server sent
    (1001 going away, 1008 slow consumer, 1009 message too big); None when the TCP
    connection just ended.
    """

    def __init__(self, message, close_code=None, close_reason=None):
        self.close_code = close_code
        self.close_reason = close_reason
        super().__init__(message)


class ProtocolError(SafefallConnectionError):
    """The peer answered, but not with the safefall API (not JSON, wrong shape)."""


class VersionMismatchError(SafefallError):
    """The server speaks another major API version than this client."""
