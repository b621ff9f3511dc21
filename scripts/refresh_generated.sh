#!/usr/bin/env bash
# Regenerates the checked-in outputs in generated/ from generated/CASES.
set -euo pipefail
cd "$(dirname "$0")/.."
tfgen=${TFGEN:-build/codegen/tfgen}
[ -x "$tfgen" ] || { echo "build tfgen first (cmake --build build)" >&2; exit 1; }
rm -f generated/*.hpp generated/*.json
while read -r args; do
  [ -z "$args" ] && continue
  "$tfgen" $args --out generated >/dev/null
done < generated/CASES
ls generated
