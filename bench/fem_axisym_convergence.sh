#!/usr/bin/env bash
# Mesh convergence of the axisymmetric FEM against the axisymmetric Janssen pressure: a slender
# circular silo (R = 1 m, H = 30 m, H/D = 15) of an elastic solid (E = 20 MPa, nu = 0.3,
# gamma = 14 kN/m^3) on a smooth base inside walls of friction tan(18 deg), filled by gravity in
# one step, the same silo as tests/fem/axisymmetric_silo_test.cpp on meshes nx x ny from 4 x 30 to
# 64 x 480 (element aspect kept). For each mesh, over the middle 80 % of the wall:
#   - K, the model's own lateral ratio (mean of p / sigma_v, sigma_v the cross-section mean);
#   - |p - p_J| / p_J against Janssen with that K and R_h = R/2 (core/janssen.hpp), max and rms;
#   - the residual of the slice balance: p - p_J less the deviation that the variation of the
#     model's K implies (the test's slice_deviation), max and rms: what the discretisation leaves;
#   - the discretisation error: rms of (p - p_finest) / p_J at the mesh's wall nodes (nodes of the
#     finest mesh too), and the observed order log2(e_coarse / e_fine) between successive meshes;
#   - p at z = 6, 15 and 24 m (nodes of every mesh), and its change from the next coarser mesh
#     with the observed order log2(change_coarse / change_fine).
# Usage: bash bench/fem_axisym_convergence.sh [SILO] > table.md   (the tables, then each run's time
# and the machine's load average before it: the times are upper bounds on a loaded machine)
set -euo pipefail
silo=${1:-build/bin/silo}
here=$(cd "$(dirname "$0")" && pwd)
. "$here/timed_run.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
times="$work/times.log"
cat > "$work/slender.toml" <<'EOF'
[scene]
kind = "fem"
name = "axisym_slender"
description = "slender circular silo, elastic solid on slipping walls (bench/fem_axisym_convergence.sh)"
[geometry]
shape = "axisymmetric"
width = 2.0
height = 30.0
[solid]
unit_weight = 14000.0
phi_i = 35.0
phi_w = 18.0
[fem.material]
model = "elastic"
elasticity = "linear"
young = 2e7
poisson = 0.3
[fem.base]
condition = "smooth"
[fem.loading]
method = "gravity"
gravity_steps = 1
[fem.mesh]
top = "flat"
grading = 1.0
EOF
meshes=("4 30" "8 60" "16 120" "32 240" "64 480")
for m in "${meshes[@]}"; do
  read -r nx ny <<< "$m"
  : > "$work/t$nx.log"
  timed_run "$work/t$nx.log" nice -n 15 "$silo" run "$work/slender.toml" -o "$work/m${nx}.h5" --threads 1 --no-plot \
    --set fem.mesh.nx="$nx" --set fem.mesh.ny="$ny"
done
/usr/bin/python3 - "$work" "${meshes[@]}" <<'EOF'
import math, sys
import h5py
import numpy as np

work, meshes = sys.argv[1], [tuple(int(v) for v in m.split()) for m in sys.argv[2:]]
H, R, GAMMA, MU = 30.0, 1.0, 14000.0, math.tan(math.radians(18.0))
RH = R / 2.0

def mean_vertical_stress(nodes, syy, nx, ny, z):
    # fem::mean_vertical_stress: per column, -sigma_yy interpolated between the centroids above
    # and below z, weighted by the annulus pi (r1^2 - r0^2) (node (i, j) = i (ny + 1) + j,
    # element (i, j) = i ny + j).
    grid = nodes.reshape(nx + 1, ny + 1, 2)
    yc = 0.25 * (grid[:-1, :-1, 1] + grid[1:, :-1, 1] + grid[1:, 1:, 1] + grid[:-1, 1:, 1])
    s = a = 0.0
    for i in range(nx):
        r0, r1 = grid[i, 0, 0], grid[i + 1, 0, 0]
        below = int(np.searchsorted(yc[i], z, side="right")) - 1
        if below < 0 or below + 1 >= ny:
            continue
        t = (z - yc[i, below]) / (yc[i, below + 1] - yc[i, below])
        w = math.pi * (r1 * r1 - r0 * r0)
        s += -((1 - t) * syy[i * ny + below] + t * syy[i * ny + below + 1]) * w
        a += w
    return s / a if a > 0 else 0.0

def janssen(k, depth):
    z0 = RH / (k * MU)
    return GAMMA * RH / MU * (1.0 - math.exp(-depth / z0))

rows, fixed, profiles = [], {}, {}
for nx, ny in meshes:
    f = h5py.File(f"{work}/m{nx}.h5", "r")
    nodes, syy = f["/fields/mesh/nodes"][()], f["/fields/sigma_yy"][()]
    z, p = f["/profiles/filled/fem_right/z"][()], f["/profiles/filled/fem_right/normal"][()]
    sv = np.array([mean_vertical_stress(nodes, syy, nx, ny, zz) for zz in z])
    win = (z >= 0.1 * H) & (z <= 0.9 * H)
    k = float(np.mean(p[win] / sv[win]))
    pj = np.array([janssen(k, H - zz) for zz in z])
    err = np.abs(p - pj)[win] / pj[win]
    # the slice balance's prediction of p - p_J, integrated from the surface down (trapezoids)
    z0 = RH / (k * MU)
    order = np.argsort(-z)
    pred, integral, last = np.zeros_like(p), 0.0, None
    for n in order:
        if sv[n] <= 0.0:
            continue
        d, g = H - z[n], p[n] - k * sv[n]
        if last is not None:
            step = d - last[0]
            integral = integral * math.exp(-step / z0) + 0.5 * step * (g + last[1] * math.exp(-step / z0))
        last = (d, g)
        pred[n] = g - MU * k / RH * integral
    res = np.abs(p - pj - pred)[win] / pj[win]
    fixed[nx] = {zz: float(p[np.argmin(np.abs(z - zz))]) for zz in (6.0, 15.0, 24.0)}
    profiles[nx] = (z[win], p[win], pj[win])
    rows.append((nx, ny, k, err.max(), math.sqrt(np.mean(err ** 2)), res.max(), math.sqrt(np.mean(res ** 2))))

finest = profiles[meshes[-1][0]]
def discretisation_error(nx):
    z, p, pj = profiles[nx]
    pf = np.array([finest[1][np.argmin(np.abs(finest[0] - zz))] for zz in z])
    return math.sqrt(np.mean(((p - pf) / pj) ** 2))

print("| mesh nx x ny | K | max \\|p - p_J\\|/p_J | rms | slice residual max | rms "
      "| rms (p - p_finest)/p_J | order | p(6 m) kPa | p(15 m) kPa | p(24 m) kPa |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
prev_e = None
for nx, ny, k, emax, erms, rmax, rrms in rows:
    ps = " | ".join(f"{fixed[nx][zz] / 1e3:.4f}" for zz in (6.0, 15.0, 24.0))
    e = discretisation_error(nx) if nx != meshes[-1][0] else None
    es = f"{e:.2e}" if e is not None else "(reference)"
    os_ = f"{math.log2(prev_e / e):.2f}" if prev_e and e else "-"
    prev_e = e
    print(f"| {nx} x {ny} | {k:.5f} | {emax:.2e} | {erms:.2e} | {rmax:.2e} | {rrms:.2e} | {es} | {os_} | {ps} |")
print()
print("| mesh | change of p from the coarser mesh at 6 / 15 / 24 m, Pa | observed order |")
print("|---|---|---|")
prev = None
for i in range(1, len(meshes)):
    a, b = meshes[i - 1][0], meshes[i][0]
    ch = [abs(fixed[b][zz] - fixed[a][zz]) for zz in (6.0, 15.0, 24.0)]
    orders = " / ".join(f"{math.log2(c0 / c1):.2f}" if prev and c1 > 0 else "-" for c0, c1 in zip(prev or ch, ch))
    print(f"| {a} -> {b} | {' / '.join(f'{c:.2f}' for c in ch)} | {orders} |")
    prev = ch
print()
print(f"Janssen's deep pressure gamma R_h / mu = {GAMMA * RH / MU / 1e3:.4f} kPa (R_h = R/2 = {RH} m).")
EOF
echo
echo "| mesh | wall s | user s | load average (1 min) before |"
echo "|---|---|---|---|"
for m in "${meshes[@]}"; do
  read -r nx ny <<< "$m"
  load=$(head -n 1 "$work/t$nx.log" | sed -E 's/.*load average: ([0-9.]+),.*/\1/')
  read -r wall user <<< "$(sed -nE 's/^time: wall ([0-9.]+) s user ([0-9.]+) s.*/\1 \2/p' "$work/t$nx.log")"
  echo "| $nx x $ny | $wall | $user | $load |"
done
