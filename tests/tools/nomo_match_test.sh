#!/usr/bin/env bash
# nomo-match end to end on nomo-sim: a 3-vs-3 game of 60 s (every agent connects and stays, no crash,
# the ball is kicked, the play modes advance, the record is written and parses, the monitor log is
# there), Ctrl-C cleans up every process, bad arguments are refused; start.sh/kill.sh.
set -euo pipefail
bin_dir="$1"; src="$2"; out="$(mktemp -d)"
trap 'rm -rf "$out"; pkill -f "$out" 2>/dev/null || true' EXIT
match="$bin_dir/nomo-match"

"$match" --help | grep "nomo-match" > /dev/null  # not -q (SIGPIPE under pipefail)
if "$match" --players 12 --out "$out/x" 2>/dev/null; then echo "12 players accepted" >&2; exit 1; fi
if "$match" --left nobody --out "$out/x" 2>/dev/null; then echo "unknown team accepted" >&2; exit 1; fi

"$match" --players 3 --duration 60 --out "$out/m3" > "$out/m3.txt"
grep -q "final score" "$out/m3.txt"
/usr/bin/python3 - "$out/m3/match.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["complete"], "the game did not reach GameOver"
assert r["problems"] == 0, r["agents"]
assert len(r["agents"]) == 6, r["agents"]
for a in r["agents"]:
    assert "problem" not in a, a
    assert a["stats"]["cycles"] > 2500, a          # stayed connected for the whole game
    assert a["stats"]["exit"] == "ok", a
modes = [m["mode"] for m in r["play_modes"]]
for m in ("BeforeKickOff", "KickOff_Left", "KickOff_Right", "PlayOn", "GameOver"):
    assert m in modes, (m, modes)
assert r["ball"]["touches"] > 0 and r["ball"]["travelled_in_play_m"] > 1.0, r["ball"]
assert sum(a["stats"]["kicks"] for a in r["agents"]) >= 1, "nobody kicked"
assert r["game_time_s"] >= 60.0 - 0.05
# The ball-role count: every chase player plays the ball (two or more nearly always); the team
# strategy gives it to one.
roles = r["ball_role"]
assert roles["left"]["play_on_cycles"] > 1000 and roles["right"]["play_on_cycles"] > 1000, roles
assert roles["right"]["two_or_more_fraction"] > 0.5, roles
assert roles["left"]["two_or_more_fraction"] < 0.2, roles
print("3v3: score %d:%d, %d touches, ball %.1f m, %.0f cycles/s, %.0f s wall"
      % (r["score"]["left"], r["score"]["right"], r["ball"]["touches"], r["ball"]["travelled_in_play_m"], r["cycles_per_s"], r["wall_time_s"]))
PY
test "$(wc -l < "$out/m3/monitor.log")" -gt 1000
# The record's fouls are the monitor log's records grouped into incidents: a removal (incapable,
# charging) is one record per cycle for 26 cycles, the others one record each.
/usr/bin/python3 - "$out/m3/match.json" "$out/m3/monitor.log" <<'PY'
import json, re, sys
r = json.load(open(sys.argv[1]))
names = ["crowding", "touching", "illegal_defence", "illegal_attack", "incapable", "kick_off", "charging", "self_collision"]
counts = {"left": {n: 0 for n in names}, "right": {n: 0 for n in names}}
open_removals = {}  # (type, team, unum) -> time of its last record
records = 0
t = 0.0
for line in open(sys.argv[2]):
    m = re.search(r"\(time ([-0-9.e+]+)\)", line[:200])
    if m:
        t = float(m.group(1))
    for idx, typ, team, unum in re.findall(r"\(foul (\d+) (\d+) (\d+) (\d+)\)", line):
        records += 1
        typ, team, unum = int(typ), int(team), int(unum)
        key = (typ, team, unum)
        if typ in (4, 6) and key in open_removals and 0 <= t - open_removals[key] <= 0.1:
            open_removals[key] = t
            continue
        if typ in (4, 6):
            open_removals[key] = t
        if team in (1, 2):
            counts["left" if team == 1 else "right"][names[typ]] += 1
assert r["foul_counts"] == counts, (r["foul_counts"], counts)
assert sum(f["records"] for f in r["fouls"]) == records, (sum(f["records"] for f in r["fouls"]), records)
print("fouls: %d records, %d incidents, as the monitor log has them" % (records, len(r["fouls"])))
PY
head -c 2 "$out/m3/monitor.log" | grep -q "(("

# The same record offline from the monitor log: every event as recorded live.
"$match" --from-log "$out/m3/monitor.log" --out "$out/re" > "$out/re.txt"
/usr/bin/python3 - "$out/m3/match.json" "$out/re/match.json" <<'PY'
import json, sys
live, offline = (json.load(open(f)) for f in sys.argv[1:3])
for key in ("score", "goals", "fouls", "foul_counts", "play_modes", "ball", "robots", "teams"):
    assert live[key] == offline[key], (key, live[key], offline[key])
print("the record from the monitor log matches the live one")
PY
if "$match" --from-log "$out/nothing.log" --out "$out/x" 2>/dev/null; then echo "a missing log was accepted" >&2; exit 1; fi
printf '((time 0)(play_mode 0))\n(((garbage\n' > "$out/bad.log"
if "$match" --from-log "$out/bad.log" --out "$out/bad" > /dev/null 2> "$out/bad.txt"; then echo "a bad log was accepted" >&2; exit 1; fi
grep -q "bad.log:2:" "$out/bad.txt"

# Ctrl-C: exit 130, a record that says so, and no process left behind.
"$match" --players 2 --duration 600 --out "$out/int" > "$out/int.txt" 2>&1 &
pid=$!
sleep 4
kill -INT "$pid"
set +e; wait "$pid"; code=$?; set -e
test "$code" -eq 130
/usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['interrupted'] and not r['complete']" "$out/int/match.json"
sleep 0.5
if pgrep -f "$out/int" > /dev/null; then echo "processes left after Ctrl-C:" >&2; pgrep -af "$out/int" >&2; exit 1; fi

# start.sh / kill.sh against a real-time nomo-sim: two agents appear, kill.sh stops exactly them.
"$bin_dir/nomo-sim" --agent-port 0 --monitor-port -1 > "$out/sim.log" 2>&1 &
sim=$!
for _ in $(seq 50); do grep -q "agents on" "$out/sim.log" && break; sleep 0.1; done
port=$(sed -n 's/.*agents on 127.0.0.1:\([0-9]*\).*/\1/p' "$out/sim.log")
test -n "$port"
NOMO_AGENT="$bin_dir/nomo-agent" NOMO_PLAYERS=2 NOMO_DELAY=0.2 NOMO_RUN_DIR="$out/run" bash "$src/tools/start.sh" 127.0.0.1 "$port" KillTest > "$out/start.txt"
test "$(wc -l < "$out/run/KillTest-127.0.0.1-$port.pids")" -eq 2
sleep 1
for p in $(cat "$out/run/KillTest-127.0.0.1-$port.pids"); do test "$(cat /proc/$p/comm)" = nomo-agent; done
pids=$(cat "$out/run/KillTest-127.0.0.1-$port.pids")
NOMO_RUN_DIR="$out/run" bash "$src/tools/kill.sh" KillTest > "$out/kill.txt"
sleep 1
for p in $pids; do
  state=$(ps -o stat= -p "$p" 2>/dev/null || true)  # gone, or a zombie waiting for its (exited) parent
  if [[ -n "$state" && "$state" != Z* ]]; then echo "agent $p still running after kill.sh ($state)" >&2; exit 1; fi
done
kill -0 "$sim"  # the server was not touched
kill "$sim"; wait "$sim" 2>/dev/null || true
grep -q "is KillTest (left) number 1" "$out/sim.log"
echo "nomo-match CLI: ok"
