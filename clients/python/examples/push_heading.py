#!/usr/bin/env python3
"""Push the live robot and report where it fell.

Resets the live simulation, sets the fall controller's support action, pushes, follows the
events over the WebSocket until the push's live trial is done, then reads that trial back
and prints its fall heading (0 = forward, +90 = the robot's right, as in the paper).

    ./build/safefall serve &                # or ./scripts/serve
    python3 clients/python/examples/push_heading.py --heading 0 --action none
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from safefall_client import Client, Event  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--url", default="http://127.0.0.1:8080", help="server (default %(default)s)")
    ap.add_argument("--token", default=None, help="the server's --token, if any")
    ap.add_argument("--heading", type=float, default=0.0,
                    help="push toward this heading, deg (0 = from behind)")
    ap.add_argument("--force", type=float, default=40.0, help="push force, N")
    ap.add_argument("--duration", type=float, default=0.2, help="push duration, s")
    ap.add_argument("--action", default="none", help="support action (none, lift_right, ...)")
    ap.add_argument("--timeout", type=float, default=30.0, help="give up after this, s")
    args = ap.parse_args(argv)

    c = Client(args.url, token=args.token)
    c.reset(pose="stand")
    c.set_controller(support_action=args.action)
    c.resume()
    events = []
    with c.subscribe(rate_hz=5) as sub:
        push = c.push(heading_deg=args.heading, force_N=args.force, duration_s=args.duration)
        print(f"push {push.push_id} at t={push.applied_at_s:.3f} s: {args.force:g} N toward "
              f"{args.heading:g} deg for {args.duration:g} s, support action {args.action}")
        deadline = time.monotonic() + args.timeout
        trial_id = None
        while trial_id is None:
            left = deadline - time.monotonic()
            if left <= 0:
                raise SystemExit(f"no trial_done within {args.timeout:g} s")
            msg = sub.next(timeout=left)
            if isinstance(msg, Event):
                events.append(msg.event)
                print(f"  t={msg.t:7.3f} s  {msg.event}")
                if msg.event == "trial_done":
                    trial_id = msg.trial_id
    trial = c.get_trial(trial_id)
    if trial.fell:
        print(f"fell toward {trial.fall_heading_deg:.1f} deg (trial {trial.id}; predicted "
              f"{trial.predicted_heading_deg}, action used {trial.support_action_used})")
    else:
        print(f"did not fall (trial {trial.id})")
    return {"push_id": push.push_id, "trial": trial, "events": events}


if __name__ == "__main__":
    main()
