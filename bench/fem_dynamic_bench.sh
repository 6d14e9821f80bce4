#!/usr/bin/env bash
# The dynamic FEM discharge of exercise 2 (data/exercises/ex2_discharge_fem_dynamic.toml, its
# default 20 x 60 half mesh) to t = 2 s beside the quasi-static discharge of the same filling
# (ex2_discharge_fem.toml): wall time, CPU time, load average, time steps, Newton iterations,
# the energy balance error, and the right wall's pressure at the benchmark's instants 0, 0.2, 1
# and 2 s (each the mean over the 0.1 s after it; pointwise, interpolated at a few heights, and
# the 1 m window means) beside the filled
# and the flow-initiated quasi-static profiles. Runs: HHT alpha = -0.05 (the scene's) at dt = 5 ms,
# the trapezoidal rule (alpha = 0, energy conserved to the Newton bound), and dt = 10 and 2.5 ms
# (the time step's effect on the pressures). An optional DEM discharge result (silo run
# data/exercises/ex2_discharge_dem.toml --seeds N) adds its /profiles/t_<t>/ right-wall means.
# Usage: bash bench/fem_dynamic_bench.sh [SILO] [DEM.h5] > table.md
set -euo pipefail
silo=${1:-build/bin/silo}
dem=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
data="$here/../data/exercises"
. "$here/timed_run.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # run NAME SCENE [--set ...]
  local name=$1 scene=$2
  shift 2
  : > "$work/$name.log"
  timed_run "$work/$name.log" nice -n 15 "$silo" run "$data/$scene" -o "$work/$name.h5" --threads 1 --no-plot "$@" ||
    echo "($name ended with a non-zero status)" >> "$work/$name.log"
}
run quasi_static ex2_discharge_fem.toml
run dynamic ex2_discharge_fem_dynamic.toml
run trapezoidal ex2_discharge_fem_dynamic.toml --set fem.discharge.dynamic.alpha=0
run dt10 ex2_discharge_fem_dynamic.toml --set fem.discharge.dynamic.dt=0.01
run dt2p5 ex2_discharge_fem_dynamic.toml --set fem.discharge.dynamic.dt=0.0025
/usr/bin/python3 - "$work" "$dem" <<'EOF'
import re
import sys

import h5py
import numpy as np

work, dem = sys.argv[1], sys.argv[2]
heights = [16.0, 14.0, 10.0, 6.0, 2.0]
instants = ["t_0", "t_0.2", "t_1", "t_2"]

def log_figures(name):
    text = open(f"{work}/{name}.log").read()
    loads = re.findall(r"load average: ([0-9.]+)", text)
    m = re.search(r"time: wall ([0-9.]+) s user ([0-9.]+) s sys ([0-9.]+) s", text)
    wall, cpu = (float(m.group(1)), float(m.group(2)) + float(m.group(3))) if m else (float("nan"),) * 2
    return wall, cpu, loads[0] if loads else "?", loads[-1] if loads else "?"

def scalar(f, k):
    return float(f["/scalars/" + k][()]) if "/scalars/" + k in f else float("nan")

def at(f, group, z):
    g = f[group]
    return float(np.interp(z, g["z"][()], g["normal"][()]))

def at_time(f, name, t):
    ts = f["/series/dynamic/t"][()]
    k = int(np.argmin(np.abs(ts - t)))
    return float(f["/series/dynamic/" + name][()][k]) if abs(ts[k] - t) < 1e-6 else float("nan")

print("| run | wall s | CPU s | load before/after | steps | halvings | Newton it. (discharge) | "
      "discharge s | t reached s | energy error J/m (at 1 s) | Newton bound J/m (at 1 s) | error / gravity work | "
      "small strain flagged at |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for name in ["quasi_static", "dynamic", "trapezoidal", "dt10", "dt2p5"]:
    wall, cpu, l0, l1 = log_figures(name)
    with h5py.File(f"{work}/{name}.h5") as f:
        dyn = "/scalars/dynamic_discharge" in f
        cells = [name, f"{wall:.1f}", f"{cpu:.1f}", f"{l0}/{l1}",
                 f"{scalar(f, 'dynamic_time_steps'):.0f}" if dyn else f"{len(f['/series/outlet/t'][()]) - 1} gate steps",
                 f"{scalar(f, 'dynamic_cutbacks'):.0f}" if dyn else "-",
                 f"{scalar(f, 'discharge_newton_iterations'):.0f}", f"{scalar(f, 'discharge_time_s'):.1f}"]
        if dyn:
            cells += [f"{scalar(f, 'dynamic_time_reached'):.3g}",
                      f"{scalar(f, 'dynamic_energy_error'):.4g} ({at_time(f, 'energy_error', 1.0):.3g})",
                      f"{scalar(f, 'dynamic_energy_error_bound'):.3g} ({at_time(f, 'energy_error_bound', 1.0):.3g})",
                      f"{scalar(f, 'dynamic_energy_error_relative'):.2e}",
                      f"{scalar(f, 'dynamic_small_strain_exceeded_time'):.3g} s"]
        else:
            cells += ["-"] * 5
        print("| " + " | ".join(cells) + " |")
print()
print("Right wall normal pressure, kPa (pointwise, interpolated between wall nodes), at heights z above the base:")
print()
print("| profile | " + " | ".join(f"z = {z:g} m" for z in heights) + " | outlet drop m |")
print("|---|" + "---|" * (len(heights) + 1))
with h5py.File(f"{work}/quasi_static.h5") as q:
    print("| quasi-static filled | " + " | ".join(f"{at(q, '/profiles/filled/fem_right', z) / 1e3:.2f}" for z in heights) + " | 0 |")
    print("| quasi-static flow initiated (gate lowered 0.1 m) | " +
          " | ".join(f"{at(q, '/profiles/discharge/fem_right', z) / 1e3:.2f}" for z in heights) + " | 0.1 |")
for name in ["dynamic", "trapezoidal", "dt10", "dt2p5"]:
    with h5py.File(f"{work}/{name}.h5") as f:
        for ins in instants:
            g = f"/profiles/{ins}/fem_right"
            if g not in f:
                print(f"| {name} {ins} | (not reached) |")
                continue
            drop = f[f"/profiles/{ins}"].attrs.get("outlet_drop_m", b"?")
            drop = drop.decode() if isinstance(drop, bytes) else drop
            print(f"| {name} {ins} | " + " | ".join(f"{at(f, g, z) / 1e3:.2f}" for z in heights) + f" | {drop} |")
print()
print("Right wall, 1 m window means of the normal pressure on the vertical wall, kPa (window's lower end z0):")
print()
with h5py.File(f"{work}/quasi_static.h5") as q:
    z0 = q["/profiles/filled/fem_right_windows/z0"][()]
    rows = [("quasi-static filled", q["/profiles/filled/fem_right_windows/normal"][()]),
            ("quasi-static flow initiated", q["/profiles/discharge/fem_right_windows/normal"][()])]
with h5py.File(f"{work}/dynamic.h5") as f:
    for ins in instants:
        g = f"/profiles/{ins}/fem_right_windows"
        if g in f:
            rows.append((f"dynamic {ins}", f[g + "/normal"][()]))
pick = [k for k in range(len(z0)) if k % 3 == 0]
print("| profile | " + " | ".join(f"z0 = {z0[k]:.1f}" for k in pick) + " |")
print("|---|" + "---|" * len(pick))
for label, p in rows:
    print(f"| {label} | " + " | ".join(f"{p[k] / 1e3:.2f}" for k in pick) + " |")
print()
print("Energy terms against time, J/m (kinetic T, internal work W_int, work of gravity W_g, balance error and its "
      "Newton bound):")
print()
print("| run | t s | T | W_int | W_g | error | bound |")
print("|---|---|---|---|---|---|---|")
for name in ["dynamic", "trapezoidal"]:
    with h5py.File(f"{work}/{name}.h5") as f:
        for t in [0.2, 0.6, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 2.0]:
            if t > f["/series/dynamic/t"][()][-1] + 1e-9:
                break
            row = [at_time(f, k, t) for k in ["kinetic_energy", "internal_work", "gravity_work", "energy_error",
                                               "energy_error_bound"]]
            print(f"| {name} | {t:g} | " + " | ".join(f"{x:.4g}" for x in row) + " |")
if dem:
    print()
    print(f"DEM ({dem}), right wall, kPa:")
    print()
    with h5py.File(dem) as d:
        for ins in ["filled"] + instants[1:]:
            for name in ["dem_right_moving_average", "dem_right_cg", "mean/dem_right_moving_average"]:
                g = f"/profiles/{ins}/{name}"
                if g in d:
                    print(f"| DEM {ins} | " + " | ".join(f"{at(d, g, z) / 1e3:.2f}" for z in heights) + " |")
                    break
EOF
echo
echo "Each run's log (load before and after, wall and CPU time):"
for name in quasi_static dynamic trapezoidal dt10 dt2p5; do
  echo
  echo "$name:"
  grep -E "load average|^time:|fem dynamic discharge: (reached|NOT)|fem discharge:|WARNING" "$work/$name.log" | sed 's/^/    /'
done
