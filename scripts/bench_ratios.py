#!/usr/bin/env python3
"""Prints the performance ratios of issue 7 from a Google Benchmark JSON file of bench/sim_bench.

usage: scripts/bench_ratios.py artifacts/bench/sim_bench.json

With --benchmark_repetitions=N (scripts/bench uses 5) every figure is the best of the N
repetitions (highest rate, lowest time): on a shared machine the noise only ever slows a run
down, so the best repetition is the closest to the code's own cost. Ratios divide figures of the
same run.

Trial ratios, two denominators:
  replay  BM_TrialVsReplay/<mode>: mj_step alone re-running the very inputs (controls, push) of
          that trial, bit for bit the same trajectory and contacts, timed in alternating pairs
          with the trial; its `ratio` (median over pairs, then over repetitions) is the target;
  raw     BM_RawPhysics: a fixed 1.2 s fall with MuJoCo alone (mostly lying on the floor, so it
          is not the same work per step as a trial; shown for reference).
"""
import json
import statistics
import sys

TARGETS = {"none": 0.9}  # every other mode: 0.75


def best_runs(path):
    with open(path) as f:
        benchmarks = json.load(f)["benchmarks"]
    best = {}
    ratios = {}
    for b in benchmarks:
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        if "ratio" in b:
            ratios.setdefault(name, []).append(b["ratio"])
        prev = best.get(name)
        if prev is None:
            best[name] = dict(b)
            continue
        prev["real_time"] = min(prev["real_time"], b["real_time"])
        prev["cpu_time"] = min(prev["cpu_time"], b["cpu_time"])
        for key in ("steps_per_s", "trial_steps_per_s", "replay_steps_per_s"):
            if key in b:
                prev[key] = max(prev[key], b[key])
        if "replay_exact" in b:
            prev["replay_exact"] = min(prev["replay_exact"], b["replay_exact"])
    for name, values in ratios.items():
        best[name]["ratio"] = statistics.median(values)
    return best


def main(path):
    runs = best_runs(path)
    raw = runs["BM_RawPhysics"]["steps_per_s"]
    print(f"raw physics: {raw:,.0f} steps/s = {raw / 1000:.1f}x real time (1 ms step)")
    print(f"{'trial':16s} {'steps/s':>10s} {'replay':>10s} {'ratio':>6s} {'target':>7s}"
          f" {'vs raw':>7s}")
    print("  (steps/s: best repetition of the trial and of its replay; ratio: median of the")
    print("   alternating trial/replay pairs; vs raw: BM_Trial / BM_RawPhysics, best of each)")
    failed = False
    for name, run in runs.items():
        if not name.startswith("BM_Trial/"):
            continue
        mode = name.split("/")[1]
        pair = runs.get("BM_TrialVsReplay/" + mode)
        target = TARGETS.get(mode, 0.75)
        if pair is None:
            print(f"{mode:16s} {run['steps_per_s']:>10,.0f} (no BM_TrialVsReplay/{mode})")
            continue
        ratio = pair["ratio"]
        verdict = "ok" if ratio >= target else "BELOW TARGET"
        if pair.get("replay_exact", 1) != 1:
            verdict += " (replay not exact!)"
        failed |= ratio < target
        print(f"{mode:16s} {pair['trial_steps_per_s']:>10,.0f} {pair['replay_steps_per_s']:>10,.0f}"
              f" {ratio:6.2f} {'>= ' + str(target):>7s} {run['steps_per_s'] / raw:7.2f}  {verdict}")
    tick = runs["BM_ControllerTick"]["cpu_time"]
    step = runs["BM_PhysicsStep"]["cpu_time"]
    share = 100 * tick / step
    print(f"controller tick {tick:.2f} us / physics step {step:.2f} us = {share:.1f} %"
          f" (target <= 5 %)  {'ok' if share <= 5 else 'ABOVE TARGET'}")
    imu = runs.get("BM_ControllerTickImu")
    if imu:
        print(f"controller tick without ground truth (IMU + anchor foot) {imu['cpu_time']:.2f} us"
              f" = {100 * imu['cpu_time'] / step:.1f} % of a physics step")
    enc = runs["BM_EncodeSnapshot"]
    print(f"snapshot encode {enc['cpu_time']:.1f} us, {enc['bytes_per_frame']:.0f} bytes/frame")
    return 1 if failed or share > 5 else 0


if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    sys.exit(main(sys.argv[1]))
