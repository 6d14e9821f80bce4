#!/usr/bin/env bash
# Cross-engine check of the DEM silo: exercise 2 (data/exercises/ex2_discharge_dem.toml: filling,
# then discharge) as an ensemble in the built-in engine and in LAMMPS (`silo run --engine lammps`),
# compared by bench/dem_lammps_compare.py:
#   - the steady flow rate (ensemble means) within 5 %;
#   - the filled wall pressure profile (mean of both walls, coarse-grained) of each engine inside
#     the other's 5-95 % seed band over 10-90 % of the fill height.
#
#   bench/dem_lammps_crosscheck.sh [build-dir]                  the full scene, 8 seeds each
#   COUNT=2000 SEEDS=4 bench/dem_lammps_crosscheck.sh [build]   a smaller fill (same silo, same outlet)
#
# The built-in ensemble runs two members at a time on one thread each; the LAMMPS ensemble one
# member at a time on RANKS (default 2) MPI ranks. Writes bench/dem_lammps_results.md (the
# figures, the exact commands, wall and CPU times and the load average) and exits 1 if a check
# fails.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
silo="$build/bin/silo"
count="${COUNT:-10000}"
seeds="${SEEDS:-8}"
ranks="${RANKS:-2}"
work="${WORK:-$build/bench-results/dem_lammps_crosscheck_$count}"
report="${REPORT:-$here/bench/dem_lammps_results.md}"
[ -x "$silo" ] || { echo "build silo first: cmake --build $build --target silo" >&2; exit 2; }
command -v lmp >/dev/null || { echo "lmp is missing: install the Debian package lammps" >&2; exit 2; }
mkdir -p "$work"
export OMP_WAIT_POLICY=passive OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
scene="$here/data/exercises/ex2_discharge_dem.toml"
set_count=(--set "dem.particles.count=$count")

timed() {  # name command... -> "$work/name.time" holds wall and CPU seconds
  local name=$1; shift
  /usr/bin/time -f "%e %U %S" -o "$work/$name.time" "$@" > "$work/$name.log" 2>&1 || {
    tail -30 "$work/$name.log" >&2; exit 1; }
}
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
builtin_cmd=("$silo" run "$scene" -o "$work/builtin.h5" --seeds "$seeds" --threads 2 --no-plot "${set_count[@]}")
lammps_cmd=("$silo" run "$scene" -o "$work/lammps.h5" --seeds "$seeds" --threads 1 --engine lammps --ranks "$ranks"
            --no-plot "${set_count[@]}")
timed builtin "${builtin_cmd[@]}"
timed lammps "${lammps_cmd[@]}"
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
/usr/bin/python3 "$here/bench/dem_lammps_compare.py" "$work/builtin.h5" "$work/lammps.h5" \
  --builtin-time "$work/builtin.time" --lammps-time "$work/lammps.time" \
  --commands "${builtin_cmd[*]//$here\//}" "${lammps_cmd[*]//$here\//}" --load "$load_before" "$load_after" \
  --nproc "$(nproc)" --lammps-version "$(lmp -h | awk '/^Large-scale/{print; exit}')" \
  --out "$report"
