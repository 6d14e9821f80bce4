#!/bin/bash
# Does a clean clone in another folder get help from ccache? Two clones of COMMIT from REPO, in
# different folders, each built as .ci/setup builds it, with an empty cache directory of their own
# (CCACHE_DIR=WORK/ccache, the user's cache untouched); prints each build's wall time and the
# hit rate of `ccache -s`. Run it for the commit before and after a build change to compare.
# usage: bench/ccache_clone.sh REPO COMMIT WORK    (WORK: an empty folder; takes two full builds)
set -euo pipefail
repo=$1 commit=$2 work=$3
unset CCACHE_BASEDIR  # the build's own setting is measured, not the caller's
export CCACHE_DIR=$work/ccache
rm -rf "$CCACHE_DIR"
echo "# $(date -u +%FT%TZ) $commit; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for clone in first second; do
  dir=$work/$clone-clone-folder/silo
  rm -rf "$dir"
  mkdir -p "$(dirname "$dir")"
  git clone -q "$repo" "$dir"
  git -C "$dir" checkout -q "$commit"
  ccache -z > /dev/null
  start=$(date +%s.%N)
  bash "$dir/.ci/setup" > "$work/$clone.log" 2>&1
  end=$(date +%s.%N)
  echo "$clone clone ($dir): build $(echo "$end - $start" | bc) s; load after $(cut -d' ' -f1-3 /proc/loadavg)"
  ccache -s | grep -E "Hits:|Misses:" | head -2
  rm -rf "$dir/build"
done
