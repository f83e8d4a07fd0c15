# -*- coding: utf-8 -*-
"""A stand-in for NAOqi 2.1's `naoqi` Python module, backed by the fake NAO's DCM mode
(`safefall fake-nao --mode dcm`): the V5 bridge runs unchanged against it in the tests.

Only what the bridge and docs/nao.md's setup steps use: ALProxy("ALMemory").getData /
getListData, ALProxy("DCM").getTime / createAlias / setAlias (ClearAll, time-separate),
ALProxy("ALMotion").setFallManagerEnabled, ALProxy("ALAutonomousLife").setState. The socket of the
fake NAO comes from SAFEFALL_FAKE_DCM_SOCKET. Python 2.7 syntax, like the robot.
"""
from __future__ import division, print_function

import os
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "bridge"))
from safefall_bridge import Incomplete, mp_pack, mp_unpack  # noqa: E402


class _Robot(object):
    """One connection to the fake NAO, shared by every proxy of this process."""
    _instance = None
    _lock = threading.Lock()

    @classmethod
    def get(cls):
        with cls._lock:
            if cls._instance is None:
                cls._instance = _Robot(os.environ["SAFEFALL_FAKE_DCM_SOCKET"])
            return cls._instance

    def __init__(self, path):
        deadline = time.time() + 10.0
        while True:
            try:
                self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                self.sock.connect(path)
                break
            except socket.error:
                self.sock.close()
                if time.time() > deadline:
                    raise RuntimeError("ALProxy: cannot reach the robot at %s" % path)
                time.sleep(0.1)
        self.memory = {}
        self.dcm_time_ms = 0
        self.received_at = time.time()
        self.cond = threading.Condition()
        self.send_lock = threading.Lock()
        thread = threading.Thread(target=self._receive)
        thread.daemon = True
        thread.start()
        with self.cond:
            while not self.memory:
                self.cond.wait(5.0)
                if not self.memory:
                    raise RuntimeError("ALProxy: no data from the robot")

    def _receive(self):
        buf = bytearray()
        while True:
            data = self.sock.recv(65536)
            if not data:
                return
            buf.extend(data)
            while True:
                try:
                    value, end = mp_unpack(buf)
                except Incomplete:
                    break
                del buf[:end]
                with self.cond:
                    self.memory = value["memory"]
                    self.dcm_time_ms = value["dcm_time_ms"]
                    self.received_at = time.time()
                    self.cond.notify_all()

    def now_ms(self):
        with self.cond:
            return int(self.dcm_time_ms + (time.time() - self.received_at) * 1000)

    def send(self, entries):
        with self.send_lock:
            self.sock.sendall(mp_pack({"set": entries}))


class _Memory(object):
    def __init__(self, robot):
        self.robot = robot

    def getData(self, key):
        with self.robot.cond:
            if key not in self.robot.memory:
                raise RuntimeError("ALMemory::getData: key %s does not exist" % key)
            return self.robot.memory[key]

    def getListData(self, keys):
        with self.robot.cond:
            return [self.robot.memory.get(k) for k in keys]


class _Dcm(object):
    def __init__(self, robot):
        self.robot = robot
        self.aliases = {}

    def getTime(self, offset_ms):
        return self.robot.now_ms() + int(offset_ms)

    def createAlias(self, spec):
        name, keys = spec
        self.aliases[name] = list(keys)
        return spec

    def setAlias(self, spec):
        name, update, kind = spec[0], spec[1], spec[2]
        if name not in self.aliases:
            raise RuntimeError("DCM::setAlias: unknown alias %s" % name)
        if update not in ("ClearAll", "ClearAfter", "ClearBefore", "Merge") or \
                kind != "time-separate":
            raise RuntimeError("DCM::setAlias: only ClearAll/time-separate is emulated")
        times, values = spec[4], spec[5]
        keys = self.aliases[name]
        if len(values) != len(keys):
            raise RuntimeError("DCM::setAlias: %d values for %d keys" % (len(values), len(keys)))
        entries = [[k, float(v[-1]), int(times[-1])] for k, v in zip(keys, values)]
        self.robot.send(entries)


class _Motion(object):
    def __init__(self):
        self.fall_manager = True

    def setFallManagerEnabled(self, enabled):
        self.fall_manager = bool(enabled)

    def getFallManagerEnabled(self):
        return self.fall_manager


class _Life(object):
    def __init__(self):
        self.state = "solitary"

    def setState(self, state):
        self.state = state

    def getState(self):
        return self.state


def ALProxy(name, ip="127.0.0.1", port=9559):
    if name == "ALMemory":
        return _Memory(_Robot.get())
    if name == "DCM":
        return _Dcm(_Robot.get())
    if name == "ALMotion":
        return _Motion()
    if name == "ALAutonomousLife":
        return _Life()
    raise RuntimeError("ALProxy: module %s is not emulated" % name)
