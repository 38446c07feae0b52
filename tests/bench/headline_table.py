#!/usr/bin/env python3
"""The paper's headline on time: MRA* (Alg. 1) against WA-High on the paper's 2D maps, per map,
from bench_speed's per-trial lines (issue 27; docs/benchmarks.md).

    headline_table.py BENCH [--baseline OLD_BENCH] [--rounds N] [--maps Expedition,Octopus]
                      [--problems P] [--slowest K] [--data DIR] [--mra "MRA* (Alg. 1),..."]
                      [--cold]

Each round runs `BENCH --sections 2b --paper-problems P --maps MAP --planners "MRA* (Alg.
1),WA-High" --per-problem 1 --warm-up 1` (bench_speed interleaves the two planners per problem,
one thread, each planner on an engine of its own that first solved every problem once untimed,
so no trial's time holds first-touch page faults; --cold leaves that pass out); with
--baseline, each round runs both binaries, in the order old-new, then new-old.
A trial's time is its median over the rounds. Per map and binary it prints the mean-time ratio
(WA-High mean / MRA* mean), the expansion ratio (WA-High mean expansions / MRA*'s), the
microseconds per expansion of both (summed time / summed expansions), their ratio, the speed-up
over the expansion ratio, and the worst per-problem MRA* / WA-High time ratio; then the same on
the K problems with the most MRA* expansions (the problems that decide MRA*'s mean; chosen by
expansions, which every binary shares, not by time). Every trial must report the same status,
cost and expansions per queue in every round and under both binaries; a difference is printed
and the exit code is 1. Run it alone on the machine: nothing else building or measuring.

--mra names the MRA* planners of bench_speed to measure (default "MRA* (Alg. 1)"; e.g. "MRA*
shared,MRA* (Alg. 1)"): all of them and WA-High run interleaved per problem, and each gets its
rows against WA-High, labelled by its first letters after "MRA* " ("Alg. 1": alg1, "shared":
shar); top K is chosen by the first one's expansions.
"""
import argparse
import re
import statistics
import subprocess
import sys

LINE = re.compile(r"problem (\d+) (.+?)\s+(\S+)\s+t ([0-9.]+) s cpu ([0-9.]+) s cost (\S+) "
                  r"exp([0-9 ]+) repeat (\d+) dropped (\d+)")
WA = "WA-High"


def run(binary, map_name, o):
    args = [binary, "--sections", "2b", "--paper-problems", str(o.problems), "--maps", map_name,
            "--planners", ",".join(o.mra + [WA]), "--per-problem", "1"]
    if not o.cold:
        args += ["--warm-up", "1"]
    if o.data:
        args += ["--data", o.data]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("%s exited %d: %s" % (binary, p.returncode, p.stderr[-400:]))
    trials = {}
    for m in LINE.finditer(p.stderr):
        outcome = (m.group(3), m.group(6), tuple(m.group(7).split()))
        trials[(m.group(2).strip(), int(m.group(1)))] = (float(m.group(4)), outcome)
    if not trials:
        sys.exit("%s printed no trial lines" % binary)
    return trials


def summarise(times, expansions, problems, mra):
    """times[label][problem] (s), expansions[label][problem] over `problems`: the planner labelled
    `mra` against WA-High."""
    t = {l: sum(times[l][i] for i in problems) for l in (mra, WA)}
    e = {l: sum(expansions[l][i] for i in problems) for l in (mra, WA)}
    us = {l: 1e6 * t[l] / e[l] if e[l] else 0.0 for l in (mra, WA)}
    worst = max(problems, key=lambda i: times[mra][i] / times[WA][i])
    return {
        "n": len(problems),
        "mra_mean": t[mra] / len(problems),
        "wa_mean": t[WA] / len(problems),
        "speedup": t[WA] / t[mra],
        "exp_ratio": e[WA] / e[mra],
        "mra_us": us[mra],
        "wa_us": us[WA],
        "worst": times[mra][worst] / times[WA][worst],
        "worst_problem": worst,
    }


def row(map_name, build, subset, s):
    us_ratio = s["mra_us"] / s["wa_us"] if s["wa_us"] else 0.0
    print("%-11s %-10s %-9s %4d %9.4f %9.4f %8.2fx %8.2fx %6.3f %7.3f %7.3f %7.2f %7.2fx (%d)" %
          (map_name, build, subset, s["n"], s["mra_mean"], s["wa_mean"], s["speedup"],
           s["exp_ratio"], s["speedup"] / s["exp_ratio"], s["mra_us"], s["wa_us"], us_ratio,
           s["worst"], s["worst_problem"]))


def main():
    parser = argparse.ArgumentParser(usage=__doc__)
    parser.add_argument("bench")
    parser.add_argument("--baseline")
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--maps", default="Expedition,Octopus")
    parser.add_argument("--problems", type=int, default=100)
    parser.add_argument("--slowest", type=int, default=20)
    parser.add_argument("--data")
    parser.add_argument("--mra", default="MRA* (Alg. 1)")
    parser.add_argument("--cold", action="store_true")
    o = parser.parse_args()
    o.mra = o.mra.split(",")
    builds = [("new", o.bench)] + ([("old", o.baseline)] if o.baseline else [])
    print("%-11s %-10s %-9s %4s %9s %9s %9s %9s %6s %7s %7s %7s %8s" %
          ("map", "build", "problems", "n", "MRA* t", "WA t", "speed-up", "exp rat", "su/er",
           "MRA us", "WA us", "us rat", "worst"))
    print("  (t: mean s per trial; speed-up: WA-High mean t / MRA* mean t; exp rat: WA-High / "
          "MRA* mean expansions; su/er: speed-up / exp rat; us: per expansion; worst: largest "
          "MRA* / WA-High time on one problem (its index))")
    bad = 0
    for map_name in o.maps.split(","):
        runs = {name: [] for name, _ in builds}
        for r in range(o.rounds):
            order = builds if r % 2 == 0 else builds[::-1]
            for name, binary in order:
                runs[name].append(run(binary, map_name, o))
        reference = runs["new"][0]
        for key in sorted(reference):
            outcomes = {t[key][1] for name in runs for t in runs[name] if key in t}
            missing = [name for name in runs for t in runs[name] if key not in t]
            if len(outcomes) != 1 or missing:
                bad += 1
                print("DIFFERS: %s %s problem %d: %s" % (map_name, key[0], key[1],
                                                          sorted(outcomes)))
        labels = o.mra + [WA]
        problems = sorted({i for (label, i) in reference
                           if all((l, i) in reference and reference[(l, i)][1][0] == "solved"
                                  for l in labels)})
        expansions = {l: {i: sum(int(e) for e in reference[(l, i)][1][2]) for i in problems}
                      for l in labels}
        slowest = sorted(problems, key=lambda i: -expansions[o.mra[0]][i])[:o.slowest]
        for mra in o.mra:
            tag = mra.replace("MRA* ", "").replace("(", "").lower().replace(". ", "")[:4]
            for name, _ in builds:
                times = {l: {i: statistics.median(t[(l, i)][0] for t in runs[name])
                             for i in problems} for l in (mra, WA)}
                build = name if len(o.mra) == 1 else name + " " + tag
                row(map_name, build, "all", summarise(times, expansions, problems, mra))
                row(map_name, build, "top%d" % o.slowest,
                    summarise(times, expansions, slowest, mra))
    if bad:
        print("%d trials differ between rounds or binaries" % bad)
        return 1
    print("every trial: same status, cost and expansions per queue in every round%s" %
          (" and under both binaries" if o.baseline else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
