#!/usr/bin/env bash
# Builds a Release tree and runs the search-speed benchmark (issue 8); extra arguments go to
# bench_speed (tables of old and new engines, interleaved; docs/benchmarks.md). The defaults
# take about ten minutes on a loaded machine; the full size is
#   tests/bench/run_speed.sh --problems 50 --paper-problems 100 --growth-problems 20
# Needs ../shared/data.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bash "$root/scripts/build.sh" >/dev/null
exec "$root/build/bin/bench_speed" "$@"
