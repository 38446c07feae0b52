#!/usr/bin/env python3
"""End-to-end test of `mra report`: writes synthetic output folders, runs the report and checks
every number against values recomputed here, independently of the C++ code (the t quantile by
numerical integration of Student's density, the median interval from exact binomial sums).

    check_report.py MRA_BINARY CASE      CASE: numbers, ompl, plots, bad_input
"""
import csv
import json
import math
import os
import random
import re
import shutil
import sqlite3
import subprocess
import sys
import tempfile

MRA = sys.argv[1]


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def close(a, b, what):
    if a == "" and (b is None or (isinstance(b, float) and math.isnan(b))):
        return
    check(b is not None and not (isinstance(b, float) and math.isnan(b)),
          "%s: report has %r, expected no value" % (what, a))
    got = float(a)
    check(abs(got - b) <= 1e-7 * max(1.0, abs(b)), "%s: report %r, recomputed %r" % (what, got, b))


def write_folder(path, records, experiment=None):
    os.makedirs(path, exist_ok=True)
    with open(os.path.join(path, "trials.jsonl"), "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")
    if experiment is not None:
        with open(os.path.join(path, "experiment.yaml"), "w") as f:
            f.write(experiment)


def synthetic(planners, problems, seed, extra=None):
    rng = random.Random(seed)
    records = []
    for label, algorithm, speed in planners:
        for p in range(problems):
            solved = rng.random() > 0.15
            t = rng.lognormvariate(-5, 1.2) * speed
            r = {"planner": label, "algorithm": algorithm, "problem": p,
                 "start": "(%d, %d)" % (p, 2 * p), "goal": "(%d, %d)" % (3 * p, p),
                 "status": "solved" if solved else rng.choice(["timeout", "no_path"]),
                 "time_s": t, "cost": rng.uniform(100, 200) if solved else None,
                 "reference_cost": None, "expansions": [rng.randint(10, 100000)],
                 "generated": 5, "path_states": 3, "memory_bytes": rng.randint(1000, 10**8)}
            r["total_expansions"] = sum(r["expansions"])
            if extra:
                r.update(extra(label))
            records.append(r)
    return records


def run(args, expect=0):
    p = subprocess.run([MRA, "report"] + args, capture_output=True, text=True)
    if p.returncode != expect:
        fail("mra report %s: exit %d, expected %d\nstdout: %s\nstderr: %s" %
             (" ".join(args), p.returncode, expect, p.stdout, p.stderr))
    return p


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# Student's t 0.975 quantile: Simpson's rule on the density, bisection on the CDF.
def t_quantile(df):
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)

    def cdf(x):
        n = 4000
        h = x / n
        s = 0.0
        for i in range(n + 1):
            y = c * (1 + (i * h) ** 2 / df) ** (-(df + 1) / 2)
            s += y * (1 if i in (0, n) else 4 if i % 2 else 2)
        return 0.5 + s * h / 3

    lo, hi = 0.0, 20.0
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if cdf(mid) < 0.975 else (lo, mid)
    return (lo + hi) / 2


def mean(v):
    return sum(v) / len(v) if v else float("nan")


def median(v):
    v = sorted(v)
    n = len(v)
    if not n:
        return float("nan")
    return v[n // 2] if n % 2 else (v[n // 2 - 1] + v[n // 2]) / 2


def half_width(v):
    n = len(v)
    if n < 2:
        return float("nan")
    m = mean(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    return t_quantile(n - 1) * s / math.sqrt(n)


def median_interval(v):
    n = len(v)
    l, below = 0, 0.0
    for k in range(n):
        below += math.comb(n, k) / 2 ** n
        if below > 0.025:
            break
        l = k + 1
    if l == 0:
        return float("nan"), float("nan")
    v = sorted(v)
    return v[l - 1], v[n - l]


def expected_rows(records, reference):
    planners = []
    for r in records:
        if r["planner"] not in planners:
            planners.append(r["planner"])
    by = {p: {r["problem"]: r for r in records if r["planner"] == p} for p in planners}
    rows = {}
    for p in planners:
        solved = [r for r in by[p].values() if r["status"] == "solved"]
        t = [r["time_s"] for r in solved]
        common = [r for r in solved
                  if by[reference].get(r["problem"], {}).get("status") == "solved"]

        def ratio(key):
            a = [r[key] for r in common]
            b = [by[reference][r["problem"]][key] for r in common]
            return mean(a) / mean(b) if b and mean(b) > 0 else float("nan")

        lo, hi = median_interval(t)
        rows[p] = {
            "trials": len(by[p]), "solved": len(solved), "success_rate": len(solved) / len(by[p]),
            "mean_time_s": mean(t), "mean_time_ci95_halfwidth": half_width(t),
            "median_time_s": median(t), "median_time_ci95_low": lo, "median_time_ci95_high": hi,
            "mean_cost": mean([r["cost"] for r in solved]),
            "mean_expansions": mean([r["total_expansions"] for r in solved]),
            "median_expansions": median([r["total_expansions"] for r in solved]),
            "peak_memory_bytes": max(r["memory_bytes"] for r in by[p].values()),
            "common_solved": len(common), "time_ratio": ratio("time_s"),
            "expansions_ratio": ratio("total_expansions"), "cost_ratio": ratio("cost")}
    all_solved = [q for q in by[reference]
                  if all(by[p].get(q, {}).get("status") == "solved" for p in planners)]
    improvement = {}
    for p in planners:
        if p == reference:
            continue

        def over(key):
            return mean([by[p][q][key] for q in all_solved]) / \
                mean([by[reference][q][key] for q in all_solved])
        improvement[p] = {"common_solved": len(all_solved), "time_improvement": over("time_s"),
                          "expansions_improvement": over("total_expansions"),
                          "cost_improvement": over("cost")}
    return rows, improvement


BASE = [("MRA*", "mra", 1.0), ("WA-High", "wa", 6.0), ("WA-Low", "wa", 0.1)]
EXPERIMENT_B = """name: sweep-b
time_limit: 7
domain: {plugin: grid2d, config: {map: maps/some.map, size: [3000, 3000]}}
problems: {kind: random, count: 9}
planners:
  - {label: m-a, algorithm: mra, w1: 1.5, w2: 3}
  - {label: m-b, algorithm: mra, w1: 5, w2: 3}
  - {label: m-c, algorithm: mra, w1: 3, w2: 10}
  - {label: m-d, algorithm: mra}
"""


def numbers(tmp):
    a = synthetic(BASE, 40, 1)
    write_folder(os.path.join(tmp, "exp-a"), a)
    b = synthetic([("m-a", "mra", 1), ("m-b", "mra", 2), ("m-c", "mra", 3), ("m-d", "mra", 4)],
                  9, 2)
    write_folder(os.path.join(tmp, "exp-b"), b, EXPERIMENT_B)
    # w1/w2 carried by record fields, by the records' settings (before any label) and by labels
    c = synthetic([("MRA* w1=2 w2=3", "mra", 1), ("MRA* w1=10 w2=3", "mra", 2),
                   ("fielded", "mra", 3), ("set w1=9", "mra", 4)], 5, 3,
                  lambda label: {"w1": 7.5, "w2": 4} if label == "fielded" else
                  {"settings": {"w1": 6, "w2": 2.5, "variant": "alg1"}} if label == "set w1=9"
                  else {})
    write_folder(os.path.join(tmp, "exp-c"), c)
    out = os.path.join(tmp, "r")
    run([os.path.join(tmp, d) for d in ("exp-a", "exp-b", "exp-c")] + ["--output", out,
                                                                        "--no-plots"])
    rows = read_csv(os.path.join(out, "tables.csv"))
    imps = read_csv(os.path.join(out, "improvement.csv"))
    for name, records, reference in (("exp-a", a, "MRA*"), ("sweep-b", b, "m-a"),
                                     ("exp-c", c, "MRA* w1=2 w2=3")):
        want, want_imp = expected_rows(records, reference)
        got = [r for r in rows if r["experiment"] == name]
        check([r["planner"] for r in got] == list(want), "%s: planners %r" % (name, got))
        for r in got:
            check(r["reference"] == reference, "%s: reference %r" % (name, r["reference"]))
            for key, value in want[r["planner"]].items():
                close(r[key], value, "%s/%s/%s" % (name, r["planner"], key))
        got_imp = [r for r in imps if r["experiment"] == name]
        check([r["planner"] for r in got_imp] == list(want_imp), "%s: improvement rows" % name)
        for r in got_imp:
            for key, value in want_imp[r["planner"]].items():
                close(r[key], value, "%s/%s/%s" % (name, r["planner"], key))
    b_rows = [r for r in rows if r["experiment"] == "sweep-b"]
    check(all(r["domain"] == "grid2d" and r["map"] == "some.map" for r in b_rows),
          "domain and map from the experiment file")
    sweep = {(r["experiment"], r["planner"]): (float(r["w1"]), float(r["w2"]))
             for r in read_csv(os.path.join(out, "sweep.csv"))}
    check(sweep == {("sweep-b", "m-a"): (1.5, 3), ("sweep-b", "m-b"): (5, 3),
                    ("sweep-b", "m-c"): (3, 10), ("sweep-b", "m-d"): (3, 3),
                    ("exp-c", "MRA* w1=2 w2=3"): (2, 3), ("exp-c", "MRA* w1=10 w2=3"): (10, 3),
                    ("exp-c", "fielded"): (7.5, 4), ("exp-c", "set w1=9"): (6, 2.5)},
          "sweep weights %r" % sweep)
    scaling = read_csv(os.path.join(out, "scaling.csv"))
    check({r["size"] for r in scaling} == {"3000"}, "scaling sizes %r" % scaling)
    md = open(os.path.join(out, "report.md")).read()
    want_a, _ = expected_rows(a, "MRA*")
    line = [l for l in md.splitlines() if l.startswith("| WA-High |")][0]
    def secs(v):  # at least 4 decimals and 3 significant digits, at most 8
        decimals = min(8, max(4, 2 - math.floor(math.log10(v)))) if v > 0 else 4
        return "%.*f" % (decimals, v)

    want = "%s ± %s" % (secs(want_a["WA-High"]["mean_time_s"]),
                        secs(want_a["WA-High"]["mean_time_ci95_halfwidth"]))
    check(want in line, "Markdown row %r lacks %r" % (line, want))


# The grammar of OMPL's doc/markdown/benchmark.md ("The benchmark logfile format"), one
# production per line, checked in order.
def parse_ompl_log(text):
    lines = text.split("\n")
    check(lines[-1] == "", "the log ends with a newline")
    lines = lines[:-1]
    pos = [0]

    def take(pattern, what):
        check(pos[0] < len(lines), "log ends early, expected %s" % what)
        m = re.fullmatch(pattern, lines[pos[0]])
        check(m is not None, "log line %d %r is not %s" % (pos[0] + 1, lines[pos[0]], what))
        pos[0] += 1
        return m

    take(r"\S+ version \S+", "version")
    take(r"Experiment \S+", "experiment")
    if re.fullmatch(r"\d+ experiment properties", lines[pos[0]]):
        n = int(take(r"(\d+) experiment properties", "").group(1))
        for _ in range(n):
            take(r".+ (BOOLEAN|INTEGER|REAL)=\S+", "experiment property")
    take(r"Running on \S+", "hostname")
    take(r"Starting at \S+", "date")
    take(r"<<<\|", "setup start")
    while lines[pos[0]] != "|>>>":
        pos[0] += 1
    take(r"\|>>>", "setup end")
    take(r"-?\d+ is the random seed", "seed")
    take(r"[0-9.eE+-]+ seconds per run", "time limit")
    take(r"[0-9.eE+-]+ MB per run", "memory limit")
    runs = int(take(r"(\d+) runs per planner", "runs per planner").group(1))
    take(r"[0-9.eE+-]+ seconds spent to collect the data", "total time")
    enums = int(take(r"(\d+) enum types?", "enum count").group(1))
    for _ in range(enums):
        take(r"[^|]+(\|[^|]+)+", "enum")
    planners = int(take(r"(\d+) planners", "planner count").group(1))
    data = {}
    for _ in range(planners):
        name = take(r".+", "planner name").group(0)
        common = int(take(r"(\d+) common properties", "common count").group(1))
        for _ in range(common):
            take(r".+ = .*", "planner property")
        nprops = int(take(r"(\d+) properties for each run", "run property count").group(1))
        props = [take(r"(.+) (BOOLEAN|INTEGER|REAL)", "run property").group(1)
                 for _ in range(nprops)]
        nruns = int(take(r"(\d+) runs", "run count").group(1))
        check(nruns <= runs, "more runs than runs per planner")
        value = r"(-?[0-9.eE+-]+|inf|nan|)"
        rows = []
        for _ in range(nruns):
            line = take(r"(%s; ){%d}" % (value, nprops), "run measurement").group(0)
            rows.append(dict(zip(props, line.split("; ")[:nprops])))
        take(r"\.", "planner end")
        data[name] = rows
    check(pos[0] == len(lines), "trailing lines in the log")
    return data


def ompl(tmp):
    a = synthetic(BASE, 12, 4)
    write_folder(os.path.join(tmp, "exp-a"), a)
    log = os.path.join(tmp, "a.log")
    run([os.path.join(tmp, "exp-a"), "--output", os.path.join(tmp, "r"), "--ompl-log", log,
         "--no-plots"])
    for path in (log, os.path.join(tmp, "r", "ompl", "exp-a.log")):
        data = parse_ompl_log(open(path).read())
        check(list(data) == ["MRA*", "WA-High", "WA-Low"], "planners %r" % list(data))
        for r in a:
            run_ = [x for x in data[r["planner"]] if int(x["problem"]) == r["problem"]]
            check(len(run_) == 1, "one run per problem")
            close(run_[0]["time"], r["time_s"], "ompl time")
            check(run_[0]["solved"] == ("1" if r["status"] == "solved" else "0"), "ompl solved")
            close(run_[0]["expansions"], r["total_expansions"], "ompl expansions")
            if r["status"] == "solved":
                close(run_[0]["solution length"], r["cost"], "ompl length")
    ompl_statistics(log, a, tmp)


def ompl_statistics(log, records, tmp):
    """Opens the log with OMPL's own reader (Debian ompl-demos), as Planner Arena would."""
    script = shutil.which("ompl_benchmark_statistics")
    if script is None:
        print("note: ompl_benchmark_statistics is not installed (Debian: ompl-demos); "
              "the log was checked against the grammar only")
        return
    db = os.path.join(tmp, "ompl.db")
    done = subprocess.run(["/usr/bin/python3", script, "-d", db, log], capture_output=True,
                          text=True)
    check(done.returncode == 0, "ompl_benchmark_statistics failed: " + done.stderr[-2000:])
    con = sqlite3.connect(db)
    names = {pid: name for pid, name in con.execute("SELECT id, name FROM plannerConfigs")}
    check(sorted(names.values()) == ["MRA*", "WA-High", "WA-Low"], "ompl planners %r" % names)
    rows = con.execute("SELECT plannerid, problem, time, solved, expansions FROM runs").fetchall()
    check(len(rows) == len(records), "ompl runs %d, records %d" % (len(rows), len(records)))
    by = {(names[pid], int(problem)): (t, solved, exp) for pid, problem, t, solved, exp in rows}
    for r in records:
        t, solved, exp = by[(r["planner"], r["problem"])]
        close(t, r["time_s"], "ompl db time")
        check(bool(solved) == (r["status"] == "solved"), "ompl db solved")
        close(exp, r["total_expansions"], "ompl db expansions")


def matplotlib_available():
    for python in ("python3", "/usr/bin/python3"):
        try:
            if subprocess.run([python, "-c", "import matplotlib"],
                              capture_output=True).returncode == 0:
                return True
        except OSError:
            pass
    return False


def plots(tmp):
    a = synthetic(BASE, 12, 5)
    write_folder(os.path.join(tmp, "exp-a"), a)
    b = synthetic([("m-a", "mra", 1), ("m-b", "mra", 2), ("m-c", "mra", 3), ("m-d", "mra", 4)],
                  9, 6)
    write_folder(os.path.join(tmp, "exp-b"), b, EXPERIMENT_B)
    write_folder(os.path.join(tmp, "scale-1000x1000"), synthetic(BASE, 6, 7))
    out = os.path.join(tmp, "r")
    p = run([os.path.join(tmp, d) for d in ("exp-a", "exp-b", "scale-1000x1000")] +
            ["--output", out])
    names = ["improvement.png", "sweep_w1.png", "sweep_w2.png", "scaling.png"]
    if not matplotlib_available():
        lines = p.stderr.strip().split("\n")
        check(len(lines) == 1 and "matplotlib is not installed" in lines[0],
              "without matplotlib: one line, got %r" % p.stderr)
        print("matplotlib missing: checked the one-line message only")
        return
    check(p.stderr == "", "stderr %r" % p.stderr)
    for name in names:
        path = os.path.join(out, name)
        check(os.path.isfile(path), name + " missing")
        with open(path, "rb") as f:
            head = f.read(8)
        check(head == b"\x89PNG\r\n\x1a\n", name + " is not a PNG")
        check(os.path.getsize(path) > 2000, name + " is nearly empty")


def bad_input(tmp):
    def one_line_error(args, needle):
        p = run(args, expect=2)
        lines = p.stderr.strip().split("\n")
        check(len(lines) == 1 and needle in lines[0] and lines[0].startswith("mra: "),
              "expected one line with %r, got %r" % (needle, p.stderr))

    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    one_line_error([empty], "no trial records")
    blank = os.path.join(tmp, "blank")
    write_folder(blank, [])
    one_line_error([blank], "no trial records")
    mixed = os.path.join(tmp, "mixed")
    first = synthetic(BASE, 4, 8)
    second = synthetic(BASE, 4, 9)
    for r in second:
        r["start"] = "(9, 9)"
    write_folder(mixed, first + second)
    one_line_error([mixed], "two different experiments")
    other = os.path.join(tmp, "other")
    write_folder(other, [dict(r, start="(7, 7)") for r in first[:4]] + first[4:])
    one_line_error([other], "two different experiments")
    one_line_error([os.path.join(tmp, "missing")], "not a directory")
    one_line_error([], "usage")


def main():
    case = sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        {"numbers": numbers, "ompl": ompl, "plots": plots, "bad_input": bad_input}[case](tmp)
    print("ok: " + case)


main()
