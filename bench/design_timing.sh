#!/bin/bash
# Times `silo design` on the example (data/design/table1_sand.toml, 30 cases, each at the
# calibration's parameters and at each of them +-1 se: 480 distinct runs) at its quick mesh,
# from an empty folder, two runs at a time on two cores; then the full mesh on the one-outlet,
# nominal-material subset (--set design.uncertainty.enabled=false, one outlet width), from
# which the full design's time is projected (runs scale with cases x materials). Appends the
# loads, outputs and times to bench/design_timing.log; bench/design_results.md holds the figures.
# Usage: bench/design_timing.sh [build/bin/silo]
set -u
here=$(cd "$(dirname "$0")" && pwd)
. "$here/timed_run.sh"
silo=${1:-$here/../build/bin/silo}
scene=$here/../data/design/table1_sand.toml
log=$here/design_timing.log
work=$(mktemp -d)
echo "== $(date -u +%FT%TZ) $($silo --version), $(nproc) cores" >> "$log"
echo "-- quick mesh, the whole example" >> "$log"
timed_run "$log" nice -n 15 "$silo" design "$scene" -o "$work/quick" --threads 2
echo "-- full mesh, nominal material, outlet B = 1 m (15 cases)" >> "$log"
timed_run "$log" nice -n 15 "$silo" design "$scene" -o "$work/full_subset" --threads 2 \
  --set design.mesh=full --set design.uncertainty.enabled=false --set "design.outlet_widths=[1.0]"
grep -h "runs:" "$log" | tail -2
rm -rf "$work"
