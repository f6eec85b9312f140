#!/usr/bin/python3
"""The README's table of walk parameter sets: for each robot type, the set's forward speed and fitness
over 10 s from standstill (deterministic), and over 20 robust trials (start-pose and sensor noise) its
mean speed, falls, and falls when it must also stop and turn on the spot afterwards (--combined).
Every figure is one `nomo-gait-tune evaluate` call.

Usage: walk_table.py --bin nomo-gait-tune [--config-dir config] [--params-dir DIR] [--types 0,1,2,3,4]
                     [--trials 20] [--speed V]
--params-dir: evaluate DIR/typeT.toml instead of the config's walk/typeT.toml.
"""
import argparse
import json
import os
import subprocess
import sys


def evaluate(args, params, robot_type, extra):
    cmd = [args.bin, "--config-dir", args.config_dir, "evaluate", "--params", params, "--robot-type", str(robot_type)] + extra
    if args.speed is not None:
        cmd += ["--speed", str(args.speed)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: {r.stderr.strip()}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--config-dir", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config"))
    ap.add_argument("--params-dir")
    ap.add_argument("--types", default="0,1,2,3,4")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--speed", type=float)
    args = ap.parse_args()
    try:
        types = [int(t) for t in args.types.split(",")]
    except ValueError:
        print(f"walk_table: --types {args.types!r}: expected comma-separated robot types", file=sys.stderr)
        return 2
    print("| type | D in 10 s | lateral | speed | robust: mean speed | robust: falls | robust, stop and turn too: falls |")
    print("|---|---|---|---|---|---|---|")
    for t in types:
        folder = args.params_dir or os.path.join(args.config_dir, "walk")
        params = os.path.join(folder, f"type{t}.toml")
        try:
            det = evaluate(args, params, t, ["--trials", "1"])
            rob = evaluate(args, params, t, ["--robust", "--trials", str(args.trials)])
            comb = evaluate(args, params, t, ["--robust", "--combined", "--trials", str(args.trials)])
        except (RuntimeError, json.JSONDecodeError) as e:
            print(f"walk_table: type {t}: {e}", file=sys.stderr)
            return 1
        # D = fitness + |d_l| (eq. 8), measured where the robot fell if it did.
        distance = det["fitness"] + det["lateral_drift_m"]
        fell = " (fell)" if det["falls"] else ""
        print(f"| {t} | {distance:.2f} m{fell} | {det['lateral_drift_m']:.2f} m | {det['forward_speed_m_s']:.2f} m/s "
              f"| {rob['forward_speed_m_s']:.2f} m/s | {rob['falls']} of {rob['trials']} | {comb['falls']} of {comb['trials']} |",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
