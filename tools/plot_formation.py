#!/usr/bin/python3
"""Draws a formation (config/formations/*.toml) at chosen ball positions as a PNG: the field, the
Delaunay triangulation of the samples, and for each ball position the ball and the ten spots.

Usage: plot_formation.py FORMATION.toml --ball X,Y [--ball X,Y ...] --out PNG [--tactics BIN]
Ball positions are in the team frame (own goal at x = -15), metres. The spots come from
`nomo-tactics formation` (the same interpolation the agents use).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("formation")
    ap.add_argument("--ball", action="append", default=[], help="X,Y (team frame, m); repeatable")
    ap.add_argument("--out", required=True)
    ap.add_argument("--tactics", default=os.path.join(HERE, "..", "build", "release", "bin", "nomo-tactics"))
    args = ap.parse_args()
    if not args.ball:
        args.ball = ["0,0"]
    cmd = [args.tactics, "formation", args.formation] + sum((["--ball", b] for b in args.ball), [])
    try:
        run = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        print(f"plot_formation: {args.tactics}: {e.strerror}", file=sys.stderr)
        return 1
    if run.returncode != 0:
        sys.stderr.write(run.stderr)
        return run.returncode
    f = json.loads(run.stdout)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fd = f["field"]
    hl, hw = fd["length_m"] / 2, fd["width_m"] / 2
    n = len(f["at"])
    fig, axes = plt.subplots(1, n, figsize=(6.5 * n, 4.8), squeeze=False)
    for ax, at in zip(axes[0], f["at"]):
        ax.plot([-hl, hl, hl, -hl, -hl], [-hw, -hw, hw, hw, -hw], "k-", lw=1)
        ax.plot([0, 0], [-hw, hw], "k-", lw=0.6)
        pa_y = fd["penalty_width_m"] / 2
        for sx in (-1, 1):
            x0 = sx * hl
            x1 = sx * (hl - fd["penalty_length_m"])
            ax.plot([x0, x1, x1, x0], [-pa_y, -pa_y, pa_y, pa_y], "k-", lw=0.6)
            ax.plot([x0, x0], [-fd["goal_width_m"] / 2, fd["goal_width_m"] / 2], "k-", lw=3)
        pts = [s["ball"] for s in f["samples"]]
        for t in f["triangles"]:
            xs = [pts[i][0] for i in t] + [pts[t[0]][0]]
            ys = [pts[i][1] for i in t] + [pts[t[0]][1]]
            ax.plot(xs, ys, "-", color="0.85", lw=0.6, zorder=0)
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=6, color="0.6", zorder=1)
        bx, by = at["ball"]
        ax.scatter([bx], [by], s=60, color="orange", edgecolor="k", zorder=3)
        for name, (x, y) in zip(f["spots"], at["spots"]):
            ax.scatter([x], [y], s=40, color="tab:blue", zorder=2)
            ax.annotate(name, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
        ax.set_title(f"{f['name']}: ball at ({bx:g}, {by:g})")
        ax.set_aspect("equal")
        ax.set_xlim(-hl - 1, hl + 1)
        ax.set_ylim(-hw - 1, hw + 1)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"plot_formation: wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
