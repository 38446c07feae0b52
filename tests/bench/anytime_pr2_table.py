#!/usr/bin/env python3
"""The anytime measurements of configs/anytime/pr2arm_*.yaml from the output folders of `mra run`:
AMRA*-flat's first solution against MRA*'s (time, and whether it is MRA*'s search: the same
expansions and cost), and the costs AMRA*-flat and ARA* reach by the time limit.
Times are the solve's own (setup + search; a solution's time_s is on that clock), without the
domain's set_problem, which is the same for every planner of a problem.
Usage: anytime_pr2_table.py OUTPUT_DIR..."""
import math
import statistics
import sys

from anytime_table import load, median


def solved(r):
    return r is not None and r["status"] == "solved"


def mean(v):
    return statistics.fmean(v) if v else math.nan


def main():
    print("| scene | problems | MRA\\* solved | AMRA\\*-flat first / MRA\\* (median, mean) | "
          "same search as MRA\\* | MRA\\* median | AMRA\\*-flat solved, final / MRA\\* | "
          "ARA\\* solved, final / MRA\\* | AMRA\\* final / ARA\\* final | weights 1 reached |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for d in sys.argv[1:]:
        by = load(d)
        mra, flat, ara = by["MRA*"], by["AMRA*-flat"], by["ARA*"]
        probs = sorted(mra)
        ratios, same, mra_t, flat_final, ara_final, flat_vs_ara = [], 0, [], [], [], []
        optimal = [0, 0]
        for p in probs:
            m, f, a = mra.get(p), flat.get(p), ara.get(p)
            fs = (f or {}).get("solutions") or []
            if solved(m):
                mra_t.append(m["setup_s"] + m["search_s"])
                if fs:
                    ratios.append(fs[0]["time_s"] / (m["setup_s"] + m["search_s"]))
                    same += fs[0]["expansions"] == m["total_expansions"] and fs[0]["cost"] == m["cost"]
                if solved(f):
                    flat_final.append(f["cost"] / m["cost"])
                if solved(a):
                    ara_final.append(a["cost"] / m["cost"])
            if solved(f) and solved(a):
                flat_vs_ara.append(f["cost"] / a["cost"])
            optimal[0] += bool(solved(f) and f.get("optimal"))
            optimal[1] += bool(solved(a) and a.get("optimal"))
        n = len(probs)
        n_mra = sum(solved(mra.get(p)) for p in probs)
        n_flat = sum(solved(flat.get(p)) for p in probs)
        n_ara = sum(solved(ara.get(p)) for p in probs)
        print("| %s | %d | %d/%d | %.3f, %.3f | %d/%d | %.1f ms | %d/%d, %.3f | %d/%d, %.3f | %.3f | "
              "%d, %d |" % (
                  d.rstrip("/").split("/")[-1], n, n_mra, n, median(ratios), mean(ratios), same,
                  len(ratios), 1000 * median(mra_t), n_flat, n, median(flat_final), n_ara, n,
                  median(ara_final), median(flat_vs_ara), optimal[0], optimal[1]))
    print("\nratios: per problem, over the problems MRA* solved; final / MRA*: the median over the "
          "problems both solved of the last cost by the limit over MRA*'s cost; weights 1 reached: "
          "AMRA*-flat, ARA* trials that ran their schedule to weights 1")


if __name__ == "__main__":
    main()
