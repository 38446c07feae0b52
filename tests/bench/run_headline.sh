#!/usr/bin/env bash
# The paper's 2D headline on time (issue 27): MRA* (Alg. 1) against WA-High on the paper's maps
# (Expedition, Octopus; 10000x10000, resolutions 1/7/21, w1 = w2 = 3, round-robin, the 100
# problems of configs/paper/table1_map{1,2}.yaml), one thread, planners interleaved per problem.
# Builds bench_speed in build/ and prints tests/bench/headline_table.py's table; extra arguments
# go to it, e.g. --rounds 3, or --baseline OLD_BENCH_SPEED to compare an older engine in the
# same run. Needs ../shared/data. Run it alone on the machine.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --target bench_speed -j"${MRA_JOBS:-2}" >/dev/null
exec python3 "$root/tests/bench/headline_table.py" "$root/build/bin/bench_speed" "$@"
