#!/usr/bin/env bash
# A coached team on nomo-sim, its coach killed mid-game and started again, the whole bus recorded:
# while the coach runs the agents follow its plan; once it is gone every field player decides alone
# within 0.5 s of simulated time and none stands still; with a coach again they follow its plan again.
# The recording holds the beliefs, the plans and the ground truth, and reads back message by message.
#   nomo_match_coach_test.sh BIN_DIR CONFIG_DIR
set -euo pipefail
bin_dir="$1"; config="$2"; out="$(mktemp -d)"
trap 'pkill -f "$out" 2>/dev/null || true; [ -n "${KEEP:-}" ] || rm -rf "$out"' EXIT

"$bin_dir/nomo-match" --players 4 --duration 50 --coach-only left --record-bus --out "$out/m" > "$out/m.txt" 2>&1 &
match=$!
endpoint="ipc:///tmp/nomo-bus-$match-left"
# The game time of the progress lines.
game_time() { grep -o 't= *[0-9.]*' "$out/m.txt" 2>/dev/null | tail -1 | tr -dc '0-9.' || true; }
wait_game_time() {
  for _ in $(seq 1 600); do
    t="$(game_time)"
    if [ -n "$t" ] && awk -v t="$t" -v w="$1" 'BEGIN { exit !(t >= w) }'; then return 0; fi
    sleep 0.1
  done
  echo "the game never reached $1 s" >&2; cat "$out/m.txt" >&2; exit 1
}
wait_game_time 15
pkill -TERM -f "nomo-coach --team NomoFC --bus $endpoint" || { echo "no coach to kill" >&2; exit 1; }
wait_game_time 30
"$bin_dir/nomo-coach" --team NomoFC --bus "$endpoint" --config "$config" 2> "$out/coach2.log" &
coach2=$!
wait "$match" || true  # the killed coach is reported as a problem
kill "$coach2" 2>/dev/null || true
grep -q "final score" "$out/m.txt"

"$bin_dir/nomo-bus" cat "$out/m/bus.mcap" --json > "$out/bus.jsonl"
/usr/bin/python3 - "$out/bus.jsonl" "$out/m/match.json" <<'PY'
import json, sys
plans, beliefs, truth = [], {}, 0
for line in open(sys.argv[1]):
    d = json.loads(line)
    m, topic = d["message"], d["topic"]
    t = m["header"].get("sim_time_s", 0.0)
    if topic == "/NomoFC/plan":
        plans.append(t)
    elif topic.startswith("/NomoFC/belief/"):
        beliefs.setdefault(int(topic.rsplit("/", 1)[1]), []).append((t, m))
    elif topic == "/truth":
        truth += 1
record = json.load(open(sys.argv[2]))
assert record["bus"]["messages"] == sum(len(b) for b in beliefs.values()) + len(plans) + truth, record["bus"]
assert "NomoFC" in record["coached"], record.get("coached")
# The one problem of the game: the coach that was killed (it left before the end).
problems = [a for a in record["agents"] if "problem" in a]
assert [a["name"] for a in problems] == ["left coach"], problems
assert record["complete"], "the game did not reach GameOver"
assert truth > 1000, truth
# The gap in the plans: the coach killed, then the second one.
gaps = [(b - a, a, b) for a, b in zip(plans, plans[1:])]
gap, killed, restarted = max(gaps)
assert gap > 5.0, ("no gap in the plans", gap)
field = [u for u in beliefs if u != 1]
assert len(field) == 3, beliefs.keys()
for u in field:
    bs = beliefs[u]
    playing = lambda b: b[1].get("play_mode") == "PlayOn"
    # A mode where the team plays (a plan does not beam anyone).
    deciding = lambda b: b[1].get("play_mode") not in ("BeforeKickOff", "GameOver") and not b[1].get("play_mode", "").startswith("Goal")
    before = [b for b in bs if killed - 3.0 <= b[0] <= killed and deciding(b)]
    # Mostly: in sync mode the game runs faster than real time, and a plan that reaches an agent late
    # (a loaded machine) is not followed.
    on = sum(b[1].get("follows_plan", False) for b in before) / max(len(before), 1)
    assert before and on > 0.8, (u, "not on the plan before the kill", on)
    alone = next(b[0] for b in bs if b[0] > killed and not b[1].get("follows_plan", False))
    assert alone - killed <= 0.5, (u, "still on the old plan", alone - killed)
    after = [b for b in bs if b[0] >= alone and playing(b)][:100]  # its next 2 s of play (a kill may fall in a pause)
    assert after, (u, "no play after the kill")
    assert any(b[1].get("intent", "stand") != "stand" for b in after), (u, "stood still without its coach")
    again = [b for b in bs if b[0] >= restarted + 0.5 and deciding(b)][:250]  # its next 5 s
    on_again = sum(b[1].get("follows_plan", False) for b in again) / max(len(again), 1)
    assert again and on_again > 0.8, (u, "did not follow the new coach", on_again)
    print("player %d: %.0f %% on the plan before, alone after %.2f s, %.0f %% on the new plan" % (u, 100 * on, alone - killed, 100 * on_again))
print("coach killed at %.1f s, a new one at %.1f s: %d plans, %d agents back on their own within 0.5 s" % (killed, restarted, len(plans), len(field)))
PY
echo "nomo-match coach: ok"
