#!/usr/bin/env bash
# Speed of the DEM engine against LAMMPS on the same settled packing of exercise 2
# (data/bench/ex2_settled.toml: 10 000 discs, Table 3 in the kN reading, linear spring with
# per-pair damping for e = 0.3, tangential damping half the normal, 5000 steps from rest).
#
#   bench/dem_vs_lammps.sh [build-dir]          settled packing, 1 and 2 threads, and LAMMPS
#   FILL=1 bench/dem_vs_lammps.sh [build-dir]   also the whole filling of exercises 1A and 2
#
# Installs the Debian package `lammps` if `lmp` is missing (.ci/setup installs it too). Figures go
# to <build-dir>/bench-results/dem_vs_lammps.txt. Speed on a shared machine depends on what else
# runs: the load average is recorded with the figures; measure on a quiet machine. On a busy
# machine set OMP_WAIT_POLICY=passive (spinning threads then crawl); the default suits a quiet one.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
silo="$build/bin/silo"
out_dir="$build/bench-results"
work="$out_dir/dem_vs_lammps"
mkdir -p "$work"
report="$out_dir/dem_vs_lammps.txt"
[ -x "$silo" ] || { echo "build silo first: cmake --build $build --target silo" >&2; exit 2; }

if ! command -v lmp >/dev/null 2>&1; then
  echo "installing the Debian package lammps (for this benchmark only)" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends lammps >/dev/null
fi

scene="$here/data/bench/ex2_settled.toml"
packing="$here/data/bench/ex2_settled_packing.csv"
dt=$(awk -F= '/^dt *=/{gsub(/ /,"",$2); print $2}' "$scene")
steps=$(awk -F= '/^steps *=/{gsub(/ /,"",$2); print $2}' "$scene")

# LAMMPS data file: atom_style sphere columns are id type diameter density x y z.
/usr/bin/python3 - "$packing" "$work/packing.data" <<'PY'
import sys
rows = [l.strip().split(',') for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
rows = [r for r in rows if r[0] != 'x']
with open(sys.argv[2], 'w') as f:
    f.write('settled packing of exercise 2 (from the silo bench)\n\n%d atoms\n1 atom types\n\n' % len(rows))
    f.write('-2.6 2.6 xlo xhi\n-0.2 26.0 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n')
    for i, (x, y, d) in enumerate(rows, 1):
        f.write('%d 1 %s 1607 %s %s 0\n' % (i, d, x, y))
PY

cat > "$work/in.settled" <<IN
# Same packing, contact law and time step as data/bench/ex2_settled.toml.
dimension 2
units si
atom_style sphere
boundary f f p
comm_modify vel yes
newton off
read_data packing.data
set type 1 density/disc 1607
pair_style granular
# hooke k_n damp + tsuji: damp 0.2026 gives e = 0.3 for a linear spring; tangential damping 0.5 of it
pair_coeff * * hooke 1.0e7 0.2026 tangential linear_history 1.0e6 0.5 1.0 damping tsuji
fix walls all wall/gran granular hooke 1.5e7 0.2026 tangential linear_history 1.5e6 0.5 0.5 damping tsuji xplane -2.5 2.5
fix base all wall/gran granular hooke 1.5e7 0.2026 tangential linear_history 1.5e6 0.5 0.5 damping tsuji yplane 0.0 NULL
fix grav all gravity 9.81 vector 0 -1 0
fix nve all nve/sphere disc
fix flat all enforce2d
neighbor 0.03 bin
neigh_modify delay 0
timestep $dt
thermo 1000
run $steps
IN

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
(cd "$work" && OMP_NUM_THREADS=1 /usr/bin/time -v lmp -in in.settled -log lammps.log > lammps.out 2> lammps.time)
lmp_loop=$(awk '/^Loop time of/{print $4}' "$work/lammps.log" | tail -1)
lmp_mem=$(awk -F: '/Maximum resident/{gsub(/ /,"",$2); print $2}' "$work/lammps.time")
lmp_ns=$(/usr/bin/python3 -c "print(f'{$lmp_loop*1e9/($steps*10000):.1f}')")

run_silo() {  # threads -> "ns_per_particle_step peak_kB"
  local t=$1
  /usr/bin/time -v "$silo" run "$scene" -o "$work/silo_t$t.h5" --threads "$t" --no-plot \
      > "$work/silo_t$t.log" 2> "$work/silo_t$t.time" || { cat "$work/silo_t$t.time" >&2; exit 1; }
  local ns mem
  ns=$("$silo" show --json "$work/silo_t$t.h5" | /usr/bin/python3 -c "import json,sys; print('%.1f' % json.load(sys.stdin)['scalars']['ns_per_particle_step'])")
  mem=$(awk -F: '/Maximum resident/{gsub(/ /,"",$2); print $2}' "$work/silo_t$t.time")
  echo "$ns $mem"
}
read -r s1 m1 < <(run_silo 1)
read -r s2 m2 < <(run_silo 2)
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

{
  echo "# DEM speed: settled packing of exercise 2 (10 000 discs, $steps steps, dt = $dt s)"
  echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(nproc) cores; load average before: $load_before, after: $load_after"
  echo "# silo $("$silo" --version 2>/dev/null | head -1); $(lmp -h 2>/dev/null | awk '/^Large-scale/{print; exit}')"
  printf "%-28s %12s %14s %12s\n" engine ns/particle-step peak_memory_MB vs_lammps_1
  printf "%-28s %12s %14.1f %12s\n" "lammps (1 process)" "$lmp_ns" "$(echo "$lmp_mem/1024" | bc -l)" "1.00"
  printf "%-28s %12s %14.1f %12.2f\n" "silo (1 thread)" "$s1" "$(echo "$m1/1024" | bc -l)" "$(echo "$lmp_ns/$s1" | bc -l)"
  printf "%-28s %12s %14.1f %12.2f\n" "silo (2 threads)" "$s2" "$(echo "$m2/1024" | bc -l)" "$(echo "$lmp_ns/$s2" | bc -l)"
  printf "silo speed-up 1 -> 2 threads: %.2f\n" "$(echo "$s1/$s2" | bc -l)"
  echo "targets: <= 20 ns per particle-step and >= 6x LAMMPS on 1 thread, >= 1.9x from 1 to 2 threads"
} | tee "$report"

if [ "${FILL:-0}" = 1 ]; then
  for ex in ex1a_dem ex2_fill_dem; do
    OMP_WAIT_POLICY=passive /usr/bin/time -v "$silo" run "$here/data/exercises/$ex.toml" -o "$work/$ex.h5" --threads 2 --no-plot \
        > "$work/$ex.log" 2> "$work/$ex.time"
    "$silo" show --json "$work/$ex.h5" | /usr/bin/python3 -c "
import json, sys
s = json.load(sys.stdin)['scalars']
print('$ex (2 threads): wall %.0f s, %.1f ns/particle-step, %d particles, settled %d' % (
    s['wall_time_s'], s['ns_per_particle_step'], s['particles'], s['settled']))" | tee -a "$report"
  done
fi
echo "wrote $report"
