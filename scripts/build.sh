#!/usr/bin/env bash
# Usage: scripts/build.sh [build-dir] [extra cmake args...]
# Installs dependencies, configures (Release unless overridden) and builds. Works from any
# directory. Parallelism: MRA_JOBS (default 2).
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"

bash scripts/install_deps.sh

build_dir="${1:-build}"
if [[ $# -gt 0 ]]; then
  shift
fi

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" -j"${MRA_JOBS:-2}"
