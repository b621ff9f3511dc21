#!/usr/bin/env bash
# Installs the Debian packages tfgen needs on a fresh Debian 12 machine.
#   scripts/setup.sh          what the main job uses: the compilers, the
#                             libraries of tfgen and tfsim, CSDP, gnuplot;
#                             and NumPy, for the Python package (import tfgen)
#   scripts/setup.sh --tests  also what the tests and benchmarks use: Catch2,
#                             Google Benchmark, the SymPy/cvxopt/SciPy peers,
#                             Octave (the MEX tests), GNU parallel, Slurm
#                             and munge (a one-node cluster for the job
#                             array), the libFuzzer runtime and LLVM tools,
#                             pytest (the Python package's tests)
set -euo pipefail
tests=0
for a in "$@"; do
  case "$a" in
    --tests) tests=1 ;;
    *) echo "setup.sh: error: unknown option '$a' (use --tests)" >&2; exit 2 ;;
  esac
done
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
main=(build-essential cmake pkg-config clang
      libginac-dev libcln-dev libeigen3-dev libfmt-dev nlohmann-json3-dev libcli11-dev
      libboost-dev libsdp-dev gnuplot-nox python3-numpy)
test=(catch2 libbenchmark-dev libclang-rt-14-dev llvm time
      python3-sympy python3-cvxopt python3-scipy
      octave liboctave-dev parallel slurm-wlm munge python3-pytest)
pkgs=("${main[@]}")
if [ "$tests" = 1 ]; then pkgs+=("${test[@]}"); fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${pkgs[@]}" >/dev/null
