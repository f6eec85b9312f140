#!/usr/bin/python3
"""Plots a nomo-tactics tournament: the distribution of the left team's goal difference per game and
the running mean with its 95 % interval (Student's t) as the games come in.

Usage: plot_tournament.py TOURNAMENT_JSON OUT_PNG   (the JSON that `nomo-tactics tournament --json` writes)
"""
import json
import math
import sys


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    path, out = sys.argv[1], sys.argv[2]
    try:
        with open(path) as fh:
            data = json.load(fh)
        games = data["games"]
        diffs = [g["score"][0] - g["score"][1] for g in games]
    except (OSError, ValueError, KeyError, TypeError, IndexError) as e:
        print(f"plot_tournament: {path}: not a tournament record ({e})", file=sys.stderr)
        return 1
    if not diffs:
        print(f"plot_tournament: {path}: no games", file=sys.stderr)
        return 1
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    lo, hi = min(diffs), max(diffs)
    a.hist(diffs, bins=range(lo, hi + 2), align="left", rwidth=0.8, color="tab:blue")
    a.set_xlabel(f"goal difference, {data.get('left', 'left')} - {data.get('right', 'right')}")
    a.set_ylabel("games")
    s = data.get("summary", {})
    iv = s.get("interval_95", {})
    a.set_title(f"{len(diffs)} games: mean {s.get('mean_goal_difference', 0):+.2f} "
                f"[{iv.get('low', 0):+.2f}, {iv.get('high', 0):+.2f}]")
    means, lows, highs = [], [], []
    total = 0.0
    sq = 0.0
    for n, d in enumerate(diffs, 1):
        total += d
        sq += d * d
        m = total / n
        var = (sq - n * m * m) / (n - 1) if n > 1 else 0.0
        half = 1.96 * math.sqrt(max(var, 0.0) / n) if n > 1 else 0.0
        means.append(m)
        lows.append(m - half)
        highs.append(m + half)
    xs = range(1, len(diffs) + 1)
    b.plot(xs, means, color="tab:blue", label="mean goal difference")
    b.fill_between(xs, lows, highs, color="tab:blue", alpha=0.2, label="95 % (normal)")
    b.axhline(0.0, color="k", lw=0.8)
    b.set_xlabel("games")
    b.legend()
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=100)
    except OSError as e:
        print(f"plot_tournament: {out}: {e.strerror}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
