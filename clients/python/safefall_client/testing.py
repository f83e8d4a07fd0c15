"""Start a private `safefall serve` for a test or a script, on a free loopback port.

    from safefall_client.testing import LocalServer
    with LocalServer(paused=True) as srv:      # srv.client is a Client for it
        print(srv.client.health())

pytest fixture:

    @pytest.fixture(scope="module")
    def server():
        with LocalServer() as srv:
            yield srv

The binary is `binary`, else $SAFEFALL_BIN, else build/safefall of this checkout. The server
binds 127.0.0.1, by default port 0 (the kernel picks a free one; read back from its "listening
on" line),
keeps trials in memory when the binary has --data (`--data :memory:`), and is stopped with
SIGTERM (then SIGKILL after `stop_timeout_s`) when the block ends.
"""

import os
import re
import signal
import subprocess
import threading
import time

from .client import Client
from .errors import SafefallConnectionError

_CHECKOUT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
_LISTEN = re.compile(r"listening on (http://\S+?)/? ")


def default_binary():
    return os.environ.get("SAFEFALL_BIN") or os.path.join(_CHECKOUT, "build", "safefall")


def serve_flags(binary):
    """The option names `safefall serve --help` lists (to pass --data only where it exists)."""
    try:
        out = subprocess.run([binary, "serve", "--help"], capture_output=True, text=True,
                             timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return set()
    return set(re.findall(r"(--[a-z][a-z-]*)", out))


class LocalServer:
    def __init__(self, *args, binary=None, port=0, paused=False, token=None, objects="none",
                 profile=None, start_timeout_s=30.0, stop_timeout_s=8.0, data=":memory:"):
        """args: extra `safefall serve` flags. objects: the live scene's --objects
        ("none" = an empty floor; None = the server's default cylinder)."""
        self.binary = binary or default_binary()
        self.port = port
        self.args = list(args)
        self.paused, self.token, self.objects, self.profile = paused, token, objects, profile
        self.start_timeout_s, self.stop_timeout_s = start_timeout_s, stop_timeout_s
        self.data = data
        self.proc = None
        self.url = None
        self.client = None
        self.output = []  # every line the server printed (stdout and stderr)

    def command(self):
        cmd = [self.binary, "serve", "--host", "127.0.0.1", "--port", str(self.port)]
        if self.paused:
            cmd.append("--paused")
        if self.token:
            cmd += ["--token", self.token]
        if self.objects is not None:
            cmd += ["--objects", self.objects]
        if self.profile:
            cmd += ["--profile", self.profile]
        if self.data is not None and "--data" in serve_flags(self.binary):
            cmd += ["--data", self.data]
        return cmd + self.args

    def start(self):
        if not os.access(self.binary, os.X_OK):
            raise FileNotFoundError(f"no safefall binary at {self.binary} (build it with "
                                    f"`cmake --build build --target safefall` or set "
                                    f"SAFEFALL_BIN)")
        self.proc = subprocess.Popen(self.command(), stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True, bufsize=1)
        found = threading.Event()

        def pump():
            for line in self.proc.stdout:
                self.output.append(line.rstrip("\n"))
                m = _LISTEN.search(line)
                if m and self.url is None:
                    self.url = m.group(1)
                    found.set()
            found.set()

        threading.Thread(target=pump, daemon=True).start()
        if not found.wait(self.start_timeout_s) or self.url is None:
            self.stop()
            raise RuntimeError(f"safefall serve did not start within {self.start_timeout_s} s:\n"
                               + "\n".join(self.output[-20:]))
        self.client = Client(self.url, token=self.token)
        deadline = time.monotonic() + self.start_timeout_s
        while True:
            try:
                self.client.health()
                break
            except SafefallConnectionError:
                if time.monotonic() > deadline or self.proc.poll() is not None:
                    self.stop()
                    raise
                time.sleep(0.05)
        return self

    def stop(self):
        """SIGTERM, wait; SIGKILL if it has not exited. Returns the exit status."""
        if self.proc is None:
            return None
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(self.stop_timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
