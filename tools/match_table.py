#!/usr/bin/env python3
"""Tables from nomo-match records (match.json), for docs/results/.

  match_table.py walk DIR [DIR ...]   walk-forward speed per robot type, one column per DIR
                                      (a folder of tools/walk_challenge.sh runs)
  match_table.py games FILE [FILE ...] one row per match record: score, fouls per team and kind
                                      (incidents), cycles/s
  match_table.py series FILE [FILE ...] a series of games of the left team: one row per record
                                      (score, passes, shots, contacts, the ball-role overlap) and the
                                      series: wins, draws, losses, mean goal difference with its 95 %
                                      interval (Student's t over the games)
"""
import json
import pathlib
import statistics
import sys


def load(path):
    try:
        return json.loads(pathlib.Path(path).read_text())
    except (OSError, ValueError) as e:
        sys.exit(f"match_table.py: {path}: {e}")


def walk(dirs):
    columns = []
    for d in dirs:
        by_type = {}
        for f in sorted(pathlib.Path(d).glob("type*_run*/match.json")):
            for r in load(f).get("robots", []):
                by_type.setdefault(r["type"], []).append(r["forward_m_s"])
        if not by_type:
            sys.exit(f"match_table.py: {d}: no type*_run*/match.json with robots")
        columns.append(by_type)
    print("| type | " + " | ".join(f"{pathlib.Path(d).name} (m/s, mean [min, max], n)" for d in dirs) + " |")
    print("|---|" + "---|" * len(dirs))
    for t in range(5):
        cells = []
        for c in columns:
            v = c.get(t, [])
            cells.append(f"{statistics.mean(v):.3f} [{min(v):.3f}, {max(v):.3f}], {len(v)}" if v else "-")
        print(f"| {t} | " + " | ".join(cells) + " |")


def games(files):
    print("| record | score | fouls left (incidents) | fouls right (incidents) | foul records | cycles/s | game s |")
    print("|---|---|---|---|---|---|---|")
    for f in files:
        r = load(f)
        fouls = []
        for side in ("left", "right"):
            counts = r.get("foul_counts", {}).get(side, {})
            fouls.append(", ".join(f"{k} {v}" for k, v in sorted(counts.items()) if v) or "none")
        records = sum(x.get("records", 1) for x in r.get("fouls", []))
        print(f"| {f} | {r['teams']['left']} {r['score']['left']}:{r['score']['right']} {r['teams']['right']} | "
              f"{fouls[0]} | {fouls[1]} | {records} | {r.get('cycles_per_s', 0):.0f} | {r['game_time_s']:.0f} |")


# Student's t, 97.5 % quantile, by degrees of freedom (1-30).
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
        2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def role_overlap(r, side, field_players_only):
    """The share of PlayOn cycles in which two or more of the side's agents held the ball role."""
    holders, play_on = {}, set()
    for a in r.get("agents", []):
        st = a.get("stats")
        if a.get("side") != side or not st or (field_players_only and a.get("unum") == 1):
            continue
        for first, last in st.get("play_on_cycles", []):
            play_on.update(range(first, last + 1))
        for first, last in st.get("ball_role_cycles", []):
            for c in range(first, last + 1):
                holders[c] = holders.get(c, 0) + 1
    if not play_on:
        return None
    return sum(1 for c in play_on if holders.get(c, 0) >= 2) / len(play_on)


def series(files):
    print("| game | score | passes | shots | touches | ball in play (m) | robot contacts | touching fouls | "
          "two on the ball (all / field players) |")
    print("|---|---|---|---|---|---|---|---|---|")
    gd, w, d, l = [], 0, 0, 0
    passes, shots = [], []
    for f in files:
        r = load(f)
        left, right = r["score"]["left"], r["score"]["right"]
        gd.append(left - right)
        w, d, l = w + (left > right), d + (left == right), l + (left < right)
        p, sh = r.get("passes", {}), r.get("shots", {})
        passes.append(p.get("left", 0))
        shots.append(sh.get("left", 0))
        fc = r.get("foul_counts", {})
        a, b = role_overlap(r, "left", False), role_overlap(r, "left", True)
        roles = f"{a * 100:.1f} % / {b * 100:.1f} %" if a is not None else "-"
        name = pathlib.Path(f).parent.name
        print(f"| {name} | {left}:{right} | {p.get('left', 0)} : {p.get('right', 0)} | {sh.get('left', '-')} : {sh.get('right', '-')} | "
              f"{r['ball']['touches']} | {r['ball']['travelled_in_play_m']:.0f} | {r.get('contacts', {}).get('robot_contacts', '-')} | "
              f"{fc.get('left', {}).get('touching', 0)} : {fc.get('right', {}).get('touching', 0)} | {roles} |")
    n = len(gd)
    mean = statistics.mean(gd)
    half = T975[min(n - 1, 30) - 1] * statistics.stdev(gd) / n ** 0.5 if n > 1 else float("nan")
    print()
    print(f"{n} games: {w} won, {d} drawn, {l} lost; goal difference mean {mean:+.2f}, 95 % interval "
          f"[{mean - half:+.2f}, {mean + half:+.2f}] (Student's t over the games); passes per game {statistics.mean(passes):.1f}, "
          f"shots per game {statistics.mean(shots):.1f}")


def main():
    modes = {"walk": walk, "games": games, "series": series}
    if len(sys.argv) < 3 or sys.argv[1] not in modes:
        sys.exit(__doc__)
    modes[sys.argv[1]](sys.argv[2:])


if __name__ == "__main__":
    main()
