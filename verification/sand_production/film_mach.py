#!/usr/bin/python3
"""The fluid Mach number in the films between the loading walls and the first grain row (issue 10,
findings.md session 5), from a sand-production run's fluid VTI snapshots.

The film band of a wall: the lattice rows whose node centres lie within `--band` δx of the wall's
contact plane on the sample side (a first-row grain touching the wall leaves its hydraulic
surface 0.15 r from the plane: 1.2 δx at 16 δx per grain, findings.md session 4). Reported per
snapshot: the axial strain, the largest fluid speed and Mach number in the bottom and top bands
and elsewhere. The same measure whether the walls bound the fluid (the band is then the one-node
strips between wall and grain) or not (the band is open fluid beside the first row).

The wall planes come from the scene (scene.resolved.json) and the monitors' axial strain (both
walls move inward at the same speed: each has moved ε H0 / 2). Mach = |u| / c_s with the lattice
sound speed c_s = δx / (δt √3).

Usage: film_mach.py OUT [--band 2]
"""
import argparse
import csv
import json
import math
import os
import re

import numpy as np


def vti(path):
    text = open(path).read()
    m = re.search(r'<DataArray[^>]*Name="velocity_m_s"[^>]*>(.*?)</DataArray>', text, re.S)
    head = re.search(r"<ImageData[^>]*>", text).group(0)
    ext = [int(x) for x in re.search(r'WholeExtent="([^"]*)"', head).group(1).split()]
    org = [float(x) for x in re.search(r'Origin="([^"]*)"', head).group(1).split()]
    spc = [float(x) for x in re.search(r'Spacing="([^"]*)"', head).group(1).split()]
    nx, ny = ext[1] - ext[0] + 1, ext[3] - ext[2] + 1
    u = np.array(m.group(1).split(), dtype=float)
    u = u.reshape(ny, nx, len(u) // (nx * ny))
    return np.hypot(u[..., 0], u[..., 1]), org, spc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--band", type=float, default=2.0, help="film band width from the wall plane [dx]")
    a = ap.parse_args()
    scene = json.load(open(os.path.join(a.out, "scene.resolved.json")))
    walls = {w["name"]: w for w in scene["solids"]["walls"]}
    yb0, yt0 = walls["bottom"]["point"][1], walls["top"]["point"][1]
    h0 = yt0 - yb0
    dt = scene["fluid"]["dt"]
    with open(os.path.join(a.out, "monitors.csv")) as f:
        rows = list(csv.DictReader(f))
    strain = {int(float(r["step"])): float(r.get("axial_strain", "nan") or "nan") for r in rows}
    stage = {int(float(r["step"])): int(float(r["stage"])) for r in rows}
    files = sorted(f for f in os.listdir(a.out) if f.startswith("fluid_") and f.endswith(".vti"))
    print("step,stage,axial_strain,band_bottom_max_mach,band_top_max_mach,elsewhere_max_mach,"
          "band_bottom_max_speed_m_s,band_top_max_speed_m_s,elsewhere_max_speed_m_s")
    for fn in files:
        step = int(re.search(r"(\d+)", fn).group(1))
        if step not in strain:
            continue
        speed, org, spc = vti(os.path.join(a.out, fn))
        dx = spc[0]
        cs = dx / (dt * math.sqrt(3.0))
        eps = strain[step] if math.isfinite(strain[step]) else 0.0
        yb, yt = yb0 + 0.5 * eps * h0, yt0 - 0.5 * eps * h0
        y = org[1] + dx * np.arange(speed.shape[0])  # node centres (the VTI's points)
        bottom = (y >= yb) & (y <= yb + a.band * dx)
        top = (y <= yt) & (y >= yt - a.band * dx)
        other = ~(bottom | top)
        vb, vt, vo = speed[bottom].max(), speed[top].max(), speed[other].max()
        print(f"{step},{stage[step]},{eps:.6g},{vb / cs:.4g},{vt / cs:.4g},{vo / cs:.4g},{vb:.4g},{vt:.4g},{vo:.4g}")


if __name__ == "__main__":
    main()
