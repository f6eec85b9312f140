#!/bin/bash
# nomo-tactics tournament under Open MPI on localhost: the same games (each deterministic for its
# seed) as one process, with games played on every rank.
set -euo pipefail
bin="$1"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
args=(tournament --left simple --right chase --games 6 --seed 5 --quiet)
"$bin" "${args[@]}" --json "$out/one.json" > /dev/null
timeout -k 10 120 mpirun --allow-run-as-root --oversubscribe -np 2 "$bin" "${args[@]}" --mpi --json "$out/mpi.json" > "$out/mpi.txt" 2>&1
grep -q "2 MPI ranks" "$out/mpi.txt"
rank1=$(sed -n 's/.*MPI rank 1: \([0-9]*\) evaluations.*/\1/p' "$out/mpi.txt")
test "${rank1:-0}" -gt 0
/usr/bin/python3 - "$out/one.json" "$out/mpi.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for x, y in zip(a["games"], b["games"]):
    assert x["seed"] == y["seed"] and x["score"] == y["score"] and x["passes"] == y["passes"] and x["kicks"] == y["kicks"], (x, y)
assert len(a["games"]) == len(b["games"]) == 6
PY
echo ok
