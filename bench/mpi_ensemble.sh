#!/bin/bash
# The MPI task farm (workflows/src/mpi_farm.hpp) on exercise 2's filling: one ensemble of
# MEMBERS members at `mpirun -np 1` (one thread) and at `mpirun -np 2` (one thread a rank),
# timed; checks with h5diff that every member is the same in both (the provenance and the
# timing scalars left out), and writes the figures to OUT: speed-up, runs per hour against
# ranks, and a model beyond the ranks measured.
#
# usage: bench/mpi_ensemble.sh [--silo PATH] [--members M] [--count N] [--out FILE] [--work DIR]
#   --silo     the silo program (default build/bin/silo)
#   --members  ensemble members (default 8)
#   --count    discs per member (default 10000, the exercise's; a smaller count is a reduced run,
#              labelled so in OUT)
#   --out      the figures (default bench/mpi_results.md)
#   --work     folder of the results and logs (default a new folder under /tmp)
# Extra mpirun options from MPIRUN_FLAGS (e.g. "--oversubscribe"). The machine should be quiet:
# on a shared one the times are upper bounds, and the load average is recorded beside them.
set -euo pipefail
cd "$(dirname "$0")/.."
silo=build/bin/silo members=8 count=10000 out=bench/mpi_results.md work=
while (($#)); do
  case $1 in
    --silo) silo=$2; shift 2 ;;
    --members) members=$2; shift 2 ;;
    --count) count=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    *) echo "mpi_ensemble.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
done
[[ $members =~ ^[0-9]+$ && $members -ge 2 ]] || { echo "mpi_ensemble.sh: --members $members: expected 2 or more" >&2; exit 2; }
[[ $count =~ ^[0-9]+$ && $count -ge 1 ]] || { echo "mpi_ensemble.sh: --count $count: expected a positive number" >&2; exit 2; }
for tool in mpirun h5diff bc "$silo"; do
  command -v "$tool" > /dev/null || { echo "mpi_ensemble.sh: $tool not found (.ci/debian-packages.txt)" >&2; exit 2; }
done
work=${work:-$(mktemp -d /tmp/silo_mpi_ensemble.XXXXXX)}
mkdir -p "$work"
# Open MPI refuses to run as root (a CI container) unless told twice (Open MPI's mpirun(1)).
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMP_WAIT_POLICY=passive
scene=data/exercises/ex2_fill_dem.toml
args=(run "$scene" --seeds "$members" --threads 1 --no-plot --set "dem.particles.count=$count")
label="full: $count discs, $members members"
[ "$count" -eq 10000 ] || label="REDUCED: $count discs (the exercise has 10 000), $members members"

# Wall time of one ensemble at `ranks` ranks, in seconds; its log in WORK/np<ranks>.log.
time_ensemble() {
  local ranks=$1 start end
  start=$(date +%s.%N)
  # shellcheck disable=SC2086  # MPIRUN_FLAGS is a list of options
  mpirun -np "$ranks" ${MPIRUN_FLAGS:-} "$silo" "${args[@]}" -o "$work/np$ranks.h5" > "$work/np$ranks.log" 2>&1 ||
    { echo "mpi_ensemble.sh: the run at -np $ranks failed; its log: $work/np$ranks.log" >&2; exit 1; }
  end=$(date +%s.%N)
  printf '%.1f\n' "$(echo "$end - $start" | bc)"
}

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
echo "mpi_ensemble.sh: $label; work in $work; load average $load_before" >&2
t1=$(time_ensemble 1)
echo "  -np 1: $t1 s" >&2
t2=$(time_ensemble 2)
echo "  -np 2: $t2 s" >&2
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

# Members identical: each /members/<i> of the two results, the provenance and the scalars that
# time the run (not its physics) left out; h5diff's paths are relative to the objects compared.
exclude=(--exclude-path /provenance)
for s in wall_time_s simulation_time_s simulation_cpu_s ns_per_particle_step; do exclude+=(--exclude-path "/scalars/$s"); done
identical=0
for ((i = 0; i < members; i++)); do
  if h5diff -q "${exclude[@]}" "$work/np1.h5" "$work/np2.h5" "/members/$i" "/members/$i"; then
    identical=$((identical + 1))
  else
    echo "  member $i differs between -np 1 and -np 2" >&2
  fi
done

# Mean time of a member (from the logs' "done on rank r in T s"), each rank's share.
member_mean() { grep -o 'done on rank [0-9]* in [0-9.]* s' "$1" | awk '{s += $6; n++} END {printf "%.1f", s / n}'; }
m1=$(member_mean "$work/np1.log") m2=$(member_mean "$work/np2.log")

# A model of T(N) for N ranks, one core each: T(N) = s + ceil(M / N) t, with t a member's time
# alone on a core (the mean member at -np 1) and s the rest of T(1) = s + M t, which does not
# shrink with the ranks (mpirun's start, reading the scene, rank 0's gathering and the band).
# The -np 2 run tests it: its members take longer than t only if the two ranks did not have
# two cores to themselves (the contention, m2 / m1, is 1 on a quiet machine).
t=$m1
s=$(printf '%.1f' "$(echo "scale=6; x = $t1 - $members * $t; if (x < 0) x = 0; x" | bc)")
predicted2=$(printf '%.1f' "$(echo "scale=3; $s + $(((members + 1) / 2)) * $t" | bc)")
contention=$(printf '%.2f' "$(echo "scale=4; $m2 / $m1" | bc)")
speedup=$(printf '%.2f' "$(echo "scale=4; $t1 / $t2" | bc)")
rph() { printf '%.0f' "$(echo "scale=3; 3600 * $members / $1" | bc)"; }
{
  echo "# MPI task farm: exercise 2 ensemble at -np 1 and -np 2"
  echo
  echo "Made by \`bench/mpi_ensemble.sh --members $members --count $count\` on $(date -u +%F) ($(nproc) cores,"
  echo "silo $("$silo" --version 2>/dev/null | awk '{print $NF}' | tr -d '()')): \`mpirun -np N silo ${args[*]}\`."
  echo "**$label.** Load average $load_before before, $load_after after: on a machine shared with"
  echo "other work the times are upper bounds and the speed-up is what was left of two cores."
  echo
  echo "| ranks (1 thread each) | wall time (s) | mean member (s) | runs per hour | speed-up |"
  echo "|---|---|---|---|---|"
  echo "| 1 | $t1 | $m1 | $(rph "$t1") | 1 |"
  echo "| 2 | $t2 | $m2 | $(rph "$t2") | $speedup |"
  echo
  echo "Members identical at -np 1 and -np 2 (h5diff of /members/<i>, provenance and timing scalars"
  echo "left out): **$identical of $members**."
  echo
  echo "## Beyond two ranks (a model, not a measurement)"
  echo
  echo "Members are independent and rank i runs members i, i + N, ...: T(N) = s + ceil(M / N) t, with"
  echo "t = $t s a member alone on a core (the mean member at -np 1) and s = $s s the rest of T(1), which"
  echo "does not shrink with N (mpirun's start, reading the scene, rank 0's gathering and the band)."
  echo "At N = 2 it predicts $predicted2 s against $t2 s measured; a member took $contention times as long"
  echo "at -np 2 as at -np 1 (1 when the two ranks have two cores to themselves; more is the share"
  echo "of the machine that other work took). The model holds while each rank has a core of its own"
  echo "and the members fit in a node's memory (one member's state is MBs); ranks beyond M stay"
  echo "idle, so runs per hour grow as 3600 N / t for M a multiple of N. Rank 0 receives every"
  echo "member's result file (a few MB each) and computes the band: that part grows with M, not N."
  echo
  echo "| ranks N | members M | modelled wall time (s) | runs per hour |"
  echo "|---|---|---|---|"
  for n in 1 2 4 8 16 32; do
    sizes=("$members")
    [ $((4 * n)) -eq "$members" ] || sizes+=($((4 * n)))  # and enough members to keep N ranks busy
    for m in "${sizes[@]}"; do
      tn=$(printf '%.1f' "$(echo "scale=3; $s + $(((m + n - 1) / n)) * $t" | bc)")
      echo "| $n | $m | $tn | $(printf '%.0f' "$(echo "scale=3; 3600 * $m / $tn" | bc)") |"
    done
  done
} > "$out"
echo "mpi_ensemble.sh: wrote $out (members identical: $identical of $members)" >&2
[ "$identical" -eq "$members" ]
