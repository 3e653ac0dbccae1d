#!/bin/sh
# Remesh f1 and f3 to about 20k, 200k and 1M triangles, one process each.
#   scripts/benchmark.sh [BUILD_DIR]
set -e
build=${1:-build}
for surface in f1 f3; do
  for n in 20000 200000 1000000; do
    "$build/bench_remesh" "$surface" "$n" 1
  done
done
