#!/usr/bin/env bash
# Wall time of the symbolic sensitivity analysis (spec section 6, issue 4):
# degrees and nu_{1,J} for one input and for all 11 inputs (n = rho = 3,
# a0 known, k = 3,3,1), and the degrees alone for n = rho = 4, x = eta[1].
# Minimum over 3 runs (the VM is noisy); the code for every nu_ij is written
# too (it is part of what tfgen --sensitivity does).
set -euo pipefail
cd "$(dirname "$0")/.."
tfgen=${1:-build/codegen/tfgen}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
best() {  # best "label" args...
  local label=$1; shift
  local b=""
  for _ in 1 2 3; do
    local t0 t1
    t0=$(date +%s.%N); "$tfgen" "$@" --out "$tmp" >/dev/null; t1=$(date +%s.%N)
    b=$(awk -v a="$t0" -v c="$t1" -v b="$b" 'BEGIN { d = c - a; if (b == "" || d < b) b = d; printf "%.3f", b }')
  done
  printf '| %s | `tfgen %s` | %s |\n' "$label" "$*" "$b"
}
echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo
echo "| what | command | wall s (min of 3) |"
echo "|---|---|---|"
best "n = rho = 3, eta[1]: degrees, nu_{1,12}, code" --n 3 --rho 3 --known a0=0 --sensitivity eta1 --k 3,3,1
best "n = rho = 3, all 11 inputs" --n 3 --rho 3 --known a0=0 --sensitivity all --k 3,3,1
best "n = rho = 3, eta[1]: degrees only" --n 3 --rho 3 --known a0=0 --sensitivity eta1 --k 3,3,1 --degrees-only
best "n = rho = 4, eta[1]: degrees only" --n 4 --rho 4 --sensitivity eta1 --degrees-only
best "n = rho = 4, eta[1]: degrees and code, no closed form" --n 4 --rho 4 --known a0=0 --sensitivity eta1 --k 4,6,4,1 --no-leading
best "n = rho = 5, eta[1]: degrees only" --n 5 --rho 5 --sensitivity eta1 --degrees-only
