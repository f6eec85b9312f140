#!/usr/bin/env bash
# nomo-sim end to end: --help, bad flags, replay of a real experiment, the TCP demo.
set -euo pipefail
bin="$1"; shared="$2"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$bin" --help | grep "rcssserver3d protocol" > /dev/null  # not -q (SIGPIPE under pipefail)
if "$bin" --agent-port 70000 2>/dev/null; then echo "bad port accepted" >&2; exit 1; fi
if "$bin" replay /no/such.jsonl --out "$out/x.jsonl" 2>/dev/null; then echo "missing file accepted" >&2; exit 1; fi
printf '{"cycle": 0, "t": 0.0}\nnot json\n' > "$out/bad.jsonl"
if "$bin" replay "$out/bad.jsonl" --out "$out/x.jsonl" 2>"$out/err"; then echo "bad experiment accepted" >&2; exit 1; fi
grep -q "bad.jsonl:1:" "$out/err"
"$bin" replay "$shared/traces/physics/E1_stand.jsonl" --out "$out/E1.jsonl" >/dev/null
test "$(wc -l < "$out/E1.jsonl")" -eq 251
tail -1 "$out/E1.jsonl" | grep -q '"p":\[-5.0000'
"$bin" demo --seconds 15 > "$out/demo.txt"
tail -1 "$out/demo.txt" | grep -q "nomo-sim demo: 750 cycles"
tail -1 "$out/demo.txt" | grep -q "standing"
echo "nomo-sim CLI: ok"
