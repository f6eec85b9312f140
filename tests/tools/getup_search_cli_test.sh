#!/usr/bin/env bash
# nomo-getup-search end to end: a one-generation search from the shipped seed writes a motion that
# the motion loader reads and --evaluate runs; a motion of the wrong shape given with --from is refused
# by name.
set -euo pipefail
bin="$1"; config="$2"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$bin" --help | grep "nomo-getup-search" > /dev/null
"$bin" --type 0 --generations 1 --lambda 4 --trials 1 --workers 2 --config "$config" --out "$out/g.toml" > "$out/search.txt" 2>&1
grep -q '^name = "getup_front"' "$out/g.toml"
test "$(grep -c '^\[\[frame\]\]' "$out/g.toml")" -eq 6   # lie flat, four searched frames, stand
set +e
"$bin" --type 0 --trials 2 --config "$config" --evaluate "$out/g.toml" > "$out/eval.txt" 2>&1
code=$?
set -e
test "$code" -le 1   # 0: up in every trial, 1: not in every one; anything else is an error
grep -q "in .* of 2" "$out/eval.txt"
if "$bin" --type 0 --generations 1 --lambda 4 --trials 1 --config "$config" --from "$config/motions/kick_right.toml" --out "$out/x.toml" 2> "$out/bad.txt"; then
  echo "a kick accepted as a get-up" >&2; exit 1
fi
grep -q "kick_right.toml: .*frame" "$out/bad.txt"
echo "nomo-getup-search CLI: ok"
