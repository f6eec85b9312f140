#!/bin/bash
# nomo-tactics match, tournament and tune from the command line: a game's score line and its log, a
# bad team refused naming the key (exit 2), a tournament's JSON and plot, and a small tuning run that
# writes a team file the loader reads, changed in the tuned key only.
# Usage: nomo_tactics_lab_cli_test.sh NOMO_TACTICS SOURCE_DIR
set -u
tactics=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$tactics" match --left nomo --right chase --seed 2 --log "$tmp/game.jsonl" > "$tmp/match.txt" || fail "a match"
grep -Eq '^nomo [0-9]+:[0-9]+ chase \(seed 2;' "$tmp/match.txt" || fail "the score line: $(cat "$tmp/match.txt")"
/usr/bin/python3 - "$tmp/game.jsonl" <<'PY' || fail "the log"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert lines[0]["format"] == "nomo-tactics-log" and lines[0]["seed"] == 2, lines[0]
frames = lines[1:]
assert len(frames) >= 6000, len(frames)           # 600 s at a frame every 0.1 s
assert frames[-1]["mode"] == "GameOver", frames[-1]["mode"]
assert all(len(f["robots"]) == 22 for f in frames)
assert frames[0]["mode"] == "KickOff_Left"
PY

sed 's/^lurk_ahead_m = 2.0 /lurk_ahead_m = -1.0 /' "$src/config/team.toml" > "$tmp/bad.toml"
"$tactics" match --left "$tmp/bad.toml" > /dev/null 2> "$tmp/err"
[ $? -eq 2 ] || fail "a bad team file did not exit 2"
grep -q "team_play.lurk_ahead_m" "$tmp/err" || fail "the error does not name the key: $(cat "$tmp/err")"
"$tactics" tournament --left nowhere --games 2 > /dev/null 2> "$tmp/err"
[ $? -eq 2 ] || fail "a missing team did not exit 2"
grep -q "team nowhere" "$tmp/err" || fail "the error does not name the team: $(cat "$tmp/err")"

"$tactics" tournament --left simple --right chase --games 4 --workers 2 --quiet --json "$tmp/t.json" --plot "$tmp/t.png" > "$tmp/t.txt" \
  || fail "a tournament"
grep -q "simple against chase, 4 games" "$tmp/t.txt" || fail "the summary: $(cat "$tmp/t.txt")"
grep -q "percentile bootstrap" "$tmp/t.txt" || fail "the interval's method"
/usr/bin/python3 - "$tmp/t.json" <<'PY' || fail "the tournament JSON"
import json, sys
t = json.load(open(sys.argv[1]))
s = t["summary"]
assert s["games"] == 4 and len(t["games"]) == 4
assert s["wins"] + s["draws"] + s["losses"] == 4
gd = [g["score"][0] - g["score"][1] for g in t["games"]]
assert abs(s["mean_goal_difference"] - sum(gd) / 4) < 1e-9
assert s["interval_95"]["low"] <= s["mean_goal_difference"] <= s["interval_95"]["high"]
assert [g["seed"] for g in t["games"]] == [1, 2, 3, 4]
PY
[ -s "$tmp/t.png" ] || fail "no plot"

cp "$src/config/team.toml" "$tmp/start.toml"
"$tactics" tune --team "$tmp/start.toml" --against chase --params team_play.lurk_ahead_m=0:4 --generations 1 --population 2 \
  --games 1 --final-games 2 --workers 2 --quiet --out "$tmp/tuned.toml" --json "$tmp/tune.json" > "$tmp/tune.txt" 2> "$tmp/tune.err" \
  || fail "a tuning run: $(cat "$tmp/tune.err")"
grep -q "team_play.lurk_ahead_m: 2 -> " "$tmp/tune.txt" || fail "the tuned value: $(cat "$tmp/tune.txt")"
grep -q "generation 1: best" "$tmp/tune.err" || fail "no generation report"
"$tactics" match --left "$tmp/tuned.toml" --right chase > /dev/null || fail "the tuned team does not load"
diff "$tmp/start.toml" "$tmp/tuned.toml" | grep '^[<>]' | grep -v 'lurk_ahead_m = ' && fail "the tuned file changed more than the key"
diff "$tmp/start.toml" "$tmp/tuned.toml" | grep -q '^> lurk_ahead_m = .*# in play one more waits' || fail "the key's comment was not kept"
"$tactics" tune --team "$tmp/start.toml" --against chase --params team_play.nothing=0:1 --out "$tmp/x.toml" > /dev/null 2> "$tmp/err"
[ $? -eq 2 ] || fail "an unknown key did not exit 2"
grep -q "team_play.nothing" "$tmp/err" || fail "the error does not name the key: $(cat "$tmp/err")"
echo "ok"
