#!/usr/bin/env python3
"""Accuracy against cost (issue 9 Verification 8): per figure (settling U_t, square-array K at
c = 0.2, DKT kissing time) the relative error of each scheme x resolution against its wall time
(top) and its fluid node updates (bottom, the cost without the machine's load), the Pareto front
over all schemes marked (no other configuration both cheaper and more accurate). Reads
<results>/accuracy_cost/table.csv: the slow case's, or the committed table that committed.py put
there (its first line, a comment, says which run it is).
Usage: plot.py <results_dir> <out_dir>"""
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
from plotting import save  # noqa: E402  (sets the Agg backend)

import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {"bounce_back_non_shell": ("o", "tab:blue"), "galilean_invariant": ("x", "tab:orange"),
           "psm": ("s", "tab:green"), "ladd_shell": ("^", "tab:red")}


def read(path):
    with open(path) as f:
        lines = f.readlines()
    origin = lines[0][1:].strip() if lines and lines[0].startswith("#") else ""
    rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
    return rows, origin


def front(points):
    """Indices of the Pareto-optimal (cost, error) points."""
    out = []
    for i, (c, e) in enumerate(points):
        if not any(c2 <= c and e2 <= e and (c2 < c or e2 < e) for j, (c2, e2) in enumerate(points) if j != i):
            out.append(i)
    return sorted(out, key=lambda i: points[i][0])


def main():
    results, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    path = os.path.join(results, "accuracy_cost", "table.csv")
    if not os.path.exists(path):
        return
    rows, origin = read(path)
    origin = "committed table reference-data/accuracy_cost/measured.csv" if origin else "this run"
    rows = [r for r in rows if r["finished"] == "1"]
    quantities = list(dict.fromkeys(r["quantity"] for r in rows))
    if not quantities:
        return
    fig, axes = plt.subplots(2, len(quantities), figsize=(4.2 * len(quantities), 7), squeeze=False)
    for col, q in enumerate(quantities):
        sel = [r for r in rows if r["quantity"] == q]
        for row, (key, xlabel) in enumerate((("wall_time_s", "wall time [s]"),
                                             ("fluid_node_updates", "fluid node updates"))):
            ax = axes[row][col]
            pts = [(float(r[key]), max(float(r["relative_error"]), 1e-6)) for r in sel]
            for r, (c, e) in zip(sel, pts):
                m, colour = MARKERS.get(r["scheme"], ("d", "k"))
                ax.loglog([c], [e], m, color=colour, label=r["scheme"])
                ax.annotate(r["resolution"], (c, e), fontsize=6, xytext=(3, 2), textcoords="offset points")
            f = front(pts)
            ax.loglog([pts[i][0] for i in f], [pts[i][1] for i in f], "r-", lw=0.8, label="Pareto front")
            handles, labels = ax.get_legend_handles_labels()
            unique = dict(zip(labels, handles))
            ax.legend(unique.values(), unique.keys(), fontsize=6)
            ax.set_xlabel(xlabel)
            ax.set_ylabel("relative error")
            ax.set_title(q, fontsize=8)
            ax.grid(True, which="both", alpha=0.3)
            ax.tick_params(which="minor", labelsize=5)
    fig.suptitle(f"Accuracy against cost per scheme (labels: resolution; {origin})", fontsize=8)
    save(fig, os.path.join(out, "accuracy_cost_pareto.png"))


if __name__ == "__main__":
    main()
