#!/bin/sh
# Why the biaxial's phi_i fell with the specimen size (issue 5 follow-up,
# bench/calibration_table1_results.md "Specimen size: the cause"): the same biaxial as the Table 1
# lab (mu 0.8, mu_r 0.734, k_n 1.22e7 N/m per m, sigma_3 = 100 kPa, peak_stop_strain 0.02) at
# 400, 800, 1600 discs, with the proportional confining servo (servo_integral 0, the servo of lab
# dem-lab/4) and with its integral part (0.05, the default since dem-lab/5). Per seed: phi_i, the strain of the peak, the consolidated
# solid fraction and coordination, and the servo's sigma_xx / sigma3 (mean over the shearing,
# and at the peak). One engine thread, tests one after the other (about 70 s of CPU at 4 seeds).
# Usage: sh bench/calibration_servo_size.sh BUILD_DIR OUT_DIR [SEEDS]
. "$(dirname "$0")/timed_run.sh"
build=${1:?build dir}
out=${2:?output dir}
seeds=${3:-4}
mkdir -p "$out"
for si in 0 0.05; do
  for n in 400 800 1600; do
    f="$out/servo${si}_n$n.txt"
    : > "$f"
    timed_run "$f" "$build/bench/calibration_probe_bench" biaxial \
      mu=0.8 mu_r=0.734 kn=1.22e7 n=$n stop=0.02 seeds=$seeds servo_i=$si
  done
done
/usr/bin/python3 - "$out" <<'PY'
import re, sys
out = sys.argv[1]
print("| servo_integral | discs | phi_i per seed (deg) | mean | sd | peak at eps1 | solid fraction | coordination | sigma_xx/sigma3 mean | at the peak | CPU (s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for si in ("0", "0.05"):
    for n in (400, 800, 1600):
        txt = open(f"{out}/servo{si}_n{n}.txt").read()
        phi = [float(x) for x in re.findall(r"\(phi ([\d.]+) deg at eps1", txt)]
        at = [float(x) for x in re.findall(r"deg at eps1 ([\d.]+)\)", txt)]
        sf = [float(x) for x in re.findall(r"solid fraction ([\d.]+)", txt)]
        z = [float(x) for x in re.findall(r"coordination ([\d.]+)", txt)]
        held = [float(x) for x in re.findall(r"held ([\d.]+)", txt)]
        peak = [float(x) for x in re.findall(r"at the peak ([\d.]+)", txt)]
        cpu = sum(float(w[5]) + float(w[8]) for w in (l.split() for l in txt.splitlines() if l.startswith("time:")))
        m = sum(phi) / len(phi)
        sd = (sum((p - m) ** 2 for p in phi) / max(len(phi) - 1, 1)) ** 0.5
        r = lambda v: f"{min(v):.3g}-{max(v):.3g}"
        print(f"| {si} | {n} | {', '.join('%.2f' % p for p in phi)} | {m:.2f} | {sd:.2f} | {r(at)} | {r(sf)} | {r(z)} | {r(held)} | {r(peak)} | {cpu:.1f} |")
PY
