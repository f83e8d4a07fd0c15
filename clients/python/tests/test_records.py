"""Offline behaviour of the typed records and argument checks (no server needed)."""

import math

import pytest

from safefall_client import (UNSET, Client, ControllerConfig, Push, Snapshot, TrialRequest,
                             TrialResult)


def test_decoding_keeps_unknown_fields_in_extra():
    snap = Snapshot.from_dict({"time_s": 1, "lean_deg": 2.5, "capabilities": {"push": True},
                               "controller": {"phase": "falling", "brand_new": 1},
                               "push": None, "bodies": [{"name": "torso", "pos": [0, 0, 0.3],
                                                         "quat": [1, 0, 0, 0], "vel": 1}]})
    assert snap.time_s == 1.0 and isinstance(snap.time_s, float)
    assert snap.extra == {"capabilities": {"push": True}}
    assert snap.controller.phase == "falling" and snap.controller.extra == {"brand_new": 1}
    assert snap.bodies[0].name == "torso" and snap.bodies[0].extra == {"vel": 1}
    assert snap.push is None and snap.cop is None  # absent fields are None


def test_nested_trial_result_is_typed():
    r = TrialResult.from_dict({"id": 3, "fell": True, "fall_heading_deg": 91.0,
                               "events": [{"t": 0.2, "event": "push_started"}],
                               "request": {"push": {"heading_deg": 0, "force_N": 40,
                                                    "duration_s": 0.2}, "seed": 1}})
    assert r.events[0].event == "push_started"
    assert isinstance(r.request, TrialRequest) and isinstance(r.request.push, Push)
    assert r.request.to_dict() == {"push": {"heading_deg": 0.0, "force_N": 40.0,
                                            "duration_s": 0.2}, "seed": 1}


def test_encoding_omits_unset_but_sends_explicit_null():
    assert ControllerConfig(support_action="none").to_dict() == {"support_action": "none"}
    assert ControllerConfig(target_heading_deg=None).to_dict() == {"target_heading_deg": None}
    assert Push(heading_deg=0, kind="actuator", speed_mps=0.1, extra={"new_m": 1}).to_dict() \
        == {"heading_deg": 0, "kind": "actuator", "speed_mps": 0.1, "new_m": 1}
    assert repr(UNSET) == "UNSET"


@pytest.mark.parametrize("call, message", [
    (lambda c: c.push(heading_deg="0", force_N=1, duration_s=1), "push.heading_deg must be a number"),
    (lambda c: c.push(heading_deg=True, force_N=1, duration_s=1), "push.heading_deg must be a number"),
    (lambda c: c.push(heading_deg=0, force_N=math.nan, duration_s=1), "push.force_N must be finite"),
    (lambda c: c.sim("step", steps=1.5), "sim.steps must be an int"),
    (lambda c: c.reset(pose=1), "reset.pose must be a str"),
    (lambda c: c.set_controller(enabled="yes"), "set_controller.enabled must be a bool"),
    (lambda c: c.set_objects({"name": "a"}), "objects must be a list"),
    (lambda c: c.set_objects([3]), "objects[0] must be an Object or dict"),
    (lambda c: c.trial(), "push is required"),
    (lambda c: c.trial(push={"heading_deg": "north"}), "trial.push.heading_deg must be a number"),
    (lambda c: c.trial(push=Push(heading_deg=0), objects=[{"name": "v", "x_m": "1"}]),
     "trial.objects[0].x_m must be a number"),
    (lambda c: c.run_trial(42), "must be a TrialRequest or dict"),
    (lambda c: c.get_trial("7"), "get_trial: id must be an int"),
    (lambda c: c.trials(limit=2.0), "trials: limit must be an int"),
    (lambda c: c.subscribe(rate_hz="fast"), "rate_hz must be a number"),
])
def test_wrong_argument_types_raise_before_sending(call, message):
    # Port 9 (discard) on loopback: nothing listens, so a request that went out would fail
    # with a connection error instead of the TypeError/ValueError expected here.
    c = Client("http://127.0.0.1:9")
    with pytest.raises((TypeError, ValueError)) as e:
        call(c)
    assert message in str(e.value)


@pytest.mark.parametrize("url, exc", [
    (8080, TypeError), ("127.0.0.1:8080", ValueError), ("ftp://x:1", ValueError),
    ("http://:80", ValueError), ("http://127.0.0.1:99999", ValueError),
])
def test_bad_urls(url, exc):
    with pytest.raises(exc):
        Client(url)


def test_bad_token_and_timeout():
    with pytest.raises(TypeError, match="token must be a str"):
        Client("http://127.0.0.1:8080", token=123)
    with pytest.raises(TypeError, match="timeout"):
        Client("http://127.0.0.1:8080", timeout=0)


def test_url_forms():
    assert Client("http://127.0.0.1:8080/api/v1/").url == "http://127.0.0.1:8080"
    assert Client("http://[::1]:81").url == "http://[::1]:81"
