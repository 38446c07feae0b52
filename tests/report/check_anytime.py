#!/usr/bin/env python3
"""`mra report` anytime section end to end: a synthetic output folder with improving solutions
(records of this host, as {time_s, cost, bound, expansions}, and of older hosts, as
[time_s, cost, expansions] triples), every number of anytime_table.csv and anytime.csv recomputed
here. Usage: check_anytime.py MRA_BINARY"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

INF = math.inf


def quantile(values, q):
    v = sorted(values)
    at = q * (len(v) - 1)
    lo, hi = math.floor(at), math.ceil(at)
    if math.isinf(v[lo]) or math.isinf(v[hi]):
        return INF
    return v[lo] + (at - lo) * (v[hi] - v[lo])


def record(planner, algorithm, problem, status, time_s, cost, solutions=None):
    r = {"schema": 1, "planner": planner, "algorithm": algorithm, "problem": problem, "seed": 1,
         "start": "(%d, 0)" % problem, "goal": "(9, 9)", "status": status, "time_s": time_s,
         "cost": cost, "expansions": [], "total_expansions": 10, "generated": 10,
         "path_states": 3, "memory_bytes": 0}
    if solutions is not None:
        r["solutions"] = solutions
    return r


def main():
    mra = sys.argv[1]
    optimum = [10.0, 20.0, 30.0, 40.0]
    # ARA: new records with bounds; OLD: triples of an older host, no bounds; problem 3 of OLD
    # never solved.
    ara = {
        0: [(0.002, 15.0, 3.0), (0.05, 10.05, 1.5), (0.5, 10.0, 1.0)],
        1: [(0.02, 30.0, 3.0), (2.0, 20.0, 1.0)],
        2: [(0.001, 33.0, 3.0), (0.2, 30.2, 1.0)],
        3: [(0.3, 44.0, 3.0), (20.0, 40.0, 1.0)],
    }
    old = {0: [(0.004, 12.0), (0.4, 10.0)], 1: [(0.03, 21.0)], 2: [(5.0, 30.0)]}
    problem_s = [0.003, 0.0, 0.04, 0.2]
    lines = []
    for p, c in enumerate(optimum):
        lines.append(record("AStar", "astar", p, "solved", 1.0 + p, c))
        s = ara[p]
        # set_problem's time counts in time_s (a lattice planner's) and precedes the solve, whose
        # clock the solutions' times read: the curves place them after it.
        ara_rec = record("ARA", "ara", p, "solved", problem_s[p] + s[-1][0], s[-1][1],
                         [{"time_s": t, "cost": x, "bound": b, "expansions": 5 * (i + 1)}
                          for i, (t, x, b) in enumerate(s)])
        ara_rec.update({"problem_s": problem_s[p], "setup_s": 0.0, "search_s": s[-1][0],
                        "post_s": 0.0})
        lines.append(ara_rec)
        if p in old:
            lines.append(record("OLD", "plugin", p, "solved", old[p][-1][0], old[p][-1][1],
                                [[t, x, 7] for (t, x) in old[p]]))
        else:
            lines.append(record("OLD", "plugin", p, "timeout", 30.0, None))
    with tempfile.TemporaryDirectory() as tmp:
        run = os.path.join(tmp, "run")
        os.makedirs(run)
        with open(os.path.join(run, "trials.jsonl"), "w") as f:
            for r in lines:
                f.write(json.dumps(r) + "\n")
        out = os.path.join(tmp, "rep")
        p = subprocess.run([mra, "report", run, "--output", out, "--no-plots"],
                           capture_output=True, text=True)
        if p.returncode != 0:
            print(p.stdout, p.stderr)
            return 1
        failures = []

        def check(cond, what):
            if not cond:
                failures.append(what)

        steps = {"AStar": {q: [(1.0 + q, optimum[q])] for q in range(4)},
                 "ARA": {q: [(problem_s[q] + t, x) for (t, x, _) in ara[q]] for q in range(4)},
                 "OLD": {q: old.get(q, []) for q in range(4)}}

        def cost_at(s, t):
            c = INF
            for (time, cost) in s:
                if time <= t:
                    c = min(c, cost)
            return c

        with open(os.path.join(out, "anytime_table.csv")) as f:
            rows = {r["planner"]: r for r in csv.DictReader(f)}
        check(set(rows) == {"AStar", "ARA", "OLD"}, "planners %s" % sorted(rows))
        for planner, by in steps.items():
            row = rows[planner]
            check(row["reference"] == "optimum", planner + " reference")
            check(int(row["problems"]) == 4, planner + " problems")
            for t in (0.01, 0.1, 1, 10):
                rel = [cost_at(by[q], t) / optimum[q] for q in range(4)]
                want = quantile(rel, 0.5)
                key = "median_relative_cost_at_%gs" % t
                got = float(row[key]) if row[key] not in ("", "inf") else INF
                check(got == want or abs(got - want) < 1e-9,
                      "%s %s: %s, expected %s" % (planner, key, row[key], want))
                solved = sum(1 for x in rel if not math.isinf(x))
                check(int(row["solved_at_%gs" % t]) == solved, "%s solved at %g" % (planner, t))
            reach = []
            for q in range(4):
                hit = [time for (time, cost) in by[q] if cost <= 1.01 * optimum[q]]
                reach.append(min(hit) if hit else INF)
            want = quantile(reach, 0.5)
            got = row["median_time_to_1pct_s"]
            got = INF if got in ("", "inf") else float(got)
            check(got == want or abs(got - want) < 1e-9,
                  "%s time to 1%%: %s, expected %s" % (planner, got, want))
            check(int(row["reached_1pct"]) == sum(1 for x in reach if not math.isinf(x)),
                  planner + " reached")
        # The curves: every point's median recomputed.
        with open(os.path.join(out, "anytime.csv")) as f:
            points = list(csv.DictReader(f))
        check(len(points) == 3 * 80, "%d curve points" % len(points))
        times = [float(r["time_s"]) for r in points if r["planner"] == "ARA"]
        check(all(a < b for a, b in zip(times, times[1:])), "curve times rise")
        for r in points:
            t = float(r["time_s"])
            rel = [cost_at(steps[r["planner"]][q], t) / optimum[q] for q in range(4)]
            for col, q in (("median_relative_cost", 0.5), ("q25_relative_cost", 0.25),
                           ("q75_relative_cost", 0.75)):
                want = quantile(rel, q)
                got = INF if r[col] == "inf" else float(r[col])
                check(got == want or abs(got - want) < 1e-9,
                      "%s at %g %s: %s, expected %s" % (r["planner"], t, col, got, want))
        with open(os.path.join(out, "report.md")) as f:
            md = f.read()
        check("time to within 1% (median)" in md, "report.md has the anytime table")
        check(os.path.exists(os.path.join(out, "anytime_run.svg")), "the picture")
        with open(os.path.join(out, "anytime_run.svg")) as f:
            check(f.read().count("<polyline") >= 3, "a median line per planner")
        for line in failures[:20]:
            print("FAIL:", line)
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
