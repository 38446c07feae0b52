#!/usr/bin/env bash
# Installs dependencies, builds build/ and runs the quickstart experiment.
# Each run writes a new folder, results/quickstart-<date>-<time>, so running the demo again never
# meets the results of the last run (the host refuses to write over existing trials).
# Extra arguments are passed to `mra run` (e.g. --output DIR to choose the folder).
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"

bash scripts/build.sh build
output=(--output "results/quickstart-$(date +%Y%m%d-%H%M%S)")
for arg in "$@"; do
  [[ "$arg" == --output* ]] && output=()
done
exec build/bin/mra run configs/quickstart.yaml "${output[@]}" "$@"
