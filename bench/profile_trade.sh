#!/bin/bash
# What the default pipeline's quick profile costs in accuracy and saves in time, against its full
# profile, both run by the same silo: the two profiles' answers side by side, the quick choices
# that can be isolated cheaply taken one at a time (fewer DEM members, by subsets of the full
# ensemble; the FEM filling's mesh and layers; the quick calibration's material), and the cost
# of each stage. Appends the tables to bench/profile_trade_results.md and writes the figures the
# quick profile's report quotes to data/pipelines/accuracy/default_quick.toml.
# Usage: bench/profile_trade.sh [build/bin/silo] [QUICK_DIR FULL_DIR]
#   With two folders: take those runs (each a `silo pipeline --profile P -o DIR` of one commit)
#   instead of running both profiles (the full one takes 45-60 min on 2 cores).
#   FULL_COST=STAGE=SECONDS:WHERE (environment): the from-scratch cost of a full stage that took
#   its work from a cache in the given run (profile_trade.py --full-cost).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/timed_run.sh"
silo=${1:-$here/../build/bin/silo}
quick=${2:-}
full=${3:-}
results=$here/profile_trade_results.md
work=$(mktemp -d)
if [ -z "$quick" ]; then
  quick=$work/quick
  full=$work/full
  echo "== $(date -u +%FT%TZ) $($silo --version), $(nproc) cores: both profiles from an empty folder" >> "$results"
  for p in quick full; do
    echo "- $p profile:" >> "$results"
    timed_run "$work/$p.log" "$silo" pipeline --profile "$p" -o "$work/$p" --threads "$(nproc)"
    grep -E "load average|time: " "$work/$p.log" | sed 's/^/  /' >> "$results"
  done
fi
/usr/bin/python3 "$here/profile_trade.py" "$quick" "$full" --silo "$silo" --work "$work" -o "$results" \
  --toml "$here/../data/pipelines/accuracy/default_quick.toml" ${FULL_COST:+--full-cost "$FULL_COST"}
echo "appended to $results; data/pipelines/accuracy/default_quick.toml written; re-runs in $work"
