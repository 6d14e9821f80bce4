#!/bin/sh
# Scatter of the Table 1 lab's phi_i over seeds against the biaxial specimen size (issue 5,
# bench/calibration_table1_results.md "Specimen size"): `silo calibrate` forward at the point of
# run E (mu 0.8, mu_r 0.734, k_n 1.22e7, mu_w 0.325), heap and oedometer off, 8 seeds, the
# biaxial of calibration.specimen_particles = 400, 800, 1600 discs. Per-seed phi_i from
# /calibration/point/outputs (column 1), CPU time from /usr/bin/time.
# Usage: sh bench/calibration_specimen_size.sh BUILD_DIR OUT_DIR [SEEDS]
. "$(dirname "$0")/timed_run.sh"
build=${1:?build dir}
out=${2:?output dir}
seeds=${3:-8}
mkdir -p "$out"
for n in 400 800 1600; do
  : > "$out/time_$n.txt"
  timed_run "$out/time_$n.txt" "$build/bin/silo" calibrate data/calibration/table1_sand_inverse.toml \
    -o "$out/n$n/size.h5" --threads 2 \
    --set 'calibration.direction="forward"' --set 'parameters.rolling_resistance=[0.734, 0.734]' \
    --set 'parameters.stiffness=[1.22e7, 1.22e7]' --set 'parameters.wall_friction=[0.325, 0.325]' \
    --set calibration.heap=false --set calibration.oedometer_stress=0 \
    --set calibration.seeds_per_point=$seeds --set calibration.max_forward_runs=$seeds \
    --set calibration.specimen_particles=$n
done
/usr/bin/python3 - "$out" <<'PY'
import sys, h5py, numpy as np
out = sys.argv[1]
print("| discs | phi_i per seed (deg) | mean | sd | CPU (s) | CPU per seed (s) |")
print("|---|---|---|---|---|---|")
for n in (400, 800, 1600):
    with h5py.File(f"{out}/n{n}/size.h5", "r") as f:
        d = f["/calibration/point/outputs"]
        cols = d.attrs["columns"]
        cols = (cols.decode() if isinstance(cols, bytes) else cols).split(",")
        phi = d[()][:, cols.index("phi_i")]
    cpu = 0.0
    for line in open(f"{out}/time_{n}.txt"):
        if line.startswith("time:"):
            w = line.split()
            cpu = float(w[5]) + float(w[8])
    print(f"| {n} | {', '.join('%.2f' % v for v in phi)} | {phi.mean():.2f} | {phi.std(ddof=1):.2f} | {cpu:.1f} | {cpu / len(phi):.1f} |")
PY
