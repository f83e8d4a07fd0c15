#!/usr/bin/env python
# -*- coding: utf-8 -*-
"""safefall bridge: the one file that runs on the NAO (docs/nao.md).

It talks to the robot's own low-level interface -- LoLA on a V6 (RoboCup image, /tmp/robocup,
MessagePack at 83 Hz) or NAOqi 2.1's ALMemory + DCM on a V5 (the `naoqi` Python 2.7 module the
robot ships) -- and serves the safefall link (length-prefixed MessagePack frames over TCP) to
`safefall serve --robot HOST:PORT`. It converts every sensor to SI units and the REP-103 frame
(x forward, y left, z up) and it owns the robot's safety: it never trusts the link.

  * every command is clamped to the joint limits, a joint-speed limit and a stiffness ceiling;
  * no valid command for 100 ms -> HOLD the posture if upright, LIMP if tilted or falling;
    HOLD -> SITTING (2 s to a crouch) -> OFF (stiffness ramped to 0); LIMP -> OFF after 1 s;
  * the chest button (or an e-stop frame) -> ESTOP: stiffness 0 at once, latched;
  * a hot joint (temperature status >= 1) -> its stiffness limited;
  * SIGTERM / SIGINT -> stiffness ramped down over 0.5 s, then a clean exit.

Nothing to install: Python 2.7 or 3, standard library only (its own MessagePack codec below).
"""
from __future__ import division, print_function

import errno
import json
import math
import os
import select
import signal
import socket
import struct
import sys
import time

PROTOCOL_VERSION = 1
BRIDGE_VERSION = "safefall-bridge 1"
MAX_FRAME_BYTES = 16 * 1024

monotonic = getattr(time, "monotonic", time.time)  # Python 2.7 has no monotonic clock

# LoLA's joint order (V6); the link uses it for both robot kinds.
JOINTS = [
    "HeadYaw", "HeadPitch", "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
    "LWristYaw", "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch",
    "LAnkleRoll", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "LHand", "RHand"]
N = len(JOINTS)
IDX = dict((name, i) for i, name in enumerate(JOINTS))

# Joint limits [rad] (models/nao/SOURCES.md: the V5 URDF ranges); hands 0 (closed) .. 1 (open).
LIMITS = {
    "HeadYaw": (-2.08567, 2.08567), "HeadPitch": (-0.671952, 0.514872),
    "LShoulderPitch": (-2.08567, 2.08567), "LShoulderRoll": (-0.314159, 1.32645),
    "LElbowYaw": (-2.08567, 2.08567), "LElbowRoll": (-1.54462, -0.0349066),
    "LWristYaw": (-1.82387, 1.82387), "LHipYawPitch": (-1.14529, 0.740718),
    "LHipRoll": (-0.379435, 0.79046), "LHipPitch": (-1.53589, 0.48398),
    "LKneePitch": (-0.0923279, 2.11255), "LAnklePitch": (-1.18944, 0.922581),
    "LAnkleRoll": (-0.397761, 0.768992), "RHipRoll": (-0.79046, 0.379435),
    "RHipPitch": (-1.53589, 0.48398), "RKneePitch": (-0.0923279, 2.11255),
    "RAnklePitch": (-1.1863, 0.932006), "RAnkleRoll": (-0.768992, 0.397761),
    "RShoulderPitch": (-2.08567, 2.08567), "RShoulderRoll": (-1.32645, 0.314159),
    "RElbowYaw": (-2.08567, 2.08567), "RElbowRoll": (0.0349066, 1.54462),
    "RWristYaw": (-1.82387, 1.82387), "LHand": (0.0, 1.0), "RHand": (0.0, 1.0)}
# No-load joint speeds [rad/s] (models/nao/SOURCES.md motor table); hands: a guess, 2 rad/s.
_SPEED_CLASS = {"m1a": 4.32, "m1b": 6.64, "m3a": 7.46, "m3b": 6.47, "m2a": 17.38}
_CLASS = {"HeadYaw": "m3a", "HeadPitch": "m3b", "ShoulderPitch": "m3a", "ShoulderRoll": "m3b",
          "ElbowYaw": "m3a", "ElbowRoll": "m3b", "WristYaw": "m2a", "HipYawPitch": "m1a",
          "HipRoll": "m1a", "AnkleRoll": "m1a", "HipPitch": "m1b", "KneePitch": "m1b",
          "AnklePitch": "m1b"}


def _max_speed(name):
    base = name[1:] if name[0] in "LR" and name[1:] in _CLASS else name
    return _SPEED_CLASS[_CLASS[base]] if base in _CLASS else 2.0


MAX_SPEED = [_max_speed(n) for n in JOINTS]
# A crouch low over the feet: the pose the bridge sits the robot down to before cutting
# stiffness (knees bent to 2.1 rad, ankles near their limit, arms forward).
SIT_POSE = [0.0] * N
for _name, _value in (("HipPitch", -0.70), ("KneePitch", 2.10), ("AnklePitch", -1.18),
                      ("ShoulderPitch", 0.90), ("HipRoll", 0.0)):
    for _side in "LR":
        SIT_POSE[IDX[_side + _name]] = _value
SIT_POSE[IDX["LShoulderRoll"]], SIT_POSE[IDX["RShoulderRoll"]] = 0.1, -0.1
SIT_POSE[IDX["LElbowRoll"]], SIT_POSE[IDX["RElbowRoll"]] = -0.5, 0.5
LEGS = set(IDX[s + j] for s in "LR" for j in ("HipRoll", "HipPitch", "KneePitch", "AnklePitch",
                                                "AnkleRoll") ) | set([IDX["LHipYawPitch"]])

GRAVITY = 9.80665  # FSR kg -> N


def clamp(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


# ------------------------------------------------------------------------------------------------
# MessagePack (the subset LoLA and the link use: nil, bool, int, float, str, bin, array, map).

class Incomplete(Exception):
    """More bytes are needed to finish the value."""


if sys.version_info[0] >= 3:
    _text_type, _int_types = str, (int,)
else:  # pragma: no cover - Python 2.7 on a V5
    _text_type, _int_types = unicode, (int, long)  # noqa: F821


def _mp_container_header(n, fix, code16, out):
    """An array or map header: fix|n below 16 entries, else code16 (16-bit) or code16 + 1 (32-bit)."""
    if n < 16:
        out.append(fix | n)
    elif n < 65536:
        out.extend(struct.pack(">BH", code16, n))
    else:
        out.extend(struct.pack(">BI", code16 + 1, n))


def mp_pack(obj, out=None):
    top = out is None
    if top:
        out = bytearray()
    if obj is None:
        out.append(0xc0)
    elif obj is True:
        out.append(0xc3)
    elif obj is False:
        out.append(0xc2)
    elif isinstance(obj, _int_types):
        if 0 <= obj < 128:
            out.append(obj)
        elif -32 <= obj < 0:
            out.append(obj & 0xff)
        elif 0 <= obj < 2 ** 32:
            out.extend(struct.pack(">BI", 0xce, obj))
        elif 0 <= obj < 2 ** 64:
            out.extend(struct.pack(">BQ", 0xcf, obj))
        elif -2 ** 63 <= obj < 0:
            out.extend(struct.pack(">Bq", 0xd3, obj))
        else:
            raise ValueError("integer out of range")
    elif isinstance(obj, float):
        out.extend(struct.pack(">Bd", 0xcb, obj))
    elif isinstance(obj, (_text_type, str)) and not isinstance(obj, (bytes, bytearray)) or (
            sys.version_info[0] < 3 and isinstance(obj, str)):
        data = obj.encode("utf-8") if isinstance(obj, _text_type) else obj
        n = len(data)
        if n < 32:
            out.append(0xa0 | n)
        elif n < 256:
            out.extend(struct.pack(">BB", 0xd9, n))
        elif n < 65536:
            out.extend(struct.pack(">BH", 0xda, n))
        else:
            out.extend(struct.pack(">BI", 0xdb, n))
        out.extend(data)
    elif isinstance(obj, (bytes, bytearray)):
        n = len(obj)
        out.extend(struct.pack(">BI", 0xc6, n))
        out.extend(obj)
    elif isinstance(obj, (list, tuple)):
        _mp_container_header(len(obj), 0x90, 0xdc, out)
        for item in obj:
            mp_pack(item, out)
    elif isinstance(obj, dict):
        _mp_container_header(len(obj), 0x80, 0xde, out)
        for key in sorted(obj):
            mp_pack(key, out)
            mp_pack(obj[key], out)
    else:
        raise TypeError("cannot pack %r" % type(obj))
    return bytes(out) if top else out


_FIXED = {0xca: (">f", 4), 0xcb: (">d", 8), 0xcc: (">B", 1), 0xcd: (">H", 2), 0xce: (">I", 4),
          0xcf: (">Q", 8), 0xd0: (">b", 1), 0xd1: (">h", 2), 0xd2: (">i", 4), 0xd3: (">q", 8)}


def mp_unpack(buf, pos=0, depth=0):
    """Decodes one value of bytearray `buf` at `pos`: (value, next pos). Raises Incomplete when
    the value is cut short, ValueError when it is not MessagePack."""
    if depth > 32:
        raise ValueError("nested too deep")
    if pos >= len(buf):
        raise Incomplete()
    b = buf[pos]
    pos += 1

    def need(n):
        if pos + n > len(buf):
            raise Incomplete()

    def take(fmt, n):
        need(n)
        return struct.unpack(fmt, bytes(buf[pos:pos + n]))[0]

    if b <= 0x7f:
        return b, pos
    if b >= 0xe0:
        return b - 0x100, pos
    if b == 0xc0:
        return None, pos
    if b == 0xc2:
        return False, pos
    if b == 0xc3:
        return True, pos
    if b in _FIXED:
        fmt, n = _FIXED[b]
        return take(fmt, n), pos + n
    if 0xa0 <= b <= 0xbf or b in (0xd9, 0xda, 0xdb):
        if b <= 0xbf:
            n = b & 0x1f
        else:
            w = {0xd9: 1, 0xda: 2, 0xdb: 4}[b]
            n = take({1: ">B", 2: ">H", 4: ">I"}[w], w)
            pos += w
        need(n)
        return bytes(buf[pos:pos + n]).decode("utf-8"), pos + n
    if b in (0xc4, 0xc5, 0xc6):
        w = {0xc4: 1, 0xc5: 2, 0xc6: 4}[b]
        n = take({1: ">B", 2: ">H", 4: ">I"}[w], w)
        pos += w
        need(n)
        return bytes(buf[pos:pos + n]), pos + n
    if 0x90 <= b <= 0x9f or b in (0xdc, 0xdd):
        if b <= 0x9f:
            n = b & 0x0f
        else:
            w = 2 if b == 0xdc else 4
            n = take(">H" if w == 2 else ">I", w)
            pos += w
        items = []
        for _ in range(n):
            item, pos = mp_unpack(buf, pos, depth + 1)
            items.append(item)
        return items, pos
    if 0x80 <= b <= 0x8f or b in (0xde, 0xdf):
        if b <= 0x8f:
            n = b & 0x0f
        else:
            w = 2 if b == 0xde else 4
            n = take(">H" if w == 2 else ">I", w)
            pos += w
        out = {}
        for _ in range(n):
            key, pos = mp_unpack(buf, pos, depth + 1)
            value, pos = mp_unpack(buf, pos, depth + 1)
            out[key] = value
        return out, pos
    raise ValueError("byte 0x%02x starts no MessagePack value" % b)


def frame(obj):
    payload = mp_pack(obj)
    return struct.pack(">I", len(payload)) + payload


# ------------------------------------------------------------------------------------------------
# Conversions to the link (SI, REP-103), one function per robot format; each is pinned by a test.

def accel_to_rep103(raw, robot):
    """Both generations report gravity as negative z when upright; V6 mirrors y against V5."""
    if robot == "V6":
        return [-raw[0], raw[1], -raw[2]]
    return [-raw[0], -raw[1], -raw[2]]


def gyro_to_rep103(raw, robot):
    if robot == "V6":
        return [raw[0], raw[1], -raw[2]]
    return [raw[0], raw[1], raw[2]]


def fsr_to_newton(kg):
    return [max(0.0, float(v)) * GRAVITY for v in kg]


def _floats(values, n, key):
    if not isinstance(values, (list, tuple)) or len(values) < n:
        raise ValueError("'%s' must hold %d values" % (key, n))
    out = [float(v) for v in values[:n]]
    for v in out:
        if v != v or v in (float("inf"), float("-inf")):
            raise ValueError("'%s' holds a non-finite value" % key)
    return out


def lola_to_sensors(m):
    """A LoLA sensor map (V6) -> the link's sensor fields (without seq/time/safety)."""
    battery = _floats(m.get("Battery", [0, 0, 0, 0]), 4, "Battery")
    touch = m.get("Touch", [0.0] * 14)
    angles = _floats(m["Angles"], 2, "Angles")
    return {
        "q_rad": _floats(m["Position"], N, "Position"),
        "stiffness": _floats(m["Stiffness"], N, "Stiffness"),
        "current_A": _floats(m["Current"], N, "Current"),
        "temperature_C": _floats(m["Temperature"], N, "Temperature"),
        "status": [int(round(v)) for v in _floats(m["Status"], N, "Status")],  # int or float
        "gyro_T_rad_s": gyro_to_rep103(_floats(m["Gyroscope"], 3, "Gyroscope"), "V6"),
        "accel_T_m_s2": accel_to_rep103(_floats(m["Accelerometer"], 3, "Accelerometer"), "V6"),
        "roll_rad": angles[0], "pitch_rad": angles[1],
        "fsr_N": fsr_to_newton(_floats(m["FSR"], 8, "FSR")),
        # LoLA's Battery: charge, status, current, temperature.
        "battery": [battery[0], battery[2], battery[3]],
        "chest_button": bool(touch) and float(touch[0]) > 0.5,
    }


def dcm_key(joint, what):
    return "Device/SubDeviceList/%s/%s/Value" % (joint, what)


_IMU = "Device/SubDeviceList/InertialSensor/%s/Sensor/Value"
_FSR_NAMES = ["FrontLeft", "FrontRight", "RearLeft", "RearRight"]
DCM_KEYS = ([dcm_key(j, "Position/Sensor") for j in JOINTS] +
            [dcm_key(j, "Hardness/Actuator") for j in JOINTS] +
            [dcm_key(j, "ElectricCurrent/Sensor") for j in JOINTS] +
            [dcm_key(j, "Temperature/Sensor") for j in JOINTS] +
            ["Device/SubDeviceList/%s/Temperature/Sensor/Status" % j for j in JOINTS] +
            [_IMU % ("Accelerometer" + a) for a in "XYZ"] + [_IMU % ("Gyroscope" + a) for a in "XYZ"] +
            [_IMU % "AngleX", _IMU % "AngleY"] +
            ["Device/SubDeviceList/%s/FSR/%s/Sensor/Value" % (f, s) for f in ("LFoot", "RFoot")
             for s in _FSR_NAMES] +
            ["Device/SubDeviceList/ChestBoard/Button/Sensor/Value",
             "Device/SubDeviceList/Battery/Charge/Sensor/Value",
             "Device/SubDeviceList/Battery/Current/Sensor/Value",
             "Device/SubDeviceList/Battery/Temperature/Sensor/Value"])


def dcm_to_sensors(values):
    """ALMemory values in DCM_KEYS order (V5) -> the link's sensor fields."""
    v = _floats([0.0 if x is None else x for x in values], len(DCM_KEYS), "ALMemory")
    o = 5 * N
    return {
        "q_rad": v[0:N], "stiffness": v[N:2 * N], "current_A": v[2 * N:3 * N],
        "temperature_C": v[3 * N:4 * N], "status": [int(round(x)) for x in v[4 * N:5 * N]],
        "accel_T_m_s2": accel_to_rep103(v[o:o + 3], "V5"),
        "gyro_T_rad_s": gyro_to_rep103(v[o + 3:o + 6], "V5"),
        "roll_rad": v[o + 6], "pitch_rad": v[o + 7],
        "fsr_N": fsr_to_newton(v[o + 8:o + 16]),
        "chest_button": v[o + 16] > 0.5,
        "battery": [v[o + 17], v[o + 18], v[o + 19]],
    }


# ------------------------------------------------------------------------------------------------
# Robots.

class LolaRobot(object):
    """V6: LoLA's Unix socket. One sensor map per cycle; exactly one reply per map."""
    kind = "V6"
    capabilities = ["lola"]

    def __init__(self, path, connect_timeout_s=5.0):
        deadline = monotonic() + connect_timeout_s
        while True:
            try:
                self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                self.sock.connect(path)
                break
            except socket.error:
                self.sock.close()
                if monotonic() > deadline:
                    raise
                time.sleep(0.1)
        self.buf = bytearray()
        self.body_id = ""
        self.cycle_period_s = 0.012

    def wait(self, timeout_s):
        """The next sensor map, or None when none came within timeout_s."""
        deadline = monotonic() + timeout_s
        while True:
            try:
                value, end = mp_unpack(self.buf)
                del self.buf[:end]
                if isinstance(value, dict):
                    cfg = value.get("RobotConfig")
                    if cfg and not self.body_id:
                        self.body_id = str(cfg[0])
                    return value
                continue
            except Incomplete:
                pass
            left = deadline - monotonic()
            if left <= 0:
                return None
            r, _, _ = select.select([self.sock], [], [], left)
            if r:
                data = self.sock.recv(65536)
                if not data:
                    raise IOError("LoLA closed the connection")
                self.buf.extend(data)

    def read(self, timeout_s):
        m = self.wait(timeout_s)
        return None if m is None else lola_to_sensors(m)

    def write(self, q, stiffness):
        self.sock.sendall(mp_pack({"Position": [float(x) for x in q],
                                   "Stiffness": [float(x) for x in stiffness]}))


class NaoqiRobot(object):
    """V5: NAOqi 2.1 -- ALMemory for the sensors, DCM aliases for the actuators."""
    kind = "V5"
    capabilities = ["dcm"]

    def __init__(self, ip, port, period_s):
        import naoqi  # the module the robot ships (a stand-in in the tests)
        self.memory = naoqi.ALProxy("ALMemory", ip, port)
        self.dcm = naoqi.ALProxy("DCM", ip, port)
        self.cycle_period_s = period_s
        self.body_id = str(self.memory.getData("Device/DeviceList/ChestBoard/BodyId") or "")
        self.dcm.createAlias(["safefall_position",
                              [dcm_key(j, "Position/Actuator") for j in JOINTS]])
        self.dcm.createAlias(["safefall_stiffness",
                              [dcm_key(j, "Hardness/Actuator") for j in JOINTS]])
        self.next_t = monotonic()

    def read(self, timeout_s):
        self.next_t += self.cycle_period_s
        delay = self.next_t - monotonic()
        if delay > 0:
            time.sleep(delay)
        elif delay < -self.cycle_period_s:
            self.next_t = monotonic()  # fell behind: do not try to catch up
        return dcm_to_sensors(self.memory.getListData(DCM_KEYS))

    def write(self, q, stiffness):
        t = self.dcm.getTime(0)  # applied on the next DCM cycle
        for alias, values in (("safefall_position", q), ("safefall_stiffness", stiffness)):
            self.dcm.setAlias([alias, "ClearAll", "time-separate", 0, [t],
                               [[float(v)] for v in values]])


# ------------------------------------------------------------------------------------------------
# The link: one server at a time, over TCP.

class Link(object):
    def __init__(self, host, port, log):
        self.listener = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET,
                                      socket.SOCK_STREAM)
        self.listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.listener.bind((host, port))
        self.listener.listen(2)
        self.listener.setblocking(False)
        self.port = self.listener.getsockname()[1]
        self.log = log
        self.client = None
        self.buf = bytearray()
        self.server_hello = False
        self.refused = {"malformed": 0, "oversized": 0, "out_of_order": 0, "stale": 0,
                        "unexpected": 0}
        self.last_cmd_seq = 0
        self.sent = {}  # sensor seq -> robot time it was sent (recent ones only)
        self.seq = 0

    def refuse(self, kind, reason):
        self.refused[kind] += 1
        self.log("refused", why=kind, reason=reason)

    def accept(self, hello):
        try:
            conn, addr = self.listener.accept()
        except socket.error:
            return
        if self.client is not None:
            self.log("link", event="second server refused", peer=str(addr))
            conn.close()
            return
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        conn.setblocking(False)
        self.client, self.buf, self.server_hello = conn, bytearray(), False
        self.last_cmd_seq, self.sent = 0, {}
        self.log("link", event="server connected", peer=str(addr))
        self.send(hello)

    def drop(self, why):
        if self.client is not None:
            self.log("link", event="server disconnected", reason=why)
            try:
                self.client.close()
            except socket.error:
                pass
        self.client = None

    def send(self, obj):
        if self.client is None:
            return
        data = frame(obj)
        try:
            self.client.setblocking(True)
            self.client.settimeout(0.005)
            self.client.sendall(data)
        except (socket.error, socket.timeout) as e:  # a server that stops reading is dropped
            self.drop("send failed: %s" % e)
            return
        finally:
            if self.client is not None:
                self.client.setblocking(False)

    def send_sensors(self, now, fields, safety):
        self.seq += 1
        msg = dict(fields)
        msg.update({"t": "sensor", "seq": self.seq, "t_robot_s": now, "safety": safety,
                    "last_command_seq": self.last_cmd_seq,
                    "refused_commands": sum(self.refused.values())})
        self.sent[self.seq] = now
        for old in [s for s in self.sent if s < self.seq - 64]:
            del self.sent[old]
        self.send(msg)
        return self.seq

    def receive(self, now, stale_s):
        """Reads what arrived; returns the valid command frames in order."""
        out = []
        if self.client is None:
            return out
        while True:
            try:
                data = self.client.recv(65536)
            except socket.error as e:
                if e.args and e.args[0] in (errno.EAGAIN, errno.EWOULDBLOCK):
                    break
                self.drop("recv failed: %s" % e)
                return out
            if not data:
                self.drop("closed by the server")
                return out
            self.buf.extend(data)
        while len(self.buf) >= 4:
            n = struct.unpack(">I", bytes(self.buf[:4]))[0]
            if n == 0 or n > MAX_FRAME_BYTES:
                self.refuse("oversized", "frame length %d" % n)
                self.drop("lost framing")
                return out
            if len(self.buf) < 4 + n:
                break
            payload = self.buf[4:4 + n]
            del self.buf[:4 + n]
            cmd = self.check(payload, now, stale_s)
            if cmd is not None:
                out.append(cmd)
        return out

    def check(self, payload, now, stale_s):
        try:
            m, end = mp_unpack(payload)
            if end != len(payload):
                raise ValueError("trailing bytes")
        except (Incomplete, ValueError, UnicodeDecodeError, struct.error) as e:
            self.refuse("malformed", "not MessagePack: %s" % e)
            return None
        if not isinstance(m, dict):
            self.refuse("malformed", "not a map")
            return None
        t = m.get("t")
        if t == "hello":
            if m.get("v") != PROTOCOL_VERSION:
                self.log("link", event="protocol version mismatch", version=str(m.get("v")))
                self.drop("protocol version %r, this bridge speaks %d" % (m.get("v"),
                                                                         PROTOCOL_VERSION))
            else:
                self.server_hello = True
            return None
        if t == "heartbeat":
            return None
        if t != "command":
            self.refuse("malformed", "unknown message type %r" % (t,))
            return None
        if not self.server_hello:
            self.refuse("unexpected", "command before the server's hello")
            return None
        try:
            seq, answers = m["seq"], m["answers"]
            if not isinstance(seq, _int_types) or not isinstance(answers, _int_types):
                raise ValueError("seq/answers must be integers")
            q = _floats(m["q_rad"], N, "q_rad")
            s = _floats(m["stiffness"], N, "stiffness")
            if len(m["q_rad"]) != N or len(m["stiffness"]) != N:
                raise ValueError("arrays must hold 25 values")
            if min(s) < 0.0 or max(s) > 1.0:
                raise ValueError("stiffness must be within 0..1")
        except (KeyError, TypeError, ValueError) as e:
            self.refuse("malformed", "command: %s" % e)
            return None
        if seq <= self.last_cmd_seq:
            self.refuse("out_of_order", "command seq %d after %d (replay)" % (seq,
                                                                               self.last_cmd_seq))
            return None
        sent_at = self.sent.get(answers)
        if answers > self.seq or sent_at is None:
            self.refuse("stale" if answers <= self.seq else "malformed",
                        "answers sensor frame %d (newest %d)" % (answers, self.seq))
            return None
        if now - sent_at > stale_s:
            self.refuse("stale", "answers a frame %.0f ms old" % ((now - sent_at) * 1e3))
            return None
        self.last_cmd_seq = seq
        return {"seq": seq, "q": q, "stiffness": s, "estop": m.get("estop") is True,
                "rearm": m.get("rearm") is True}


# ------------------------------------------------------------------------------------------------
# Safety: the state machine that decides what reaches the motors.

DEFAULTS_OFF_RAMP_S = 0.3


class Safety(object):
    """States: active (commands forwarded, clamped), hold, limp, sitting, off, estop."""

    def __init__(self, cfg, log):
        self.cfg = cfg
        self.log = log
        self.state = "hold"  # until a first valid command: hold what the robot was doing
        self.armed = False  # a server has commanded since start (the watchdog is live)
        self.entered = monotonic()
        self.last_valid = None
        self.out_q = None
        self.out_s = None
        self.start_q = None
        self.start_s = None
        self.prev_chest = False
        self.prev_step = None
        self.late_s = 0.0

    def go(self, state, now, reason):
        if state == self.state:
            return
        self.log("safety", **{"from": self.state, "to": state, "reason": reason, "t_robot_s": now,
                              "last_valid_command_t_s": self.last_valid,
                              "since_last_valid_ms": None if self.last_valid is None
                              else round((now - self.last_valid) * 1e3, 1),
                              "cycle_late_ms": round(self.late_s * 1e3, 1)})
        self.state, self.entered = state, now
        self.start_q, self.start_s = list(self.out_q), list(self.out_s)

    def tilted(self, sensors):
        tilt = math.sqrt(sensors["roll_rad"] ** 2 + sensors["pitch_rad"] ** 2)
        rate = math.sqrt(sensors["gyro_T_rad_s"][0] ** 2 + sensors["gyro_T_rad_s"][1] ** 2)
        return tilt > self.cfg["tilt_limp_rad"] or rate > self.cfg["fall_rate_rad_s"]

    def limit_stiffness(self, s, status):
        cap = self.cfg["max_stiffness"]
        out = []
        for i in range(N):
            c = cap
            if status[i] >= 3:
                c = 0.0
            elif status[i] == 2:
                c = min(c, self.cfg["very_hot_stiffness"])
            elif status[i] == 1:
                c = min(c, self.cfg["hot_stiffness"])
            out.append(clamp(s[i], 0.0, c))
        return out

    def clamp_step(self, target, dt):
        out = []
        for i in range(N):
            lo, hi = LIMITS[JOINTS[i]]
            t = clamp(target[i], lo, hi)
            step = MAX_SPEED[i] * self.cfg["speed_fraction"] * dt
            out.append(clamp(t, self.out_q[i] - step, self.out_q[i] + step))
        return out

    def step(self, now, sensors, commands, dt, stopping=False):
        """One robot cycle: returns (positions, stiffness) for the motors. The watchdog is
        evaluated here, so its reaction is measured against this step's own lateness: how much
        more than one period passed since the previous step (logged with every state change as
        `cycle_late_ms`; on a robot this is the cycle LoLA/DCM delivered late, on an overloaded
        test machine also the bridge's own scheduling)."""
        self.late_s = 0.0 if self.prev_step is None else max(0.0, now - self.prev_step - dt)
        self.prev_step = now
        if self.out_q is None:  # first cycle: start from what the robot does
            self.out_q = list(sensors["q_rad"])
            self.out_s = [clamp(x, 0.0, 1.0) for x in sensors["stiffness"]]
            self.start_q, self.start_s = list(self.out_q), list(self.out_s)
        chest = sensors["chest_button"]
        if chest and not self.prev_chest:
            self.go("estop", now, "chest button")
        self.prev_chest = chest
        cmd = None
        for c in commands:
            self.last_valid = now
            cmd = c
            if c["estop"]:
                self.go("estop", now, "e-stop command")
            elif c["rearm"] and self.state in ("estop", "limp", "sitting", "off") and not chest:
                self.go("active", now, "rearmed by the server")
        if cmd is not None and self.state == "hold" and not stopping:
            self.go("active", now, "valid commands again" if self.armed else "first valid command")
        if cmd is not None:
            self.armed = True
        if stopping and self.state not in ("estop", "off"):
            self.off_ramp_s = self.cfg["sigterm_ramp_s"]
            self.go("off", now, "signal: stiffness ramped down")
        # The watchdog: switch now if by the next cycle the newest valid command would be older
        # than the timeout, so that the switch happens within `watchdog_s` of it (robot time).
        if self.state == "active" and now + dt - self.last_valid > self.cfg["watchdog_s"]:
            self.go("limp" if self.tilted(sensors) else "hold", now,
                    "no valid command for %.0f ms" % (self.cfg["watchdog_s"] * 1e3))
        if self.state in ("hold", "sitting") and self.armed and self.tilted(sensors):
            self.go("limp", now, "tilted or falling")
        age = now - self.entered
        q, s = self.out_q, self.out_s
        if self.state == "active":
            if cmd is not None or self.target_q is None:
                cmd = cmd or {"q": self.out_q, "stiffness": self.out_s}
                self.target_q, self.target_s = cmd["q"], cmd["stiffness"]
            q = self.clamp_step(self.target_q, dt)
            s = self.limit_stiffness(self.target_s, sensors["status"])
        elif self.state == "hold":
            q = self.start_q
            s = self.limit_stiffness(self.start_s, sensors["status"])
            if self.armed and age > self.cfg["hold_s"]:
                self.go("sitting", now, "link not back after %.1f s" % self.cfg["hold_s"])
        elif self.state == "sitting":
            f = clamp(age / self.cfg["sit_s"], 0.0, 1.0)
            q = [a + f * (b - a) for a, b in zip(self.start_q, SIT_POSE)]
            s = [min(self.start_s[i], self.cfg["sit_leg_stiffness"] if i in LEGS
                     else self.cfg["sit_arm_stiffness"]) for i in range(N)]
            s = self.limit_stiffness(s, sensors["status"])
            if f >= 1.0:
                self.go("off", now, "sat down")
        elif self.state == "limp":
            q = list(sensors["q_rad"])
            s = [min(x, self.cfg["limp_stiffness"]) for x in self.start_s]
            if age > self.cfg["limp_s"]:
                self.go("off", now, "limp phase over")
        elif self.state == "off":
            f = clamp(1.0 - age / self.off_ramp_s, 0.0, 1.0)
            q = self.start_q
            s = [x * f for x in self.start_s]
        elif self.state == "estop":
            q = list(sensors["q_rad"])
            s = [0.0] * N
        self.out_q, self.out_s = list(q), list(s)
        return self.out_q, self.out_s

    off_ramp_s = DEFAULTS_OFF_RAMP_S
    target_q = None
    target_s = None


DEFAULTS = {"watchdog_s": 0.100, "hold_s": 0.5, "sit_s": 2.0, "limp_s": 1.0, "off_ramp_s": 0.3,
            "tilt_limp_rad": 0.5, "fall_rate_rad_s": 2.0, "max_stiffness": 1.0,
            "hot_stiffness": 0.6, "very_hot_stiffness": 0.3, "speed_fraction": 1.0,
            "limp_stiffness": 0.1, "sit_leg_stiffness": 0.5, "sit_arm_stiffness": 0.3,
            "stale_s": 0.05, "sigterm_ramp_s": 0.5}


# ------------------------------------------------------------------------------------------------

class Logger(object):
    def __init__(self, path):
        self.file = open(path, "a") if path else None

    def __call__(self, kind, **fields):
        fields.update({"kind": kind, "t": round(monotonic(), 4)})
        line = json.dumps(fields, sort_keys=True)
        sys.stderr.write("bridge: %s\n" % line)
        if self.file:
            self.file.write(line + "\n")
            self.file.flush()


def parse_args(argv):
    import argparse
    p = argparse.ArgumentParser(description="safefall bridge: runs on the NAO, serves the link "
                                "to `safefall serve --robot HOST:PORT` (docs/nao.md).")
    p.add_argument("--robot", choices=["v6", "v5"], default="v6",
                   help="v6: LoLA socket (RoboCup image); v5: NAOqi 2.1 ALMemory + DCM")
    p.add_argument("--lola", default="/tmp/robocup", help="LoLA socket path (default %(default)s)")
    p.add_argument("--naoqi", default="127.0.0.1:9559", help="NAOqi address for --robot v5")
    p.add_argument("--period-ms", type=float, default=10.0, help="V5 cycle (default 10 ms)")
    p.add_argument("--listen", default="0.0.0.0:7100",
                   help="address the link listens on (default %(default)s; port 0 = any)")
    p.add_argument("--max-stiffness", type=float, default=DEFAULTS["max_stiffness"],
                   help="stiffness ceiling 0..1 (default %(default)s)")
    p.add_argument("--speed-fraction", type=float, default=DEFAULTS["speed_fraction"],
                   help="joint-speed limit as a fraction of the motors' no-load speed")
    p.add_argument("--watchdog-ms", type=float, default=DEFAULTS["watchdog_s"] * 1e3,
                   help="no valid command this long -> safe state (default 100)")
    p.add_argument("--event-log", default="", help="append JSON lines of events to this file")
    a = p.parse_args(argv)
    if not 0.0 <= a.max_stiffness <= 1.0:
        p.error("--max-stiffness must be within 0..1")
    if not 0.05 <= a.speed_fraction <= 1.0:
        p.error("--speed-fraction must be within 0.05..1")
    if not 20.0 <= a.watchdog_ms <= 1000.0:
        p.error("--watchdog-ms must be within 20..1000")
    host, _, port = a.listen.rpartition(":")
    if not host or not port.isdigit() or int(port) > 65535:
        p.error("--listen must be HOST:PORT")
    a.listen_host, a.listen_port = host.strip("[]"), int(port)
    return a


def main(argv):
    args = parse_args(argv)
    log = Logger(args.event_log)
    cfg = dict(DEFAULTS)
    cfg.update({"max_stiffness": args.max_stiffness, "speed_fraction": args.speed_fraction,
                "watchdog_s": args.watchdog_ms / 1e3})
    if args.robot == "v6":
        robot = LolaRobot(args.lola)
    else:
        host, _, port = args.naoqi.rpartition(":")
        robot = NaoqiRobot(host, int(port), args.period_ms / 1e3)
    link = Link(args.listen_host, args.listen_port, log)
    print("bridge: %s robot, link listening on %s:%d" % (robot.kind, args.listen_host, link.port))
    sys.stdout.flush()
    stop = {"at": None}

    def on_signal(signum, _frame):
        if stop["at"] is None:
            stop["at"] = monotonic()

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    safety = Safety(cfg, log)
    while True:
        sensors = robot.read(timeout_s=1.0)
        now = monotonic()
        if sensors is None:
            log("robot", event="no sensor frame for 1 s")
            continue
        hello = {"t": "hello", "v": PROTOCOL_VERSION, "role": "bridge", "robot": robot.kind,
                 "body_id": robot.body_id, "joints": JOINTS,
                 "cycle_period_s": robot.cycle_period_s, "capabilities": robot.capabilities,
                 "software": BRIDGE_VERSION}
        commands = []
        try:
            link.accept(hello)
            link.send_sensors(now, sensors, safety.state)
            # Wait a part of the cycle for the answer to this frame, then act with what is there.
            commands = link.receive(now, cfg["stale_s"])
            deadline = now + 0.45 * robot.cycle_period_s
            while link.client is not None and not commands and monotonic() < deadline:
                select.select([link.client], [], [], max(0.0, deadline - monotonic()))
                commands += link.receive(monotonic(), cfg["stale_s"])
        except Exception as e:  # the link never takes the robot down: drop it, stay in control
            log("link", event="error", reason="%s: %s" % (type(e).__name__, e))
            link.drop("error")
        q, s = safety.step(monotonic(), sensors, commands, robot.cycle_period_s,
                           stopping=stop["at"] is not None)
        robot.write(q, s)
        if stop["at"] is not None and monotonic() - stop["at"] > cfg["sigterm_ramp_s"] + 0.02:
            log("exit", reason="signal", stiffness_max=max(s))
            link.drop("bridge stopping")
            return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
