"""Plotting helpers (need Debian's python3-matplotlib; the rest of the package does not).

`plot_com_tracks({"no control": r1, "lift right": r2}, "tracks.svg")` draws the CoM ground
tracks of TrialResults seen from above (x forward up the page, y left to the left, a circle
at the end, as in the paper's Figs. 9-13) next to the CoM height over time, and writes an SVG (or any format
matplotlib knows from the suffix).
"""

import math


def _pyplot():
    try:
        import matplotlib
    except ImportError as e:
        raise ImportError("plotting needs matplotlib (Debian: apt-get install "
                          "python3-matplotlib)") from e
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def heading_arrow(heading_deg, length_m):
    """(dx_W, dy_W) of a fall heading: 0 = forward (+x), +90 = the robot's right (-y)."""
    h = math.radians(heading_deg)
    return length_m * math.cos(h), -length_m * math.sin(h)


def plot_com_tracks(results, path, title=None):
    """Write the CoM tracks of `results` ({label: TrialResult with com_track}) to `path`.
    Returns the path."""
    if not isinstance(results, dict) or not results:
        raise TypeError("plot_com_tracks: results must be a non-empty {label: TrialResult}")
    plt = _pyplot()
    fig, (top, side) = plt.subplots(1, 2, figsize=(9, 4.5))
    for label, r in results.items():
        track = getattr(r, "com_track", None)
        if not track:
            raise ValueError(f"plot_com_tracks: {label!r} has no com_track (GET the trial "
                             f"with full=1 or use the POST /trials reply)")
        t = [row[0] for row in track]
        x = [row[1] for row in track]
        y = [row[2] for row in track]
        z = [row[3] for row in track]
        heading = getattr(r, "fall_heading_deg", None)
        text = f"{label} ({round(heading) or 0:d}°)" if heading is not None else label
        # Top view: x forward up the page, y (left) to the left; a circle at the end, as the
        # paper's Figs. 9-13 do.
        line, = top.plot([-v for v in y], x, label=text)
        top.plot([-y[-1]], [x[-1]], "o", color=line.get_color())
        side.plot(t, z, color=line.get_color(), label=label)
    top.set_xlabel("right of the robot  −y [m]")
    top.set_ylabel("forward  x [m]")
    top.set_aspect("equal", adjustable="datalim")
    top.grid(True, alpha=0.3)
    top.legend(fontsize=8)
    top.set_title("CoM ground track (top view)")
    side.set_xlabel("t [s]")
    side.set_ylabel("CoM height z [m]")
    side.grid(True, alpha=0.3)
    side.set_title("CoM height")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
