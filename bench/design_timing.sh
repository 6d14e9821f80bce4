#!/bin/bash
# Times `silo design` on the example (data/design/table1_sand.toml, 30 cases: 5 slenderness
# ratios x 3 bottoms x the 1 m outlet centred or eccentric, each at the calibration's
# parameters and at each of them +-1 se) at its quick mesh, from an empty folder, two runs at a
# time on two cores; then the full mesh on nominal-material subsets
# (--set design.uncertainty.enabled=false), from which the full design's time is projected
# (runs scale with cases x materials; an eccentric case's full model costs about twice). Appends the
# loads, the runs' summary and failures and the times to bench/design_timing.log;
# bench/design_results.md holds the figures.
# Usage: bench/design_timing.sh [build/bin/silo]
set -u
here=$(cd "$(dirname "$0")" && pwd)
. "$here/timed_run.sh"
silo=${1:-$here/../build/bin/silo}
scene=$here/../data/design/table1_sand.toml
log=$here/design_timing.log
work=$(mktemp -d)
# timed_run into a scratch file, then the lines that matter into the log.
timed() {
  : > "$work/out"
  timed_run "$work/out" "$@"
  grep -E "load average|time: |runs: |FAILED|run failed" "$work/out" >> "$log"
}
echo "== $(date -u +%FT%TZ) $($silo --version), $(nproc) cores" >> "$log"
echo "-- quick mesh, the whole example" >> "$log"
timed nice -n 15 "$silo" design "$scene" -o "$work/quick" --threads 2
echo "-- full mesh, nominal material, centred outlet (15 cases)" >> "$log"
timed nice -n 15 "$silo" design "$scene" -o "$work/full_subset" --threads 2 \
  --set design.mesh=full --set design.uncertainty.enabled=false --set "design.outlet_eccentricities=[0]"
echo "-- full mesh, nominal material, eccentric outlet, h_c/d_c 0.5 and 4 (6 cases)" >> "$log"
timed nice -n 15 "$silo" design "$scene" -o "$work/full_b05" --threads 2 --set design.mesh=full \
  --set design.uncertainty.enabled=false --set "design.outlet_eccentricities=[0.3]" --set "design.slenderness=[0.5,4.0]"
echo "-- FEM/EN of the zone maxima, quick / full mesh (the full_b05 cases)" >> "$log"
/usr/bin/python3 - "$work/quick/design.csv" "$work/full_b05/design.csv" >> "$log" <<'PY'
import csv, sys
quick = list(csv.DictReader(open(sys.argv[1])))
keys = ("slenderness_hc_over_dc", "hopper_half_angle_deg", "outlet_width_m", "outlet_eccentricity_eo_over_dc")
for f in csv.DictReader(open(sys.argv[2])):
    q = next(r for r in quick if all(float(r[k]) == float(f[k]) for k in keys))
    cells = ["%s %.2f / %.2f" % (t, float(q["ratio_fem_en_" + t]), float(f["ratio_fem_en_" + t]))
             for s in ("filled", "discharge") for z in ("wall", "transition", "hopper")
             for t in ["%s_%s" % (s, z)]]
    print(f["label"], "|", "; ".join(cells))
PY
grep -h "runs:" "$log" | tail -3
rm -rf "$work"
