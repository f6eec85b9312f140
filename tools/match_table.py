#!/usr/bin/env python3
"""Tables from nomo-match records (match.json), for docs/results/.

  match_table.py walk DIR [DIR ...]   walk-forward speed per robot type, one column per DIR
                                      (a folder of tools/walk_challenge.sh runs)
  match_table.py games FILE [FILE ...] one row per match record: score, fouls per team and kind
                                      (incidents), cycles/s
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


def main():
    if len(sys.argv) < 3 or sys.argv[1] not in ("walk", "games"):
        sys.exit(__doc__)
    (walk if sys.argv[1] == "walk" else games)(sys.argv[2:])


if __name__ == "__main__":
    main()
