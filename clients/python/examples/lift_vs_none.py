#!/usr/bin/env python3
"""Lifting a foot vs no control, side by side: two headless trials with the same push from
behind, their CoM tracks plotted to one SVG (top view and CoM height).

    python3 clients/python/examples/lift_vs_none.py --out tracks.svg
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from safefall_client import Client, Push  # noqa: E402
from safefall_client.plot import plot_com_tracks  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--url", default="http://127.0.0.1:8080", help="server (default %(default)s)")
    ap.add_argument("--token", default=None)
    ap.add_argument("--out", default="lift_vs_none.svg", help="SVG to write")
    ap.add_argument("--lift", default="lift_right", choices=["lift_left", "lift_right"])
    ap.add_argument("--force", type=float, default=10.0, help="push force, N")
    args = ap.parse_args(argv)

    c = Client(args.url, token=args.token)
    # A steady push from behind until the fall controller triggers, as in the paper's
    # experiments (a short hard push leaves forward momentum no support change can undo).
    push = Push(heading_deg=0, force_N=args.force, duration_s=2.0, release_on_trigger=True)
    results = {}
    for action in ("none", args.lift):
        r = c.trial(push=push, controller={"support_action": action}, seed=1, max_time_s=4)
        label = "no control" if action == "none" else action.replace("_", " ")
        results[label] = r
        print(f"{label:>12}: fell={r.fell} heading={r.fall_heading_deg} deg "
              f"(trial {r.id}, {len(r.com_track)} CoM samples)")
    plot_com_tracks(results, args.out,
                    title=f"steady push from behind, {args.force:g} N until the trigger")
    print(f"wrote {args.out}")
    return {"results": results, "svg": args.out}


if __name__ == "__main__":
    main()
