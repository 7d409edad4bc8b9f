#!/usr/bin/env python3
"""Coupling-scheme plots: the square-array drag error per scheme and cell against c, and the
vertical hydrodynamic force on a settling disc, psm against the non-shell scheme.
Usage: plot.py <results_dir> <out_dir>"""
import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import read_csv as read, save  # noqa: E402  (sets the Agg backend)

import matplotlib.pyplot as plt


def drag(results, out):
    """The square array's K error against c per scheme, one line per cell size (the 32- and
    64-node cells of the fast tier, the bounce-back schemes' 128-node cell of the slow tier)."""
    d = os.path.join(results, "coupling_schemes")
    files = sorted(glob.glob(os.path.join(d, "square_array_*.csv")))
    files = [p for p in files if "staircase" not in os.path.basename(p)]
    if not files:
        return
    fig, ax = plt.subplots(figsize=(5.5, 4))
    styles = {32: ":", 64: "-", 128: "--"}
    colours = {"bounce_back_non_shell": "tab:blue", "galilean_invariant": "tab:orange", "psm": "tab:green"}
    for p in files:
        name = os.path.basename(p)[len("square_array_"):-len(".csv")]
        scheme = name[len("fine_"):] if name.startswith("fine_") else name
        s = read(p)
        for n in sorted(set(s["cells"])):
            idx = [i for i in range(len(s["cells"])) if s["cells"][i] == n]
            ax.semilogy([s["solid_fraction"][i] for i in idx], [s["relative_error"][i] for i in idx],
                        styles.get(int(n), "-"), marker="o", ms=3, color=colours.get(scheme, "k"),
                        label=f"{scheme}, {int(n)} nodes")
    ax.axhline(0.03, color="r", ls=":", lw=0.8, label="3 % (finer cell, c ≤ 0.4)")
    ax.set_xlabel("solid fraction c")
    ax.set_ylabel("|K − K_SA| / K_SA")
    ax.set_title("Square cylinder array (Sangani & Acrivos 1982), per scheme and cell", fontsize=9)
    ax.legend(fontsize=6)
    save(fig, os.path.join(out, "coupling_schemes_drag.png"))


def settling(results, out):
    p = os.path.join(results, "coupling_schemes", "settling_force.csv")
    if not os.path.exists(p):
        return
    s = read(p)
    fig, ax = plt.subplots(figsize=(5.5, 3.5))
    ax.plot(s["step"], s["non_shell_fy_N"], lw=0.6, label="bounce_back_non_shell")
    ax.plot(s["step"], s["psm_fy_N"], lw=1.0, label="psm")
    ax.set_xlabel("LBM step")
    ax.set_ylabel("F_y on the disc [N]")
    ax.set_title("Settling disc (r = 6 δx): hydrodynamic force per step", fontsize=9)
    ax.legend(fontsize=7)
    save(fig, os.path.join(out, "coupling_schemes_settling_force.png"))


def main():
    results, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    drag(results, out)
    settling(results, out)


if __name__ == "__main__":
    main()
