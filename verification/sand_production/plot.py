#!/usr/bin/env python3
"""plot.py <results_dir> <out_dir>: sand production (paper §4.2) for the report.

ci/report.py runs this for both cases of this folder, out_dir being img/<case>:
- sand_production (fast): the coarse run's preparation and spin-up from its monitors (the
  consolidation's kinetic/elastic and unbalanced ratios against their PFC thresholds, the held
  spin-up's superficial mass flux settling, the Mach number over the run);
- sand_production_study (slow): the study's figures as study.py drew them (Figs. 10-13 and the
  seed ensemble's Fig. 11), copied from its output folder.
"""
import glob
import os
import shutil
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import read_csv as read, save  # noqa: E402  (sets the Agg backend)

import matplotlib.pyplot as plt  # noqa: E402


def fast(results, out):
    path = os.path.join(results, "sand_production", "coarse", "monitors.csv")
    if not os.path.exists(path):
        return
    m = read(path)
    t, stage = m["time_s"], m["stage"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 3.6))
    prep = [i for i, s in enumerate(stage) if s < 2]
    ax = axes[0]
    ax.semilogy([t[i] for i in prep], [max(m["kinetic_over_elastic"][i], 1e-16) for i in prep], label="K / E")
    ax.semilogy([t[i] for i in prep], [max(m["unbalanced_ratio"][i], 1e-16) for i in prep],
                label="mean unbalanced / mean contact force")
    ax.axhline(1e-4, color="C0", ls=":", lw=0.8)
    ax.axhline(1e-3, color="C1", ls=":", lw=0.8)
    ax.set_xlabel("time [s]")
    ax.set_title("preparation (fluid frozen): PFC criteria, thresholds dotted", fontsize=9)
    ax.legend(fontsize=7)
    spin = [i for i, s in enumerate(stage) if s == 2]
    ax = axes[1]
    if spin:
        ax.plot([t[i] for i in spin], [m["fluid_flux_x_kg_m2_s"][i] for i in spin])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("superficial mass flux q [kg/(m² s)]")
    ax.set_title("held spin-up: q settles within 1 % over its window", fontsize=9)
    ax = axes[2]
    mach = m.get("fluid_max_mach_steps", m["fluid_max_mach"])
    ax.semilogy(t, [max(v, 1e-12) for v in mach], label="max fluid Mach (every step since the last row)")
    ax.axhline(0.1, color="k", ls=":", lw=0.8, label="finding 6's 0.1")
    for k, name in ((1, "excavation"), (2, "spin-up"), (3, "loading")):
        first = next((i for i, s in enumerate(stage) if s >= k), None)
        if first is not None:
            ax.axvline(t[first], color="0.6", lw=0.6)
            ax.text(t[first], 0.2, " " + name, fontsize=6, rotation=90, va="top")
    ax.set_xlabel("time [s]")
    ax.set_title("the whole run: Mach number (0 while the fluid is frozen)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    save(fig, os.path.join(out, "sand_coarse_preparation.png"))


def study(results, out):
    for png in sorted(glob.glob(os.path.join(results, "sand_production_study", "coarse", "*.png"))):
        shutil.copy(png, os.path.join(out, os.path.basename(png)))


def main():
    results, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    if os.path.basename(os.path.normpath(out)) == "sand_production_study":
        study(results, out)
    else:
        fast(results, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
