#!/usr/bin/env bash
# gait_grid.py --resume: a grid continued from its checkpoints to more generations is the grid that
# ran that many generations at once (deterministic fitness), and its summary says it was resumed; the
# restart options reach every run.
set -euo pipefail
grid="$1"; bin="$2"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
run=mu2_lambda4_run0
/usr/bin/python3 "$grid" --bin "$bin" --out "$out/once" --small --generations 3 > /dev/null
/usr/bin/python3 "$grid" --bin "$bin" --out "$out/twice" --small --generations 2 > /dev/null
test "$(wc -l < "$out/twice/$run/generations.csv")" -eq 3   # header + 2 generations
cp -r "$out/twice" "$out/no_checkpoint"
rm "$out/no_checkpoint/$run/checkpoint.txt"
/usr/bin/python3 "$grid" --bin "$bin" --out "$out/twice" --small --generations 3 --resume > /dev/null
# It did continue from the checkpoint (without one the tuner refuses), rather than run again from scratch.
if /usr/bin/python3 "$grid" --bin "$bin" --out "$out/no_checkpoint" --small --generations 3 --resume 2> "$out/err0.txt"; then
  echo "resumed without a checkpoint"; exit 1
fi
grep -q "checkpoint" "$out/err0.txt"
diff "$out/once/$run/generations.csv" "$out/twice/$run/generations.csv"
cmp "$out/once/$run/type0.toml" "$out/twice/$run/type0.toml"
grep -q "resumed" "$out/twice/summary.md"
# Nothing to resume from: a clear error naming the file, and a failing exit.
if /usr/bin/python3 "$grid" --bin "$bin" --out "$out/none" --small --resume 2> "$out/err.txt"; then
  echo "resuming a grid that never ran succeeded"; exit 1
fi
grep -q "generations.csv" "$out/err.txt"
# Local restarts in the resumed part only: the runs restart from the checkpoint on (the first two
# generations are the plain grid's), and the summary says so.
/usr/bin/python3 "$grid" --bin "$bin" --out "$out/local" --small --generations 2 > /dev/null
/usr/bin/python3 "$grid" --bin "$bin" --out "$out/local" --small --generations 5 --resume --restarts local --restart-stall 1 \
  --restart-sigma 0.02 > /dev/null
head -3 "$out/local/$run/generations.csv" | diff - <(head -3 "$out/twice/$run/generations.csv")
test "$(wc -l < "$out/local/$run/generations.csv")" -eq 6
head -1 "$out/local/$run/checkpoint.txt" | grep -q "^restarting 1$"
grep -q "restarts local (stall 1, sigma 0.02, in the resumed part)" "$out/local/summary.md"
if /usr/bin/python3 "$grid" --bin "$bin" --out "$out/sigma" --small --restart-sigma 0.1 2> "$out/err1.txt"; then
  echo "--restart-sigma without local restarts accepted"; exit 1
fi
grep -q "needs --restarts local" "$out/err1.txt"
# --skip-reached: a run already at --target is not continued (its generations stay as they were, and
# the summary says so); one below it is.
cp -r "$out/twice" "$out/skip"
best="$(tail -1 "$out/skip/$run/generations.csv" | cut -d, -f2)"
/usr/bin/python3 "$grid" --bin "$bin" --out "$out/skip" --small --generations 4 --resume --skip-reached --target "$best" > /dev/null
diff "$out/twice/$run/generations.csv" "$out/skip/$run/generations.csv"
grep -q "except 1 already at the target, not continued" "$out/skip/summary.md"
grep -q "| 2 | 4 | 0 | yes | .* | 3 | " "$out/skip/summary.md"   # its row: reached, 3 generations
/usr/bin/python3 "$grid" --bin "$bin" --out "$out/skip" --small --generations 4 --resume --skip-reached > /dev/null
test "$(wc -l < "$out/skip/$run/generations.csv")" -eq 5
if grep -q "not continued" "$out/skip/summary.md"; then echo "a run below the target was not continued"; exit 1; fi
if /usr/bin/python3 "$grid" --bin "$bin" --out "$out/skip" --small --skip-reached 2> "$out/err2.txt"; then
  echo "--skip-reached without --resume accepted"; exit 1
fi
grep -q "needs --resume" "$out/err2.txt"
# --only runs just the named runs (refusing one the grid has not), and --max-lambda reaches the tuner
# and the summary.
/usr/bin/python3 "$grid" --bin "$bin" --out "$out/only" --small --generations 3 --only 2,4,0 --restarts ipop --restart-stall 1 \
  --max-lambda 4 > /dev/null
test "$(tail -1 "$out/only/$run/generations.csv" | cut -d, -f5)" -eq 12
grep -q "restarts ipop (stall 1, population at most 4)" "$out/only/summary.md"
for bad in 2,4,1 5,40,0 2,4; do
  if /usr/bin/python3 "$grid" --bin "$bin" --out "$out/bad" --small --only "$bad" 2> "$out/err3.txt"; then
    echo "--only $bad accepted"; exit 1
  fi
  grep -q -- "--only $bad" "$out/err3.txt"
done
if /usr/bin/python3 "$grid" --bin "$bin" --out "$out/bad" --small --max-lambda 8 2> "$out/err4.txt"; then
  echo "--max-lambda without restarts accepted"; exit 1
fi
grep -q "needs --restarts ipop or bipop" "$out/err4.txt"
echo "gait_grid --resume: ok"
