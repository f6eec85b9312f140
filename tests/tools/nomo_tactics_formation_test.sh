#!/bin/bash
# nomo-tactics formation: the spots of a shipped formation as JSON, a bad file refused naming its
# sample, a bad --ball refused naming the argument, and the PNG plot drawn from it.
# Usage: nomo_tactics_formation_test.sh NOMO_TACTICS SOURCE_DIR
set -u
tactics=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$tactics" formation "$src/config/formations/attack.toml" --ball 0,0 --ball 8,5 > "$tmp/out.json" || fail "a shipped formation"
/usr/bin/python3 - "$tmp/out.json" <<'PY' || fail "the JSON"
import json, sys
f = json.load(open(sys.argv[1]))
assert len(f["spots"]) == 10, f["spots"]
assert len(f["at"]) == 2 and all(len(a["spots"]) == 10 for a in f["at"])
assert len(f["triangles"]) >= len(f["samples"]) - 2
# the forwards stand ahead of a ball at the centre spot
cf = f["at"][0]["spots"][f["spots"].index("cf")]
assert cf[0] > 0.0, cf
PY

sed 's/^cb = \[-12.50, 0.00\]$/cb = [-14.00, 0.00]/' "$src/config/formations/attack.toml" > "$tmp/bad.toml"
"$tactics" formation "$tmp/bad.toml" --ball 0,0 > /dev/null 2> "$tmp/err" && fail "a spot in the own penalty area was accepted"
grep -q "sample 1: spot cb is in the own penalty area" "$tmp/err" || fail "the error does not name the sample: $(cat "$tmp/err")"

"$tactics" formation "$src/config/formations/attack.toml" --ball 0,zero > /dev/null 2> "$tmp/err"
[ $? -eq 2 ] || fail "a bad --ball did not exit 2"
grep -q -- '--ball "0,zero"' "$tmp/err" || fail "the error does not name the argument: $(cat "$tmp/err")"

/usr/bin/python3 "$src/tools/plot_formation.py" "$src/config/formations/defence.toml" --ball=-8,5 --out "$tmp/f.png" --tactics "$tactics" > /dev/null || fail "the plot"
[ "$(head -c 4 "$tmp/f.png" | tail -c 3)" = "PNG" ] || fail "no PNG"
echo "ok"
