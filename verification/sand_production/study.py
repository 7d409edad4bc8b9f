#!/usr/bin/python3
"""Sand-production study (issue 10 items 3-4; paper section 4.2, Figs. 10-13; SPEC.md section 3).

One command runs the paper's seven distinct runs on one of the case's scenes: three bond
strengths at dp/dx = 2.86 Pa/m, and 0.286 and 0.572 Pa/m for the weakest and the 0.078 N
strength; in parallel (--jobs), each `nice -n 5 lbdem run --threads 1`, with a progress line
per run and a summary per run. Then the figures (Fig. 11 cumulative breaks against strain for
the three strengths, Fig. 13 the three flow rates per strength, Fig. 10/12 states from the VTK
output) and the findings checks 1-6 of the issue, written to findings.json and findings.md,
each met or not.

The bond strengths: SPEC.md section 3 lists Rn = Rt in {0.0078, 0.039, 0.078} N for the paper's
biaxial test (section 4.1, Table 1) and names 0.0078 N and 0.078 N for the sand-production
findings; the third sand strength is taken from the same set (0.039 N; --strengths changes it).

Time step (--dt): `paper` keeps the scene's delta t (the paper's dx/dt at every resolution);
`small` divides it by 6.4 at the same dx (tau' = 1/2 + (tau - 1/2)/6.4), the choice of
sand_full_small_dt.json (2.5e-5 s at full resolution: the lattice sound speed for the grains'
bond-failure bursts, reference-data/sand_production/findings.md section 3); `divN` divides it
by N (e.g. div2: tau' = 1/2 + (tau - 1/2)/2); `both` runs each run with small and paper. The
default is div32 with MRT (coarse: 2e-5 s, tau = 0.50390625, where lbdem check's stability map
admits Mach 0.12): measured to hold every coarse run below Mach 0.1 through the bursts
(0.047-0.096 over the seven runs, findings.md session 13; from the same preparation div4 reached
0.35-0.6; div24 peaked at 0.116 from session 12's 111 Pa preparation, not run since), with
coupling.force_averaging 2 (the mean of two steps' fluid force; --force-averaging): near
tau = 1/2 the period-2 force mode of coupling/coupler.hpp grows in the closing pores
(findings.md session 5). The scene's mach_limit is raised to --mach-limit (default 0.3, so the
runtime bound is 0.6) so that a run through the bursts finishes and its maximum Mach is
reported against finding 6's 0.1, not cut short.

Usage: study.py [--resolution coarse|medium|full] [--dt div32|small|paper|divN|both] [--jobs 2]
                [--force-averaging 1|2] [--collision bgk|trt|mrt]
                [--strain 0.03] [--out DIR] [--lbdem PATH] [--runs ID,...]
                [--threads 1] [--monitor-interval 0] [--seeds N] [--jitter 1e-4]

Seeds (--seeds N): every run again for seeds 1..N through ci/ensemble.py, the biaxial ensembles'
driver, with every radius shrunk by up to --jitter (seeds.py). Finding 5 is then decided on the
flow-rate spread within each seed (the same sample at the three flow rates), against its
seed-to-seed scatter; findings 1, 2 and 4 are reported per seed and on the seed means.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import re
import subprocess
import sys
import threading
import time

import seeds

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENES = {r: os.path.join(HERE, "scenes", f"sand_{r}.json") for r in ("coarse", "medium", "full")}
SMALL_DT_FACTOR = 1.6e-4 / 2.5e-5  # sand_full_small_dt: the paper's 1.6e-4 s over 2.5e-5 s
LOADING_STAGE = 3  # consolidation, excavation, spin_up, loading
STATE_STRAIN = 0.024  # finding 4 and Fig. 12


def run_list(strengths, gradients):
    """The seven distinct runs: every strength at the largest gradient; the other gradients for
    the weakest and the 0.078 N (second-listed, the paper's two) strengths."""
    weak, mid = strengths[0], strengths[-1] if len(strengths) < 3 else strengths[2]
    runs = []
    for s in strengths:
        runs.append((s, gradients[-1]))
    for s in (weak, mid):
        for g in gradients[:-1]:
            runs.append((s, g))
    return runs


def run_id(strength, gradient, dt_mode):
    return f"R{strength:g}N_dp{gradient:g}_{dt_mode}".replace(".", "p")


def read_monitors(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        return {}
    head = rows[0]
    cols = {h: [] for h in head}
    for r in rows[1:]:
        if len(r) != len(head):
            continue
        for h, v in zip(head, r):
            try:
                cols[h].append(float(v) if v != "" else math.nan)
            except ValueError:
                cols[h].append(math.nan)
    return cols


def loading_rows(m):
    return [i for i, s in enumerate(m.get("stage", [])) if s >= LOADING_STAGE]


def value_at_strain(m, key, strain):
    """The monitor `key` at the first loading row whose axial strain reaches `strain` (None when
    the run did not reach it)."""
    for i in loading_rows(m):
        if m["axial_strain"][i] >= strain:
            return m[key][i]
    return None


def summarise(m):
    rows = loading_rows(m)
    s = {"rows": len(m.get("step", []))}
    if not rows:
        return s
    b0 = m["breaks_total"][rows[0]]
    s["breaks_at_loading_start"] = b0
    first = next((i for i in rows if m["breaks_total"][i] > b0), None)
    s["first_break_strain"] = m["axial_strain"][first] if first is not None else None
    s["strain_reached"] = m["axial_strain"][rows[-1]]
    s["breaks_end"] = m["breaks_total"][rows[-1]]
    s["breaks_at_0.024"] = value_at_strain(m, "breaks_total", STATE_STRAIN)
    s["produced_end"] = m["produced_grains"][rows[-1]]
    s["produced_at_0.024"] = value_at_strain(m, "produced_grains", STATE_STRAIN)
    # fluid_max_mach_steps: the largest Mach of every step since the previous row, so that rows
    # at an interval miss no peak (a column since session 13; older runs have the row's own).
    mach = m.get("fluid_max_mach_steps", m["fluid_max_mach"])
    s["max_mach_run"] = max(mach)
    s["max_mach_loading"] = max(mach[i] for i in rows)
    s["max_grain_speed_loading"] = max(m["max_particle_speed_m_s"][i] for i in rows)
    st = m["stage"]
    spin = [i for i, v in enumerate(st) if v == 2]
    mass = m["fluid_mass_lattice"]
    def drift(i0, i1):
        steps = m["step"][i1] - m["step"][i0]
        return abs(mass[i1] - mass[i0]) / mass[i0] * 1000.0 / steps if steps > 0 else None
    if len(spin) > 2:
        s["mass_drift_per_1000_spin_up"] = drift(spin[1], spin[-1])
    s["mass_change_per_1000_loading"] = drift(rows[0], rows[-1])
    # The monitors' mass ledger (rows every step): the fluid steps' own change, with what the
    # covers and uncovers moved counted apart (issue 10 verification 6).
    if "fluid_mass_stepped_lattice" in m:
        def stepped(idx):
            return abs(sum(m["fluid_mass_stepped_lattice"][i] for i in idx)) / mass[idx[0]] * 1000.0 / len(idx)
        if len(spin) > 2:
            s["mass_stepped_per_1000_spin_up"] = stepped(spin[1:])
        s["mass_stepped_per_1000_loading"] = stepped(rows)
    s["prep_steps"] = m["step"][rows[0]]
    return s


def launch(lbdem, scene, out, sets, log, threads=1):
    cmd = ["nice", "-n", "5", lbdem, "run", scene, "--out", out, "--overwrite", "--threads", str(threads),
           "--no-progress"]
    for k in sets:
        cmd += ["--set", k]
    with open(log, "w") as f:
        f.write(" ".join(cmd) + "\n")
        f.flush()
        t0 = time.time()
        rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT,
                             env=dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="PASSIVE"))
    return rc, time.time() - t0


def last_row(path):
    """The header and last complete row of a growing CSV (progress)."""
    try:
        with open(path, "rb") as f:
            head = f.readline().decode().strip().split(",")
            f.seek(0, 2)
            size = f.tell()
            f.seek(max(0, size - 65536))
            lines = f.read().decode(errors="replace").strip().split("\n")
        row = lines[-1].split(",")
        return dict(zip(head, row)) if len(row) == len(head) else None
    except (OSError, IndexError):
        return None


def progress(runs, done, stop):
    while not stop.wait(15.0):
        parts = []
        for rid, out in runs:
            if rid in done:
                parts.append(f"{rid}: done")
                continue
            r = last_row(os.path.join(out, "monitors.csv"))
            try:
                parts.append(f"{rid}: stage {r.get('stage')} eps {float(r.get('axial_strain', 0)):.4f} "
                             f"breaks {r.get('breaks_total')} Ma {float(r.get('fluid_max_mach', 0)):.3g}")
            except (TypeError, ValueError, AttributeError):
                parts.append(f"{rid}: starting")
        print(time.strftime("%H:%M:%S"), " | ".join(parts), flush=True)


# ---------------------------------------------------------------- findings (issue 10, 1-6)

def staged_growth(m, window=0.0005, k=3.0):
    """Finding 3's measure: the loading's breaks in strain windows of `window`; a burst is a
    window whose breaks exceed k x the median window (at least 1 break), a stage a maximal run of
    burst windows; staged growth = at least two bursts separated by a window at or below the
    median (a plateau)."""
    rows = loading_rows(m)
    if not rows:
        return None
    eps = [m["axial_strain"][i] for i in rows]
    br = [m["breaks_total"][i] for i in rows]
    n = int(eps[-1] / window)
    counts = []
    for w in range(n):
        lo, hi = w * window, (w + 1) * window
        inside = [b for e, b in zip(eps, br) if lo <= e < hi]
        before = [b for e, b in zip(eps, br) if e < lo]
        start = before[-1] if before else br[0]
        counts.append((inside[-1] if inside else start) - start)
    if not counts:
        return None
    med = sorted(counts)[len(counts) // 2]
    bar = k * max(med, 1.0)
    bursts, in_burst, plateau_since = 0, False, True
    for c in counts:
        if c > bar:
            if not in_burst and plateau_since:
                bursts += 1
            in_burst, plateau_since = True, False
        else:
            in_burst = False
            if c <= med:
                plateau_since = True
    return {"windows": len(counts), "median": med, "burst_threshold": bar, "bursts": bursts,
            "max_window": max(counts), "window_strain": window, "k": k}


def findings(results, strengths, gradients, dt_mode):
    """Findings 1-6 on the runs of one dt mode. Each: met (True/False) or None (not evaluable)."""
    R = {(r["strength"], r["gradient"]): r for r in results if r["dt"] == dt_mode and r.get("summary")}
    g_hi = gradients[-1]
    weak, strong_mid = strengths[0], strengths[2] if len(strengths) >= 3 else strengths[-1]
    f = {}
    # 1. critical strain of the first break rises with bond strength
    crit = [R.get((s, g_hi), {}).get("summary", {}).get("first_break_strain") for s in strengths]
    ok = all(c is not None for c in crit)
    f["1_critical_strain_rises"] = {
        "met": (all(a < b for a, b in zip(crit, crit[1:])) if ok else None),
        "first_break_strain": dict(zip(map(str, strengths), crit))}
    # 2. at equal strain the cumulative breaks fall with bond strength (single runs: inversions)
    ms = [R.get((s, g_hi), {}).get("m") for s in strengths]
    if all(ms):
        top = min(max(m["axial_strain"][i] for i in loading_rows(m)) for m in ms)
        grid = [0.001 * k for k in range(1, int(top / 0.001) + 1)]
        inv, ties, inv_total = 0, 0, 0
        for e in grid:
            total = [value_at_strain(m, "breaks_total", e) for m in ms]
            b = [t - m["breaks_total"][loading_rows(m)[0]] for t, m in zip(total, ms)]
            inv += sum(1 for x, y in zip(b, b[1:]) if x < y)
            ties += sum(1 for x, y in zip(b, b[1:]) if x == y and x > 0)
            inv_total += sum(1 for x, y in zip(total, total[1:]) if x < y)
        # Counted from the loading's start (the figure's curves); with the preparation's breaks
        # (the excavation breaks most weak bonds, findings.md session 3) as well.
        f["2_breaks_fall_with_strength"] = {"met": inv == 0 and len(grid) > 0, "strains": len(grid),
                                            "inversions": inv, "ties_above_zero": ties,
                                            "inversions_with_preparation_breaks": inv_total,
                                            "note": "single runs, no seed ensemble"}
    else:
        f["2_breaks_fall_with_strength"] = {"met": None}
    # 3. staged growth
    st = {str(s): staged_growth(R[(s, g_hi)]["m"]) for s in strengths if (s, g_hi) in R}
    f["3_staged_growth"] = {"met": (all(v and v["bursts"] >= 2 for v in st.values()) if st else None),
                            "per_strength": st}
    # 4. at 0.024 and 2.86: weak keeps producing, 0.078 N stable
    w, s78 = R.get((weak, g_hi)), R.get((strong_mid, g_hi))
    if w and s78 and w["summary"].get("produced_at_0.024") is not None and \
            s78["summary"].get("produced_at_0.024") is not None:
        pw, pw_end = w["summary"]["produced_at_0.024"], w["summary"]["produced_end"]
        ps = s78["summary"]["produced_at_0.024"]
        f["4_weak_produces_strong_stable"] = {"met": pw > 0 and pw_end > pw and ps == 0,
                                              "weak_produced_at_0.024": pw, "weak_produced_end": pw_end,
                                              "strong_produced_at_0.024": ps}
    else:
        f["4_weak_produces_strong_stable"] = {"met": None, "note": "strain 0.024 not reached"}
    # 5. the spread across flow rates is larger for the weak sample
    spread = {}
    for s in (weak, strong_mid):
        ms5 = [R.get((s, g), {}).get("m") for g in gradients]
        if not all(ms5):
            continue
        top = min(max(m["axial_strain"][i] for i in loading_rows(m)) for m in ms5)
        e = min(STATE_STRAIN, top)
        b = [value_at_strain(m, "breaks_total", e) - m["breaks_total"][loading_rows(m)[0]] for m in ms5]
        mean = sum(b) / len(b)
        spread[str(s)] = {"strain": e, "breaks": b, "spread": (max(b) - min(b)), "relative":
                          (max(b) - min(b)) / mean if mean > 0 else None}
    f["5_flow_rate_spread"] = {"met": (spread[str(weak)]["spread"] > spread[str(strong_mid)]["spread"]
                                       if len(spread) == 2 else None), "per_strength": spread}
    # 6. Mach below 0.1 throughout; fluid mass (reported); resolutions (needs several studies)
    mach = {r["id"]: r["summary"].get("max_mach_run") for r in R.values()}
    f["6_mach_below_0.1"] = {"met": (all(v is not None and v < 0.1 for v in mach.values()) if mach else None),
                             "max_mach": mach}
    # With the ledger (covers and uncovers counted apart): the fluid steps' own change; without
    # it, the whole change of the fluid mass.
    def mass_of(sm, stage):
        v = sm.get(f"mass_stepped_per_1000_{stage}")
        return v if v is not None else sm.get("mass_drift_per_1000_spin_up" if stage == "spin_up"
                                              else "mass_change_per_1000_loading")
    mass = {r["id"]: {"spin_up": mass_of(r["summary"], "spin_up"), "loading": mass_of(r["summary"], "loading"),
                      "ledger": "mass_stepped_per_1000_loading" in r["summary"]} for r in R.values()}
    # Without the ledger (rows at an interval: `lbdem run` keeps it only with a row every step,
    # its figures being per step) the loading's change is the mapping's covers and uncovers as
    # well, which move mass by design: not a conservation figure, so not evaluated.
    ledger = all(v["ledger"] for v in mass.values())
    f["6_fluid_mass_1e-10_per_1000"] = {
        "met": (all(v["spin_up"] is not None and v["spin_up"] <= 1e-10 and v["loading"] is not None and
                    v["loading"] <= 1e-10 for v in mass.values()) if mass and ledger else None), "per_run": mass}
    if mass and not ledger:
        f["6_fluid_mass_1e-10_per_1000"]["note"] = (
            "no mass ledger (rows at --monitor-interval > 0): the loading figure includes what the "
            "covers and uncovers moved; the spin-up's is conservation (no body moves)")
    f["6_resolutions_agree"] = {"met": None, "note": "one resolution per study: run the study at "
                                "each resolution and compare findings 1, 2 and 4"}
    return f


# ---------------------------------------------------------------- figures

def vtk_arrays(path, names):
    text = open(path).read()
    out = {}
    for n in names:
        mt = re.search(r'<DataArray[^>]*Name="%s"[^>]*>(.*?)</DataArray>' % re.escape(n), text, re.S)
        if mt:
            out[n] = [float(x) for x in mt.group(1).split()]
    head = re.search(r'<ImageData[^>]*>', text)
    if head:
        h = head.group(0)
        out["_extent"] = [int(x) for x in re.search(r'WholeExtent="([^"]*)"', h).group(1).split()]
        out["_origin"] = [float(x) for x in re.search(r'Origin="([^"]*)"', h).group(1).split()]
        out["_spacing"] = [float(x) for x in re.search(r'Spacing="([^"]*)"', h).group(1).split()]
    return out


def snapshot_near(out, m, strain, kind):
    """The VTK file of `kind` whose step is nearest the loading row at `strain`."""
    rows = loading_rows(m)
    if not rows:
        return None, None
    # not reached: the last state (the title gives the strain shown)
    target = next((m["step"][i] for i in rows if m["axial_strain"][i] >= strain), m["step"][rows[-1]])
    files = [f for f in os.listdir(out) if f.startswith(kind + "_") and f[-4:] in (".vtp", ".vti")]
    if not files:
        return None, None
    best = min(files, key=lambda f: abs(int(re.search(r"(\d+)", f[len(kind):]).group(1)) - target))
    step = int(re.search(r"(\d+)", best[len(kind):]).group(1))
    i = min(range(len(m["step"])), key=lambda k: abs(m["step"][k] - step))
    return os.path.join(out, best), m["axial_strain"][i]


def draw_state(ax, out, m, strain, title):
    import numpy as np
    pv, eps = snapshot_near(out, m, strain, "particles")
    fv, _ = snapshot_near(out, m, strain, "fluid")
    if fv:
        a = vtk_arrays(fv, ["velocity_m_s"])
        u = a.get("velocity_m_s")
        if u and "_extent" in a:
            e, o, d = a["_extent"], a["_origin"], a["_spacing"]
            nx, ny = e[1] - e[0] + 1, e[3] - e[2] + 1
            comp = len(u) // (nx * ny)
            uu = np.array(u).reshape(ny, nx, comp)
            speed = np.hypot(uu[..., 0], uu[..., 1])
            im = ax.imshow(speed, origin="lower", cmap="Blues",
                           extent=[o[0], o[0] + nx * d[0], o[1], o[1] + ny * d[1]])
            ax.figure.colorbar(im, ax=ax, shrink=0.6, label="fluid speed [m/s]")
    if pv:
        a = vtk_arrays(pv, ["points", "radius_m", "broken_bonds"])
        p = np.array(a["points"]).reshape(-1, 3)
        from matplotlib.collections import PatchCollection
        from matplotlib.patches import Circle
        circles = [Circle((x, y), r) for (x, y, _), r in zip(p, a["radius_m"])]
        pc = PatchCollection(circles, cmap="YlOrRd", edgecolor="k", linewidth=0.2, alpha=0.85)
        pc.set_array(np.array(a["broken_bonds"]))
        pc.set_clim(0, 6)
        ax.add_collection(pc)
        ax.figure.colorbar(pc, ax=ax, shrink=0.6, label="broken bonds per grain")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_title(f"{title}, eps = {eps:.4f}" if eps is not None else title, fontsize=8)


def figures(results, strengths, gradients, dt_mode, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    R = {(r["strength"], r["gradient"]): r for r in results if r["dt"] == dt_mode and r.get("m")}
    g_hi = gradients[-1]
    made = []
    def curve(ax, r, label):
        m = r["m"]
        rows = loading_rows(m)
        b0 = m["breaks_total"][rows[0]]
        ax.plot([m["axial_strain"][i] for i in rows], [m["breaks_total"][i] - b0 for i in rows], label=label)
    def breaks_panel(ax, curves, title):  # cumulative breaks against strain, one curve per run
        for key, label in curves:
            if key in R:
                curve(ax, R[key], label)
        ax.set_xlabel("axial strain")
        ax.set_ylabel("cumulative breaks")
        ax.set_title(f"{title} ({dt_mode} dt)", fontsize=9)
        ax.legend(fontsize=7)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    breaks_panel(ax, [((s, g_hi), f"Rn = Rt = {s:g} N") for s in strengths], f"Fig. 11: dp/dx = {g_hi:g} Pa/m")
    fig.tight_layout()
    name = os.path.join(outdir, f"fig11_breaks_vs_strain_{dt_mode}.png")
    fig.savefig(name, dpi=120)
    plt.close(fig)
    made.append(name)
    weak, mid = strengths[0], strengths[2] if len(strengths) >= 3 else strengths[-1]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    for ax, s in zip(axes, (weak, mid)):
        breaks_panel(ax, [((s, g), f"dp/dx = {g:g} Pa/m") for g in gradients], f"Fig. 13: Rn = {s:g} N")
    fig.tight_layout()
    name = os.path.join(outdir, f"fig13_flow_rates_{dt_mode}.png")
    fig.savefig(name, dpi=120)
    plt.close(fig)
    made.append(name)
    if (mid, g_hi) in R:
        fig, axes = plt.subplots(1, 4, figsize=(16, 4))
        for ax, e in zip(axes, (0.006, 0.012, 0.018, STATE_STRAIN)):
            draw_state(ax, R[(mid, g_hi)]["out"], R[(mid, g_hi)]["m"], e, f"Fig. 10: {mid:g} N")
        fig.tight_layout()
        name = os.path.join(outdir, f"fig10_states_{mid:g}N_{dt_mode}.png")
        fig.savefig(name, dpi=110)
        plt.close(fig)
        made.append(name)
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    for ax, s in zip(axes, (weak, mid)):
        if (s, g_hi) in R:
            draw_state(ax, R[(s, g_hi)]["out"], R[(s, g_hi)]["m"], STATE_STRAIN, f"Fig. 12: {s:g} N")
    fig.tight_layout()
    name = os.path.join(outdir, f"fig12_states_{dt_mode}.png")
    fig.savefig(name, dpi=110)
    plt.close(fig)
    made.append(name)
    return made


def markdown(report):
    lines = [f"# Sand-production study ({report['resolution']}, strain {report['strain']})", "",
             f"Command: `{report['command']}`", f"Load average before / after: {report['load_before']} / "
             f"{report['load_after']}; wall time {report['wall_time_s']:.0f} s on {report['jobs']} jobs.", "",
             "| run | dt | Rn [N] | dp/dx [Pa/m] | exit | wall [s] | first break eps | breaks @0.024 | "
             "breaks end | produced @0.024 | produced end | eps reached | max Mach | mass/1000 loading | "
             "fluid steps' mass/1000 loading |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    def fmt(v, f="{:.4g}"):
        return "–" if v is None else f.format(v)
    for r in report["runs"]:
        s = r.get("summary", {})
        lines.append(f"| {r['id']} | {r['dt']} | {r['strength']:g} | {r['gradient']:g} | "
                     f"{'not run' if r['exit_code'] is None else r['exit_code']} | "
                     f"{fmt(r['wall_s'], '{:.0f}')} | {fmt(s.get('first_break_strain'))} | {fmt(s.get('breaks_at_0.024'))} | "
                     f"{fmt(s.get('breaks_end'))} | {fmt(s.get('produced_at_0.024'))} | {fmt(s.get('produced_end'))} | "
                     f"{fmt(s.get('strain_reached'))} | {fmt(s.get('max_mach_run'))} | "
                     f"{fmt(s.get('mass_change_per_1000_loading'))} | {fmt(s.get('mass_stepped_per_1000_loading'))} |")
    for mode, f in report["findings"].items():
        lines += ["", f"## Findings, {mode} dt", "", "| finding | met | detail |", "|---|---|---|"]
        for k, v in f.items():
            met = {True: "met", False: "**not met**", None: "not evaluated"}[v.get("met")]
            detail = json.dumps({a: b for a, b in v.items() if a != "met"})
            lines.append(f"| {k} | {met} | {detail[:600]} |")
    for mode, f in report.get("seed_findings", {}).items():
        lines += ["", f"## Findings over the seeds {f.get('seeds')}, {mode} dt (seeds.py)", "",
                  "| run | seeds finished | first break eps (seed mean) | breaks @0.024 (mean) | produced @0.024 (mean) | max Mach |",
                  "|---|---|---|---|---|---|"]
        for rid, runs in report.get("seed_runs", {}).items():
            done = [e for e in runs if e.get("summary")]
            def avg(key):
                v = [e["summary"].get(key) for e in done if e["summary"].get(key) is not None]
                return f"{sum(v) / len(v):.4g}" if v else "–"
            mach = [e["summary"].get("max_mach_run") for e in done if e["summary"].get("max_mach_run") is not None]
            lines.append(f"| {rid} | {len(done)}/{len(runs)} | {avg('first_break_strain')} | {avg('breaks_at_0.024')} | "
                         f"{avg('produced_at_0.024')} | {max(mach) if mach else '–'} |")
        lines += ["", "| finding | met | detail |", "|---|---|---|"]
        for k, v in f.items():
            if k == "seeds":
                continue
            met = {True: "met", False: "**not met**", None: "not evaluated"}[v.get("met")]
            lines.append(f"| {k} | {met} | {json.dumps({a: b for a, b in v.items() if a != 'met'})[:900]} |")
    lines += ["", "Figures: " + ", ".join(os.path.basename(x) for x in report["figures"])]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--resolution", default="coarse", choices=sorted(SCENES))
    ap.add_argument("--dt", default="div32", help="small, paper, divN (delta t / N) or both (small and paper)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--strain", type=float, default=0.03)
    ap.add_argument("--strengths", default="0.0078,0.039,0.078")
    ap.add_argument("--gradients", default="0.286,0.572,2.86")
    ap.add_argument("--mach-limit", type=float, default=0.3)
    ap.add_argument("--force-averaging", type=int, default=2, choices=[1, 2],
                    help="coupling.force_averaging of every run (default 2, the coupling's default too: the "
                    "period-2 force mode near tau = 1/2, coupling/coupler.hpp; findings.md session 5)")
    ap.add_argument("--collision", default="mrt", choices=["", "bgk", "trt", "mrt"],
                    help="fluid.collision.operator of every run ('' keeps the scene's, BGK; default mrt); MRT holds a higher "
                    "Mach number near tau = 1/2 (lbdem check's stability map), which a small --dt needs")
    ap.add_argument("--vtk-strain", type=float, default=0.003, help="VTK snapshots every this much strain")
    ap.add_argument("--runs", default="", help="comma-separated run ids (default: all)")
    ap.add_argument("--seeds", type=int, default=0,
                    help="also run every run for seeds 1..N through ci/ensemble.py (seeds.py: the statistical "
                    "findings 1, 2, 4 and 5 over the seeds; default 0: the unperturbed crystal alone)")
    ap.add_argument("--jitter", type=float, default=1e-4,
                    help="radius_jitter of the seed runs (every radius shrunk by up to this fraction, drawn "
                    "from /seed; default 1e-4, the seed check of study_coarse.md)")
    ap.add_argument("--threads", type=int, default=1,
                    help="OpenMP threads of each run (default 1: runs side by side, --jobs of them, use the "
                    "cores better than threads within a run; the full resolution on 2 cores: --jobs 1 --threads 2)")
    ap.add_argument("--monitor-interval", type=float, default=0.0,
                    help="/output/monitor_interval of every run in s (default 0: a row every step, as the "
                    "fast tier; the full resolution: 1e-3, since a row is a lattice pass; the fluid_max_mach_steps "
                    "column keeps every step's peak either way)")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "sand_study"))
    ap.add_argument("--lbdem", default=os.path.join(ROOT, "build", "solver", "lbdem"))
    ap.add_argument("--analyse-only", action="store_true",
                    help="no run: the findings and figures of the runs already in --out (a run without "
                    "monitors is reported as not run)")
    a = ap.parse_args()
    strengths = [float(x) for x in a.strengths.split(",")]
    gradients = sorted(float(x) for x in a.gradients.split(","))
    scene_path = SCENES[a.resolution]
    scene = json.load(open(scene_path))
    dt0, tau0 = scene["fluid"]["dt"], scene["fluid"]["tau"]
    v = scene["loading"][LOADING_STAGE]["walls"]["top"]["velocity"]
    height = scene["domain"]["size"][1]
    strain_rate = 2.0 * v / height  # both y walls move inward
    modes = ["small", "paper"] if a.dt == "both" else [a.dt]
    def divisor(mode):
        if mode == "small":
            return SMALL_DT_FACTOR
        if mode == "paper":
            return 1.0
        if re.fullmatch(r"div[0-9.]+", mode):
            return float(mode[3:])
        ap.error(f"--dt {mode}: expected small, paper, divN or both")
    for mode in modes:
        divisor(mode)
    os.makedirs(a.out, exist_ok=True)
    todo = []
    for mode in modes:
        dt = dt0 / divisor(mode)
        tau = 0.5 + (tau0 - 0.5) * dt / dt0  # the same dx = sqrt(3 nu dt / (tau - 1/2))
        for s, g in run_list(strengths, gradients):
            rid = run_id(s, g, mode)
            if a.runs and rid not in a.runs.split(","):
                continue
            sets = [f"bonds.normal_strength={s}", f"bonds.shear_strength={s}", f"fluid.pressure_gradient=[{g},0]",
                    f"/loading/{LOADING_STAGE}/axial_strain={a.strain}", f"fluid.mach_limit={a.mach_limit}",
                    f"fluid.dt={dt!r}", f"fluid.tau={tau!r}", f"/output/monitor_interval={a.monitor_interval!r}",
                    f"coupling.force_averaging={a.force_averaging}",
                    f"/output/vtk_interval={a.vtk_strain / strain_rate!r}"]
            if a.collision:
                sets.append(f"fluid.collision.operator={a.collision}")
            todo.append({"id": rid, "strength": s, "gradient": g, "dt": mode, "dt_s": dt, "tau": tau,
                         "out": os.path.join(a.out, rid), "sets": sets})
    print(f"{len(todo)} runs of {os.path.relpath(scene_path, ROOT)} on {a.jobs} jobs: " +
          ", ".join(t["id"] for t in todo), flush=True)
    load_before = os.getloadavg()[0]
    t0 = time.time()
    done, stop = set(), threading.Event()
    watcher = threading.Thread(target=progress, args=([(t["id"], t["out"]) for t in todo], done, stop), daemon=True)
    if not a.analyse_only:
        watcher.start()
    def one(t):
        if a.analyse_only:
            rc, wall = None, math.nan
            try:  # the run's own summary: exit status and wall time
                sm = json.load(open(os.path.join(t["out"], "summary.json")))
                st = sm.get("status")
                rc = {"numerical_failure": 3, "interrupted": 143, "io_failure": 1}.get(st, 0)
                wall = sm.get("wall_time_s", math.nan)
            except (OSError, ValueError):
                pass
        else:
            rc, wall = launch(a.lbdem, scene_path, t["out"], t["sets"], t["out"] + ".log", a.threads)
        t["exit_code"], t["wall_s"] = rc, wall
        mon = os.path.join(t["out"], "monitors.csv")
        if os.path.exists(mon) and rc is not None:
            t["m"] = read_monitors(mon)
            t["summary"] = summarise(t["m"])
        done.add(t["id"])
        s = t.get("summary", {})
        print(f"{t['id']}: exit {rc}, {wall:.0f} s, first break at eps {s.get('first_break_strain')}, "
              f"breaks {s.get('breaks_end')}, produced {s.get('produced_end')}, max Mach {s.get('max_mach_run')}",
              flush=True)
        return t
    with cf.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        results = list(ex.map(one, todo))
    stop.set()
    seeds_out = os.path.join(a.out, "seeds")
    if a.seeds > 0 and not a.analyse_only:
        seeds.run(todo, scene_path, seeds_out, a.seeds, a.jitter, a.jobs, a.lbdem)
    seed_runs = seeds.load(todo, seeds_out, sys.modules[__name__]) if a.seeds > 0 or a.analyse_only else {}
    report = {"resolution": a.resolution, "scene": os.path.relpath(scene_path, ROOT), "strain": a.strain,
              "strengths": strengths, "gradients": gradients, "jobs": a.jobs, "command": " ".join(sys.argv),
              "load_before": round(load_before, 2), "load_after": round(os.getloadavg()[0], 2),
              "wall_time_s": time.time() - t0, "findings": {}, "figures": [],
              "runs": [{k: v for k, v in r.items() if k != "m"} for r in results]}
    for mode in modes:
        report["findings"][mode] = findings(results, strengths, gradients, mode)
        mode_todo = [t for t in todo if t["dt"] == mode]
        if any(t["id"] in seed_runs for t in mode_todo):
            report["seed_findings"] = report.get("seed_findings", {})
            report["seed_findings"][mode] = seeds.findings(mode_todo, seed_runs, strengths, gradients,
                                                           sys.modules[__name__])
            report["seed_runs"] = {rid: [{k: v for k, v in e.items() if k != "m"} for e in runs]
                                   for rid, runs in seed_runs.items()}
            try:
                report["figures"].append(seeds.figure(mode_todo, seeds_out, strengths, gradients, mode, a.out))
            except Exception as e:
                print(f"seed figure ({mode}) failed: {e}", flush=True)
        try:
            report["figures"] += figures(results, strengths, gradients, mode, a.out)
        except Exception as e:  # a figure must not lose the findings
            print(f"figures ({mode}) failed: {e}", flush=True)
    with open(os.path.join(a.out, "findings.json"), "w") as f:
        json.dump(report, f, indent=1, default=str)
    with open(os.path.join(a.out, "findings.md"), "w") as f:
        f.write(markdown(report))
    print(markdown(report))
    return 0 if all(r["exit_code"] == 0 for r in results) else 1  # a run not run is a failure too


if __name__ == "__main__":
    sys.exit(main())
