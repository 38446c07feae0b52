#!/usr/bin/env bash
# MotionBenchMaker's Panda (issue 22): runs configs/mbm/panda_<scenario>.yaml through `mra run`
# and prints per scenario and planner the success rate, mean and median time, raw and processed
# cost (joint-space L2 and the lattice's own Manhattan metric), expansions and collision checks
# per second, and each planner's processed L2 cost over RRT-Connect's on the problems both solve.
# Results go to results/bench/mbm_<scenario>[-TAG]/.
#
#   tests/bench/run_mbm.sh [--problems N] [--time-limit S] [--planners LABEL,...] [--tag TAG]
#                          [--lazy on|off] [--jobs J] [--shard K/N] [--fresh | --resume]
#                          [SCENARIO...]
#
# --problems N takes the first N problems of each scenario (default all 100); --planners runs only
# the planners with these labels (MRA*, WA-MR, WA*, RRT-C, RRT*); --lazy sets the domain's
# lazy_edges (lazy edge evaluation for the lattice planners; otherwise the configs' value);
# --jobs J runs J trials at once (`mra run --jobs`, default 1). An existing output folder is
# never replaced silently: --fresh deletes it first, --resume finishes it (`mra run --resume`:
# recorded trials are kept, e.g. after a run was stopped). Timed: run it alone, under
# `flock -x /tmp/mra-cpu.lock`. Needs ../shared/data.
#
# --shard K/N runs only shard K (0-based) of N of each scenario's trials (`mra run --shard`, a
# hash of planner and problem) into results/bench/mbm_<scenario>[-TAG].shard-K-of-N/, so a long
# campaign runs in chunks; --fresh then deletes only that shard's folder. Once all N shard
# folders of a scenario are there, they are merged (`mra merge`) into
# results/bench/mbm_<scenario>[-TAG]/ (replacing an earlier merge) and the table reads the merge;
# until then it reads this shard.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
problems="" time_limit="" scenarios=() planners="" tag="" fresh="" lazy="" jobs=1 shard="" resume=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --problems) problems="$2"; shift 2 ;;
    --time-limit) time_limit="$2"; shift 2 ;;
    --planners) planners="$2"; shift 2 ;;
    --tag) tag="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --shard) shard="$2"; shift 2
      [[ "$shard" =~ ^([0-9]+)/([0-9]+)$ ]] && ((BASH_REMATCH[1] < BASH_REMATCH[2])) ||
        { echo "run_mbm.sh: --shard K/N with 0 <= K < N" >&2; exit 2; } ;;
    --lazy) lazy="$2"; shift 2
      [[ "$lazy" == on || "$lazy" == off ]] || { echo "run_mbm.sh: --lazy on|off" >&2; exit 2; } ;;
    --fresh) fresh=1; shift ;;
    --resume) resume=1; shift ;;
    -*) echo "run_mbm.sh: unknown option $1" >&2; exit 2 ;;
    *) scenarios+=("$1"); shift ;;
  esac
done
[[ ${#scenarios[@]} -gt 0 ]] ||
  scenarios=(bookshelf_small bookshelf_tall box table_pick table_under_pick)
merged_of() { echo "$root/results/bench/mbm_$1${tag:+-$tag}"; }
shard_dir() { echo "$(merged_of "$1").shard-$2-of-$3"; }
if [[ -n "$shard" ]]; then
  shard_k="${shard%/*}" shard_n="${shard#*/}"
  output_of() { shard_dir "$1" "$shard_k" "$shard_n"; }
else
  output_of() { merged_of "$1"; }
fi
[[ -n "$fresh" && -n "$resume" ]] && { echo "run_mbm.sh: --fresh or --resume, not both" >&2; exit 2; }
if [[ -z "$fresh" && -z "$resume" ]]; then
  for s in "${scenarios[@]}"; do
    if [[ -e "$(output_of "$s")" ]]; then
      echo "run_mbm.sh: $(output_of "$s") exists: pass --fresh to replace it, --resume to finish it," \
        "or another --tag" >&2
      exit 2
    fi
  done
fi
[[ -x "$root/build/bin/mra" ]] || bash "$root/scripts/build.sh" >/dev/null
mra="$root/build/bin/mra"
work="$(mktemp -d)"
trap 'rm -rf "$work"; rm -f "${copy:-}"' EXIT
outs=()
for s in "${scenarios[@]}"; do
  config="$root/configs/mbm/panda_$s.yaml"
  [[ -f "$config" ]] || { echo "run_mbm.sh: no such scenario config: $config" >&2; exit 2; }
  # A copy beside the original, so its relative paths still resolve, with the overrides applied.
  copy="$root/configs/mbm/.bench_$s${tag:+-$tag}.$$.yaml"
  python3 - "$config" "$copy" "$problems" "$time_limit" "$planners" "$lazy" <<'PY'
import re, sys
src, dst, problems, limit, planners, lazy = sys.argv[1:]
text = open(src).read()
if planners:
    wanted = set(planners.split(","))
    kept = []
    for line in text.split("\n"):
        m = re.match(r"^  - \{label: ([^,]+),", line)
        if m and m.group(1) not in wanted:
            continue
        kept.append(line)
    text = "\n".join(kept)
    found = set(re.findall(r"(?m)^  - \{label: ([^,]+),", text))
    if found != wanted:
        sys.exit("run_mbm.sh: --planners: no planner labelled " + ", ".join(sorted(wanted - found)))
    ref = "MRA*" if "MRA*" in wanted else sorted(wanted)[0]
    text = re.sub(r"(?m)^reference: .*$", "reference: " + ref, text)
if problems:
    text = re.sub(r"(?m)^(  folder: .*)$", r"\1\n  count: " + problems, text, count=1)
if limit:
    text = re.sub(r"(?m)^time_limit: \S+", "time_limit: " + limit, text, count=1)
if lazy:
    text = re.sub(r"(?m)^    lazy_edges: .*\n", "", text)
    text = re.sub(r"(?m)^(    motion_step: .*)$",
                  r"\1\n    lazy_edges: " + ("true" if lazy == "on" else "false"), text, count=1)
open(dst, "w").write(text)
PY
  out="$(output_of "$s")"
  [[ -n "$fresh" ]] && rm -rf "$out"
  echo "== $s ==" >&2
  status=0
  again=()
  [[ -n "$resume" && -e "$out" ]] && again=(--resume)
  "$mra" run "$copy" --output "$out" "${again[@]}" --jobs "$jobs" ${shard:+--shard "$shard"} --quiet \
    >"$work/$s.log" 2>&1 || status=$?
  rm -f "$copy"
  if [[ $status -ne 0 ]]; then cat "$work/$s.log" >&2; exit $status; fi
  grep -h "left out" "$work/$s.log" >&2 || true
  if [[ -n "$shard" ]]; then
    parts=()
    for ((k = 0; k < shard_n; ++k)); do
      [[ -e "$(shard_dir "$s" "$k" "$shard_n")/manifest.json" ]] && parts+=("$(shard_dir "$s" "$k" "$shard_n")")
    done
    if [[ ${#parts[@]} -eq $shard_n ]]; then
      rm -rf "$(merged_of "$s")"
      "$mra" merge "${parts[@]}" --output "$(merged_of "$s")" >"$work/$s.merge.log" 2>&1 ||
        { cat "$work/$s.merge.log" >&2; exit 1; }
      echo "run_mbm.sh: $s: merged $shard_n shards into $(merged_of "$s")" >&2
      out="$(merged_of "$s")"
    fi
  fi
  outs+=("$s=$out")
done
python3 "$root/tests/bench/mbm_table.py" "${outs[@]}"
