#!/usr/bin/env bash
# Time per eval() call (and per 4000-point nu evaluation): the minimum over 15 repetitions of Google Benchmark's
# mean (the VM is shared, so the minimum is the stable statistic).
set -euo pipefail
bench=${1:-build/bench/eval_bench}
"$bench" --benchmark_repetitions=15 --benchmark_min_time=0.2 2>/dev/null |
  awk '$1 ~ /^eval\// && $1 !~ /_(mean|median|stddev|cv)$/ {
         if (!($1 in best) || $2 < best[$1]) { best[$1] = $2; unit[$1] = $3 } }
       END { for (k in best) printf "%s %.1f %s\n", k, best[k], unit[k] }' | sort
