#!/bin/sh
# Heap (angle of repose) study of issue 5 (bench/calibration_heap_results.md): the scatter over
# seeds of each surface reading against the heap size, the settling criterion and the pour
# time, at the Table 1 calibration point (mu = 0.8, mu_r = 0.72, k_n = 1.12e7 N/m per m).
# Usage (from the repository root, after building calibration_probe_bench):
#   sh bench/calibration_heap_study.sh BUILD_DIR OUT_DIR SEEDS [CONFIG...]
# CONFIG is a name among base n450 n600 n600ke n1000ke ke3e-4 ke1e-3 pour10 surf surf600 surf2
# fast fastlow fast200 fast600;
# default base surf surf600 ke1e-3 pour10. Each writes OUT_DIR/NAME.txt;
# summarise with python3 bench/calibration_heap_summary.py OUT_DIR/*.txt
set -e
. "$(dirname "$0")/timed_run.sh"
build=${1:?build dir}
out=${2:?output dir}
seeds=${3:-8}
shift 3 || true
configs=${*:-base surf surf600 ke1e-3 pour10}
point="mu=0.8 mu_r=0.72 kn=1.12e7"
mkdir -p "$out"
for c in $configs; do
  case $c in
    base) args="n=300" ;;
    n450) args="n=450" ;;
    n600) args="n=600" ;;
    n600ke) args="n=600 ke=1e-3" ;;
    n1000ke) args="n=1000 ke=1e-3" ;;
    ke3e-4) args="n=300 ke=3e-4" ;;
    surf) args="n=300 surface_settle=0.05" ;;
    surf600) args="n=600 surface_settle=0.05" ;;
    surf2) args="n=300 surface_settle=0.05 pour=2" ;;
    fast) args="n=300 inlet=2" ;;
    fastlow) args="n=300 inlet=2 clearance=2" ;;
    fast600) args="n=600 inlet=2 clearance=10" ;;
    fast200) args="n=200 inlet=2" ;;
    ke1e-3) args="n=300 ke=1e-3" ;;
    pour10) args="n=300 pour=10" ;;
    *) echo "unknown config $c" >&2; exit 2 ;;
  esac
  echo "config $c: $point $args seeds=$seeds" > "$out/$c.txt"
  # shellcheck disable=SC2086
  timed_run "$out/$c.txt" "$build/bench/calibration_probe_bench" heap $point $args seeds="$seeds" || true
done
