#!/usr/bin/env bash
# Every generated header compiles cleanly with g++ and clang++ under strict
# warnings, and with -fno-exceptions -fno-rtti.
set -u
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
flags="-std=c++17 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror -fno-exceptions -fno-rtti -c"
fails=0; count=0
for dir in "$@"; do
  for h in "$dir"/*.hpp; do
    [ -e "$h" ] || continue
    base=$(basename "$h" .hpp)
    case "$base" in cases|compiled_case|robust_cases) continue;; esac
    printf '#include "%s"\nvoid use(const double* i, const double* p, double* o) { %s::eval(i, p, o); }\n' "$h" "$base" > "$tmp/$base.cpp"
    for cxx in g++ clang++; do
      if ! $cxx $flags -O0 "$tmp/$base.cpp" -o "$tmp/$base.o" 2>"$tmp/err"; then
        echo "FAIL: $cxx $h"; head -5 "$tmp/err"; fails=$((fails+1))
      fi
      count=$((count+1))
    done
  done
done
echo "compiled $count header/compiler pairs, $fails failed"
[ $count -gt 0 ] && [ $fails -eq 0 ]
