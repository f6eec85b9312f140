#!/usr/bin/env bash
# nomo-gait-tune end to end: a tiny run, resume, evaluate's JSON, bad input, the plot script.
set -euo pipefail
bin="$1"; root="$2"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$bin" --help | grep "CMA-ES" > /dev/null  # not -q: grep leaving early would SIGPIPE the help under pipefail
if "$bin" --robot-type 7 2>/dev/null; then echo "bad type accepted" >&2; exit 1; fi
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 2 --window 1 --workers 2 --from-config --out "$out/run" 2>/dev/null | grep -q "best fitness"
test -f "$out/run/type1.toml" && test -f "$out/run/checkpoint.txt"
test "$(wc -l < "$out/run/generations.csv")" -eq 3
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 3 --window 1 --resume --out "$out/run" 2>/dev/null | grep -q "after 3 generations"
json="$("$bin" evaluate --params "$out/run/type1.toml" --robot-type 1 --trials 2 --window 2)"
echo "$json" | /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["trials"]==2 and "fitness" in d and "forward_speed_m_s" in d and "falls" in d and len(d["fall_times_s"]) == d["falls"] and d["self_collision_fouls"] >= d["trials_with_self_collisions"] >= 0, d'
# The kinematics fields, of a set that walks (the tiny run's best may fall at once).
walks="$("$bin" evaluate --params "$root/config/walk/type1.toml" --robot-type 1 --trials 1 --window 2)"
echo "$walks" | /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin); assert 0 < d["trackable_speed_m_s"] <= d["sweep_speed_m_s"] and d["peak_joint"].startswith(("l", "r")) and d["stride_hz"] > 0, d'
# The fastest flat-foot stride of type 1, coarse: a speed with the parameters it is reached at.
stride="$("$bin" stride --robot-type 1 --steps 3)"
echo "$stride" | /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["robot_type"]==1 and 0.3 < d["trackable_speed_m_s"] <= d["reach_only_speed_m_s"] and d["at"]["omega_rad_s"]==10 and d["candidates"]==3*81, d'
if "$bin" stride --robot-type 5 2>/dev/null; then echo "robot type 5 accepted" >&2; exit 1; fi
# --start: from a given set (here the run's own best); not together with --from-config.
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 1 --window 1 --start "$out/run/type1.toml" --out "$out/start" 2>/dev/null | grep -q "best fitness"
if "$bin" --robot-type 1 --generations 1 --from-config --start "$out/run/type1.toml" --out "$out/both" 2>/dev/null; then echo "--start with --from-config accepted" >&2; exit 1; fi
# --restarts local: restarts from the best so far; the checkpoint carries the restarts, so a resumed
# run keeps them; --restart-sigma is refused without local restarts.
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 3 --window 1 --from-config --restarts local --restart-stall 1 \
  --restart-sigma 0.02 --out "$out/local" 2>/dev/null | grep -q "best fitness"
head -1 "$out/local/checkpoint.txt" | grep -q "^restarting 1$"
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 4 --window 1 --from-config --restarts local --restart-stall 1 \
  --restart-sigma 0.02 --resume --out "$out/local" 2>/dev/null | grep -q "after 4 generations"
if "$bin" --robot-type 1 --generations 1 --restart-sigma 0.1 --out "$out/sigma" 2>"$out/sigma.err"; then echo "--restart-sigma without local restarts accepted" >&2; exit 1; fi
grep -q -- "--restart-sigma is the step size of local restarts" "$out/sigma.err"
# --max-lambda: IPOP restarts that stall every generation keep the population at the cap (4 evaluations
# a generation, never 8); refused without IPOP/BIPOP or below --lambda.
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 5 --window 1 --restarts ipop --restart-stall 1 --max-lambda 4 \
  --out "$out/capped" 2>/dev/null | grep -q "best fitness"
test "$(tail -1 "$out/capped/generations.csv" | cut -d, -f5)" -eq 20
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 5 --window 1 --restarts ipop --restart-stall 1 \
  --out "$out/uncapped" 2>/dev/null | grep -q "best fitness"
test "$(tail -1 "$out/uncapped/generations.csv" | cut -d, -f5)" -gt 20
if "$bin" --robot-type 1 --generations 1 --max-lambda 80 --out "$out/cap1" 2>"$out/cap1.err"; then echo "--max-lambda without IPOP accepted" >&2; exit 1; fi
grep -q -- "--max-lambda caps the population of IPOP/BIPOP restarts" "$out/cap1.err"
if "$bin" --robot-type 1 --lambda 40 --generations 1 --restarts ipop --max-lambda 20 --out "$out/cap2" 2>"$out/cap2.err"; then
  echo "--max-lambda below --lambda accepted" >&2; exit 1
fi
grep -q -- "--max-lambda 20 is below --lambda 40" "$out/cap2.err"
if "$bin" --robot-type 1 --generations 1 --restarts local --restart-at start --out "$out/at" 2>"$out/at.err"; then
  echo "--restart-at with local restarts accepted" >&2; exit 1
fi
grep -q -- "--restart-at says where IPOP/BIPOP restarts start" "$out/at.err"
# --fresh-noise: new noise seeds per generation, so it needs --robust; the written set is the final mean.
if "$bin" --robot-type 1 --generations 1 --fresh-noise --out "$out/fresh0" 2>"$out/fresh0.err"; then echo "--fresh-noise without --robust accepted" >&2; exit 1; fi
grep -q -- "--fresh-noise needs --robust" "$out/fresh0.err"
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 1 --window 1 --robust 1 --fresh-noise --from-config --out "$out/fresh" 2>/dev/null | grep -q "final mean's fitness on unused seeds"
test -f "$out/fresh/type1.toml"
# --feedback-reference: what the tuned feedback answers, so it needs --feedback; stride is written into the set.
if "$bin" --robot-type 1 --generations 1 --feedback-reference stride --out "$out/ref0" 2>"$out/ref0.err"; then echo "--feedback-reference without --feedback accepted" >&2; exit 1; fi
grep -q -- "--feedback-reference says what the tuned feedback answers; it needs --feedback" "$out/ref0.err"
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 1 --window 1 --feedback --feedback-reference stride --out "$out/ref" >/dev/null 2>&1
grep -q '^reference = "stride"' "$out/ref/type1.toml"
# --ranges extended: the wider box, stated in the written set; an unknown box is refused.
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 1 --window 1 --ranges extended --out "$out/extended" 2>/dev/null | grep -q "best fitness"
grep -q '^ranges = "extended"' "$out/extended/type1.toml"
"$bin" evaluate --params "$out/extended/type1.toml" --robot-type 1 --window 1 | grep -q '"trials": 1'
if "$bin" --robot-type 1 --generations 1 --ranges wide --out "$out/wide" 2>/dev/null; then echo "--ranges wide accepted" >&2; exit 1; fi
# --arms-out: every candidate's shoulder roll, written into the set; a start set with other arms is refused.
"$bin" --robot-type 1 --mu 2 --lambda 4 --generations 1 --window 1 --arms-out 10 --out "$out/arms" 2>/dev/null | grep -q "best fitness"
grep -q '^arms_out_deg = 10$' "$out/arms/type1.toml"
if "$bin" --robot-type 1 --generations 1 --window 1 --start "$out/arms/type1.toml" --out "$out/arms2" 2>"$out/arms2.err"; then echo "mismatched arms accepted" >&2; exit 1; fi
grep -q "arms_out_deg is 10" "$out/arms2.err"
# A walk key that an option gives every candidate, not searched: written into the set, measured as
# written; a start set with another value is refused, naming the key, and so is a value out of range.
# fixed_key NAME KEY VALUE BAD_VALUE OPTION... (the options, with the one under test last but one)
fixed_key() {
  local name="$1" key="$2" value="$3" bad="$4"; shift 4
  "$bin" --robot-type 1 --mu 2 --lambda 4 --generations 1 --window 1 "$@" --out "$out/$name" 2>/dev/null > "$out/$name.txt"
  grep -q "^$key = $value\$" "$out/$name/type1.toml"
  local best measured
  best=$(sed -n 's/.*best fitness \([-0-9.]*\) after.*/\1/p' "$out/$name.txt")
  measured=$("$bin" evaluate --params "$out/$name/type1.toml" --robot-type 1 --window 1 | sed -n 's/^{"fitness": \([-0-9.]*\),.*/\1/p')
  # The run prints 3 decimals and evaluate 4: equal up to their two roundings (0.0005 + 0.00005).
  awk -v a="$best" -v b="$measured" 'BEGIN { d = a - b; exit !(a != "" && b != "" && d < 0.0006 && d > -0.0006) }'
  # The same options without the one under test (the last two words).
  local others=("${@:1:$#-2}") option="${@: -2:1}"
  if "$bin" --robot-type 1 --generations 1 --window 1 "${others[@]}" --start "$out/$name/type1.toml" --out "$out/${name}2" 2>"$out/${name}2.err"; then
    echo "$name: a start set with another $key accepted" >&2; exit 1
  fi
  grep -q "$key is $value" "$out/${name}2.err"
  if "$bin" --robot-type 1 --generations 1 "$option" "$bad" --out "$out/${name}3" 2>/dev/null; then echo "$option $bad accepted" >&2; exit 1; fi
}
fixed_key push support_push_m 0.01 0.5 --support-push 0.01
fixed_key peak support_push_peak 0.75 1.5 --support-push 0.01 --push-peak 0.75
fixed_key duty duty_factor 0.45 0.9 --duty-factor 0.45
# --trace: a header, a line every 0.1 s (1 s standing + 2 s walking, or fewer after a fall), then the JSON.
"$bin" evaluate --params "$out/run/type1.toml" --robot-type 1 --window 2 --trace > "$out/trace.txt"
head -1 "$out/trace.txt" | grep -q "^t_s torso_x torso_y torso_z pitch_deg"
lines="$(grep -c '^[0-9]' "$out/trace.txt")"
test "$lines" -ge 10 && test "$lines" -le 30
# --trace-every 1: every 20-ms cycle, up to 150 of them; the feet's pitch is in it.
"$bin" evaluate --params "$out/run/type1.toml" --robot-type 1 --window 2 --trace --trace-every 1 > "$out/trace1.txt"
head -1 "$out/trace1.txt" | grep -q "lfoot_pitch_deg"
lines="$(grep -c '^[0-9]' "$out/trace1.txt")"
test "$lines" -ge 50 && test "$lines" -le 150
tail -1 "$out/trace.txt" | /usr/bin/python3 -c 'import json,sys; assert json.load(sys.stdin)["trials"]==1'
# --fall-penalty: a set that topples (no sway, a high lift, slow) scores that much less per fall.
sed -e 's/^roll_max_deg = .*/roll_max_deg = 0.0/' -e 's/^h_m = .*/h_m = 0.1/' -e 's/^omega_rad_s = .*/omega_rad_s = 3.0/' \
  "$root/config/walk/type0.toml" > "$out/topples.toml"
plain="$("$bin" evaluate --params "$out/topples.toml" --robot-type 0 --window 4)"
penalised="$("$bin" evaluate --params "$out/topples.toml" --robot-type 0 --window 4 --fall-penalty 3)"
before="$("$bin" --fall-penalty 3 --no-self-collision-rule evaluate --params "$out/topples.toml" --robot-type 0 --window 4)"
/usr/bin/python3 - "$plain" "$penalised" "$before" <<'PY'
import json, sys
a, b, c = (json.loads(s) for s in sys.argv[1:])
assert a["falls"] == 1 and b["falls"] == 1, (a, b)
# When it fell: one time per fall, inside the 4 s window.
assert len(a["fall_times_s"]) == 1 and 0.0 < a["fall_times_s"][0] <= 4.0, a
assert abs(b["fitness"] - (a["fitness"] - 3.0)) < 1e-3, (a, b)
assert c["fitness"] == b["fitness"], (b, c)
PY
if "$bin" --fall-penalty -1 --generations 1 --out "$out/neg" 2>/dev/null; then echo "a negative fall penalty accepted" >&2; exit 1; fi
if "$bin" evaluate --params "$out/run/type1.toml" --robot-type 0 2>/dev/null; then echo "params of another type accepted" >&2; exit 1; fi
# The README's walk table for the tiny run's set: a header and one row for type 1; a bad type list is refused.
table="$(/usr/bin/python3 "$root/tools/walk_table.py" --bin "$bin" --config-dir "$root/config" --params-dir "$out/run" --types 1 --trials 2)"
test "$(echo "$table" | wc -l)" -eq 3
echo "$table" | tail -1 | grep -Eq '^\| 1 \| [0-9.-]+ m( \(fell\))? \| .* \| [0-2] of 2 \| [0-2] of 2 \|$'
if /usr/bin/python3 "$root/tools/walk_table.py" --bin "$bin" --types one 2>/dev/null; then echo "bad --types accepted" >&2; exit 1; fi
/usr/bin/python3 "$root/tools/plot_tuning.py" "$out/run" --out "$out/plot.png" && test -s "$out/plot.png"
echo "nomo-gait-tune CLI: ok"
