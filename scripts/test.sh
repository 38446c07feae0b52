#!/usr/bin/env bash
# Installs dependencies, builds build/ and runs the whole test suite. Exits non-zero on failure.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"

bash scripts/build.sh build
ctest --test-dir build --output-on-failure --no-tests=error -j"${MRA_JOBS:-2}"
