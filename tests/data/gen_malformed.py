#!/usr/bin/env python3
"""Writes malformed_requests.jsonl beside this script: requests that the server must refuse
with an error and NO state change (tests/api/malformed_corpus_test.cc).

One JSON object per line: {"name", "method", "path", "body" | "body_b64", "status"} where
status is the expected HTTP status. Bodies are raw text (they are usually NOT valid JSON).
Run: python3 tests/data/gen_malformed.py"""
import base64
import json
import os

cases = []


def add(name, method, path, body, status=400, raw=False):
    case = {"name": name, "method": method, "path": path, "status": status}
    if isinstance(body, bytes):
        case["body_b64"] = base64.b64encode(body).decode()
    else:
        case["body"] = body if raw or isinstance(body, str) else json.dumps(body)
    cases.append(case)


MUTATING = [("POST", "/api/v1/reset"), ("POST", "/api/v1/push"), ("PUT", "/api/v1/controller"),
            ("PUT", "/api/v1/objects"), ("POST", "/api/v1/sim"), ("PUT", "/api/v1/profile"),
            ("POST", "/api/v1/trials")]

GARBAGE = {
    "empty": "", "open_brace": "{", "close_brace": "}", "array": "[]", "null": "null",
    "number": "1", "string": '"stand"', "missing_value": '{"a":}', "single_quotes": "{'a': 1}",
    "trailing_comma": '{"pose":"stand",}', "bare_nan": "NaN", "nan_value": '{"x": NaN}',
    "infinity_value": '{"x": Infinity}', "two_objects": "{} {}", "comment": "/* c */ {}",
    "trailing_garbage": '{"pose":"stand"} x', "deep_nesting": "[" * 40 + "]" * 40,
    "deep_object": '{"a":' * 40 + "1" + "}" * 40, "duplicate_keys": '{"pose":"stand","pose":"stand"}',
    "unterminated_string": '{"pose":"stand}', "bad_escape": '{"pose":"\\x"}',
    "number_overflow": '{"x": 1e999}', "control_char": '{"pose":"st\u0001and"}',
}
for method, path in MUTATING:
    route = path.rsplit("/", 1)[1]
    for gname, body in GARBAGE.items():
        add(f"{route}/{gname}", method, path, body)
    add(f"{route}/invalid_utf8", method, path, b'{"pose":"\xff\xfe"}')
    add(f"{route}/unknown_field", method, path, {"definitely_unknown": 1})

# --- reset ---
for name, body in {
    "missing_pose": {}, "pose_number": {"pose": 1}, "pose_unknown": {"pose": "sit"},
    "pose_case": {"pose": "Stand"}, "pose_null": {"pose": None}, "pose_array": {"pose": ["stand"]},
    "seed_negative": {"pose": "stand", "seed": -1}, "seed_float": {"pose": "stand", "seed": 1.5},
    "seed_string": {"pose": "stand", "seed": "1"}, "seed_too_big": {"pose": "stand", "seed": 2**53},
    "seed_bool": {"pose": "stand", "seed": True}, "extra": {"pose": "stand", "speed": 1},
}.items():
    add(f"reset/{name}", "POST", "/api/v1/reset", body)

# --- push ---
ok_push = {"heading_deg": 0, "force_N": 20, "duration_s": 0.1}


def push(**kw):
    p = dict(ok_push)
    for k, v in kw.items():
        if v is ...:
            del p[k]
        else:
            p[k] = v
    return p


for field in ["heading_deg", "force_N", "duration_s"]:
    add(f"push/missing_{field}", "POST", "/api/v1/push", push(**{field: ...}))
    for tname, value in {"string": "1", "null": None, "bool": True, "array": [1], "object": {}}.items():
        add(f"push/{field}_{tname}", "POST", "/api/v1/push", push(**{field: value}))
for name, kw in {
    "heading_high": {"heading_deg": 180.5}, "heading_low": {"heading_deg": -181},
    "heading_huge": {"heading_deg": 1e308}, "force_negative": {"force_N": -1},
    "force_high": {"force_N": 500.001}, "force_huge": {"force_N": 1e300},
    "force_over_physical": {"force_N": 250.001},
    "impulse_over_physical": {"force_N": 100, "duration_s": 1.01},
    "fling_across_the_room": {"force_N": 500, "duration_s": 5},
    "duration_negative": {"duration_s": -0.1}, "duration_high": {"duration_s": 5.01},
    "height_zero": {"height_m": 0}, "height_negative": {"height_m": -1},
    "height_high": {"height_m": 1.5}, "height_string": {"height_m": "0.3"},
    "body_empty": {"body": ""}, "body_space": {"body": "tor so"}, "body_number": {"body": 3},
    "body_long": {"body": "a" * 33}, "body_slash": {"body": "../torso"},
    "release_number": {"release_on_trigger": 1}, "release_string": {"release_on_trigger": "true"},
    "extra_field": {"force": 10},
}.items():
    add(f"push/{name}", "POST", "/api/v1/push", push(**kw))
add("push/unknown_body", "POST", "/api/v1/push", push(body="no_such_body"), status=404)

# --- controller ---
for name, body in {
    "action_unknown": {"support_action": "jump"}, "action_case": {"support_action": "Auto"},
    "action_number": {"support_action": 2}, "action_null": {"support_action": None},
    "inertia_number": {"inertia_shaping": 1}, "inertia_string": {"inertia_shaping": "true"},
    "target_high": {"target_heading_deg": 181}, "target_low": {"target_heading_deg": -200},
    "target_string": {"target_heading_deg": "90"}, "target_bool": {"target_heading_deg": False},
    "trigger_low": {"trigger_lean_deg": 0}, "trigger_high": {"trigger_lean_deg": 61},
    "trigger_null": {"trigger_lean_deg": None}, "enabled_null": {"enabled": None},
    "enabled_string": {"enabled": "no"}, "valid_then_bad": {"inertia_shaping": True, "enabled": 0},
    "extra": {"support_action": "auto", "gain": 2},
}.items():
    add(f"controller/{name}", "PUT", "/api/v1/controller", body)

# --- objects ---
ok_obj = {"name": "vase", "x_m": 0.5, "y_m": 0.0, "radius_m": 0.05}


def obj(**kw):
    o = dict(ok_obj)
    for k, v in kw.items():
        if v is ...:
            del o[k]
        else:
            o[k] = v
    return o


for name, body in {
    "missing_objects": {}, "objects_object": {"objects": {}}, "objects_null": {"objects": None},
    "objects_string": {"objects": "vase"}, "too_many": {"objects": [obj(name=f"o{i}") for i in range(17)]},
    "duplicate_names": {"objects": [obj(), obj(x_m=1.0)]}, "element_number": {"objects": [1]},
    "element_null": {"objects": [None]}, "missing_name": {"objects": [obj(name=...)]},
    "missing_x": {"objects": [obj(x_m=...)]}, "missing_y": {"objects": [obj(y_m=...)]},
    "missing_radius": {"objects": [obj(radius_m=...)]}, "name_empty": {"objects": [obj(name="")]},
    "name_space": {"objects": [obj(name="a vase")]}, "name_long": {"objects": [obj(name="v" * 33)]},
    "name_number": {"objects": [obj(name=7)]}, "name_unicode": {"objects": [obj(name="vasé")]},
    "x_far": {"objects": [obj(x_m=10.5)]}, "y_far": {"objects": [obj(y_m=-11)]},
    "x_string": {"objects": [obj(x_m="0.5")]}, "radius_zero": {"objects": [obj(radius_m=0)]},
    "radius_big": {"objects": [obj(radius_m=2)]}, "height_zero": {"objects": [obj(height_m=0)]},
    "height_big": {"objects": [obj(height_m=3)]}, "weight_negative": {"objects": [obj(weight=-1)]},
    "weight_big": {"objects": [obj(weight=11)]}, "element_extra": {"objects": [obj(color="red")]},
    "second_bad": {"objects": [obj(), obj(name="b", radius_m=-1)]}, "extra": {"objects": [], "x": 1},
}.items():
    add(f"objects/{name}", "PUT", "/api/v1/objects", body)

# --- sim ---
for name, body in {
    "missing_action": {}, "action_unknown": {"action": "stop"}, "action_case": {"action": "Pause"},
    "action_number": {"action": 0}, "steps_zero": {"action": "step", "steps": 0},
    "steps_big": {"action": "step", "steps": 10001}, "steps_float": {"action": "step", "steps": 1.5},
    "steps_string": {"action": "step", "steps": "1"}, "steps_with_pause": {"action": "pause", "steps": 1},
    "speed_low": {"action": "set_speed", "speed": 0.01}, "speed_high": {"action": "set_speed", "speed": 21},
    "speed_zero": {"action": "set_speed", "speed": 0}, "speed_negative": {"action": "set_speed", "speed": -1},
    "speed_missing": {"action": "set_speed"}, "speed_string": {"action": "set_speed", "speed": "2"},
    "speed_with_resume": {"action": "resume", "speed": 2}, "extra": {"action": "pause", "now": True},
}.items():
    add(f"sim/{name}", "POST", "/api/v1/sim", body)
add("sim/step_while_running", "POST", "/api/v1/sim", {"action": "step", "steps": 1}, status=409)

# --- profile ---
for name, body in {
    "missing_profile": {}, "profile_unknown": {"profile": "real"}, "profile_number": {"profile": 1},
    "profile_null": {"profile": None}, "period_zero": {"profile": "ideal", "control_period_s": 0},
    "period_big": {"profile": "ideal", "control_period_s": 0.5},
    "latency_negative": {"profile": "ideal", "command_latency_s": -0.01},
    "latency_big": {"profile": "ideal", "command_latency_s": 1},
    "noise_negative": {"profile": "ideal", "joint_angle_noise_rad": -1},
    "imu_noise_big": {"profile": "ideal", "imu_angle_noise_rad": 1},
    "drift_big": {"profile": "ideal", "yaw_drift_rad_s": 1}, "fsr_big": {"profile": "ideal", "fsr_noise_N": 6},
    "torque_big": {"profile": "ideal", "torque_scale": 1.5}, "torque_zero": {"profile": "ideal", "torque_scale": 0},
    "bool_number": {"profile": "ideal", "has_yaw": 1}, "bool_string": {"profile": "ideal", "joint_velocities": "no"},
    "name_field": {"profile": "ideal", "name": "x"}, "period_not_multiple": {"profile": "ideal", "control_period_s": 0.00123},
}.items():
    add(f"profile/{name}", "PUT", "/api/v1/profile", body)

# --- trials ---
for name, body in {
    "missing_push": {"pose": "stand"}, "push_null": {"push": None}, "push_array": {"push": [0, 20, 0.1]},
    "push_bad_force": {"push": push(force_N=501)}, "push_missing_heading": {"push": push(heading_deg=...)},
    "push_extra": {"push": push(x=1)}, "pose_unknown": {"push": ok_push, "pose": "kneel"},
    "controller_bad": {"push": ok_push, "controller": {"support_action": "fly"}},
    "controller_array": {"push": ok_push, "controller": []},
    "objects_bad": {"push": ok_push, "objects": [obj(radius_m=5)]},
    "objects_object": {"push": ok_push, "objects": {"name": "a"}},
    "profile_number": {"push": ok_push, "profile": 5}, "profile_unknown": {"push": ok_push, "profile": "x"},
    "profile_object_bad": {"push": ok_push, "profile": {"profile": "ideal", "torque_scale": 9}},
    "seed_negative": {"push": ok_push, "seed": -1}, "seed_float": {"push": ok_push, "seed": 0.5},
    "max_time_zero": {"push": ok_push, "max_time_s": 0}, "max_time_big": {"push": ok_push, "max_time_s": 21},
    "push_delay_big": {"push": ok_push, "push_delay_s": 3}, "extra": {"push": ok_push, "speed": 2},
}.items():
    add(f"trials/{name}", "POST", "/api/v1/trials", body)

# --- routes and methods ---
for method, path, status in [
    ("GET", "/api/v1/push", 405), ("GET", "/api/v1/reset", 405), ("GET", "/api/v1/sim", 405),
    ("DELETE", "/api/v1/controller", 405), ("PATCH", "/api/v1/objects", 405),
    ("POST", "/api/v1/health", 405), ("PUT", "/api/v1/state", 405), ("POST", "/api/v1/model", 405),
    ("PUT", "/api/v1/reset", 405), ("DELETE", "/api/v1/trials", 405), ("POST", "/api/v1/trials/1", 405),
    ("POST", "/api/v1/controller", 405), ("PUT", "/api/v1/push", 405),
    ("GET", "/api/v1/nothing", 404), ("POST", "/api/v1/nothing", 404), ("GET", "/api/v2/health", 404),
    ("GET", "/api/v1/health/", 404), ("GET", "/api/v1/trials/abc", 404), ("GET", "/api/v1/trials/0", 404),
    ("GET", "/api/v1/trials/-1", 404), ("GET", "/api/v1/trials/999999", 404),
    ("GET", "/api/v1/trials/1x", 404), ("POST", "/api/v1/pushes", 404), ("GET", "/api/v1/ws", 400),
    ("GET", "/api/v1/trials?limit=0", 400), ("GET", "/api/v1/trials?limit=x", 400),
    ("GET", "/../../etc/passwd", 404), ("GET", "/%2e%2e/%2e%2e/etc/passwd", 404),
    ("GET", "/src/%2e%2e/%2e%2e/CMakeLists.txt", 404), ("GET", "/%2E%2E%2Fserver", 404),
    ("GET", "/.git/config", 404), ("GET", "/%00index.html", 400), ("GET", "/%zz", 400),
    ("GET", "/..%5c..%5cCMakeLists.txt", 400), ("POST", "/index.html", 405),
]:
    add(f"route/{method}{path}", method, path, "", status=status)

here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "malformed_requests.jsonl"), "w") as f:
    for c in cases:
        f.write(json.dumps(c, ensure_ascii=True) + "\n")
print(len(cases), "cases")
