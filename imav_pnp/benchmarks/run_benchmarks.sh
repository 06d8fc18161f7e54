#!/usr/bin/env bash
# One command for imav_pnp's benchmarks: accuracy tables (pnp_accuracy) and time per solve
# (imav_pnp_benchmark, Google Benchmark, pinned to one core), written as Markdown.
# Usage: run_benchmarks.sh BUILD_DIR [OUTPUT.md] [TRIALS]
#   BUILD_DIR: a catkin build with imav_pnp (its devel/lib/imav_pnp holds the executables).
set -euo pipefail
build=${1:?usage: run_benchmarks.sh BUILD_DIR [OUTPUT.md] [TRIALS]}
out=${2:-/dev/stdout}
trials=${3:-1000}
bin="$build/devel/lib/imav_pnp"
for exe in pnp_accuracy imav_pnp_benchmark; do
  [ -x "$bin/$exe" ] || { echo "run_benchmarks: $bin/$exe is missing; build imav_pnp first" >&2; exit 1; }
done
status=0
{
  echo "# imav_pnp benchmarks"
  echo
  echo "Produced by \`imav_pnp/benchmarks/run_benchmarks.sh $build\` on $(date -u +%Y-%m-%d) ($(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg))."
  echo
  "$bin/pnp_accuracy" --trials "$trials" || status=$?
  echo "## Time per solve (µs, CPU time, one core; SolvePnp end to end)"
  echo
  echo "| benchmark | CPU µs |"
  echo "| --- | ---: |"
  taskset -c 0 "$bin/imav_pnp_benchmark" --benchmark_min_time=0.5 --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_format=csv 2>/dev/null |
    awk -F, '/_median"/ { gsub(/"/, "", $1); sub(/_median$/, "", $1); printf "| %s | %.1f |\n", $1, $4 }'
} >"$out"
exit $status
