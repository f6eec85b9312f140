#!/usr/bin/env bash
# nomo-view from the command line: bad input named; `dump` of a recorded game; `open` serving its
# status and frames over HTTP; `live` following nomo-sim's monitor stream while an agent sends its
# RoboViz drawings (nomo-agent --draw) to the viewer's drawing port; `open --bus` serving a bus
# recording's beliefs.
#   nomo_view_cli_test.sh BIN_DIR MONITOR_LOG SOURCE_DIR
set -euo pipefail
bin="$1"; log="$2"; src="$3"
view="$bin/nomo-view"
out="$(mktemp -d)"
pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; sleep 0.3; for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$out"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
json() { /usr/bin/python3 -c "import json,sys; d=json.load(sys.stdin); print($1)"; }
# Waits for nomo-view's URL line in $1 and prints its port.
view_port() {
  for _ in $(seq 100); do
    if grep -q "http://127.0.0.1:" "$1" 2>/dev/null; then sed -n 's|.*http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$1" | head -1; return; fi
    sleep 0.1
  done
  fail "nomo-view did not start: $(cat "$1")"
}

"$view" --help | grep -q "browser" || fail "--help"
if "$view" open /no/such.log 2>"$out/err"; then fail "a missing file accepted"; fi
grep -q "/no/such.log" "$out/err" || fail "the missing file not named"
if "$view" live --monitor nohost 2>"$out/err"; then fail "a bad --monitor accepted"; fi
grep -q "expected HOST:PORT" "$out/err" || fail "bad --monitor not explained: $(cat "$out/err")"
if "$view" open "$log" --port 0 --web /no/such/dir 2>"$out/err"; then fail "a missing web folder accepted"; fi
grep -q "has no index.html" "$out/err" || fail "missing web folder not explained"
echo "not a log" > "$out/bad.log"
if "$view" open "$log" --bus "$out/bad.log" --port 0 2>"$out/err"; then fail "a bad bus recording accepted"; fi
grep -q "bad.log" "$out/err" || fail "the bad bus recording not named: $(cat "$out/err")"
if "$view" dump "$out/bad.log" > /dev/null 2>"$out/err"; then fail "dump of a bad file exited 0"; fi
grep -q "line 1: neither a monitor log" "$out/err" || fail "dump's error: $(cat "$out/err")"

# dump: the recorded game's status and its last frames.
"$view" dump "$log" --from 0 --count 100000 > "$out/dump.json"
frames=$(json 'd["status"]["frames"]' < "$out/dump.json")
[ "$frames" -gt 20 ] || fail "only $frames frames in the recorded game"
[ "$(json 'len(d["frames"])' < "$out/dump.json")" = "$frames" ] || fail "dump did not print every frame"
[ "$(json 'd["status"]["teams"][0]' < "$out/dump.json")" = "NomoFC" ] || fail "team names"
[ "$(json 'max(len(f["robots"]) for f in d["frames"])' < "$out/dump.json")" = "4" ] || fail "four robots expected"
[ "$(json 'any(f["mode"] == "KickOff_Left" for f in d["frames"])' < "$out/dump.json")" = "True" ] || fail "the kick-off"

# open: the same over HTTP.
"$view" open "$log" --port 0 > "$out/open.out" 2>&1 & pids+=($!)
port=$(view_port "$out/open.out")
for _ in $(seq 50); do
  [ "$(curl -s "http://127.0.0.1:$port/api/status" | json 'd["status"]["done"]')" = "True" ] && break
  sleep 0.1
done
[ "$(curl -s "http://127.0.0.1:$port/api/status" | json 'd["status"]["frames"]')" = "$frames" ] || fail "open's frame count"
curl -s "http://127.0.0.1:$port/api/frames?from=3&count=2" | json 'd["from"], len(d["frames"])' | grep -qx "3 2" || fail "frames range"
curl -s "http://127.0.0.1:$port/" | grep -q "<title>nomo-view</title>" || fail "the page"
[ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/api/frames?from=-1")" = "400" ] || fail "a bad range not refused"

# open --bus: a short game with its bus recorded; the beliefs served by game time.
"$bin/nomo-match" --players 2 --duration 6 --left nomo --right chase --record-bus --out "$out/m" > "$out/match.log" 2>&1 || fail "nomo-match: $(tail -3 "$out/match.log")"
"$view" open "$out/m/monitor.log" --bus "$out/m/bus.mcap" --port 0 > "$out/openb.out" 2>&1 & pids+=($!)
bport=$(view_port "$out/openb.out")
[ "$(curl -s "http://127.0.0.1:$bport/api/status" | json 'd["status"]["beliefs"] > 100')" = "True" ] || fail "no beliefs read from the bus recording"
curl -s "http://127.0.0.1:$bport/api/beliefs?t=4" | json 'sorted(b[1] for b in d["beliefs"])' | grep -qx "\[1, 10\]" || fail "beliefs at t=4: $(curl -s "http://127.0.0.1:$bport/api/beliefs?t=4" | head -c 300)"

# live: nomo-sim at 50 Hz, the viewer on its monitor port, one agent drawing to the viewer.
aport=$(free_port); mport=$(free_port); dport=$(free_port)
"$bin/nomo-sim" --agent-port "$aport" --monitor-port "$mport" --cycles 1500 > "$out/sim.log" 2>&1 & pids+=($!)
sleep 0.5
"$view" live --monitor "127.0.0.1:$mport" --draw-port "$dport" --port 0 --record "$out/live.log" > "$out/live.out" 2>&1 & pids+=($!)
vport=$(view_port "$out/live.out")
"$bin/nomo-agent" --port "$aport" --team NomoFC --unum 9 --draw "127.0.0.1:$dport" > "$out/agent.log" 2>&1 & pids+=($!)
ok=""
for _ in $(seq 100); do
  if curl -s "http://127.0.0.1:$vport/api/drawings" | json '"NomoFC.9.pose" in d["sets"]' | grep -q True; then ok=1; break; fi
  sleep 0.1
done
[ -n "$ok" ] || fail "no drawings from the agent: $(curl -s "http://127.0.0.1:$vport/api/drawings" | head -c 300); $(cat "$out/agent.log")"
for _ in $(seq 100); do
  status=$(curl -s "http://127.0.0.1:$vport/api/status")
  [ "$(echo "$status" | json 'd["status"]["frames"] > 5')" = "True" ] && break
  sleep 0.1
done
[ "$(echo "$status" | json 'd["status"]["live"]')" = "True" ] || fail "live status"
[ "$(echo "$status" | json 'd["status"]["frames"] > 5')" = "True" ] || fail "live frames: $(echo "$status" | head -c 300)"
[ "$(echo "$status" | json 'd["status"]["teams"][0]')" = "NomoFC" ] || fail "live team name: $status"
curl -s "http://127.0.0.1:$vport/api/drawings" | json 'd["sets"]["NomoFC.9.pose"][0]["k"]' | grep -q circle || fail "the pose drawing"
[ -s "$out/live.log" ] || fail "--record wrote nothing"
"$view" dump "$out/live.log" > /dev/null || fail "the recorded live stream does not replay"
echo "nomo-view CLI: ok ($frames frames replayed, live and drawings seen)"
