#!/usr/bin/env bash
# The paper's 7D experiment (Table 2) on our four PR2 scenes: runs configs/pr2arm/<scene>.yaml
# through `mra run` and prints per scene and planner the success rate, mean and median time,
# mean raw and processed cost, expansions per second and collision checks per expansion, beside
# the paper's numbers. Results go to results/bench/pr2arm_<scene>/.
#
#   tests/bench/run_pr2arm.sh [--problems N] [--time-limit S] [--jobs J] [--baselines]
#                             [--planners LABEL,...] [--tag TAG] [--fresh | --resume] [SCENE...]
#
# --planners runs only the planners with these labels (e.g. MRA* alone, to save time); --tag
# TAG writes to results/bench/pr2arm_<scene>-TAG, so an earlier run is kept for a comparison.
# An existing output folder is never replaced silently: --fresh deletes it first, --resume
# finishes it (`mra run --resume`: recorded trials are kept), and without either the script
# stops before running anything.
#
# --baselines runs configs/baselines/pr2arm_<scene>.yaml instead: the same scenes and problems
# with every planner of the paper's Table 2 (MRA*, WA-AD, WA-MR, RRT-Connect, RRT*).
# --problems and --time-limit override the configs' 70 problems and 60 s (for a shorter run);
# the default scenes are kitchen, bookshelf, industrial and narrow_passage. Needs ../shared/data.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
problems="" time_limit="" jobs=1 scenes=() configs="configs/pr2arm" prefix="" planners="" tag=""
existing=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --problems) problems="$2"; shift 2 ;;
    --time-limit) time_limit="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --planners) planners="$2"; shift 2 ;;
    --tag) tag="$2"; shift 2 ;;
    --fresh | --resume) existing="$1"; shift ;;
    --baselines) configs="configs/baselines" prefix="pr2arm_"; shift ;;
    -*) echo "run_pr2arm.sh: unknown option $1" >&2; exit 2 ;;
    *) scenes+=("$1"); shift ;;
  esac
done
[[ ${#scenes[@]} -gt 0 ]] || scenes=(kitchen bookshelf industrial narrow_passage)
output_of() { echo "$root/results/bench/pr2arm_${prefix:+baselines_}$1${tag:+-$tag}"; }
if [[ -z "$existing" ]]; then
  for scene in "${scenes[@]}"; do
    if [[ -e "$(output_of "$scene")" ]]; then
      echo "run_pr2arm.sh: $(output_of "$scene") exists: pass --fresh to replace it," \
        "--resume to finish it, or another --tag" >&2
      exit 2
    fi
  done
fi
[[ -x "$root/build/bin/mra" ]] || bash "$root/scripts/build.sh" >/dev/null
mra="$root/build/bin/mra"
work="$(mktemp -d)"
trap 'rm -rf "$work"; rm -f "${copy:-}"' EXIT
outs=()
for scene in "${scenes[@]}"; do
  config="$root/$configs/$prefix$scene.yaml"
  [[ -f "$config" ]] || { echo "run_pr2arm.sh: no such scene config: $config" >&2; exit 2; }
  # A copy beside the original, so its relative paths still resolve, with the overrides applied.
  # Named per run, so runs of one scene side by side do not share it.
  copy="$root/$configs/.bench_$scene${tag:+-$tag}.$$.yaml"
  python3 - "$config" "$copy" "$problems" "$time_limit" "$planners" <<'PY'
import re, sys
src, dst, problems, limit, planners = sys.argv[1:]
text = open(src).read()
if planners:
    wanted = set(planners.split(","))
    lines, kept = text.split("\n"), []
    for line in lines:
        m = re.match(r"^  - \{label: ([^,]+),", line)
        if m and m.group(1) not in wanted:
            continue
        kept.append(line)
    text = "\n".join(kept)
    found = set(re.findall(r"(?m)^  - \{label: ([^,]+),", text))
    if found != wanted:
        sys.exit("run_pr2arm.sh: --planners: no planner labelled " + ", ".join(sorted(wanted - found)))
    text = re.sub(r"(?m)^reference: .*$", "reference: " + sorted(wanted)[0], text)
    text = re.sub(r"(?ms)^pictures:\n(  .*\n)*", "", text)
if problems:
    text = re.sub(r"(?m)^  count: \d+", "  count: " + problems, text, count=1)
if limit:
    text = re.sub(r"(?m)^time_limit: \S+", "time_limit: " + limit, text, count=1)
open(dst, "w").write(text)
PY
  out="$(output_of "$scene")"
  resume=()
  [[ "$existing" == --fresh ]] && rm -rf "$out"
  [[ "$existing" == --resume && -e "$out" ]] && resume=(--resume)
  echo "== $scene ==" >&2
  status=0
  "$mra" run "$copy" --output "$out" "${resume[@]}" --quiet --jobs "$jobs" >"$work/$scene.log" 2>&1 ||
    status=$?
  rm -f "$copy"
  if [[ $status -ne 0 ]]; then cat "$work/$scene.log" >&2; exit $status; fi
  outs+=("$scene=$out")
done
python3 "$root/tests/bench/pr2arm_table.py" "${outs[@]}"
