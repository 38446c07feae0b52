"""Prints the MotionBenchMaker table from mra output folders: run_mbm.sh's last step.

Arguments: SCENARIO=OUTPUT_DIR ...; each folder's trials.jsonl (times, the Manhattan costs the
domain reports, counters), paths.jsonl (raw paths) and trajectories/ (processed paths) are read.
Times and costs are over the solved trials; "L2" is the path's length in joint space (the sum of
the Euclidean lengths of its segments, radians), "man" the lattice's metric (Manhattan, the edge
cost); expansions and collision checks per second over the solved trials' search time.
"proc L2/RRT-C" is the mean processed L2 cost divided by RRT-Connect's processed L2 cost on the
problems both solved.
"""
import json
import math
import os
import re
import statistics
import sys


def l2(states):
    return sum(math.dist(a, b) for a, b in zip(states, states[1:]))


def parse(line):
    # Lattice states are "a b c", continuous points "(a, b, c)".
    return [float(v) for v in line.strip().strip("()").replace(",", " ").split()]


def load(folder):
    trials = [json.loads(l) for l in open(os.path.join(folder, "trials.jsonl")) if l.strip()]
    raw = {}
    path_file = os.path.join(folder, "paths.jsonl")
    if os.path.exists(path_file):
        for l in open(path_file):
            if l.strip():
                p = json.loads(l)
                raw[(p["planner"], p["problem"])] = [parse(s) for s in p["states"]]
    processed = {}
    tdir = os.path.join(folder, "trajectories")
    if os.path.isdir(tdir):
        for name in os.listdir(tdir):
            m = re.match(r"(.*)-problem(\d+)\.txt$", name)
            if not m:
                continue
            lines = [l for l in open(os.path.join(tdir, name)) if l.strip() and l[0] != "#"]
            processed[(m.group(1), int(m.group(2)))] = [parse(l) for l in lines]
    return trials, raw, processed


def file_label(label):
    return re.sub(r"[^A-Za-z0-9_.]", "_", label)


def main(args):
    header = (f"{'scenario':<17}{'planner':<8}{'success':>8}{'mean t':>9}{'median t':>9}"
              f"{'raw L2':>8}{'proc L2':>8}{'raw man':>8}{'proc man':>9}{'exp/s':>9}"
              f"{'checks/s':>10}{'proc L2/RRT-C':>14}")
    print(header)
    totals = {}
    for arg in args:
        scenario, folder = arg.split("=", 1)
        trials, raw, processed = load(folder)
        planners = []
        for t in trials:
            if t["planner"] not in planners:
                planners.append(t["planner"])
        proc_l2 = {}
        for t in trials:
            if t["status"] != "solved":
                continue
            key = (t["planner"], t["problem"])
            path = processed.get((file_label(t["planner"]), t["problem"])) or raw.get(key)
            if path:
                proc_l2[key] = l2(path)
        for p in planners:
            mine = [t for t in trials if t["planner"] == p]
            ok = [t for t in mine if t["status"] == "solved"]
            agg = totals.setdefault(p, {"n": 0, "ok": 0, "times": []})
            agg["n"] += len(mine)
            agg["ok"] += len(ok)
            agg["times"] += [t["time_s"] for t in ok]
            if not ok:
                print(f"{scenario:<17}{p:<8}{0:>7.1f}%")
                continue
            times = [t["time_s"] for t in ok]
            raw_l2 = [l2(raw[(p, t["problem"])]) for t in ok if (p, t["problem"]) in raw]
            proc = [proc_l2[(p, t["problem"])] for t in ok if (p, t["problem"]) in proc_l2]
            search = sum(t.get("search_s", t["time_s"]) for t in ok) or 1e-12
            exps = sum(t["total_expansions"] for t in ok) / search
            checks = sum(t.get("domain_stats", {}).get("collision_checks", 0) for t in ok) / search
            both = [t["problem"] for t in ok
                    if (p, t["problem"]) in proc_l2 and ("RRT-C", t["problem"]) in proc_l2]
            ratio = (statistics.mean(proc_l2[(p, i)] for i in both) /
                     statistics.mean(proc_l2[("RRT-C", i)] for i in both)) if both else float("nan")
            mean = lambda v: statistics.mean(v) if v else float("nan")
            print(f"{scenario:<17}{p:<8}{100.0 * len(ok) / len(mine):>7.1f}%"
                  f"{statistics.mean(times):>9.4f}{statistics.median(times):>9.4f}"
                  f"{mean(raw_l2):>8.2f}{mean(proc):>8.2f}"
                  f"{mean([t['cost'] for t in ok]):>8.2f}"
                  f"{mean([t.get('processed_cost', t['cost']) for t in ok]):>9.2f}"
                  f"{exps:>9.0f}{checks:>10.0f}{ratio:>14.3f}")
    print()
    print(f"{'all':<17}{'planner':<8}{'success':>8}{'mean t':>9}{'median t':>9}{'within 10 s':>12}")
    for p, agg in totals.items():
        times = agg["times"]
        within = sum(1 for t in times if t <= 10.0)
        print(f"{'':<17}{p:<8}{100.0 * agg['ok'] / max(agg['n'], 1):>7.1f}%"
              f"{statistics.mean(times) if times else float('nan'):>9.4f}"
              f"{statistics.median(times) if times else float('nan'):>9.4f}"
              f"{within:>5}/{agg['n']:<6}")


if __name__ == "__main__":
    main(sys.argv[1:])
