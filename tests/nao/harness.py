"""Starts the fake NAO and the bridge as real processes for the NAO tests (loopback only).

Environment: SAFEFALL_BIN (the safefall executable), SAFEFALL_SOURCE_DIR (the checkout).
"""
import json
import os
import re
import socket
import struct
import subprocess
import sys
import tempfile
import time

SOURCE = os.environ.get("SAFEFALL_SOURCE_DIR",
                        os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BIN = os.environ.get("SAFEFALL_BIN", os.path.join(SOURCE, "build", "safefall"))
BRIDGE = os.path.join(SOURCE, "bridge", "safefall_bridge.py")
sys.path.insert(0, os.path.join(SOURCE, "bridge"))
import safefall_bridge as bridge  # noqa: E402  (its MessagePack codec, for the test's own client)


def _wait_line(proc, pattern, timeout_s, what):
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        line = proc.stdout.readline()
        if not line:
            if proc.poll() is not None:
                raise RuntimeError("%s exited with %s" % (what, proc.returncode))
            continue
        m = re.search(pattern, line)
        if m:
            return m
    raise RuntimeError("%s did not start within %.0f s" % (what, timeout_s))


class FakeNao(object):
    def __init__(self, mode="lola", extra=()):
        self.dir = tempfile.mkdtemp(prefix="safefall-nao-")
        self.socket = os.path.join(self.dir, "robot.sock")
        self.proc = subprocess.Popen([BIN, "fake-nao", "--mode", mode, "--socket", self.socket] +
                                     list(extra), stdout=subprocess.PIPE, universal_newlines=True)
        m = _wait_line(self.proc, r"control 127\.0\.0\.1:(\d+)", 60, "fake-nao")
        self.control_port = int(m.group(1))
        self.ctl = socket.create_connection(("127.0.0.1", self.control_port))
        self.ctl_file = self.ctl.makefile("r")

    def request(self, **req):
        self.ctl.sendall((json.dumps(req) + "\n").encode())
        return json.loads(self.ctl_file.readline())

    def stop(self):
        self.ctl.close()
        self.proc.terminate()
        self.proc.wait(10)


class Bridge(object):
    def __init__(self, fake, robot="v6", extra=(), env=None):
        self.event_log = os.path.join(fake.dir, "bridge-events.jsonl")
        args = [sys.executable, BRIDGE, "--robot", robot, "--listen", "127.0.0.1:0",
                "--event-log", self.event_log] + list(extra)
        if robot == "v6":
            args += ["--lola", fake.socket]
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, universal_newlines=True,
                                     env=env)
        m = _wait_line(self.proc, r"listening on 127\.0\.0\.1:(\d+)", 60, "bridge")
        self.port = int(m.group(1))

    def events(self):
        with open(self.event_log) as f:
            return [json.loads(line) for line in f if line.strip()]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
        return self.proc.wait(10)


class LinkClient(object):
    """A minimal server side of the link, for tests of the bridge alone."""

    def __init__(self, port):
        self.sock = socket.create_connection(("127.0.0.1", port))
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = bytearray()
        self.seq = 0

    def send(self, obj):
        self.sock.sendall(bridge.frame(obj))

    def send_raw(self, data):
        self.sock.sendall(data)

    def recv(self, timeout_s=1.0):
        deadline = time.time() + timeout_s
        while True:
            if len(self.buf) >= 4:
                n = struct.unpack(">I", bytes(self.buf[:4]))[0]
                if len(self.buf) >= 4 + n:
                    m, _ = bridge.mp_unpack(self.buf[4:4 + n])
                    del self.buf[:4 + n]
                    return m
            left = deadline - time.time()
            if left <= 0:
                return None
            self.sock.settimeout(left)
            try:
                data = self.sock.recv(65536)
            except socket.timeout:
                return None
            if not data:
                return None
            self.buf.extend(data)

    def command(self, answers, q, stiffness, **extra):
        self.seq += 1
        msg = {"t": "command", "seq": self.seq, "answers": answers, "q_rad": list(q),
               "stiffness": list(stiffness)}
        msg.update(extra)
        self.send(msg)
        return msg
