#!/usr/bin/env python3
"""Stability map: largest stable lid Mach number against τ, BGK, TRT and MRT, the measured run (if
the slow study ran) and the stored map compiled into the library.
Usage: plot.py <results_dir> <out_dir>"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import read_csv as read, save  # noqa: E402  (sets the Agg backend)

import matplotlib.pyplot as plt

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    results, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    stored = os.path.join(ROOT, "reference-data", "lbm_stability", "stability_map.csv")
    if os.path.exists(stored):
        s = read(stored)
        ax.plot(s["tau"], s["max_mach_bgk"], "o-", color="C0", label="BGK (stored map)")
        ax.plot(s["tau"], s["max_mach_trt"], "s-", color="C1", label="TRT Λ = 3/16 (stored map)")
        if "max_mach_mrt" in s:
            ax.plot(s["tau"], s["max_mach_mrt"], "^-", color="C2", label="MRT, default rates (stored map)")
    p = os.path.join(results, "lbm_stability", "stability_map.csv")
    if os.path.exists(p):
        s = read(p)
        ax.plot(s["tau"], s["max_mach_bgk"], "x", color="C0", ms=8, label="BGK (this run)")
        ax.plot(s["tau"], s["max_mach_trt"], "+", color="C1", ms=8, label="TRT (this run)")
        if "max_mach_mrt" in s:
            ax.plot(s["tau"], s["max_mach_mrt"], "1", color="C2", ms=9, label="MRT (this run)")
    ax.axhline(0.1, color="r", ls=":", lw=0.8, label="SPEC.md §2 Mach limit 0.1")
    ax.set_xscale("log")
    ax.set_xlabel("τ (log scale of τ)")
    ax.set_ylabel("largest stable lid Mach number")
    ax.set_title("lid-driven cavity 32², stability map")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, os.path.join(out, "lbm_stability_map.png"))


if __name__ == "__main__":
    main()
