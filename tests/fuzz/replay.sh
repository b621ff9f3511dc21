#!/usr/bin/env bash
# The fuzzers' findings, kept (docs/testing.md): every input under
# regressions/TARGET/ is handed to the target's replay driver (the fuzz
# target without libFuzzer: it aborts on a finding), and to the command
# line that reads such a file, which must refuse it with exactly one line
# on stderr ("error: ..."), exit 2 (or the codes regressions/TARGET/expected
# gives as "NAME RC[,RC]": then one line of output in all) and nothing written.
#   replay.sh TFGEN TFSIM REGRESSIONS_DIR REPLAY_BIN_DIR
set -u
tfgen=$(realpath "$1"); tfsim=$(realpath "$2"); regs=$(realpath "$3"); bin=$(realpath "$4")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0 n=0
command_for() {  # target input out: the command line that reads the input
  case $1 in
    convex_problem) echo "$tfgen" sos "$2" --out "$3" ;;
    strict_problem) echo "$tfgen" strict "$2" --out "$3" ;;
    certificate) echo "$tfgen" sos "$2" --certificate "$2" --out "$3" ;;
    at2) echo "$tfsim" building --record "$2" --out "$3" --quiet ;;
    shard) mkdir -p "$tmp/s"; cp "$2" "$tmp/s/shard.json"; echo "$tfsim" merge --out "$3" "$tmp/s" ;;
  esac
}
for dir in "$regs"/*/; do
  t=$(basename "$dir")
  for f in "$dir"*; do
    name=$(basename "$f")
    [ "$name" = expected ] && continue
    n=$((n+1))
    if ! "$bin/fuzz_replay_$t" "$f" >"$tmp/r" 2>&1; then
      echo "FAIL: $t/$name: the fuzz target finds it again: $(head -3 "$tmp/r")"; fails=$((fails+1)); continue
    fi
    want=2
    [ -f "$dir/expected" ] && w=$(awk -v n="$name" '$1 == n {print $2}' "$dir/expected") && [ -n "$w" ] && want=$w
    rm -rf "$tmp/out" "$tmp/s"
    # shellcheck disable=SC2046
    (cd "$tmp" && timeout 120 $(command_for "$t" "$f" "$tmp/out") >"$tmp/o" 2>"$tmp/e"); rc=$?
    if ! [[ ",$want," == *",$rc,"* ]]; then
      echo "FAIL: $t/$name: exit $rc, expected $want: $(head -3 "$tmp/e")"; fails=$((fails+1))
    elif [ $rc -eq 2 ] && { [ "$(wc -l <"$tmp/e")" -ne 1 ] || ! grep -q "error: " "$tmp/e"; }; then
      echo "FAIL: $t/$name: not one error line: $(head -3 "$tmp/e")"; fails=$((fails+1))
    elif [ $rc -ne 2 ] && [ "$(cat "$tmp/o" "$tmp/e" | wc -l)" -ne 1 ]; then
      echo "FAIL: $t/$name: not one error line: $(head -3 "$tmp/e")"; fails=$((fails+1))
    elif [ -e "$tmp/out" ]; then
      echo "FAIL: $t/$name: the refusal wrote $tmp/out"; fails=$((fails+1))
    else
      echo "ok: $t/$name: exit $rc: $(head -1 "$tmp/e")"
    fi
  done
done
[ $n -gt 0 ] || { echo "FAIL: no regression inputs under $regs"; exit 1; }
[ $fails -eq 0 ] && echo "all $n fuzz regressions passed" || { echo "$fails of $n fuzz regression(s) failed"; exit 1; }
