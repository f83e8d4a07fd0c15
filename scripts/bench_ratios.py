#!/usr/bin/env python3
"""Prints the performance ratios of issue 7 from a Google Benchmark JSON file of bench/sim_bench.

usage: scripts/bench_ratios.py artifacts/bench/sim_bench.json
"""
import json
import sys


def main(path):
    with open(path) as f:
        runs = {b["name"]: b for b in json.load(f)["benchmarks"]}
    raw = runs["BM_RawPhysics/min_time:2.000"]["steps_per_s"]
    print(f"raw physics: {raw:,.0f} steps/s = {raw / 1000:.1f}x real time (1 ms step)")
    targets = {"none": 0.9}
    for name, run in runs.items():
        if not name.startswith("BM_Trial/"):
            continue
        mode = name.split("/")[1]
        ratio = run["steps_per_s"] / raw
        target = targets.get(mode, 0.75)
        verdict = "ok" if ratio >= target else "BELOW TARGET"
        print(f"trial {mode:16s} {run['steps_per_s']:>12,.0f} steps/s  ratio {ratio:5.2f}"
              f"  (target >= {target})  {verdict}")
    tick = runs["BM_ControllerTick"]["real_time"]
    step = runs["BM_PhysicsStep"]["real_time"]
    print(f"controller tick {tick:.2f} us / physics step {step:.2f} us = {100 * tick / step:.1f} %"
          f" (target <= 5 %)")
    enc = runs["BM_EncodeSnapshot"]
    print(f"snapshot encode {enc['real_time']:.1f} us, {enc['bytes_per_frame']:.0f} bytes/frame")


if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    main(sys.argv[1])
