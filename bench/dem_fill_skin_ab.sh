#!/bin/sh
# A/B of two silo binaries on the first 12 s of the exercise-2 filling (one thread), run
# alternately back to back so that the machine's load hits both alike; prints user CPU time,
# steps and list rebuilds of each run with the load average.
# Usage: bench/dem_fill_skin_ab.sh OLD_SILO NEW_SILO [ROUNDS=3] [MAX_TIME=12]
set -eu
old=$1; new=$2; rounds=${3:-3}; tmax=${4:-12}
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
echo "# first ${tmax} s of ex2_fill_dem, 1 thread; $(date -u +%FT%TZ)"
echo "binary user_s sys_s steps rebuilds load_before"
i=0
while [ "$i" -lt "$rounds" ]; do
  for b in old new; do
    eval bin=\$$b
    load=$(cut -d' ' -f1-3 /proc/loadavg)
    /usr/bin/time -f "%U %S" -o "$tmp/time" "$bin" run "$here/data/exercises/ex2_fill_dem.toml" \
      -o "$tmp/$b.h5" --threads 1 --no-plot --set dem.settle.max_time="$tmax" \
      --set dem.probes.average_samples=1 >"$tmp/log" 2>&1 || true
    line=$(grep 'list rebuilds' "$tmp/log" | head -1)
    steps=$(echo "$line" | sed -n 's/^dem: \([0-9]*\) steps.*/\1/p')
    reb=$(echo "$line" | sed -n 's/.*; \([0-9]*\) list rebuilds.*/\1/p')
    echo "$b $(cat "$tmp/time") $steps $reb $load"
  done
  i=$((i + 1))
done
rm -rf "$tmp"
