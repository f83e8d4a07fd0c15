#!/usr/bin/env python3
"""Reproduce one row of the paper's experiments as a script: foot lifting under a push from
behind (Yun & Goswami, Sec. IV, Figs. 7-9). The paper: without control the NAO falls forward
(Fig. 7); lifting the right foot makes it fall "almost to the right" (around 90 degrees,
Fig. 8 a-b); lifting the left foot mirrors that (Fig. 9).

The push is the paper's kind, a steady push from behind until the controller triggers
(`release_on_trigger`): the linear-actuator push (kind "actuator", speed_mps/stroke_m) when
the server has it (`--push auto`, the default, asks its openapi.json), else a steady force.
A force push leaves the robot forward momentum that the support change cannot fully undo, so
it turns the fall less than the paper's actuator did. Each case runs over several seeds with
run_sweep; the table gives the mean and spread of the fall heading next to the paper's.

    python3 clients/python/examples/paper_row.py --seeds 3
"""

import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from safefall_client import Client, run_sweep  # noqa: E402

# What the paper reports for each case (Sec. IV, Figs. 7-9): heading in deg, 0 = forward.
PAPER = {"none": ("forward", 0.0), "lift_right": ("almost to the right", 90.0),
         "lift_left": ("almost to the left", -90.0)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--url", default="http://127.0.0.1:8080", help="server (default %(default)s)")
    ap.add_argument("--token", default=None)
    ap.add_argument("--seeds", type=int, default=3, help="trials per case (seeds 1..N)")
    ap.add_argument("--profile", default="ideal", choices=["ideal", "nao_hardware"])
    ap.add_argument("--push", default="auto", choices=["auto", "force", "actuator"],
                    help="push kind (auto: actuator if the server has it, else force)")
    ap.add_argument("--force", type=float, default=10.0, help="force push, N")
    ap.add_argument("--speed", type=float, default=0.1, help="actuator speed, m/s")
    ap.add_argument("--stroke", type=float, default=0.2, help="actuator stroke, m")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)

    c = Client(args.url, token=args.token)
    kind = args.push
    if kind == "auto":
        props = c.openapi()["components"]["schemas"]["Push"]["properties"]
        kind = "actuator" if "actuator" in props.get("kind", {}).get("enum", []) else "force"
    if kind == "actuator":
        push = {"kind": "actuator", "heading_deg": 0, "speed_mps": args.speed,
                "stroke_m": args.stroke, "duration_s": 3.0, "release_on_trigger": True}
    else:
        push = {"heading_deg": 0, "force_N": args.force, "duration_s": 2.0,
                "release_on_trigger": True}
    rows = run_sweep(c, grid={"controller.support_action": list(PAPER),
                              "seed": list(range(1, args.seeds + 1))},
                     base={"push": push, "profile": args.profile, "max_time_s": 4},
                     progress=not args.quiet)
    table = {}
    for action in PAPER:
        headings = [r.result.fall_heading_deg for r in rows
                    if r.params["controller.support_action"] == action and r.result.fell]
        table[action] = headings
    print(f"\npush from behind ({'actuator' if kind == 'actuator' else f'{args.force:g} N force'}, "
          f"released at the trigger), profile {args.profile}, {args.seeds} seed(s)")
    print(f"{'support action':<15} {'paper':<22} {'ours: mean':>10} {'min':>7} {'max':>7}  fell")
    for action, (words, deg) in PAPER.items():
        h = table[action]
        if h:
            print(f"{action:<15} {words + f' ({deg:+.0f})':<22} {statistics.fmean(h):>+10.1f} "
                  f"{min(h):>+7.1f} {max(h):>+7.1f}  {len(h)}/{args.seeds}")
        else:
            print(f"{action:<15} {words + f' ({deg:+.0f})':<22} {'-':>10} {'-':>7} {'-':>7}  "
                  f"0/{args.seeds}")
    return {"headings": table, "rows": rows, "push": push}


if __name__ == "__main__":
    main()
