#!/usr/bin/env bash
# Builds a Release tree and runs the 2D benchmark; extra arguments go to bench_grid2d
# (e.g. --problems 20 for a quick look). Needs ../shared/data.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bash "$root/scripts/build.sh" >/dev/null
exec "$root/build/bin/bench_grid2d" "$@"
