#!/bin/sh
# Why the Table 3 cobbles' virtual wall-shear test scatters (issue 5 follow-up,
# bench/calibration_dem_results.md "Wall shear scatter of the cobbles"). The cobbles' wall shear
# (mu 1, mu_w 0.5, mu_r 0, k_n 1e7 N/m per m) at sigma_n = 50 kPa, per seed: the steady phi_w
# (the lab's reading, last 30 % of the travel), the peak, the lid's and the strip's sigma_n /
# target, the lid's and the strip's tau / sigma_n, the fraction of sliding strip contacts, the
# first band's slip / travel and the within-curve standard error of the steady window's mean
# (blocks of one diameter of travel). Cases: the lab of dem-lab/5 (box_v=0: the engine saw the lid
# at rest) and of dem-lab/6 (box_v=1), a frictionless box (lateral walls and lid, box_mu=0;
# the strip keeps mu_w), a 4 x longer travel, a 4 x larger specimen (twice as wide
# and high), and the Table 1 sand's wall (mu 0.8, mu_w 0.324, mu_r 0.823, k_n 7.8e6) as the
# control; cob_muwX: the cobbles against a strip of wall friction X (the sweep of mu_w across
# tan phi_i = 0.43: where the failure leaves the wall); cob_murX: the cobbles with a rolling
# resistance X (Table 3 has none: do the wall discs roll?). One engine thread, tests one after the other (about 15 min of CPU at 8 seeds).
# Usage: sh bench/calibration_wall_scatter.sh BUILD_DIR OUT_DIR [SEEDS] [CASES]
. "$(dirname "$0")/timed_run.sh"
build=${1:?build dir}
out=${2:?output dir}
seeds=${3:-8}
cases=${4:-"lab5 lab6 lab6_travel24 lab6_n1200 lab6_n1200_travel24 sand_lab5 sand_lab6"}
mkdir -p "$out"
cob="mu=1 mu_w=0.5 mu_r=0 kn=1e7 stress=50e3"
sand="mu=0.8 mu_w=0.324 mu_r=0.823 kn=7.8e6 stress=50e3"
for c in $cases; do
  case $c in
    lab5) a="$cob box_v=0 n=300 travel=6" ;;
    lab6) a="$cob box_v=1 n=300 travel=6" ;;
    lab6_travel24) a="$cob box_v=1 n=300 travel=24" ;;
    lab6_box_mu0) a="$cob box_v=1 box_mu=0 n=300 travel=6" ;;
    lab6_n1200) a="$cob box_v=1 n=1200 travel=6" ;;
    lab6_n1200_travel24) a="$cob box_v=1 n=1200 travel=24" ;;
    cob_muw*) a="mu=1 mu_w=${c#cob_muw} mu_r=0 kn=1e7 stress=50e3 box_v=1 n=300 travel=6" ;;
    cob_mur*) a="mu=1 mu_w=0.5 mu_r=${c#cob_mur} kn=1e7 stress=50e3 box_v=1 n=300 travel=6" ;;
    sand_lab5) a="$sand box_v=0 n=300 travel=6" ;;
    sand_lab6) a="$sand box_v=1 n=300 travel=6" ;;
    *) echo "unknown case $c"; exit 2 ;;
  esac
  f="$out/$c.txt"
  echo "args: $a" > "$f"
  # shellcheck disable=SC2086
  timed_run "$f" "$build/bench/calibration_probe_bench" wall $a seeds=$seeds curve=1
done
/usr/bin/python3 bench/calibration_wall_scatter.py "$out" $cases
