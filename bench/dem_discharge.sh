#!/usr/bin/env bash
# Wall time of the DEM discharge (issue 4):
#  1. exercise 2 (10 000 discs): filling, settling and discharge until the flow stops, 2 threads;
#  2. an ensemble of 8 members (different packings) of exercise 2, reduced to COUNT discs
#     (default 1000) and 2 s of discharge, 2 cores (the ensemble runner places the members);
#  3. the Beverloo study (bench/beverloo_bench: 7 widths x 2 packings, 1 thread);
# `silo run` draws the discharge plots of each result beside it (<result>_velocity.png,
# <result>_pressure.png, <result>_flow_rate.png; workflows/plots/plot_discharge.py, embedded).
#
#   bench/dem_discharge.sh [build-dir]        everything
#   SKIP_FULL=1 bench/dem_discharge.sh        without the full exercise 2
#
# Figures and plots go to <build-dir>/bench-results/dem_discharge/. The load average is recorded:
# on a shared machine the figures depend on what else runs.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
silo="$build/bin/silo"
out="$build/bench-results/dem_discharge"
mkdir -p "$out"
report="$out/dem_discharge.txt"
count="${COUNT:-1000}"
[ -x "$silo" ] || { echo "build silo first: cmake --build $build --target silo beverloo_bench" >&2; exit 2; }
export OMP_WAIT_POLICY=passive
{
  echo "# DEM discharge timings, $(date -u +%FT%TZ), $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "# $("$silo" --version 2>/dev/null | head -1)"
} > "$report"
timed() {  # name, then the command
  local name="$1"; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > "$out/$name.log" 2>&1 || echo "$name: exit $?" >> "$report"
  t1=$(date +%s.%N)
  printf '%-40s wall %7.1f s\n' "$name" "$(echo "$t1 - $t0" | bc)" >> "$report"
}
if [ -z "${SKIP_FULL:-}" ]; then
  timed ex2_fill_and_discharge "$silo" run "$here/data/exercises/ex2_discharge_dem.toml" -o "$out/ex2_discharge.h5" \
    --threads 2
  grep -E "dem: t = |steady flow rate|drained|JAMMED|stopped at" "$out/ex2_fill_and_discharge.log" >> "$report" || true
fi
timed "ex2_ensemble_8_members_${count}_discs" "$silo" run "$here/data/exercises/ex2_discharge_dem.toml" \
  -o "$out/ex2_ensemble.h5" --threads 2 --seeds 8 --set dem.particles.count="$count" \
  --set dem.discharge.max_time=2.0
if [ -x "$build/bench/beverloo_bench" ]; then
  timed beverloo_study "$build/bench/beverloo_bench" "$out/beverloo.md"
  grep "Fit Q" "$out/beverloo.md" >> "$report" || true
fi
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$report"
cat "$report"
