#!/usr/bin/env python3
"""Performance tracking and the performance page (issue 11 item 5).

Two commands, both reading the Google Benchmark JSON that ci/bench.sh writes (one file per
program, build/bench/bench_<name>.json) or any directory of such files (benchmarks/baseline/):

  perf_page.py record --bench-dir DIR --history benchmarks/history.jsonl \
                      --load-start "1.0 0.9 0.8" --load-end "1.2 1.0 0.9"
      appends one line to the history: git sha, date, CPU model, load averages at the start and
      the end of the run, and every tracked figure of every program (see tracked()).
      --from-context records an older run (git, date, load from the JSON's context instead).

  perf_page.py render [--bench-dir DIR] [--history FILE] [--out report]
      writes <out>/PERFORMANCE.md and the PNGs in <out>/performance/:
      - mlups_<precision>.png: MLUPS against lattice size for each variant (BM_LbmKernel), with the
        copy roofline of the same run and the kernel-shaped copy (BM_LbmLimits) on the same axes;
      - coupling.png: the coupled-step breakdown per scene, when bench_coupling.json exists;
      - dem_lammps.png: the DEM against LAMMPS, when benchmarks/lammps/run_side_by_side.sh wrote
        dem_vs_lammps.json into the bench directory;
      - history_*.png: each tracked figure over the commits of the history file.
      Without --bench-dir it reads build/bench when that holds bench_*.json, else
      benchmarks/baseline.

Tracked figures are the ratios that survive the shared machine's load because both terms come
from the same run: roofline_fraction, every counter ending in _fraction or _ratio, and every
counter named <a>_over_<b> (e.g. kernel_over_pattern), plus bench_coupling's
coupling_over_fluid_only = (mapping_ms + forces_ms) / fluid_only_ms and the DEM/LAMMPS ratio of
dem_vs_lammps.json. Absolute rates are not tracked.

bench_coupling (not written yet, issue 11 target 1) is read with these counters per benchmark,
each in ms per LBM step: fluid_ms, mapping_ms, forces_ms, dem_ms (the phases of a coupled step)
and fluid_only_ms (the fluid step of the same lattice without particles); the scene is the
benchmark's label, else its name. Any counter missing is drawn as 0 and named in the table.
"""
import argparse
import datetime
import glob
import json
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COUPLING_PHASES = ("fluid_ms", "mapping_ms", "forces_ms", "dem_ms")


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def short_name(b):
    """The benchmark's name without the Google Benchmark suffixes that carry no meaning here."""
    name = b.get("run_name", b["name"])
    return re.sub(r"/(iterations:\d+|manual_time|real_time)", "", name)


def args_of(name):
    """'BM_LbmKernel/n:256/threads:1/float:0' -> {'n': 256, 'threads': 1, 'float': 0}."""
    out = {}
    for part in name.split("/")[1:]:
        if ":" in part:
            k, v = part.split(":", 1)
            try:
                out[k] = int(v)
            except ValueError:
                out[k] = v
        elif part.isdigit():
            out.setdefault("threads", int(part))
    return out


def medians(data):
    """One entry per benchmark: the median aggregate when repetitions ran, else the median of the
    plain runs of the same name (numbers), the first value otherwise (labels)."""
    plain, agg = {}, {}
    for b in (data or {}).get("benchmarks", []):
        name = short_name(b)
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                agg[name] = b
        else:
            plain.setdefault(name, []).append(b)
    out = {}
    for name, runs in plain.items():
        m = {}
        for k in runs[0]:
            vals = [r[k] for r in runs if k in r]
            if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
                m[k] = statistics.median(vals)
            else:
                m[k] = vals[0]
        out[name] = m
    out.update(agg)
    return out


def is_tracked(counter):
    return (counter == "roofline_fraction" or counter.endswith("_fraction") or counter.endswith("_ratio")
            or "_over_" in counter)


def tracked(bench_dir):
    """{program:benchmark:counter: value} for every tracked counter of every bench_*.json."""
    figures = {}
    for path in sorted(glob.glob(os.path.join(bench_dir, "bench_*.json"))):
        prog = os.path.splitext(os.path.basename(path))[0]
        for name, b in medians(load(path)).items():
            for k, v in b.items():
                if is_tracked(k) and isinstance(v, (int, float)):
                    figures[f"{prog}:{name}:{k}"] = v
            # The coupling's own target (issue 11 target 1): mapping + forces over the fluid-only step.
            if prog == "bench_coupling" and b.get("fluid_only_ms") and "mapping_ms" in b:
                extra = float(b["mapping_ms"]) + float(b.get("forces_ms", 0.0))
                figures.setdefault(f"{prog}:{name}:coupling_over_fluid_only", extra / float(b["fluid_only_ms"]))
    side = load(os.path.join(bench_dir, "dem_vs_lammps.json"))
    for row in (side or {}).get("rows", []):
        figures[f"dem_vs_lammps:N:{row['n']}:lbdem_over_lammps_1core"] = row["ratio"]
    return figures


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def git_sha():
    try:
        return subprocess.check_output(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], text=True,
                                       stderr=subprocess.DEVNULL).strip()
    except Exception:
        return "unknown"


def record(args):
    figures = tracked(args.bench_dir)
    if not figures:
        print(f"perf_page: no tracked figures in {args.bench_dir}, nothing recorded", file=sys.stderr)
        return 1
    entry = {
        "git": git_sha(),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "load_start": [float(x) for x in args.load_start.split()],
        "load_end": [float(x) for x in args.load_end.split()],
        "filter": args.filter or None,
        "figures": figures,
    }
    if args.from_context:
        # An older run (e.g. benchmarks/baseline/): git, date and the start load average from the
        # JSON's own context; the end load average was not recorded then.
        ctx = {}
        for path in sorted(glob.glob(os.path.join(args.bench_dir, "bench_*.json"))):
            ctx = (load(path) or {}).get("context", {}) or ctx
            if ctx:
                break
        entry.update(git=ctx.get("git", "unknown"), date=ctx.get("date", "unknown"),
                     cores=ctx.get("num_cpus", entry["cores"]), load_start=ctx.get("load_avg", []),
                     load_end=None, source=os.path.relpath(os.path.abspath(args.bench_dir), ROOT))
    with open(args.history, "a") as f:
        f.write(json.dumps(entry, sort_keys=True) + "\n")
    print(f"perf_page: {len(figures)} figures appended to {args.history} (git {entry['git']})")
    return 0


def read_history(path):
    rows = []
    if path and os.path.exists(path):
        with open(path) as f:
            for line in f:
                line = line.strip()
                if line:
                    try:
                        rows.append(json.loads(line))
                    except ValueError:
                        pass
    return rows


# ---------------------------------------------------------------------------------------------
# The page


def plt_module():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt
    plt.close(fig)


def fmt(v, digits=3):
    return "–" if v is None else f"{v:.{digits}g}"


PRECISIONS = {0: "double", 1: "float", 2: "float-nearest"}


def kernel_section(kernel, img, out):
    """MLUPS against n per variant, roofline and kernel-shaped copy on the same axes."""
    lines = ["## LBM kernel: MLUPS against lattice size", ""]
    if not kernel:
        return lines + ["No bench_lbm_kernel.json in the bench directory.", ""]
    runs = [(args_of(n), b) for n, b in kernel.items()]
    k_runs = [(a, b) for a, b in runs if b.get("name", "").startswith("BM_LbmKernel/") and "MLUPS" in b]
    limits = [(a, b) for a, b in runs if b.get("name", "").startswith("BM_LbmLimits/")]
    plt = plt_module()
    threads = sorted({a.get("threads", 1) for a, _ in k_runs})
    lines += ["Solid lines: the kernel (`BM_LbmKernel`); dashed: the copy roofline measured in the "
              "same run (`roofline_mlups`, median over the variant's sizes); dotted: the kernel-shaped "
              "copy (`BM_LbmLimits` `pattern_mlups`: the same loop with a collision that does "
              "nothing). Absolute MLUPS drift with the host's bandwidth; the fractions below do not.", ""]
    for prec, pname in PRECISIONS.items():
        sel = [(a, b) for a, b in k_runs if a.get("float", 0) == prec]
        if not sel:
            continue
        fig, axes = plt.subplots(1, len(threads), figsize=(5.2 * len(threads), 3.8), squeeze=False)
        for ax, t in zip(axes[0], threads):
            variants = sorted({b.get("label", "") for a, b in sel if a.get("threads", 1) == t})
            roof = {}
            for v in variants:
                pts = sorted((a["n"], b["MLUPS"]) for a, b in sel if a.get("threads", 1) == t and b.get("label", "") == v)
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=v)
                for a, b in sel:
                    if a.get("threads", 1) == t and "roofline_mlups" in b and b.get("label", "") == v:
                        roof.setdefault(a["n"], []).append(b["roofline_mlups"])
            if roof:
                ns = sorted(roof)
                ax.plot(ns, [statistics.median(roof[n]) for n in ns], "k--", label="copy roofline")
            pat = sorted((a["n"], b["pattern_mlups"]) for a, b in limits
                         if a.get("threads", 1) == t and a.get("float", 0) == prec and "pattern_mlups" in b)
            if pat:
                ax.plot([p[0] for p in pat], [p[1] for p in pat], "s:", color="grey", label="kernel-shaped copy")
            ax.set_xscale("log", base=2)
            ax.set_xlabel("lattice size n (n × n)")
            ax.set_ylabel("MLUPS")
            ax.set_title(f"{pname}, {t} thread{'s' if t > 1 else ''}")
            ax.set_ylim(bottom=0)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=6)
        png = os.path.join(img, f"mlups_{pname}.png")
        save(fig, png)
        lines += [f"![{pname}]({os.path.relpath(png, out)})", ""]
    biggest = max((a["n"] for a, _ in k_runs), default=None)
    if biggest:
        lines += [f"### n = {biggest}", "", "| variant | threads | MLUPS | roofline MLUPS | roofline fraction |",
                  "|---|---|---|---|---|"]
        for a, b in sorted(k_runs, key=lambda x: (x[0].get("threads", 1), x[0].get("float", 0), x[1].get("label", ""))):
            if a["n"] == biggest:
                lines.append(f"| {b.get('label', '')} | {a.get('threads', 1)} | {fmt(b['MLUPS'])} | "
                             f"{fmt(b.get('roofline_mlups'))} | {fmt(b.get('roofline_fraction'))} |")
        lines.append("")
    if limits:
        lines += ["### Kernel against its kernel-shaped copy (`BM_LbmLimits`, same-run ratios)", "",
                  "| variant | n | threads | kernel / kernel-shaped copy | kernel-shaped copy / copy | roofline fraction |",
                  "|---|---|---|---|---|---|"]
        for a, b in sorted(limits, key=lambda x: (x[0].get("float", 0), x[0].get("n", 0), x[0].get("threads", 1))):
            lines.append(f"| {PRECISIONS.get(a.get('float', 0), '?')} BGK | {a.get('n')} | {a.get('threads', 1)} | "
                         f"{fmt(b.get('kernel_over_pattern'))} | {fmt(b.get('pattern_over_copy'))} | "
                         f"{fmt(b.get('roofline_fraction'))} |")
        lines.append("")
    solid = [(a, b) for a, b in runs if b.get("name", "").startswith("BM_LbmSolidCost/")]
    if solid:
        lines += ["### 50 %-solid against all-fluid (`BM_LbmSolidCost`)", "",
                  "| variant | threads | solid cost ratio | pattern cost ratio |", "|---|---|---|---|"]
        for a, b in solid:
            lines.append(f"| {b.get('label', '')} | {a.get('threads', 1)} | {fmt(b.get('solid_cost_ratio'))} | "
                         f"{fmt(b.get('pattern_cost_ratio'))} |")
        lines.append("")
    return lines


def coupling_section(coupling, img, out):
    lines = ["## Coupled step: where the time goes", ""]
    if not coupling:
        return lines + ["No bench_coupling.json in the bench directory (the benchmark of issue 11 target 1 "
                        "is not written yet). This section expects, per benchmark, the counters "
                        "`fluid_ms`, `mapping_ms`, `forces_ms`, `dem_ms` (ms per LBM step of each phase "
                        "of a coupled step) and `fluid_only_ms` (the fluid step of the same lattice "
                        "without particles).", ""]
    plt = plt_module()
    names = list(coupling)
    labels = [coupling[n].get("label") or n for n in names]
    fig, ax = plt.subplots(figsize=(max(5.0, 1.1 * len(names) + 2), 4.0))
    bottom = [0.0] * len(names)
    for phase in COUPLING_PHASES:
        vals = [float(coupling[n].get(phase, 0.0)) for n in names]
        ax.bar(range(len(names)), vals, bottom=bottom, label=phase.replace("_ms", ""))
        bottom = [b + v for b, v in zip(bottom, vals)]
    only = [coupling[n].get("fluid_only_ms") for n in names]
    xs = [i for i, v in enumerate(only) if v is not None]
    if xs:
        ax.plot(xs, [only[i] for i in xs], "k_", markersize=30, mew=2, label="fluid-only step")
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(labels, rotation=20, ha="right", fontsize=7)
    ax.set_ylabel("ms per LBM step")
    ax.legend(fontsize=7)
    ax.grid(True, axis="y", alpha=0.3)
    png = os.path.join(img, "coupling.png")
    save(fig, png)
    lines += ["| scene | " + " | ".join(COUPLING_PHASES) + " | fluid_only_ms | coupling / fluid-only | missing |",
              "|---|" + "---|" * (len(COUPLING_PHASES) + 3)]
    for n, label in zip(names, labels):
        b = coupling[n]
        missing = [k for k in COUPLING_PHASES + ("fluid_only_ms",) if k not in b]
        extra = sum(float(b.get(k, 0.0)) for k in ("mapping_ms", "forces_ms"))
        ratio = extra / b["fluid_only_ms"] if b.get("fluid_only_ms") else None
        lines.append(f"| {label} | " + " | ".join(fmt(b.get(k)) for k in COUPLING_PHASES) +
                     f" | {fmt(b.get('fluid_only_ms'))} | {fmt(ratio)} | {', '.join(missing) or '–'} |")
    lines += ["", "coupling / fluid-only = (mapping + forces) / fluid-only step (issue 11 target: ≤ 0.10).", "",
              f"![coupling]({os.path.relpath(png, out)})", ""]
    return lines


def thread_section(kernel, coupling, dem):
    """Issue 11 target 3: 2 threads at >= 0.95 x the speed of 1 thread, for every shipped scene
    (BM_SceneThreads, alternated step by step) and every benchmark size (the threads:1 and
    threads:2 runs of one bench run, minutes apart, so noisier)."""
    lines = ["## Threads: 2 against 1 (issue 11 target 3: >= 0.95 everywhere)", ""]
    scenes = {n: b for n, b in coupling.items() if "two_over_one" in b}
    if scenes:
        lines += ["| shipped scene | ms per step, 1 thread | 2 threads | 2 / 1 thread speed |", "|---|---|---|---|"]
        for n, b in scenes.items():
            lines.append(f"| {b.get('label') or n} | {fmt(b.get('ms_1thread'))} | {fmt(b.get('ms_2threads'))} | "
                         f"{fmt(b['two_over_one'])}{'' if b['two_over_one'] >= 0.95 else ' **below**'} |")
        lines.append("")
    pairs = []
    for data, rate in ((kernel, "MLUPS"), (dem, "particle_steps_per_s")):
        for n, b in data.items():
            a = args_of(n)
            if a.get("threads") != 2 or rate not in b:
                continue
            one = data.get(n.replace("threads:2", "threads:1"))
            if one and one.get(rate):
                pairs.append((n.replace("threads:2", "threads:1→2"), float(b[rate]) / float(one[rate])))
    if pairs:
        lines += ["| benchmark | 2 / 1 thread speed |", "|---|---|"]
        for n, r in pairs:
            lines.append(f"| {n} | {fmt(r)}{'' if r >= 0.95 else ' **below**'} |")
        lines.append("")
    if not scenes and not pairs:
        lines += ["No threads:1 / threads:2 pairs and no BM_SceneThreads in the bench directory.", ""]
    return lines


def dem_section(bench_dir, dem, img, out):
    lines = ["## DEM against LAMMPS", ""]
    side = load(os.path.join(bench_dir, "dem_vs_lammps.json"))
    if side and side.get("rows"):
        rows = side["rows"]
        plt = plt_module()
        fig, ax = plt.subplots(figsize=(5.5, 3.8))
        xs = range(len(rows))
        w = 0.27
        ax.bar([x - w for x in xs], [r["lammps_1core"] for r in rows], w, label="LAMMPS, 1 core")
        ax.bar(list(xs), [r["lbdem_1thread"] for r in rows], w, label="lbdem, 1 thread")
        ax.bar([x + w for x in xs], [r["lbdem_2threads"] for r in rows], w, label="lbdem, 2 threads")
        ax.set_xticks(list(xs))
        ax.set_xticklabels([f"{r['n']} discs" for r in rows])
        ax.set_ylabel("particle-steps / s")
        ax.set_yscale("log")
        ax.legend(fontsize=7)
        ax.grid(True, axis="y", alpha=0.3)
        png = os.path.join(img, "dem_lammps.png")
        save(fig, png)
        lines += [f"From `benchmarks/lammps/run_side_by_side.sh` (git {side.get('git', '?')}, "
                  f"{side.get('date', '?')}, load {side.get('load_start', '?')} → {side.get('load_end', '?')}, "
                  f"medians of {side.get('reps', '?')}).", "",
                  "| discs | LAMMPS 1 core | lbdem 1 thread | lbdem / LAMMPS | lbdem 2 threads | 2 / 1 thread | "
                  "contacts/disc LAMMPS | lbdem |", "|---|---|---|---|---|---|---|---|"]
        for r in rows:
            lines.append(f"| {r['n']} | {fmt(r['lammps_1core'])} | {fmt(r['lbdem_1thread'])} | {fmt(r['ratio'])} | "
                         f"{fmt(r['lbdem_2threads'])} | {fmt(r['speedup'])} | {fmt(r['contacts_lammps'])} | "
                         f"{fmt(r['contacts_lbdem'])} |")
        lines += ["", f"![DEM against LAMMPS]({os.path.relpath(png, out)})", ""]
    else:
        lines += ["No dem_vs_lammps.json in the bench directory: run "
                  "`benchmarks/lammps/run_side_by_side.sh build` (it needs the Debian package lammps).", ""]
    if dem:
        lines += ["`bench_dem_packing` alone:", "", "| benchmark | particle-steps / s | contacts / disc |", "|---|---|---|"]
        for n, b in dem.items():
            lines.append(f"| {n} | {fmt(b.get('particle_steps_per_s'))} | {fmt(b.get('contacts_per_disc'))} |")
        lines.append("")
    return lines


def first(load_avg):
    """The 1-minute load average of a history entry ('–' when not recorded)."""
    return f"{load_avg[0]:.2f}" if load_avg else "–"


def history_section(history, img, out):
    lines = ["## History", ""]
    if not history:
        return lines + ["No history yet: `ci/bench.sh --record` appends a run to benchmarks/history.jsonl.", ""]
    lines += ["| git | date | CPU | load start → end | figures | filter |", "|---|---|---|---|---|---|"]
    for h in history[-15:]:
        lines.append(f"| {h.get('git')} | {h.get('date')} | {h.get('cpu')} | "
                     f"{first(h.get('load_start'))} → {first(h.get('load_end'))} | "
                     f"{len(h.get('figures', {}))} | {(h.get('filter') or '–').replace('|', chr(92) + '|')} |")
    lines.append("")
    # One axes per (program, benchmark family, lattice size, counter), one line per instance.
    groups = {}
    for i, h in enumerate(history):
        for key, v in h.get("figures", {}).items():
            prog, name, counter = key.split(":", 1)[0], key.split(":", 1)[1].rsplit(":", 1)[0], key.rsplit(":", 1)[1]
            a = args_of(name)
            family = name.split("/")[0]
            g = (prog, family + (f" n={a['n']}" if "n" in a else ""), counter)
            groups.setdefault(g, {}).setdefault(name, []).append((i, v))
    plt = plt_module()
    xt = [f"{h.get('git')}\n{(h.get('date') or '')[:10]}" for h in history]
    by_prog = {}
    for g in sorted(groups):
        by_prog.setdefault(g[0], []).append(g)
    for prog, gs in by_prog.items():
        cols = 2
        rows = (len(gs) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(11, 3.2 * rows), squeeze=False)
        for ax, g in zip(axes.flat, gs):
            for name, pts in sorted(groups[g].items()):
                label = "/".join(p for p in name.split("/")[1:] if not p.startswith("n:")) or name
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", markersize=3, label=label)
            ax.set_title(f"{g[1]}: {g[2]}", fontsize=8)
            ax.set_xticks(range(len(history)))
            ax.set_xticklabels(xt, fontsize=5)
            ax.grid(True, alpha=0.3)
            if len(groups[g]) <= 16:
                ax.legend(fontsize=4, ncol=2)
        for ax in list(axes.flat)[len(gs):]:
            ax.axis("off")
        png = os.path.join(img, f"history_{prog}.png")
        save(fig, png)
        lines += [f"![history {prog}]({os.path.relpath(png, out)})", ""]
    return lines


def render(args):
    bench_dir = args.bench_dir
    if not bench_dir:
        cand = os.path.join(ROOT, "build", "bench")
        bench_dir = cand if glob.glob(os.path.join(cand, "bench_*.json")) else os.path.join(ROOT, "benchmarks", "baseline")
    img = os.path.join(args.out, "performance")
    os.makedirs(img, exist_ok=True)
    for old in glob.glob(os.path.join(img, "*.png")):
        os.remove(old)
    kernel_data = load(os.path.join(bench_dir, "bench_lbm_kernel.json"))
    ctx = (kernel_data or {}).get("context", {})
    lines = ["# lbdem performance", "",
             f"- benchmarks from `{os.path.relpath(bench_dir, ROOT)}`: git {ctx.get('git', '?')}, {ctx.get('date', '?')}, "
             f"{ctx.get('num_cpus', '?')} CPUs ({cpu_model()} on this host), load average at the start "
             f"{ctx.get('load_avg', '?')}",
             f"- page rendered {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} "
             f"at git {git_sha()} by `ci/perf_page.py render`; what the counters mean: benchmarks/README.md", ""]
    lines += kernel_section(medians(kernel_data), img, args.out)
    coupling = medians(load(os.path.join(bench_dir, "bench_coupling.json")))
    dem = medians(load(os.path.join(bench_dir, "bench_dem_packing.json")))
    lines += coupling_section({n: b for n, b in coupling.items() if "fluid_ms" in b}, img, args.out)
    lines += thread_section(medians(kernel_data), coupling, dem)
    lines += dem_section(bench_dir, dem, img, args.out)
    lines += history_section(read_history(args.history), img, args.out)
    path = os.path.join(args.out, "PERFORMANCE.md")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"perf_page: {path} and {len(glob.glob(os.path.join(img, '*.png')))} plots in {img}")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("--bench-dir", required=True)
    r.add_argument("--history", default=os.path.join(ROOT, "benchmarks", "history.jsonl"))
    r.add_argument("--load-start", default="")
    r.add_argument("--load-end", default="")
    r.add_argument("--from-context", action="store_true",
                   help="take git, date and load average from the JSON's context (an older run)")
    r.add_argument("--filter", default="")
    p = sub.add_parser("render")
    p.add_argument("--bench-dir", default="")
    p.add_argument("--history", default=os.path.join(ROOT, "benchmarks", "history.jsonl"))
    p.add_argument("--out", default=os.path.join(ROOT, "report"))
    args = ap.parse_args()
    return record(args) if args.cmd == "record" else render(args)


if __name__ == "__main__":
    sys.exit(main())
