"""A headless API test of your own controller settings, written with pytest.

Copy this file next to your experiment and change MY_SETTINGS. It starts a private
`safefall serve` on a free loopback port (or uses the server at $SAFEFALL_URL), runs headless
trials over POST /api/v1/trials, and asserts on where the robot fell. Run it with Debian's
pytest:

    python3 -m pytest -q clients/python/examples/test_my_controller.py
    SAFEFALL_URL=http://127.0.0.1:8080 python3 -m pytest -q .../test_my_controller.py

Headings: 0 = the robot's forward, +90 = its right, -90 = its left.
"""

import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from safefall_client import ApiError, Client  # noqa: E402
from safefall_client.testing import LocalServer  # noqa: E402

# The settings under test: merged onto the server's controller defaults in every trial.
MY_SETTINGS = {"trigger_lean_deg": 10.0}
# A steady push from behind, released when the controller triggers (as in the paper).
PUSH_FROM_BEHIND = {"heading_deg": 0, "force_N": 10, "duration_s": 2.0,
                    "release_on_trigger": True}


@pytest.fixture(scope="module")
def client():
    url = os.environ.get("SAFEFALL_URL")
    if url:
        yield Client(url, token=os.environ.get("SAFEFALL_TOKEN"))
        return
    with LocalServer(paused=True) as srv:  # paused: trials run headless, not on the live robot
        yield srv.client


def run(client, **controller):
    return client.trial(push=PUSH_FROM_BEHIND, controller={**MY_SETTINGS, **controller},
                        seed=1, max_time_s=4)


def test_no_control_falls_forward(client):
    r = run(client, support_action="none")
    assert r.fell and abs(r.fall_heading_deg) < 30


@pytest.mark.parametrize("action, side", [("lift_right", +1), ("lift_left", -1)])
def test_lifting_a_foot_turns_the_fall_to_that_side(client, action, side):
    none = run(client, support_action="none")
    lifted = run(client, support_action=action)
    assert lifted.fell and lifted.support_action_used == action
    # Turned toward the lifted side, and clearly away from the uncontrolled heading.
    assert side * lifted.fall_heading_deg > side * none.fall_heading_deg + 10


def test_a_later_trigger_acts_later(client):
    early = run(client, support_action="lift_right", trigger_lean_deg=8)
    late = run(client, support_action="lift_right", trigger_lean_deg=20)
    assert early.trigger_time_s < late.trigger_time_s


def test_bad_settings_are_refused_with_the_field(client):
    with pytest.raises(ApiError) as e:
        run(client, trigger_lean_deg=90)
    assert e.value.code == "bad_request" and e.value.field == "controller.trigger_lean_deg"
