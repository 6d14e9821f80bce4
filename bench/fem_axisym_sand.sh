#!/usr/bin/env bash
# Exercises 2 (flat bottom) and 3 (hopper) with the Table 1 sand (Mohr-Coulomb, Janbu), as the
# benchmark's plane silos and as circular silos of the same diameter (geometry.shape =
# "axisymmetric", a cone for the hopper): the FEM filling by gravity on the scenes' own meshes
# (20 x 60) against the analytic stage's Janssen and slice method for the same geometry
# (data/exercises/ex2_analytic.toml, ex3_analytic.toml; K = 1.1 (1 - sin phi_i) there, EN 1991-4
# eq. 4.7). For each: the weight of FEM and slice method (the same volume: the FEM's heap has the
# fill height as its mean over the cross-section, the slice method's surface is flat there), the
# FEM's Janssen fit (k, mu; R_h = W/2 plane, D/4 circular), and the wall pressure at a few heights.
# Usage: bash bench/fem_axisym_sand.sh [SILO] > table.md   (each run's time and the load before it follow)
set -euo pipefail
silo=${1:-build/bin/silo}
here=$(cd "$(dirname "$0")" && pwd)
data="$here/../data/exercises"
. "$here/timed_run.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for ex in 2 3; do
  for shape in plane axisymmetric; do
    : > "$work/t$ex$shape.log"
    timed_run "$work/t$ex$shape.log" nice -n 15 "$silo" run "$data/ex${ex}_fill_fem.toml" -o "$work/f$ex$shape.h5" \
      --threads 1 --no-plot --set geometry.shape=$shape
    nice -n 15 "$silo" analytic "$data/ex${ex}_analytic.toml" -o "$work/a$ex$shape.h5" --set geometry.shape=$shape \
      --set analytic.plot=false > "$work/a$ex$shape.log" 2>&1
  done
done
/usr/bin/python3 - "$work" <<'EOF'
import sys
import h5py
import numpy as np

work = sys.argv[1]
heights = {2: [(14.0, "vertical"), (10.0, "vertical"), (6.0, "vertical"), (2.0, "vertical")],
           3: [(16.0, "vertical"), (12.0, "vertical"), (9.0, "vertical"), (6.0, "hopper"), (3.0, "hopper")]}

def fem_at(f, z, part, transition):
    zz, p = f["/profiles/filled/fem_right/z"][()], f["/profiles/filled/fem_right/normal"][()]
    # the hopper's nodes lie below the transition, the vertical wall's above it
    sel = (zz < transition + 1e-9) if part == "hopper" else (zz > transition - 1e-9)
    return float(np.interp(z, zz[sel], p[sel]))

def analytic_at(a, name, z):
    # the result file's profiles are by height above the outlet level, like the FEM's
    g = a.get(f"/profiles/filled/{name}")
    if g is None:
        return float("nan")
    zz, p = g["z"][()], g["normal"][()]
    order = np.argsort(zz, kind="stable")
    return float(np.interp(z, zz[order], p[order]))

print("| exercise | shape | weight FEM / slice, kN (kN/m plane) | FEM Janssen fit k, mu | height m | wall | FEM kPa | Janssen kPa | slice kPa | FEM / slice |")
print("|---|---|---|---|---|---|---|---|---|---|")
for ex in (2, 3):
    for shape in ("plane", "axisymmetric"):
        f = h5py.File(f"{work}/f{ex}{shape}.h5", "r")
        a = h5py.File(f"{work}/a{ex}{shape}.h5", "r")
        transition = 8.0 if ex == 3 else 0.0
        wf, wa = float(f["/scalars/weight"][0]), float(a["/scalars/weight"][0])
        if shape == "plane":
            wf *= 2.0  # the half model's weight; the slice method's is the whole section's
        k, mu = float(f["/scalars/janssen_k"][0]), float(f["/scalars/janssen_mu"][0])
        first = True
        for z, part in heights[ex]:
            pf = fem_at(f, z, part, transition)
            pj = analytic_at(a, "janssen", z) if part == "vertical" else float("nan")
            ps = analytic_at(a, "slice", z)
            head = (f"| {ex} | {shape} | {wf / 1e3:.1f} / {wa / 1e3:.1f} | {k:.3f}, {mu:.3f} "
                    if first else "| | | | ")
            first = False
            print(f"{head}| {z:.0f} | {part} | {pf / 1e3:.2f} | {pj / 1e3:.2f} | {ps / 1e3:.2f} | {pf / ps:.2f} |")
EOF
echo
echo "| run | wall s | user s | load average (1 min) before |"
echo "|---|---|---|---|"
for ex in 2 3; do
  for shape in plane axisymmetric; do
    log="$work/t$ex$shape.log"
    load=$(head -n 1 "$log" | sed -E 's/.*load average: ([0-9.]+),.*/\1/')
    read -r wall user <<< "$(sed -nE 's/^time: wall ([0-9.]+) s user ([0-9.]+) s.*/\1 \2/p' "$log")"
    echo "| ex$ex $shape FEM fill | $wall | $user | $load |"
  done
done
