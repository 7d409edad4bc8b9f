#!/usr/bin/env python3
"""plot.py <results_dir> <out_dir>: wall stresses of the servo-controlled packing."""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(results, out):
    path = os.path.join(results, "dem_servo", "servo_stress.csv")
    if not os.path.exists(path):
        return
    with open(path) as f:
        rows = list(csv.reader(f))
    d = {h: [float(r[i]) for r in rows[1:]] for i, h in enumerate(rows[0])}
    os.makedirs(out, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 4))
    t = [x * 1e3 for x in d["t"]]
    for k in ("sigma_right", "sigma_top", "sigma_left", "sigma_bottom"):
        ax.plot(t, d[k], lw=0.9, label=k.replace("sigma_", "") + (" (servo)" if k in ("sigma_right", "sigma_top") else " (fixed)"))
    ax.axhspan(111 * 0.98, 111 * 1.02, color="grey", alpha=0.2, label="111 Pa ± 2 %")
    ax.axvline(150, color="grey", ls="--", lw=0.8)
    ax.set_ylim(0, 140)
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("wall stress [Pa]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "dem_servo.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
