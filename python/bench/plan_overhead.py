#!/usr/bin/env python3
"""The cost of planning one small grid2d problem from Python against the same trial run by the
`mra` command: wall time per call (median of N) of mra.plan() and of `mra run` on the same
one-trial experiment, and the search time the records report.

Usage: PYTHONPATH=build/python python3 python/bench/plan_overhead.py [BUILD_DIR] [N]
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import mra

SIDE = 256


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    with tempfile.TemporaryDirectory() as tmp:
        # A wall across most of the map: the search has to go around it.
        rows = ["".join("@" if x == SIDE // 2 and y < SIDE - 20 else "." for x in range(SIDE))
                for y in range(SIDE)]
        grid = os.path.join(tmp, "bench.map")
        with open(grid, "w") as f:
            f.write(f"type octile\nheight {SIDE}\nwidth {SIDE}\nmap\n" + "\n".join(rows) + "\n")
        domain = {"plugin": "grid2d", "config": {"map": grid, "resolutions": [1, 5, 15]}}
        problem = {"kind": "list", "problems": [{"start": [8, 8], "goal": [SIDE - 8, 8]}]}
        settings = {"w1": 3, "w2": 3, "resolutions": [1, 5, 15]}
        experiment = os.path.join(tmp, "one.yaml")
        entry = dict(label="MRA", algorithm="mra", **settings)
        with open(experiment, "w") as f:
            f.write("name: bench\ntime_limit: 60\n"
                    f"domain: {json.dumps(domain)}\nproblems: {json.dumps(problem)}\n"
                    f"planners: [{json.dumps(entry)}]\n")
        python_wall, python_search = [], []
        for _ in range(count):
            t0 = time.perf_counter()
            result = mra.plan(domain, problem, planner="mra", **settings)
            python_wall.append(time.perf_counter() - t0)
            python_search.append(result.record["search_s"])
        cli_wall, cli_search = [], []
        for i in range(count):
            out = os.path.join(tmp, f"out{i}")
            t0 = time.perf_counter()
            subprocess.run([os.path.join(build, "bin", "mra"), "run", experiment, "--output", out,
                            "--quiet"], check=True, stdout=subprocess.DEVNULL)
            cli_wall.append(time.perf_counter() - t0)
            cli_search.append(mra.read_trials(out)["search_s"].iloc[0])
        print(f"status {result.status}, cost {result.cost:.3f}, "
              f"{result.total_expansions} expansions, {count} runs each (medians)")
        print(f"mra.plan():  wall {statistics.median(python_wall) * 1e3:8.2f} ms, "
              f"search {statistics.median(python_search) * 1e3:8.3f} ms")
        print(f"mra run:     wall {statistics.median(cli_wall) * 1e3:8.2f} ms, "
              f"search {statistics.median(cli_search) * 1e3:8.3f} ms")
        print(f"ratio (Python / command): wall "
              f"{statistics.median(python_wall) / statistics.median(cli_wall):.2f}, search "
              f"{statistics.median(python_search) / statistics.median(cli_search):.2f}")


if __name__ == "__main__":
    main()
