"""Seed ensembles of the sand-production study (issue 10 item 4: "it uses the ensemble driver of
the biaxial issue where a finding is statistical"; findings 1, 2, 4 and 5).

The study's runs are run again for seeds 1..N through ci/ensemble.py, the biaxial ensembles'
driver (one variant per run, the run's --set list; every radius shrunk by up to --jitter, drawn
from /seed: scenes/README.md, radius_jitter). Each seed is one perturbed sample, the same sample
at every strength and flow rate, so a flow-rate or strength effect can be taken within a seed
(paired) and its seed-to-seed scatter is the noise it is judged against.

Finding 5 is decided on the paired spread: per seed, the largest minus the smallest loading
breaks at strain 0.024 (or the last strain the three runs reached) over the three flow rates; its mean over seeds for 0.0078 N against that
for 0.078 N, each with its standard error (std / sqrt(n), ddof = 1). "resolved" says whether the
two means differ by more than twice their combined standard error. Finding 2 on the seed means
of the loading breaks at every 0.001 of strain (inversions), with the smallest gap between
neighbouring strengths in combined standard errors. Findings 1 and 4 per seed (how many seeds
meet them).
"""
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ENSEMBLE = os.path.join(ROOT, "ci", "ensemble.py")
JITTER_PATH = "/solids/generators/0/radius_jitter"


def run(todo, scene_path, out, seeds, jitter, jobs, lbdem):
    """Runs every run of `todo` for seeds 1..seeds through ci/ensemble.py; its exit status."""
    cmd = [sys.executable, ENSEMBLE, scene_path, "--out", out, "--seeds", str(seeds), "--first-seed", "1",
           "--jobs", str(jobs), "--lbdem", lbdem, "--set", f"{JITTER_PATH}={jitter!r}"]
    for t in todo:
        cmd += ["--variant", t["id"] + "=" + ";".join(t["sets"])]
    print(f"seed ensemble: {len(todo)} runs x {seeds} seeds on {jobs} jobs (ci/ensemble.py), "
          f"radius_jitter {jitter:g}", flush=True)
    return subprocess.call(cmd)


def mean_se(values):
    v = [x for x in values if x is not None]
    if not v:
        return None, None, 0
    mean = sum(v) / len(v)
    if len(v) < 2:
        return mean, None, len(v)
    var = sum((x - mean) ** 2 for x in v) / (len(v) - 1)
    return mean, math.sqrt(var / len(v)), len(v)


def load(todo, out, study):
    """Per run id: the seeds' summaries, monitors and exit codes (ensemble.json's list)."""
    try:
        listed = json.load(open(os.path.join(out, "ensemble.json")))["runs"]
    except (OSError, ValueError, KeyError):
        return {}
    runs = {}
    for r in listed:
        mon = os.path.join(r["out"], "monitors.csv")
        entry = {"seed": r["seed"], "exit_code": r["exit_code"], "wall_s": r.get("wall_s")}
        if r["exit_code"] == 0 and os.path.exists(mon):
            entry["m"] = study.read_monitors(mon)
            entry["summary"] = study.summarise(entry["m"])
        runs.setdefault(r["variant"], []).append(entry)
    return runs


def loading_breaks(study, m, strain):
    v = study.value_at_strain(m, "breaks_total", strain)
    return None if v is None else v - m["breaks_total"][study.loading_rows(m)[0]]


def findings(todo, runs, strengths, gradients, study):
    """The statistical findings over the seeds (met True/False, None when not evaluable)."""
    ids = {(t["strength"], t["gradient"]): t["id"] for t in todo}
    g_hi = gradients[-1]
    weak, strong = strengths[0], strengths[2] if len(strengths) >= 3 else strengths[-1]
    seeds = sorted({e["seed"] for v in runs.values() for e in v})
    def seed_run(s, g, seed):
        return next((e for e in runs.get(ids.get((s, g)), []) if e["seed"] == seed and e.get("m")), None)
    f = {"seeds": seeds}
    # 1. per seed: the first break's strain rises with strength
    per = []
    for seed in seeds:
        c = [(seed_run(s, g_hi, seed) or {}).get("summary", {}).get("first_break_strain") for s in strengths]
        if all(x is not None for x in c):
            per.append(all(a < b for a, b in zip(c, c[1:])))
    crit = {str(s): mean_se([(seed_run(s, g_hi, k) or {}).get("summary", {}).get("first_break_strain")
                             for k in seeds])[:2] for s in strengths}
    f["1_critical_strain_rises_seeds"] = {"met": (all(per) if per else None), "seeds_met": sum(per),
                                          "seeds_evaluated": len(per), "first_break_mean_se": crit}
    # 2. seed means at equal strain fall with strength
    ms = {s: [e["m"] for e in runs.get(ids.get((s, g_hi)), []) if e.get("m")] for s in strengths}
    if all(ms.values()):
        top = min(max(m["axial_strain"][i] for i in study.loading_rows(m)) for v in ms.values() for m in v)
        grid = [0.001 * k for k in range(1, int(top / 0.001 + 1e-9) + 1)]
        inv, worst = 0, math.inf
        for e in grid:
            st = [mean_se([loading_breaks(study, m, e) for m in ms[s]]) for s in strengths]
            for (ma, sa, _), (mb, sb, _) in zip(st, st[1:]):
                inv += ma < mb
                if sa is not None and sb is not None and math.hypot(sa, sb) > 0:
                    worst = min(worst, (ma - mb) / math.hypot(sa, sb))
        f["2_breaks_fall_with_strength_seeds"] = {
            "met": inv == 0 and len(grid) > 0, "strains": len(grid), "inversions_of_means": inv,
            "smallest_gap_in_combined_se": (None if worst == math.inf else round(worst, 2)),
            "seeds_per_strength": {str(s): len(v) for s, v in ms.items()}}
    else:
        f["2_breaks_fall_with_strength_seeds"] = {"met": None}
    # 4. per seed: the weak sample produces and keeps producing, the strong one produces none
    per4 = []
    for seed in seeds:
        w, s = seed_run(weak, g_hi, seed), seed_run(strong, g_hi, seed)
        if w and s and w["summary"].get("produced_at_0.024") is not None and \
                s["summary"].get("produced_at_0.024") is not None:
            pw = w["summary"]["produced_at_0.024"]
            per4.append(pw > 0 and w["summary"]["produced_end"] > pw and s["summary"]["produced_at_0.024"] == 0)
    f["4_weak_produces_strong_stable_seeds"] = {"met": (all(per4) if per4 else None), "seeds_met": sum(per4),
                                                "seeds_evaluated": len(per4)}
    # 5. the paired flow-rate spread
    spread = {}
    for s in (weak, strong):
        paired, by_gradient = [], {str(g): [] for g in gradients}
        for seed in seeds:
            rs = [seed_run(s, g, seed) for g in gradients]
            if not all(rs):
                continue
            # At strain 0.024, or the last strain all three reached (as the single-run finding 5).
            e = min([study.STATE_STRAIN] + [max(r["m"]["axial_strain"][i] for i in study.loading_rows(r["m"]))
                                            for r in rs])
            b = [loading_breaks(study, r["m"], e) for r in rs]
            for g, x in zip(gradients, b):
                by_gradient[str(g)].append(x)
            if all(x is not None for x in b):
                paired.append(max(b) - min(b))
        m, se, n = mean_se(paired)
        spread[str(s)] = {"strain": e if paired else None, "paired_spread_mean": m, "paired_spread_se": se, "seeds": n, "paired_spreads": paired,
                          "breaks_mean_se_per_gradient": {g: mean_se(v)[:2] for g, v in by_gradient.items()}}
    w5, s5 = spread.get(str(weak), {}), spread.get(str(strong), {})
    met = resolved = None
    if w5.get("paired_spread_mean") is not None and s5.get("paired_spread_mean") is not None:
        met = w5["paired_spread_mean"] > s5["paired_spread_mean"]
        if w5["paired_spread_se"] is not None and s5["paired_spread_se"] is not None:
            resolved = abs(w5["paired_spread_mean"] - s5["paired_spread_mean"]) > \
                2.0 * math.hypot(w5["paired_spread_se"], s5["paired_spread_se"])
    f["5_flow_rate_spread_seeds"] = {"met": met, "difference_resolved_at_2_se": resolved, "per_strength": spread}
    return f


def figure(todo, out, strengths, gradients, dt_mode, outdir):
    """Fig. 11 as the seed ensemble: the mean loading breaks against strain with a band of one
    standard deviation, per strength (ci/ensemble.py's ensemble.csv)."""
    import csv
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ids = {(t["strength"], t["gradient"]): t["id"] for t in todo}
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for s in strengths:
        path = os.path.join(out, ids.get((s, gradients[-1]), "-"), "ensemble.csv")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            rows = list(csv.DictReader(f))
        x = [float(r["axial_strain"]) for r in rows]
        mean = [float(r["breaks_total_mean"]) for r in rows]
        std = [float(r["breaks_total_std"]) for r in rows]
        b0 = mean[0]
        line, = ax.plot(x, [v - b0 for v in mean], label=f"Rn = Rt = {s:g} N")
        ax.fill_between(x, [v - b0 - d for v, d in zip(mean, std)], [v - b0 + d for v, d in zip(mean, std)],
                        color=line.get_color(), alpha=0.25, linewidth=0)
    ax.set_xlabel("axial strain")
    ax.set_ylabel("cumulative breaks (seed mean ± std)")
    ax.set_title(f"Fig. 11, seed ensemble: dp/dx = {gradients[-1]:g} Pa/m ({dt_mode} dt)", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    name = os.path.join(outdir, f"fig11_breaks_vs_strain_seeds_{dt_mode}.png")
    fig.savefig(name, dpi=120)
    plt.close(fig)
    return name
