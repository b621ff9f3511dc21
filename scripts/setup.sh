#!/usr/bin/env bash
# Installs the Debian packages tfgen needs on a fresh Debian 12 machine.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake pkg-config clang libclang-rt-14-dev llvm \
  libginac-dev libcln-dev ginac-tools \
  libeigen3-dev libfmt-dev catch2 nlohmann-json3-dev libcli11-dev \
  libboost-dev libbenchmark-dev gnuplot-nox time \
  libsdp-dev python3-sympy python3-cvxopt python3-numpy python3-scipy \
  octave liboctave-dev parallel >/dev/null
