#!/usr/bin/env python3
"""CoM-track plots (top view, like the paper's Figs. 9-13) from trial-result JSON, as SVG.

Usage: plot_tracks.py OUT.svg TITLE TRIAL.json [TRIAL.json ...]

Each trial JSON is a trial result (docs/api.md; `safefall trial --json ...` prints one, the scenario
tests write them to $SAFEFALL_TRIAL_DUMP_DIR). Drawn in the robot's frame as the paper does:
forward (+x) up, the robot's right (-y) to the right. One curve per trial (CoM x, y), a circle at
its end, the support polygon at the trigger, objects as circles. Pure standard library.
"""
import json
import math
import sys

COLORS = ["#1f77b4", "#2ca02c", "#d62728", "#17becf", "#9467bd", "#ff7f0e", "#8c564b"]
DASHES = ["", "6,3", "2,3", "8,3,2,3", "4,2", "1,2", "10,4"]


def com_points(trial):
    if "track" in trial and trial["track"] and "com" in trial["track"][0]:
        return [(s["com"][0], s["com"][1]) for s in trial["track"]]
    return [(s[1], s[2]) for s in trial.get("com_track", [])]  # API: [t, x, y, z]


def trigger_polygon(trial):
    t = trial.get("trigger_time_s")
    track = trial.get("track") or []
    best = None
    for s in track:
        if t is not None and s.get("t", 0) >= t and s.get("support_polygon"):
            return s["support_polygon"]
        if s.get("support_polygon") and best is None:
            best = s["support_polygon"]
    return best


def main(argv):
    if len(argv) < 4:
        print(__doc__)
        return 2
    out, title, files = argv[1], argv[2], argv[3:]
    trials = []
    for f in files:
        with open(f) as fh:
            trials.append(json.load(fh))
    # Plot coordinates: u = -y (right), v = x (forward).
    pts = [(-y, x) for t in trials for (x, y) in com_points(t)]
    for t in trials:
        for o in t.get("request", {}).get("objects", []):
            pts.append((-o["y_m"], o["x_m"]))
    pts.append((0.0, 0.0))
    umin, umax = min(p[0] for p in pts) - 0.08, max(p[0] for p in pts) + 0.08
    vmin, vmax = min(p[1] for p in pts) - 0.08, max(p[1] for p in pts) + 0.08
    span = max(umax - umin, vmax - vmin)
    uc, vc = (umin + umax) / 2, (vmin + vmax) / 2
    umin, umax, vmin, vmax = uc - span / 2, uc + span / 2, vc - span / 2, vc + span / 2
    W, H, M = 520, 520, 40
    legend_h = 18 * len(trials) + 10

    def sx(u):
        return M + (u - umin) / span * (W - 2 * M)

    def sy(v):
        return M + (vmax - v) / span * (H - 2 * M)

    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H + legend_h}" '
           f'viewBox="0 0 {W} {H + legend_h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H + legend_h}" fill="white"/>',
           f'<text x="{W / 2}" y="20" text-anchor="middle" font-size="14">{title}</text>']
    # Grid every 0.1 m.
    g = math.floor(umin * 10) / 10
    while g <= umax:
        svg.append(f'<line x1="{sx(g):.1f}" y1="{M}" x2="{sx(g):.1f}" y2="{H - M}" stroke="#eee"/>')
        g += 0.1
    g = math.floor(vmin * 10) / 10
    while g <= vmax:
        svg.append(f'<line x1="{M}" y1="{sy(g):.1f}" x2="{W - M}" y2="{sy(g):.1f}" stroke="#eee"/>')
        g += 0.1
    svg.append(f'<text x="{W - M}" y="{H - M + 16}" text-anchor="end" fill="#666">grid 0.1 m; '
               f'up = forward (+x), right = robot right (-y)</text>')
    # Forward arrow at the start.
    svg.append(f'<line x1="{sx(0):.1f}" y1="{sy(0):.1f}" x2="{sx(0):.1f}" y2="{sy(0.08):.1f}" '
               f'stroke="black" stroke-width="2" marker-end="url(#a)"/>')
    svg.insert(1, '<defs><marker id="a" markerWidth="8" markerHeight="8" refX="4" refY="4" '
                  'orient="auto"><path d="M0,0 L8,4 L0,8 z"/></marker></defs>')
    poly = trigger_polygon(trials[0]) if trials else None
    if poly:
        d = " ".join(f"{sx(-p[1]):.1f},{sy(p[0]):.1f}" for p in poly)
        svg.append(f'<polygon points="{d}" fill="#ddd" stroke="#999"/>')
    drawn = set()
    for t in trials:
        for o in t.get("request", {}).get("objects", []):
            key = (o["x_m"], o["y_m"])
            if key in drawn:
                continue
            drawn.add(key)
            r = o.get("radius_m", 0.05) / span * (W - 2 * M)
            svg.append(f'<circle cx="{sx(-o["y_m"]):.1f}" cy="{sy(o["x_m"]):.1f}" r="{r:.1f}" '
                       f'fill="#9c9" stroke="#393"/>')
    for i, t in enumerate(trials):
        c, dash = COLORS[i % len(COLORS)], DASHES[i % len(DASHES)]
        p = com_points(t)
        if not p:
            continue
        d = " ".join(f"{sx(-y):.1f},{sy(x):.1f}" for (x, y) in p)
        svg.append(f'<polyline points="{d}" fill="none" stroke="{c}" stroke-width="2" '
                   f'stroke-dasharray="{dash}"/>')
        x, y = p[-1]
        svg.append(f'<circle cx="{sx(-y):.1f}" cy="{sy(x):.1f}" r="5" fill="{c}"/>')
        label = t.get("label", "trial")
        fh, ph = t.get("fall_heading_deg"), t.get("predicted_heading_deg")
        txt = f"{label}: measured {fh:.0f}°" if fh is not None else f"{label}: no fall"
        if ph is not None:
            txt += f", predicted {ph:.0f}°"
        if t.get("objects_hit"):
            txt += ", hit " + ",".join(t["objects_hit"])
        ly = H + 18 * i + 4
        svg.append(f'<line x1="{M}" y1="{ly}" x2="{M + 30}" y2="{ly}" stroke="{c}" '
                   f'stroke-width="2" stroke-dasharray="{dash}"/>')
        svg.append(f'<text x="{M + 36}" y="{ly + 4}">{txt}</text>')
    svg.append("</svg>")
    with open(out, "w") as fh:
        fh.write("\n".join(svg) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
