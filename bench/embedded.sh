#!/usr/bin/env bash
# Embedded numbers of issue 6 for n = rho = 3, a0 = 0 known (docs/benchmarks.md,
# docs/embedded.md):
#   1. code size: `size` of the -Os object of the C variant, double and float,
#      for eval alone, step_euler (with its eval) and step_rk4 (with its eval),
#      x86-64 gcc, and Cortex-M4F (clang --target=thumbv7em-none-eabihf, if clang
#      can target it; a two-line math.h stub stands in for newlib's);
#   2. ns per step: bench/embedded_bench (Google Benchmark), the minimum over
#      15 repetitions of the mean (the VM is shared).
# Usage: bench/embedded.sh [BUILD_DIR]   (default build)
set -euo pipefail
build=${1:-build}
tfgen=$build/codegen/tfgen
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for scalar in double float; do
  "$tfgen" --n 3 --rho 3 --known a0=0 --name ctl --lang c --scalar "$scalar" --step rk4 --out "$tmp/$scalar" >/dev/null
done
printf '#define isfinite(x) __builtin_isfinite(x)\ndouble pow(double, double);\nfloat powf(float, float);\n' > "$tmp/math.h"
mkdir -p "$tmp/stub" && mv "$tmp/math.h" "$tmp/stub/"

unit() {  # unit SCALAR WHAT -> a C file with one external entry point
  local T=$1 what=$2
  case $what in
    eval) printf '#include "ctl_step.h"\nvoid f(const %s* i, const %s* p, %s* o);\nvoid f(const %s* i, const %s* p, %s* o) { ctl_eval(i, p, o); }\n' $T $T $T $T $T $T ;;
    euler|rk4) printf '#include "ctl_step.h"\n%s f(ctl_state* s, %s y, const %s* r, const %s* p, %s h);\n%s f(ctl_state* s, %s y, const %s* r, const %s* p, %s h) { return ctl_step_%s(s, y, r, p, h); }\n' $T $T $T $T $T $T $T $T $T $T "$what" ;;
  esac
}

text() { size "$1" | awk 'NR == 2 {print $1}'; }
have_arm=no
if command -v clang >/dev/null && command -v llvm-size >/dev/null &&
   echo 'int x;' | clang --target=thumbv7em-none-eabihf -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -x c -c - -o /dev/null 2>/dev/null; then
  have_arm=yes
fi
echo "code size (bytes of .text, -Os)"
echo "| scalar | entry point | x86-64 gcc $(gcc -dumpfullversion) | Cortex-M4F clang $(clang --version | head -1 | grep -oE '[0-9]+\.[0-9.]+' | head -1) |"
echo "|---|---|---|---|"
for scalar in double float; do
  for what in eval euler rk4; do
    unit $scalar $what > "$tmp/$scalar/u_$what.c"
    gcc -std=c99 -Os -c "$tmp/$scalar/u_$what.c" -I"$tmp/$scalar" -o "$tmp/$scalar/u_$what.o"
    x86=$(text "$tmp/$scalar/u_$what.o")
    arm=-
    if [ $have_arm = yes ]; then
      clang --target=thumbv7em-none-eabihf -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffreestanding \
        -nostdinc -isystem "$tmp/stub" -std=c99 -Os -c "$tmp/$scalar/u_$what.c" -I"$tmp/$scalar" -o "$tmp/$scalar/a_$what.o"
      arm=$(llvm-size "$tmp/$scalar/a_$what.o" | awk 'NR == 2 {print $1}')
      calls=$(llvm-nm -u "$tmp/$scalar/a_$what.o" | wc -l)
      [ "$calls" -eq 0 ] || arm="$arm + $calls soft-float routines"
    fi
    label=$what; [ $what = eval ] || label="step_$what (with eval)"
    echo "| $scalar | $label | $x86 | $arm |"
  done
done
echo
echo "ns per step (x86-64, -O2, min over 15 repetitions of the mean)"
"$build/bench/embedded_bench" --benchmark_repetitions=15 --benchmark_min_time=0.2 2>/dev/null |
  awk '$1 ~ /^step\// && $1 !~ /_(mean|median|stddev|cv)$/ {
         if (!($1 in best) || $2 < best[$1]) { best[$1] = $2; unit[$1] = $3 } }
       END { for (k in best) printf "%s %.1f %s\n", k, best[k], unit[k] }' | sort
