#!/usr/bin/env python3
"""Compares nomo-sim replays with the real-server physics experiments and plots them.

Usage: compare_physics.py REF_DIR SIM_DIR [--plots OUT_DIR]
REF_DIR holds the real-server .jsonl files (../shared/traces/physics), SIM_DIR the output of
`nomo-sim replay` for the same names. Prints one line of figures per experiment.
"""
import argparse
import json
import math
import os
import sys

EXPERIMENTS = ["E1_stand", "E2_squat", "E3_fall", "E4_arm_swing", "E5_ball_roll", "E5_ball_drop", "E6_kick", "E7_stepping"]


def load(path):
    with open(path) as fh:
        return [json.loads(line) for line in fh if line.strip()]


def rms(values):
    return math.sqrt(sum(v * v for v in values) / max(1, len(values)))


def first(records, pred):
    for r in records:
        if pred(r):
            return r["cycle"]
    return None


def apexes(zs):
    return [zs[i] for i in range(1, len(zs) - 1) if zs[i] > zs[i - 1] and zs[i] >= zs[i + 1] and zs[i] > 0.05]


def figures(name, ref, sim):
    n = min(len(ref), len(sim))
    ref, sim = ref[1:n], sim[1:n]
    out = {}
    joints = ref[0]["hj"].keys()
    out["joint_rms_deg"] = rms([r["hj"][j] - s["hj"][j] for r, s in zip(ref, sim) for j in joints])
    out["torso_z_rms_m"] = rms([r["torso"]["p"][2] - s["torso"]["p"][2] for r, s in zip(ref, sim)])
    out["torso_xy_max_m"] = max(math.hypot(r["torso"]["p"][0] - s["torso"]["p"][0], r["torso"]["p"][1] - s["torso"]["p"][1])
                                for r, s in zip(ref, sim))
    out["ball_max_m"] = max(math.dist(r["ball"], s["ball"]) for r, s in zip(ref, sim))
    if name == "E3_fall":
        fr = first(ref, lambda r: r["torso"]["p"][2] < 0.25)
        fs = first(sim, lambda r: r["torso"]["p"][2] < 0.25)
        out["fall_time_ref_s"], out["fall_time_sim_s"] = fr * 0.02, fs * 0.02
    if name == "E5_ball_roll":
        out["roll_ref_m"], out["roll_sim_m"] = ref[-1]["ball"][0], sim[-1]["ball"][0]
    if name == "E5_ball_drop":
        out["apex_ref_m"] = apexes([r["ball"][2] for r in ref])[:4]
        out["apex_sim_m"] = apexes([r["ball"][2] for r in sim])[:4]
    return out


def plot(name, ref, sim, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = [r["t"] for r in ref]
    ts = [r["t"] for r in sim]
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    if name.startswith("E5"):
        key = 0 if name == "E5_ball_roll" else 2
        axes[0].plot(t, [r["ball"][key] for r in ref], label="rcssserver3d")
        axes[0].plot(ts, [r["ball"][key] for r in sim], "--", label="nomo-sim")
        axes[0].set_ylabel("ball " + "xyz"[key] + " (m)")
        axes[1].plot(t, [r["ball"][key] - s["ball"][key] for r, s in zip(ref, sim)])
        axes[1].set_ylabel("difference (m)")
    else:
        axes[0].plot(t, [r["torso"]["p"][2] for r in ref], label="rcssserver3d")
        axes[0].plot(ts, [r["torso"]["p"][2] for r in sim], "--", label="nomo-sim")
        axes[0].set_ylabel("torso z (m)")
        joint = {"E2_squat": "rlj4", "E3_fall": "rlj3", "E4_arm_swing": "raj1", "E6_kick": "rlj4", "E7_stepping": "rlj3"}.get(name, "rlj3")
        axes[1].plot(t, [r["hj"][joint] for r in ref], label="rcssserver3d")
        axes[1].plot(ts, [r["hj"][joint] for r in sim], "--", label="nomo-sim")
        axes[1].set_ylabel(joint + " (deg)")
    axes[0].legend()
    axes[1].set_xlabel("t (s)")
    fig.suptitle(name + ": real server vs nomo-sim")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name + ".png"), dpi=80)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ref_dir")
    ap.add_argument("sim_dir")
    ap.add_argument("--plots")
    args = ap.parse_args()
    if args.plots:
        os.makedirs(args.plots, exist_ok=True)
    for name in EXPERIMENTS:
        ref_path = os.path.join(args.ref_dir, name + ".jsonl")
        sim_path = os.path.join(args.sim_dir, name + ".jsonl")
        if not (os.path.exists(ref_path) and os.path.exists(sim_path)):
            print(f"{name}: missing {ref_path if not os.path.exists(ref_path) else sim_path}", file=sys.stderr)
            return 1
        ref, sim = load(ref_path), load(sim_path)
        f = figures(name, ref, sim)
        print(name + ": " + ", ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in f.items()))
        if args.plots:
            plot(name, ref, sim, args.plots)
    return 0


if __name__ == "__main__":
    sys.exit(main())
