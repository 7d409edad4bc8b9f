#!/usr/bin/python3
"""Do the resolutions agree? (issue 10 verification 6: "the coarse, medium and full resolutions
agree on findings 1, 2 and 4").

compare.py --out DIR NAME=STUDY_DIR [NAME=STUDY_DIR ...]

Reads each study's findings.json (study.py) and writes DIR/resolutions.json and
DIR/resolutions.md: per resolution, the three strengths' first-break strains, breaks at strain
0.024 and produced grains, and whether findings 1, 2, 3 and 4 are met; per finding, whether the
resolutions agree (every one evaluated, and all met or all not met). Exit 0 when every study could
be read, 2 otherwise.
"""
import argparse
import json
import os
import sys

FINDINGS = ("1_critical_strain_rises", "2_breaks_fall_with_strength", "3_staged_growth",
            "4_weak_produces_strong_stable")


def summary_of(report):
    """The first dt mode's findings and the 2.86 Pa/m runs' figures of one study."""
    mode, f = next(iter(report["findings"].items()))
    g_hi = max(report["gradients"])
    runs = {r["strength"]: r.get("summary", {}) for r in report["runs"]
            if r["dt"] == mode and r["gradient"] == g_hi}
    return {"dt": mode, "scene": report["scene"],
            "met": {k: f.get(k, {}).get("met") for k in FINDINGS},
            "first_break_strain": {str(s): runs[s].get("first_break_strain") for s in sorted(runs)},
            "breaks_at_0.024": {str(s): runs[s].get("breaks_at_0.024") for s in sorted(runs)},
            "produced_at_0.024": {str(s): runs[s].get("produced_at_0.024") for s in sorted(runs)},
            "max_mach": max((x.get("max_mach_run") or 0.0) for x in runs.values()) if runs else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("studies", nargs="+", help="NAME=STUDY_DIR")
    a = ap.parse_args()
    res, status = {}, 0
    for item in a.studies:
        name, _, path = item.partition("=")
        try:
            res[name] = summary_of(json.load(open(os.path.join(path, "findings.json"))))
        except (OSError, ValueError, KeyError, StopIteration) as e:
            print(f"compare: {name}: no study at {path} ({e})", file=sys.stderr)
            res[name] = None
            status = 2
    agree = {}
    for k in FINDINGS:
        vals = [r["met"][k] for r in res.values() if r]
        agree[k] = (None if len(vals) < len(res) or any(v is None for v in vals) else len(set(vals)) == 1)
    out = {"resolutions": res, "agree": agree}
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "resolutions.json"), "w") as f:
        json.dump(out, f, indent=1)
    word = {True: "met", False: "not met", None: "–"}
    lines = ["# Sand production: the resolutions against findings 1-4", "",
             "| | " + " | ".join(res) + " | agree |", "|---|" + "---|" * (len(res) + 1)]
    def row(label, cell, last=""):
        lines.append(f"| {label} | " + " | ".join(cell(r) if r else "not run" for r in res.values()) + f" | {last} |")
    row("dt", lambda r: r["dt"])
    row("first break strain per strength", lambda r: " / ".join(f"{v:.3g}" if v is not None else "–"
                                                              for v in r["first_break_strain"].values()))
    row("breaks at 0.024 per strength", lambda r: " / ".join(f"{v:.0f}" if v is not None else "–"
                                                           for v in r["breaks_at_0.024"].values()))
    row("produced at 0.024 per strength", lambda r: " / ".join(f"{v:.0f}" if v is not None else "–"
                                                             for v in r["produced_at_0.024"].values()))
    row("max Mach", lambda r: f"{r['max_mach']:.3g}" if r["max_mach"] is not None else "–")
    for k in FINDINGS:
        row(k, lambda r, k=k: word[r["met"][k]], {True: "yes", False: "**no**", None: "–"}[agree[k]])
    with open(os.path.join(a.out, "resolutions.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return status


if __name__ == "__main__":
    sys.exit(main())
