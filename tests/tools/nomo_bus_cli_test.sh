#!/usr/bin/env bash
# nomo-bus and nomo-coach end to end: bad input named, a recording replayed onto a bus and recorded
# again comes back message for message, echo prints messages as JSON lines.
#   nomo_bus_cli_test.sh NOMO_BUS NOMO_COACH MCAP_SAMPLE CONFIG_DIR
set -euo pipefail
bus="$1"; coach="$2"; sample="$3"; config="$4"
out="$(mktemp -d)"
endpoint="ipc://$out/bus"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$out"; }
trap cleanup EXIT

"$bus" --help | grep "message bus" > /dev/null
if "$bus" 2>/dev/null; then echo "no subcommand accepted" >&2; exit 1; fi
if "$bus" --bus bogus echo --duration 0.1 2>"$out/err"; then echo "bad endpoint accepted" >&2; exit 1; fi
grep -q '"bogus"' "$out/err"
if "$bus" --bus "$endpoint" replay /no/such.mcap 2>/dev/null; then echo "missing recording accepted" >&2; exit 1; fi
echo "not an mcap file" > "$out/bad.mcap"
if "$bus" --bus "$endpoint" replay "$out/bad.mcap" 2>"$out/err"; then echo "bad recording accepted" >&2; exit 1; fi
grep -q "bad.mcap" "$out/err"
if "$coach" --team NomoFC --bus udp://nowhere 2>"$out/err"; then echo "coach on a bad endpoint accepted" >&2; exit 1; fi
grep -q "udp://nowhere" "$out/err"
if "$coach" --team NomoFC --bus "$endpoint" --config "$out" 2>"$out/err"; then echo "coach with no config accepted" >&2; exit 1; fi
grep -q "$out" "$out/err"

# A bus recording replayed at 20 times its pace and recorded again.
"$sample" --bus-recording "$out/original.mcap"
"$bus" --bus "$endpoint" proxy 2>/dev/null & pids+=($!)
sleep 0.5
"$bus" --bus "$endpoint" record --out "$out/again.mcap" --duration 8 2>"$out/record.log" & recorder=$!
"$bus" --bus "$endpoint" echo --json --count 5 --duration 20 /NomoFC/plan > "$out/echo.jsonl" 2>/dev/null & echo_pid=$!
sleep 1
"$bus" --bus "$endpoint" replay "$out/original.mcap" --rate 20 2>"$out/replay.log"
wait "$echo_pid"
wait "$recorder"
grep -q "17100 messages" "$out/replay.log"
grep -q "17100 messages" "$out/record.log"
"$sample" --describe "$out/original.mcap" "$out/original.json"
"$sample" --describe "$out/again.mcap" "$out/again.json"
diff "$out/original.json" "$out/again.json" > /dev/null || { echo "the recording came back different" >&2; exit 1; }
test "$(wc -l < "$out/echo.jsonl")" -eq 5
/usr/bin/python3 -c "
import json, sys
for line in open(sys.argv[1]):
    d = json.loads(line)
    assert d['topic'] == '/NomoFC/plan', d
    assert 'ball_player' in d['message'] and d['message']['header']['schema_version'] == 1, d
" "$out/echo.jsonl"
echo "nomo-bus CLI: ok"
