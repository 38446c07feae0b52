#!/usr/bin/env bash
# Installs dependencies, builds build/ and runs the quickstart experiment.
# Extra arguments are passed to `mra run` (e.g. --output results/quickstart).
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"

bash scripts/build.sh build
exec build/bin/mra run configs/quickstart.yaml "$@"
