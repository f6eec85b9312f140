#!/usr/bin/python3
"""Plots a nomo-gait-tune run: best fitness and sigma^2 per generation (the design paper's figures).

Usage: plot_tuning.py RUN_DIR [RUN_DIR ...] --out PNG
Each RUN_DIR holds the generations.csv that nomo-gait-tune writes.
"""
import argparse
import csv
import os
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for run in args.runs:
        path = os.path.join(run, "generations.csv")
        try:
            with open(path) as fh:
                rows = list(csv.DictReader(fh))
        except OSError as e:
            print(f"plot_tuning: {path}: {e.strerror}", file=sys.stderr)
            return 1
        if not rows:
            print(f"plot_tuning: {path}: no generations", file=sys.stderr)
            return 1
        g = [int(r["generation"]) for r in rows]
        a.plot(g, [float(r["best"]) for r in rows], label=os.path.basename(os.path.normpath(run)))
        b.semilogy(g, [float(r["sigma2"]) for r in rows])
    a.set_ylabel("best fitness (m)")
    a.axhline(9.0, color="grey", linestyle=":", linewidth=1)
    a.legend(fontsize=7)
    b.set_ylabel("sigma^2")
    b.set_xlabel("generation")
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    return 0


if __name__ == "__main__":
    sys.exit(main())
