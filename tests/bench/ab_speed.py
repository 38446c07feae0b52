#!/usr/bin/env python3
"""Old against new engine: runs two bench_speed binaries (built from two commits) in turn, in
one run, and prints each planner's time per expansion under both and their ratio.

    ab_speed.py OLD_BENCH NEW_BENCH [--rounds N] -- BENCH_SPEED_ARGS...

Each round runs both binaries with the same arguments (and --per-problem 1), in the order
old-new, then new-old, so drift in the machine's load hits both alike. A trial's time is its
median over the rounds; a planner's time per expansion sums its trials. Every trial must report
the same status, cost and expansions per queue under both binaries and in every round (the
engines search alike); a difference is printed and the exit code is 1. Run it alone on the
machine (for example under flock -x on the lock builds take shared).
"""
import argparse
import re
import statistics
import subprocess
import sys

LINE = re.compile(r"problem (\d+) (.+?)\s+(\S+)\s+t ([0-9.]+) s cpu ([0-9.]+) s cost (\S+) "
                  r"exp([0-9 ]+) repeat (\d+) dropped (\d+)")


def run(binary, args):
    p = subprocess.run([binary] + args + ["--per-problem", "1"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("%s exited %d: %s" % (binary, p.returncode, p.stderr[-400:]))
    trials, seen = {}, {}
    for m in LINE.finditer(p.stderr):
        problem, label = int(m.group(1)), m.group(2).strip()
        # A planner may run in two sections on the same problem index: the n-th occurrence.
        n = seen.get((label, problem), 0)
        seen[(label, problem)] = n + 1
        outcome = (m.group(3), m.group(6), tuple(m.group(7).split()), m.group(8), m.group(9))
        trials[(label, problem, n)] = (float(m.group(4)), float(m.group(5)), outcome)
    if not trials:
        sys.exit("%s printed no trial lines" % binary)
    return trials


def main():
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    parser = argparse.ArgumentParser(usage=__doc__)
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--rounds", type=int, default=4)
    o = parser.parse_args(argv[:cut])
    args = argv[cut + 1:]
    runs = {"old": [], "new": []}
    for r in range(o.rounds):
        order = ["old", "new"] if r % 2 == 0 else ["new", "old"]
        for which in order:
            runs[which].append(run(getattr(o, which), args))
        print("round %d/%d done" % (r + 1, o.rounds), file=sys.stderr)
    keys = sorted(runs["old"][0])
    bad = 0
    for key in keys:
        outcomes = {t[key][2] for which in runs for t in runs[which] if key in t}
        missing = [w for w in runs for t in runs[w] if key not in t]
        if len(outcomes) != 1 or missing:
            bad += 1
            print("DIFFERS: %s problem %d (#%d): %s" % (key[0], key[1], key[2], sorted(outcomes)))
    # planner -> [expansions, old wall, new wall, old cpu, new cpu, trials]
    rows = {}
    for key in keys:
        outcome = runs["old"][0][key][2]
        row = rows.setdefault(key[0], [0, 0.0, 0.0, 0.0, 0.0, 0])
        row[0] += sum(int(e) for e in outcome[2])
        for col, which, field in ((1, "old", 0), (2, "new", 0), (3, "old", 1), (4, "new", 1)):
            row[col] += statistics.median(t[key][field] for t in runs[which] if key in t)
        row[5] += 1
    print("%-20s %6s %12s %10s %10s %7s %10s %10s %7s" %
          ("planner", "trials", "expansions", "old us/e", "new us/e", "ratio", "old cpu", "new cpu",
           "ratio"))
    print("  (us/e: median wall time per trial over %d rounds, summed, per expansion; cpu: thread "
          "CPU time likewise; ratio: new / old)" % o.rounds)
    for label in sorted(rows):
        e, ow, nw, oc, nc, n = rows[label]
        if e == 0:
            continue
        print("%-20s %6d %12d %10.4f %10.4f %7.3f %10.4f %10.4f %7.3f" %
              (label, n, e, 1e6 * ow / e, 1e6 * nw / e, nw / ow if ow else 0.0, 1e6 * oc / e,
               1e6 * nc / e, nc / oc if oc else 0.0))
    e = sum(r[0] for r in rows.values())
    ow, nw = sum(r[1] for r in rows.values()), sum(r[2] for r in rows.values())
    oc, nc = sum(r[3] for r in rows.values()), sum(r[4] for r in rows.values())
    print("%-20s %6d %12d %10.4f %10.4f %7.3f %10.4f %10.4f %7.3f" %
          ("all", sum(r[5] for r in rows.values()), e, 1e6 * ow / e, 1e6 * nw / e, nw / ow,
           1e6 * oc / e, 1e6 * nc / e, nc / oc))
    if bad:
        print("%d trials differ between the binaries or the rounds" % bad)
        return 1
    print("every trial: same status, cost and expansions per queue under both binaries")
    return 0


if __name__ == "__main__":
    sys.exit(main())
