#!/usr/bin/env bash
# generated/ must be byte-identical to fresh generator output, and two runs
# of the generator must agree byte for byte.
set -u
tfgen=$1; golden=$2
cd "$golden/.."  # CASES names problem files from the project root (tfgen strict examples/strict/...)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
while read -r args; do
  [ -z "$args" ] && continue
  $tfgen $args --out "$tmp/a" >/dev/null || { echo "FAIL: tfgen $args"; fails=$((fails+1)); continue; }
  $tfgen $args --out "$tmp/b" >/dev/null
done < "$golden/CASES"
if ! diff -r "$tmp/a" "$tmp/b" >/dev/null; then echo "FAIL: two runs differ"; fails=$((fails+1)); else echo "ok: two runs are byte-identical"; fi
for f in "$tmp"/a/*; do
  name=$(basename "$f")
  if ! cmp -s "$f" "$golden/$name"; then
    echo "FAIL: generated/$name is stale; refresh with: scripts/refresh_generated.sh"
    fails=$((fails+1))
  fi
done
for f in "$golden"/*.hpp "$golden"/*.json; do
  [ -e "$tmp/a/$(basename "$f")" ] || { echo "FAIL: generated/$(basename "$f") is not produced by CASES"; fails=$((fails+1)); }
done
[ $fails -eq 0 ] && echo "ok: generated/ is up to date"
exit $((fails > 0))
