"""`run_sweep`: a grid of headless trials over POST /trials, with a plain-text progress bar.

    rows = run_sweep(client,
                     grid={"push.heading_deg": [0, 90, 180],
                           "controller.support_action": ["none", "lift_right"]},
                     base={"push": {"force_N": 40, "duration_s": 0.2}, "max_time_s": 3})
    for row in rows:
        print(row.params, row.result.fall_heading_deg)

Grid keys are dotted paths into the trial request (any field the server accepts, including
ones this client does not know yet, e.g. "push.speed_mps"); the sweep is their cartesian
product, in order, each set onto a copy of `base`. A full trial queue (409 conflict) is waited
out and retried; any other error stops the sweep (or, with `stop_on_error=False`, is kept in
the row).
"""

import copy
import dataclasses
import itertools
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Optional

from .errors import ApiError
from .record import Record, check_value


@dataclasses.dataclass
class SweepRow:
    params: dict                   # the grid values of this trial, by dotted key
    request: dict                  # the trial request sent
    result: Optional[Any] = None   # TrialResult, or None if it failed
    error: Optional[Exception] = None


class ProgressBar:
    """`[#########...........]  9/20  45%  4.1 s, ~5.0 s left` on one line of a terminal
    (redrawn with \\r), or one line per update when the stream is not a terminal."""

    def __init__(self, total, stream=None, width=30, label="sweep"):
        self.total, self.width, self.label = total, width, label
        self.stream = stream if stream is not None else sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.done = 0
        self.start = time.monotonic()

    def line(self):
        frac = self.done / self.total if self.total else 1.0
        filled = int(round(frac * self.width))
        elapsed = time.monotonic() - self.start
        left = elapsed / self.done * (self.total - self.done) if self.done else 0.0
        return (f"{self.label} [{'#' * filled}{'.' * (self.width - filled)}] "
                f"{self.done:>{len(str(self.total))}}/{self.total} {frac * 100:3.0f}%  "
                f"{elapsed:.1f} s, ~{left:.1f} s left")

    def update(self, n=1):
        self.done += n
        end = "\n" if not self.tty or self.done >= self.total else ""
        self.stream.write(("\r" if self.tty else "") + self.line() + end)
        self.stream.flush()


def _set_path(request, dotted, value):
    node = request
    keys = dotted.split(".")
    for k in keys[:-1]:
        nxt = node.get(k)
        if nxt is None:
            nxt = node[k] = {}
        if not isinstance(nxt, dict):
            raise TypeError(f"run_sweep: grid key {dotted!r}: {k} is not an object in base")
        node = nxt
    node[keys[-1]] = value


def sweep_requests(grid, base=None):
    """[(params, request dict)] for the cartesian product of `grid` applied to `base`."""
    if not isinstance(grid, dict) or not grid:
        raise TypeError("run_sweep: grid must be a non-empty dict {dotted key: [values]}")
    for k, vals in grid.items():
        if not isinstance(k, str) or not k:
            raise TypeError(f"run_sweep: grid key {k!r} must be a dotted str")
        if not isinstance(vals, (list, tuple)) or not vals:
            raise TypeError(f"run_sweep: grid[{k!r}] must be a non-empty list of values")
    if isinstance(base, Record):
        base = base.to_dict()
    if base is not None and not isinstance(base, dict):
        raise TypeError(f"run_sweep: base must be a dict or TrialRequest, got "
                        f"{type(base).__name__}")
    keys = list(grid)
    out = []
    for combo in itertools.product(*(grid[k] for k in keys)):
        req = copy.deepcopy(base or {})
        params = dict(zip(keys, combo))
        for k, v in params.items():
            _set_path(req, k, v.to_dict() if isinstance(v, Record) else copy.deepcopy(v))
        out.append((params, req))
    return out


def run_sweep(client, grid, base=None, *, concurrency=1, progress=True, stream=None,
              stop_on_error=True, conflict_retry_s=0.2, conflict_timeout_s=120.0):
    """Run every trial of the grid (see the module doc) -> list of SweepRow, in grid order.

    concurrency: trials in flight at once (the server queues at most 8 and runs
    --trial-workers of them in parallel). progress: draw a ProgressBar on `stream`
    (default stderr)."""
    check_value("run_sweep: concurrency", int, concurrency)
    if concurrency < 1:
        raise ValueError("run_sweep: concurrency must be >= 1")
    check_value("run_sweep: progress", bool, progress)
    jobs = sweep_requests(grid, base)
    bar = ProgressBar(len(jobs), stream) if progress else None

    def one(job):
        params, req = job
        row = SweepRow(params=params, request=req)
        deadline = time.monotonic() + conflict_timeout_s
        while True:
            try:
                row.result = client.run_trial(copy.deepcopy(req))
                break
            except ApiError as e:
                if e.code == "conflict" and time.monotonic() < deadline:
                    time.sleep(conflict_retry_s)
                    continue
                if stop_on_error:
                    raise
                row.error = e
                break
        if bar is not None:
            bar.update()
        return row

    if concurrency == 1:
        return [one(j) for j in jobs]
    with ThreadPoolExecutor(max_workers=concurrency) as pool:
        return list(pool.map(one, jobs))
