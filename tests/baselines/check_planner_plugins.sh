#!/usr/bin/env bash
# The baseline planners are plugins, not host code: the mra binary does not link OMPL, and
# `mra plugins` lists each given planner id on a line that says "planner".
#   check_planner_plugins.sh MRA_BIN ID...
set -euo pipefail
mra=$1
shift
if ldd "$mra" | grep -i ompl; then
  echo "FAIL: $mra links OMPL (the lines above)" >&2
  exit 1
fi
listing=$("$mra" plugins)
status=0
for id in "$@"; do
  # The id as a whole word (rrt_star is not rrt_star_x), on a line naming the kind.
  if ! grep -E "(^|[[:space:]])${id}([[:space:]]|$)" <<<"$listing" | grep -q planner; then
    echo "FAIL: 'mra plugins' lists no planner '$id'" >&2
    status=1
  fi
done
if [[ $status -ne 0 ]]; then
  echo "--- mra plugins:" >&2
  echo "$listing" >&2
fi
exit $status
