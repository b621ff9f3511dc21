#!/usr/bin/env bash
# Staleness of a generated page of docs/ (like golden.sh for generated/): runs
# the script that writes it into a temporary directory and diffs the page
# against the checked-in one. Tables and text must be byte-identical; only
# the wall-clock time of the building sweep ("X s on N threads when this page
# was generated") is masked, as it is measured, not computed. Figures are
# gnuplot output: checked to exist as PNG files, not byte-compared. The
# building page's script runs one shard of its Monte Carlo when CTest sets
# TFGEN_BUILDING_MC_SHARD (scripts/building_report.sh, docs/testing.md).
# Usage: docs_stale.sh SCRIPT BUILD_DIR CHECKED_IN_PAGE [GROUND_MOTIONS_DIR]
set -u
script=$1 build=$2 page=$3
[ $# -ge 4 ] && export TFGEN_GROUND_MOTIONS=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TFGEN_DOCS_DIR=$tmp/docs TFGEN_RUNS_DIR=$tmp/runs
mkdir -p "$TFGEN_DOCS_DIR"
start=$(date +%s)
if ! "$script" "$build" >"$tmp/log" 2>&1; then
  echo "FAIL: $script exited $?:"; cat "$tmp/log"; exit 1
fi
echo "$script took $(($(date +%s) - start)) s"
name=$(basename "$page")
mask() { sed -E 's/^[0-9.]+ s on [0-9]+ threads when this page was generated/T s on N threads when this page was generated/' "$1"; }
fails=0
if diff -u <(mask "$page") <(mask "$TFGEN_DOCS_DIR/$name") >"$tmp/diff"; then
  echo "PASS: $name is what $(basename "$script") writes"
else
  echo "FAIL: $page is stale (- checked in, + what $(basename "$script") writes now; rerun the script):"
  cat "$tmp/diff"
  fails=1
fi
# Every figure the page shows was written, as a PNG.
for f in $(grep -o '](figures/[^)]*\.png)' "$page" | sed 's/^](//; s/)$//' | sort -u); do
  if [ "$(head -c 8 "$TFGEN_DOCS_DIR/$f" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; then
    echo "PASS: $f written"
  else
    echo "FAIL: $f not written as a PNG"; fails=1
  fi
done
exit $fails
