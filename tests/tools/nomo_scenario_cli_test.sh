#!/bin/bash
# nomo-scenario from the command line: the shipped scenarios validate; a bad file exits 2 naming the
# key; a scenario that cannot pass exits 1 with a JUnit failure and its seed's logs kept (monitor log,
# result.json), a passing one leaves no logs; the 2d engine plays what it can and skips the rest.
# Usage: nomo_scenario_cli_test.sh NOMO_SCENARIO SOURCE_DIR
set -u
scn=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$scn" check "$src/scenarios/ci" "$src/scenarios" > "$tmp/check.txt" || fail "the shipped scenarios do not validate: $(cat "$tmp/check.txt")"
[ "$(grep -c 'predicates' "$tmp/check.txt")" -ge 16 ] || fail "check lists $(grep -c predicates "$tmp/check.txt") scenarios"

cat > "$tmp/bad.toml" <<'T'
duration_s = 5
[[player]]
team = "left"
unum = 9
pose = [0, 0, 0]
[[expect]]
predicate = "wins_the_cup"
T
"$scn" run "$tmp/bad.toml" --out "$tmp/out" > /dev/null 2> "$tmp/err"
[ $? -eq 2 ] || fail "an unknown predicate did not exit 2"
grep -q 'bad.toml:7:13: expect\[0\].predicate: unknown' "$tmp/err" || fail "the error does not name the place: $(cat "$tmp/err")"
grep -q 'unknown predicate "wins_the_cup"' "$tmp/err" || fail "the error does not name the predicate: $(cat "$tmp/err")"
"$scn" run "$tmp/nowhere.toml" > /dev/null 2>&1
[ $? -eq 2 ] || fail "a missing file did not exit 2"
"$scn" run "$tmp/bad.toml" --server nohost > /dev/null 2>&1
[ $? -eq 2 ] || fail "a bad --server did not exit 2"

# A goal in 2 s from the halfway line cannot happen; a robot on the field can stay there.
cat > "$tmp/cannot.toml" <<'T'
name = "cannot"
duration_s = 3
seeds = 2
must_pass = 1
[ball]
pos = [0.0, 0.0]
[[player]]
team = "left"
unum = 9
pose = [-1.0, 0.0, 0]
[[expect]]
predicate = "goal"
team = "left"
within_s = 2
T
cat > "$tmp/can.toml" <<'T'
name = "can"
duration_s = 3
[ball]
pos = [0.0, 0.0]
[[player]]
team = "left"
unum = 9
pose = [-1.0, 0.0, 0]
behavior = "stand"
[[expect]]
predicate = "ball_never_in"
area = "right_penalty_area"
[[expect]]
predicate = "game_running"
until_s = 3
T
"$scn" run "$tmp/cannot.toml" "$tmp/can.toml" --out "$tmp/out" --junit "$tmp/junit.xml" --workers 2 > "$tmp/run.txt" 2>&1
[ $? -eq 1 ] || fail "a failing scenario did not exit 1: $(cat "$tmp/run.txt")"
grep -Eq '^cannot +sim +0/2 \(need 1\) FAIL' "$tmp/run.txt" || fail "the table: $(cat "$tmp/run.txt")"
grep -Eq '^can +sim +1/1 \(need 1\) pass' "$tmp/run.txt" || fail "the table: $(cat "$tmp/run.txt")"
for s in 1 2; do
  [ -s "$tmp/out/cannot/seed_$s/monitor.log" ] || fail "the failing seed $s's monitor log was not kept"
  [ -s "$tmp/out/cannot/seed_$s/logs/left_9.log" ] || fail "the failing seed $s's agent log was not kept"
done
[ ! -e "$tmp/out/can/seed_1" ] || fail "a passing seed's logs were kept"
/usr/bin/python3 - "$tmp/junit.xml" "$tmp/out/cannot/seed_1/result.json" <<'PY' || fail "the JUnit file or result.json"
import json, sys
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
assert root.tag == "testsuites" and root.get("tests") == "2" and root.get("failures") == "1", root.attrib
cases = {c.get("name"): c for c in root.iter("testcase")}
assert cases["cannot"].find("failure") is not None
assert "0 of 2 seeds passed, 1 needed" in cases["cannot"].find("failure").get("message")
assert cases["can"].find("failure") is None
r = json.load(open(sys.argv[2]))
assert r["passed"] is False and r["scenario"] == "cannot" and r["seed"] == 1, r
assert r["predicates"][0]["verdict"] == "FAIL", r["predicates"]
assert r["scenario_s"] >= 2.0, r["scenario_s"]
PY

# The 2d engine: the kill scenarios are skipped, not passed; the rest is played (in well under a second each).
"$scn" run "$src/scenarios/ci/agent_killed.toml" "$src/scenarios/ci/their_kickoff_legal.toml" --engine 2d --out "$tmp/out2d" --junit "$tmp/j2d.xml" > "$tmp/run2d.txt" 2>&1
[ $? -eq 0 ] || fail "the 2d run: $(cat "$tmp/run2d.txt")"
grep -Eq '^agent_killed +2d +- +skip' "$tmp/run2d.txt" || fail "agent_killed not skipped in 2d: $(cat "$tmp/run2d.txt")"
grep -Eq '^their_kickoff_legal +2d +[0-9]/[0-9] \(need 3\) pass' "$tmp/run2d.txt" || fail "their_kickoff_legal in 2d: $(cat "$tmp/run2d.txt")"
grep -q 'skipped="1"' "$tmp/j2d.xml" || fail "the 2d JUnit file does not count the skip"
echo "nomo-scenario CLI: ok"
