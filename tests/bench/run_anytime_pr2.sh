#!/usr/bin/env bash
# The anytime measurements on the PR2 arm: configs/anytime/pr2arm_<scene>.yaml (AMRA*-flat, MRA*,
# ARA*), optionally on the first N problems and a shorter time limit, one trial at a time, then
# the table of tests/bench/anytime_pr2_table.py over every scene run into the output folder.
# Usage: run_anytime_pr2.sh [--problems N] [--time-limit S] [--output DIR] [SCENE...]
# (scenes: bookshelf industrial kitchen narrow_passage, default all). Needs ../shared/data and a
# built tree (build/bin/mra). Run it alone on the machine (timings).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
problems=70 limit=60 out="$root/results/anytime_pr2" scenes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --problems) problems="$2"; shift 2 ;;
    --time-limit) limit="$2"; shift 2 ;;
    --output) out="$2"; shift 2 ;;
    bookshelf|industrial|kitchen|narrow_passage) scenes+=("$1"); shift ;;
    *) echo "run_anytime_pr2.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ ${#scenes[@]} -gt 0 ] || scenes=(bookshelf industrial kitchen narrow_passage)
mkdir -p "$out"
for scene in "${scenes[@]}"; do
  src="$root/configs/anytime/pr2arm_$scene.yaml"
  exp="$out/pr2arm_$scene.yaml"
  # Paths are relative to the config's folder: made absolute for the copy.
  sed -e "s|^  count: 70|  count: $problems|" -e "s|^time_limit: .*|time_limit: $limit|" \
      -e "s|\.\./\.\./\.\./shared/data|$root/../shared/data|g" \
      -e "s|scene: \.\./pr2arm/|scene: $root/configs/pr2arm/|" -e "s|^output: .*|output: $out/$scene|" \
      "$src" > "$exp"
  rm -rf "${out:?}/$scene"
  "$root/build/bin/mra" run "$exp" --jobs 1 --quiet
done
dirs=()
for scene in bookshelf industrial kitchen narrow_passage; do
  [ -f "$out/$scene/trials.jsonl" ] && dirs+=("$out/$scene")
done
python3 "$root/tests/bench/anytime_pr2_table.py" "${dirs[@]}"
